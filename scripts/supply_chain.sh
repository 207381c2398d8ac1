#!/usr/bin/env bash
# cargo-deny's four checks (deny.toml): advisories against the snapshot of the
# RustSec advisory database, licences, bans (duplicate versions, wildcards)
# and sources. Exits non-zero on a finding that deny.toml does not allow.
#
#     bash scripts/supply_chain.sh
#
# CI has no network beyond the package registries, so the advisories come
# from the snapshot at ../shared/advisory-db (its date in SNAPSHOT;
# SPRING_ADVISORY_SNAPSHOT points elsewhere). cargo-deny reads a git checkout
# at <db-path>/advisory-db-<hash of the database's URL> and asks git for the
# date of its HEAD, so the snapshot's files are committed into a fresh git
# repository there, dated as the snapshot. cargo-deny is installed into
# target/tools when it is missing (about 3 minutes on the 2-core VM).
set -euo pipefail
cd "$(dirname "$0")/.."

# cargo-deny 0.22's directory name for the default database URL
# (https://github.com/RustSec/advisory-db).
DB_DIR_NAME=advisory-db-3157b0e258782691

snapshot="${SPRING_ADVISORY_SNAPSHOT:-../shared/advisory-db}"
[ -f "$snapshot/SNAPSHOT" ] || {
  echo "supply_chain.sh: no advisory snapshot at $snapshot (SNAPSHOT missing)" >&2
  exit 1
}

# shellcheck source=scripts/cargo_tools.sh
source scripts/cargo_tools.sh
ensure_cargo_tool cargo-deny

# The snapshot as a one-commit repository, dated as the snapshot.
dbs="$PWD/target/advisory-dbs"
db="$dbs/$DB_DIR_NAME"
date=$(grep -oE '\(([0-9]{4}-[0-9]{2}-[0-9]{2})\)' "$snapshot/SNAPSHOT" | head -1 | tr -d '()')
[ -n "$date" ] || { echo "supply_chain.sh: no date in $snapshot/SNAPSHOT" >&2; exit 1; }
rm -rf "$db"
mkdir -p "$db"
cp -R "$snapshot/." "$db/"
(
  cd "$db"
  export GIT_AUTHOR_DATE="${date}T00:00:00Z" GIT_COMMITTER_DATE="${date}T00:00:00Z"
  git init --quiet
  git add --all
  git -c user.name=advisory-snapshot -c user.email=advisory-snapshot@localhost \
    -c commit.gpgsign=false commit --quiet --message "$(head -1 SNAPSHOT)"
)
echo "advisory database: $(head -1 "$snapshot/SNAPSHOT")"

# The crates' sources (cargo-deny reads their manifests and licence files).
cargo fetch --locked --quiet
SPRING_ADVISORY_DBS="$dbs" cargo deny --offline --locked --config deny.toml check \
  advisories licenses bans sources
