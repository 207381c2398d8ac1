#!/usr/bin/env bash
# Schema fuzzing with schemathesis against a release build: every response,
# errors included, must be described by the served OpenAPI document, no input
# may produce a server error, and every input the schema forbids must be
# refused (negative_data_rejection).
#
# Not in CI: positive_data_acceptance (every schema-valid input accepted) fails
# by design on the rules a schema cannot state (|j| <= n, |h| <= h_max(n, j),
# cost limits, the plots' query pairs); run it to list what is refused:
#
#     CHECKS=positive_data_acceptance bash scripts/schema_fuzz.sh
#
#     bash scripts/schema_fuzz.sh      # about 5 minutes (300 s of fuzzing, 2 workers:
#                                      # SCHEMATHESIS_WORKERS; 17 100 cases on the 2-core VM)
#
# Makes a venv under target/schemathesis-venv (schemathesis from PyPI); the hooks
# are in scripts/schemathesis_hooks.py. The service binds port 0
# (scripts/start_service.sh); its log's last lines are printed on a failure.
# Env: SPRING_BIN (a binary to test instead of building target/release:
# scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/schemathesis-venv
if [ ! -x "$venv/bin/schemathesis" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "schemathesis==4.32.5"
fi
source scripts/service_binary.sh
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh
log="$(mktemp -t swinging-spring-fuzz.XXXXXX.log)"
trap service_on_exit EXIT
# Warnings and errors only, and the service's own start-up lines (the port).
start_service "$log" --log warn,swinging_spring=info
# A query parameter drawn as an object is not generated: see the hook's docstring.
SCHEMATHESIS_HOOKS=schemathesis_hooks PYTHONPATH="$PWD/scripts" \
  "$venv/bin/schemathesis" run "${service_base}/openapi.json" \
  -c "${CHECKS:-not_a_server_error,response_schema_conformance,negative_data_rejection}" \
  -n 100 --max-time 300 --seed 20261213 --workers "${SCHEMATHESIS_WORKERS:-2}"
if grep -q "ERROR" "$log"; then
  echo "the service logged errors during fuzzing:" >&2
  grep "ERROR" "$log" | head -20 >&2
  exit 1
fi
