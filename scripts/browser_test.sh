#!/usr/bin/env bash
# Browser tests against a release build of the service, in headless Chromium (Debian's)
# driven by playwright-core: the teaching page at GET / (tests/browser/teaching_page.mjs),
# the <swinging-spring> element embedded in a page of another origin
# (tests/browser/embed.mjs), then the README's curl examples (scripts/readme_examples.py).
#
#     bash scripts/browser_test.sh
#
# Installs Chromium with apt-get when /usr/bin/chromium is absent (needs root), the npm
# packages from tests/browser/package-lock.json, builds `cargo build --release`, starts the
# service on loopback port 0 (scripts/start_service.sh: it reports the port it got) and
# always stops it on exit; on a failure, prints the last lines of its log.
# Env: SCREENSHOT, EMBED_SCREENSHOT (where the full-page PNGs go), CHROMIUM (the browser binary),
# SPRING_BIN (a binary to test instead of building target/release: scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '%s\n' "-- $*"; }

# ---- Chromium
export CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$CHROMIUM" ]; then
  if [ "$CHROMIUM" != /usr/bin/chromium ]; then
    echo "CHROMIUM=$CHROMIUM is not an executable" >&2
    exit 1
  fi
  if [ "$(id -u)" != 0 ]; then
    echo "/usr/bin/chromium is missing and this is not root: apt-get install chromium first" >&2
    exit 1
  fi
  say "installing chromium (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium >/dev/null
fi
say "$("$CHROMIUM" --version 2>/dev/null || echo "$CHROMIUM")"

# ---- curl (the README examples and the health check use it)
if ! command -v curl >/dev/null; then
  say "installing curl (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq curl >/dev/null
fi

# ---- Node and playwright-core
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "node and npm are required (Node >= 20)" >&2
  exit 1
fi
node_major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$node_major" -lt 20 ]; then
  echo "Node >= 20 is required (playwright-core), found $(node --version)" >&2
  exit 1
fi
say "npm ci (tests/browser)"
(cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)

# ---- the service
source scripts/service_binary.sh
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
log="$(mktemp -t swinging-spring-browser.XXXXXX.log)"
trap service_on_exit EXIT
start_service "$log"
export BASE_URL="$service_base"
say "the service listens on ${BASE_URL} (log: ${log})"

# ---- the tests (both run; the script fails if either does)
export SCREENSHOT="${SCREENSHOT:-$(mktemp -d)/screenshot.png}"
status=0
say "teaching page in headless Chromium (screenshot: ${SCREENSHOT})"
node tests/browser/teaching_page.mjs || status=1
export EMBED_SCREENSHOT="${EMBED_SCREENSHOT:-$(dirname "$SCREENSHOT")/embed.png}"
say "<swinging-spring> on a page of another origin (screenshot: ${EMBED_SCREENSHOT})"
SCREENSHOT="$EMBED_SCREENSHOT" node tests/browser/embed.mjs || status=1
node tests/browser/accessibility.mjs || status=1
say "README examples against ${BASE_URL}"
python3 scripts/readme_examples.py --base "$BASE_URL" || status=1

if [ "$status" != 0 ]; then
  echo "browser test failed" >&2
fi
exit "$status"
