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
# Env: SPRING_BIN (a binary to test instead of building target/release:
# scripts/service_binary.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '%s\n' "-- $*"; }
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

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
service_port="$(free_port)"
proxy_port="$(free_port)"
export HOST_PORT="$(free_port)"
max_age=2
"$bin" --bind "127.0.0.1:${service_port}" --cache-max-age-s "$max_age" \
  --cors-origins "http://a.example,http://b.example,http://127.0.0.1:${HOST_PORT}" \
  >"$work/service.log" 2>&1 &
service_pid=$!
nginx_pid=""
stop() {
  if [ -n "$nginx_pid" ] && kill -0 "$nginx_pid" 2>/dev/null; then
    kill "$nginx_pid" 2>/dev/null || true
    wait "$nginx_pid" 2>/dev/null || true
  fi
  if kill -0 "$service_pid" 2>/dev/null; then
    kill "$service_pid" 2>/dev/null || true
    wait "$service_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap stop EXIT

# ---- nginx as a CDN: every status kept 10 minutes unless the origin's own
# headers say otherwise (its Cache-Control wins; no-store keeps an answer out)
user_line=""
if [ "$(id -u)" = 0 ]; then user_line="user root;"; fi
mkdir -p "$work/cache" "$work/temp"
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
    listen 127.0.0.1:${proxy_port};
    proxy_cache spring;
    proxy_cache_revalidate on;
    proxy_cache_valid any 10m;
    add_header X-Cache-Status \$upstream_cache_status always;
    add_header X-Upstream-Status \$upstream_status always;
    location /spring/ { proxy_pass http://127.0.0.1:${service_port}/; }
    location / { proxy_pass http://127.0.0.1:${service_port}; }
  }
}
CONF
"$nginx_bin" -e "$work/nginx-error.log" -p "$work" -c "$work/nginx.conf" &
nginx_pid=$!
export PROXY_URL="http://127.0.0.1:${proxy_port}"

say "waiting for the service through ${PROXY_URL}"
up=0
for _ in $(seq 1 60); do
  if ! kill -0 "$service_pid" 2>/dev/null || ! kill -0 "$nginx_pid" 2>/dev/null; then
    echo "the service or nginx exited; their logs:" >&2
    cat "$work/service.log" "$work/nginx-error.log" >&2 2>/dev/null || true
    exit 1
  fi
  if curl -fsS --max-time 2 "${PROXY_URL}/healthz" >/dev/null 2>&1; then
    up=1
    break
  fi
  sleep 0.5
done
if [ "$up" != 1 ]; then
  echo "no answer through nginx within 30 s" >&2
  cat "$work/nginx-error.log" >&2 || true
  exit 1
fi

status=0
say "cache behaviour through nginx"
python3 tests/proxy/cache_test.py --proxy "$PROXY_URL" --max-age "$max_age" || status=1
say "the page and the element under /spring/ in headless Chromium"
BASE_URL="$PROXY_URL" node tests/browser/prefix.mjs || status=1
if [ "$status" != 0 ]; then
  echo "proxy test failed; the last lines of the logs:" >&2
  tail -n 20 "$work/service.log" "$work/nginx-error.log" >&2 || true
fi
exit "$status"
