#!/usr/bin/env bash
# A soak of the release build: mixed traffic at 64 connections for 30 minutes
# (the teaching page's calls, curl-style calls, small batches, a few
# refusals), then the requests served, the 5xx count (must be 0), p50/p99 per
# endpoint, and the service's RSS sampled every 10 s, with whether it levels
# off.
#
#     bash scripts/soak.sh                 # 30 minutes
#     MINUTES=5 bash scripts/soak.sh       # shorter
#
# One wrk per endpoint, so that each has its own latency distribution; the
# connections add up to 64. Needs wrk (installed with apt-get when missing,
# as root). Loopback only; not part of CI (it is a measurement). Uses
# $SPRING_BIN when set (scripts/service_binary.sh), else builds target/release;
# the service binds port 0 (scripts/start_service.sh), its log in the results
# (its last lines printed on a failure). The service runs as deployed: the
# ConfigMap's flags, in a memory cgroup at the Deployment's limit
# (scripts/deployed.sh; so as root), whose peak and OOM kills are printed.
set -euo pipefail
cd "$(dirname "$0")/.."
MINUTES="${MINUTES:-30}"
results="$(mktemp -d -t swinging-spring-soak.XXXXXX)"
say() { printf -- '-- %s\n' "$*" >&2; }

# shellcheck source=scripts/load_tools.sh
source scripts/load_tools.sh
ensure_wrk
# shellcheck source=scripts/service_binary.sh
source scripts/service_binary.sh
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
# shellcheck source=scripts/deployed.sh
source scripts/deployed.sh
use_deployed_settings
limit_to_deployed_memory
trap 'service_on_exit; release_deployed_memory' EXIT
start_service "$results/service.log"
pid=$service_pid
base=$service_base

# ---- the traffic: each script varies its state so that no two requests in a row are alike
cat >"$results/page_envelope.lua" <<'LUA'
local i = 0
request = function()
  i = i + 1
  local j = 0.05 + (i % 90) / 100
  return wrk.format("GET", string.format("/envelope?n=1&j=%.2f&h=%.4f", j, 0.02 * (1 - j)))
end
LUA
cat >"$results/page_trajectory.lua" <<'LUA'
local i = 0
request = function()
  i = i + 1
  local j = 0.05 + (i % 90) / 100
  return wrk.format("GET", string.format("/trajectory?n=1&j=%.2f&h=%.4f&periods=3&samples=400", j, 0.02 * (1 - j)))
end
LUA
cat >"$results/curl_precession.lua" <<'LUA'
local i = 0
request = function()
  i = i + 1
  return wrk.format("GET", string.format("/precession?n=1&j=%.3f&h=0.01", 0.1 + (i % 800) / 1000))
end
LUA
cat >"$results/curl_inverse.lua" <<'LUA'
local i = 0
request = function()
  i = i + 1
  return wrk.format("GET", string.format("/inverse?n=1&p=%.3f&precession_deg=%.1f", 0.2 + (i % 60) / 100, 20 + (i % 50)))
end
LUA
python3 - "$results/batch_body.json" <<'PY'
import json, math, sys
n = [1.0] * 1000
j = [0.05 + 0.9 * k / 999 for k in range(1000)]
def h_max(n, j):
    s = math.sqrt(n * n + 3 * j * j)
    return 0.25 * (n - j) * (n + j) * math.sqrt(2 * (n + j + s) * (n - j + s) / (2 * n + s) ** 3)
h = [0.5 * h_max(1.0, x) for x in j]
open(sys.argv[1], "w").write(json.dumps({"n": n, "j": j, "h": h, "fields": ["p", "period", "precession_rad"]}))
PY
cat >"$results/batch.lua" <<LUA
local f = io.open("$results/batch_body.json")
local body = f:read("*a")
f:close()
request = function()
  return wrk.format("POST", "/envelopes", {["Content-Type"] = "application/json"}, body)
end
LUA
cat >"$results/refusals.lua" <<'LUA'
local i = 0
request = function()
  i = i + 1
  if i % 2 == 0 then
    return wrk.format("GET", "/envelope?n=1&j=2&h=0")
  end
  return wrk.format("POST", "/envelope", {["Content-Type"] = "application/json"}, "{\"invariants\": {\"n\": 1, \"j\": 0.3, \"h\":")
end
LUA

# ---- RSS every 10 s
rss_log="$results/rss.csv"
echo "seconds,rss_kb,hwm_kb" >"$rss_log"
(
  start=$(date +%s)
  while ! service_exited "$pid"; do
    awk -v t="$(( $(date +%s) - start ))" '/VmRSS/ {r=$2} /VmHWM/ {h=$2} END {print t "," r "," h}' "/proc/$pid/status" >>"$rss_log" 2>/dev/null || true
    sleep 10
  done
) &
sampler=$!

say "soak: ${MINUTES} min at 64 connections against $base (results in $results)"
duration="$(( MINUTES * 60 ))s"
run() { # name connections script
  wrk -t1 -c"$2" -d"$duration" --timeout 10s --latency -s "$results/$3.lua" "$base" >"$results/$1.txt" 2>&1 &
}
run page_envelope 16 page_envelope
run page_trajectory 16 page_trajectory
run curl_precession 12 curl_precession
run curl_inverse 4 curl_inverse
run batch 12 batch
run refusals 4 refusals
wait $(jobs -p | grep -v "^$sampler$" | grep -v "^$pid$") 2>/dev/null || true
curl -fsS "$base/metrics" >"$results/metrics.txt"
kill "$sampler" 2>/dev/null || true

python3 - "$results" "$MINUTES" <<'PY'
import pathlib, re, sys
r, minutes = pathlib.Path(sys.argv[1]), float(sys.argv[2])
def ms(v, unit):
    return float(v) * {"us": 1e-3, "ms": 1.0, "s": 1e3}[unit]
print(f"| endpoint (wrk, connections) | requests | req/s | p50 | p99 | non-2xx |")
print("|---|---|---|---|---|---|")
total = 0
for name, conns in [("page_envelope", 16), ("page_trajectory", 16), ("curl_precession", 12),
                    ("curl_inverse", 4), ("batch", 12), ("refusals", 4)]:
    text = (r / f"{name}.txt").read_text()
    requests = int(re.search(r"(\d+) requests in", text).group(1))
    rps = float(re.search(r"Requests/sec:\s+([\d.]+)", text).group(1))
    p50 = ms(*re.search(r"50%\s+([\d.]+)(us|ms|s)", text).groups())
    p99 = ms(*re.search(r"99%\s+([\d.]+)(us|ms|s)", text).groups())
    bad = re.search(r"Non-2xx or 3xx responses:\s+(\d+)", text)
    total += requests
    print(f"| {name} ({conns}) | {requests} | {rps:.0f} | {p50:.2f} ms | {p99:.2f} ms | {bad.group(1) if bad else 0} |")
metrics = (r / "metrics.txt").read_text()
by_status = {}
for status, value in re.findall(r'http_requests_total\{[^}]*status="(\d+)"[^}]*\} (\d+)', metrics):
    by_status[status] = by_status.get(status, 0) + int(value)
fivexx = sum(v for s, v in by_status.items() if s.startswith("5"))
print(f"\nrequests served: {total} in {minutes:.0f} min; by status (from /metrics): {dict(sorted(by_status.items()))}; 5xx: {fivexx}")
rows = [l.split(",") for l in (r / "rss.csv").read_text().split()[1:]]
samples = [(int(t), int(k) / 1024, int(h) / 1024) for t, k, h in rows if k]
thirds = len(samples) // 3
def mean(xs):
    return sum(xs) / len(xs)
if thirds:
    first, middle, last = (samples[:thirds], samples[thirds:2 * thirds], samples[2 * thirds:])
    print(f"RSS (MB): start {samples[0][1]:.1f}, mean of each third {mean([s[1] for s in first]):.1f} / "
          f"{mean([s[1] for s in middle]):.1f} / {mean([s[1] for s in last]):.1f}, end {samples[-1][1]:.1f}, "
          f"VmHWM {samples[-1][2]:.1f}")
    xs, ys = [s[0] / 60 for s in last], [s[1] for s in last]
    mx, my = mean(xs), mean(ys)
    den = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den else 0.0
    print(f"RSS slope over the last third: {slope:+.3f} MB/min")
for t, k, h in samples[:: max(1, len(samples) // 12)]:
    print(f"  t = {t:5d} s  RSS {k:6.1f} MB  HWM {h:6.1f} MB")
if fivexx:
    sys.exit("soak: the service answered 5xx")
PY
deployed_memory_report
