"""The 40 000-state envelope grid of `benches/solver.rs` ("envelope grid 200 x 200,
one core") computed by vectorised NumPy/SciPy: roots of Phi, P, T, Delta phi by
eq. (dphi) with scipy.special.elliprf/elliprj, and the approximations (the same
function as the map peer, without the map's summary and alpha search).
NumPy's elementwise kernels run on one core, like the Rust loop it is compared with.

    .venv/bin/python benches/peer/envelope_peer.py [--json]
"""
import argparse
import json

import numpy as np

from map_peer import best_of, envelope_grid


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true", help="one JSON line for scripts/bench.sh")
    args = ap.parse_args()
    seconds, result = best_of(envelope_grid, repeat=9)
    dphi = result[3]
    if args.json:
        print(json.dumps({"peer": "envelope_grid", "ms": seconds * 1e3, "states": int(dphi.size)}))
    else:
        print("numpy/scipy envelope grid, %d states: %.2f ms (best of 9); mean dphi %.12f"
              % (dphi.size, seconds * 1e3, float(np.mean(dphi))))


if __name__ == "__main__":
    main()
