#!/usr/bin/env bash
# What per-request logging costs in throughput: wrk against the release build
# with `--log info` (one line a request) and `--log warn,swinging_spring=info`
# (none: only the service's few start-up lines), stdout and stderr to /dev/null
# and to a file. Prints one line per run: sink, level, path, req/s, p99. The
# service binds port 0 (scripts/start_service.sh; with the /dev/null sink its
# port comes from the kernel's socket table).
#
#     bash scripts/logging_cost.sh            # 5 s per run, 64 connections
#     DURATION=10 ROUNDS=3 bash scripts/logging_cost.sh
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION=${DURATION:-5}
CONNECTIONS=${CONNECTIONS:-64}
ROUNDS=${ROUNDS:-2}
BIN=${BIN:-target/release/swinging-spring}
[ -x "$BIN" ] || cargo build --release --locked -q
command -v wrk >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null
bin=$BIN
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
work=$(mktemp -d)
trap 'service_on_exit; rm -rf "$work"' EXIT
for sink in /dev/null file; do
  for level in info warn; do
    target=$sink
    [ "$sink" = file ] && target="$work/log.txt"
    # At warn, the service's own few start-up lines still at info (the port
    # it reports); the per-request lines (target tower_http) are what warn
    # leaves out.
    filter=$level
    [ "$level" = warn ] && filter=warn,swinging_spring=info
    start_service "$target" --log "$filter"
    base=$service_base
    curl -fs "$base/healthz" >/dev/null
    for round in $(seq "$ROUNDS"); do
      for path in "/healthz" "/envelope?n=1&j=0.3&h=0.05"; do
        out=$(wrk -t2 -c"$CONNECTIONS" -d"${DURATION}s" --latency "$base$path")
        rps=$(awk '/Requests\/sec/ {print $2}' <<<"$out")
        p99=$(awk '$1 == "99%" {print $2}' <<<"$out")
        bad=$(awk '/Non-2xx/ {print $4}' <<<"$out")
        printf '%-9s %-4s round %s %-28s %10s req/s  p99 %8s  non-2xx %s\n' \
          "$sink" "$level" "$round" "$path" "$rps" "$p99" "${bad:-0}"
      done
    done
    dropped=$(curl -fs "$base/metrics" | awk '$1 == "log_lines_dropped_total" {print $2}')
    lines=-; [ "$sink" = file ] && lines=$(wc -l <"$target")
    printf '%-9s %-4s dropped log lines %s, lines written %s\n' "$sink" "$level" "$dropped" "$lines"
    stop_service
    rm -f "$work/log.txt"
  done
done
