# Sourced by the scripts that start the service; sets `bin` to the binary they test.
#
# SPRING_BIN, when set, names it: .ci/run builds the statically linked release
# binary once (scripts/build_static.sh, the one the container image ships) and
# every later step tests that one; set it by hand to test an earlier release and
# see what a check catches. Otherwise `cargo build --release` builds
# target/release/swinging-spring, as the README's `cargo run --release` does.
if [ -n "${SPRING_BIN:-}" ]; then
  bin="$SPRING_BIN"
  if [ ! -x "$bin" ]; then
    echo "SPRING_BIN=$bin is not an executable file" >&2
    exit 1
  fi
else
  cargo build -q --release --locked
  bin="$PWD/target/release/swinging-spring"
fi
