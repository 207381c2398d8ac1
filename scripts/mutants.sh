#!/usr/bin/env bash
# Mutation testing (cargo-mutants) of the modules that decide the service's
# safety and correctness (the groups below: admission and shedding, error
# mapping, the regime, trajectory sampling), and of the lines a change touched.
# Fails on any mutant that the tests do not catch, unless .cargo/mutants.toml
# names it as equivalent (with the reason).
#
#   bash scripts/mutants.sh                  # every group, whole (about 16 minutes on 2 cores)
#   bash scripts/mutants.sh regime           # the groups named, whole
#   bash scripts/mutants.sh --since COMMIT   # what changed since COMMIT (CI)
#
# `--since COMMIT` (.ci/run passes the commit in .ci/last-passed, the last one
# whose CI passed) runs:
#   - whole, every group whose files (its mutated files, the test files that
#     kill its mutants, .cargo/mutants.toml) differ between COMMIT and the
#     working tree, or whose definition below differs from COMMIT's: a group
#     none of whose inputs changed keeps the outcome of the last passing run;
#   - `cargo mutants --in-diff` of the other Rust lines under src/ that
#     changed (but src/main.rs, which only the process tests reach, on the
#     release binary), against the unit, API (but its robustness tests),
#     solver and elliptic tests (about 30 s a mutant); at most
#     IN_DIFF_MAX mutants (default 20), spread over the diff (`--shard 0/N`);
#     `bash scripts/mutants.sh --since COMMIT --whole-diff` tests them all.
# A COMMIT that is not an ancestor of HEAD (or is missing) runs every group
# whole, and no in-diff run.
#
# Each group mutates its files and runs only the test targets (and test names)
# that bear on them, so that a mutant costs about 5 s. The mutants are tested
# in place (the source tree is restored after each); the results are in
# target/mutants/<group>/mutants.out/. TESTING.md says what the runs found.
set -euo pipefail
cd "$(dirname "$0")/.."

# shellcheck source=scripts/cargo_tools.sh
source scripts/cargo_tools.sh
ensure_cargo_tool cargo-mutants

# name; files (-f globs); mutant-name filter (-F regex, or empty); test
# targets (built and run for each mutant); test-name filters; the test files
# whose change reruns the group (besides its own files).
groups=(
  "admission; src/http/runtime/solver_pool.rs src/http/runtime/budget.rs; ; --test=api; budget admission; tests/api/budget.rs tests/api/admission.rs"
  "errors; src/http/error/mod.rs src/http/error/from_solver.rs; ; --test=api; error; tests/api/error_mapping.rs tests/api/errors.rs"
  "regime; src/solver/regime.rs; ; --test=solver; regime; tests/solver/regime.rs"
  "sampling; src/solver/trajectory/times.rs src/solver/trajectory/limits.rs; ; --test=solver; trajectory; tests/solver/trajectory.rs tests/solver/trajectory_limits.rs"
)
# The tests an in-diff mutant is run against: the robustness tests (floods,
# memory, SIGTERM of a spawned binary) take minutes and time their answers,
# which an unoptimised mutant build cannot meet; the process tests run the
# release binary.
in_diff_targets=(--lib --test=api --test=solver --test=elliptic)
in_diff_test_args=(--skip robustness)

since="" whole_diff=0 selected=()
while [ $# -gt 0 ]; do
  case "$1" in
    --since) since="${2:?--since needs a commit}"; shift 2 ;;
    --whole-diff) whole_diff=1; shift ;;
    -*) echo "mutants.sh: unknown option $1" >&2; exit 2 ;;
    *) selected+=("$1"); shift ;;
  esac
done

# changed PATH...: whether any PATH differs between $since and the working
# tree in more than comments (`#`, `//`), blank lines and spacing, which
# change no mutant's outcome.
changed() {
  [ -n "$(git diff -w --ignore-blank-lines -I'^\s*(#|//)' "$since" -- "$@")" ]
}

# definition NAME [REV]: the first five fields of group NAME's line in this
# script (at REV when given): what decides its mutants and their tests.
definition() {
  local text
  if [ $# -gt 1 ]; then text="$(git show "$2:scripts/mutants.sh" 2>/dev/null || true)"; else text="$(cat scripts/mutants.sh)"; fi
  grep -E "^  \"$1;" <<<"$text" | cut -d';' -f1-5 | tr -d '"' | sed 's/ *$//' || true
}

run_in_diff=0
if [ -n "$since" ]; then
  if ! git merge-base --is-ancestor "$since" HEAD 2>/dev/null; then
    echo "mutants.sh: $since is not an ancestor of HEAD: every group runs" >&2
    since=""
  else
    run_in_diff=1
    for group in "${groups[@]}"; do
      IFS=';' read -r name files _ _ _ watched <<<"$group"
      name=${name// /}
      read -r -a paths <<<"$files $watched"
      if changed "${paths[@]}" .cargo/mutants.toml; then
        why="its files or .cargo/mutants.toml changed"
      elif [ "$(definition "$name")" != "$(definition "$name" "$since")" ]; then
        why="its definition here changed"
      else
        echo "-- group $name: nothing of it changed since $since (the last passing run's outcome holds)"
        continue
      fi
      selected+=("$name")
      echo "-- group $name: $why since $since"
    done
    if [ ${#selected[@]} -eq 0 ]; then selected=(none); fi
  fi
fi

started=$SECONDS
failed=()
# check_outcome NAME STATUS: records a failure of the run in target/mutants/NAME.
check_outcome() {
  local name="$1" status="$2" out="target/mutants/$1/mutants.out"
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
}

group_files=()
for group in "${groups[@]}"; do
  IFS=';' read -r name files filter targets tests _ <<<"$group"
  name=${name// /} filter=${filter// /}
  read -r -a mutated <<<"$files"
  group_files+=("${mutated[@]}")
  if [ ${#selected[@]} -gt 0 ] && [[ ! " ${selected[*]} " == *" $name "* ]]; then
    continue
  fi
  printf '\n== mutants: %s ==\n' "$name"
  rm -rf "target/mutants/$name" && mkdir -p "target/mutants/$name"
  args=(--in-place --no-shuffle -o "target/mutants/$name")
  for f in "${mutated[@]}"; do args+=(-f "$f"); done
  if [ -n "$filter" ]; then args+=(-F "$filter"); fi
  # The targets go to the build too (-C), so a mutant builds only them.
  for t in $targets; do args+=("-C=$t"); done
  read -r -a test_args <<<"$tests"
  status=0
  cargo mutants "${args[@]}" -- -- "${test_args[@]}" || status=$?
  check_outcome "$name" "$status"
done

if [ "$run_in_diff" = 1 ]; then
  printf '\n== mutants: the lines of src/ changed since %s ==\n' "$since"
  rm -rf target/mutants/in-diff && mkdir -p target/mutants/in-diff
  diff=target/mutants/in-diff/changes.diff
  # The groups' files are mutated whole above when they changed.
  excluded=(":(exclude)src/main.rs")
  for f in "${group_files[@]}"; do excluded+=(":(exclude)$f"); done
  git diff "$since" -- 'src/**.rs' "${excluded[@]}" >"$diff"
  args=(--in-place --no-shuffle --in-diff "$diff" -o target/mutants/in-diff)
  for t in "${in_diff_targets[@]}"; do args+=("-C=$t"); done
  count=0
  if [ -s "$diff" ]; then
    count=$(cargo mutants "${args[@]}" --list | grep -c . || true)
  fi
  if [ "$count" -eq 0 ]; then
    echo "no mutant in the changed lines"
  else
    max="${IN_DIFF_MAX:-20}"
    shards=$(((count + max - 1) / max))
    if [ "$whole_diff" = 1 ] || [ "$shards" -le 1 ]; then
      echo "-- $count mutants"
    else
      echo "-- $count mutants: every ${shards}th tested, $(((count + shards - 1) / shards)) at most (--whole-diff tests them all)"
      args+=(--sharding round-robin --shard "0/$shards")
    fi
    status=0
    cargo mutants "${args[@]}" -- -- "${in_diff_test_args[@]}" || status=$?
    check_outcome in-diff "$status"
  fi
fi

printf '\nmutation testing took %d s\n' $((SECONDS - started))
if [ ${#failed[@]} -gt 0 ]; then
  printf 'FAILED: %s\n' "${failed[@]}"
  exit 1
fi
echo "every mutant caught, or named as equivalent in .cargo/mutants.toml"
