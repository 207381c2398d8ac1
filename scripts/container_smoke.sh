#!/usr/bin/env bash
# Smoke test of the runtime stage's assumptions without a Docker engine or a
# base image: build the statically linked binary here, put it alone in a
# `FROM scratch` image with podman (chroot isolation), run it as the
# Dockerfile does (non-root, SPRING_BIND=0.0.0.0:PORT), GET /healthz, run the
# image's `healthcheck`, then stop it with SIGTERM and expect exit code 0.
# Limits are lowered explicitly (nofile, nproc): this VM may not raise them in a
# container (runc: "error setting rlimit ... operation not permitted").
#
#     bash scripts/container_smoke.sh      # needs root for apt-get (podman, runc)
#
# Env: SPRING_BIN (the binary to put in the image; it must be statically linked).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v podman >/dev/null || [ ! -x /usr/sbin/runc ]; then
  echo "-- installing podman and runc (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq podman runc >/dev/null
fi
# SPRING_BIN: the static binary .ci/run built already; otherwise built here.
if [ -n "${SPRING_BIN:-}" ]; then
  bin="$SPRING_BIN"
else
  echo "-- static binary (crt-static)"
  bin="$(bash scripts/build_static.sh)"
fi
if ldd "$bin" 2>&1 | grep -q "=>"; then
  echo "the binary is not statically linked:" >&2
  ldd "$bin" >&2
  exit 1
fi
context="$(mktemp -d -t swinging-spring-image.XXXXXX)"
cp "$bin" "$context/swinging-spring"
port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
# The Dockerfile's runtime stage, with the locally built binary: its own
# ARG and LABEL lines (between `FROM scratch` and the binary's COPY).
labels="$(awk '/^FROM scratch/ {on = 1; next} /^COPY --from=builder/ {on = 0} on' Dockerfile)"
grep -q "org.opencontainers.image.revision" <<<"$labels" || { echo "no OCI labels found in the Dockerfile's runtime stage" >&2; exit 1; }
commit="$("$bin" --version | sed -n 's/.*(commit \([^,]*\),.*/\1/p')"
cat >"$context/Containerfile" <<CONTAINERFILE
FROM scratch
${labels}
COPY swinging-spring /swinging-spring
USER 65532:65532
ENV SPRING_BIND=0.0.0.0:${port} SPRING_LOG_FORMAT=json
EXPOSE ${port}
ENTRYPOINT ["/swinging-spring"]
CONTAINERFILE
image="localhost/swinging-spring-smoke:latest"
echo "-- podman build --isolation=chroot"
podman build -q --isolation=chroot --build-arg SPRING_GIT_COMMIT="$commit" \
  --build-arg SOURCE_URL="https://example.invalid/swinging-spring" -t "$image" "$context"
name="swinging-spring-smoke-$$"
cleanup() {
  podman --runtime /usr/sbin/runc rm -f "$name" >/dev/null 2>&1 || true
  podman rmi -f "$image" >/dev/null 2>&1 || true
  rm -rf "$context"
}
trap cleanup EXIT
label() { podman image inspect --format "{{ index .Labels \"org.opencontainers.image.$1\" }}" "$image"; }
version="$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)"
echo "-- OCI labels: version $(label version), licenses $(label licenses), revision $(label revision)"
[ "$(label version)" = "$version" ] || { echo "label version $(label version), Cargo.toml $version" >&2; exit 1; }
[ "$(label licenses)" = "MIT" ] || { echo "label licenses $(label licenses)" >&2; exit 1; }
[ "$(label revision)" = "$commit" ] || { echo "label revision $(label revision), the binary's commit $commit" >&2; exit 1; }
[ -n "$(label source)" ] || { echo "no source label" >&2; exit 1; }
echo "-- podman run (host network, port ${port})"
podman --runtime /usr/sbin/runc run -d --name "$name" --network=host \
  --ulimit nofile=1024:1024 --ulimit nproc=1024:1024 "$image" >/dev/null
up=0
for _ in $(seq 1 60); do
  if curl -fsS --max-time 2 "http://127.0.0.1:${port}/healthz" >/dev/null 2>&1; then up=1; break; fi
  sleep 0.5
done
if [ "$up" != 1 ]; then
  echo "the container did not answer /healthz; its log:" >&2
  podman --runtime /usr/sbin/runc logs "$name" >&2 || true
  exit 1
fi
echo "-- GET /healthz: $(curl -fsS "http://127.0.0.1:${port}/healthz")"
echo "-- the image's health check"
podman --runtime /usr/sbin/runc exec "$name" /swinging-spring healthcheck
echo "-- SIGTERM"
podman --runtime /usr/sbin/runc stop -t 20 "$name" >/dev/null
code="$(podman --runtime /usr/sbin/runc inspect -f '{{.State.ExitCode}}' "$name")"
echo "-- exit code ${code}"
[ "$code" = 0 ]
echo "container smoke test passed"
