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
#   - whole, every group whose inputs differ between COMMIT and the working
#     tree, or whose definition below differs from COMMIT's: a group none of
#     whose inputs changed keeps the outcome of the last passing run. Its
#     inputs are its mutated files, .cargo/mutants.toml, and what its tests
#     are built from (watched_files below: the files holding a test its
#     filters select, as `cargo test -- --list` names them, the test
#     target's files that hold no test, the files these include);
#   - `cargo mutants --in-diff` of the other Rust lines under src/ that
#     changed (but src/main.rs and src/startup/accept.rs, which only the
#     process tests reach, on the release binary), against the unit, API (but
#     its robustness tests), solver, elliptic, memory and decoder tests
#     (about 30 s a mutant); at most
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
# targets (--test=NAME: built and run for each mutant); test-name filters.
groups=(
  "admission; src/http/runtime/solver_pool.rs src/http/runtime/budget.rs; ; --test=api; budget admission"
  "errors; src/http/error/mod.rs src/http/error/from_solver.rs; ; --test=api; error"
  "regime; src/solver/regime.rs; ; --test=solver; regime"
  "sampling; src/solver/trajectory/times.rs src/solver/trajectory/limits.rs; ; --test=solver; trajectory"
)
# The tests an in-diff mutant is run against: the robustness tests (floods,
# memory, SIGTERM of a spawned binary) take minutes and time their answers,
# which an unoptimised mutant build cannot meet; the process tests run the
# release binary.
in_diff_targets=(--lib --test=api --test=solver --test=elliptic --test=memory --test=decoders)
in_diff_test_args=(--skip robustness)
# Left out of the in-diff mutants: memory::cgroup_limit reads the machine's
# cgroup, which no unit test can set; the memory-limit step checks what the
# release binary reads in one (tests/process/memory_limit.rs).
in_diff_excluded=(--exclude-re 'src/memory\.rs:\d+:\d+: replace cgroup_limit ')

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

# definition NAME [REV]: the five fields of group NAME's line in this
# script (at REV when given): what decides its mutants and their tests.
definition() {
  local text
  if [ $# -gt 1 ]; then text="$(git show "$2:scripts/mutants.sh" 2>/dev/null || true)"; else text="$(cat scripts/mutants.sh)"; fi
  grep -E "^  \"$1;" <<<"$text" | cut -d';' -f1-5 | tr -d '"' | sed 's/ *$//' || true
}

# watched_files TARGETS FILTERS: the files the group's tests are built from,
# one a line. For each --test=NAME: the files of tests/NAME/ that hold a test
# the filters select (libtest's substring match, so a filter can select tests
# in files named otherwise: `cargo test -- --list` says which), those that
# hold no test (helpers, the crate root), every file a watched file includes
# (`#[path]`, `include_str!`, `include_bytes!`), and any file of tests/NAME/
# deleted since $since.
watched_files() {
  local targets="$1" filters="$2" t dir name prefix file listed
  local -a names
  read -r -a names <<<"$filters"
  for t in $targets; do
    case "$t" in
      --test=*) t=${t#--test=} ;;
      *) echo "mutants.sh: a group's targets are --test=NAME, not $t" >&2; exit 2 ;;
    esac
    dir=tests/$t
    if ! listed="$(cargo test -q --test "$t" -- --list "${names[@]}" 2>&1)"; then
      printf '%s\nmutants.sh: cannot list the tests of --test=%s\n' "$listed" "$t" >&2
      return 1
    fi
    {
      grep -rL --include='*.rs' -E '#\[(tokio::)?test' "$dir" || true
      sed -n 's/: test$//p' <<<"$listed" |
        while read -r name; do
          # a::b::test is in tests/NAME/a/b.rs, a/b/mod.rs, or (inline
          # modules) the nearest of a.rs, a/mod.rs, main.rs that exists.
          prefix=${name%::*}
          [ "$prefix" = "$name" ] && prefix=""
          while :; do
            for file in "$dir/${prefix//:://}.rs" "$dir/${prefix//:://}/mod.rs"; do
              if [ -n "$prefix" ] && [ -f "$file" ]; then echo "$file"; continue 3; fi
            done
            if [ -z "$prefix" ]; then echo "$dir/main.rs"; break; fi
            case "$prefix" in *::*) prefix=${prefix%::*} ;; *) prefix="" ;; esac
          done
        done
      git diff --name-only --diff-filter=D "$since" -- "$dir"
    } | sort -u | while read -r file; do
      echo "$file"
      [ -f "$file" ] || continue
      { grep -oE '(#\[path = |include_str!\(|include_bytes!\()"[^"]+"' "$file" || true; } | sed -E 's/.*"([^"]+)"/\1/' |
        while read -r included; do realpath -m --relative-to=. "$(dirname "$file")/$included"; done
    done | sort -u
  done
}

run_in_diff=0
if [ -n "$since" ]; then
  if ! git merge-base --is-ancestor "$since" HEAD 2>/dev/null; then
    echo "mutants.sh: $since is not an ancestor of HEAD: every group runs" >&2
    since=""
  else
    run_in_diff=1
    mkdir -p target/mutants
    for group in "${groups[@]}"; do
      IFS=';' read -r name files _ targets tests <<<"$group"
      name=${name// /}
      read -r -a paths <<<"$files"
      watched_files "$targets" "$tests" >"target/mutants/$name.watched" || exit 2
      mapfile -t watched <"target/mutants/$name.watched"
      if changed "${paths[@]}" "${watched[@]}" .cargo/mutants.toml; then
        why="its files, its tests' files or .cargo/mutants.toml changed"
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
  excluded=(":(exclude)src/main.rs" ":(exclude)src/startup/accept.rs")
  for f in "${group_files[@]}"; do excluded+=(":(exclude)$f"); done
  git diff "$since" -- 'src/**.rs' "${excluded[@]}" >"$diff"
  # A mutant whose tests never finish (a body that never ends) is caught at
  # 2.5 times the unmutated run's time rather than cargo-mutants' 5 times.
  args=(--in-place --no-shuffle --in-diff "$diff" -o target/mutants/in-diff --timeout-multiplier 2.5 "${in_diff_excluded[@]}")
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
