#!/usr/bin/env python3
"""Independent high-precision trajectories of the three-wave equations.

Paper: Lynch & Houghton, "Pulsation and precession of the resonant swinging
spring" (/work/shared/paper/lynch-houghton-swinging-spring.tex).  Equation
labels below refer to the LaTeX \\label{...} names in that file.

    i dA/dt = B* C,   i dB/dt = C A*,   i dC/dt = A B        (TWEa-TWEc)

i.e. dA/dt = -i B* C, dB/dt = -i C A*, dC/dt = -i A B.  The system is split
into 6 real unknowns (a_re, a_im, b_re, b_im, c_re, c_im) and integrated with
mpmath's Taylor-series ODE solver mp.odefun at mp.dps = WORKING_DPS, from
t = 0 to t = 20, sampled at t = 0, 0.5, ..., 20 (41 times).

Writes (deterministic, byte-identical on rerun):
  tests/data/trajectory_reference.csv  case,t,a_re,a_im,b_re,b_im,c_re,c_im
  tests/data/trajectory_cases.csv      case,a_re,a_im,b_re,b_im,c_re,c_im,n,j,h
With --check both tables are regenerated in memory and compared with the
committed files; the script exits 1 on any difference.

Only mpmath is used (no numpy/scipy).  Initial amplitudes are IEEE doubles,
written with repr() and converted to mpf exactly.  Outputs: nstr(x, 25).

Asserted (not written):
  * the real right-hand side equals the complex form of (TWEa-TWEc) at t = 0;
  * N, J, H (eqs. Nconstant, Jconstant, Hconstant) are conserved to 1e-20
    at every sample, both for the full-precision values and for the 25-digit
    values actually written;
  * precision check: one case (PRECISION_CHECK_CASE) is re-integrated with
    mp.odefun at mp.dps = CHECK_DPS and must agree to 1e-20 at every sample;
  * method check: every case is re-integrated with a separate fixed-step
    Taylor method (exact Cauchy-product recursion for the Taylor
    coefficients of the quadratic system, complex arithmetic, order
    TAYLOR_ORDER), with step h and h/2, which must agree with each other and
    with mp.odefun to 1e-20 at every sample.
"""

import os
import random
import sys
import time

import mpmath

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table_io import write_or_check  # noqa: E402
from mpmath import mp, mpf, mpc

WORKING_DPS = 30          # mp.odefun precision for the tabulated values
CHECK_DPS = 38            # mp.odefun precision for the precision check
OUTPUT_DIGITS = 25        # significant digits written to the CSV
INV_TOL = mpf("1e-20")    # conservation of N, J, H along each trajectory
AGREE_TOL = mpf("1e-20")  # dps/precision and method cross-checks
TAYLOR_ORDER = 30         # order of the independent fixed-step Taylor check
TAYLOR_SUBSTEPS = 4       # steps per 0.5 time unit (h = 1/8); also run at 8 (h = 1/16)
PRECISION_CHECK_CASE = 4  # case re-run at CHECK_DPS (largest N of the 8 cases)
SEED = 20261213
N_RANDOM = 5
T_STEP = 0.5
N_TIMES = 41              # t = 0, 0.5, ..., 20

mp.dps = WORKING_DPS

HERE = os.path.dirname(os.path.abspath(__file__))
TRAJ_PATH = os.path.join(HERE, "trajectory_reference.csv")
CASES_PATH = os.path.join(HERE, "trajectory_cases.csv")

TRAJ_COLUMNS = ["case", "t", "a_re", "a_im", "b_re", "b_im", "c_re", "c_im"]
CASES_COLUMNS = ["case", "a_re", "a_im", "b_re", "b_im", "c_re", "c_im", "n", "j", "h"]

STATS = {}


class CheckFailure(AssertionError):
    pass


def require(cond, msg):
    """Fail loudly (independent of python -O) if a cross-check fails."""
    if not cond:
        raise CheckFailure(msg)


def note(key, value, label):
    """Keep the worst value of a statistic (for the summary printout)."""
    if key not in STATS or value > STATS[key][0]:
        STATS[key] = (value, label)


def exact(x):
    """Exact conversion of an IEEE double to mpf (never via a short decimal)."""
    return mpf(float(x))


def fmt(x):
    """25 significant digits via mpmath.nstr."""
    s = mpmath.nstr(x, OUTPUT_DIGITS)
    float(s)   # must parse as a plain float literal (Rust f64::parse too)
    require("mpf" not in s and "j" not in s, "bad number format %r" % s)
    return s


# ---------------------------------------------------------------------------
# Initial conditions
# ---------------------------------------------------------------------------

def cases():
    """[(case, (a_re, a_im, b_re, b_im, c_re, c_im))] with IEEE-double entries."""
    rng = random.Random(SEED)
    out = []
    for k in range(N_RANDOM):
        # order: a_re, a_im, b_re, b_im, c_re, c_im; uniform in [-0.6, 0.6],
        # rounded to 6 decimals (the double nearest to that decimal)
        out.append((k + 1, tuple(round(rng.uniform(-0.6, 0.6), 6) for _ in range(6))))
    # 6: the suggested state (J > 0, H > 0)
    out.append((6, (0.6, 0.0, 0.3, 0.1, 0.2, -0.1)))
    # 7: H < 0 and J < 0 (asserted below)
    out.append((7, (0.2, 0.1, -0.5, 0.3, 0.35, 0.2)))
    # 8: tiny |H| (about 1.05e-4), C != 0; |C|^2 nearly reaches 0
    out.append((8, (0.7, 0.0, 0.3, 0.0, 0.0005, 0.2)))
    return out


def invariants(y):
    """(N, J, H) of eqs. (Nconstant), (Jconstant), (Hconstant) for real y."""
    ar, ai, br, bi, cr, ci = y
    a2 = ar * ar + ai * ai
    b2 = br * br + bi * bi
    c2 = cr * cr + ci * ci
    # A B = (ar br - ai bi) + i (ar bi + ai br);  Re(A B C*) = Re(AB) cr + Im(AB) ci
    h = (ar * br - ai * bi) * cr + (ar * bi + ai * br) * ci
    return a2 + b2 + 2 * c2, a2 - b2, h


# ---------------------------------------------------------------------------
# The three-wave equations (TWEa-TWEc), real form
# ---------------------------------------------------------------------------

def rhs(t, y):
    """d/dt (a_re, a_im, b_re, b_im, c_re, c_im).

    -i (p + i q) = q - i p for each complex product p + i q."""
    ar, ai, br, bi, cr, ci = y
    p_re = br * cr + bi * ci          # B* C
    p_im = br * ci - bi * cr
    q_re = cr * ar + ci * ai          # C A*
    q_im = ci * ar - cr * ai
    r_re = ar * br - ai * bi          # A B
    r_im = ar * bi + ai * br
    return [p_im, -p_re, q_im, -q_re, r_im, -r_re]


def check_rhs(y, label):
    """The real right-hand side equals the complex form of (TWEa-TWEc)."""
    A, B, C = mpc(y[0], y[1]), mpc(y[2], y[3]), mpc(y[4], y[5])
    dA = -1j * mpmath.conj(B) * C
    dB = -1j * C * mpmath.conj(A)
    dC = -1j * A * B
    # and the original form i dX/dt = ...
    require(abs(1j * dA - mpmath.conj(B) * C) == 0 and abs(1j * dB - C * mpmath.conj(A)) == 0
            and abs(1j * dC - A * B) == 0, "%s: complex form inconsistent" % label)
    f = rhs(0, y)
    for k, z in enumerate((dA, dB, dC)):
        require(abs(f[2 * k] - z.real) + abs(f[2 * k + 1] - z.imag) <= 8 * mpmath.eps,
                "%s: real rhs component %d does not match complex form" % (label, k))


def times():
    """Sample times as IEEE doubles (k * 0.5 is exact)."""
    return [k * T_STEP for k in range(N_TIMES)]


def integrate_odefun(y0, dps):
    """Samples of the mp.odefun solution at times(), computed at dps."""
    with mp.workdps(dps):
        f = mp.odefun(rhs, 0, [exact(v) for v in y0])
        return [f(exact(t)) for t in times()]


def integrate_taylor(y0, substeps, order=TAYLOR_ORDER):
    """Independent check: fixed-step Taylor method, complex form.

    With A = sum a_k s^k etc., (TWEa-TWEc) give exactly
      a_{k+1} = -i/(k+1) sum_j conj(b_j) c_{k-j},
      b_{k+1} = -i/(k+1) sum_j c_j conj(a_{k-j}),
      c_{k+1} = -i/(k+1) sum_j a_j b_{k-j}."""
    h = mpf(T_STEP) / substeps
    A = mpc(exact(y0[0]), exact(y0[1]))
    B = mpc(exact(y0[2]), exact(y0[3]))
    C = mpc(exact(y0[4]), exact(y0[5]))
    out = [[A.real, A.imag, B.real, B.imag, C.real, C.imag]]
    mi = mpc(0, -1)
    for _ in range(N_TIMES - 1):
        for _ in range(substeps):
            a, b, c = [A], [B], [C]
            ac, bc = [mpmath.conj(A)], [mpmath.conj(B)]
            for k in range(order):
                sa = mpmath.fsum(bc[j] * c[k - j] for j in range(k + 1))
                sb = mpmath.fsum(c[j] * ac[k - j] for j in range(k + 1))
                sc = mpmath.fsum(a[j] * b[k - j] for j in range(k + 1))
                f = mi / (k + 1)
                a.append(f * sa)
                b.append(f * sb)
                c.append(f * sc)
                ac.append(mpmath.conj(a[-1]))
                bc.append(mpmath.conj(b[-1]))
            A = mpmath.polyval(a[::-1], h)
            B = mpmath.polyval(b[::-1], h)
            C = mpmath.polyval(c[::-1], h)
        out.append([A.real, A.imag, B.real, B.imag, C.real, C.imag])
    return out


def max_diff(u, v):
    return max(abs(x - y) for ru, rv in zip(u, v) for x, y in zip(ru, rv))


# ---------------------------------------------------------------------------

def run_case(case, y0):
    label = "case %d" % case
    y0m = [exact(v) for v in y0]
    check_rhs(y0m, label)
    with mp.workdps(60):   # exact for products of three doubles
        n0, j0, h0 = invariants(y0m)
    if case == 6:
        require(j0 > 0 and h0 > 0, "case 6 should have J > 0, H > 0")
    if case == 7:
        require(j0 < 0 and h0 < 0, "case 7 must have J < 0 and H < 0")
    if case == 8:
        require(mpf("5e-5") < abs(h0) < mpf("5e-4"), "case 8 must have |H| ~ 1e-4")
    samples = integrate_odefun(y0, WORKING_DPS)
    for y in samples[:1]:
        require(all(a == b for a, b in zip(y, y0m)), "%s: t = 0 sample not exact" % label)

    # conservation of N, J, H (full precision values and written values)
    for t, y in zip(times(), samples):
        written = [mpf(fmt(v)) for v in y]
        for vals, key in ((y, "inv"), (written, "inv_written")):
            n, j, h = invariants(vals)
            err = max(abs(n - n0), abs(j - j0), abs(h - h0))
            note(key, err, "%s t=%r" % (label, t))
            require(err <= INV_TOL, "%s t=%r: invariant drift %s (%s)"
                    % (label, t, mpmath.nstr(err, 3), key))

    # independent method: fixed-step Taylor with h and h/2
    tay1 = integrate_taylor(y0, TAYLOR_SUBSTEPS)
    tay2 = integrate_taylor(y0, 2 * TAYLOR_SUBSTEPS)
    d_steps = max_diff(tay1, tay2)
    d_method = max_diff(tay2, samples)
    note("taylor_h_vs_h2", d_steps, label)
    note("taylor_vs_odefun", d_method, label)
    require(d_steps <= AGREE_TOL, "%s: Taylor h vs h/2 differ by %s" % (label, mpmath.nstr(d_steps, 3)))
    require(d_method <= AGREE_TOL, "%s: Taylor vs odefun differ by %s" % (label, mpmath.nstr(d_method, 3)))

    # precision check (one case)
    if case == PRECISION_CHECK_CASE:
        hi = integrate_odefun(y0, CHECK_DPS)
        d = max_diff(hi, samples)
        same = sum(fmt(x) == fmt(y) for rh, rs in zip(hi, samples) for x, y in zip(rh, rs))
        STATS["precision"] = (d, label, same, 6 * N_TIMES)
        require(d <= AGREE_TOL, "%s: dps %d vs dps %d differ by %s"
                % (label, WORKING_DPS, CHECK_DPS, mpmath.nstr(d, 3)))

    traj_rows = [",".join([str(case), repr(float(t))] + [fmt(v) for v in y])
                 for t, y in zip(times(), samples)]
    case_row = ",".join([str(case)] + [repr(float(v)) for v in y0] +
                        [fmt(n0), fmt(j0), fmt(h0)])
    return traj_rows, case_row


def render():
    traj = [",".join(TRAJ_COLUMNS)]
    cs = [",".join(CASES_COLUMNS)]
    all_cases = cases()
    with mp.workdps(60):
        nmax = max(all_cases, key=lambda c: invariants([exact(v) for v in c[1]])[0])[0]
    require(nmax == PRECISION_CHECK_CASE, "PRECISION_CHECK_CASE should be the largest-N case (%d)" % nmax)
    for case, y0 in all_cases:
        rows, row = run_case(case, y0)
        traj.extend(rows)
        cs.append(row)
    return "\n".join(traj) + "\n", "\n".join(cs) + "\n"


def main(argv):
    check = "--check" in argv[1:]
    t0 = time.time()
    traj_text, cases_text = render()
    for key, what in (("inv", "max |N,J,H drift| (full precision)"),
                      ("inv_written", "max |N,J,H drift| (25-digit values)"),
                      ("taylor_h_vs_h2", "max |Taylor h - Taylor h/2|"),
                      ("taylor_vs_odefun", "max |Taylor - odefun|")):
        print("%s: %s (%s)" % (what, mpmath.nstr(STATS[key][0], 3), STATS[key][1]))
    d, label, same, total = STATS["precision"]
    print("precision check %s: max |odefun dps %d - dps %d| = %s; %d/%d written strings identical"
          % (label, WORKING_DPS, CHECK_DPS, mpmath.nstr(d, 3), same, total))
    print("elapsed %.1f s" % (time.time() - t0))
    status = write_or_check(TRAJ_PATH, traj_text, check)
    return write_or_check(CASES_PATH, cases_text, check) or status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
