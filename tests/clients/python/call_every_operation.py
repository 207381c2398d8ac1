"""Call every operation of the served OpenAPI document through the generated Python client.

    python call_every_operation.py http://127.0.0.1:8080 [DOCUMENT]

(DOCUMENT, a file, replaces the served `/openapi.json` as the list of operations.)

The client is the one openapi-python-client generates from the served document
(`scripts/contract_check.sh` generates it into target/ and installs it). For each
operation this script makes at least one valid call, whose 200 must parse into the
generated typed model (every field of the declared type, no undocumented field) or,
for CSV and SVG, come back as text; and one bad input, which must come back as the
generated `ErrorBody` with `error.code` set and `error.field` naming the input.

The list of operations is read from the served document: an operation without a
call here, or a call here for an operation the document no longer has, fails.
"""

from __future__ import annotations

import enum
import importlib
import json
import pkgutil
import sys
import types
import typing
import urllib.request
from collections.abc import Callable
from typing import Any

import attrs

import swinging_spring_client.api
import swinging_spring_client.models
from swinging_spring_client import Client
from swinging_spring_client.models import (
    AmplitudesDto,
    ComplexDto,
    EnvelopeResponse,
    EnvelopesFromAmplitudes,
    EnvelopesFromInvariants,
    EnvelopesResponse,
    ErrorBody,
    Health,
    InitialAmplitudes,
    InitialInvariants,
    InitialPendulum,
    InvariantsDto,
    InverseInDegrees,
    InverseInRadians,
    InverseResponse,
    MapResponse,
    PlotMapSvgQuantity,
    PostTrajectoryFormat,
    ModelDto,
    PendulumDto,
    PhysicalOut,
    PrecessionResponse,
    StateFromAmplitudes,
    StateFromInvariants,
    StateFromPendulum,
    SpringDto,
    GetTrajectoryFormat,
    GetTrajectoryModel,
    TrajectoryAtTimes,
    TrajectoryOverPeriods,
    TrajectoryResponse,
    TrajectoryUntilTime,
)
from swinging_spring_client.types import Unset

# Operations that take no input at all (no parameters, no body): there is no bad
# input to send. The document is checked to really declare none for them.
NO_INPUT = {"get_healthz", "get_readyz"}

failures: list[str] = []


def fail(op: str, what: str) -> None:
    failures.append(f"{op}: {what}")
    print(f"FAIL {op}: {what}", file=sys.stderr)


def conforms(value: Any, hint: Any, where: str, problems: list[str]) -> None:
    """Record in `problems` every place where `value` is not of the annotated type."""
    if hint is Any:
        return
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(hint)
        for option in options:
            trial: list[str] = []
            conforms(value, option, where, trial)
            if not trial:
                return
        problems.append(f"{where}: {value!r} is none of {hint}")
        return
    if hint is type(None):
        if value is not None:
            problems.append(f"{where}: {value!r} is not None")
        return
    if hint is Unset:
        if not isinstance(value, Unset):
            problems.append(f"{where}: {value!r} is not UNSET")
        return
    if origin is list:
        if not isinstance(value, list):
            problems.append(f"{where}: {value!r} is not a list")
            return
        (item,) = typing.get_args(hint)
        for i, v in enumerate(value):
            conforms(v, item, f"{where}[{i}]", problems)
        return
    if origin is dict:
        if not isinstance(value, dict):
            problems.append(f"{where}: {value!r} is not an object")
        return
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            problems.append(f"{where}: {value!r} is not a number")
        return
    if hint in (int, str, bool):
        if type(value) is not hint:
            problems.append(f"{where}: {value!r} is not {hint.__name__}")
        return
    if isinstance(hint, type) and issubclass(hint, enum.Enum):
        if not isinstance(value, hint):
            problems.append(f"{where}: {value!r} is not a {hint.__name__}")
        return
    if isinstance(hint, type) and attrs.has(hint):
        if not isinstance(value, hint):
            problems.append(f"{where}: {value!r} is not a {hint.__name__}")
            return
        check_model(value, where, problems)
        return
    problems.append(f"{where}: no check for annotation {hint}")


def check_model(model: Any, where: str, problems: list[str]) -> None:
    # The generated modules import their nested models only for type checkers.
    namespace = {**vars(swinging_spring_client.models), "Unset": Unset}
    hints = typing.get_type_hints(type(model), localns=namespace)
    for field in attrs.fields(type(model)):
        if field.name == "additional_properties":
            extra = getattr(model, field.name)
            if extra:
                problems.append(f"{where}: undocumented fields {sorted(extra)}")
            continue
        conforms(getattr(model, field.name), hints[field.name], f"{where}.{field.name}", problems)


def expect_ok(op: str, response: Any, model: type) -> Any:
    """A 200 whose body parsed into `model`, every field of its declared type."""
    if response.status_code != 200:
        fail(op, f"expected 200, got {int(response.status_code)}: {response.content[:300]!r}")
        return None
    parsed = response.parsed
    if not isinstance(parsed, model):
        fail(op, f"200 parsed as {type(parsed).__name__}, not {model.__name__}")
        return None
    problems: list[str] = []
    check_model(parsed, model.__name__, problems)
    for p in problems:
        fail(op, f"200 body does not match the generated types: {p}")
    return parsed


def expect_text(op: str, response: Any, content_type: str, starts: str) -> None:
    """A 200 that the client hands back as text of the given media type."""
    if response.status_code != 200:
        fail(op, f"expected 200, got {int(response.status_code)}: {response.content[:300]!r}")
        return
    if not response.headers.get("content-type", "").startswith(content_type):
        fail(op, f"content-type {response.headers.get('content-type')!r}, expected {content_type}")
    if not isinstance(response.parsed, str):
        fail(op, f"200 parsed as {type(response.parsed).__name__}, not text")
    elif not response.parsed.startswith(starts):
        fail(op, f"200 text does not start with {starts!r}: {response.parsed[:80]!r}")


def expect_error(op: str, response: Any, status: int, field: str) -> None:
    """A `status` answer parsed into the generated ErrorBody naming `field`."""
    if int(response.status_code) != status:
        fail(op, f"bad input: expected {status}, got {int(response.status_code)}: {response.content[:300]!r}")
        return
    parsed = response.parsed
    if not isinstance(parsed, ErrorBody):
        fail(op, f"bad input: {status} parsed as {type(parsed).__name__}, not ErrorBody")
        return
    problems: list[str] = []
    check_model(parsed, "ErrorBody", problems)
    for p in problems:
        fail(op, f"{status} body does not match the generated types: {p}")
    if not parsed.error.code:
        fail(op, f"bad input: {status} without error.code")
    if parsed.error.field != field:
        fail(op, f"bad input: error.field is {parsed.error.field!r}, expected {field!r}")


CALLS: dict[str, Callable[[Any, Client], None]] = {}


def calls(op: str) -> Callable[[Callable[[Any, Client], None]], Callable[[Any, Client], None]]:
    def register(f: Callable[[Any, Client], None]) -> Callable[[Any, Client], None]:
        CALLS[op] = f
        return f

    return register


INV = InvariantsDto(n=1.0, j=0.3, h=0.05)
BOB = PendulumDto(g=9.81, length=1.0, x=0.02, y=0.0, z=0.03, vx=0.0, vy=0.01, vz=0.0)
AMPS = AmplitudesDto(
    a=ComplexDto(re=0.6, im=0.0), b=ComplexDto(re=0.3, im=0.1), c=ComplexDto(re=0.2, im=-0.1)
)


@calls("get_envelope")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("get_envelope", api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05), EnvelopeResponse)
    if ok is not None and abs(ok.precession.deg - 65.78816858553246) > 1e-9:
        fail("get_envelope", f"precession.deg = {ok.precession.deg}, README says 65.78816858553246")
    ok = expect_ok("get_envelope", api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05, g=9.81, length=2.0), EnvelopeResponse)
    if ok is not None and not (isinstance(ok.physical, PhysicalOut) and ok.physical.length == 2.0):
        fail("get_envelope", f"with g and length: physical = {ok.physical!r}")
    expect_error("get_envelope", api.sync_detailed(client=client, n=1.0, j=0.5, h=0.2), 422, "h")


@calls("post_envelope")
def _(api: Any, client: Client) -> None:
    expect_ok("post_envelope", api.sync_detailed(client=client, body=StateFromInvariants(invariants=INV)), EnvelopeResponse)
    expect_ok("post_envelope", api.sync_detailed(client=client, body=StateFromAmplitudes(amplitudes=AMPS)), EnvelopeResponse)
    # A real spring: the bob's state, or invariants on a spring; both answer `physical`.
    ok = expect_ok("post_envelope", api.sync_detailed(client=client, body=StateFromPendulum(pendulum=BOB)), EnvelopeResponse)
    if ok is not None and not isinstance(ok.physical, PhysicalOut):
        fail("post_envelope", f"a pendulum state's answer has physical = {ok.physical!r}")
    on_spring = StateFromInvariants(invariants=INV, spring=SpringDto(g=9.81, length=1.0))
    ok = expect_ok("post_envelope", api.sync_detailed(client=client, body=on_spring), EnvelopeResponse)
    if ok is not None and not (isinstance(ok.physical, PhysicalOut) and ok.physical.g == 9.81):
        fail("post_envelope", f"invariants on a spring: physical = {ok.physical!r}")
    bad = StateFromInvariants(invariants=InvariantsDto(n=1.0, j=0.5, h=0.2))
    expect_error("post_envelope", api.sync_detailed(client=client, body=bad), 422, "invariants.h")


@calls("get_precession")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("get_precession", api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05), PrecessionResponse)
    if ok is not None and len(ok.methods) != 8:
        fail("get_precession", f"{len(ok.methods)} methods, expected 8")
    expect_error("get_precession", api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05, alpha=2.0), 422, "alpha")


@calls("post_precession")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("post_precession", api.sync_detailed(client=client, body=StateFromAmplitudes(amplitudes=AMPS)), PrecessionResponse)
    if ok is not None and abs(ok.exact.deg - 68.0987177834817) > 1e-9:
        fail("post_precession", f"exact.deg = {ok.exact.deg}, README says 68.0987177834817")
    bad = StateFromInvariants(invariants=INV, alpha=7.0)
    expect_error("post_precession", api.sync_detailed(client=client, body=bad), 422, "alpha")


@calls("post_trajectory")
def _(api: Any, client: Client) -> None:
    body = TrajectoryOverPeriods(state=InitialInvariants(invariants=INV), periods=1.0, samples=3)
    ok = expect_ok("post_trajectory", api.sync_detailed(client=client, body=body), TrajectoryResponse)
    if ok is not None and len(ok.series.t) != 3:
        fail("post_trajectory", f"{len(ok.series.t)} samples, expected 3")
    # The other forms of the state and of the sample times.
    window = TrajectoryUntilTime(
        state=InitialAmplitudes(amplitudes=AMPS), t_end=3.0, t_start=1.0, samples=5
    )
    ok = expect_ok("post_trajectory", api.sync_detailed(client=client, body=window), TrajectoryResponse)
    if ok is not None and (ok.series.t[0], ok.series.t[-1]) != (1.0, 3.0):
        fail("post_trajectory", f"window [1, 3] sampled on [{ok.series.t[0]}, {ok.series.t[-1]}]")
    bob = PendulumDto(g=9.81, length=1.0, x=0.02, y=0.0, z=0.03, vx=0.0, vy=0.01, vz=0.0)
    at = TrajectoryAtTimes(state=InitialPendulum(pendulum=bob), model=ModelDto.FULL, times=[0.5, 1.0, 4.0])
    ok = expect_ok("post_trajectory", api.sync_detailed(client=client, body=at), TrajectoryResponse)
    if ok is not None and ok.series.t != [0.5, 1.0, 4.0]:
        fail("post_trajectory", f"times [0.5, 1, 4] sampled at {ok.series.t}")
    # CSV: `?format=csv`. The document lists application/json first for the 200, so
    # the generated parser reads every 200 as JSON; the request is built by the
    # generated client and the text checked here.
    csv = client.get_httpx_client().request(**api._get_kwargs(body=body, format_=PostTrajectoryFormat.CSV))
    if csv.status_code != 200 or not csv.headers.get("content-type", "").startswith("text/csv"):
        fail("post_trajectory", f"?format=csv: {csv.status_code} {csv.headers.get('content-type')!r}")
    elif csv.text.splitlines()[0].split(",")[:2] != ["t", "a_re"] or len(csv.text.splitlines()) != 4:
        fail("post_trajectory", f"?format=csv: unexpected CSV {csv.text[:120]!r}")
    try:
        parsed = api.sync_detailed(client=client, body=body, format_=PostTrajectoryFormat.CSV).parsed
        if not isinstance(parsed, str):
            print(f"note post_trajectory: a CSV 200 comes back as {type(parsed).__name__}, not text")
    except ValueError as e:  # json.JSONDecodeError
        print(
            "note post_trajectory: the generated client reads this operation's 200 as JSON"
            f" ({type(e).__name__}); generated clients get CSV from post_trajectory_csv"
        )
    bad = TrajectoryOverPeriods(state=InitialInvariants(invariants=INV), periods=1.0, samples=0)
    expect_error("post_trajectory", api.sync_detailed(client=client, body=bad), 422, "samples")


@calls("get_trajectory")
def _(api: Any, client: Client) -> None:
    ok = expect_ok(
        "get_trajectory",
        api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05, t_start=1.0, t_end=3.0, samples=5),
        TrajectoryResponse,
    )
    if ok is not None and (ok.series.t[0], ok.series.t[-1], len(ok.series.t)) != (1.0, 3.0, 5):
        fail("get_trajectory", f"window [1, 3] of 5 sampled as {ok.series.t}")
    bob = api.sync_detailed(
        client=client, g=BOB.g, length=BOB.length, x=BOB.x, y=BOB.y, z=BOB.z, vx=BOB.vx, vy=BOB.vy,
        vz=BOB.vz, model=GetTrajectoryModel.FULL, periods=1.0, samples=4,
    )
    ok = expect_ok("get_trajectory", bob, TrajectoryResponse)
    if ok is not None and len(ok.series.t) != 4:
        fail("get_trajectory", f"the bob over one period: {len(ok.series.t)} samples, expected 4")
    # CSV with `format=csv` (the generated parser reads a 200 as JSON: the
    # request is built by the generated client and the text checked here).
    kwargs = api._get_kwargs(n=1.0, j=0.3, h=0.05, periods=1.0, samples=3, format_=GetTrajectoryFormat.CSV)
    csv = client.get_httpx_client().request(**kwargs)
    if csv.status_code != 200 or not csv.headers.get("content-type", "").startswith("text/csv"):
        fail("get_trajectory", f"format=csv: {csv.status_code} {csv.headers.get('content-type')!r}")
    elif len(csv.text.splitlines()) != 4:
        fail("get_trajectory", f"format=csv: unexpected CSV {csv.text[:120]!r}")
    expect_error(
        "get_trajectory", api.sync_detailed(client=client, n=1.0, j=0.3, h=0.05, periods=1.0, samples=0), 422, "samples"
    )


@calls("post_trajectory_csv")
def _(api: Any, client: Client) -> None:
    body = TrajectoryOverPeriods(state=InitialInvariants(invariants=INV), periods=1.0, samples=3)
    response = api.sync_detailed(client=client, body=body)
    expect_text("post_trajectory_csv", response, "text/csv", "t,a_re,a_im")
    if isinstance(response.parsed, str) and len(response.parsed.splitlines()) != 4:
        fail("post_trajectory_csv", f"expected a header and 3 rows: {response.parsed[:120]!r}")
    bad = TrajectoryOverPeriods(state=InitialInvariants(invariants=INV), periods=1.0, samples=0)
    expect_error("post_trajectory_csv", api.sync_detailed(client=client, body=bad), 422, "samples")


@calls("post_inverse")
def _(api: Any, client: Client) -> None:
    ok = expect_ok(
        "post_inverse",
        api.sync_detailed(client=client, body=InverseInDegrees(n=1.0, p=0.9, precession_deg=30.0)),
        InverseResponse,
    )
    if ok is not None and abs(ok.achieved.precession_deg - 30.0) > 1e-9:
        fail("post_inverse", f"achieved.precession_deg = {ok.achieved.precession_deg}, asked 30")
    ok = expect_ok(
        "post_inverse",
        api.sync_detailed(client=client, body=InverseInRadians(n=1.0, p=0.9, precession_rad=0.5)),
        InverseResponse,
    )
    if ok is not None and abs(ok.achieved.precession_rad - 0.5) > 1e-12:
        fail("post_inverse", f"achieved.precession_rad = {ok.achieved.precession_rad}, asked 0.5")
    bad = InverseInDegrees(n=1.0, p=1.5, precession_deg=30.0)
    expect_error("post_inverse", api.sync_detailed(client=client, body=bad), 422, "p")


@calls("get_inverse")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("get_inverse", api.sync_detailed(client=client, n=1.0, p=0.9, precession_deg=30.0), InverseResponse)
    if ok is not None and abs(ok.achieved.precession_deg - 30.0) > 1e-9:
        fail("get_inverse", f"achieved.precession_deg = {ok.achieved.precession_deg}, asked 30")
    expect_error("get_inverse", api.sync_detailed(client=client, n=1.0, p=1.5, precession_deg=30.0), 422, "p")


@calls("post_envelopes")
def _(api: Any, client: Client) -> None:
    body = EnvelopesFromInvariants(n=[1.0, 1.0, 2.0], j=[0.3, 0.5, -1.0], h=[0.05, 0.2, 0.1])
    ok = expect_ok("post_envelopes", api.sync_detailed(client=client, body=body), EnvelopesResponse)
    if ok is not None:
        if ok.rows != 3 or ok.columns.error[1] != "outside_accessible_domain" or ok.summary.failed != 1:
            fail("post_envelopes", f"rows {ok.rows}, errors {ok.columns.error}, failed {ok.summary.failed}")
        if ok.columns.precession_rad[0] != 1.1482201506746421:
            fail("post_envelopes", f"precession_rad[0] = {ok.columns.precession_rad[0]}, /envelope says 1.1482201506746421")
    amplitudes = EnvelopesFromAmplitudes(a_re=[0.6], a_im=[0.0], b_re=[0.3], b_im=[0.1], c_re=[0.2], c_im=[-0.1])
    expect_ok("post_envelopes", api.sync_detailed(client=client, body=amplitudes), EnvelopesResponse)
    ragged = EnvelopesFromInvariants(n=[1.0, 1.0], j=[0.3], h=[0.05, 0.1])
    expect_error("post_envelopes", api.sync_detailed(client=client, body=ragged), 422, "j")


@calls("get_map")
def _(api: Any, client: Client) -> None:
    expect_ok("get_map", api.sync_detailed(client=client, n=1.0, nj=6, nh=5), MapResponse)
    expect_error("get_map", api.sync_detailed(client=client, n=1.0, nj=1000, nh=1000), 422, "nj")


@calls("plot_bloom_svg")
def _(api: Any, client: Client) -> None:
    expect_text("plot_bloom_svg", api.sync_detailed(client=client, p=0.9, precession_deg=80.0), "image/svg+xml", "<svg")
    expect_error("plot_bloom_svg", api.sync_detailed(client=client, p=2.0, precession_deg=80.0), 422, "p")


@calls("plot_map_svg")
def _(api: Any, client: Client) -> None:
    q = PlotMapSvgQuantity.ERROR_DGC
    expect_text("plot_map_svg", api.sync_detailed(client=client, quantity=q, nj=10, nh=10), "image/svg+xml", "<svg")
    expect_error("plot_map_svg", api.sync_detailed(client=client, quantity=q, alpha=5.0), 422, "alpha")


@calls("plot_trajectory_svg")
def _(api: Any, client: Client) -> None:
    ok = api.sync_detailed(client=client, j=0.3, h=0.05, periods=3.0)
    expect_text("plot_trajectory_svg", ok, "image/svg+xml", "<svg")
    bad = api.sync_detailed(client=client, j=0.3, h=0.05, periods=-1.0)
    expect_error("plot_trajectory_svg", bad, 422, "periods")


@calls("get_healthz")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("get_healthz", api.sync_detailed(client=client), Health)
    if ok is not None and ok.status != "ok":
        fail("get_healthz", f"status {ok.status!r}")


@calls("get_readyz")
def _(api: Any, client: Client) -> None:
    ok = expect_ok("get_readyz", api.sync_detailed(client=client), Health)
    if ok is not None and ok.status != "ok":
        fail("get_readyz", f"status {ok.status!r}")


def generated_modules() -> dict[str, Any]:
    """operationId → the generated module for it (one module per operation, under its tag)."""
    found = {}
    for info in pkgutil.walk_packages(swinging_spring_client.api.__path__, "swinging_spring_client.api."):
        if not info.ispkg:
            found[info.name.rsplit(".", 1)[1]] = importlib.import_module(info.name)
    return found


def main() -> int:
    base = sys.argv[1].rstrip("/")
    if len(sys.argv) > 2:
        with open(sys.argv[2]) as f:
            document = json.load(f)
    else:
        with urllib.request.urlopen(f"{base}/openapi.json") as r:
            document = json.load(r)
    operations = {}
    for path, item in document["paths"].items():
        for method, op in item.items():
            if method in ("get", "put", "post", "delete", "patch", "head", "options", "trace"):
                operations[op.get("operationId", f"{method.upper()} {path} (no operationId)")] = (method, path, op)

    for op in sorted(set(operations) - set(CALLS)):
        fail(op, "operation of the served document with no call in tests/clients/python/call_every_operation.py")
    for op in sorted(set(CALLS) - set(operations)):
        fail(op, "called here but not in the served document")
    for op in sorted(NO_INPUT & set(operations)):
        _, _, spec = operations[op]
        if spec.get("parameters") or spec.get("requestBody"):
            fail(op, "takes input now: give it a bad-input call and drop it from NO_INPUT")

    modules = generated_modules()
    client = Client(base_url=base, raise_on_unexpected_status=False, timeout=30.0)
    for op in sorted(set(CALLS) & set(operations)):
        if op not in modules:
            fail(op, "the generated client has no function for it")
            continue
        before = len(failures)
        try:
            CALLS[op](modules[op], client)
        except Exception as e:  # a response the generated client cannot parse
            fail(op, f"{type(e).__name__}: {e}")
        print(f"{'ok  ' if len(failures) == before else 'FAIL'} {op}")

    if failures:
        print(f"\n{len(failures)} contract failure(s) in the generated Python client", file=sys.stderr)
        return 1
    print(f"\nall {len(operations)} operations called through the generated Python client")
    return 0


if __name__ == "__main__":
    sys.exit(main())
