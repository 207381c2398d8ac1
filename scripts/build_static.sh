#!/usr/bin/env bash
# Builds the statically linked release binary the container image ships
# (glibc's static C runtime, no shared libraries) and prints its path.
# The Dockerfile's build stage uses the same flags.
#
#     bash scripts/build_static.sh      # target/static/x86_64-unknown-linux-gnu/release/swinging-spring
set -euo pipefail
cd "$(dirname "$0")/.."
RUSTFLAGS="-C target-feature=+crt-static" CARGO_TARGET_DIR=target/static \
  cargo build -q --release --locked --target x86_64-unknown-linux-gnu >&2
echo "$PWD/target/static/x86_64-unknown-linux-gnu/release/swinging-spring"
