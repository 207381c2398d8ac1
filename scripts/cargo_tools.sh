# The cargo subcommands from crates.io that the scripts run, each pinned to
# one version here (the only place the versions are written), installed into
# target/tools when missing, so that a fresh machine builds them (nothing is
# cached by hand).
#
# Sourced by the scripts that run one (build_static.sh, supply_chain.sh,
# sbom.sh, mutants.sh): `ensure_cargo_tool CRATE` prints nothing when the tool
# is there. Run as a command, it installs the tools named (all when none is):
#
#     bash scripts/cargo_tools.sh [CRATE...]
#
# .ci/run starts that at nice 19 in the background at its start, so the tools
# compile on the core that single-process steps leave idle; an install holds
# target/tools/.lock, so a script that needs a tool the background job is still
# building waits for it instead of building it a second time.

declare -A CARGO_TOOL_VERSION=(
  [cargo-auditable]=0.7.7
  [cargo-mutants]=27.0.0
  [cargo-deny]=0.22.2
  [cargo-cyclonedx]=0.5.10
)
# The order of a background install: the tool CI needs first, first.
CARGO_TOOLS_IN_ORDER=(cargo-auditable cargo-mutants cargo-deny cargo-cyclonedx)

tools_root="$PWD/target/tools"
export PATH="$tools_root/bin:$PATH"

# ensure_cargo_tool CRATE: installs CRATE at its pinned version into
# target/tools unless that version is installed there. The tools share one
# build directory, so a crate they have in common at the same version and
# features is compiled once.
ensure_cargo_tool() {
  local crate="$1" version="${CARGO_TOOL_VERSION[$1]:-}"
  if [ -z "$version" ]; then
    echo "cargo_tools.sh: no pinned version for $crate" >&2
    return 1
  fi
  mkdir -p "$tools_root"
  (
    flock 9
    if ! cargo install --list --root "$tools_root" 2>/dev/null | grep -qx "$crate v$version:"; then
      printf -- '-- installing %s %s into %s\n' "$crate" "$version" "$tools_root" >&2
      cargo install --quiet --locked "$crate" --version "$version" --root "$tools_root" \
        --target-dir "$PWD/target/tools-build" >&2
    fi
  ) 9>"$tools_root/.lock"
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  cd "$(dirname "$0")/.."
  tools_root="$PWD/target/tools"
  export PATH="$tools_root/bin:$PATH"
  if [ $# -eq 0 ]; then set -- "${CARGO_TOOLS_IN_ORDER[@]}"; fi
  for crate in "$@"; do
    started=$SECONDS
    ensure_cargo_tool "$crate"
    printf -- '-- %s %s ready (%d s)\n' "$crate" "${CARGO_TOOL_VERSION[$crate]}" $((SECONDS - started)) >&2
  done
fi
