#!/usr/bin/env bash
# Builds the statically linked release binary the container image ships
# (glibc's static C runtime, no shared libraries) and prints its path.
# Built with `cargo auditable`, which embeds the list of crates compiled in
# (a `.dep-v0` section) for scanners of deployed binaries; installed into
# target/tools when missing. The Dockerfile's build stage does the same.
#
#     bash scripts/build_static.sh      # target/static/x86_64-unknown-linux-gnu/release/swinging-spring
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/cargo_tools.sh
source scripts/cargo_tools.sh
ensure_cargo_tool cargo-auditable
RUSTFLAGS="-C target-feature=+crt-static" CARGO_TARGET_DIR=target/static \
  cargo auditable build -q --release --locked --target x86_64-unknown-linux-gnu >&2
echo "$PWD/target/static/x86_64-unknown-linux-gnu/release/swinging-spring"
