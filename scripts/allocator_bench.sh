#!/usr/bin/env bash
# Memory and throughput of the release binary under each global allocator:
# glibc malloc (`--no-default-features`), glibc with MALLOC_ARENA_MAX=2,
# mimalloc (`--no-default-features --features mimalloc`), jemalloc (the default).
#
# For each: RSS at rest (baseline), RSS 300 ms after each of four floods (the
# flood of tests/api/robustness.rs: 256 concurrent POST /trajectory of 20 000
# samples against --max-concurrent-solves 2 --max-queued-solves 8), peak RSS
# (VmHWM), then wrk throughput (GET /envelope, a 200-sample POST /trajectory).
#
#     bash scripts/allocator_bench.sh          # builds the three binaries, ~6 min
#     SKIP_BUILD=1 bash scripts/allocator_bench.sh   # reuse target/alloc/*
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION=${DURATION:-5}
out=target/alloc
mkdir -p "$out"
if [ -z "${SKIP_BUILD:-}" ]; then
  cargo build --release --locked -q --no-default-features && cp target/release/swinging-spring "$out/glibc"
  cargo build --release --locked -q --no-default-features --features mimalloc && cp target/release/swinging-spring "$out/mimalloc"
  cargo build --release --locked -q && cp target/release/swinging-spring "$out/jemalloc"
fi
command -v wrk >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null
work=$(mktemp -d)
pid=
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
printf '%s' '{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 20, "samples": 20000}' >"$work/flood.json"
cat >"$work/trajectory.lua" <<'LUA'
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 2, "samples": 200}'
LUA
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"
kib() { awk -v k="$1:" '$1 == k {print $2}' "/proc/$pid/status"; }
mib() { awk -v x="$1" 'BEGIN {printf "%.1f", x / 1024}'; }
wrk_line() {
  local o; o=$(wrk -t2 -c64 -d"${DURATION}s" --latency "$@")
  printf '%s req/s, p99 %s' "$(awk '/Requests\/sec/ {printf "%.0f", $2}' <<<"$o")" "$(awk '$1 == "99%" {print $2}' <<<"$o")"
}
printf '| allocator | baseline | after flood 1, 2, 3, 4 | peak | GET /envelope | POST /trajectory (200 samples) | flood answers |\n'
printf '|---|---|---|---|---|---|---|\n'
for variant in glibc glibc-arena2 mimalloc jemalloc; do
  bin="$out/${variant%-arena2}"
  env=()
  [ "$variant" = glibc-arena2 ] && env=(MALLOC_ARENA_MAX=2)
  env "${env[@]}" "$bin" --bind "127.0.0.1:$port" --log warn \
    --max-concurrent-solves 2 --max-queued-solves 8 >/dev/null 2>&1 &
  pid=$!
  until curl -fs "$base/healthz" >/dev/null; do sleep 0.1; done
  curl -fs "$base/healthz" >/dev/null
  baseline=$(kib VmRSS)
  after=()
  codes=""
  for flood in 1 2 3 4; do
    codes+=$(seq 256 | xargs -P 256 -I{} curl -s -o /dev/null -w '%{http_code}\n' \
      -H 'content-type: application/json' --data-binary @"$work/flood.json" "$base/trajectory")
    codes+=$'\n'
    sleep 0.3
    after+=("$(mib "$(kib VmRSS)")")
  done
  peak=$(kib VmHWM)
  answers=$(grep -v '^$' <<<"$codes" | sort | uniq -c | awk '{printf "%s%s × %s", sep, $1, $2; sep=", "}')
  envelope=$(wrk_line "$base/envelope?n=1&j=0.3&h=0.05")
  trajectory=$(wrk_line -s "$work/trajectory.lua" "$base/trajectory")
  printf '| %s | %s MiB | %s MiB | %s MiB | %s | %s | %s |\n' "$variant" "$(mib "$baseline")" \
    "$(IFS=/; echo "${after[*]}" | sed 's|/|, |g')" "$(mib "$peak")" "$envelope" "$trajectory" "$answers"
  kill -TERM "$pid"; wait "$pid" || true; pid=
done
