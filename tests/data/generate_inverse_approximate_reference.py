#!/usr/bin/env python3
"""Independent high-precision reference table for the approximate inverse.

Paper: Lynch & Houghton, "Pulsation and precession of the resonant swinging
spring" (/work/shared/paper/lynch-houghton-swinging-spring.tex), eq.
(InverseJH):

    J = N (1 - P) sin(dphi),   H = sqrt(Z0)/2 N (1 - P) cos(dphi),
    Z0 = (N + alpha |J|)/2,

and whether the state lies inside the accessible domain, H <= h_max(N, J)
with h_max = sqrt(Phi0(Zmax)), Zmax = (2N - sqrt(N^2+3J^2))/6 (C0sq).

Writes tests/data/inverse_approximate_reference.csv (deterministic,
byte-identical on rerun).  With --check the table is regenerated in memory and
compared with the committed file; the script exits non-zero on any difference.

Only mpmath is used.  The inputs (N, P, dphi in radians, alpha) are IEEE
doubles, written with Python repr and converted to mpf exactly; everything is
evaluated with mp.dps = 60.  Rows whose H lies within 1e-6 (relative) of
h_max are left out: there the service's acceptance within rounding of the edge
decides, which is not what this table is for; so are targets with P = 1 and
a precession, which are not targets at all (P = 1 only with dphi = 0).
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table_io import write_or_check  # noqa: E402
from mpmath import mp, mpf, nstr, sqrt, sin, cos  # noqa: E402

WORKING_DPS = 60
OUTPUT_DIGITS = 25
EDGE_MARGIN = mpf("1e-6")

mp.dps = WORKING_DPS

HERE = os.path.dirname(os.path.abspath(__file__))
CSV_PATH = os.path.join(HERE, "inverse_approximate_reference.csv")
COLUMNS = ["label", "n", "p", "precession_rad", "alpha", "j", "h", "h_max", "inside"]

SCALES = [1.0, 0.01, 37.0, 1e-6, 2.5e6]
PULSATIONS = [0.05, 0.3, 0.6, 0.9, 0.99, 1.0]
DEGREES = [-75.0, -30.0, 0.0, 1.0, 10.0, 30.0, 45.0, 60.0, 89.0, 90.0]
ALPHAS = [0.458, 0.0, 1.0, 0.25]


def h_max(n, j):
    """sqrt(Phi0(Zmax)), eq. (C0sq), at |J|."""
    j = abs(j)
    zmax = (2 * n - sqrt(n * n + 3 * j * j)) / 6
    phi0 = zmax * (zmax - (n + j) / 2) * (zmax - (n - j) / 2)
    return sqrt(max(phi0, mpf(0)))


def row(label, n, p, dphi, alpha):
    N, P, D, A = mpf(n), mpf(p), mpf(dphi), mpf(alpha)
    j = N * (1 - P) * sin(D)
    z0 = (N + A * abs(j)) / 2
    h = sqrt(z0) / 2 * N * (1 - P) * cos(D)
    edge = h_max(N, j)
    if edge > 0 and abs(h - edge) <= EDGE_MARGIN * edge:
        return None
    inside = h <= edge
    cells = [label, repr(n), repr(p), repr(dphi), repr(alpha)]
    cells += [nstr(x, OUTPUT_DIGITS) for x in (j, h, edge)]
    cells.append("1" if inside else "0")
    return ",".join(cells)


def table():
    lines = [",".join(COLUMNS)]
    k = 0
    for n in SCALES:
        for p in PULSATIONS:
            for deg in DEGREES:
                if p == 1.0 and deg != 0.0:
                    continue  # P = 1 comes only with zero precession
                alpha = ALPHAS[k % len(ALPHAS)]
                k += 1
                dphi = math.radians(deg)
                line = row("inv%03d" % k, n, p, dphi, alpha)
                if line is not None:
                    lines.append(line)
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(write_or_check(CSV_PATH, table(), "--check" in sys.argv[1:]))
