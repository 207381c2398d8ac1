"""The 200 x 200 map of /map computed by vectorised NumPy/SciPy, the peer of
`benches/solver.rs` (`map 200 x 200`) and of `GET /map?nj=200&nh=200`.

Same grid and formulas: roots of Phi by the trigonometric form of the cubic,
Delta phi by eq. (dphi) with scipy.special.elliprf/elliprj, the approximations
(DulCush, Altform, Optform, delphiEP, Appendix C, Papprox), their errors and
where each is worst, and the best alpha by a golden-section search of the
optimal formula's largest error.

    python3 -m venv .venv && .venv/bin/pip install -r benches/peer/requirements.txt
    .venv/bin/python benches/peer/map_peer.py [--url http://127.0.0.1:8080]
"""
import argparse
import json
import math
import time
import urllib.request

import numpy as np
from scipy.special import elliprf, elliprj

NJ = NH = 200
ALPHA = 0.458


def h_max(n, j):
    s = np.sqrt(n * n + 3 * j * j)
    return 0.25 * (n - j) * (n + j) * np.sqrt(2 * (n + j + s) * (n - j + s) / (2 * n + s) ** 3)


def envelope_grid(n=1.0):
    """The 200 x 200 grid's envelopes: roots, P, T, exact Delta phi, the approximations."""
    j = n * (np.arange(NJ) + 1) / (NJ + 1)
    u = np.arange(NH) / (NH - 1)
    J = np.repeat(j[:, None], NH, axis=1)
    H = u[None, :] * h_max(n, j)[:, None]
    npl, nmi = 0.5 * (n + J), 0.5 * (n - J)
    # Z^3 - n Z^2 + npl nmi Z - H^2: depressed cubic, trigonometric roots.
    a, b, c = -n, npl * nmi, -H * H
    p = b - a * a / 3
    q = 2 * a ** 3 / 27 - a * b / 3 + c
    r = np.sqrt(-p / 3)
    arg = np.clip(3 * q / (2 * p * r), -1, 1)
    theta = np.arccos(arg) / 3
    roots = np.stack([2 * r * np.cos(theta - 2 * np.pi * k / 3) - a / 3 for k in range(3)])
    roots.sort(axis=0)
    c3, c2, c1 = roots[0], roots[1], roots[2]
    d21, d13, d12 = c2 - c3, c1 - c3, c1 - c2
    m, mc = d21 / d13, d12 / d13
    K = elliprf(0, mc, 1)
    period = 2 * K / np.sqrt(d13)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.zeros_like(J)
        for side, big in ((npl, True), (nmi, False)):
            to_c3 = side - c3
            lam = H / (np.sqrt(d13) * to_c3)
            g2 = d21 / to_c3
            nc = (side - c2) / to_c3
            pi = K + g2 / 3 * elliprj(0, mc, 1, nc)
            out += (-1 if big else 1) * np.where(H > 0, lam * pi, 0.0)
        dphi = np.where(H > 0, out, np.pi / 2)
    P = 2 * d21 / n
    s8h = 2 * math.sqrt(2) * H
    dgc = np.arctan2(np.sqrt(n) * J, s8h)
    alt = np.arctan2(J * np.sqrt(n + J), s8h)
    opt = np.arctan2(J * np.sqrt(n + ALPHA * J), s8h)
    s = np.sqrt(n * n + 3 * J * J)
    with np.errstate(divide="ignore", invalid="ignore"):
        ep = np.where(H > 0, np.pi / 3 * J / s8h * 3 * (n - J) * (n + J) / (2 * n + s) / np.sqrt(s), np.nan)
    # Appendix C in the service's closed real form.
    root_n3j = np.sqrt(n + 3 * J)
    first = 0.25 * (2 * np.arctan2(J * (n + J), s8h * root_n3j) + np.pi)
    cc = J * (5 * J + n) / (2 * math.sqrt(2) * root_n3j)
    uu = J ** 3 - H * H
    rr = np.sqrt(np.abs(uu))
    with np.errstate(divide="ignore", invalid="ignore"):
        second = np.where(uu > 0, H * np.arctanh(rr / cc) / (2 * rr),
                          np.where(uu < 0, H * np.arctan2(rr, cc) / (2 * rr), H / (2 * cc)))
    appendix_c = first - np.where(H > 0, second, 0.0)
    z0 = 0.5 * (n + ALPHA * J)
    p_approx = 1 - np.hypot(J / n, 2 * H / (n * np.sqrt(z0)))
    return J, H, s8h, dphi, P, period, p_approx, {"dgc": dgc, "alternative": alt, "optimal": opt,
                                                   "ep": ep, "appendix_c": appendix_c}


def grid_map(n=1.0):
    J, H, s8h, dphi, P, period, p_approx, approx = envelope_grid(n)
    dgc, alt, opt, ep, appendix_c = (approx[k] for k in ("dgc", "alternative", "optimal", "ep", "appendix_c"))
    errors = {k: np.degrees(v - dphi) for k, v in (("dgc", dgc), ("alternative", alt), ("optimal", opt),
                                                    ("ep", ep), ("appendix_c", appendix_c))}
    errors["p_approx"] = p_approx - P
    # Where each approximation is worst (the service's summary).
    worst = {k: np.unravel_index(np.nanargmax(np.abs(v)), v.shape) for k, v in errors.items()}

    def max_err(alpha):
        return np.max(np.abs(np.arctan2(J * np.sqrt(n + alpha * J), s8h) - dphi))

    lo, hi = 0.0, 1.0
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = max_err(x1), max_err(x2)
    while hi - lo > 1e-5:
        if f1 <= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = max_err(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = max_err(x2)
    best = 0.5 * (lo + hi)
    return dphi, P, period, errors, worst, best


def best_of(f, repeat=7):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - t)
    return min(times), result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", default=None, help="also time GET /map on a running service")
    args = ap.parse_args()
    t_np, (dphi, P, period, errors, worst, best) = best_of(grid_map)
    print("numpy/scipy peer, 200 x 200 map: %.1f ms (best of 7); max |DGC error| %.3f deg, "
          "max |Appendix C error| %.3f deg, best alpha %.4f"
          % (t_np * 1e3, np.nanmax(np.abs(errors["dgc"])), np.nanmax(np.abs(errors["appendix_c"])), best))
    if args.url:
        url = args.url.rstrip("/") + "/map?n=1&nj=200&nh=200"

        def fetch():
            with urllib.request.urlopen(url) as r:
                return r.read()

        t_http, raw = best_of(fetch)
        t_decode, body = best_of(lambda: json.loads(raw))
        print("service GET /map round trip (bytes received): %.1f ms (best of 7); numpy/service = %.2f"
              % (t_http * 1e3, t_np / t_http))
        print("  + Python's json.loads of the %.1f MB body: %.1f ms" % (len(raw) / 1e6, t_decode * 1e3))
        print("service best alpha %.4f" % body["summary"]["best_alpha"]["alpha"])


if __name__ == "__main__":
    main()
