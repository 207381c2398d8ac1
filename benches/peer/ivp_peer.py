"""The three-wave equations i A' = B* C, i B' = C A*, i C' = A B integrated by
scipy's solve_ivp(DOP853) at rtol = atol = 1e-12 over 10 pulsation periods with
100 output samples: the peer of `benches/trajectory.rs` ("three-wave DOP853,
10 periods", 100 samples). Same state: (N, J, H) = (1, 0.3, 0.5 h_max), started
at the paper's turning point |C(0)|^2 = C2^2 with real phases.

    .venv/bin/python benches/peer/ivp_peer.py [--json]
"""
import argparse
import json
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.special import ellipk

from map_peer import best_of, h_max


def initial_state(n=1.0, j=0.3, frac=0.5):
    h = frac * float(h_max(n, j))
    npl, nmi = 0.5 * (n + j), 0.5 * (n - j)
    # Z (Z - N+) (Z - N-) - H^2 = Z^3 - n Z^2 + N+ N- Z - H^2
    c3, c2, c1 = np.sort(np.roots([1.0, -n, npl * nmi, -h * h]).real)
    period = 2 * ellipk((c2 - c3) / (c1 - c3)) / math.sqrt(c1 - c3)
    a, b, c = math.sqrt(npl - c2), math.sqrt(nmi - c2), math.sqrt(c2)
    return np.array([a, 0.0, b, 0.0, c, 0.0]), period


def rhs(_t, y):
    a, b, c = complex(y[0], y[1]), complex(y[2], y[3]), complex(y[4], y[5])
    da, db, dc = -1j * b.conjugate() * c, -1j * c * a.conjugate(), -1j * a * b
    return [da.real, da.imag, db.real, db.imag, dc.real, dc.imag]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true", help="one JSON line for scripts/bench.sh")
    args = ap.parse_args()
    y0, period = initial_state()
    t_end = 10 * period
    t_eval = np.linspace(0.0, t_end, 100)

    def run():
        return solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t_eval)

    seconds, sol = best_of(run, repeat=5)
    y = sol.y[:, -1]
    n_end = y[0] ** 2 + y[1] ** 2 + y[2] ** 2 + y[3] ** 2 + 2 * (y[4] ** 2 + y[5] ** 2)
    if args.json:
        print(json.dumps({"peer": "solve_ivp_dop853", "ms": seconds * 1e3, "n_drift": abs(n_end - 1.0),
                          "rhs_evaluations": int(sol.nfev)}))
    else:
        print("scipy solve_ivp(DOP853), 10 periods, 100 samples: %.2f ms (best of 5), %d evaluations, N drift %.1e"
              % (seconds * 1e3, sol.nfev, abs(n_end - 1.0)))


if __name__ == "__main__":
    main()
