#!/usr/bin/env bash
# CPU time and memory per request of each endpoint, at a typical and at its
# largest size: for each case a fresh release build on loopback is driven by
# wrk for a few seconds; the service's own CPU time (utime + stime of
# /proc/<pid>/stat) divided by the requests it answered, and its peak RSS
# (VmHWM) above its baseline. Prints the table CAPACITY.md quotes. The
# service runs as deployed: the ConfigMap's flags, in a memory cgroup at the
# Deployment's limit (scripts/deployed.sh; so as root), whose peak and OOM
# kills are printed at the end.
#
#     bash scripts/capacity.sh               # about 3 minutes
#     SECONDS_PER_CASE=20 bash scripts/capacity.sh
#
# Needs wrk (installed with apt-get when missing, as root). Not part of CI (a
# measurement). Uses $SPRING_BIN when set (scripts/service_binary.sh); each
# service binds port 0 (scripts/start_service.sh), and the last lines of its
# log are printed on a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_CASE="${SECONDS_PER_CASE:-8}"
results="$(mktemp -d -t swinging-spring-capacity.XXXXXX)"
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
ticks=$(getconf CLK_TCK)

python3 - "$results" <<'PY'
import json, math, sys
def h_max(n, j):
    s = math.sqrt(n * n + 3 * j * j)
    return 0.25 * (n - j) * (n + j) * math.sqrt(2 * (n + j + s) * (n - j + s) / (2 * n + s) ** 3)
for rows in (1_000, 100_000):
    j = [0.05 + 0.9 * k / (rows - 1) for k in range(rows)]
    body = {"n": [1.0] * rows, "j": j, "h": [0.5 * h_max(1.0, x) for x in j],
            "fields": ["p", "period", "precession_rad"]}
    open(f"{sys.argv[1]}/batch_{rows}.json", "w").write(json.dumps(body))
PY
post_lua() { # file body-file
  cat >"$1" <<LUA
local f = io.open("$2")
local body = f:read("*a")
f:close()
request = function()
  return wrk.format("POST", "/envelopes", {["Content-Type"] = "application/json"}, body)
end
LUA
}
post_lua "$results/batch_1000.lua" "$results/batch_1000.json"
post_lua "$results/batch_100000.lua" "$results/batch_100000.json"
arrow_lua() { # file path
  cat >"$1" <<LUA
request = function()
  return wrk.format("GET", "$2", {["Accept"] = "application/vnd.apache.arrow.stream"})
end
LUA
}
arrow_lua "$results/map_60.lua" "/map?n=1&nj=60&nh=60"
arrow_lua "$results/map_500.lua" "/map?n=1&nj=500&nh=500"

# name | connections | path | lua script (or -)
cases=(
  "GET /precession|8|/precession?n=1&j=0.3&h=0.01|-"
  "GET /envelope|8|/envelope?n=1&j=0.3&h=0.01|-"
  "GET /inverse|8|/inverse?n=1&p=0.9&precession_deg=30|-"
  "GET /trajectory, 400 samples (the page)|8|/trajectory?n=1&j=0.3&h=0.01&periods=3&samples=400|-"
  "GET /trajectory, 100 000 samples (the limit)|2|/trajectory?n=1&j=0.3&h=0.01&periods=100&samples=100000|-"
  "GET /plot/trajectory.svg|4|/plot/trajectory.svg?j=0.3&h=0.05&periods=3|-"
  "POST /envelopes, 1 000 states, JSON|8|/envelopes|batch_1000"
  "POST /envelopes, 100 000 states, JSON|2|/envelopes|batch_100000"
  "GET /map 60 x 60, Arrow|4|/map|map_60"
  "GET /map 500 x 500 (the limit), Arrow|1|/map|map_500"
  "GET /map 500 x 500 (the limit), JSON, streamed|2|/map?n=1&nj=500&nh=500|-"
)
printf '%s\n' "| request | connections | requests/s (wrk on the same 2 cores) | CPU per request | peak RSS above baseline |" "|---|---|---|---|---|"
for case in "${cases[@]}"; do
  IFS='|' read -r name conns path script <<<"$case"
  start_service "$results/service.log"
  pid=$service_pid
  curl -fsS "${service_base}/healthz" >/dev/null
  base_kb=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status")
  cpu0=$(awk '{print $14 + $15}' "/proc/$pid/stat")
  args=(-t1 -c"$conns" -d"${SECONDS_PER_CASE}s" --timeout 30s)
  if [ "$script" != "-" ]; then args+=(-s "$results/$script.lua"); fi
  wrk "${args[@]}" "${service_base}${path}" >"$results/wrk.txt" 2>&1
  cpu1=$(awk '{print $14 + $15}' "/proc/$pid/stat")
  hwm_kb=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status")
  stop_service
  python3 - "$results/wrk.txt" "$name" "$conns" "$cpu0" "$cpu1" "$ticks" "$base_kb" "$hwm_kb" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
name, conns = sys.argv[2], sys.argv[3]
cpu0, cpu1, ticks, base, hwm = map(float, sys.argv[4:9])
requests = int(re.search(r"(\d+) requests in", text).group(1))
rps = float(re.search(r"Requests/sec:\s+([\d.]+)", text).group(1))
bad = re.search(r"Non-2xx or 3xx responses:\s+(\d+)", text)
if bad or requests == 0:
    sys.exit(f"capacity: {name}: {bad.group(1) if bad else 0} non-2xx of {requests}")
cpu = (cpu1 - cpu0) / ticks / requests
unit = f"{cpu * 1e6:.0f} µs" if cpu < 1e-2 else f"{cpu * 1e3:.1f} ms"
print(f"| {name} | {conns} | {rps:,.0f} | {unit} | {(hwm - base) / 1024:.1f} MB |")
PY
done
deployed_memory_report
say "raw outputs in $results"
