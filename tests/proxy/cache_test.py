"""What a caching proxy in front of the service stores and replays.

    python3 tests/proxy/cache_test.py --proxy http://127.0.0.1:PORT

Run by scripts/proxy_test.sh against nginx (Debian's) configured as a CDN
would be: `proxy_cache` with `proxy_cache_revalidate on` and a default
lifetime for every status (`proxy_cache_valid any 10m`), so that only the
service's own headers keep an answer out of the cache; nginx reports
`X-Cache-Status` (MISS, HIT, REVALIDATED, ...) and `X-Upstream-Status`.
The service behind it runs with `--cors-origins http://a.example,
http://b.example,...` and `--cache-max-age-s 2`.

Each check prints `ok - ...` or `FAIL - ...`; the script exits non-zero if
any failed. Each check asks its own URLs (the service refuses unknown query
parameters, so they differ in their values); the proxy's cache is new for
each run.
"""

import argparse
import gzip
import http.client
import sys
import time
import urllib.parse

ARROW = "application/vnd.apache.arrow.stream"


class Reply:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers  # list of (name lower-case, value)
        self.body = body

    def all(self, name):
        return [v for (k, v) in self.headers if k == name]

    def one(self, name):
        values = self.all(name)
        return values[0] if values else None

    @property
    def cache(self):
        return self.one("x-cache-status")


def get(base, path, headers=()):
    url = urllib.parse.urlsplit(base)
    connection = http.client.HTTPConnection(url.hostname, url.port, timeout=30)
    try:
        connection.putrequest("GET", path, skip_accept_encoding=True)
        for name, value in headers:
            connection.putheader(name, value)
        connection.endheaders()
        response = connection.getresponse()
        body = response.read()
        pairs = [(k.lower(), v) for (k, v) in response.getheaders()]
        return Reply(response.status, pairs, body)
    finally:
        connection.close()


class Checks:
    def __init__(self):
        self.failed = 0
        self.passed = 0

    def check(self, name, fn):
        try:
            detail = fn()
            print(f"ok - {name}" + (f": {detail}" if detail else ""))
            self.passed += 1
        except AssertionError as e:
            print(f"FAIL - {name}: {e}")
            self.failed += 1
        except Exception as e:  # an answer not of the expected shape
            print(f"FAIL - {name}: {type(e).__name__}: {e}")
            self.failed += 1


def expect(condition, message):
    if not condition:
        raise AssertionError(message)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--proxy", required=True, help="the caching proxy's base URL")
    parser.add_argument("--max-age", type=float, default=2.0, help="the service's --cache-max-age-s")
    args = parser.parse_args()
    base = args.proxy.rstrip("/")
    checks = Checks()

    def media_types_never_mixed():
        path = "/map?n=1&nj=4&nh=4&fields=p"
        asked = [("application/json", "application/json"), (ARROW, ARROW), ("application/json", "application/json"), (ARROW, ARROW)]
        seen = []
        for accept, expected in asked:
            reply = get(base, path, [("accept", accept)])
            expect(reply.status == 200, f"{accept}: {reply.status}")
            content_type = reply.one("content-type") or ""
            expect(content_type.startswith(expected), f"asked {accept}, got {content_type} ({reply.cache})")
            if expected == ARROW:
                expect(reply.body[:4] == b"\xff\xff\xff\xff", f"the Arrow answer's body starts {reply.body[:8]!r}")
            else:
                expect(reply.body.lstrip()[:1] == b"{", f"the JSON answer's body starts {reply.body[:8]!r}")
            seen.append(reply.cache)
        again = get(base, path, [("accept", ARROW)])
        expect(again.cache == "HIT" and (again.one("content-type") or "").startswith(ARROW), f"the second Arrow visitor: {again.cache}")
        return f"cache status {seen + [again.cache]}"

    def codings_never_mixed():
        path = "/envelope?n=1&j=0.3&h=0.05"
        statuses = []
        for coding in ["gzip", None, "gzip", None, None]:
            headers = [("accept-encoding", coding)] if coding else []
            reply = get(base, path, headers)
            expect(reply.status == 200, f"{coding}: {reply.status}")
            got = reply.one("content-encoding")
            expect(got == coding, f"asked {coding or 'no coding'}, got {got} ({reply.cache})")
            body = gzip.decompress(reply.body) if got == "gzip" else reply.body
            expect(body.startswith(b"{"), f"body {body[:16]!r}")
            statuses.append(reply.cache)
        expect(statuses[-1] == "HIT", f"the second plain visitor: {statuses}")
        return f"cache status {statuses}"

    def origins_never_mixed():
        path = "/precession?n=0.1&j=0.03&h=0.0016"
        statuses = []
        for origin in ["http://a.example", "http://b.example", "http://b.example", None, "http://a.example"]:
            headers = [("origin", origin)] if origin else []
            reply = get(base, path, headers)
            expect(reply.status == 200, f"{origin}: {reply.status}")
            allowed = reply.one("access-control-allow-origin")
            expect(allowed == origin, f"from {origin}, Access-Control-Allow-Origin {allowed} ({reply.cache})")
            statuses.append(reply.cache)
        expect("HIT" in statuses, f"no visitor was served from the cache: {statuses}")
        return f"cache status {statuses}"

    def one_vary_line():
        path = "/map?n=1&nj=3&nh=3"
        reply = get(base, path, [("accept", ARROW), ("accept-encoding", "gzip"), ("origin", "http://a.example")])
        lines = reply.all("vary")
        expect(len(lines) == 1, f"Vary lines {lines}")
        names = sorted(n.strip() for n in lines[0].split(","))
        expect(names == ["accept", "accept-encoding", "origin"], f"Vary {lines[0]}")
        return lines[0]

    def second_visitor_hit_without_request_id():
        path = "/envelope?n=2&j=0.5&h=0.1"
        first = get(base, path, [("x-request-id", "first-visitor")])
        second = get(base, path, [("x-request-id", "second-visitor")])
        expect(first.status == 200 and second.status == 200, f"{first.status}, {second.status}")
        expect(first.cache == "MISS" and second.cache == "HIT", f"{first.cache}, {second.cache}")
        expect(first.body == second.body, "the HIT's body differs")
        for reply in (first, second):
            expect(reply.one("x-request-id") is None, f"x-request-id {reply.one('x-request-id')} ({reply.cache})")
        return "MISS, then HIT; neither carries an x-request-id"

    def revalidation_gives_304():
        path = "/envelope?n=3&j=1&h=0.2"
        first = get(base, path)
        tag = first.one("etag")
        expect(first.status == 200 and tag, f"{first.status}, ETag {tag}")
        expect(first.one("cache-control") == f"public, max-age={int(args.max_age)}", first.one("cache-control"))
        time.sleep(args.max_age + 1.0)  # the stored answer is now stale
        stale = get(base, path)
        expect(stale.cache == "REVALIDATED", f"after max-age: {stale.cache}")
        expect(stale.one("x-upstream-status") == "304", f"the origin answered {stale.one('x-upstream-status')}")
        expect(stale.body == first.body, "the revalidated body differs")
        conditional = get(base, path, [("if-none-match", tag)])
        expect(conditional.status == 304 and conditional.body == b"", f"If-None-Match: {conditional.status}")
        return f"{stale.cache} (origin 304), the client's If-None-Match 304"

    def errors_never_stored():
        statuses = []
        for path, status in [
            ("/envelope?n=1&j=2&h=0", 422),
            ("/nowhere", 404),
            ("/embed/v/0000000000000000/swinging-spring.js", 404),
        ]:
            for _ in range(2):
                reply = get(base, path)
                expect(reply.status == status, f"{path}: {reply.status}")
                expect(reply.one("cache-control") == "no-store", f"{path}: Cache-Control {reply.one('cache-control')}")
                expect(reply.cache != "HIT", f"{path}: served from the cache")
                statuses.append(reply.cache)
        return f"cache status {statuses}"

    def versioned_modules_immutable():
        loader = get(base, "/embed/swinging-spring.js")
        expect(loader.status == 200, f"loader: {loader.status}")
        expect(loader.one("cache-control") == "public, max-age=60", f"loader: {loader.one('cache-control')}")
        text = loader.body.decode()
        start = text.index('"./v/') + 3
        versioned = "/embed/" + text[start:text.index('"', start)]
        replies = [get(base, versioned) for _ in range(2)]
        for reply in replies:
            expect(reply.status == 200, f"{versioned}: {reply.status}")
            expect("immutable" in (reply.one("cache-control") or ""), f"{versioned}: {reply.one('cache-control')}")
        expect(replies[1].cache == "HIT", f"{versioned}: {[r.cache for r in replies]}")
        return f"{versioned}: {replies[0].one('cache-control')}"

    def prefix_mount():
        page = get(base, "/spring/")
        expect(page.status == 200, f"/spring/: {page.status}")
        html = page.body.decode()
        start = html.index('src="embed/v/') + 5
        script = html[start:html.index('"', start)]
        module = get(base, "/spring/" + script)
        expect(module.status == 200, f"/spring/{script}: {module.status}")
        answer = get(base, "/spring/precession?n=0.1&j=0.03&h=0.0016")
        expect(answer.status == 200, f"/spring/precession: {answer.status}")
        return f"/spring/ and /spring/{script}"

    for name, fn in [
        ("JSON and Arrow answers of one URL are never mixed", media_types_never_mixed),
        ("gzip and plain answers of one URL are never mixed", codings_never_mixed),
        ("two CORS origins are never mixed", origins_never_mixed),
        ("one Vary line with every dimension", one_vary_line),
        ("the second visitor is a HIT, and no request id is replayed", second_visitor_hit_without_request_id),
        ("a stale answer is revalidated with a 304", revalidation_gives_304),
        ("errors are never stored", errors_never_stored),
        ("versioned modules are immutable and cached; the loader is short-lived", versioned_modules_immutable),
        ("the service under a path prefix", prefix_mount),
    ]:
        checks.check(name, fn)
    print(f"cache proxy: {checks.passed} passed, {checks.failed} failed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
