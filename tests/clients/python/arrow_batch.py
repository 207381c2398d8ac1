"""Check `POST /envelopes` and the Arrow form of `GET /map` against the JSON forms and
the single-state endpoints, value for value and bit for bit.

    python3 -m venv /tmp/arrow-venv
    /tmp/arrow-venv/bin/pip install -r tests/clients/python/requirements-arrow.txt
    /tmp/arrow-venv/bin/python tests/clients/python/arrow_batch.py --base http://127.0.0.1:8080

Only the standard library and pyarrow. What it does, against a running service:

1. Invariants in Arrow: about 2000 states over the accessible domain (n in {1, 2.5,
   1e-3}, j in (-n, n), h = u h_max(n, j), u in [-1, 1], plus the planar, cup, cap,
   elliptic-parabolic and h = 0 cases), with bad rows as the first row, in the middle
   and as the last row (h = 1.5 h_max, |j| > n, h = NaN) and the homoclinic row
   (n = 1, j = h = 0, good, with a null period). The table goes out as an Arrow IPC
   stream of several record batches with `?fields=p,period,precession_rad,regime,
   m,k_complete,h_max` and `Accept: application/vnd.apache.arrow.stream`; the answer
   is read with `pyarrow.ipc.open_stream`. Checked: row count, schema names, types and
   nullability, metadata rows/ok/failed, errors and nulls row by row, no NaN or
   infinity anywhere.
2. The same states as JSON (fields in the body): every column equal to the Arrow
   answer bit for bit (sign of zero included), and `summary` equal to the counts.
   JSON has no NaN, so the NaN row is LEFT OUT of the JSON request (sending `null`
   would test a different thing, the JSON parser's handling of null, and may be a
   422 for the whole body); the comparison skips that one Arrow row.
3. About 20 sampled rows (the last good row, the homoclinic row, rows with n = 2.5
   and n = 1e-3, cup and cap) against `GET /envelope?n=&j=&h=` (repr(float) in the
   URL, so the values round-trip), bit for bit; bad rows (h > h_max, |j| > n) against
   the single endpoint's 4xx `error.code`.
4. 200 random amplitudes (a_re ... c_im, several scales) in Arrow, against the same
   amplitudes as JSON and, for a few rows, `POST /envelope {"amplitudes": ...}`.
5. `alpha`: `p_approx` at alpha = 0.3, query (Arrow) and body (JSON) forms, against
   `GET /envelope?...&alpha=0.3`.
6. `GET /map?n=1&nj=7&nh=5` in Arrow and in JSON: the Arrow columns equal the JSON
   `[nj][nh]` arrays flattened row-major, `j`, `u`, `h = u_k h_max_i` likewise,
   metadata nj/nh/n/alpha; `fields=` selects arrays; the two representations carry
   different ETags.
7. Refusals: unknown field, unequal column lengths, a missing Arrow column, a body
   that is not an Arrow stream: each a 4xx with the JSON error body.

Prints a short summary; exits 1 with every mismatch listed (the first 40 of each
section) if anything differs, 2 if the service cannot be reached.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import random
import struct
import sys
import urllib.error
import urllib.parse
import urllib.request

import pyarrow as pa
import pyarrow.ipc

ARROW = "application/vnd.apache.arrow.stream"
JSON_TYPE = "application/json"
FIELDS = ["p", "period", "precession_rad", "regime", "m", "k_complete", "h_max"]
AMP_FIELDS = ["n", "j", "h", "h_max", "c1_sq", "c2_sq", "c3_sq", "p", "period",
              "precession_rad", "regime", "m", "k_complete"]
AMP_COLUMNS = ["a_re", "a_im", "b_re", "b_im", "c_re", "c_im"]
STRING_FIELDS = {"regime"}
MAP_ARRAYS = ["precession_rad", "p", "p_approx", "period", "error_deg_dgc", "error_deg_alternative",
              "error_deg_optimal", "error_deg_elliptic_parabolic", "error_deg_appendix_c",
              "error_p_approx"]
# Batch field -> path in the single-state `/envelope` answer.
SINGLE_PATH = {
    "n": ("invariants", "n"), "j": ("invariants", "j"), "h": ("invariants", "h"),
    "h_max": ("invariants", "h_max"),
    "c1_sq": ("roots", "c1_sq"), "c2_sq": ("roots", "c2_sq"), "c3_sq": ("roots", "c3_sq"),
    "p": ("pulsation", "p"), "p_approx": ("pulsation", "p_approx"), "period": ("pulsation", "period"),
    "frequency": ("pulsation", "frequency"), "ep_frequency": ("pulsation", "ep_frequency"),
    "precession_rad": ("precession", "rad"), "precession_deg": ("precession", "deg"),
    "precession_rate": ("precession", "rate"),
    "m": ("elliptic", "m"), "k_complete": ("elliptic", "k_complete"),
    "regime": ("regime",),
}

BASE = "http://127.0.0.1:8080"


class Fatal(Exception):
    """A section cannot go on (a request that had to succeed did not)."""


class Report:
    def __init__(self):
        self.failures: dict[str, list[str]] = {}
        self.notes: list[str] = []
        self.section = ""

    def fail(self, msg: str):
        self.failures.setdefault(self.section, []).append(msg)

    def check(self, cond, msg: str) -> bool:
        if not cond:
            self.fail(msg)
        return bool(cond)


R = Report()


# --- HTTP -------------------------------------------------------------------

def http(method: str, path: str, body: bytes | None = None, headers: dict | None = None,
         query: dict | None = None):
    url = BASE + path
    if query:
        url += "?" + urllib.parse.urlencode(query, safe=",")
    req = urllib.request.Request(url, data=body, method=method, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def need_200(what: str, status, headers, body, content_type: str):
    if status != 200:
        raise Fatal("%s: HTTP %s, expected 200; body: %s" % (what, status, body[:600].decode("utf-8", "replace")))
    ct = (headers.get("content-type") or "").split(";")[0].strip().lower()
    if ct != content_type:
        raise Fatal("%s: content-type %r, expected %r" % (what, ct, content_type))
    return body


def post_arrow(path: str, table: pa.Table, query: dict, max_chunksize: int | None = None) -> pa.Table:
    sink = io.BytesIO()
    with pa.ipc.new_stream(sink, table.schema) as w:
        w.write_table(table, max_chunksize=max_chunksize)
    st, hd, body = http("POST", path, sink.getvalue(), {"Content-Type": ARROW, "Accept": ARROW}, query)
    need_200("POST %s (Arrow)" % path, st, hd, body, ARROW)
    return read_arrow(body, "POST %s" % path)


def read_arrow(body: bytes, what: str) -> pa.Table:
    try:
        return pa.ipc.open_stream(body).read_all()
    except Exception as e:  # noqa: BLE001 — any decoding failure is the finding
        raise Fatal("%s: the answer is not an Arrow IPC stream pyarrow can read: %s" % (what, e))


def post_json(path: str, obj, query: dict | None = None):
    st, hd, body = http("POST", path, json.dumps(obj, allow_nan=False).encode(),
                        {"Content-Type": JSON_TYPE, "Accept": JSON_TYPE}, query)
    need_200("POST %s (JSON)" % path, st, hd, body, JSON_TYPE)
    return json.loads(body)


def get_json(path: str, query: dict):
    return http("GET", path, None, {"Accept": JSON_TYPE}, query)


# --- values -----------------------------------------------------------------

def bits(x: float) -> bytes:
    return struct.pack("<d", x)


def same(a, b) -> bool:
    """Equal bit for bit: None with None, strings as strings, floats by their 64 bits."""
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    if isinstance(a, bool) or isinstance(b, bool):
        return False
    return bits(float(a)) == bits(float(b))


def show(x) -> str:
    return repr(x) if not isinstance(x, float) else "%r (0x%s)" % (x, bits(x)[::-1].hex())


def meta(table: pa.Table) -> dict[str, str]:
    return {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}


def h_max(n: float, j: float) -> float:
    """h_max(n, j), operation for operation as the service computes it (src/solver/state.rs)."""
    j = abs(j)
    s = math.sqrt(n * n + 3.0 * j * j)
    n_plus_n_minus = 0.25 * (n - j) * (n + j)
    two_n_s = 2.0 * n + s
    return n_plus_n_minus * math.sqrt(2.0 * (n + j + s) * (n - j + s) / (two_n_s * two_n_s * two_n_s))


# --- states -----------------------------------------------------------------

def make_states(rng: random.Random):
    """Rows (n, j, h, kind): kind 'good', 'homoclinic' or a bad kind."""
    good = []
    for n in (1.0, 2.5, 1e-3):
        for _ in range(640):
            j = n * (2.0 * rng.random() - 1.0)
            u = 2.0 * rng.random() - 1.0
            good.append((n, j, u * h_max(n, j), "good"))
        for u in (1.0, -1.0, 0.5, -0.25):          # j = 0: cup, cap, planar
            good.append((n, 0.0, u * h_max(n, 0.0), "good"))
        for j in (0.5 * n, -0.7 * n):               # elliptic-parabolic edges, h = 0, u = 0.999
            for u in (1.0, -1.0, 0.0, 0.999):
                good.append((n, j, u * h_max(n, j), "good"))
    rng.shuffle(good)
    bad_h = lambda n, j: (n, j, 1.5 * h_max(n, j), "h_beyond_h_max")  # noqa: E731
    block = [bad_h(1.0, 0.3), (1.0, 1.2, 0.0, "j_beyond_n"), (1.0, 0.3, math.nan, "nan"),
             (1.0, 0.0, 0.0, "homoclinic"), (1e-3, -2e-3, 1e-6, "j_beyond_n")]
    third = len(good) // 3
    rows = ([(2.5, 3.0, 0.1, "j_beyond_n")] + good[:third] + block + good[third:2 * third]
            + [bad_h(2.5, -1.0), (1.0, 0.0, 0.0, "homoclinic")] + good[2 * third:] + [bad_h(1e-3, 4e-4)])
    return rows


def invariants_table(rows) -> pa.Table:
    return pa.table({k: pa.array([r[i] for r in rows], pa.float64()) for i, k in enumerate("njh")})


def arrow_columns(table: pa.Table) -> dict[str, list]:
    return {name: table.column(name).to_pylist() for name in table.column_names}


def check_schema(table: pa.Table, fields: list[str], what: str):
    R.check(table.column_names == fields + ["error", "error_detail"],
            "%s: columns %s, expected %s" % (what, table.column_names, fields + ["error", "error_detail"]))
    for f in table.schema:
        # The regime is a dictionary of names (a categorical in pandas); the
        # error columns are plain strings; everything else float64.
        if f.name in STRING_FIELDS:
            want = pa.dictionary(pa.int8(), pa.string())
        elif f.name in ("error", "error_detail"):
            want = pa.string()
        else:
            want = pa.float64()
        R.check(f.type == want, "%s: column %s has type %s, expected %s" % (what, f.name, f.type, want))
        R.check(f.nullable, "%s: column %s is not nullable" % (what, f.name))


def check_no_nan(cols: dict[str, list], what: str):
    for name, values in cols.items():
        for i, v in enumerate(values):
            if isinstance(v, float) and not math.isfinite(v):
                R.fail("%s: row %d column %s is %r (undefined values must be null)" % (what, i, name, v))


def compare_columns(a: dict[str, list], b: dict[str, list], names, what: str, index_b=None):
    """a[name][i] against b[name][index_b[i]] for every row i, bit for bit."""
    for name in names:
        if name not in a or name not in b:
            R.fail("%s: column %s missing (%s)" % (what, name, "left" if name not in a else "right"))
            continue
        xs, ys = a[name], b[name]
        n = len(xs)
        if index_b is None and len(ys) != n:
            R.fail("%s: column %s has %d and %d rows" % (what, name, n, len(ys)))
            continue
        bad = 0
        for i in range(n):
            y = ys[index_b[i] if index_b is not None else i]
            if not same(xs[i], y):
                bad += 1
                if bad <= 5:
                    where = "row %d" % i if index_b is None else "row %d (row %d on the right)" % (i, index_b[i])
                    R.fail("%s: %s column %s: %s != %s" % (what, where, name, show(xs[i]), show(y)))
        if bad > 5:
            R.fail("%s: column %s: %d rows differ in all" % (what, name, bad))


# --- sections ---------------------------------------------------------------

def section_invariants(rng: random.Random):
    rows = make_states(rng)
    table = invariants_table(rows)
    query = {"fields": ",".join(FIELDS)}
    res = post_arrow("/envelopes", table, query, max_chunksize=700)
    what = "Arrow /envelopes"
    R.check(res.num_rows == len(rows), "%s: %d rows, sent %d" % (what, res.num_rows, len(rows)))
    check_schema(res, FIELDS, what)
    cols = arrow_columns(res)
    check_no_nan(cols, what)
    bad_idx = [i for i, r in enumerate(rows) if r[3] not in ("good", "homoclinic")]
    md = meta(res)
    for key, want in (("rows", len(rows)), ("ok", len(rows) - len(bad_idx)), ("failed", len(bad_idx))):
        R.check(md.get(key) == str(want), "%s: metadata %s = %r, expected %r" % (what, key, md.get(key), str(want)))
    if res.num_rows != len(rows) or "error" not in cols:
        raise Fatal("%s: cannot compare rows" % what)
    for i, (n, j, h, kind) in enumerate(rows):
        err, detail = cols["error"][i], cols["error_detail"][i]
        if kind in ("good", "homoclinic"):
            if not R.check(err is None and detail is None,
                           "%s: row %d (n=%r, j=%r, h=%r) is good but has error %r: %r" % (what, i, n, j, h, err, detail)):
                continue
            for f in FIELDS:
                v = cols[f][i]
                if kind == "homoclinic" and f in ("period", "k_complete"):
                    R.check(v is None, "%s: homoclinic row %d: %s = %r, expected null" % (what, i, f, v))
                else:
                    R.check(v is not None, "%s: good row %d (n=%r, j=%r, h=%r): %s is null" % (what, i, n, j, h, f))
            if kind == "homoclinic":
                R.check(cols["regime"][i] == "homoclinic", "%s: row %d regime %r, expected 'homoclinic'"
                        % (what, i, cols["regime"][i]))
        else:
            R.check(isinstance(err, str) and err, "%s: bad row %d (%s: n=%r, j=%r, h=%r) has error %r"
                    % (what, i, kind, n, j, h, err))
            R.check(isinstance(detail, str) and detail, "%s: bad row %d (%s) has error_detail %r" % (what, i, kind, detail))
            for f in FIELDS:
                R.check(cols[f][i] is None, "%s: bad row %d (%s): %s = %r, expected null" % (what, i, kind, f, cols[f][i]))
    R.check(rows[-1][3] not in ("good", "homoclinic") and cols["error"][-1] is not None,
            "%s: the last row must be a bad row with an error" % what)
    codes = sorted({cols["error"][i] for i in bad_idx if cols["error"][i]})

    # The same states as JSON; the NaN row is left out (JSON has no NaN).
    keep = [i for i, r in enumerate(rows) if r[3] != "nan"]
    body = {"n": [rows[i][0] for i in keep], "j": [rows[i][1] for i in keep], "h": [rows[i][2] for i in keep],
            "fields": FIELDS}
    ans = post_json("/envelopes", body)
    what_j = "JSON /envelopes"
    R.check(ans.get("rows") == len(keep), "%s: rows = %r, expected %d" % (what_j, ans.get("rows"), len(keep)))
    R.check(ans.get("fields") == FIELDS, "%s: fields = %r, expected %r" % (what_j, ans.get("fields"), FIELDS))
    jcols = ans.get("columns", {})
    R.check(set(jcols) == set(FIELDS) | {"error", "error_detail"},
            "%s: columns %s" % (what_j, sorted(jcols)))
    compare_columns(jcols, cols, FIELDS + ["error", "error_detail"], "JSON vs Arrow", index_b=keep)
    j_errors = [e for e in jcols.get("error", []) if e is not None]
    counts: dict[str, int] = {}
    for e in j_errors:
        counts[e] = counts.get(e, 0) + 1
    summ = ans.get("summary", {})
    want_summary = {"rows": len(keep), "ok": len(keep) - len(j_errors), "failed": len(j_errors),
                    "errors": [{"code": c, "rows": counts[c]} for c in sorted(counts)]}
    R.check(summ == want_summary, "%s: summary %r, expected %r" % (what_j, summ, want_summary))
    R.check(len(j_errors) == len(bad_idx) - 1, "%s: %d failed rows, expected %d" % (what_j, len(j_errors), len(bad_idx) - 1))

    # Single-state answers for sampled rows.
    good_idx = [i for i, r in enumerate(rows) if r[3] == "good"]
    pick = {good_idx[-1], good_idx[0]}
    pick |= {i for i, r in enumerate(rows) if r[3] == "homoclinic"}
    for n_ in (2.5, 1e-3):
        pick |= set(rng.sample([i for i in good_idx if rows[i][0] == n_], 3))
    pick |= {i for i in good_idx if rows[i][1] == 0.0 and abs(rows[i][2]) == h_max(rows[i][0], 0.0)}  # cup, cap
    pick |= set(rng.sample(good_idx, max(0, 20 - len(pick))))
    n_single = 0
    for i in sorted(pick):
        n, j, h, _ = rows[i]
        st, hd, raw = get_json("/envelope", {"n": repr(n), "j": repr(j), "h": repr(h)})
        if not R.check(st == 200, "GET /envelope row %d (n=%r, j=%r, h=%r): HTTP %s %s"
                       % (i, n, j, h, st, raw[:300])):
            continue
        single = json.loads(raw)
        n_single += 1
        for f in FIELDS:
            v = single
            for k in SINGLE_PATH[f]:
                v = v.get(k) if isinstance(v, dict) else None
            R.check(same(cols[f][i], v), "batch vs GET /envelope row %d (n=%r, j=%r, h=%r) %s: %s != %s"
                    % (i, n, j, h, f, show(cols[f][i]), show(v)))
    for i in bad_idx:
        n, j, h, kind = rows[i]
        if kind == "nan":
            continue
        st, hd, raw = get_json("/envelope", {"n": repr(n), "j": repr(j), "h": repr(h)})
        code = None
        try:
            code = json.loads(raw)["error"]["code"]
        except Exception:  # noqa: BLE001
            pass
        R.check(400 <= st < 500 and code == cols["error"][i],
                "bad row %d (%s): GET /envelope gives HTTP %s code %r, the batch %r" % (i, kind, st, code, cols["error"][i]))
    return "invariants: %d rows (%d bad, error codes %s), %d record batches sent; JSON equal on %d rows; " \
           "%d rows equal to GET /envelope" % (len(rows), len(bad_idx), codes, math.ceil(len(rows) / 700),
                                               len(keep), n_single)


def section_amplitudes(rng: random.Random):
    rows = []
    for i in range(200):
        scale = (1.0, 1.0, 0.6, 0.03, 7.0)[i % 5]
        rows.append([scale * (2.0 * rng.random() - 1.0) for _ in AMP_COLUMNS])
    rows[3][1] = rows[3][3] = rows[3][5] = 0.0  # real phases
    table = pa.table({k: pa.array([r[c] for r in rows], pa.float64()) for c, k in enumerate(AMP_COLUMNS)})
    res = post_arrow("/envelopes", table, {"fields": ",".join(AMP_FIELDS)})
    what = "Arrow /envelopes (amplitudes)"
    R.check(res.num_rows == len(rows), "%s: %d rows, sent %d" % (what, res.num_rows, len(rows)))
    check_schema(res, AMP_FIELDS, what)
    cols = arrow_columns(res)
    check_no_nan(cols, what)
    md = meta(res)
    R.check((md.get("rows"), md.get("ok"), md.get("failed")) == (str(len(rows)), str(len(rows)), "0"),
            "%s: metadata %r, expected every row ok" % (what, md))
    if res.num_rows != len(rows):
        raise Fatal("%s: cannot compare rows" % what)
    for i in range(len(rows)):
        R.check(cols["error"][i] is None, "%s: row %d %r: error %r %r" % (what, i, rows[i], cols["error"][i],
                                                                           cols["error_detail"][i]))
    ans = post_json("/envelopes", {**{k: [r[c] for r in rows] for c, k in enumerate(AMP_COLUMNS)}, "fields": AMP_FIELDS})
    compare_columns(ans.get("columns", {}), cols, AMP_FIELDS + ["error", "error_detail"], "amplitudes JSON vs Arrow")
    checked = 0
    for i in sorted({0, 3, 4, len(rows) - 1} | set(rng.sample(range(len(rows)), 6))):
        a = rows[i]
        body = {"amplitudes": {"a": {"re": a[0], "im": a[1]}, "b": {"re": a[2], "im": a[3]},
                               "c": {"re": a[4], "im": a[5]}}}
        single = post_json("/envelope", body)
        checked += 1
        for f in AMP_FIELDS:
            v = single
            for k in SINGLE_PATH[f]:
                v = v.get(k) if isinstance(v, dict) else None
            R.check(same(cols[f][i], v), "amplitudes row %d %s: batch %s != POST /envelope %s"
                    % (i, f, show(cols[f][i]), show(v)))
    return "amplitudes: %d rows, JSON equal, %d rows equal to POST /envelope" % (len(rows), checked)


def section_alpha(rng: random.Random):
    rows = []
    for _ in range(50):
        n = rng.choice((1.0, 2.5, 1e-3))
        j = n * (2.0 * rng.random() - 1.0)
        rows.append((n, j, (2.0 * rng.random() - 1.0) * h_max(n, j), "good"))
    res = post_arrow("/envelopes", invariants_table(rows), {"alpha": "0.3", "fields": "p_approx,p"})
    check_schema(res, ["p_approx", "p"], "Arrow /envelopes alpha=0.3")
    cols = arrow_columns(res)
    ans = post_json("/envelopes", {"n": [r[0] for r in rows], "j": [r[1] for r in rows], "h": [r[2] for r in rows],
                                   "alpha": 0.3, "fields": ["p_approx", "p"]})
    compare_columns(ans.get("columns", {}), cols, ["p_approx", "p", "error"], "alpha=0.3 JSON body vs Arrow query")
    default = arrow_columns(post_arrow("/envelopes", invariants_table(rows), {"fields": "p_approx"}))
    R.check(default["p_approx"] != cols["p_approx"], "alpha=0.3 gives the same p_approx as the default alpha")
    for i in (0, 17, 49):
        n, j, h, _ = rows[i]
        st, _, raw = get_json("/envelope", {"n": repr(n), "j": repr(j), "h": repr(h), "alpha": "0.3"})
        if R.check(st == 200, "GET /envelope alpha=0.3 row %d: HTTP %s %s" % (i, st, raw[:300])):
            v = json.loads(raw)["pulsation"]["p_approx"]
            R.check(same(cols["p_approx"][i], v), "alpha=0.3 row %d p_approx: batch %s != GET /envelope %s"
                    % (i, show(cols["p_approx"][i]), show(v)))
    return "alpha: p_approx at alpha=0.3 equal in query and body forms and to GET /envelope"


def section_map():
    q = {"n": "1", "nj": "7", "nh": "5"}
    st, hd_j, raw = http("GET", "/map", None, {"Accept": JSON_TYPE}, q)
    m = json.loads(need_200("GET /map (JSON)", st, hd_j, raw, JSON_TYPE))
    st, hd_a, raw = http("GET", "/map", None, {"Accept": ARROW}, q)
    t = read_arrow(need_200("GET /map (Arrow)", st, hd_a, raw, ARROW), "GET /map")
    nj, nh = len(m["j"]), len(m["u"])
    what = "GET /map Arrow vs JSON"
    R.check((nj, nh) == (7, 5), "GET /map JSON: %d x %d, expected 7 x 5" % (nj, nh))
    R.check(t.num_rows == nj * nh, "%s: %d rows, expected %d" % (what, t.num_rows, nj * nh))
    R.check(set(t.column_names) == set(["j", "u", "h"] + MAP_ARRAYS) and len(t.column_names) == 3 + len(MAP_ARRAYS),
            "%s: columns %s, expected %s" % (what, t.column_names, ["j", "u", "h"] + MAP_ARRAYS))
    if t.column_names != ["j", "u", "h"] + MAP_ARRAYS:
        R.notes.append("GET /map Arrow columns come in the order %s" % t.column_names)
    for f in t.schema:
        R.check(f.type == pa.float64(), "%s: column %s has type %s" % (what, f.name, f.type))
    md = meta(t)
    R.check(md.get("nj") == "7" and md.get("nh") == "5", "%s: metadata nj/nh %r" % (what, md))
    for key in ("n", "alpha"):
        try:
            ok = same(float(md[key]), m[key])
        except (KeyError, ValueError):
            ok = False
        R.check(ok, "%s: metadata %s = %r, JSON %r" % (what, key, md.get(key), m.get(key)))
    flat = {"j": [m["j"][i] for i in range(nj) for _ in range(nh)],
            "u": [m["u"][k] for _ in range(nj) for k in range(nh)],
            "h": [m["u"][k] * m["h_max"][i] for i in range(nj) for k in range(nh)]}
    for name in MAP_ARRAYS:
        flat[name] = [v for row in m[name] for v in row]
    cols = arrow_columns(t)
    check_no_nan(cols, "GET /map Arrow")
    compare_columns(cols, flat, ["j", "u", "h"] + MAP_ARRAYS, what)
    nulls = {k: sum(v is None for v in cols.get(k, [])) for k in ("period", "error_deg_elliptic_parabolic")}
    R.check(nulls["error_deg_elliptic_parabolic"] == nj, "%s: %d nulls in error_deg_elliptic_parabolic, expected %d "
            "(h = 0 of each j)" % (what, nulls["error_deg_elliptic_parabolic"], nj))
    et_j, et_a = hd_j.get("etag"), hd_a.get("etag")
    R.check(et_j is None or et_a is None or et_j != et_a,
            "GET /map: the JSON and Arrow answers carry the same strong ETag %s" % et_j)
    if "accept" not in (hd_a.get("vary") or "").lower():
        R.notes.append("GET /map Arrow answer has no 'Vary: Accept' (vary: %r)" % hd_a.get("vary"))
    sel = ["period", "error_deg_elliptic_parabolic"]
    st, hd, raw = http("GET", "/map", None, {"Accept": ARROW}, {**q, "fields": ",".join(sel)})
    ts = read_arrow(need_200("GET /map?fields= (Arrow)", st, hd, raw, ARROW), "GET /map?fields=")
    arrays = [c for c in ts.column_names if c not in ("j", "u", "h")]
    R.check(set(arrays) == set(sel), "GET /map?fields=%s: array columns %s" % (",".join(sel), arrays))
    compare_columns(arrow_columns(ts), flat, [c for c in ts.column_names if c in flat], "GET /map?fields= vs JSON")
    return "map: 7 x 5 Arrow equal to JSON flattened row-major (%d null periods, %d null EP errors); " \
           "fields= gives %s" % (nulls["period"], nulls["error_deg_elliptic_parabolic"], ts.column_names)


def section_refusals():
    def refused(what, st, raw):
        code = None
        try:
            code = json.loads(raw)["error"]["code"]
        except Exception:  # noqa: BLE001
            pass
        R.check(400 <= st < 500 and isinstance(code, str),
                "%s: HTTP %s with body %r, expected a 4xx with {\"error\": {\"code\": ...}}" % (what, st, raw[:300]))
        return "%s %s" % (st, code)

    def js(obj, query=None):
        return http("POST", "/envelopes", json.dumps(obj).encode(), {"Content-Type": JSON_TYPE}, query)

    seen = []
    st, _, raw = js({"n": [1.0], "j": [0.3], "h": [0.05], "fields": ["p", "no_such_field"]})
    seen.append(refused("unknown field in the body", st, raw))
    st, _, raw = js({"n": [1.0], "j": [0.3], "h": [0.05]}, {"fields": "p,no_such_field"})
    seen.append(refused("unknown field in the query", st, raw))
    st, _, raw = js({"n": [1.0, 1.0], "j": [0.3], "h": [0.05, 0.01]})
    seen.append(refused("columns of unequal length", st, raw))
    sink = io.BytesIO()
    t = pa.table({"n": pa.array([1.0], pa.float64()), "j": pa.array([0.3], pa.float64())})
    with pa.ipc.new_stream(sink, t.schema) as w:
        w.write_table(t)
    st, _, raw = http("POST", "/envelopes", sink.getvalue(), {"Content-Type": ARROW, "Accept": ARROW})
    seen.append(refused("Arrow table without column h", st, raw))
    st, _, raw = http("POST", "/envelopes", b"not an arrow stream at all", {"Content-Type": ARROW, "Accept": ARROW})
    seen.append(refused("a body that is not an Arrow stream", st, raw))
    return "refusals: %s" % ", ".join(seen)


def section_readme() -> str:
    """The README's Python example (Arrow -> pandas), run as written against BASE."""
    import pathlib
    import re

    readme = (pathlib.Path(__file__).resolve().parents[3] / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    block = next((b for b in blocks if "/envelopes" in b), None)
    if block is None:
        raise Fatal("README.md has no Python example of POST /envelopes")
    lines = [line for line in block.splitlines() if line.strip()]
    R.check(len(lines) <= 5, "the README's example is %d lines, not five" % len(lines))
    scope: dict = {}
    exec(block.replace("http://127.0.0.1:8080", BASE), scope)
    df = scope.get("df")
    if df is None:
        raise Fatal("the README's example made no `df`")
    R.check(list(df.columns) == ["p", "period", "precession_deg", "regime", "error", "error_detail"],
            "README example: columns %s" % list(df.columns))
    body = json.dumps({"n": [1, 1, 2], "j": [0.3, 0.5, -1], "h": [0.05, 0.2, 0.1],
                       "fields": ["p", "period", "precession_deg", "regime"]}).encode()
    st, _, raw = http("POST", "/envelopes", body, {"Content-Type": "application/json"})
    if st != 200:
        raise Fatal("JSON twin of the README example: %d" % st)
    cols = json.loads(raw)["columns"]
    for name in ("p", "period", "precession_deg", "regime", "error"):
        got = [None if (v is None or v != v) else v for v in df[name].tolist()]
        R.check(got == cols[name], "README example: %s %r vs JSON %r" % (name, got, cols[name]))
    return "readme: the Python example gives a %d x %d DataFrame equal to the JSON answer" % df.shape


def main() -> int:
    global BASE
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", default="http://127.0.0.1:8080", help="the running service")
    ap.add_argument("--seed", type=int, default=20250917)
    args = ap.parse_args()
    BASE = args.base.rstrip("/")
    try:
        http("GET", "/healthz")
    except OSError as e:
        print("arrow_batch: cannot reach %s: %s" % (BASE, e), file=sys.stderr)
        return 2
    rng = random.Random(args.seed)
    done = []
    for name, fn in (("invariants", lambda: section_invariants(rng)), ("amplitudes", lambda: section_amplitudes(rng)),
                     ("alpha", lambda: section_alpha(rng)), ("map", section_map), ("refusals", section_refusals),
                     ("readme", section_readme)):
        R.section = name
        try:
            done.append(fn())
        except Fatal as e:
            R.fail("stopped: %s" % e)
    print("arrow_batch against %s (pyarrow %s, seed %d)" % (BASE, pa.__version__, args.seed))
    for line in done:
        print("  " + line)
    for note in R.notes:
        print("  note: " + note)
    if R.failures:
        total = sum(len(v) for v in R.failures.values())
        print("FAILED: %d mismatches" % total, file=sys.stderr)
        for section, msgs in R.failures.items():
            print("[%s] %d" % (section, len(msgs)), file=sys.stderr)
            for msg in msgs[:40]:
                print("  " + msg, file=sys.stderr)
            if len(msgs) > 40:
                print("  ... and %d more" % (len(msgs) - 40), file=sys.stderr)
        return 1
    print("arrow_batch: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
