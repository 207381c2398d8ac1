#!/usr/bin/env python3
"""Independent high-precision reference table for the swinging-spring envelope.

Paper: Lynch & Houghton, "Pulsation and precession of the resonant swinging
spring" (/work/shared/paper/lynch-houghton-swinging-spring.tex).  Equation
labels below refer to the LaTeX \\label{...} names in that file.

Writes tests/data/envelope_reference.csv (deterministic, byte-identical on
rerun).  With --check the table is regenerated in memory and compared with
the committed file; the script exits non-zero on any difference.

Only mpmath is used (no numpy).  All quantities are exact functions of the
three IEEE-double inputs (N, J, H); the inputs are converted to mpf exactly
and everything is evaluated with mp.dps = 120.  Every exact value is
cross-checked by an independent quadrature (asserted, not written).
"""

import math
import os
import sys

import mpmath

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table_io import write_or_check  # noqa: E402
from mpmath import mp, mpf, mpc

WORKING_DPS = 120     # working precision for all tabulated values
QUAD_DPS = 50         # precision for the (independent) quadrature cross-checks
OUTPUT_DIGITS = 25    # significant digits written to the CSV
CHECK_TOL = mpf("1e-25")      # closed form vs quadrature (precession, period)
APPC_TOL = mpf("1e-20")       # Appendix C literal formula vs quadrature
ALPHA = 0.458                 # eq. (Optform); used exactly as the IEEE double

mp.dps = WORKING_DPS

HERE = os.path.dirname(os.path.abspath(__file__))
CSV_PATH = os.path.join(HERE, "envelope_reference.csv")

COLUMNS = ["label", "n", "j", "h", "h_max", "c1_sq", "c2_sq", "c3_sq", "m",
           "k_complete", "p", "period", "precession_rad", "ep_rad", "dgc_rad",
           "alternative_rad", "optimal_rad", "appendix_c_rad", "p_approx"]


class CheckFailure(AssertionError):
    pass


def require(cond, msg):
    """Fail loudly (independent of python -O) if a cross-check fails."""
    if not cond:
        raise CheckFailure(msg)


# ---------------------------------------------------------------------------
# Number conversion / formatting
# ---------------------------------------------------------------------------

def exact(x):
    """Exact conversion of an IEEE double to mpf (never via a short decimal)."""
    return mpf(float(x))


def nearest_double(x):
    """Round an mpf to the nearest IEEE double (ties: the even one).

    mpmath's float() rounds toward zero, so the neighbours are compared
    explicitly."""
    f = float(x)
    cands = [math.nextafter(f, -math.inf), f, math.nextafter(f, math.inf)]
    best = min(cands, key=lambda c: (abs(mpf(c) - x), (c.hex())))
    return best


def largest_double_le(x):
    """Largest IEEE double <= x (x an mpf >= 0)."""
    f = nearest_double(x)
    while mpf(f) > x:
        f = math.nextafter(f, -math.inf)
    return f


def fmt(x):
    """25 significant digits via mpmath.nstr; empty string = undefined."""
    if x is None:
        return ""
    s = mpmath.nstr(x, OUTPUT_DIGITS)
    float(s)   # must be parseable as a plain float literal (Rust f64::parse too)
    require("mpf" not in s and "j" not in s, "bad number format %r" % s)
    return s


def sign_factor(j, h):
    """Sign rule for the precession angles: sign(J)*sign(H), sign(0)=+1 for H.

    Returns 0 for J = 0 (all precession columns are 0 there)."""
    if j == 0:
        return 0
    return (1 if j > 0 else -1) * (1 if h >= 0 else -1)


# ---------------------------------------------------------------------------
# Invariants and the cubic Phi  (Sec. 2)
# ---------------------------------------------------------------------------

def manley_rowe(N, J):
    """N+ = (N+J)/2, N- = (N-J)/2 (Manley-Rowe relations, Sec. 2.2); J >= 0."""
    return (N + J) / 2, (N - J) / 2


def phi0(Z, Np, Nm):
    """Phi0(Z) = Z (Z-N+)(Z-N-), eq. (defPhi0)."""
    return Z * (Z - Np) * (Z - Nm)


def z_max(N, J):
    """Location of the local maximum of Phi0 in [0, N-]: C0^2 of eq. (C0sq)."""
    return (2 * N - mpmath.sqrt(N * N + 3 * J * J)) / 6


def h_max(N, J):
    """Edge of the accessible domain: h_max = sqrt(Phi0(Zmax)) (EP-mode, eq. C0sq)."""
    J = abs(J)
    Np, Nm = manley_rowe(N, J)
    v = phi0(z_max(N, J), Np, Nm)
    return mpmath.sqrt(v) if v > 0 else mpf(0)


def bracketed_root(f, df, a, b):
    """Safeguarded Newton (rtsafe) for a sign change of f on [a, b].

    Converges to full working precision; falls back to bisection whenever the
    Newton step leaves the bracket or does not shrink fast enough."""
    fa, fb = f(a), f(b)
    if fa == 0:
        return a
    if fb == 0:
        return b
    require((fa < 0) != (fb < 0), "root not bracketed on [%s, %s]" % (a, b))
    lo, hi = (a, b) if fa < 0 else (b, a)   # f(lo) < 0 < f(hi)
    x = (a + b) / 2
    dx_old = abs(b - a)
    dx = dx_old
    fx, dfx = f(x), df(x)
    tol = 8 * mpmath.eps
    for _ in range(4000):
        newton_ok = (dfx != 0 and
                     ((x - hi) * dfx - fx) * ((x - lo) * dfx - fx) < 0 and
                     abs(2 * fx) < abs(dx_old * dfx))
        dx_old = dx
        if newton_ok:
            dx = fx / dfx
            x = x - dx
        else:
            dx = (hi - lo) / 2
            x = lo + dx
        if abs(dx) <= tol * abs(x) or abs(hi - lo) <= tol * abs(x) or dx == 0:
            return x
        fx, dfx = f(x), df(x)
        if fx == 0:
            return x
        if fx < 0:
            lo = x
        else:
            hi = x
    raise CheckFailure("root finder did not converge")


def cubic_roots(N, J, H):
    """Roots C1^2 >= C2^2 >= C3^2 of Phi(Z) = Phi0(Z) - H^2 (eq. dcsqdt, Order1).

    Brackets: C3^2 in [0, Zmax], C2^2 in [Zmax, N-], C1^2 in [N+, N]
    (Phi(0) = Phi(N-) = Phi(N+) = -H^2 <= 0, Phi(Zmax) = h_max^2 - H^2 >= 0,
    Phi(N) = N N+ N- - H^2 >= 0).  For H = 0 the roots are exactly 0, N-, N+."""
    Np, Nm = manley_rowe(N, J)
    if H == 0:
        return Np, Nm, mpf(0)
    zm = z_max(N, J)
    H2 = H * H
    f = lambda z: phi0(z, Np, Nm) - H2
    df = lambda z: 3 * z * z - 2 * N * z + Np * Nm
    require(f(zm) >= 0, "state outside the accessible domain (H > h_max)")
    c3 = bracketed_root(f, df, mpf(0), zm)
    c2 = bracketed_root(f, df, zm, Nm)
    c1 = bracketed_root(f, df, Np, N)
    # Vieta check: C1^2 + C2^2 + C3^2 = N, C1^2 C2^2 C3^2 = H^2.
    require(abs(c1 + c2 + c3 - N) <= mpf(10) ** (-WORKING_DPS + 10) * N,
            "Vieta sum check failed")
    require(abs(c1 * c2 * c3 - H2) <= mpf(10) ** (-WORKING_DPS + 10) * N ** 3,
            "Vieta product check failed")
    return c1, c2, c3


# ---------------------------------------------------------------------------
# Exact envelope quantities (Sec. 4, Sec. 6)
# ---------------------------------------------------------------------------

def parameter_m(c1, c2, c3):
    """m = k^2 = (C2^2-C3^2)/(C1^2-C3^2) (Sec. 4.2, before eq. dwds)."""
    return (c2 - c3) / (c1 - c3)


def complete_k(m):
    """K(m), eq. (ComEllInt); None (infinite) at m = 1 (homoclinic orbit)."""
    if m >= 1:
        return None
    return mpmath.ellipk(m)


def period(c1, c3, K):
    """T = 2K/(nu sqrt(N)) with nu sqrt(N) = sqrt(C1^2-C3^2), eq. (Period-T)."""
    if K is None:
        return None
    return 2 * K / mpmath.sqrt(c1 - c3)


def pulsation_amplitude(N, c2, c3):
    """P = 2(C2^2-C3^2)/N, eq. (Pana)."""
    return 2 * (c2 - c3) / N


def precession_exact(N, J, H, c1, c2, c3, m):
    """Delta phi from eq. (dphi), at J >= 0, H >= 0.

    dphi = -(lambda+ Pi(gamma+^2|m) - lambda- Pi(gamma-^2|m)) with
    gamma+-^2 = (C2^2-C3^2)/(N+- - C3^2),
    lambda+-  = H/(sqrt(C1^2-C3^2) (N+- - C3^2)).
    J = 0 gives 0; H = 0 (J != 0) gives the limit pi/2, eq. (dphihalfpi)."""
    if J == 0:
        return mpf(0)
    if H == 0:
        return mpmath.pi / 2
    Np, Nm = manley_rowe(N, J)
    root = mpmath.sqrt(c1 - c3)
    gp = (c2 - c3) / (Np - c3)
    gm = (c2 - c3) / (Nm - c3)
    lp = H / (root * (Np - c3))
    lm = H / (root * (Nm - c3))
    return -(lp * mpmath.ellippi(gp, m) - lm * mpmath.ellippi(gm, m))


# ---------------------------------------------------------------------------
# Independent quadrature cross-checks (asserted only, not written)
# ---------------------------------------------------------------------------

def split_points(b, widths):
    """Break points on [0, b]: for each feature width w, the points w/10, w, 10w,
    ... < b (every decade up to b), so tanh-sinh resolves near-singular peaks
    at the left endpoint and the 1/u^2-like decay behind them."""
    pts = {mpf(0), b}
    for w in widths:
        if w <= 0:
            continue
        p = w / 10
        while p < b:
            pts.add(p)
            p *= 10
    return sorted(pts)


def quadrature_checks(N, J, H, c1, c2, c3):
    """Quadrature of eq. (Intc1c2) and of the period integral.

    With Z = C3^2 + (C2^2-C3^2) sin^2(theta), theta = pi/2 - u:
      dZ / sqrt((Z-C3^2)(C2^2-Z)) = 2 dtheta,  sqrt(Phi) = sqrt(...)(C1^2-Z)^(1/2),
      dphi = J H  Int_0^{pi/2} du / ((N+ - Z)(N- - Z) sqrt(C1^2 - Z)),
      T    = 2    Int_0^{pi/2} du / sqrt(C1^2 - Z),
    where X - Z = (X - C2^2) + (C2^2-C3^2) sin^2(u) for X in {N+, N-, C1^2} is
    evaluated from gaps computed at working precision, so there is no
    cancellation.  The near-singular peaks at u = 0 (width
    sqrt((N- - C2^2)/D) as H -> 0, width sqrt((C1^2-C2^2)/D) near the
    homoclinic orbit) are resolved by geometric splitting; hence no state has
    to be skipped.  Returns (dphi_quad or None, T_quad or None)."""
    D = c2 - c3
    if D == 0:
        return None, None
    Np, Nm = manley_rowe(N, J)
    gp, gm, g1 = Np - c2, Nm - c2, c1 - c2
    with mp.workdps(QUAD_DPS):
        halfpi = mpmath.pi / 2
        widths = [mpmath.sqrt(g / D) for g in (gm, g1) if g > 0]
        pts = split_points(halfpi, widths)

        def period_integrand(u):
            s2 = mpmath.sin(u) ** 2
            return 2 / mpmath.sqrt(g1 + D * s2)

        def dphi_integrand(u):
            s2 = mpmath.sin(u) ** 2
            return 1 / ((gp + D * s2) * (gm + D * s2) * mpmath.sqrt(g1 + D * s2))

        T = mpmath.quad(period_integrand, pts) if g1 > 0 else None
        dphi = None
        if J != 0 and H != 0:
            dphi = J * H * mpmath.quad(dphi_integrand, pts)
    return dphi, T


def rel_err(a, b):
    """Relative error |a-b|/|b| (absolute if b == 0)."""
    return abs(a - b) / abs(b) if b != 0 else abs(a)


# ---------------------------------------------------------------------------
# Approximate formulas (Sec. 3, Sec. 5, Sec. 6, Appendix C); J, H >= 0
# ---------------------------------------------------------------------------

def precession_ep(N, J, H):
    """Eq. (delphiEP): (pi/3)(J/(sqrt 8 H)) (2N - sqrt(N^2+3J^2))/(N^2+3J^2)^(1/4).
    Undefined (None) at H = 0."""
    if H == 0:
        return None
    r = N * N + 3 * J * J
    return (mpmath.pi / 3) * (J / (mpmath.sqrt(8) * H)) * \
        (2 * N - mpmath.sqrt(r)) / mpmath.root(r, 4)


def precession_dgc(N, J, H):
    """Eq. (DulCush): atan2(sqrt(N) J, sqrt(8) H)."""
    return mpmath.atan2(mpmath.sqrt(N) * J, mpmath.sqrt(8) * H)


def precession_alternative(N, J, H):
    """Eq. (Altform): atan2(J sqrt(N+J), sqrt(8) H)."""
    return mpmath.atan2(J * mpmath.sqrt(N + J), mpmath.sqrt(8) * H)


def precession_optimal(N, J, H):
    """Eq. (Optform): atan2(J sqrt(N + alpha J), sqrt(8) H), alpha = 0.458."""
    return mpmath.atan2(J * mpmath.sqrt(N + exact(ALPHA) * J), mpmath.sqrt(8) * H)


def appendix_c_quadrature(N, J, H):
    """Appendix C approximate integral (definition of appendix_c_rad):

      dphi_C = (H J / 2) Int_{C+}^{inf} dZ / ((Z-N+)(Z-N-) sqrt(Psi0(Z) - H^2)),
      Psi0 = Z0 (Z-N+)(Z-Z1), Z0 = N+ + J, Z1 = N+^2/(N+ + J),  eq. (GenPsiAgain)

    C+ > C- are the roots of Psi0 - H^2.  With Z = C+ + t^2 the endpoint square
    root singularity disappears:
      dZ/sqrt(Psi0-H^2) = 2 dt / sqrt(Z0 (C+ - C- + t^2)),  t in [0, inf).
    delta = C+ - N+ is computed in cancellation-free form.  J = 0 -> 0,
    H = 0 -> pi/2 (limit)."""
    if J == 0:
        return mpf(0)
    if H == 0:
        return mpmath.pi / 2
    Np, Nm = manley_rowe(N, J)
    Z0 = Np + J
    Z1 = Np * Np / Z0
    d = Np - Z1                       # = N+ J/(N+ + J) > 0
    q = 4 * H * H / Z0
    delta = (q / 2) / (mpmath.sqrt(d * d + q) + d)   # C+ - N+
    spread = d + 2 * delta                           # C+ - C-
    with mp.workdps(QUAD_DPS):
        def integrand(t):
            t2 = t * t
            return 2 / ((delta + t2) * (J + delta + t2) *
                        mpmath.sqrt(Z0 * (spread + t2)))
        big = 10 * mpmath.sqrt(N)
        pts = split_points(big, [mpmath.sqrt(delta), mpmath.sqrt(J), mpmath.sqrt(spread)])
        val = mpmath.quad(integrand, pts + [mpmath.inf])
        return H * J / 2 * val


def appendix_c_literal(N, J, H, atanh_branch=0):
    """The paper's literal closed formula of Appendix C, in complex arithmetic:

      (1/4)(2 atan(J(N+J)/(2 sqrt2 sqrt(N+3J) H)) + pi)
        - H/(4 s) (2 atanh(x) + i pi),
      s = sqrt(J^3 - H^2),  x = J(5J+N)/(2 sqrt2 s sqrt(N+3J)).

    (Psi0 at Z = N- equals J^3 - H^2, which is where s comes from; Psi0 at
    Z = N+ is -H^2, which gives the atan term.)

    BRANCH FINDING (verified against the quadrature for every row):
      * s is the PRINCIPAL complex square root; for J^3 < H^2, s = +i|s|
        (the other sign of s gives a wrong, real value);
      * for J^3 > H^2 the argument x is real and always > 1 (one can show
        x^2 - 1 >= (N+J)^2/(8J(N+3J)) at H = 0, and x grows with H), i.e. it
        sits ON the branch cut of atanh.  The correct value is the one
        approached from below the cut: atanh(x) = atanh(1/x) - i pi/2
        (= acoth(x) - i pi/2).  This is exactly what mpmath.atanh returns for
        real x > 1; the + i pi of the formula then cancels and the result is
        real:  (1/4)(2 atan(..) + pi) - H/(2 s) acoth(x).
        C99/Python-cmath catanh(x + 0i) returns +i pi/2 instead, which leaves a
        spurious imaginary part -pi H/(2 s) (wrong branch; its real part is
        still the right value, e.g. grid_j0.5_h0.5: 1.3244427991693682
        - 0.2228075794782808 i with cmath vs 1.32444279916936822992 + 0 i).
      * for J^3 < H^2, x is purely imaginary (x = -i y, y > 0), no cut is
        involved and atanh(-i y) = -i atan(y); the result is again real:
        (1/4)(2 atan(..) + pi) - H/(4|s|)(pi - 2 atan(y)).
    atanh_branch adds atanh_branch * i pi (for branch exploration)."""
    Nc, Jc, Hc = mpc(N), mpc(J), mpc(H)
    s = mpmath.sqrt(Jc ** 3 - Hc ** 2)
    x = Jc * (5 * Jc + Nc) / (2 * mpmath.sqrt(2) * s * mpmath.sqrt(Nc + 3 * Jc))
    at = mpmath.atan(J * (N + J) / (2 * mpmath.sqrt(2) * mpmath.sqrt(N + 3 * J) * H))
    if x.imag == 0 and x.real > 1:
        ath = mpc(mpmath.atanh(1 / x.real), -mpmath.pi / 2)   # below the cut
        require(abs(ath - mpmath.atanh(x)) <= mpf(10) ** (-WORKING_DPS + 10),
                "mpmath.atanh cut convention changed")
    else:
        ath = mpmath.atanh(x)
    ath += atanh_branch * mpc(0, 1) * mpmath.pi
    return (2 * at + mpmath.pi) / 4 - Hc / (4 * s) * (2 * ath + mpc(0, 1) * mpmath.pi)


def precession_appendix_c(N, J, H):
    """appendix_c_rad: quadrature value, asserted against the literal formula."""
    q = appendix_c_quadrature(N, J, H)
    if J != 0 and H != 0 and abs(J ** 3 - H ** 2) > mpf(10) ** -40 * N ** 3:
        lit = appendix_c_literal(N, J, H)
        require(abs(lit.imag) <= APPC_TOL and abs(lit.real - q) <= APPC_TOL * max(1, abs(q)),
                "Appendix C literal formula disagrees with quadrature: %s vs %s"
                % (mpmath.nstr(lit, 30), mpmath.nstr(q, 30)))
        # the cmath-style branch (+i pi/2 on the cut) must NOT agree; it differs
        # by i pi H/(2 s), which is only resolvable if that exceeds the tolerance
        if J ** 3 > H ** 2 and mpmath.pi * H / (2 * mpmath.sqrt(J ** 3 - H ** 2)) > 100 * APPC_TOL:
            wrong = appendix_c_literal(N, J, H, atanh_branch=1)
            require(abs(wrong - q) > APPC_TOL, "branch ambiguity in Appendix C")
    return q


def pulsation_approx(N, J, H):
    """Eq. (Papprox): 1 - sqrt(J^2/N^2 + 4H^2/(N^2 Z0)), Z0 = (N + alpha J)/2.
    Not clamped (may be negative near h_max)."""
    Z0 = (N + exact(ALPHA) * J) / 2
    return 1 - mpmath.sqrt(J * J / (N * N) + 4 * H * H / (N * N * Z0))


# ---------------------------------------------------------------------------
# One table row
# ---------------------------------------------------------------------------

STATS = {"dphi": (mpf(0), ""), "period": (mpf(0), ""), "appc_vs_exact": (mpf(0), "")}


def note(key, err, label):
    if err > STATS[key][0]:
        STATS[key] = (err, label)


def compute_row(label, n, j, h):
    N, Jsigned, Hsigned = exact(n), exact(j), exact(h)
    require(N > 0, "N must be positive")
    J, H = abs(Jsigned), abs(Hsigned)
    require(J <= N, "|J| > N")
    hm = h_max(N, J)
    require(H <= hm, "%s: |H| > h_max" % label)
    c1, c2, c3 = cubic_roots(N, J, H)
    m = parameter_m(c1, c2, c3)
    K = complete_k(m)
    T = period(c1, c3, K)
    P = pulsation_amplitude(N, c2, c3)
    dphi = precession_exact(N, J, H, c1, c2, c3, m)

    dq, Tq = quadrature_checks(N, J, H, c1, c2, c3)
    if dq is not None:
        e = rel_err(dq, dphi)
        note("dphi", e, label)
        require(e <= CHECK_TOL, "%s: dphi closed form %s vs quadrature %s"
                % (label, mpmath.nstr(dphi, 30), mpmath.nstr(dq, 30)))
    if Tq is not None and T is not None:
        e = rel_err(Tq, T)
        note("period", e, label)
        require(e <= CHECK_TOL, "%s: period closed form %s vs quadrature %s"
                % (label, mpmath.nstr(T, 30), mpmath.nstr(Tq, 30)))

    sgn = sign_factor(j, h)
    ep = precession_ep(N, J, H)
    appc = precession_appendix_c(N, J, H)
    note("appc_vs_exact", abs(appc - dphi), label)

    def signed(x):
        return None if x is None else sgn * x

    values = [
        hm, c1, c2, c3, m, K, P, T,
        signed(dphi), signed(ep),
        signed(precession_dgc(N, J, H)),
        signed(precession_alternative(N, J, H)),
        signed(precession_optimal(N, J, H)),
        signed(appc),
        pulsation_approx(N, J, H),
    ]
    return [label, repr(float(n)), repr(float(j)), repr(float(h))] + [fmt(v) for v in values]


# ---------------------------------------------------------------------------
# The states
# ---------------------------------------------------------------------------

def h_frac(n, j, f):
    """Nearest double to f * h_max(n, j); f given as a decimal string (exact)."""
    return nearest_double(mpf(f) * h_max(exact(n), exact(j)))


def states():
    """(label, n, j, h) with n, j, h IEEE doubles."""
    out = []
    # N = 1 grid
    for js in ["0", "0.05", "0.1", "0.25", "0.5", "0.75", "0.9", "0.99"]:
        for fs in ["0", "0.1", "0.3", "0.5", "0.7", "0.9", "0.99"]:
            out.append(("grid_j%s_h%s" % (js, fs), 1.0, float(js), h_frac(1.0, float(js), fs)))
    # edges within 1e-6 (relative) of every edge of the accessible domain
    for js in ["0.1", "0.5", "0.9"]:
        j = float(js)
        out.append(("edge_hmax_rel1e-6_j%s" % js, 1.0, j, h_frac(1.0, j, "0.999999")))
        out.append(("edge_h0_rel1e-6_j%s" % js, 1.0, j, h_frac(1.0, j, "1e-6")))
    out.append(("edge_h0_rel1e-12_j0.5", 1.0, 0.5, h_frac(1.0, 0.5, "1e-12")))
    out.append(("edge_h0_rel1e-30_j0.5", 1.0, 0.5, h_frac(1.0, 0.5, "1e-30")))
    for fs, tag in [("0.5", "h0.5"), ("1e-6", "h0_rel1e-6"), ("0.999999", "hmax_rel1e-6")]:
        out.append(("edge_j0_rel1e-6_%s" % tag, 1.0, 1e-6, h_frac(1.0, 1e-6, fs)))
    j_near1 = nearest_double(1 - mpf("1e-6"))
    for fs, tag in [("0", "h0"), ("0.5", "h0.5"), ("0.999999", "hmax_rel1e-6")]:
        out.append(("edge_j1_rel1e-6_%s" % tag, 1.0, j_near1, h_frac(1.0, j_near1, fs)))
    out.append(("edge_near_homoclinic_j1e-12_h1e-12", 1.0, 1e-12, h_frac(1.0, 1e-12, "1e-12")))
    # exact edges
    out.append(("exact_h0_j0.3", 1.0, 0.3, 0.0))
    out.append(("exact_h0_j0.7", 1.0, 0.7, 0.0))
    out.append(("exact_conical_j1", 1.0, 1.0, 0.0))
    out.append(("exact_homoclinic", 1.0, 0.0, 0.0))
    for js in ["0", "0.2", "0.6"]:
        j = float(js)
        out.append(("exact_hmax_double_j%s" % js, 1.0, j, largest_double_le(h_max(mpf(1), exact(j)))))
    # signs
    for sj, sh, tag in [(1, 1, "jpos_hpos"), (-1, 1, "jneg_hpos"),
                        (1, -1, "jpos_hneg"), (-1, -1, "jneg_hneg")]:
        out.append(("sign_%s" % tag, 1.0, sj * 0.4, sh * h_frac(1.0, 0.4, "0.3")))
    out.append(("sign_jneg0.8_h0.5", 1.0, -0.8, h_frac(1.0, 0.8, "0.5")))
    # scaling
    for ns in ["4", "0.01", "1e6", "2.5"]:
        n = float(ns)
        j = nearest_double(mpf("0.35") * exact(n))
        out.append(("scale_n%s_j0.35n_h0.45" % ns, n, j, h_frac(n, j, "0.45")))
    n = 4.0
    j = nearest_double(mpf("0.6") * exact(n))
    out.append(("scale_n4_jneg0.6n_hneg0.2", n, -j, -h_frac(n, j, "0.2")))
    return out


# ---------------------------------------------------------------------------

def render():
    lines = [",".join(COLUMNS)]
    for label, n, j, h in states():
        lines.append(",".join(compute_row(label, n, j, h)))
    return "\n".join(lines) + "\n"


def main(argv):
    check = "--check" in argv[1:]
    text = render()
    print("worst relative |quad-closed|/|closed|: dphi %s (%s), period %s (%s)" % (
        mpmath.nstr(STATS["dphi"][0], 3), STATS["dphi"][1],
        mpmath.nstr(STATS["period"][0], 3), STATS["period"][1]))
    print("max |appendix_c - exact dphi| = %s rad (%s)" % (
        mpmath.nstr(STATS["appc_vs_exact"][0], 3), STATS["appc_vs_exact"][1]))
    return write_or_check(CSV_PATH, text, check)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
