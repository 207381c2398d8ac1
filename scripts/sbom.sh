#!/usr/bin/env bash
# The release binary's bill of materials: CycloneDX 1.5 JSON by
# cargo-cyclonedx (the binary's crates for x86_64 Linux with the default
# features, build-time dependencies left out), then checked by
# scripts/sbom_check.py: valid against the schema, each component with
# version, licence and purl, and every crate that `cargo auditable` embedded
# in the binary listed.
#
#     bash scripts/sbom.sh    # writes target/sbom/swinging-spring.cdx.json
#
# Uses the static release binary ($SPRING_BIN, else scripts/build_static.sh
# builds it). cargo-cyclonedx is installed into target/tools when missing
# (a few minutes on the 2-core VM); the validator into target/sbom-venv.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/cargo_tools.sh
source scripts/cargo_tools.sh
ensure_cargo_tool cargo-cyclonedx
bin="${SPRING_BIN:-$(bash scripts/build_static.sh)}"
venv=target/sbom-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import cyclonedx.validation.json' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "cyclonedx-python-lib[json-validation]==11.14.0"
fi
out=target/sbom
mkdir -p "$out"
# Reproducible: the timestamp is the last commit's.
SOURCE_DATE_EPOCH="$(git log -1 --format=%ct 2>/dev/null || echo 0)" \
  cargo cyclonedx --quiet --format json --spec-version 1.5 --describe binaries \
  --target x86_64-unknown-linux-gnu --no-build-deps
mv swinging-spring_bin.cdx.json "$out/swinging-spring.cdx.json"
version="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["packages"][0]["version"])')"
"$venv/bin/python" scripts/sbom_check.py "$out/swinging-spring.cdx.json" "$bin" "$version"
echo "$PWD/$out/swinging-spring.cdx.json"
