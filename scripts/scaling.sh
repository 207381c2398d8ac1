#!/usr/bin/env bash
# How the batch's cost grows: POST /envelopes round trips of 1e3 .. 1e6 states
# for each kernel path this CPU runs (--kernel), each encoding (Arrow, JSON)
# and one or two cores (the service pinned with taskset; rayon sizes its pool
# from the affinity). Prints a Markdown table of ms and ns per state.
#
#     bash scripts/scaling.sh      # about 5 minutes on the 2-core VM
#
# One core: the service on CPU 0 and the client on CPU 1. Two cores: the
# service on CPUs 0 and 1, the client beside it (its json.loads then competes
# with the service). The service runs with --batch-body-limit 128 MiB and
# --response-budget-bytes 256 MiB so that a million states fit as JSON too
# (a body of about 47 MB, an answer predicted at 155 MB: with the defaults a
# million states pass as Arrow only, and as JSON get 422 with the reason). Needs what scripts/bench.sh needs (its venv), and
# taskset (util-linux). Loopback only, each service on port 0
# (scripts/start_service.sh; the last lines of its log printed on a failure);
# not part of CI.
set -euo pipefail
cd "$(dirname "$0")/.."
results="${RESULTS:-$(mktemp -d -t swinging-spring-scaling.XXXXXX)}"
mkdir -p "$results"
say() { printf -- '-- %s\n' "$*" >&2; }
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ]; then
  say "python venv for the peers ($venv)"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r benches/peer/requirements.txt
fi
[ "$(nproc)" -ge 2 ] || { echo "scaling.sh: needs two CPUs" >&2; exit 1; }
cargo build --release -q
bin=target/release/swinging-spring
python="$PWD/$venv/bin/python"

# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
trap service_on_exit EXIT
for path in scalar avx2 avx2-pairs avx512; do
  if ! "$bin" --kernel "$path" openapi >/dev/null 2>&1; then
    say "$path: this CPU does not run it"
    continue
  fi
  for cores in 1 2; do
    if [ "$cores" = 1 ]; then service_cpus=0 client_cpus=1; else service_cpus=0,1 client_cpus=0,1; fi
    for encoding in arrow json; do
      # A service per sweep, so that its log holds that sweep's requests only.
      name="$path-$cores-$encoding"
      service_wrapper=(taskset -c "$service_cpus")
      start_service "$results/service-$name.log" --kernel "$path" \
        --batch-body-limit 134217728 --response-budget-bytes 268435456
      base=$service_base
      say "$path, $cores core(s), $encoding"
      (cd benches/peer && taskset -c "$client_cpus" "$python" batch_peer.py --url "$base" \
        --sizes --floor --encoding "$encoding" --json) >"$results/sizes-$name.json"
      grep -q "kernel=\"$path\"" "$results/service-$name.log" \
        || { echo "scaling.sh: the service did not run $path" >&2; exit 1; }
      stop_service
    done
  done
done

python3 - "$results" <<'PY'
import json, pathlib, re, sys
r = pathlib.Path(sys.argv[1])
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
print(f"POST /envelopes, fields p,period,precession_rad,regime, round trip from Python "
      f"(Arrow: into a pyarrow table; JSON: request + json.loads); {cpu}")
print()
print("Each cell: the round trip / the service's own time (its log's latency, to the ms), "
      "and the round trip's ns per state. The floor: a batch of 10 states.")
print()
print("| kernel | cores | encoding | floor (10) | 1e3 | 1e4 | 1e5 | 1e6 |")
print("|---|---|---|---|---|---|---|---|")
for f in sorted(r.glob("sizes-*.json")):
    name = f.stem.removeprefix("sizes-")
    path, cores, encoding = name.rsplit("-", 2)
    rows = json.loads(f.read_text())[f"envelopes_{encoding}_sizes"]
    # The service's latency of each answered request, in the order sent:
    # best of 3 for each size, of 2 for 1e6 (batch_peer's repeats).
    log = (r / f"service-{name}.log").read_text().splitlines()
    latencies = [int(m.group(1)) for line in log if "uri=/envelopes" in line and "status=200" in line
                 for m in [re.search(r"latency=(\d+) ms", line)] if m]
    def cell(s):
        global latencies
        if s["ms"] is None:
            return "refused"
        repeat = 2 if s["states"] >= 1_000_000 else 3
        served, latencies = min(latencies[:repeat]), latencies[repeat:]
        if s["states"] < 1000:
            return f"{s['ms']:.2f} / {served} ms"
        return f"{s['ms']:.1f} / {served} ms ({s['ns_per_state']:.0f})"
    print(f"| {path} | {cores} | {encoding} | " + " | ".join(cell(s) for s in rows) + " |")
PY
say "raw outputs in $results"
