#!/usr/bin/env bash
# The release binary under the Deployment's memory limit, attacked: the two
# ignored tests of tests/process/memory_limit.rs, which need root (they make a
# memory cgroup, v2 or v1, at `resources.limits.memory` of
# deploy/base/deployment.yaml and run the service in it with the flags of
# deploy/base/configmap.yaml), then the same attacks against the default flags
# without a limit, their peaks printed. A step of .ci/run; SECURITY.md
# ("Memory") has the table.
#
#   sudo bash scripts/memory_limit_test.sh     # about 3 minutes
#
# Env: SPRING_BIN (scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" != 0 ]; then
  echo "memory_limit_test.sh: makes a memory cgroup, so it runs as root" >&2
  exit 1
fi
source scripts/service_binary.sh
SPRING_BIN="$bin" cargo test -q --test process memory_limit -- --ignored --nocapture --test-threads=1
