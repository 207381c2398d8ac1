"""Checks the service's SBOM (CycloneDX JSON, written by scripts/sbom.sh).

    python scripts/sbom_check.py SBOM.cdx.json BINARY VERSION

1. Valid against the CycloneDX 1.5 JSON schema (cyclonedx-python-lib's strict
   validator, not ours).
2. Describes the service: metadata.component is swinging-spring at VERSION,
   licence MIT.
3. Every component has a name, a version, a licence and a purl
   pkg:cargo/NAME@VERSION.
4. Lists every crate compiled into BINARY: the runtime packages of the list
   that `cargo auditable` embedded in it (its .dep-v0 section, zlib-compressed
   JSON, read with objcopy), each at the same version.

Prints the component count; exits 1 with the reasons otherwise.
"""
import json
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

from cyclonedx.schema import SchemaVersion
from cyclonedx.validation.json import JsonStrictValidator


def embedded_packages(binary):
    """The (name, version) of each runtime package cargo auditable embedded."""
    with tempfile.TemporaryDirectory() as tmp:
        section = Path(tmp) / "dep-v0"
        subprocess.run(
            ["objcopy", "--dump-section", f".dep-v0={section}", binary, str(Path(tmp) / "copy")],
            check=True,
        )
        packages = json.loads(zlib.decompress(section.read_bytes()))["packages"]
    return {(p["name"], p["version"]) for p in packages if p.get("kind", "runtime") == "runtime"}


def main():
    sbom_path, binary, version = sys.argv[1:4]
    text = Path(sbom_path).read_text()
    problems = []
    error = JsonStrictValidator(SchemaVersion.V1_5).validate_str(text)
    if error is not None:
        problems.append(f"not valid CycloneDX 1.5: {error}")
    sbom = json.loads(text)
    service = sbom.get("metadata", {}).get("component", {})
    if (service.get("name"), service.get("version")) != ("swinging-spring", version):
        problems.append(f"metadata.component is {service.get('name')}@{service.get('version')}")
    if [lic.get("expression") for lic in service.get("licenses", [])] != ["MIT"]:
        problems.append(f"the service's licence is {service.get('licenses')}")
    components = sbom.get("components", [])
    listed = set()
    for c in components:
        name, ver = c.get("name"), c.get("version")
        listed.add((name, ver))
        if not name or not ver:
            problems.append(f"a component without name or version: {c.get('bom-ref')}")
        if c.get("purl") != f"pkg:cargo/{name}@{ver}":
            problems.append(f"{name}@{ver}: purl {c.get('purl')!r}")
        licences = [lic.get("expression") or lic.get("license", {}).get("id") for lic in c.get("licenses", [])]
        if not any(licences):
            problems.append(f"{name}@{ver}: no licence")
    compiled = embedded_packages(binary) - {("swinging-spring", version)}
    missing = sorted(compiled - listed)
    if missing:
        problems.append(f"compiled into the binary but not in the SBOM: {missing}")
    if problems:
        print("SBOM check failed:", *problems, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print(
        f"SBOM valid (CycloneDX {sbom['specVersion']}): {len(components)} components, "
        f"each with version, licence and purl; all {len(compiled)} crates compiled into the binary listed "
        f"({len(listed - compiled)} more: proc-macros and what they use, run at compile time)"
    )


if __name__ == "__main__":
    main()
