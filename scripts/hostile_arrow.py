#!/usr/bin/env python3
"""Send malformed Arrow IPC bodies to a release binary and report what it does.

    python3 scripts/hostile_arrow.py target/release/swinging-spring [cases]

Starts the binary with its default flags on port 0 (the port it reports in its
`listening` log line; warnings only, with its own start-up lines), posts the bodies of
the report that led to the framing guard (a few bytes that declare gigabytes)
and `cases` seeded mutations of the valid streams in fuzz/seeds/arrow_columns
(byte flips, 4- and 8-byte words set huge or negative, truncations), and
prints each reported body's status and the VmHWM after it, then the statuses
of the mutations, how often the process died (restarted each time) and the
highest VmHWM seen (and the first death's exit status and log). A start that
fails (the process exits, or no `listening` line within 20 s) stops the script
with the log read so far. Standard library only; the numbers are in TESTING.md.
"""
import http.client
import json
import os
import random
import re
import select
import subprocess
import sys
import time

REPORTED = [bytes.fromhex("001b0048"), bytes.fromhex("ffffffffffffff7f")]
HUGE32 = [0x7FFFFFFF, 0xFFFFFFFF, 0x80000000, 0x48001B00]
HUGE64 = [0x7FFFFFFFFFFFFFFF, 0xFFFFFFFFFFFFFFFF, 1 << 40, 0x07FFFFFFFFFFFFFF]
START_LIMIT_S = 20
# The line `listening addr=127.0.0.1:PORT` of target swinging_spring (text format).
LISTENING = re.compile(r" swinging_spring: listening addr=127\.0\.0\.1:(\d+)\s")


def listening_port(line):
    """The port of the service's `listening` line (text or JSON format), or None."""
    found = LISTENING.search(line)
    if found:
        return int(found.group(1))
    if line.startswith("{"):
        try:
            event = json.loads(line)
        except ValueError:
            return None
        addr = event.get("addr", "") if isinstance(event, dict) else ""
        if (event.get("message") == "listening" and event.get("target") == "swinging_spring"
                and addr.startswith("127.0.0.1:") and addr[10:].isdigit()):
            return int(addr[10:])
    return None


def start(binary):
    """Start the service on port 0; returns it and the port its log reports."""
    # --log warn alone would hide the listening line (info, target swinging_spring).
    proc = subprocess.Popen([binary, "--bind", "127.0.0.1:0", "--log", "warn,swinging_spring=info"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    lines, partial = [], b""
    deadline = time.monotonic() + START_LIMIT_S
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            proc.kill()
            proc.wait()
            fail(f"the service logged no `listening` line within {START_LIMIT_S} s (RUST_LOG, "
                 "which overrides --log, hiding target swinging_spring at info?)", lines)
        ready, _, _ = select.select([proc.stderr], [], [], min(left, 0.1))
        # The pipe is never read past the line: later lines stay for log_tail.
        chunk = os.read(proc.stderr.fileno(), 1) if ready else None
        if chunk:
            partial += chunk
            if chunk == b"\n":
                lines.append(partial.decode("utf-8", "replace").rstrip("\n"))
                partial = b""
                port = listening_port(lines[-1])
                if port is not None:
                    return proc, port
        elif chunk == b"" or proc.poll() is not None:
            status = proc.wait()
            fail(f"the service exited before it listened: exit status {status}", lines)


def fail(why, lines):
    print(why, file=sys.stderr)
    print("its log (the last 50 lines):", file=sys.stderr)
    for line in lines[-50:]:
        print(f"  {line}", file=sys.stderr)
    raise SystemExit(1)


def log_tail(proc, count=50):
    """The last lines of the log of a process that has exited (its pipe holds them)."""
    text = proc.stderr.read().decode("utf-8", "replace")
    return text.splitlines()[-count:]


def vmhwm_mb(proc):
    try:
        with open(f"/proc/{proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except FileNotFoundError:
        pass
    return float("nan")


def post(port, body):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    try:
        conn.request("POST", "/envelopes", body=body,
                     headers={"content-type": "application/vnd.apache.arrow.stream"})
        return conn.getresponse().status
    except (OSError, http.client.HTTPException):
        return None
    finally:
        conn.close()


def mutate(rng, seed):
    body = bytearray(seed)
    for _ in range(rng.randint(1, 3)):
        if not body:
            body = bytearray(seed)
        kind = rng.randrange(4)
        at = rng.randrange(len(body))
        if kind == 0:
            body[at] ^= rng.randint(1, 255)
        elif kind == 1:
            del body[rng.randrange(len(body) + 1):]
        elif kind == 2:
            at -= at % 4
            body[at:at + 4] = rng.choice(HUGE32).to_bytes(4, "little")[: len(body) - at]
        else:
            at -= at % 8
            body[at:at + 8] = rng.choice(HUGE64).to_bytes(8, "little")[: len(body) - at]
    return bytes(body)


def stop(proc):
    proc.kill()
    proc.wait()
    proc.stderr.close()


def main():
    binary = sys.argv[1]
    cases = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    seed_dir = os.path.join(os.path.dirname(__file__), "..", "fuzz", "seeds", "arrow_columns")
    seeds = [open(os.path.join(seed_dir, n), "rb").read() for n in sorted(os.listdir(seed_dir))]
    for body in REPORTED:
        proc, port = start(binary)
        status = post(port, body)
        print(f"{body.hex()}: status {status}, VmHWM {vmhwm_mb(proc):.1f} MB")
        stop(proc)
    rng = random.Random(20261217)
    proc, port = start(binary)
    statuses, deaths, peak = {}, 0, 0.0
    for _ in range(cases):
        status = post(port, mutate(rng, rng.choice(seeds)))
        peak = max(peak, vmhwm_mb(proc))
        if status is None or proc.poll() is not None:
            deaths += 1
            proc.kill()
            code = proc.wait()
            if deaths == 1:
                print(f"the first death: exit status {code}; the last lines of its log:")
                for line in log_tail(proc):
                    print(f"  {line}")
            proc.stderr.close()
            proc, port = start(binary)
            status = "died"
        statuses[status] = statuses.get(status, 0) + 1
    stop(proc)
    print(f"{cases} mutated bodies: {dict(sorted(statuses.items(), key=str))}; "
          f"the process died {deaths} times; highest VmHWM {peak:.1f} MB")


if __name__ == "__main__":
    main()
