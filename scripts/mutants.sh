#!/usr/bin/env bash
# Mutation testing (cargo-mutants) of the modules that decide the service's
# safety and correctness: admission and shedding, error mapping, limits, the
# regime, trajectory sampling. Fails on any mutant that the tests do not catch,
# unless .cargo/mutants.toml names it as equivalent (with the reason).
#
# Each group mutates its files and runs only the test targets (and test names)
# that bear on them, so that the whole fits in about 10 minutes on 2 cores;
# TESTING.md says what a wider run found, and how to run one.
#
#   bash scripts/mutants.sh            # every group
#   bash scripts/mutants.sh regime     # the groups named
#
# The mutants are tested in place (the source tree is restored after each);
# the results are in target/mutants/<group>/mutants.out/.
set -euo pipefail
cd "$(dirname "$0")/.."

version=27.0.0
if [ "$(cargo mutants --version 2>/dev/null || true)" != "cargo-mutants $version" ]; then
  cargo install --locked "cargo-mutants@$version"
fi

# name; files (-f globs); mutant-name filter (-F regex, or empty); test
# targets (built and run for each mutant); test-name filters.
groups=(
  "admission; src/http/runtime/solver_pool.rs src/http/runtime/budget.rs; ; --test=api; budget admission"
  "errors; src/http/error/mod.rs src/http/error/from_solver.rs; ; --test=api; error"
  "regime; src/solver/regime.rs; ; --test=solver; regime"
  "sampling; src/solver/trajectory/times.rs src/solver/trajectory/limits.rs; ; --test=solver; trajectory"
)

selected=("$@")
started=$SECONDS
failed=()
for group in "${groups[@]}"; do
  IFS=';' read -r name files filter targets tests <<<"$group"
  name=${name// /} filter=${filter// /}
  if [ ${#selected[@]} -gt 0 ] && [[ ! " ${selected[*]} " == *" $name "* ]]; then
    continue
  fi
  printf '\n== mutants: %s ==\n' "$name"
  rm -rf "target/mutants/$name" && mkdir -p "target/mutants/$name"
  args=(--in-place --no-shuffle -o "target/mutants/$name")
  for f in $files; do args+=(-f "$f"); done
  if [ -n "$filter" ]; then args+=(-F "$filter"); fi
  # The targets go to the build too (-C), so a mutant builds only them.
  for t in $targets; do args+=("-C=$t"); done
  read -r -a test_args <<<"$tests"
  status=0
  cargo mutants "${args[@]}" -- -- "${test_args[@]}" || status=$?
  out="target/mutants/$name/mutants.out"
  # The exit status says timeouts before missed mutants: read the lists.
  if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
    failed+=("$name: cargo mutants exited $status")
  fi
  if [ -s "$out/missed.txt" ]; then
    failed+=("$name: missed mutants ($out/missed.txt)")
    echo "missed:"
    cat "$out/missed.txt"
  fi
  if [ -s "$out/timeout.txt" ]; then
    # A mutant whose tests never finish is caught by the timeout.
    echo "timed out (counted as caught):"
    cat "$out/timeout.txt"
  fi
done

printf '\nmutation testing took %d s\n' $((SECONDS - started))
if [ ${#failed[@]} -gt 0 ]; then
  printf 'FAILED: %s\n' "${failed[@]}"
  exit 1
fi
echo "every mutant caught, or named as equivalent in .cargo/mutants.toml"
