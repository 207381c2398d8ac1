#!/usr/bin/env bash
# The service behind a real caching proxy, as a school's CDN or a cluster's
# ingress puts it: nginx from Debian's packages with `proxy_cache`,
# `proxy_cache_revalidate on` and a default lifetime for every status, the
# service at `/` and, mounted under a path prefix, at `/spring/`.
#
#     bash scripts/proxy_test.sh
#
# Then:
#   - tests/proxy/cache_test.py: JSON/Arrow, gzip/plain and two CORS origins
#     never mixed, a HIT for the second visitor without a replayed request id,
#     a stale answer revalidated with a 304, errors never stored, versioned
#     modules immutable, the prefix mount;
#   - tests/browser/prefix.mjs: in headless Chromium, the teaching page at
#     `/spring/` and `<swinging-spring>` on a page of another origin loaded
#     from `/spring/embed/…` call the API under `/spring/` without `api-base`.
#
# nginx: the one on PATH, else Debian's `nginx` package unpacked under
# target/nginx (`apt-get download`, no service started, nothing installed).
# Chromium and the npm packages as scripts/browser_test.sh sets them up.
# The service binds port 0 and reports its port (scripts/start_service.sh);
# nginx and the host page of prefix.mjs are told theirs (free ports; another
# is tried when one is taken first). On a failure, the last lines of the
# service's and nginx's logs.
# Env: SPRING_BIN (a binary to test instead of building target/release:
# scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '%s\n' "-- $*"; }
# shellcheck source=scripts/start_service.sh
source scripts/start_service.sh

# ---- nginx
nginx_bin="$(command -v nginx || true)"
if [ -z "$nginx_bin" ]; then
  nginx_bin="$PWD/target/nginx/usr/sbin/nginx"
  if [ ! -x "$nginx_bin" ]; then
    say "unpacking Debian's nginx into target/nginx (apt-get download)"
    download="$(mktemp -d)"
    if ! (cd "$download" && apt-get download -qq nginx 2>/dev/null); then
      if [ "$(id -u)" != 0 ]; then
        echo "apt-get download nginx failed and this is not root (apt-get update)" >&2
        exit 1
      fi
      apt-get update -qq
      (cd "$download" && apt-get download -qq nginx 2>/dev/null)
    fi
    mkdir -p target/nginx
    dpkg -x "$download"/nginx_*.deb target/nginx
    rm -rf "$download"
  fi
fi
say "$("$nginx_bin" -v 2>&1)"

# ---- Chromium, node packages (the prefix test)
export CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$CHROMIUM" ]; then
  echo "$CHROMIUM is missing: run scripts/browser_test.sh first (it installs Chromium)" >&2
  exit 1
fi
if [ ! -d tests/browser/node_modules/playwright-core ]; then
  say "npm ci (tests/browser)"
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
fi

# ---- the service
source scripts/service_binary.sh
work="$(mktemp -d -t swinging-spring-proxy.XXXXXX)"
nginx_pid=""
stop_nginx() {
  if [ -n "$nginx_pid" ]; then
    if ! service_exited "$nginx_pid"; then kill "$nginx_pid" 2>/dev/null || true; fi
    wait "$nginx_pid" 2>/dev/null || true
    nginx_pid=""
  fi
}
on_exit() {
  local status=$?
  service_log_on_failure "$status"
  if [ "$status" != 0 ] && [ -s "$work/nginx-error.log" ]; then
    echo "-- the last 20 lines of nginx's error log:" >&2
    tail -n 20 "$work/nginx-error.log" >&2
  fi
  stop_nginx
  stop_service || true
  rm -rf "$work"
}
trap on_exit EXIT

# The host page's origin must be among the service's CORS origins before it
# starts: three candidate ports, all allowed; prefix.mjs serves on the first
# one it can bind.
host_ports=()
host_origins=""
for _ in 1 2 3; do
  host_ports+=("$(free_port)")
  host_origins+=",http://127.0.0.1:${host_ports[-1]}"
done
HOST_PORT="$(IFS=,; echo "${host_ports[*]}")"
export HOST_PORT
max_age=2
start_service "$work/service.log" --cache-max-age-s "$max_age" \
  --cors-origins "http://a.example,http://b.example${host_origins}"
say "the service listens on ${service_base}"

# ---- nginx as a CDN: every status kept 10 minutes unless the origin's own
# headers say otherwise (its Cache-Control wins; no-store keeps an answer out)
user_line=""
if [ "$(id -u)" = 0 ]; then user_line="user root;"; fi
mkdir -p "$work/cache" "$work/temp"
write_nginx_conf() { # port
  cat >"$work/nginx.conf" <<CONF
${user_line}
worker_processes 1;
daemon off;
pid ${work}/nginx.pid;
error_log ${work}/nginx-error.log warn;
events { worker_connections 256; }
http {
  access_log ${work}/nginx-access.log;
  client_body_temp_path ${work}/temp/body;
  proxy_temp_path ${work}/temp/proxy;
  fastcgi_temp_path ${work}/temp/fastcgi;
  uwsgi_temp_path ${work}/temp/uwsgi;
  scgi_temp_path ${work}/temp/scgi;
  proxy_cache_path ${work}/cache levels=1:2 keys_zone=spring:4m max_size=256m inactive=10m use_temp_path=off;
  server {
    listen 127.0.0.1:${1};
    proxy_cache spring;
    proxy_cache_revalidate on;
    proxy_cache_valid any 10m;
    add_header X-Cache-Status \$upstream_cache_status always;
    add_header X-Upstream-Status \$upstream_status always;
    location /spring/ { proxy_pass ${service_base}/; }
    location / { proxy_pass ${service_base}; }
  }
}
CONF
}

# nginx must be told its port: a free one, and another when it was taken
# before nginx bound it (nginx logs `Address already in use`).
up=0
for attempt in 1 2 3 4 5; do
  proxy_port="$(free_port)"
  export PROXY_URL="http://127.0.0.1:${proxy_port}"
  write_nginx_conf "$proxy_port"
  : >"$work/nginx-error.log"
  "$nginx_bin" -e "$work/nginx-error.log" -p "$work" -c "$work/nginx.conf" &
  nginx_pid=$!
  say "waiting for the service through ${PROXY_URL}"
  clash=0
  for _ in $(seq 1 60); do
    check_service
    if grep -q "Address already in use" "$work/nginx-error.log"; then
      clash=1
      break
    fi
    if service_exited "$nginx_pid"; then
      status=0
      wait "$nginx_pid" || status=$?
      nginx_pid=""
      echo "nginx exited with status $status before it answered" >&2
      exit 1
    fi
    if curl -fsS --max-time 2 "${PROXY_URL}/healthz" >/dev/null 2>&1; then
      up=1
      break
    fi
    sleep 0.5
  done
  if [ "$up" = 1 ]; then break; fi
  if [ "$clash" = 1 ]; then
    stop_nginx
    say "nginx: port ${proxy_port} was taken before it bound it (attempt ${attempt} of 5); another port"
    continue
  fi
  echo "no answer from ${service_base}/healthz through nginx at ${PROXY_URL} within 30 s" >&2
  exit 1
done
if [ "$up" != 1 ]; then
  echo "nginx found no free port in 5 attempts" >&2
  exit 1
fi

status=0
say "cache behaviour through nginx"
python3 tests/proxy/cache_test.py --proxy "$PROXY_URL" --max-age "$max_age" || status=1
say "the page and the element under /spring/ in headless Chromium"
BASE_URL="$PROXY_URL" node tests/browser/prefix.mjs || status=1
if [ "$status" != 0 ]; then
  echo "proxy test failed" >&2
fi
exit "$status"
