#!/usr/bin/env bash
# What per-request logging costs in throughput: wrk against the release build
# with `--log info` (one line a request) and `--log warn` (none), stderr to
# /dev/null and to a file. Prints one line per run: sink, level, path, req/s, p99.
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
work=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
pid=
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"
for sink in /dev/null file; do
  for level in info warn; do
    target=$sink
    [ "$sink" = file ] && target="$work/log.txt"
    "$BIN" --bind "127.0.0.1:$port" --log "$level" 2>"$target" >/dev/null &
    pid=$!
    until curl -fs "$base/healthz" >/dev/null; do sleep 0.1; done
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
    kill -TERM "$pid"; wait "$pid" || true; pid=
    rm -f "$work/log.txt"
  done
done
