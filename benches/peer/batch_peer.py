"""Many envelopes at once: the NumPy/SciPy peer of `POST /envelopes`, and the round
trips of `POST /envelopes` and `GET /map` in Arrow and in JSON.

`envelope_core(n, J, H)` computes, for arrays of states anywhere in the accessible
domain (either sign of J and H), only the core fields: the roots C1^2 >= C2^2 >= C3^2
of Phi, P, the period, the exact Delta phi by eq. (dphi) (scipy.special.elliprf /
elliprj, the same formulas and order of operations as `map_peer.envelope_grid`,
which is left as it is; on its grid the two agree bit for bit, checked at start)
with the sign convention Delta phi(-J,H) = Delta phi(J,-H) = -Delta phi(J,H), and
the regime of Fig. QED by the service's comparisons (relative 1e-10).

    python3 -m venv .venv && .venv/bin/pip install -r benches/peer/requirements.txt
    .venv/bin/python benches/peer/batch_peer.py                        # the peer alone
    .venv/bin/python benches/peer/batch_peer.py --url http://127.0.0.1:8080 [--json]
    .venv/bin/python benches/peer/batch_peer.py --url http://127.0.0.1:8080 --sizes [--encoding json] [--json]

Timings, each the best of 7 (inputs and request bodies built once, outside):
- peer_core_40k_ms: `envelope_core` on the 200 x 200 grid of map_peer;
- peer_core_100k_ms: `envelope_core` on the 100 000 states sent to the service, the
  400 x 250 grid j = (i+1)/401, h = k/249 h_max(1, j), row-major (all h of one j, then
  the next j);
- envelopes_arrow_ms: POST /envelopes of those states as an Arrow IPC stream with
  `Accept: application/vnd.apache.arrow.stream`: request + the whole answer read
  into a pyarrow table;
- envelopes_json_ms: the same as JSON in and out: request + json.loads;
- envelopes_json_3_ms: JSON in and out with the three fields p, period, precession_rad
  (MAP_FIELDS), the body encoded once beforehand: request + json.loads;
- map_peer_ms: `map_peer.grid_map` (200 x 200, with the approximations and alpha);
- map_arrow_ms, map_json_ms: GET /map?n=1&nj=200&nh=200 in Arrow (request + table)
  and in JSON (request + json.loads).
- map_arrow_3_ms: the same map in Arrow with fields=precession_rad,p,period (MAP_FIELDS),
  against peer_core_40k_ms (the peer's roots, P, T, Delta phi and regime on that grid:
  the three fields and a little more).
The service is asked for the peer's fields (CORE_FIELDS). `--sizes` times batches of
1e3, 1e4, 1e5 and 1e6 states of the fields SWEEP_FIELDS (the grid with 250 h per j;
best of 3, of 2 for 1e6) in Arrow, or with `--encoding json` in JSON (the body
encoded beforehand; request + json.loads), and reports ms and ns per state, for the
tables of cost growth (scripts/bench.sh, scripts/scaling.sh).
"""
import argparse
import io
import json
import math
import time
import urllib.error
import urllib.request

import numpy as np
import pyarrow as pa
import pyarrow.ipc
from scipy.special import elliprf, elliprj

import map_peer
from map_peer import best_of, grid_map, h_max

ARROW = "application/vnd.apache.arrow.stream"
CORE_FIELDS = ["c1_sq", "c2_sq", "c3_sq", "p", "period", "precession_rad", "regime"]
# The batch-size sweep asks for the service's default columns (what a caller
# gets without `fields`): a million of them fit the default response budget.
SWEEP_FIELDS = ["p", "period", "precession_rad", "regime"]
MAP_FIELDS = ["precession_rad", "p", "period"]
REGIME_REL_TOL = 1e-10
REGIMES = ("homoclinic", "conical", "cup", "cap", "planar", "elliptic_parabolic", "pulsating")
BATCH_NJ, BATCH_NH = 400, 250
SIZES = (1_000, 10_000, 100_000, 1_000_000)
# The per-request floor: a batch this small costs what any request costs.
FLOOR_STATES = 10


def envelope_core(n, J, H):
    """Roots, P, period, exact Delta phi and regime code (index into REGIMES) of the
    states (n, J, H), arrays of one shape (n may be a scalar). The homoclinic point
    has an infinite period (the service: null)."""
    n = np.asarray(n, dtype=float)
    J, H = np.asarray(J, dtype=float), np.asarray(H, dtype=float)
    aj, ah = np.abs(J), np.abs(H)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        npl, nmi = 0.5 * (n + aj), 0.5 * (n - aj)
        # Z^3 - n Z^2 + npl nmi Z - H^2: depressed cubic, trigonometric roots.
        a, b, c = -n, npl * nmi, -ah * ah
        p = b - a * a / 3
        q = 2 * a ** 3 / 27 - a * b / 3 + c
        r = np.sqrt(-p / 3)
        arg = np.clip(3 * q / (2 * p * r), -1, 1)
        theta = np.arccos(arg) / 3
        roots = np.stack([2 * r * np.cos(theta - 2 * np.pi * k / 3) - a / 3 for k in range(3)])
        roots.sort(axis=0)
        c3, c2, c1 = roots[0], roots[1], roots[2]
        d21, d13, d12 = c2 - c3, c1 - c3, c1 - c2
        mc = d12 / d13
        K = elliprf(0, mc, 1)
        period = 2 * K / np.sqrt(d13)
        out = np.zeros_like(ah)
        for side, big in ((npl, True), (nmi, False)):
            to_c3 = side - c3
            lam = ah / (np.sqrt(d13) * to_c3)
            g2 = d21 / to_c3
            nc = (side - c2) / to_c3
            pi = K + g2 / 3 * elliprj(0, mc, 1, nc)
            out += (-1 if big else 1) * np.where(ah > 0, lam * pi, 0.0)
        dphi = np.where(ah > 0, out, np.pi / 2) * np.where(ah > 0, np.sign(J) * np.sign(H), np.sign(J))
        P = 2 * d21 / n
        # Regime (Fig. QED), as Regime::classify.
        edge = h_max(n, aj)
        h00 = n * np.sqrt(n) / math.sqrt(54)
        j_zero = aj <= REGIME_REL_TOL * n
        h_edge = edge - ah <= REGIME_REL_TOL * edge
        regime = np.select(
            [j_zero & (ah <= REGIME_REL_TOL * h00), n - aj <= REGIME_REL_TOL * n,
             j_zero & h_edge & (H > 0), j_zero & h_edge, j_zero, h_edge],
            [0, 1, 2, 3, 4, 5], 6).astype(np.int8)
    return {"c1_sq": c1, "c2_sq": c2, "c3_sq": c3, "p": P, "period": period, "precession_rad": dphi,
            "regime": regime}


def grid_states(nj, nh, n=1.0):
    """The map's grid, row-major: j_i = n (i+1)/(nj+1), h_ik = u_k h_max(n, j_i), u_k = k/(nh-1)."""
    j = n * (np.arange(nj) + 1) / (nj + 1)
    u = np.arange(nh) / (nh - 1)
    J = np.repeat(j[:, None], nh, axis=1)
    H = u[None, :] * service_h_max(n, j)[:, None]
    return np.full(J.size, n), J.ravel(), H.ravel()


def service_h_max(n, j):
    """h_max in the service's order of operations (src/solver/state.rs), so that the edge
    h = h_max sent is the service's own."""
    j = np.abs(j)
    s = np.sqrt(n * n + 3.0 * j * j)
    two_n_s = 2.0 * n + s
    return 0.25 * (n - j) * (n + j) * np.sqrt(2.0 * (n + j + s) * (n - j + s) / (two_n_s * two_n_s * two_n_s))


def check_against_map_peer():
    """envelope_core on map_peer's grid gives envelope_grid's P, period and Delta phi, bit for bit."""
    J, H, _s8h, dphi, P, period, _p_approx, _approx = map_peer.envelope_grid()
    core = envelope_core(1.0, J, H)
    for name, want in (("precession_rad", dphi), ("p", P), ("period", period)):
        if not np.array_equal(core[name], want):
            raise SystemExit("batch_peer: envelope_core differs from map_peer.envelope_grid in %s" % name)
    return J, H


# --- HTTP -------------------------------------------------------------------

class ServiceError(Exception):
    pass


def request(url, body=None, headers=None, method=None):
    req = urllib.request.Request(url, data=body, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(req, timeout=600) as r:
            return r.read()
    except urllib.error.HTTPError as e:
        raise ServiceError("%s %s: HTTP %d %s" % (method or "GET", url, e.code, e.read()[:400].decode("utf-8", "replace")))


def arrow_body(n, J, H):
    table = pa.table({"n": pa.array(n, pa.float64()), "j": pa.array(J, pa.float64()), "h": pa.array(H, pa.float64())})
    sink = io.BytesIO()
    with pa.ipc.new_stream(sink, table.schema) as w:
        w.write_table(table, max_chunksize=65536)
    return sink.getvalue()


def envelopes_arrow(base, body, fields=CORE_FIELDS):
    url = base + "/envelopes?fields=" + ",".join(fields)
    headers = {"Content-Type": ARROW, "Accept": ARROW}
    return lambda: pa.ipc.open_stream(request(url, body, headers, "POST")).read_all()


def envelopes_json(base, n, J, H, fields=CORE_FIELDS):
    body = json.dumps({"n": n.tolist(), "j": J.tolist(), "h": H.tolist(), "fields": fields}).encode()
    headers = {"Content-Type": "application/json", "Accept": "application/json"}
    return lambda: json.loads(request(base + "/envelopes", body, headers, "POST"))


def compare(core, table):
    """Largest differences between the peer and the service's Arrow answer."""
    out = {}
    for name in ("p", "period", "precession_rad"):
        svc = table.column(name).to_numpy(zero_copy_only=False).astype(float)  # null -> NaN
        mine = np.where(np.isfinite(core[name]), core[name], np.nan)
        both = np.isfinite(svc) & np.isfinite(mine)
        out[name] = float(np.max(np.abs(svc[both] - mine[both]) / np.maximum(1.0, np.abs(svc[both])))) if both.any() else None
    regimes = np.array(REGIMES)[core["regime"]]
    out["regime_disagree"] = int(np.sum(regimes != np.array(table.column("regime").to_pylist(), dtype=object)))
    out["failed"] = table.schema.metadata.get(b"failed", b"?").decode() if table.schema.metadata else "?"
    return out


def run_main(args):
    J40, H40 = check_against_map_peer()
    n, J, H = grid_states(BATCH_NJ, BATCH_NH)
    res = {k: None for k in ("peer_core_40k_ms", "peer_core_100k_ms", "envelopes_arrow_ms", "envelopes_json_ms",
                             "map_peer_ms", "map_arrow_ms", "map_json_ms", "map_arrow_3_ms",
                             "envelopes_json_3_ms")}
    t, _ = best_of(lambda: envelope_core(1.0, J40, H40))
    res["peer_core_40k_ms"] = t * 1e3
    t, core = best_of(lambda: envelope_core(n, J, H))
    res["peer_core_100k_ms"] = t * 1e3
    t, _ = best_of(grid_map)
    res["map_peer_ms"] = t * 1e3
    diff = None
    if args.url:
        base = args.url.rstrip("/")
        t, table = best_of(envelopes_arrow(base, arrow_body(n, J, H)))
        if table.num_rows != n.size:
            raise SystemExit("batch_peer: POST /envelopes (Arrow) answered %d rows for %d" % (table.num_rows, n.size))
        res["envelopes_arrow_ms"] = t * 1e3
        diff = compare(core, table)
        t, ans = best_of(envelopes_json(base, n, J, H))
        if ans.get("rows") != n.size:
            raise SystemExit("batch_peer: POST /envelopes (JSON) answered %r rows for %d" % (ans.get("rows"), n.size))
        res["envelopes_json_ms"] = t * 1e3
        del ans
        t, ans = best_of(envelopes_json(base, n, J, H, fields=MAP_FIELDS))
        if ans.get("rows") != n.size or sorted(ans["columns"]) != sorted(MAP_FIELDS + ["error", "error_detail"]):
            raise SystemExit("batch_peer: POST /envelopes (JSON, 3 fields) answered %r" % sorted(ans))
        res["envelopes_json_3_ms"] = t * 1e3
        del ans
        url = base + "/map?n=1&nj=200&nh=200"
        t, mt = best_of(lambda: pa.ipc.open_stream(request(url, None, {"Accept": ARROW})).read_all())
        if mt.num_rows != 40_000:
            raise SystemExit("batch_peer: GET /map (Arrow) answered %d rows" % mt.num_rows)
        res["map_arrow_ms"] = t * 1e3
        t, _ = best_of(lambda: json.loads(request(url, None, {"Accept": "application/json"})))
        res["map_json_ms"] = t * 1e3
        url3 = url + "&fields=" + ",".join(MAP_FIELDS)
        t, mt = best_of(lambda: pa.ipc.open_stream(request(url3, None, {"Accept": ARROW})).read_all())
        if mt.num_rows != 40_000 or mt.column_names != ["j", "u", "h"] + MAP_FIELDS:
            raise SystemExit("batch_peer: GET /map?fields=... (Arrow) answered %r" % mt.column_names)
        res["map_arrow_3_ms"] = t * 1e3
    if args.json:
        print(json.dumps(res))
        return

    def ms(key):
        return "%9.1f ms" % res[key] if res[key] is not None else "        --"

    def ratio(a, b):
        return "%6.2f" % (res[a] / res[b]) if res[a] is not None and res[b] else "    --"

    print("best of 7; the service asked for fields %s" % ",".join(CORE_FIELDS))
    print("%-34s %s" % ("numpy/scipy core, 200 x 200 (40k)", ms("peer_core_40k_ms")))
    print("%-34s %s" % ("numpy/scipy core, 400 x 250 (100k)", ms("peer_core_100k_ms")))
    print("%-34s %s   peer/Arrow %s" % ("POST /envelopes 100k, Arrow", ms("envelopes_arrow_ms"),
                                          ratio("peer_core_100k_ms", "envelopes_arrow_ms")))
    print("%-34s %s   JSON/Arrow %s" % ("POST /envelopes 100k, JSON", ms("envelopes_json_ms"),
                                          ratio("envelopes_json_ms", "envelopes_arrow_ms")))
    print("%-34s %s   peer/JSON %s" % ("POST /envelopes 100k, 3 fields, JSON", ms("envelopes_json_3_ms"),
                                         ratio("peer_core_100k_ms", "envelopes_json_3_ms")))
    print("%-34s %s" % ("map_peer.grid_map 200 x 200", ms("map_peer_ms")))
    print("%-34s %s   peer/Arrow %s" % ("GET /map 200 x 200, Arrow", ms("map_arrow_ms"),
                                          ratio("map_peer_ms", "map_arrow_ms")))
    print("%-34s %s   JSON/Arrow %s" % ("GET /map 200 x 200, JSON", ms("map_json_ms"),
                                          ratio("map_json_ms", "map_arrow_ms")))
    print("%-34s %s   peer/Arrow %s" % ("GET /map 200 x 200, 3 fields, Arrow", ms("map_arrow_3_ms"),
                                          ratio("peer_core_40k_ms", "map_arrow_3_ms")))
    if diff:
        print("peer vs service (largest relative difference): p %.1e, period %.1e, precession_rad %.1e; "
              "regime differs on %d states; the service failed %s states"
              % (diff["p"] or 0, diff["period"] or 0, diff["precession_rad"] or 0, diff["regime_disagree"],
                 diff["failed"]))


def run_sizes(args):
    if not args.url:
        raise SystemExit("batch_peer: --sizes needs --url")
    base = args.url.rstrip("/")
    rows = []
    for size in ((FLOOR_STATES,) if args.floor else ()) + SIZES:
        n, J, H = grid_states(size // BATCH_NH, BATCH_NH) if size >= BATCH_NH else grid_states(1, size)
        if args.encoding == "arrow":
            body = arrow_body(n, J, H)
            call = envelopes_arrow(base, body, SWEEP_FIELDS)
            body_bytes = len(body)
        else:
            call = envelopes_json(base, n, J, H, SWEEP_FIELDS)
            body_bytes = None
        try:
            t, table = best_of(call, repeat=2 if size >= 1_000_000 else 3)
        except ServiceError as e:
            rows.append({"states": size, "ms": None, "ns_per_state": None, "refused": str(e)})
            continue
        answered = table.num_rows if args.encoding == "arrow" else table["rows"]
        if answered != size:
            raise SystemExit("batch_peer: POST /envelopes answered %d rows for %d" % (answered, size))
        del table
        rows.append({"states": size, "ms": t * 1e3, "ns_per_state": t * 1e9 / size, "request_bytes": body_bytes})
    if args.json:
        print(json.dumps({"envelopes_%s_sizes" % args.encoding: rows}))
        return
    print("POST /envelopes, %s in and out, fields %s (best of 3; 1e6 best of 2)" % (args.encoding, ",".join(SWEEP_FIELDS)))
    print("%10s %12s %12s" % ("states", "ms", "ns/state"))
    for r in rows:
        if r["ms"] is None:
            print("%10d   refused: %s" % (r["states"], r["refused"]))
        else:
            print("%10d %12.1f %12.1f" % (r["states"], r["ms"], r["ns_per_state"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", default=None, help="also time POST /envelopes and GET /map on a running service")
    ap.add_argument("--json", action="store_true", help="one JSON line for scripts/bench.sh")
    ap.add_argument("--sizes", action="store_true", help="only the batch-size sweep 1e3 .. 1e6 (needs --url)")
    ap.add_argument("--encoding", choices=("arrow", "json"), default="arrow",
                    help="--sizes: the body and answer encoding (JSON: the round trip includes json.loads, not json.dumps)")
    ap.add_argument("--floor", action="store_true", help="--sizes: also a batch of %d states (the per-request floor)" % FLOOR_STATES)
    args = ap.parse_args()
    try:
        run_sizes(args) if args.sizes else run_main(args)
    except ServiceError as e:
        raise SystemExit("batch_peer: %s" % e)


if __name__ == "__main__":
    main()
