# Sourced by the scripts that start the service, after scripts/service_binary.sh
# (which sets `bin`): how to start it, learn its port, notice its exit and show
# its log, said once.
#
#   start_service LOG [ARGS...]
#       Starts `"$bin" --bind 127.0.0.1:0 ARGS...` in the background, stdout and
#       stderr to the file LOG, and returns once the log says
#       `listening addr=127.0.0.1:PORT` (text or JSON format): the kernel picks
#       the port as the service binds it, so two services never race for one.
#       Sets service_pid, service_port, service_base (http://127.0.0.1:PORT) and
#       service_log. When the service exits first, or SERVICE_START_LIMIT_S
#       (20) seconds pass, prints why and the log's last lines and exits the
#       script with the service's exit status (1 on a timeout). The listening
#       line is logged at info by target `swinging_spring`: instead of
#       `--log warn`, pass `--log warn,swinging_spring=info` (the service's own
#       few lines at info, the per-request lines of target tower_http still
#       out); RUST_LOG, when set, overrides --log. With LOG /dev/null (a sink
#       measured for its cost) the port is read from the kernel's table of
#       sockets instead.
#   service_wrapper=(taskset -c 0)
#       A command the binary runs under (one that execs it: env, taskset), for
#       the next start_service calls; empty by default.
#   service_exited [PID]
#       Whether the process (the service by default; a child of the script)
#       has exited: a zombie not yet reaped, or gone. (`kill -0` succeeds on a
#       zombie.)
#   check_service
#       For wait loops: when the service has exited, prints its exit status and
#       its log's last lines and exits the script with that status.
#   stop_service
#       SIGTERM, at most 10 s to exit (then SIGKILL), reaped. Returns 1, after
#       printing why and the log's last lines, when the service had exited on
#       its own or did not exit 0.
#   service_log_on_failure [STATUS]
#       When STATUS ($? by default) is not 0: the last 50 lines of the log (once
#       per start).
#   service_on_exit
#       For an EXIT trap, alone or first in one (`trap 'service_on_exit;
#       rm -rf "$work"' EXIT`): service_log_on_failure with the script's status,
#       then stop_service; never fails, so the rest of the trap runs.
#   free_port
#       A loopback port nothing listens on now, for a server that must be told
#       its port (nginx): another process may take it before that server binds
#       it, so a caller retries with another port when the bind fails.

# The service_* variables are for the scripts that source this file; `bin` is
# theirs (scripts/service_binary.sh sets it).
# shellcheck shell=bash disable=SC2034,SC2154

service_pid=
service_port=
service_base=
service_log=
service_log_shown=
service_wrapper=()

service_exited() {
  local pid="${1:-$service_pid}" stat state parent
  [ -n "$pid" ] || return 0
  # The state and the parent's pid follow the command's name, which is in
  # parentheses and may itself hold spaces or parentheses.
  stat="$(cat "/proc/$pid/stat" 2>/dev/null)" || return 0
  stat="${stat##*) }"
  state="${stat%% *}"
  stat="${stat#* }"
  parent="${stat%% *}"
  # Bash reaps an exited child by itself, and its pid may then be reused:
  # a process that is not this script's child is not the one started.
  [ "$parent" = "$$" ] || return 0
  case "$state" in
  Z | X | '') return 0 ;;
  *) return 1 ;;
  esac
}

service_log_on_failure() {
  local status="${1:-$?}"
  if [ "$status" = 0 ] || [ -n "$service_log_shown" ] || [ -z "$service_log" ] ||
    [ "$service_log" = /dev/null ]; then
    return 0
  fi
  service_log_shown=1
  if [ -f "$service_log" ]; then
    echo "-- the last 50 lines of the service's log ($service_log):" >&2
    tail -n 50 "$service_log" >&2
  else
    echo "-- the service's log $service_log is missing" >&2
  fi
}

# Reaps the exited service, prints MESSAGE, its exit status and its log, and
# exits the script with that status (with 1 if it is 0 or if EXIT is given).
service_failed() { # MESSAGE [EXIT]
  local status=0
  wait "$service_pid" 2>/dev/null || status=$?
  echo "the service (pid $service_pid) $1: exit status $status" >&2
  service_pid=
  service_log_on_failure 1
  if [ "$status" = 0 ] || [ -n "${2:-}" ]; then status="${2:-1}"; fi
  exit "$status"
}

check_service() {
  if [ -n "$service_pid" ] && service_exited; then
    service_failed "exited"
  fi
}

# The port of the service's listening socket on 127.0.0.1, from its log.
port_from_log() { # LOG
  # Something after the port: the line is whole (text: ` kernel=…`; JSON: `"`).
  awk '
    / swinging_spring: listening addr=127\.0\.0\.1:[0-9]+[^0-9]/ {
      sub(/.* listening addr=127\.0\.0\.1:/, ""); sub(/[^0-9].*/, ""); print; exit
    }
    /"message":"listening"/ && /"target":"swinging_spring"/ && /"addr":"127\.0\.0\.1:[0-9]+"/ {
      sub(/.*"addr":"127\.0\.0\.1:/, ""); sub(/[^0-9].*/, ""); print; exit
    }' "$1"
}

# The port of a socket of PID listening on 127.0.0.1, from the kernel's table.
port_from_kernel() { # PID
  local link inodes=" " line
  for link in "/proc/$1/fd/"*; do
    link="$(readlink "$link" 2>/dev/null)" || continue
    case "$link" in socket:\[*\]) inodes+="${link//[^0-9]/} " ;; esac
  done
  # /proc/net/tcp: local address (hex IP:port), state (0A: LISTEN), inode.
  line="$(awk -v inodes="$inodes" '$4 == "0A" && $2 ~ /^0100007F:/ && index(inodes, " " $10 " ") {
    print substr($2, 10); exit }' /proc/net/tcp)"
  if [ -n "$line" ]; then echo "$((16#$line))"; fi
}

start_service() { # LOG [ARGS...]
  local log="$1" limit="${SERVICE_START_LIMIT_S:-20}" started="$SECONDS"
  shift
  service_log="$log"
  service_log_shown=
  service_port=
  service_base=
  # Emptied here, not by the background job's own redirection, which may come
  # after the first look below: a port left in the file by an earlier run
  # must not be read.
  : >"$log"
  ${service_wrapper[@]+"${service_wrapper[@]}"} "$bin" --bind 127.0.0.1:0 "$@" >>"$log" 2>&1 &
  service_pid=$!
  while :; do
    if [ "$log" = /dev/null ]; then
      service_port="$(port_from_kernel "$service_pid")"
    else
      service_port="$(port_from_log "$log")"
    fi
    [ -z "$service_port" ] || break
    if service_exited; then
      service_failed "exited before it listened"
    fi
    if [ $((SECONDS - started)) -ge "$limit" ]; then
      kill -KILL "$service_pid" 2>/dev/null || true
      service_failed "logged no \`listening addr=127.0.0.1:PORT\` within ${limit} s (a --log or RUST_LOG filter that hides target swinging_spring at info?); killed" 1
    fi
    sleep 0.05
  done
  service_base="http://127.0.0.1:${service_port}"
}

stop_service() {
  [ -n "$service_pid" ] || return 0
  local pid="$service_pid" status=0 why=""
  service_pid=
  if service_exited "$pid"; then
    why="had exited on its own"
  else
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 200); do
      service_exited "$pid" && break
      sleep 0.05
    done
    if ! service_exited "$pid"; then
      why="did not exit within 10 s of SIGTERM: killed"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  wait "$pid" 2>/dev/null || status=$?
  if [ -z "$why" ] && [ "$status" != 0 ]; then why="exited after SIGTERM"; fi
  if [ -n "$why" ]; then
    echo "the service (pid $pid) $why: exit status $status" >&2
    service_log_on_failure 1
    return 1
  fi
}

service_on_exit() {
  service_log_on_failure "$?"
  stop_service || true
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}
