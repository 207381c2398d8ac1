"""The "exactly one of" rules: the served schema and the live service agree.

    python exactly_one_of.py http://127.0.0.1:8080

Each request body below is checked twice: against the served OpenAPI document's
schema for that body (with `jsonschema`, Draft 2020-12, which OpenAPI 3.1 uses),
and by posting it to the service. A body with exactly one form of each choice
must be schema-valid and answered 200; a body with none, two, a mix, or a form's
key sent as `null` must be schema-invalid and answered 422. A disagreement
means the schema and the service describe different bodies.
"""

from __future__ import annotations

import json
import sys
import urllib.error
import urllib.request

from jsonschema import Draft202012Validator
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT202012

INV = {"n": 1.0, "j": 0.3, "h": 0.05}
AMPS = {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}
BOB = {"g": 9.81, "length": 1.0, "x": 0.02, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.01, "vz": 0.0}
SPRING = {"g": 9.81, "length": 1.0}

# (path, body, valid): valid bodies give exactly one form of every choice.
STATE = [
    ({"invariants": INV}, True),
    ({"amplitudes": AMPS, "alpha": 0.3}, True),
    ({"invariants": INV, "alpha": None}, True),
    ({}, False),
    ({"alpha": 0.5}, False),
    ({"invariants": INV, "amplitudes": AMPS}, False),
    ({"invariants": INV, "amplitudes": None}, False),
    ({"invariants": None}, False),
]
TRAJECTORY = [
    ({"state": {"invariants": INV}, "times": [0.0, 0.5]}, True),
    ({"state": {"amplitudes": AMPS}, "t_end": 2.0, "samples": 3}, True),
    ({"state": {"amplitudes": AMPS}, "t_end": 2.0, "t_start": 1.0, "samples": 3}, True),
    ({"state": {"pendulum": BOB}, "model": "full", "periods": 1.0, "samples": 3}, True),
    ({"state": {"pendulum": BOB}, "periods": 1.0, "t_start": 2.5, "samples": 3}, True),
    ({"state": {"invariants": INV}, "spring": SPRING, "model": "cubic", "periods": 1.0, "samples": 2}, True),
    ({"state": {"invariants": INV}, "model": None, "method": None, "times": [1.0]}, True),
    ({"state": {}, "times": [0.0]}, False),
    ({"state": {"invariants": INV, "pendulum": BOB}, "times": [0.0]}, False),
    ({"state": {"invariants": INV, "amplitudes": None}, "times": [0.0]}, False),
    ({"state": {"invariants": INV}}, False),
    ({"state": {"invariants": INV}, "samples": 3}, False),
    ({"state": {"invariants": INV}, "t_end": 2.0}, False),
    ({"state": {"invariants": INV}, "times": [0.0], "samples": 3}, False),
    ({"state": {"invariants": INV}, "times": [0.0], "t_start": 1.0}, False),
    ({"state": {"invariants": INV}, "t_end": 2.0, "periods": 1.0, "samples": 3}, False),
    ({"state": {"invariants": INV}, "t_end": 2.0, "samples": 3, "t_start": None}, False),
    ({"state": {"invariants": INV}, "periods": None, "t_end": 2.0, "samples": 3}, False),
    ({"state": {"invariants": INV}, "times": []}, False),
]
INVERSE = [
    ({"n": 1.0, "p": 0.9, "precession_deg": 30.0}, True),
    ({"n": 1.0, "p": 0.9, "precession_rad": 0.5, "method": "approximate"}, True),
    ({"n": 1.0, "p": 0.9}, False),
    ({"n": 1.0, "p": 0.9, "precession_deg": 30.0, "precession_rad": 0.5}, False),
    ({"n": 1.0, "p": 0.9, "precession_deg": 30.0, "precession_rad": None}, False),
    ({"n": 1.0, "p": 0.9, "precession_deg": None}, False),
]
CASES = (
    [("/envelope", b, v) for b, v in STATE]
    + [("/precession", b, v) for b, v in STATE]
    + [("/trajectory", b, v) for b, v in TRAJECTORY]
    + [("/trajectory.csv", b, v) for b, v in TRAJECTORY[:3]]
    + [("/inverse", b, v) for b, v in INVERSE]
)


def post(base: str, path: str, body: object) -> int:
    request = urllib.request.Request(
        base + path, data=json.dumps(body).encode(), headers={"content-type": "application/json"}
    )
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            response.read()
            return response.status
    except urllib.error.HTTPError as e:
        e.read()
        return e.code


def main() -> None:
    base = sys.argv[1].rstrip("/")
    with urllib.request.urlopen(base + "/openapi.json", timeout=30) as response:
        document = json.load(response)
    registry = Registry().with_resource(
        "urn:openapi", Resource.from_contents(document, default_specification=DRAFT202012)
    )
    failures = []
    for path, body, valid in CASES:
        ref = document["paths"][path]["post"]["requestBody"]["content"]["application/json"]["schema"]
        validator = Draft202012Validator({"$ref": "urn:openapi" + ref["$ref"]}, registry=registry)
        schema_valid = validator.is_valid(body)
        status = post(base, path, body)
        want = 200 if valid else 422
        if schema_valid != valid or status != want:
            failures.append(
                f"POST {path} {json.dumps(body)}: schema says {'valid' if schema_valid else 'invalid'}, "
                f"service answered {status}; expected {'valid' if valid else 'invalid'} and {want}"
            )
    for failure in failures:
        print("FAIL", failure, file=sys.stderr)
    if failures:
        sys.exit(f"{len(failures)} of {len(CASES)} bodies: schema and service disagree")
    print(f"{len(CASES)} bodies: the schema and the service agree on every one")


if __name__ == "__main__":
    main()
