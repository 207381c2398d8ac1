# Sourced by the measurement scripts that load the service (bench.sh,
# soak.sh, capacity.sh): wrk on the machine, and a free loopback port.

# Installs wrk with apt-get when it is missing (as root).
ensure_wrk() {
  if ! command -v wrk >/dev/null; then
    printf -- '-- installing wrk (apt-get)\n' >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null
  fi
}

# A TCP port on 127.0.0.1 that nothing listens on now.
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}
