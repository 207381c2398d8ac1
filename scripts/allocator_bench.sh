#!/usr/bin/env bash
# Memory and throughput of the release binary under each global allocator:
# glibc malloc (`--no-default-features`), glibc with MALLOC_ARENA_MAX=2,
# mimalloc (`--no-default-features --features mimalloc`), jemalloc (the default).
#
# For each: RSS at rest (baseline), RSS 300 ms after each of four floods (the
# flood of tests/process/memory.rs: 256 concurrent POST /trajectory of 20 000
# samples against --max-concurrent-solves 2 --max-queued-solves 8), peak RSS
# (VmHWM), then wrk throughput (GET /envelope, a 200-sample POST /trajectory).
#
#     bash scripts/allocator_bench.sh          # builds the three binaries, ~6 min
#     SKIP_BUILD=1 bash scripts/allocator_bench.sh   # reuse target/alloc/*
#
# Each service binds port 0 (scripts/start_service.sh); the last lines of its log
# are printed on a failure.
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
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
work=$(mktemp -d)
trap 'service_on_exit; rm -rf "$work"' EXIT
printf '%s' '{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 20, "samples": 20000}' >"$work/flood.json"
cat >"$work/trajectory.lua" <<'LUA'
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 2, "samples": 200}'
LUA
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
  service_wrapper=(env ${env[@]+"${env[@]}"})
  # Warnings only, and the service's own start-up lines (the port it reports).
  start_service "$work/service-$variant.log" --log warn,swinging_spring=info \
    --max-concurrent-solves 2 --max-queued-solves 8
  pid=$service_pid
  base=$service_base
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
  stop_service
done
