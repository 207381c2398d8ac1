#!/usr/bin/env python3
"""Independent high-precision reference table for the Jacobi elliptic
functions sn, cn, dn and the amplitude am of real argument u and parameter m
(used by eq. Jsoln of Lynch & Houghton, Sec. 4.2).

Writes tests/data/jacobi_reference.csv (deterministic, byte-identical on
rerun).  With --check the table is regenerated in memory and compared with the
committed file; the script exits non-zero on any difference.

Only mpmath is used (no numpy).  Inputs u and m are IEEE doubles, written with
Python repr and converted to mpf exactly; the work is done at mp.dps = 50 and
outputs use mpmath.nstr(x, 25).

Method (for each row):
  * K = K(m); n = floor((u + K)/(2K)); r = u - 2nK in [-K, K) (reduced with
    the 50-digit K, so large u keep their relative accuracy);
  * sn(u) = (-1)^n sn(r), cn(u) = (-1)^n cn(r), dn(u) = dn(r) with mpmath
    ellipfun at r;
  * am(u) = atan2(sn(r), cn(r)) + n pi  (continuous amplitude,
    am(u + 2K) = am(u) + pi; cn(r) >= 0 on [-K, K], so no wrap-around).
Cross-checks (asserted, not written):
  * ellipf(am, m) == u (inverse function), and sn = sin(am), cn = cos(am),
    dn = sqrt(1 - m sin^2 am);
  * a direct mpmath ellipfun(u) evaluation at mp.dps = 90 (no manual
    reduction) agrees;
  * sn^2 + cn^2 = 1, dn^2 + m sn^2 = 1.
"""

import math
import os
import sys

import mpmath

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table_io import write_or_check  # noqa: E402
from mpmath import mp, mpf

WORKING_DPS = 50
CHECK_DPS = 90
OUTPUT_DIGITS = 25
TOL = mpf("1e-40")

mp.dps = WORKING_DPS

HERE = os.path.dirname(os.path.abspath(__file__))
CSV_PATH = os.path.join(HERE, "jacobi_reference.csv")
COLUMNS = ["u", "m", "sn", "cn", "dn", "am"]


class CheckFailure(AssertionError):
    pass


def require(cond, msg):
    if not cond:
        raise CheckFailure(msg)


def exact(x):
    """Exact conversion of an IEEE double to mpf."""
    return mpf(float(x))


def nearest_double(x):
    """Nearest IEEE double to an mpf (mpmath's float() truncates)."""
    f = float(x)
    cands = [math.nextafter(f, -math.inf), f, math.nextafter(f, math.inf)]
    return min(cands, key=lambda c: (abs(mpf(c) - x), c.hex()))


def fmt(x):
    s = mpmath.nstr(x, OUTPUT_DIGITS)
    float(s)
    require("mpf" not in s and "j" not in s, "bad number format %r" % s)
    return s


STATS = {"inverse": (mpf(0), ""), "direct": (mpf(0), "")}


def note(key, err, where):
    if err > STATS[key][0]:
        STATS[key] = (err, where)


def jacobi(u, m):
    """(sn, cn, dn, am) at exact mpf u, m (0 <= m < 1)."""
    K = mpmath.ellipk(m)
    n = int(mpmath.floor((u + K) / (2 * K)))
    r = u - 2 * n * K
    require(-K <= r < K, "reduction failed")
    snr, cnr, dnr = (mpmath.ellipfun(f, r, m=m) for f in ("sn", "cn", "dn"))
    sgn = -1 if n % 2 else 1
    sn, cn, dn = sgn * snr, sgn * cnr, dnr
    am = mpmath.atan2(snr, cnr) + n * mpmath.pi
    require(abs(am - n * mpmath.pi) <= mpmath.pi / 2 + mpf(10) ** -30, "am wrapped")
    return sn, cn, dn, am


def check_row(u, m, sn, cn, dn, am, where):
    scale = max(1, abs(u))
    # inverse function: F(am | m) = u
    F = mpmath.ellipf(am, m)
    e = abs(F - u) / scale
    note("inverse", e, where)
    require(e <= TOL, "%s: ellipf(am) = %s != u" % (where, mpmath.nstr(F, 30)))
    for a, b, what in ((sn, mpmath.sin(am), "sn=sin am"), (cn, mpmath.cos(am), "cn=cos am"),
                       (dn, mpmath.sqrt(1 - m * mpmath.sin(am) ** 2), "dn")):
        require(abs(a - b) <= TOL, "%s: %s" % (where, what))
    require(abs(sn ** 2 + cn ** 2 - 1) <= TOL and abs(dn ** 2 + m * sn ** 2 - 1) <= TOL,
            "%s: Pythagorean identities" % where)
    # direct evaluation at higher precision, no manual argument reduction
    with mp.workdps(CHECK_DPS):
        for a, f in ((sn, "sn"), (cn, "cn"), (dn, "dn")):
            d = mpmath.ellipfun(f, u, m=m)
            e = abs(a - d)
            note("direct", e, where)
            require(e <= TOL, "%s: direct %s %s vs %s" % (where, f, mpmath.nstr(d, 30), mpmath.nstr(a, 30)))


M_VALUES = [0.0, 1e-12, 1e-6, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999999, 1 - 2 ** -40]
U_FIXED = [0.0, 1e-8, -1e-8, 0.1, -0.1, 0.25, 0.5, -0.5, 1.0, -1.0, 2.0, -2.0, -3.0,
           5.0, 10.0, -7.5, 30.0, 100.0, 1000.5, 12345.678]
K_MULTIPLES = ["0.5", "-0.5", "1", "-1", "3", "-3", "4000", "-4000", "2001", "1048576"]


def rows():
    out = []
    for mf in M_VALUES:
        m = exact(mf)
        K = mpmath.ellipk(m)
        us = list(U_FIXED) + [nearest_double(mpf(c) * K) for c in K_MULTIPLES]
        seen = set()
        for uf in us:
            if uf in seen:
                continue
            seen.add(uf)
            out.append((uf, mf))
    return out


def render():
    lines = [",".join(COLUMNS)]
    for uf, mf in rows():
        u, m = exact(uf), exact(mf)
        sn, cn, dn, am = jacobi(u, m)
        where = "u=%r m=%r" % (uf, mf)
        check_row(u, m, sn, cn, dn, am, where)
        lines.append(",".join([repr(float(uf)), repr(float(mf))] + [fmt(x) for x in (sn, cn, dn, am)]))
    return "\n".join(lines) + "\n"


def main(argv):
    check = "--check" in argv[1:]
    text = render()
    print("max |ellipf(am)-u|/max(1,|u|) = %s (%s)" % (mpmath.nstr(STATS["inverse"][0], 3), STATS["inverse"][1]))
    print("max |reduced - direct(dps %d)| = %s (%s)" % (CHECK_DPS, mpmath.nstr(STATS["direct"][0], 3), STATS["direct"][1]))
    return write_or_check(CSV_PATH, text, check)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
