// Call every operation of the served OpenAPI document with openapi-fetch and the
// types openapi-typescript generates from it (generated/schema.d.ts).
//
//     node dist/call_every_operation.js http://127.0.0.1:8080
//
// Type-checked with `tsc --strict` first: `calls` is a Record over every
// operationId of the generated `operations`, so an operation without a call does
// not compile; at run time the served document's operationIds are compared with
// `calls` as well. Each call's 200 is typed by the generated schema (and its
// fields checked at run time), and one bad input per operation must come back as
// the typed ErrorBody naming the field.

import createClient from "openapi-fetch";
import type { components, operations, paths } from "./generated/schema.js";

type OperationId = keyof operations;
type ErrorBody = components["schemas"]["ErrorBody"];

const base = (process.argv[2] ?? "").replace(/\/$/, "");
const client = createClient<paths>({ baseUrl: base });
// The column answers (/envelopes, /map) are JSON or Arrow: this client's types
// are those of their JSON form.
const jsonClient = createClient<paths, "application/json">({ baseUrl: base });
const failures: string[] = [];

function fail(op: OperationId | string, what: string): void {
  failures.push(`${op}: ${what}`);
  console.error(`FAIL ${op}: ${what}`);
}

function isNumber(v: unknown): v is number {
  return typeof v === "number" && Number.isFinite(v);
}

function expectOk<T>(op: OperationId, r: { data?: T; error?: unknown; response: Response }): T | undefined {
  if (r.response.status !== 200 || r.data === undefined) {
    fail(op, `expected 200, got ${r.response.status}: ${JSON.stringify(r.error)}`);
    return undefined;
  }
  return r.data;
}

function expectText(op: OperationId, r: { data?: string; response: Response }, type: string, starts: string): void {
  const data = expectOk(op, r);
  if (data === undefined) return;
  const got = r.response.headers.get("content-type") ?? "";
  if (!got.startsWith(type)) fail(op, `content-type ${got}, expected ${type}`);
  if (typeof data !== "string" || !data.startsWith(starts)) fail(op, `200 text does not start with ${starts}`);
}

function expectError(op: OperationId, r: { error?: ErrorBody; response: Response }, status: number, field: string): void {
  if (r.response.status !== status || r.error === undefined) {
    fail(op, `bad input: expected ${status}, got ${r.response.status}`);
    return;
  }
  const detail = r.error.error;
  if (typeof detail?.code !== "string" || detail.code.length === 0) fail(op, `bad input: no error.code`);
  if (typeof detail?.message !== "string") fail(op, `bad input: no error.message`);
  if (detail?.field !== field) fail(op, `bad input: error.field is ${JSON.stringify(detail?.field)}, expected ${field}`);
}

function near(op: OperationId, what: string, got: unknown, want: number): void {
  if (!isNumber(got) || Math.abs(got - want) > 1e-9) fail(op, `${what} = ${String(got)}, expected ${want}`);
}

const inv = { n: 1, j: 0.3, h: 0.05 };
const amps = { a: { re: 0.6, im: 0 }, b: { re: 0.3, im: 0.1 }, c: { re: 0.2, im: -0.1 } };

const calls: Record<OperationId, () => Promise<void>> = {
  async get_envelope() {
    const ok = expectOk("get_envelope", await client.GET("/envelope", { params: { query: inv } }));
    if (ok) {
      const deg: number = ok.precession.deg;
      near("get_envelope", "precession.deg", deg, 65.78816858553246);
      if (typeof ok.regime !== "string") fail("get_envelope", "regime is not a string");
    }
    const bad = await client.GET("/envelope", { params: { query: { n: 1, j: 0.5, h: 0.2 } } });
    expectError("get_envelope", bad, 422, "h");
  },
  async post_envelope() {
    const ok = expectOk("post_envelope", await client.POST("/envelope", { body: { amplitudes: amps } }));
    if (ok) near("post_envelope", "invariants.j", ok.invariants.j, 0.26);
    const real = expectOk("post_envelope", await client.POST("/envelope", { body: { invariants: inv, spring: { g: 9.81, length: 2 } } }));
    if (real && real.physical?.length !== 2) fail("post_envelope", `invariants on a spring: physical = ${JSON.stringify(real.physical)}`);
    const bad = await client.POST("/envelope", { body: { invariants: { n: 1, j: 0.5, h: 0.2 } } });
    expectError("post_envelope", bad, 422, "invariants.h");
  },
  async get_precession() {
    const ok = expectOk("get_precession", await client.GET("/precession", { params: { query: inv } }));
    if (ok && ok.methods.length !== 8) fail("get_precession", `${ok.methods.length} methods, expected 8`);
    const bad = await client.GET("/precession", { params: { query: { ...inv, alpha: 2 } } });
    expectError("get_precession", bad, 422, "alpha");
  },
  async post_precession() {
    const ok = expectOk("post_precession", await client.POST("/precession", { body: { amplitudes: amps } }));
    if (ok) {
      near("post_precession", "exact.deg", ok.exact.deg, 68.0987177834817);
      const first = ok.methods[0];
      if (first?.method !== "jacobi" || !isNumber(first.error_deg)) fail("post_precession", "methods[0] is not jacobi");
    }
    const bad = await client.POST("/precession", { body: { invariants: inv, alpha: 7 } });
    expectError("post_precession", bad, 422, "alpha");
  },
  async post_trajectory() {
    const body = { state: { invariants: inv }, periods: 1, samples: 3 };
    const ok = expectOk("post_trajectory", await client.POST("/trajectory", { body }));
    // One 200 for JSON and CSV: the body is typed TrajectoryResponse | string.
    if (typeof ok === "string") fail("post_trajectory", "JSON was asked for, text came back");
    else if (ok) {
      const t: number[] = ok.series.t;
      if (t.length !== 3 || !t.every(isNumber)) fail("post_trajectory", `series.t is ${JSON.stringify(t)}`);
    }
    // The other forms of the state and of the sample times.
    const bob = { g: 9.81, length: 1, x: 0.02, y: 0, z: 0.03, vx: 0, vy: 0.01, vz: 0 };
    const windowed = await client.POST("/trajectory", {
      body: { state: { pendulum: bob }, model: "full", t_end: 3, t_start: 1, samples: 5 },
    });
    const w = expectOk("post_trajectory", windowed);
    if (typeof w !== "string" && w && (w.series.t[0] !== 1 || w.series.t[4] !== 3)) {
      fail("post_trajectory", `window [1, 3] sampled at ${JSON.stringify(w.series.t)}`);
    }
    const at = expectOk("post_trajectory", await client.POST("/trajectory", { body: { state: { amplitudes: amps }, times: [0.5, 4] } }));
    if (typeof at !== "string" && at && at.series.t.length !== 2) fail("post_trajectory", "times [0.5, 4] not sampled");
    const csv = await client.POST("/trajectory", { body, params: { query: { format: "csv" } }, parseAs: "text" });
    expectText("post_trajectory", csv, "text/csv", "t,a_re,a_im");
    const accept = await client.POST("/trajectory", { body, headers: { accept: "text/csv" }, parseAs: "text" });
    expectText("post_trajectory", accept, "text/csv", "t,a_re,a_im");
    const bad = await client.POST("/trajectory", { body: { ...body, samples: 0 } });
    expectError("post_trajectory", bad, 422, "samples");
  },
  async get_trajectory() {
    const query = { ...inv, t_start: 1, t_end: 3, samples: 5 };
    const ok = expectOk("get_trajectory", await client.GET("/trajectory", { params: { query } }));
    if (typeof ok === "string") fail("get_trajectory", "JSON was asked for, text came back");
    else if (ok && (ok.series.t.length !== 5 || ok.series.t[0] !== 1 || ok.series.t[4] !== 3)) {
      fail("get_trajectory", `window [1, 3] of 5 sampled at ${JSON.stringify(ok.series.t)}`);
    }
    const bob = { g: 9.81, length: 1, x: 0.02, y: 0, z: 0.03, vx: 0, vy: 0.01, vz: 0 };
    const full = expectOk("get_trajectory", await client.GET("/trajectory", { params: { query: { ...bob, model: "full", periods: 1, samples: 4 } } }));
    if (typeof full !== "string" && full && full.series.t.length !== 4) fail("get_trajectory", "the bob's 4 samples");
    const csv = await client.GET("/trajectory", { params: { query: { ...inv, periods: 1, samples: 3, format: "csv" } }, parseAs: "text" });
    expectText("get_trajectory", csv, "text/csv", "t,a_re,a_im");
    const bad = await client.GET("/trajectory", { params: { query: { ...inv, periods: 1, samples: 0 } } });
    expectError("get_trajectory", bad, 422, "samples");
  },
  async post_trajectory_csv() {
    const body = { state: { invariants: inv }, periods: 1, samples: 3 };
    const csv = await client.POST("/trajectory.csv", { body, parseAs: "text" });
    expectText("post_trajectory_csv", csv, "text/csv", "t,a_re,a_im");
    const bad = await client.POST("/trajectory.csv", { body: { ...body, samples: 0 } });
    expectError("post_trajectory_csv", bad, 422, "samples");
  },
  async post_inverse() {
    const ok = expectOk("post_inverse", await client.POST("/inverse", { body: { n: 1, p: 0.9, precession_deg: 30 } }));
    if (ok) near("post_inverse", "achieved.precession_deg", ok.achieved.precession_deg, 30);
    const rad = expectOk("post_inverse", await client.POST("/inverse", { body: { n: 1, p: 0.9, precession_rad: 0.5 } }));
    if (rad) near("post_inverse", "achieved.precession_rad", rad.achieved.precession_rad, 0.5);
    const bad = await client.POST("/inverse", { body: { n: 1, p: 1.5, precession_deg: 30 } });
    expectError("post_inverse", bad, 422, "p");
  },
  async get_inverse() {
    const ok = expectOk("get_inverse", await client.GET("/inverse", { params: { query: { n: 1, p: 0.9, precession_deg: 30 } } }));
    if (ok) near("get_inverse", "achieved.precession_deg", ok.achieved.precession_deg, 30);
    const bad = await client.GET("/inverse", { params: { query: { n: 1, p: 1.5, precession_deg: 30 } } });
    expectError("get_inverse", bad, 422, "p");
  },
  async post_envelopes() {
    const body = { n: [1, 1, 2], j: [0.3, 0.5, -1], h: [0.05, 0.2, 0.1], fields: ["p" as const, "period" as const, "precession_rad" as const, "regime" as const] };
    const ok = expectOk("post_envelopes", await jsonClient.POST("/envelopes", { body }));
    if (ok) {
      if (ok.rows !== 3 || ok.columns.error[1] !== "outside_accessible_domain" || ok.summary.failed !== 1) {
        fail("post_envelopes", `rows ${ok.rows}, errors ${JSON.stringify(ok.columns.error)}, failed ${ok.summary.failed}`);
      }
      near("post_envelopes", "columns.precession_rad[0]", ok.columns.precession_rad?.[0], 1.1482201506746421);
      if (ok.columns.regime?.[2] !== "pulsating") fail("post_envelopes", `regime ${JSON.stringify(ok.columns.regime)}`);
    }
    const bad = await jsonClient.POST("/envelopes", { body: { n: [1, 1], j: [0.3], h: [0.05, 0.1] } });
    expectError("post_envelopes", bad, 422, "j");
  },
  async get_map() {
    const ok = expectOk("get_map", await jsonClient.GET("/map", { params: { query: { n: 1, nj: 6, nh: 5 } } }));
    // Without `fields` the summary comes (it is optional: absent when `fields` leaves out its inputs).
    if (ok && (ok.u.length !== 5 || !isNumber(ok.summary?.best_alpha?.alpha))) fail("get_map", "no u grid or best alpha");
    const bad = await jsonClient.GET("/map", { params: { query: { n: 1, nj: 1000, nh: 1000 } } });
    expectError("get_map", bad, 422, "nj");
  },
  async plot_bloom_svg() {
    const query = { p: 0.9, precession_deg: 80 };
    expectText("plot_bloom_svg", await client.GET("/plot/bloom.svg", { params: { query }, parseAs: "text" }), "image/svg+xml", "<svg");
    const bad = await client.GET("/plot/bloom.svg", { params: { query: { ...query, p: 2 } } });
    expectError("plot_bloom_svg", bad, 422, "p");
  },
  async plot_map_svg() {
    const query = { quantity: "error_dgc", nj: 10, nh: 10 } as const;
    expectText("plot_map_svg", await client.GET("/plot/map.svg", { params: { query }, parseAs: "text" }), "image/svg+xml", "<svg");
    const bad = await client.GET("/plot/map.svg", { params: { query: { quantity: "error_dgc", alpha: 5 } } });
    expectError("plot_map_svg", bad, 422, "alpha");
  },
  async plot_trajectory_svg() {
    const query = { j: 0.3, h: 0.05, periods: 3 };
    expectText("plot_trajectory_svg", await client.GET("/plot/trajectory.svg", { params: { query }, parseAs: "text" }), "image/svg+xml", "<svg");
    const bad = await client.GET("/plot/trajectory.svg", { params: { query: { ...query, periods: -1 } } });
    expectError("plot_trajectory_svg", bad, 422, "periods");
  },
  // The probes take no input, so there is no bad input to send.
  async get_healthz() {
    const ok = expectOk("get_healthz", await client.GET("/healthz"));
    if (ok && ok.status !== "ok") fail("get_healthz", `status ${ok.status}`);
  },
  async get_readyz() {
    const ok = expectOk("get_readyz", await client.GET("/readyz"));
    if (ok && ok.status !== "ok") fail("get_readyz", `status ${ok.status}`);
  },
};

async function main(): Promise<number> {
  const documentFile = process.argv[3];
  const document = documentFile
    ? JSON.parse((await import("node:fs")).readFileSync(documentFile, "utf8"))
    : await (await fetch(`${base}/openapi.json`)).json();
  const served = new Set<string>();
  for (const [path, item] of Object.entries(document.paths as Record<string, Record<string, { operationId?: string }>>)) {
    for (const [method, op] of Object.entries(item)) {
      if (["get", "put", "post", "delete", "patch", "head", "options", "trace"].includes(method)) {
        served.add(op.operationId ?? `${method.toUpperCase()} ${path} (no operationId)`);
      }
    }
  }
  for (const op of served) if (!(op in calls)) fail(op, "operation of the served document with no call in call_every_operation.ts");
  for (const op of Object.keys(calls)) if (!served.has(op)) fail(op, "called here but not in the served document");

  for (const op of Object.keys(calls) as OperationId[]) {
    if (!served.has(op)) continue;
    const before = failures.length;
    try {
      await calls[op]();
    } catch (e) {
      fail(op, `threw ${String(e)}`);
    }
    console.log(`${failures.length === before ? "ok  " : "FAIL"} ${op}`);
  }
  if (failures.length > 0) {
    console.error(`\n${failures.length} contract failure(s) through openapi-fetch`);
    return 1;
  }
  console.log(`\nall ${served.size} operations called through openapi-fetch`);
  return 0;
}

process.exitCode = await main();
