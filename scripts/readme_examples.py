"""Run the `console` examples of README.md against a running service and
compare their output with the README (or rewrite it with --update).

    python3 scripts/readme_examples.py [--base http://127.0.0.1:8080] [--update]
"""
import argparse
import re
import subprocess
import sys

BLOCK = re.compile(r"```console\n\$ (.*?)\n```", re.S)


def split(block):
    lines = block.split("\n")
    command = []
    for i, line in enumerate(lines):
        command.append(line.rstrip("\\").strip())
        if not line.endswith("\\"):
            return " ".join(command), "\n".join(lines[i + 1:])
    return " ".join(command), ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--readme", default="README.md")
    ap.add_argument("--base", default="http://127.0.0.1:8080")
    ap.add_argument("--update", action="store_true")
    args = ap.parse_args()
    text = open(args.readme, encoding="utf-8").read()
    failures = 0

    def run(match):
        nonlocal failures
        command, expected = split(match.group(1))
        live = command.replace("http://127.0.0.1:8080", args.base)
        got = subprocess.run(live, shell=True, capture_output=True, text=True).stdout.strip()
        if got != expected.strip():
            failures += 1
            print("differs: %s\n  README: %s\n  served: %s" % (command, expected[:300], got[:300]))
        return "```console\n$ %s\n%s\n```" % (match.group(1).split("\n" + expected)[0] if expected else match.group(1), got)

    updated = BLOCK.sub(run, text)
    if args.update:
        open(args.readme, "w", encoding="utf-8").write(updated)
        print("README.md: %d example(s) rewritten" % failures)
        return 0
    print("README examples: %d differ" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
