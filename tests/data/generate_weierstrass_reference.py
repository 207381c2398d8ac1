#!/usr/bin/env python3
"""Independent high-precision reference table for the Weierstrass/Jacobi
solution of the resonant swinging spring (Sec. 4 and Appendix B).

Paper: Lynch & Houghton, "Pulsation and precession of the resonant swinging
spring" (/work/shared/paper/lynch-houghton-swinging-spring.tex).  Equation
labels below are the LaTeX \\label{...} names in that file.

Writes tests/data/weierstrass_reference.csv (deterministic, byte-identical on
rerun).  With --check the table is regenerated in memory and compared with the
committed file; the script exits non-zero on any difference.

Only mpmath is used (no numpy).  The inputs (N, J, H) are IEEE doubles,
converted to mpf exactly.  The roots of the cubic are found at mp.dps = 120
(with the root finder of generate_envelope_reference.py, imported by path);
everything else is evaluated at mp.dps = 80.  Everything is evaluated at
(|J|, |H|) (the paper assumes J >= 0, H >= 0); all states in the table have
J > 0 and H > 0.

Conventions (Sec. 4.1, 4.2; all verified by asserts below):
  u = |C|^2/N - 1/3, tau = sqrt(N) t, g2 = 1/3 + J^2/N^2,
  g3 = -1/27 + J^2/(3N^2) + 4H^2/N^3, e_i = C_i^2/N - 1/3, e1 > e2 > e3,
  e+- = (N +- 3J)/(6N), m = k^2 = (e2-e3)/(e1-e3), nu = sqrt(e1-e3),
  K = K(m), K' = K(1-m), omega1 = K/nu, omega3 = i K'/nu,
  omega2 = -omega1-omega3, nome q = exp(i pi omega3/omega1) = exp(-pi K'/K).

  kappa+- = omega1 + i t+-, 0 < t+ < t- < K'/nu, with wp(kappa+-) = e+-.
  Since wp(omega1 + i t) = e3 + (e1-e3) dn^2(nu t | 1-m), the closed form is
      nu t = F(phi | 1-m),  phi = atan2(sqrt(e1-e), sqrt(e-e2)),
  i.e. sn^2(nu t | 1-m) = (e1-e)/(e1-e2).
  d+- = K + i s+- (Appendix B) with sn^2(d+-|m) = gamma+-^2/k^2; since
  sn(K + i s|m) = 1/dn(s|1-m) this is the same equation, so s+- = nu t+-
  and d+- = nu kappa+- exactly.

FINDINGS (asserted for every row):
  * wp'(kappa+-) = +2iH/N^{3/2} (positive imaginary), as the paper states,
    for kappa+- on the segment omega1 -> omega1+omega3 with omega3 = +iK'/nu.
  * With exactly these choices (kappa+- = omega1 + i t+-, d+- = K + i s+-,
    Im omega3 > 0, principal values, no extra branch terms), eqs. (delphi1),
    (delphi3) and (dphi) agree to ~1e-60 and the imaginary parts of
    (delphi1) and (delphi3) vanish to ~1e-60.  No sign or branch correction
    to the paper's formulas was needed.  (Algebraically: with
    zeta(z) = -e1 z + nu [Z(nu z) + (E/K) nu z + cn dn/sn(nu z)] and
    eta1 = nu E - e1 omega1, (delphi1) reduces to
    -iK(Z(d+)-Z(d-)) - iK(cn dn/sn(d+) - cn dn/sn(d-)), and
    i cn dn/sn(d+-) = lambda+- (Appendix B, lambda gamma^2 = +i k^2 sn cn dn),
    which is (delphi3).)
"""

import importlib.util
import os
import sys

import mpmath

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table_io import write_or_check  # noqa: E402
from mpmath import mp, mpf, mpc

HERE = os.path.dirname(os.path.abspath(__file__))
CSV_PATH = os.path.join(HERE, "weierstrass_reference.csv")
ENVELOPE_CSV = os.path.join(HERE, "envelope_reference.csv")

sys.dont_write_bytecode = True   # never leave a __pycache__ in tests/data
_spec = importlib.util.spec_from_file_location(
    "generate_envelope_reference", os.path.join(HERE, "generate_envelope_reference.py"))
env = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(env)      # (sets mp.dps = 120 as a side effect)

ROOT_DPS = 120        # precision of the cubic roots (envelope root finder)
WORKING_DPS = 80      # precision of everything else
OUTPUT_DIGITS = 25
IDENTITY_TOL = mpf("1e-30")   # pompom, ozoz, wp(kappa) = e, theta vs Jacobi forms
AGREE_TOL = mpf("1e-25")      # delphi1 vs delphi3 vs dphi; imaginary parts
ZERO_CHOP = mpf("1e-50")      # |x| below this, where x is exactly 0 in theory, is written 0.0

mp.dps = WORKING_DPS

COLUMNS = ["label", "n", "j", "h", "e1", "e2", "e3", "m", "k_complete", "k_prime",
           "omega1", "omega3_im", "eta1", "kappa_plus_im", "kappa_minus_im",
           "zeta_kappa_plus_re", "zeta_kappa_plus_im", "zeta_kappa_minus_re",
           "zeta_kappa_minus_im", "d_plus_im", "d_minus_im",
           "zjac_d_plus_re", "zjac_d_plus_im", "zjac_d_minus_re", "zjac_d_minus_im",
           "precession_delphi1_re", "precession_delphi1_im",
           "precession_delphi3_re", "precession_delphi3_im", "precession_dphi"]

require = env.require
CheckFailure = env.CheckFailure
I = mpc(0, 1)


def fmt(x):
    return env.fmt(x)


def chop_zero(x):
    """For quantities that are exactly zero in theory: write 0 below ZERO_CHOP."""
    return mpf(0) if abs(x) < ZERO_CHOP else x


def close(a, b, tol, what):
    err = abs(a - b) / max(1, abs(b))
    require(err <= tol, "%s: %s vs %s (err %s)" % (what, mpmath.nstr(a, 40),
                                                  mpmath.nstr(b, 40), mpmath.nstr(err, 3)))
    return err


STATS = {}


def note(key, val, label):
    if key not in STATS or val > STATS[key][0]:
        STATS[key] = (val, label)


# ---------------------------------------------------------------------------
# Theta-function (q-series) forms of the Weierstrass functions
# ---------------------------------------------------------------------------

class Lattice:
    """Weierstrass functions for half-periods omega1 (real), omega3 (i*real)."""

    def __init__(self, w1, w3):
        self.w1, self.w3 = w1, w3
        self.w2 = -w1 - w3
        self.q = mpmath.exp(I * mpmath.pi * w3 / w1)
        require(abs(self.q.imag) < mpf(10) ** (-WORKING_DPS + 5), "nome not real")
        self.q = self.q.real
        self.c = mpmath.pi / (2 * w1)
        t1p0 = self.th(1, 0, 1)
        t1ppp0 = self.th(1, 0, 3)
        # eta1 = zeta(omega1) = -(pi^2/(12 omega1)) theta1'''(0)/theta1'(0)
        self.eta1 = -(mpmath.pi ** 2 / (12 * w1)) * t1ppp0 / t1p0
        # e_i from theta constants (DLMF 23.6.2-4)
        t2, t3, t4 = self.th(2, 0), self.th(3, 0), self.th(4, 0)
        f = mpmath.pi ** 2 / (12 * w1 ** 2)
        self.e_theta = (f * (t2 ** 4 + 2 * t4 ** 4), f * (t2 ** 4 - t4 ** 4),
                        -f * (2 * t2 ** 4 + t4 ** 4))
        self.t234 = (t2, t3, t4)

    def th(self, n, v, d=0):
        return mpmath.jtheta(n, v, self.q, d)

    def v(self, z):
        return self.c * z

    def zeta(self, z):
        """zeta(z) = eta1 z/omega1 + (pi/(2 omega1)) theta1'(v)/theta1(v)."""
        v = self.v(z)
        return self.eta1 * z / self.w1 + self.c * self.th(1, v, 1) / self.th(1, v)

    def _log_derivs(self, z):
        v = self.v(z)
        t0, t1, t2, t3 = (self.th(1, v, d) for d in range(4))
        L = t1 / t0
        Lp = t2 / t0 - L ** 2
        Lpp = t3 / t0 - 3 * t1 * t2 / t0 ** 2 + 2 * L ** 3
        return Lp, Lpp

    def wp_from_zeta(self, z):
        """wp = -zeta' (derivative of the theta1 form of zeta)."""
        Lp, _ = self._log_derivs(z)
        return -self.eta1 / self.w1 - self.c ** 2 * Lp

    def wp_prime(self, z):
        _, Lpp = self._log_derivs(z)
        return -self.c ** 3 * Lpp

    def wp_dlmf(self, z):
        """Independent form: wp = e1 + (pi th3(0) th4(0) th2(v) / (2 omega1 th1(v)))^2."""
        v = self.v(z)
        t2, t3, t4 = self.t234
        return self.e_theta[0] + (self.c * t3 * t4 * self.th(2, v) / self.th(1, v)) ** 2


# ---------------------------------------------------------------------------
# One row
# ---------------------------------------------------------------------------

def jacobi_zeta_theta(d, K, q):
    """Z(d) = (pi/(2K)) theta4'(v)/theta4(v), v = pi d/(2K), nome q = exp(-pi K'/K)."""
    v = mpmath.pi * d / (2 * K)
    return mpmath.pi / (2 * K) * mpmath.jtheta(4, v, q, 1) / mpmath.jtheta(4, v, q)


def compute_row(label, n, j, h):
    N, J, H = env.exact(n), abs(env.exact(j)), abs(env.exact(h))
    require(N > 0 and 0 < J < N and H > 0, "%s: only interior states" % label)
    with mp.workdps(ROOT_DPS):
        require(H < env.h_max(N, J), "%s: H >= h_max" % label)
        c1, c2, c3 = env.cubic_roots(N, J, H)
        Np, Nm = env.manley_rowe(N, J)
        # gaps from the 120-digit roots (no cancellation at working precision)
        g12, g13, g23 = (c1 - c2) / N, (c1 - c3) / N, (c2 - c3) / N
        g1p, gp2, gp3 = (c1 - Np) / N, (Np - c2) / N, (Np - c3) / N    # e1-e+, e+-e2, e+-e3
        g1m, gm2, gm3 = (c1 - Nm) / N, (Nm - c2) / N, (Nm - c3) / N    # e1-e-, e--e2, e--e3
        e1, e2, e3 = (c / N - mpf(1) / 3 for c in (c1, c2, c3))
        third = mpf(1) / 3
    # everything below at WORKING_DPS
    ep, em = (N + 3 * J) / (6 * N), (N - 3 * J) / (6 * N)
    g2 = third + J ** 2 / N ** 2
    g3 = -mpf(1) / 27 + J ** 2 / (3 * N ** 2) + 4 * H ** 2 / N ** 3
    for e in (e1, e2, e3):
        require(abs(4 * e ** 3 - g2 * e - g3) < mpf(10) ** (-WORKING_DPS + 5),
                "%s: e_i not a root of 4u^3 - g2 u - g3" % label)
    require(e1 > ep > em > e2 > e3, "%s: ordering (Order2) violated" % label)

    m = g23 / g13
    mc = g12 / g13                    # 1 - m without cancellation
    K, Kp = mpmath.ellipk(m), mpmath.ellipk(mc)
    E = mpmath.ellipe(m)
    nu = mpmath.sqrt(g13)
    w1 = K / nu
    w3 = I * Kp / nu
    L = Lattice(w1, w3)
    q = L.q

    # --- lattice identities ------------------------------------------------
    for a, b, what in zip(L.e_theta, (e1, e2, e3), ("e1", "e2", "e3")):
        note("identities", close(a, b, IDENTITY_TOL, "%s: theta-constant %s" % (label, what)), label)
    eta1 = L.eta1
    note("identities", close(eta1, nu * E - e1 * w1, IDENTITY_TOL,
                             "%s: eta1 theta vs nu E - e1 omega1" % label), label)
    for w, e, what in ((w1, e1, "omega1"), (L.w2, e2, "omega2"), (w3, e3, "omega3")):
        note("identities", close(L.wp_from_zeta(w), e, IDENTITY_TOL,
                                 "%s: wp(%s) (pompom)" % (label, what)), label)
    legendre = w1 * L.zeta(L.w2) - L.w2 * L.zeta(w1)
    note("identities", close(legendre, I * mpmath.pi / 2, IDENTITY_TOL,
                             "%s: Legendre relation (ozoz)" % label), label)
    note("identities", close(L.zeta(w1), eta1, IDENTITY_TOL, "%s: zeta(omega1)" % label), label)

    # --- kappa+-, d+- ------------------------------------------------------
    def solve(g1e, ge2):
        """nu t with sn^2(nu t|1-m) = (e1-e)/(e1-e2); returns (s, sn', cn', dn')."""
        phi = mpmath.atan2(mpmath.sqrt(g1e), mpmath.sqrt(ge2))
        s = mpmath.ellipf(phi, mc)
        sn, cn, dn = (mpmath.ellipfun(f, s, m=mc) for f in ("sn", "cn", "dn"))
        return s, sn, cn, dn

    lam_p = (H / N ** mpf(1.5)) / (nu * gp3)
    lam_m = (H / N ** mpf(1.5)) / (nu * gm3)
    gam2_p, gam2_m = g23 / gp3, g23 / gm3
    wp_prime_expected = 2 * I * H / N ** mpf(1.5)

    out = {}
    for tag, e, g1e, ge2, ge3, lam, gam2 in (("p", ep, g1p, gp2, gp3, lam_p, gam2_p),
                                            ("m", em, g1m, gm2, gm3, lam_m, gam2_m)):
        s, sn_, cn_, dn_ = solve(g1e, ge2)
        t = s / nu
        kappa = w1 + I * t
        d = K + I * s
        require(0 < s < Kp, "%s: s out of (0, K')" % label)
        # wp(kappa) = e : dn form, theta1-zeta form, DLMF form
        note("identities", close(e3 + g13 * dn_ ** 2, e, IDENTITY_TOL,
                                 "%s: e3+(e1-e3)dn^2 at kappa_%s" % (label, tag)), label)
        note("identities", close(L.wp_from_zeta(kappa), e, IDENTITY_TOL,
                                 "%s: wp(kappa_%s) theta1 form" % (label, tag)), label)
        note("identities", close(L.wp_dlmf(kappa), e, IDENTITY_TOL,
                                 "%s: wp(kappa_%s) DLMF 23.6.5 form" % (label, tag)), label)
        # wp'(kappa): theta form and Jacobi form 2 i nu^3 m' sn' cn' dn'
        wpp = L.wp_prime(kappa)
        wpp_jac = 2 * I * nu ** 3 * mc * sn_ * cn_ * dn_
        note("identities", close(wpp, wpp_jac, IDENTITY_TOL,
                                 "%s: wp'(kappa_%s) theta vs Jacobi" % (label, tag)), label)
        if abs(wpp + wp_prime_expected) <= IDENTITY_TOL * max(1, abs(wpp)):
            raise CheckFailure("%s: wp'(kappa_%s) = -2iH/N^1.5 (opposite to the paper)" % (label, tag))
        note("wp_prime_sign", close(wpp, wp_prime_expected, IDENTITY_TOL,
                                    "%s: wp'(kappa_%s) = +2iH/N^1.5" % (label, tag)), label)
        # sn^2(d|m) = gamma^2/k^2 (complex evaluation)
        snd = mpmath.ellipfun("sn", d, m=m)
        note("identities", close(snd ** 2, gam2 / m, IDENTITY_TOL,
                                 "%s: sn^2(d_%s) = gamma^2/k^2" % (label, tag)), label)
        # Appendix B: lambda gamma^2 = +i k^2 sn cn dn (d)  <=>  lambda = i cn dn/sn (d)
        cds = -I * mc * sn_ * cn_ / dn_            # cn dn / sn at d = K + i s
        cnd, dnd = mpmath.ellipfun("cn", d, m=m), mpmath.ellipfun("dn", d, m=m)
        note("identities", close(cnd * dnd / snd, cds, IDENTITY_TOL,
                                 "%s: cn dn/sn(d_%s)" % (label, tag)), label)
        note("identities", close(I * cds, lam, IDENTITY_TOL,
                                 "%s: lambda_%s = i cn dn/sn(d)" % (label, tag)), label)
        # Jacobi zeta Z(d): theta4 form vs imaginary transformation
        #   Z(K + i s) = i [s + dn' sc' - E(s|m') - (E/K) s - m sc'/dn']
        Zth = jacobi_zeta_theta(d, K, q)
        am_ = mpmath.atan2(sn_, cn_)
        Eeps = mpmath.ellipe(am_, mc)
        Zim = I * (s + dn_ * sn_ / cn_ - Eeps - E / K * s - m * sn_ / (cn_ * dn_))
        note("identities", close(Zth, Zim, IDENTITY_TOL, "%s: Z(d_%s) theta vs imag. transf." % (label, tag)), label)
        note("zjac_re", abs(Zth.real), label)
        # Weierstrass zeta: theta1 form vs Jacobi form
        #   zeta(z) = -e1 z + nu [Z(nu z) + (E/K) nu z + cn dn/sn(nu z)]
        zk = L.zeta(kappa)
        zk_jac = -e1 * kappa + nu * (Zim + E / K * d + cds)
        note("identities", close(zk, zk_jac, IDENTITY_TOL, "%s: zeta(kappa_%s) theta vs Jacobi" % (label, tag)), label)
        out[tag] = dict(t=t, s=s, kappa=kappa, d=d, zeta=zk, Z=Zth, lam=lam, gam2=gam2)

    P, M = out["p"], out["m"]
    require(P["t"] < M["t"], "%s: expected t+ < t-" % label)
    delphi1 = -I * w1 * (P["zeta"] - M["zeta"]) + I * eta1 * (P["kappa"] - M["kappa"])
    delphi3 = -K * (lam_p - lam_m) - I * K * (P["Z"] - M["Z"])
    dphi = -(lam_p * mpmath.ellippi(gam2_p, m) - lam_m * mpmath.ellippi(gam2_m, m))
    err13 = abs(delphi1.real - dphi)
    err33 = abs(delphi3.real - dphi)
    note("delphi1_vs_dphi", err13, label)
    note("delphi3_vs_dphi", err33, label)
    note("delphi1_im", abs(delphi1.imag), label)
    note("delphi3_im", abs(delphi3.imag), label)
    require(err13 <= AGREE_TOL and err33 <= AGREE_TOL,
            "%s: precession forms disagree: delphi1 %s, delphi3 %s, dphi %s"
            % (label, mpmath.nstr(delphi1, 30), mpmath.nstr(delphi3, 30), mpmath.nstr(dphi, 30)))
    require(abs(delphi1.imag) <= AGREE_TOL and abs(delphi3.imag) <= AGREE_TOL,
            "%s: imaginary part of delphi1/delphi3 does not vanish" % label)
    ENV_ROWS_CHECKED.append((label, dphi))

    values = [e1, e2, e3, m, K, Kp, w1, Kp / nu, eta1, P["t"], M["t"],
              P["zeta"].real, P["zeta"].imag, M["zeta"].real, M["zeta"].imag,
              P["s"], M["s"],
              chop_zero(P["Z"].real), P["Z"].imag, chop_zero(M["Z"].real), M["Z"].imag,
              delphi1.real, chop_zero(delphi1.imag), delphi3.real, chop_zero(delphi3.imag), dphi]
    return [label, repr(float(n)), repr(float(j)), repr(float(h))] + [fmt(v) for v in values]


ENV_ROWS_CHECKED = []


def check_against_envelope(rows):
    """Where a state also appears in envelope_reference.csv (same label and the
    same n, j, h strings), its precession_rad must equal our dphi to 25 digits."""
    if not os.path.exists(ENVELOPE_CSV):
        return 0
    with open(ENVELOPE_CSV) as fh:
        lines = fh.read().splitlines()
    hdr = lines[0].split(",")
    ip = hdr.index("precession_rad")
    envrows = {r.split(",")[0]: r.split(",") for r in lines[1:]}
    count = 0
    for row in rows:
        er = envrows.get(row[0])
        if er is None or er[1:4] != row[1:4]:
            continue
        a, b = mpf(er[ip]), mpf(row[COLUMNS.index("precession_dphi")])
        require(abs(a - b) <= mpf("1e-23") * max(1, abs(b)),
                "%s: envelope precession_rad %s vs %s" % (row[0], er[ip], row[-1]))
        count += 1
    return count


# ---------------------------------------------------------------------------
# States: same labels/inputs as envelope_reference.csv where they coincide
# ---------------------------------------------------------------------------

def states():
    h_frac, nd = env.h_frac, env.nearest_double
    out = []
    for js in ["0.05", "0.25", "0.5", "0.75", "0.95"]:
        for fs in ["0.05", "0.3", "0.6", "0.9"]:
            out.append(("grid_j%s_h%s" % (js, fs), 1.0, float(js), h_frac(1.0, float(js), fs)))
    for js in ["0.1", "0.5", "0.9"]:
        j = float(js)
        out.append(("edge_hmax_rel1e-6_j%s" % js, 1.0, j, h_frac(1.0, j, "0.999999")))
        out.append(("edge_h0_rel1e-6_j%s" % js, 1.0, j, h_frac(1.0, j, "1e-6")))
    for fs, tag in [("0.5", "h0.5"), ("1e-6", "h0_rel1e-6"), ("0.999999", "hmax_rel1e-6")]:
        out.append(("edge_j0_rel1e-6_%s" % tag, 1.0, 1e-6, h_frac(1.0, 1e-6, fs)))
    j_near1 = nd(1 - mpf("1e-6"))
    for fs, tag in [("0.5", "h0.5"), ("1e-6", "h0_rel1e-6"), ("0.999999", "hmax_rel1e-6")]:
        out.append(("edge_j1_rel1e-6_%s" % tag, 1.0, j_near1, h_frac(1.0, j_near1, fs)))
    out.append(("edge_near_homoclinic_j1e-12_h1e-12", 1.0, 1e-12, h_frac(1.0, 1e-12, "1e-12")))
    for ns in ["4", "0.01", "1e6", "2.5"]:
        n = float(ns)
        j = nd(mpf("0.35") * env.exact(n))
        out.append(("scale_n%s_j0.35n_h0.45" % ns, n, j, h_frac(n, j, "0.45")))
    return out


def render():
    lines = [",".join(COLUMNS)]
    rows = []
    with mp.workdps(ROOT_DPS):
        sts = states()
    for label, n, j, h in sts:
        row = compute_row(label, n, j, h)
        rows.append(row)
        lines.append(",".join(row))
    return "\n".join(lines) + "\n", rows


def main(argv):
    check = "--check" in argv[1:]
    text, rows = render()
    nenv = check_against_envelope(rows)
    for key in ("identities", "wp_prime_sign", "delphi1_vs_dphi", "delphi3_vs_dphi",
                "delphi1_im", "delphi3_im", "zjac_re"):
        v, lab = STATS[key]
        print("max %-16s %s (%s)" % (key, mpmath.nstr(v, 3), lab))
    print("wp'(kappa+-) = +2iH/N^1.5 for every row; %d rows matched envelope_reference.csv" % nenv)
    return write_or_check(CSV_PATH, text, check)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
