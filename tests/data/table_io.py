"""Write a regenerated reference table, or (with --check) compare it with the
committed one: shared by the generate_*_reference.py scripts."""


def write_or_check(path, text, check):
    """Write `text` to `path`, or compare; return the process exit code."""
    rows = text.count("\n") - 1
    if not check:
        with open(path, "w", newline="\n") as fh:
            fh.write(text)
        print("wrote %d rows to %s" % (rows, path))
        return 0
    try:
        with open(path, newline="") as fh:
            old = fh.read()
    except FileNotFoundError:
        print("CHECK FAILED: %s does not exist" % path)
        return 1
    if old == text:
        print("OK: %s is up to date (%d rows)" % (path, rows))
        return 0
    old_l, new_l = old.splitlines(), text.splitlines()
    print("CHECK FAILED: %s differs from regenerated table" % path)
    print("  committed rows: %d, regenerated rows: %d" % (len(old_l) - 1, len(new_l) - 1))
    shown = 0
    for i in range(max(len(old_l), len(new_l))):
        a = old_l[i] if i < len(old_l) else "<missing>"
        b = new_l[i] if i < len(new_l) else "<missing>"
        if a != b:
            shown += 1
            if shown <= 5:
                print("  line %d:\n    committed:   %s\n    regenerated: %s" % (i + 1, a, b))
    print("  %d differing line(s)" % shown)
    return 1
