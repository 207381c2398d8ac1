#!/usr/bin/env bash
# Contract checks of the served OpenAPI document against a release build:
#   1. openapi-spec-validator accepts it, and openapi/openapi.json equals it;
#   2. redocly lint (recommended rules, tests/clients/redocly.yaml) finds no error;
#   3. openapi-python-client generates a client from it, and
#      tests/clients/python/call_every_operation.py calls every operation through it;
#      tests/clients/python/exactly_one_of.py checks that the schema's oneOf
#      alternatives and the service accept and refuse the same bodies;
#   4. openapi-typescript generates types from it, and
#      tests/clients/typescript/call_every_operation.ts (openapi-fetch) passes
#      tsc --strict and then calls every operation;
#   5. tests/clients/python/validate_responses.py sends valid requests (every form,
#      every media type: JSON, CSV, SVG, Arrow), refusals and, to every cacheable GET,
#      `If-None-Match` with its ETag (a 304), and validates every response against the
#      document with openapi-core (pinned);
#   6. the OpenAPI 3.0.3 rendering (GET /openapi-3.0.json) equals
#      openapi/openapi-3.0.json and openapi-spec-validator accepts it as 3.0;
#      tests/clients/rust (a client progenitor generates from it, pinned by its
#      Cargo.lock) calls every operation;
#   7. tests/clients/python/arrow_batch.py (pyarrow, pinned) posts Arrow batches to
#      POST /envelopes and reads GET /map as Arrow, comparing with the JSON answers
#      and with the single-state endpoints, and runs the README's Python example.
#
#     bash scripts/contract_check.sh      # about a minute once the tools are installed
#
# Installs its tools itself, pinned: a venv under target/contract-venv (PyPI), one for
# openapi-core under target/contract-core-venv (openapi-core 0.23 requires
# openapi-spec-validator < 0.9, pinned at 0.9.0 in the other),
# tests/clients/typescript/node_modules from its package-lock.json (npm ci), and
# the Rust client's crates from its Cargo.lock (built in target/contract/rust-client).
# The service binds port 0 (scripts/start_service.sh), its log in
# target/contract/service.log (its last lines printed on a failure).
# Env: SPRING_BIN (a binary to test instead of building target/release:
# scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
step() { printf '\n== %s ==\n' "$*"; }

venv=target/contract-venv
core_venv=target/contract-core-venv
work=target/contract
ts=tests/clients/typescript
if [ ! -x "$venv/bin/openapi-python-client" ] || [ ! -x "$venv/bin/openapi-spec-validator" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --disable-pip-version-check \
    "openapi-spec-validator==0.9.0" "openapi-python-client==0.29.1" "jsonschema==4.26.0"
fi
if ! "$venv/bin/python" -c 'import pyarrow, pandas' 2>/dev/null; then
  "$venv/bin/pip" install -q --disable-pip-version-check -r tests/clients/python/requirements-arrow.txt
fi
if ! "$core_venv/bin/python" -c 'import openapi_core, pyarrow' 2>/dev/null; then
  python3 -m venv "$core_venv"
  "$core_venv/bin/pip" install -q --disable-pip-version-check \
    "openapi-core==0.23.1" -r tests/clients/python/requirements-arrow.txt
fi
(cd "$ts" && npm ci --no-audit --no-fund --loglevel=error)
mkdir -p "$work"

source scripts/service_binary.sh
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
log="$work/service.log"
trap service_on_exit EXIT
# Warnings and errors only, and the service's own start-up lines (the port).
start_service "$log" --log warn,swinging_spring=info
base="$service_base"
curl -fsS "$base/openapi.json" -o "$work/openapi.json"

step "openapi-spec-validator on the served document"
"$venv/bin/openapi-spec-validator" --validation-errors all "$work/openapi.json"

step "the committed openapi/openapi.json is the served document"
python3 - "$work/openapi.json" openapi/openapi.json <<'PY'
import json, sys
served, committed = (json.load(open(p)) for p in sys.argv[1:3])
if served != committed:
    sys.exit("openapi/openapi.json differs from the served document: "
             "cargo run --release -- openapi > openapi/openapi.json")
print("equal")
PY

step "redocly lint (recommended rules)"
"$ts/node_modules/.bin/redocly" lint --config tests/clients/redocly.yaml --format=stylish "$work/openapi.json"

step "Python client (openapi-python-client) calling every operation"
rm -rf "$work/python-client"
# The generator can exit 0 without writing a client: the directory is the proof.
"$venv/bin/openapi-python-client" generate --path "$work/openapi.json" \
  --config tests/clients/python/generator-config.yaml --meta setup \
  --output-path "$work/python-client" --fail-on-warning
test -f "$work/python-client/setup.py"
"$venv/bin/pip" install -q --disable-pip-version-check --force-reinstall --no-deps "./$work/python-client"
"$venv/bin/python" tests/clients/python/call_every_operation.py "$base"

step "every response validated against the document (openapi-core), 304s included"
"$core_venv/bin/python" tests/clients/python/validate_responses.py "$base"

step "the \"exactly one of\" rules: schema (jsonschema) and service agree"
"$venv/bin/python" tests/clients/python/exactly_one_of.py "$base"

step "TypeScript types (openapi-typescript) and openapi-fetch calling every operation"
rm -rf "$ts/generated" "$ts/dist"
"$ts/node_modules/.bin/openapi-typescript" "$work/openapi.json" -o "$ts/generated/schema.d.ts"
"$ts/node_modules/.bin/tsc" -p "$ts/tsconfig.json" --strict
node "$ts/dist/call_every_operation.js" "$base"

step "OpenAPI 3.0.3 rendering: the committed openapi/openapi-3.0.json, openapi-spec-validator"
curl -fsS "$base/openapi-3.0.json" -o "$work/openapi-3.0.json"
python3 - "$work/openapi-3.0.json" openapi/openapi-3.0.json <<'PY'
import json, sys
served, committed = (json.load(open(p)) for p in sys.argv[1:3])
if served != committed:
    sys.exit("openapi/openapi-3.0.json differs from the served rendering: "
             "cargo run --release -- openapi --v3-0 > openapi/openapi-3.0.json")
if served.get("openapi") != "3.0.3":
    sys.exit(f"GET /openapi-3.0.json is OpenAPI {served.get('openapi')}, not 3.0.3")
print("equal")
PY
"$venv/bin/openapi-spec-validator" --validation-errors all "$work/openapi-3.0.json"

step "Rust client (progenitor, from openapi/openapi-3.0.json) calling every operation"
CARGO_TARGET_DIR="$work/rust-client" cargo build -q --locked \
  --manifest-path tests/clients/rust/Cargo.toml
"$work/rust-client/debug/swinging-spring-rust-client" "$base"

step "Arrow IPC in and out with pyarrow: POST /envelopes, GET /map"
"$venv/bin/python" tests/clients/python/arrow_batch.py --base "$base"

if grep -q "ERROR" "$log"; then
  echo "the service logged errors during the contract checks:" >&2
  grep "ERROR" "$log" | head -20 >&2
  exit 1
fi
echo
echo "contract checks passed"
