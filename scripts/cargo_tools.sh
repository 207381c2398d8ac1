# Sourced by the scripts that run cargo subcommands from crates.io
# (supply_chain.sh, build_static.sh, sbom.sh): each pinned to a version and
# installed into target/tools when missing, so that a fresh machine builds
# it (nothing is cached by hand). Prints nothing when the tool is there.

tools_root="$PWD/target/tools"
export PATH="$tools_root/bin:$PATH"

# ensure_cargo_tool CRATE VERSION: installs CRATE at VERSION into
# target/tools unless that version is installed there. The tools share one
# build directory, so a crate they have in common at the same version and
# features is compiled once.
ensure_cargo_tool() {
  local crate="$1" version="$2"
  if ! cargo install --list --root "$tools_root" 2>/dev/null | grep -qx "$crate v$version:"; then
    printf -- '-- installing %s %s into %s\n' "$crate" "$version" "$tools_root" >&2
    cargo install --quiet --locked "$crate" --version "$version" --root "$tools_root" \
      --target-dir "$PWD/target/tools-build" >&2
  fi
}
