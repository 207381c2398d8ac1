# Sourced by the measurement scripts that load the service (bench.sh,
# soak.sh, capacity.sh): wrk on the machine. (They start the service with
# scripts/start_service.sh, on port 0.)

# Installs wrk with apt-get when it is missing (as root).
ensure_wrk() {
  if ! command -v wrk >/dev/null; then
    printf -- '-- installing wrk (apt-get)\n' >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null
  fi
}

