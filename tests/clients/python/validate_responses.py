"""Validate real answers of the service against its own OpenAPI document with openapi-core.

    python validate_responses.py http://127.0.0.1:8080

Needs openapi-core==0.23.1 and pyarrow (`scripts/contract_check.sh` installs both, in a
venv of their own: openapi-core 0.23 wants openapi-spec-validator < 0.9, which the
other contract checks pin at 0.9.0).

Reads the served `/openapi.json` and, for every operation in it, sends valid requests
(every GET and POST form the operation takes, every media type it answers: JSON, CSV,
SVG and Arrow IPC, and Arrow request bodies for `POST /envelopes`) and at least one
refusal (a 4xx with the JSON error body). Every GET answer with an `ETag` is asked
again with `If-None-Match` set to it, and must be a `304` without a body; an operation
whose 200 carries an `ETag` must declare the 304 and vice versa. Every response is
validated by openapi-core's response validation against the document: the status is
one the operation declares, the media type one of that status, the body conforms to
its schema, and the declared headers (required ones present) to theirs.

The list of operations is read from the served document: an operation without a call
here, or a call here for an operation the document no longer has, fails.

Prints one line per checked response and a summary; exits 1 on any invalid response
(with openapi-core's error), 2 if the service cannot be reached.
"""

from __future__ import annotations

import gzip
import http.client
import io
import json
import sys
import urllib.parse
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pyarrow as pa
import pyarrow.ipc
from openapi_core import Config, OpenAPI
from openapi_core.datatypes import RequestParameters
from openapi_core.validation.response.validators import V31ResponseHeadersValidator
from werkzeug.datastructures import Headers, ImmutableMultiDict

JSON = "application/json"
ARROW = "application/vnd.apache.arrow.stream"
CSV = "text/csv"
SVG = "image/svg+xml"

# Operations that take no input at all: there is no refusal to ask for. The document
# is checked to really declare none for them.
NO_INPUT = {"get_healthz", "get_readyz"}


def text_loads(value: bytes, **parameters: str) -> str:
    """CSV and SVG are text (UTF-8): their schema is `type: string`.

    openapi-core hands media types it does not know to the schema as bytes, which an
    OpenAPI 3.1 `type: string` refuses; a client reads these bodies as text, and so
    does this (a body that is not valid UTF-8 is an error here)."""
    return value.decode(parameters.get("charset", "utf-8"))


@dataclass
class Call:
    """A sent request, in openapi-core's `Request` protocol."""

    host_url: str
    path: str
    method: str
    body: bytes | None
    content_type: str
    parameters: RequestParameters


@dataclass
class Answer:
    """A received response, in openapi-core's `Response` protocol."""

    status_code: int
    data: bytes
    headers: Headers
    content_type: str


@dataclass
class Checker:
    base: str
    document: dict[str, Any]
    operations: dict[str, tuple[str, str, dict[str, Any]]]
    failures: list[str] = field(default_factory=list)
    kinds: Counter[str] = field(default_factory=Counter)
    revalidated: set[str] = field(default_factory=set)

    def __post_init__(self) -> None:
        # The document's server is `.`, relative to the document's own URL.
        config = Config(
            server_base_url=f"{self.base}/openapi.json",
            extra_media_type_deserializers={CSV: text_loads, SVG: text_loads},
        )
        self.openapi = OpenAPI.from_dict(self.document, config=config)
        # For Arrow bodies (see `validate`): the same checks but the body's.
        headers_only = Config(
            server_base_url=f"{self.base}/openapi.json",
            response_validator_cls=V31ResponseHeadersValidator,
        )
        self.openapi_headers_only = OpenAPI(self.openapi.spec, config=headers_only)
        parsed = urllib.parse.urlsplit(self.base)
        self.host, self.port, self.prefix = parsed.hostname, parsed.port, parsed.path.rstrip("/")

    def fail(self, op: str, what: str) -> None:
        self.failures.append(f"{op}: {what}")
        print(f"FAIL {op}: {what}", file=sys.stderr)

    def send(
        self,
        op: str,
        query: dict[str, Any] | None = None,
        *,
        headers: dict[str, str] | None = None,
        json_body: Any = None,
        body: bytes | None = None,
        content_type: str | None = None,
        expect: int = 200,
        media: str | None = JSON,
        revalidate: bool = True,
    ) -> Answer | None:
        """Send a request to `op`, validate the answer; for a tagged GET 200, revalidate it."""
        method, path, _ = self.operations[op]
        query = {k: str(v) for k, v in (query or {}).items()}
        headers = dict(headers or {})
        if json_body is not None:
            body = json.dumps(json_body).encode()
            content_type = JSON
        if content_type is not None:
            headers["Content-Type"] = content_type
        target = self.prefix + path + ("?" + urllib.parse.urlencode(query) if query else "")
        connection = http.client.HTTPConnection(self.host, self.port, timeout=60)
        try:
            connection.request(method.upper(), target, body=body, headers=headers)
            raw = connection.getresponse()
            data = raw.read()
            answer_headers = Headers(list(raw.getheaders()))
            status = raw.status
        finally:
            connection.close()
        if answer_headers.get("Content-Encoding") == "gzip":
            # What a client does before it reads the body.
            data = gzip.decompress(data)
        answer = Answer(status, data, answer_headers, answer_headers.get("Content-Type", "").lower())
        call = Call(
            host_url=self.base,
            path=path,
            method=method,
            body=body,
            content_type=(content_type or "").lower(),
            parameters=RequestParameters(
                query=ImmutableMultiDict(query), header=Headers(list(headers.items()))
            ),
        )
        got_media = answer.content_type.split(";")[0].strip() or None
        if status != expect or got_media != media:
            self.fail(op, f"expected {expect} {media}, got {status} {got_media}: {data[:300]!r}")
            return None
        if expect == 304 and data:
            self.fail(op, f"a 304 with a body: {data[:100]!r}")
            return None
        if self.validate(op, call, answer, got_media):
            what = got_media or "no body"
            self.kinds[f"{status} {what}"] += 1
            print(f"valid {op} {method.upper()} {status} {what}")
        if method == "get" and status == 200 and revalidate:
            self.revalidate(op, query, headers, answer, media)
        return answer

    def validate(self, op: str, call: Call, answer: Answer, media: str | None) -> bool:
        try:
            if media == ARROW:
                # An Arrow body is not validated by openapi-core: its schema is
                # `type: string, format: binary`, and openapi-core 0.23's OpenAPI 3.1
                # validator refuses any bytes for it ("b'...' is not of type
                # 'string'"; only its 3.0 validator lets bytes through for `binary`).
                # Its status and headers are validated by openapi-core, its media type
                # checked to be one of the status's, and the body read as an Arrow IPC
                # stream with pyarrow.
                self.openapi_headers_only.validate_response(call, answer)
                _, _, spec = self.operations[op]
                declared = spec["responses"].get(str(answer.status_code), {}).get("content", {})
                if media not in declared:
                    raise ValueError(f"{media} is not among the media types {sorted(declared)}")
                pyarrow.ipc.open_stream(answer.data).read_all()
            else:
                self.openapi.validate_response(call, answer)
        except Exception as e:  # openapi-core's validation errors, and pyarrow's
            cause = f" ({e.__cause__})" if e.__cause__ and str(e.__cause__) not in str(e) else ""
            details = "; ".join(str(c) for c in getattr(e, "schema_errors", []) or [])
            self.fail(
                op,
                f"{call.method.upper()} {answer.status_code} {media or 'no body'}: INVALID {type(e).__name__}: {e}{cause}"
                + (f" [{details}]" if details else ""),
            )
            return False
        return True

    def revalidate(
        self, op: str, query: dict[str, str], headers: dict[str, str], answer: Answer, media: str | None
    ) -> None:
        """A 200 with an `ETag`, asked again with `If-None-Match`: a 304 without a body."""
        _, _, spec = self.operations[op]
        declared = "304" in spec["responses"]
        tag = answer.headers.get("ETag")
        if tag is None:
            if declared:
                self.fail(op, "declares a 304, but its 200 has no ETag")
            return
        if not declared:
            self.fail(op, f"its 200 has an ETag ({tag}), but it declares no 304")
            return
        again = {**headers, "If-None-Match": tag}
        not_modified = self.send(op, query, headers=again, expect=304, media=None, revalidate=False)
        if not_modified is None:
            return
        self.revalidated.add(op)
        if not_modified.headers.get("ETag") != tag:
            self.fail(op, f"the 304's ETag {not_modified.headers.get('ETag')} is not the 200's {tag}")
        # Another tag is not a match: the whole answer again.
        other = {**headers, "If-None-Match": '"0123456789abcdef0123456789abcdef"'}
        full = self.send(op, query, headers=other, media=media, revalidate=False)
        if full is not None and full.data != answer.data:
            self.fail(op, "another tag in If-None-Match: a different body")


CALLS: dict[str, Callable[[Checker], None]] = {}


def calls(op: str) -> Callable[[Callable[[Checker], None]], Callable[[Checker], None]]:
    def register(f: Callable[[Checker], None]) -> Callable[[Checker], None]:
        CALLS[op] = f
        return f

    return register


INV = {"n": 1.0, "j": 0.3, "h": 0.05}
AMPS = {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}
BOB = {"g": 9.81, "length": 1.0, "x": 0.02, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.01, "vz": 0.0}
OVER_A_PERIOD = {"state": {"invariants": INV}, "periods": 1.0, "samples": 3}


def arrow_stream(columns: dict[str, list[float]]) -> bytes:
    table = pa.table({k: pa.array(v, pa.float64()) for k, v in columns.items()})
    sink = io.BytesIO()
    with pyarrow.ipc.new_stream(sink, table.schema) as writer:
        writer.write_table(table)
    return sink.getvalue()


@calls("get_envelope")
def _(c: Checker) -> None:
    c.send("get_envelope", INV)
    c.send("get_envelope", {**INV, "g": 9.81, "length": 2.0})
    c.send("get_envelope", {**INV, "alpha": 0.3})
    c.send("get_envelope", {"n": 1.0, "j": 0.5, "h": 0.2}, expect=422)
    c.send("get_envelope", {"n": "one", "j": 0.3, "h": 0.05}, expect=400)
    # Compressed: the tag names the coding (`-gzip`), and revalidates that body.
    c.send("get_envelope", INV, headers={"Accept-Encoding": "gzip"})


@calls("post_envelope")
def _(c: Checker) -> None:
    c.send("post_envelope", json_body={"invariants": INV})
    c.send("post_envelope", json_body={"amplitudes": AMPS})
    c.send("post_envelope", json_body={"pendulum": BOB})
    c.send("post_envelope", json_body={"invariants": INV, "spring": {"g": 9.81, "length": 1.0}})
    c.send("post_envelope", json_body={"invariants": {"n": 1.0, "j": 0.5, "h": 0.2}}, expect=422)
    c.send("post_envelope", body=b"{not json", content_type=JSON, expect=400)
    c.send("post_envelope", body=b"n=1", content_type="text/plain", expect=415)


@calls("get_precession")
def _(c: Checker) -> None:
    c.send("get_precession", INV)
    c.send("get_precession", {**INV, "alpha": 2.0}, expect=422)


@calls("post_precession")
def _(c: Checker) -> None:
    c.send("post_precession", json_body={"amplitudes": AMPS})
    c.send("post_precession", json_body={"invariants": INV, "alpha": 7.0}, expect=422)


@calls("get_trajectory")
def _(c: Checker) -> None:
    c.send("get_trajectory", {**INV, "t_start": 1.0, "t_end": 3.0, "samples": 5})
    c.send("get_trajectory", {**BOB, "model": "full", "periods": 1.0, "samples": 4})
    c.send("get_trajectory", {**INV, "periods": 1.0, "samples": 3, "format": "csv"}, media=CSV)
    c.send("get_trajectory", {**INV, "periods": 1.0, "samples": 0}, expect=422)


@calls("post_trajectory")
def _(c: Checker) -> None:
    c.send("post_trajectory", json_body=OVER_A_PERIOD)
    c.send(
        "post_trajectory",
        json_body={"state": {"amplitudes": AMPS}, "t_start": 1.0, "t_end": 3.0, "samples": 5},
    )
    c.send(
        "post_trajectory",
        json_body={"state": {"pendulum": BOB}, "model": "full", "times": [0.5, 1.0, 4.0]},
    )
    c.send("post_trajectory", json_body=OVER_A_PERIOD, headers={"Accept": CSV}, media=CSV)
    c.send("post_trajectory", {"format": "csv"}, json_body=OVER_A_PERIOD, media=CSV)
    c.send("post_trajectory", json_body={**OVER_A_PERIOD, "samples": 0}, expect=422)


@calls("post_trajectory_csv")
def _(c: Checker) -> None:
    c.send("post_trajectory_csv", json_body=OVER_A_PERIOD, media=CSV)
    c.send("post_trajectory_csv", json_body={**OVER_A_PERIOD, "samples": 0}, expect=422)


@calls("get_inverse")
def _(c: Checker) -> None:
    c.send("get_inverse", {"n": 1.0, "p": 0.9, "precession_deg": 30.0})
    c.send("get_inverse", {"n": 1.0, "p": 1.5, "precession_deg": 30.0}, expect=422)


@calls("post_inverse")
def _(c: Checker) -> None:
    c.send("post_inverse", json_body={"n": 1.0, "p": 0.9, "precession_deg": 30.0})
    c.send("post_inverse", json_body={"n": 1.0, "p": 0.9, "precession_rad": 0.5})
    c.send("post_inverse", json_body={"n": 1.0, "p": 1.5, "precession_deg": 30.0}, expect=422)


@calls("post_envelopes")
def _(c: Checker) -> None:
    invariants = {"n": [1.0, 1.0, 2.0], "j": [0.3, 0.5, -1.0], "h": [0.05, 0.2, 0.1]}
    c.send("post_envelopes", json_body=invariants)
    c.send(
        "post_envelopes",
        json_body={"a_re": [0.6], "a_im": [0.0], "b_re": [0.3], "b_im": [0.1], "c_re": [0.2], "c_im": [-0.1]},
    )
    c.send("post_envelopes", json_body=invariants, headers={"Accept": ARROW}, media=ARROW)
    fields = {"fields": "p,period,precession_rad,regime"}
    c.send("post_envelopes", fields, body=arrow_stream(invariants), content_type=ARROW, headers={"Accept": ARROW}, media=ARROW)
    c.send("post_envelopes", fields, body=arrow_stream(invariants), content_type=ARROW, headers={"Accept": JSON})
    c.send("post_envelopes", json_body={"n": [1.0, 1.0], "j": [0.3], "h": [0.05, 0.1]}, expect=422)
    c.send("post_envelopes", body=b"not an arrow stream", content_type=ARROW, expect=400)
    c.send("post_envelopes", json_body=invariants, headers={"Accept": "text/html"}, expect=406)


@calls("get_map")
def _(c: Checker) -> None:
    c.send("get_map", {"n": 1.0, "nj": 6, "nh": 5})
    c.send("get_map", {"n": 1.0, "nj": 6, "nh": 5}, headers={"Accept": ARROW}, media=ARROW)
    c.send("get_map", {"n": 1.0, "nj": 1000, "nh": 1000}, expect=422)
    c.send("get_map", {"n": 1.0, "nj": 6, "nh": 5}, headers={"Accept": "text/html"}, expect=406)


@calls("plot_bloom_svg")
def _(c: Checker) -> None:
    c.send("plot_bloom_svg", {"p": 0.9, "precession_deg": 80.0}, media=SVG)
    c.send("plot_bloom_svg", {"j": 0.3, "h": 0.05}, media=SVG)
    c.send("plot_bloom_svg", {"p": 2.0, "precession_deg": 80.0}, expect=422)


@calls("plot_map_svg")
def _(c: Checker) -> None:
    c.send("plot_map_svg", {"quantity": "error_dgc", "nj": 10, "nh": 10}, media=SVG)
    c.send("plot_map_svg", {"quantity": "error_dgc", "alpha": 5.0}, expect=422)


@calls("plot_trajectory_svg")
def _(c: Checker) -> None:
    c.send("plot_trajectory_svg", {"j": 0.3, "h": 0.05, "periods": 3.0}, media=SVG)
    c.send("plot_trajectory_svg", {"j": 0.3, "h": 0.05, "periods": -1.0}, expect=422)


@calls("get_healthz")
def _(c: Checker) -> None:
    c.send("get_healthz")


@calls("get_readyz")
def _(c: Checker) -> None:
    c.send("get_readyz")


def main() -> int:
    base = sys.argv[1].rstrip("/")
    connection_error = None
    try:
        parsed = urllib.parse.urlsplit(base)
        connection = http.client.HTTPConnection(parsed.hostname, parsed.port, timeout=30)
        connection.request("GET", parsed.path.rstrip("/") + "/openapi.json")
        document = json.loads(connection.getresponse().read())
        connection.close()
    except OSError as e:
        connection_error = e
    if connection_error is not None:
        print(f"cannot read {base}/openapi.json: {connection_error}", file=sys.stderr)
        return 2

    operations: dict[str, tuple[str, str, dict[str, Any]]] = {}
    for path, item in document["paths"].items():
        for method, op in item.items():
            if method in ("get", "put", "post", "delete", "patch", "head", "options", "trace"):
                name = op.get("operationId", f"{method.upper()} {path} (no operationId)")
                operations[name] = (method, path, op)
    checker = Checker(base, document, operations)

    for op in sorted(set(operations) - set(CALLS)):
        checker.fail(op, "operation of the served document with no call in tests/clients/python/validate_responses.py")
    for op in sorted(set(CALLS) - set(operations)):
        checker.fail(op, "called here but not in the served document")
    for op in sorted(NO_INPUT & set(operations)):
        _, _, spec = operations[op]
        if spec.get("parameters") or spec.get("requestBody"):
            checker.fail(op, "takes input now: give it a refusal and drop it from NO_INPUT")

    for op in sorted(set(CALLS) & set(operations)):
        before = len(checker.failures)
        refusals_before = sum(n for k, n in checker.kinds.items() if k.startswith("4"))
        try:
            CALLS[op](checker)
        except Exception as e:  # a connection that failed, a body that did not parse
            checker.fail(op, f"{type(e).__name__}: {e}")
        refusals = sum(n for k, n in checker.kinds.items() if k.startswith("4")) - refusals_before
        if op not in NO_INPUT and refusals == 0 and len(checker.failures) == before:
            checker.fail(op, "no refusal validated")

    cacheable = {op for op, (method, _, spec) in operations.items() if method == "get" and "304" in spec["responses"]}
    for op in sorted(cacheable - checker.revalidated):
        checker.fail(op, "declares a 304 that no request here got")

    total = sum(checker.kinds.values())
    print(f"\n{total} responses valid against the document, {len(operations)} operations:")
    for kind, n in sorted(checker.kinds.items()):
        print(f"  {n:3} × {kind}")
    print(f"  (304 checked on {len(checker.revalidated)} cacheable GET operations: {', '.join(sorted(checker.revalidated))})")
    if checker.failures:
        print(f"\n{len(checker.failures)} failure(s):", file=sys.stderr)
        for f in checker.failures:
            print(f"  {f}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
