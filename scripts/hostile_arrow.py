#!/usr/bin/env python3
"""Send malformed Arrow IPC bodies to a release binary and report what it does.

    python3 scripts/hostile_arrow.py target/release/swinging-spring [cases]

Starts the binary with its default flags on a free port, posts the bodies of
the report that led to the framing guard (a few bytes that declare gigabytes)
and `cases` seeded mutations of the valid streams in fuzz/seeds/arrow_columns
(byte flips, 4- and 8-byte words set huge or negative, truncations), and
prints each reported body's status and the VmHWM after it, then the statuses
of the mutations, how often the process died (restarted each time) and the
highest VmHWM seen. Standard library only; the numbers are in TESTING.md.
"""
import http.client
import os
import random
import socket
import subprocess
import sys
import time

REPORTED = [bytes.fromhex("001b0048"), bytes.fromhex("ffffffffffffff7f")]
HUGE32 = [0x7FFFFFFF, 0xFFFFFFFF, 0x80000000, 0x48001B00]
HUGE64 = [0x7FFFFFFFFFFFFFFF, 0xFFFFFFFFFFFFFFFF, 1 << 40, 0x07FFFFFFFFFFFFFF]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(binary):
    port = free_port()
    proc = subprocess.Popen([binary, "--bind", f"127.0.0.1:{port}", "--log", "warn"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    for _ in range(500):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            return proc, port
        except OSError:
            time.sleep(0.02)
    raise SystemExit("the service did not start")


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


def main():
    binary = sys.argv[1]
    cases = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    seed_dir = os.path.join(os.path.dirname(__file__), "..", "fuzz", "seeds", "arrow_columns")
    seeds = [open(os.path.join(seed_dir, n), "rb").read() for n in sorted(os.listdir(seed_dir))]
    for body in REPORTED:
        proc, port = start(binary)
        status = post(port, body)
        print(f"{body.hex()}: status {status}, VmHWM {vmhwm_mb(proc):.1f} MB")
        proc.kill()
        proc.wait()
    rng = random.Random(20261217)
    proc, port = start(binary)
    statuses, deaths, peak = {}, 0, 0.0
    for _ in range(cases):
        status = post(port, mutate(rng, rng.choice(seeds)))
        peak = max(peak, vmhwm_mb(proc))
        if status is None or proc.poll() is not None:
            deaths += 1
            proc.kill()
            proc.wait()
            proc, port = start(binary)
            status = "died"
        statuses[status] = statuses.get(status, 0) + 1
    proc.kill()
    proc.wait()
    print(f"{cases} mutated bodies: {dict(sorted(statuses.items(), key=str))}; "
          f"the process died {deaths} times; highest VmHWM {peak:.1f} MB")


if __name__ == "__main__":
    main()
