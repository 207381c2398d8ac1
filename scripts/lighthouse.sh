#!/usr/bin/env bash
# Lighthouse's performance category for the teaching page at `/`, as BENCHMARKS.md
# records it: the mobile preset (Lighthouse's default: a Moto G Power-sized screen,
# simulated 4x CPU slowdown and slow 4G), Debian's headless Chromium, RUNS runs (3 by
# default), then the median score and total blocking time and each run's long tasks.
#
#     bash scripts/lighthouse.sh                 # builds `cargo build --release` first
#     BIN=/path/to/swinging-spring RUNS=5 bash scripts/lighthouse.sh
#
# Not part of CI (a run takes about a minute and its numbers depend on the machine).
# Installs lighthouse 12.2.3 with npm into target/lighthouse (outside the tests' own
# node_modules), starts the release binary on loopback port 0 (scripts/start_service.sh:
# it reports its port; the last lines of its log are printed on a failure) and stops it
# on exit.
# Env: BIN (the binary; skips the build), RUNS, CHROME_PATH (default /usr/bin/chromium),
# OUT (where the JSON reports go; a temporary directory by default).
set -euo pipefail
cd "$(dirname "$0")/.."

LIGHTHOUSE_VERSION=12.2.3
RUNS="${RUNS:-3}"
export CHROME_PATH="${CHROME_PATH:-/usr/bin/chromium}"
target="${CARGO_TARGET_DIR:-target}"
tools="$target/lighthouse"
OUT="${OUT:-$(mktemp -d -t lighthouse.XXXXXX)}"
mkdir -p "$OUT"

say() { printf '%s\n' "-- $*"; }

if [ ! -x "$tools/node_modules/.bin/lighthouse" ] ||
  [ "$(node -p "require('./$tools/node_modules/lighthouse/package.json').version" 2>/dev/null)" != "$LIGHTHOUSE_VERSION" ]; then
  say "npm install lighthouse@$LIGHTHOUSE_VERSION (into $tools)"
  mkdir -p "$tools"
  (cd "$tools" && { [ -f package.json ] || echo '{"private": true}' >package.json; } &&
    npm install --no-audit --no-fund --loglevel=error "lighthouse@$LIGHTHOUSE_VERSION")
fi
lighthouse="$tools/node_modules/.bin/lighthouse"

if [ -z "${BIN:-}" ]; then
  say "cargo build --release"
  cargo build --release
  BIN="$target/release/swinging-spring"
fi

bin="$BIN"
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
trap service_on_exit EXIT
start_service "$OUT/service.log"
base=$service_base

say "$("$CHROME_PATH" --version 2>/dev/null || echo "$CHROME_PATH"), lighthouse $LIGHTHOUSE_VERSION, $RUNS runs of $base/"
for k in $(seq 1 "$RUNS"); do
  "$lighthouse" "$base/" --only-categories=performance --output=json --output-path="$OUT/run-$k.json" \
    --chrome-flags="--headless=new --no-sandbox" --quiet
done

# The summary: each run's score, TBT and long tasks (from the `long-tasks` audit, which
# lists the main-thread tasks of 50 ms or more, attributed to a script), then the medians.
node - "$OUT" "$RUNS" <<'EOF'
const fs = require('node:fs');
const [dir, runs] = process.argv.slice(2);
const rows = [];
for (let k = 1; k <= Number(runs); k++) {
  const lhr = JSON.parse(fs.readFileSync(`${dir}/run-${k}.json`, 'utf8'));
  const a = lhr.audits;
  const tasks = (a['long-tasks']?.details?.items || []).map((t) => Math.round(t.duration));
  const boot = (a['bootup-time']?.details?.items || []).filter((i) => /swinging-spring\.js|app\.js|draw\.js/.test(i.url))
    .map((i) => `${i.url.replace(/^https?:\/\/[^/]+/, '')} ${Math.round(i.total)} ms`);
  rows.push({ score: Math.round(lhr.categories.performance.score * 100), tbt: a['total-blocking-time'].numericValue,
    tasks, boot, mainThread: a['mainthread-work-breakdown']?.numericValue ?? NaN });
  console.log(`run ${k}: performance ${rows.at(-1).score}, TBT ${Math.round(rows.at(-1).tbt)} ms, ` +
    `main-thread work ${Math.round(rows.at(-1).mainThread)} ms, ${tasks.length} long tasks [${tasks.join(', ')}] ms; ${boot.join(', ')}`);
}
const median = (xs) => [...xs].sort((x, y) => x - y)[Math.floor(xs.length / 2)];
console.log(`median: performance ${median(rows.map((r) => r.score))}, TBT ${Math.round(median(rows.map((r) => r.tbt)))} ms, ` +
  `long tasks ${median(rows.map((r) => r.tasks.length))}`);
EOF
say "reports: $OUT"
