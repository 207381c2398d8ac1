# Sourced by the measuring scripts (capacity.sh, soak.sh), after
# scripts/start_service.sh: the service run as it is deployed, so that what
# they measure is what runs (the same reading of the deploy files as
# tests/process/memory_limit.rs).
#
#   use_deployed_settings
#       Exports every SPRING_* of deploy/base/configmap.yaml but SPRING_BIND
#       (the scripts bind port 0) and SPRING_LOG_FORMAT (their logs are text).
#   limit_to_deployed_memory
#       Makes a memory cgroup (v2, or v1) at the Deployment's
#       resources.limits.memory, without swap, and sets service_wrapper so
#       that the services started next run in it. Needs root. Sets
#       deployed_cgroup and deployed_limit_bytes.
#   deployed_memory_report
#       The cgroup's limit, peak (v2 memory.peak, v1 max_usage_in_bytes) and
#       OOM kills, one line.
#   release_deployed_memory
#       Removes the cgroup (for an EXIT trap, after stop_service).
# shellcheck shell=bash disable=SC2034

deployed_cgroup=""
deployed_limit_bytes=""

use_deployed_settings() {
  local key value
  while IFS= read -r line; do
    key="${line%%:*}"
    value="${line#*: }"
    value="${value%\"}"
    value="${value#\"}"
    case "$key" in
      SPRING_BIND | SPRING_LOG_FORMAT) ;;
      *) export "$key=$value" ;;
    esac
  done < <(sed -n 's/^ *\(SPRING_[A-Z_]*: .*\)$/\1/p' deploy/base/configmap.yaml)
}

limit_to_deployed_memory() {
  if [ "$(id -u)" != 0 ]; then
    echo "limit_to_deployed_memory: makes a memory cgroup, so it runs as root" >&2
    exit 1
  fi
  local mebibytes
  mebibytes=$(awk '/limits:/ {in_limits = 1} in_limits && /memory:/ {sub(/Mi/, "", $2); print $2; exit}' deploy/base/deployment.yaml)
  deployed_limit_bytes=$((mebibytes * 1024 * 1024))
  local name="swinging-spring-measure-$$"
  if [ -e /sys/fs/cgroup/cgroup.controllers ]; then
    grep -qw memory /sys/fs/cgroup/cgroup.subtree_control || echo +memory >/sys/fs/cgroup/cgroup.subtree_control
    deployed_cgroup="/sys/fs/cgroup/$name"
    mkdir "$deployed_cgroup"
    echo "$deployed_limit_bytes" >"$deployed_cgroup/memory.max"
    [ ! -e "$deployed_cgroup/memory.swap.max" ] || echo 0 >"$deployed_cgroup/memory.swap.max"
  else
    deployed_cgroup="/sys/fs/cgroup/memory/$name"
    mkdir "$deployed_cgroup"
    echo "$deployed_limit_bytes" >"$deployed_cgroup/memory.limit_in_bytes"
    [ ! -e "$deployed_cgroup/memory.memsw.limit_in_bytes" ] || echo "$deployed_limit_bytes" >"$deployed_cgroup/memory.memsw.limit_in_bytes"
  fi
  # A shell that moves itself into the cgroup, then execs the service.
  # shellcheck disable=SC2016 # expanded by that shell
  service_wrapper=(sh -c 'echo $$ >"$0/cgroup.procs" && exec "$@"' "$deployed_cgroup")
}

deployed_memory_report() {
  local peak kills
  if [ -e "$deployed_cgroup/memory.peak" ]; then
    peak=$(cat "$deployed_cgroup/memory.peak")
    kills=$(awk '/^oom_kill / {print $2}' "$deployed_cgroup/memory.events")
  else
    peak=$(cat "$deployed_cgroup/memory.max_usage_in_bytes")
    kills=$(awk '/^oom_kill / {print $2}' "$deployed_cgroup/memory.oom_control")
  fi
  printf 'memory cgroup: limit %d MiB, peak %s MiB, OOM kills %s\n' \
    $((deployed_limit_bytes / 1048576)) "$(awk -v p="$peak" 'BEGIN {printf "%.1f", p / 1048576}')" "${kills:-0}"
}

release_deployed_memory() {
  [ -z "$deployed_cgroup" ] || rmdir "$deployed_cgroup" 2>/dev/null || true
}
