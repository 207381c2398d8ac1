#!/usr/bin/env python3
"""Summarise cargo-mutants runs as the Markdown table of TESTING.md.

    python3 scripts/mutants_table.py [--fresh FILE ...] RUN [RUN ...]

RUN is a cargo-mutants output directory (`.../mutants.out`). Prints, per
source file, how many mutants were caught, missed, unviable and timed out,
then the missed mutants by name. A mutant of a later RUN replaces the one of
the same name (file, line, column, change) from an earlier RUN: a re-run with
more tests after a first pass. A file named with --fresh keeps only the
results of the last RUN that has any for it (a file whose source changed
between the runs, so that its mutants have other names).
"""

import collections
import json
import os
import sys

KINDS = {
    "CaughtMutant": "caught",
    "MissedMutant": "missed",
    "Unviable": "unviable",
    "Timeout": "timeout",
}


def outcomes(path):
    with open(os.path.join(path, "outcomes.json")) as fh:
        data = json.load(fh)
    for outcome in data["outcomes"]:
        mutant = outcome["scenario"]
        if not isinstance(mutant, dict) or "Mutant" not in mutant:
            continue  # the baseline
        yield mutant["Mutant"], KINDS.get(outcome["summary"], outcome["summary"])


def main(args):
    fresh, paths = set(), []
    while args:
        arg = args.pop(0)
        if arg == "--fresh":
            fresh.add(args.pop(0))
        else:
            paths.append(arg)
    latest = {}
    for path in paths:
        run = list(outcomes(path))
        for file in {mutant["file"] for mutant, _ in run} & fresh:
            latest = {name: v for name, v in latest.items() if v[0] != file}
        for mutant, kind in run:
            latest[mutant["name"]] = (mutant["file"], kind)
    per_file = collections.defaultdict(collections.Counter)
    missed = []
    for name, (file, kind) in latest.items():
        per_file[file][kind] += 1
        if kind == "missed":
            missed.append(name)
    print("| file | mutants | caught | missed | unviable | timeouts |")
    print("| --- | --- | --- | --- | --- | --- |")
    total = collections.Counter()
    for file in sorted(per_file):
        c = per_file[file]
        total.update(c)
        print("| `%s` | %d | %d | %d | %d | %d |" % (
            file, sum(c.values()), c["caught"], c["missed"], c["unviable"], c["timeout"]))
    print("| all | %d | %d | %d | %d | %d |" % (
        sum(total.values()), total["caught"], total["missed"], total["unviable"], total["timeout"]))
    print()
    for name in sorted(missed):
        print("missed:", name)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
