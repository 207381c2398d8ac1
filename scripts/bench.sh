#!/usr/bin/env bash
# Performance in one run: criterion benchmarks, the NumPy/SciPy peers, HTTP load
# with wrk against a release build, and the service's peak memory; prints a table
# of the numbers and ratios against the targets of BENCHMARKS.md.
#
#     bash scripts/bench.sh            # about 7 minutes on the 2-core VM (scaling.sh included)
#     DURATION=10 bash scripts/bench.sh  # seconds per wrk run (default 5)
#
# Needs: the Rust toolchain, python3 (a venv with benches/peer/requirements.txt is
# made under target/bench-venv), wrk (installed with apt-get when missing, as root).
# Loopback only; the service binds port 0 (scripts/start_service.sh), its logs in
# the results (the last lines printed on a failure). Not part of CI (no timed
# tests); CI compiles the benches only.
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION="${DURATION:-5}"
CONNECTIONS="${CONNECTIONS:-64}"
results="$(mktemp -d -t swinging-spring-bench.XXXXXX)"
say() { printf -- '-- %s\n' "$*" >&2; }

# ---- tools
# shellcheck source=scripts/load_tools.sh
source scripts/load_tools.sh
ensure_wrk
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ]; then
  say "python venv for the peers ($venv)"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r benches/peer/requirements.txt
fi

# ---- criterion: the solver's own numbers (median, ns)
criterion_median() { # group/function directory under target/criterion
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["median"]["point_estimate"])' \
    "target/criterion/$1/new/estimates.json"
}
say "cargo bench (solver, elliptic, trajectory)"
quick=(--warm-up-time 1 --measurement-time 3)
cargo bench -q --bench solver -- "${quick[@]}" >/dev/null
cargo bench -q --bench elliptic -- "${quick[@]}" "two ellip" >/dev/null
cargo bench -q --bench trajectory -- "${quick[@]}" >/dev/null
cargo bench -q --bench scaling -- --warm-up-time 1 --measurement-time 2 >/dev/null
envelope_ns=$(criterion_median "envelope (roots, P, T, dphi, approximations), per state")
jacobi_ns=$(criterion_median "dphi Jacobi form from roots (K + 2 lambda_Pi)")
ellippi_ns=$(criterion_median "two ellip__ellippi calls")
grid_ns=$(criterion_median "envelope grid 200 x 200, one core")
core_ns=$(criterion_median "envelope core fields grid 200 x 200, one core")
map_ns=$(criterion_median "map 200 x 200 (envelopes in parallel, errors, best alpha)")
dop_ns=$(criterion_median "three-wave DOP853, 10 periods/100 samples")
analytic_ns=$(criterion_median "three-wave analytic, 10 periods/10000 samples")

# ---- peers
say "NumPy/SciPy peers"
(cd benches/peer && "../../$venv/bin/python" envelope_peer.py --json) >"$results/envelope_peer.json"
(cd benches/peer && "../../$venv/bin/python" ivp_peer.py --json) >"$results/ivp_peer.json"
peer_ms() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["ms"])' "$1"; }
envelope_peer_ms=$(peer_ms "$results/envelope_peer.json")
ivp_peer_ms=$(peer_ms "$results/ivp_peer.json")

# ---- the service under load
say "cargo build --release"
cargo build -q --release
bin="$PWD/target/release/swinging-spring"
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
trap service_on_exit EXIT
start_service "$results/service.log"
pid=$service_pid
base=$service_base
curl -fsS "$base/healthz" >/dev/null
rss_kb() { awk '/VmRSS/ {print $2}' "/proc/$pid/status"; }
baseline_rss_kb=$(rss_kb)

load() { # name url -> results/name.txt (appends when run again)
  wrk -t2 -c"$CONNECTIONS" -d"${DURATION}s" --latency "$2" >>"$results/$1.txt"
}
say "wrk: /healthz and /precession alternately, ${CONNECTIONS} connections, ${DURATION}s each, 3 rounds"
for _ in 1 2 3; do
  load healthz "$base/healthz"
  load precession "$base/precession?n=1&j=0.3&h=0.05"
done
say "wrk: /envelope and a 200-sample /trajectory (POST via a Lua body)"
load envelope "$base/envelope?n=1&j=0.3&h=0.05"
cat >"$results/trajectory.lua" <<'LUA'
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 2, "samples": 200}'
LUA
wrk -t2 -c"$CONNECTIONS" -d"${DURATION}s" --latency -s "$results/trajectory.lua" "$base/trajectory" >"$results/trajectory.txt"
say "/map round trip vs the map peer"
(cd benches/peer && "../../$venv/bin/python" map_peer.py --url "$base") >"$results/map_peer.txt"
peak_rss_kb=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status")
end_rss_kb=$(rss_kb)
say "POST /envelopes (100 000 states, Arrow and JSON) and GET /map in Arrow vs the peers"
(cd benches/peer && "../../$venv/bin/python" batch_peer.py --url "$base" --json) >"$results/batch_peer.json"
say "POST /envelopes, Arrow, 1e3 .. 1e6 states (the limit); peak RSS of a service that only serves these"
stop_service
start_service "$results/service-batch.log"
pid=$service_pid
base=$service_base
curl -fsS "$base/healthz" >/dev/null
batch_baseline_kb=$(rss_kb)
(cd benches/peer && "../../$venv/bin/python" batch_peer.py --url "$base" --sizes --json) >"$results/batch_sizes.json"
batch_peak_kb=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status")

# ---- the table
python3 - "$results" <<PY
import re, sys, pathlib
r = pathlib.Path(sys.argv[1])
def wrk(name):
    text = (r / f"{name}.txt").read_text()
    rps = [float(x) for x in re.findall(r"Requests/sec:\s+([\d.]+)", text)]
    def ms(v, unit): return float(v) * {"us": 1e-3, "ms": 1.0, "s": 1e3}[unit]
    p99 = [ms(v, u) for v, u in re.findall(r"99%\s+([\d.]+)(us|ms|s)", text)]
    non2xx = sum(int(x) for x in re.findall(r"Non-2xx or 3xx responses:\s+(\d+)", text))
    errors = sum(int(x) for x in re.findall(r"Socket errors:.*?(\d+)", text))
    return rps, p99, non2xx
h_rps, h_p99, h_bad = wrk("healthz")
p_rps, p_p99, p_bad = wrk("precession")
e_rps, e_p99, e_bad = wrk("envelope")
t_rps, t_p99, t_bad = wrk("trajectory")
import json
b = json.loads((r / "batch_peer.json").read_text())
m = (r / "map_peer.txt").read_text()
peer_map = float(re.search(r"map: ([\d.]+) ms", m).group(1))
http_map = float(re.search(r"round trip \(bytes received\): ([\d.]+) ms", m).group(1))
rows = [
  ("full envelope per state (criterion)", f"{$envelope_ns:.0f} ns", "<= 1000 ns", $envelope_ns <= 1000),
  ("Jacobi-form dphi / two ellippi", f"{$jacobi_ns:.0f} / {$ellippi_ns:.0f} ns = {$jacobi_ns/$ellippi_ns:.2f}", "<= 1.5", $jacobi_ns/$ellippi_ns <= 1.5),
  ("three-wave DOP853, 10 periods (criterion)", f"{$dop_ns/1e3:.0f} us", "<= 200 us", $dop_ns <= 200e3),
  ("analytic trajectory per sample", f"{$analytic_ns/1e4:.0f} ns", "<= 1000 ns", $analytic_ns/1e4 <= 1000),
  ("40 000-state grid: NumPy/SciPy / ours (one core)", f"{$envelope_peer_ms:.1f} / {$grid_ns/1e6:.1f} ms = {$envelope_peer_ms/($grid_ns/1e6):.2f}x", ">= 3x", $envelope_peer_ms/($grid_ns/1e6) >= 3),
  ("envelope, core fields, per state (criterion, one core, validation included)", f"{$core_ns/4e4:.0f} ns", "<= 200 ns", $core_ns/4e4 <= 200),
  ("40 000 states, core fields: NumPy/SciPy / ours (one core)", f"{b['peer_core_40k_ms']:.1f} / {$core_ns/1e6:.1f} ms = {b['peer_core_40k_ms']/($core_ns/1e6):.2f}x", ">= 3x", b['peer_core_40k_ms']/($core_ns/1e6) >= 3),
  ("POST /envelopes 100 000 states, Arrow round trip vs peer in memory", f"{b['peer_core_100k_ms']:.1f} / {b['envelopes_arrow_ms']:.1f} ms = {b['peer_core_100k_ms']/b['envelopes_arrow_ms']:.2f}x", ">= 3x", b['peer_core_100k_ms']/b['envelopes_arrow_ms'] >= 3),
  ("POST /envelopes 100 000 states, JSON round trip vs peer in memory", f"{b['peer_core_100k_ms']:.1f} / {b['envelopes_json_ms']:.1f} ms = {b['peer_core_100k_ms']/b['envelopes_json_ms']:.2f}x", "(stated)", True),
  ("POST /envelopes 100 000 states, 3 fields, JSON round trip (request + json.loads)", f"{b['envelopes_json_3_ms']:.1f} ms (peer {b['peer_core_100k_ms']:.1f} ms: {b['peer_core_100k_ms']/b['envelopes_json_3_ms']:.2f}x)", "<= 120 ms", b['envelopes_json_3_ms'] <= 120),
  ("GET /map 200 x 200 in Arrow vs the map peer", f"{b['map_peer_ms']:.1f} / {b['map_arrow_ms']:.1f} ms = {b['map_peer_ms']/b['map_arrow_ms']:.2f}x", ">= 2x", b['map_peer_ms']/b['map_arrow_ms'] >= 2),
  ("GET /map 200 x 200, fields=precession_rad,p,period, Arrow round trip", f"{b['map_arrow_3_ms']:.1f} ms (peer core {b['peer_core_40k_ms']:.1f} ms: {b['peer_core_40k_ms']/b['map_arrow_3_ms']:.2f}x)", "<= 12 ms, >= 3x", b['map_arrow_3_ms'] <= 12 and b['peer_core_40k_ms']/b['map_arrow_3_ms'] >= 3),
  ("peak RSS, POST /envelopes up to 1e6 states (Arrow)", f"{$batch_peak_kb/1024:.1f} MB (baseline {$batch_baseline_kb/1024:.1f})", "<= 256 MiB (the Deployment's limit)", $batch_peak_kb/1024 <= 256),
  ("solve_ivp(DOP853) / ours, same trajectory", f"{$ivp_peer_ms:.1f} ms / {$dop_ns/1e3:.0f} us = {$ivp_peer_ms/($dop_ns/1e6):.0f}x", ">= 100x", $ivp_peer_ms/($dop_ns/1e6) >= 100),
  ("200 x 200 map compute (criterion, 2 threads)", f"{$map_ns/1e6:.1f} ms", "<= 20 ms", $map_ns/1e6 <= 20),
  ("/map round trip vs NumPy map peer", f"{peer_map:.1f} / {http_map:.1f} ms = {peer_map/http_map:.2f}x", ">= 2x", peer_map/http_map >= 2),
  ("GET /precession / GET /healthz throughput", f"{sum(p_rps)/len(p_rps):.0f} / {sum(h_rps)/len(h_rps):.0f} req/s = {sum(p_rps)/sum(h_rps):.2f}", ">= 0.5", sum(p_rps)/sum(h_rps) >= 0.5),
  ("GET /precession p99 at $CONNECTIONS connections", f"{max(p_p99):.2f} ms (worst of {len(p_p99)} runs)", "<= 5 ms", max(p_p99) <= 5),
  ("non-2xx responses (all wrk runs)", f"{h_bad + p_bad + e_bad + t_bad}", "0", h_bad + p_bad + e_bad + t_bad == 0),
  ("peak RSS of the service", f"{$peak_rss_kb/1024:.1f} MB (baseline {$baseline_rss_kb/1024:.1f}, end {$end_rss_kb/1024:.1f})", "<= 100 MB", $peak_rss_kb/1024 <= 100),
]
# The batch kernel on each path this CPU runs (criterion, one core, 40 000 states).
kernel = {}
for path in ("scalar", "avx2", "avx2-pairs", "avx512"):
    for what in ("core fields", "every field"):
        f = pathlib.Path(f"target/criterion/batch {what} grid 200 x 200, one core, {path}/new/estimates.json")
        if f.exists():
            kernel[(path, what)] = json.loads(f.read_text())["median"]["point_estimate"] / 4e4
paths = [p for p in ("scalar", "avx2", "avx2-pairs", "avx512") if (p, "core fields") in kernel]
best = min(paths, key=lambda p: kernel[(p, "core fields")])
rows.insert(6, ("batch, core fields (P, T, dphi, regime), per state, one core: " + ", ".join(f"{p} {kernel[(p, 'core fields')]:.0f} ns" for p in paths), f"{kernel[(best, 'core fields')]:.0f} ns ({best})", "<= 100 ns", kernel[(best, 'core fields')] <= 100))
rows.insert(7, ("batch, every field, per state, one core: " + ", ".join(f"{p} {kernel[(p, 'every field')]:.0f} ns" for p in paths), f"{kernel[(best, 'every field')]:.0f} ns ({best})", "<= 200 ns", kernel[(best, 'every field')] <= 200))
rows.insert(8, ("40 000 states, core fields: NumPy/SciPy / our batch (one core each)", f"{b['peer_core_40k_ms']:.1f} / {kernel[(best, 'core fields')]*4e4/1e6:.1f} ms = {b['peer_core_40k_ms']/(kernel[(best, 'core fields')]*4e4/1e6):.2f}x", ">= 5x", b['peer_core_40k_ms']/(kernel[(best, 'core fields')]*4e4/1e6) >= 5))
print()
print("| measure | measured | target | met |")
print("|---|---|---|---|")
for name, value, target, ok in rows:
    print(f"| {name} | {value} | {target} | {'yes' if ok else '**no**'} |")
print()
print(f"also: GET /envelope {sum(e_rps)/len(e_rps):.0f} req/s, p99 {max(e_p99):.2f} ms; "
      f"POST /trajectory (200 samples) {sum(t_rps)/len(t_rps):.0f} req/s, p99 {max(t_p99):.2f} ms")
PY
# ---- how cost grows: least-squares lines through the scaling bench's points
python3 - "$results" <<'PY'
import json, pathlib, sys
root = pathlib.Path("target/criterion")
groups = [
    ("analytic trajectory, 10 periods, by samples", "samples", [1000, 10000, 100000]),
    ("DOP853 three-wave, 100 samples, by periods", "periods", [10, 100, 1000]),
    ("map, by grid side", "points", [50, 100, 200, 400]),
]
print()
for group, unit, params in groups:
    xs, ys = [], []
    for p in params:
        est = json.loads((root / group / str(p) / "new" / "estimates.json").read_text())
        xs.append(p * p if unit == "points" else p)
        ys.append(est["median"]["point_estimate"] / 1e3)  # microseconds
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    icpt = my - slope * mx
    points = ", ".join(f"{x}: {y:.0f} us" for x, y in zip(xs, ys))
    print(f"{group}: {icpt:.1f} us + {slope:.4f} us per {unit[:-1]}  ({points})")
sizes = json.loads((pathlib.Path(sys.argv[1]) / "batch_sizes.json").read_text())["envelopes_arrow_sizes"]
done = [s for s in sizes if s["ms"] is not None]
xs, ys = [s["states"] for s in done], [s["ms"] * 1e3 for s in done]
n = len(xs)
mx, my = sum(xs) / n, sum(ys) / n
slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
icpt = my - slope * mx
points = ", ".join(f"{x}: {y / 1e3:.1f} ms ({s['ns_per_state']:.0f} ns/state)" for x, y, s in zip(xs, ys, done))
print(f"POST /envelopes (Arrow in and out, 2 cores), by states: {icpt:.0f} us + {slope * 1e3:.0f} ns per state  ({points})")
PY
# ---- cost by batch size, for each kernel path, encoding and number of cores
say "scripts/scaling.sh (each kernel path x Arrow, JSON x one, two cores)"
stop_service
echo
RESULTS="$results/scaling" bash scripts/scaling.sh
say "raw outputs in $results"
