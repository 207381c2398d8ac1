// The teaching page: every number comes from the service's public API
// (/inverse, /trajectory, /envelope, /precession), called exactly as any other
// program would call it. Nothing here solves an equation; it only draws.
"use strict";

const $ = (id) => document.getElementById(id);

/** Inputs that the API may name in an error, by the last part of its `field`. */
const FIELDS = ["n", "j", "h", "p", "precession_deg", "x", "y", "z", "vx", "vy", "vz", "g", "length", "periods", "model"];
/** API fields reported under another input. */
const FIELD_ALIASES = { samples: "periods", t_end: "periods", spring: "g", pendulum: "g" };
/** Samples per swing of the pendulum: smooth curves and animation. */
const SAMPLES_PER_SWING = 40;
const MIN_SAMPLES = 400;
const MAX_SAMPLES = 20000;
const COLOURS = { a: "#1f5fbf", b: "#c0392b", c: "#1e8449", ink: "#1d2330", muted: "#8a93a3", grid: "#e3e7ee" };

const view = {
  sim: null, // the loaded trajectory, see load()
  playing: true,
  t: 0, // simulated time (s)
  lastFrame: null,
  token: 0, // the latest request; older answers are dropped
  pending: null,
  plots: null, // the time plots without their cursor, drawn once per trajectory and size
};

// ---------------------------------------------------------------- the API

class ApiError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error.message : `the service answered HTTP ${status}`);
    this.status = status;
    this.field = body && body.error && body.error.field ? body.error.field : "";
  }
}

async function api(method, path, body) {
  const init = { method, headers: { accept: "application/json" } };
  if (body !== undefined) {
    init.headers["content-type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  const text = await response.text();
  let json = null;
  try {
    json = JSON.parse(text);
  } catch (_) {
    json = null;
  }
  if (!response.ok) throw new ApiError(response.status, json);
  return json;
}

/** The input's number, or its raw text so that the API explains what is wrong with it. */
function value(id) {
  const raw = $(id).value.trim();
  const number = Number(raw);
  return raw !== "" && Number.isFinite(number) ? number : raw;
}

function query(inv) {
  return new URLSearchParams({ n: String(inv.n), j: String(inv.j), h: String(inv.h) }).toString();
}

function mode() {
  return document.querySelector('input[name="mode"]:checked').value;
}

// ---------------------------------------------------------------- errors and status

function clearErrors() {
  for (const id of FIELDS) {
    const out = $(`err-${id}`);
    if (out) out.textContent = "";
    $(id).removeAttribute("aria-invalid");
  }
  $("form-error").textContent = "";
}

function visible(element) {
  return element && !element.closest("fieldset[hidden]");
}

function showError(error) {
  const message = error instanceof ApiError ? error.message : `The service could not be reached (${error.message}).`;
  const last = error instanceof ApiError ? error.field.split(".").pop() : "";
  const id = FIELD_ALIASES[last] || last;
  const out = FIELDS.includes(id) ? $(`err-${id}`) : null;
  if (out && visible(out)) {
    out.textContent = message;
    $(id).setAttribute("aria-invalid", "true");
  } else {
    $("form-error").textContent = error.field ? `${error.field}: ${message}` : message;
  }
  document.body.dataset.state = "error";
  status("Not computed: see the message above.");
}

function status(text) {
  $("status").textContent = text;
}

// ---------------------------------------------------------------- computing

/** Collapse the `change` and `submit` of one Enter into one computation. */
function requestCompute() {
  clearTimeout(view.pending);
  view.pending = setTimeout(compute, 20);
}

async function compute() {
  const token = ++view.token;
  clearErrors();
  document.body.dataset.state = "computing";
  status("Computing…");
  const started = performance.now();
  try {
    const spring = { g: value("g"), length: value("length") };
    const current = mode();
    let request;
    if (current === "invariants") {
      request = { state: { invariants: { n: value("n"), j: value("j"), h: value("h") } }, spring };
    } else if (current === "envelope") {
      const inverse = await api("POST", "/inverse", {
        n: value("n"),
        p: value("p"),
        precession_deg: value("precession_deg"),
        pendulum: spring,
      });
      request = { state: { pendulum: inverse.initial_conditions.pendulum } };
    } else {
      const bob = {};
      for (const id of ["x", "y", "z", "vx", "vy", "vz"]) bob[id] = value(id);
      request = { state: { pendulum: { ...spring, ...bob } } };
    }
    // One sample at t = 0 gives the state's invariants and envelope.
    const probe = await api("POST", "/trajectory", { ...request, times: [0] });
    const inv = current === "invariants" ? request.state.invariants : probe.invariants;
    const [envelope, precession] = await Promise.all([
      api("GET", `/envelope?${query(inv)}`),
      api("GET", `/precession?${query(inv)}`),
    ]);
    const g = typeof spring.g === "number" ? spring.g : 9.81;
    const length = typeof spring.length === "number" ? spring.length : 1;
    const swing = 2 * Math.PI * Math.sqrt(length / g);
    const period = envelope.pulsation.period;
    const periods = value("periods");
    const timing =
      period === null
        ? { t_end: 20 * swing } // the homoclinic orbit: no pulsation period
        : { periods };
    const span = period === null ? 20 * swing : (typeof periods === "number" ? periods : 1) * period;
    const samples = Math.round(Math.min(MAX_SAMPLES, Math.max(MIN_SAMPLES, (span / swing) * SAMPLES_PER_SWING)));
    const trajectory = await api("POST", "/trajectory", { ...request, model: $("model").value, ...timing, samples });
    if (token !== view.token) return; // a newer request has started
    load(trajectory, envelope, precession, performance.now() - started);
  } catch (error) {
    if (token !== view.token) return;
    showError(error);
  }
}

function load(trajectory, envelope, precession, elapsedMs) {
  const s = trajectory.series;
  const horizontal = Math.max(1e-12, ...s.x.map(Math.abs), ...s.y.map(Math.abs));
  view.sim = {
    trajectory,
    envelope,
    precession,
    series: s,
    tStart: s.t[0],
    tEnd: s.t[s.t.length - 1],
    dt: s.t.length > 1 ? s.t[1] - s.t[0] : 1,
    horizontal,
    length: trajectory.series.z ? Number(value("length")) || 1 : 1,
  };
  view.t = view.sim.tStart;
  view.plots = null;
  showNumbers(trajectory, envelope, precession);
  document.body.dataset.trajectories = String(Number(document.body.dataset.trajectories || 0) + 1);
  document.body.dataset.state = "ready";
  const model = trajectory.model === "full" ? "full elastic pendulum" : "three-wave envelope";
  status(`${model}: ${trajectory.samples} samples over ${fmt(view.sim.tEnd, 4)} s, computed in ${Math.round(elapsedMs)} ms.`);
}

// ---------------------------------------------------------------- numbers

function fmt(x, digits = 6) {
  if (x === null || x === undefined || !Number.isFinite(x)) return "–";
  if (x === 0) return "0";
  const magnitude = Math.abs(x);
  return magnitude >= 1e-3 && magnitude < 1e6 ? Number(x.toPrecision(digits)).toString() : x.toExponential(digits - 1);
}

const REGIMES = {
  pulsating: "pulsating, with stepwise precession",
  planar: "planar: J = 0, pulsation without precession",
  elliptic_parabolic: "elliptic-parabolic: |H| = h_max, no pulsation",
  conical: "conical: |J| = N, the bob circles",
  homoclinic: "homoclinic: J = H = 0, infinite period",
  cup: "cup (Vitt & Gorelik): J = 0, H = +h_max",
  cap: "cap (Vitt & Gorelik): J = 0, H = −h_max",
};

function showNumbers(trajectory, envelope, precession) {
  const deg = precession.exact.deg;
  const out = $("precession-deg");
  out.textContent = `${deg.toFixed(6)}°`;
  out.dataset.value = String(deg);
  $("p-value").textContent = fmt(envelope.pulsation.p);
  $("period-value").textContent =
    envelope.pulsation.period === null ? "∞ (homoclinic)" : `${fmt(envelope.pulsation.period)} s`;
  $("regime-value").textContent = REGIMES[envelope.regime] || envelope.regime;
  const inv = trajectory.invariants;
  $("invariants-value").textContent = `${fmt(inv.n)}, ${fmt(inv.j)}, ${fmt(inv.h)}`;
  $("energy-label").textContent =
    trajectory.model === "full"
      ? "Energy per unit mass, now (conserved)"
      : "Energy per unit mass, now (cubic energy of the envelope)";
  const body = $("approximations").querySelector("tbody");
  body.replaceChildren();
  for (const m of precession.methods) {
    const row = document.createElement("tr");
    const cells = [
      m.method.replaceAll("_", " "),
      m.equation,
      m.deg === null ? "–" : m.deg.toFixed(4),
      m.error_deg === null ? "–" : m.error_deg.toFixed(4),
    ];
    for (const text of cells) {
      const cell = document.createElement("td");
      cell.textContent = text;
      row.appendChild(cell);
    }
    if (m.note) row.title = m.note;
    body.appendChild(row);
  }
}

// ---------------------------------------------------------------- drawing

/** Size a canvas to its CSS width (keeping its aspect) at the device's pixel ratio. */
function context(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const aspect = Number(canvas.dataset.aspect || canvas.height / canvas.width);
  canvas.dataset.aspect = String(aspect);
  const width = Math.max(50, canvas.clientWidth);
  const height = Math.round(width * aspect);
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    view.plots = null;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, width, height };
}

/** The sample index and fraction at time t (samples are uniform from tStart). */
function at(t) {
  const s = view.sim.series;
  const position = Math.min(s.t.length - 1, Math.max(0, (t - view.sim.tStart) / view.sim.dt));
  const i = Math.min(s.t.length - 2, Math.floor(position));
  return { i: Math.max(0, i), f: s.t.length > 1 ? position - Math.max(0, i) : 0 };
}

function interpolate(column, t) {
  if (!column || column.length === 0) return NaN;
  if (column.length === 1) return column[0];
  const { i, f } = at(t);
  return column[i] + f * (column[i + 1] - column[i]);
}

/** Perspective projection of world points (z up), camera on a circle around the spring. */
function camera(width, height, length) {
  const yaw = (-35 * Math.PI) / 180;
  const pitch = (24 * Math.PI) / 180;
  const distance = 3.6 * length;
  const target = [0, 0, 0.36 * length];
  const focal = 2.3 * height;
  const [cy, sy, cp, sp] = [Math.cos(yaw), Math.sin(yaw), Math.cos(pitch), Math.sin(pitch)];
  return (p) => {
    const x = p[0] - target[0];
    const y = p[1] - target[1];
    const z = p[2] - target[2];
    const X = x * cy - y * sy;
    const Y = x * sy + y * cy;
    const depth = distance + Y * cp + z * sp;
    const Z = -Y * sp + z * cp;
    const k = focal / depth;
    return [width / 2 + X * k, height * 0.5 - Z * k, k];
  };
}

function drawSpring() {
  const { ctx, width, height } = context($("spring-canvas"));
  ctx.clearRect(0, 0, width, height);
  ctx.fillStyle = "#fbfcfe";
  ctx.fillRect(0, 0, width, height);
  if (!view.sim || !view.sim.series.x) return;
  const s = view.sim.series;
  const length = view.sim.length;
  const project = camera(width, height, length);
  const floor = -0.3 * length;
  // Floor grid.
  ctx.strokeStyle = COLOURS.grid;
  ctx.lineWidth = 1;
  const extent = 0.6 * length;
  for (let k = -4; k <= 4; k++) {
    const u = (k / 4) * extent;
    line(ctx, project([u, -extent, floor]), project([u, extent, floor]));
    line(ctx, project([-extent, u, floor]), project([extent, u, floor]));
  }
  // The footprint so far, faint, on the floor.
  const now = at(view.t);
  ctx.strokeStyle = "rgba(31, 95, 191, 0.25)";
  ctx.beginPath();
  for (let i = 0; i <= now.i; i++) {
    const q = project([s.x[i], s.y[i], floor]);
    if (i === 0) ctx.moveTo(q[0], q[1]);
    else ctx.lineTo(q[0], q[1]);
  }
  ctx.stroke();
  const bob = [interpolate(s.x, view.t), interpolate(s.y, view.t), interpolate(s.z, view.t)];
  const pivot = [0, 0, length];
  // Ceiling bar and shadow.
  ctx.strokeStyle = COLOURS.ink;
  ctx.lineWidth = 4;
  line(ctx, project([-0.12 * length, 0, length]), project([0.12 * length, 0, length]));
  const shadow = project([bob[0], bob[1], floor]);
  ctx.fillStyle = "rgba(0, 0, 0, 0.18)";
  ctx.beginPath();
  ctx.ellipse(shadow[0], shadow[1], 0.07 * length * shadow[2], 0.025 * length * shadow[2], 0, 0, 2 * Math.PI);
  ctx.fill();
  // The spring: a helix along the line from the pivot to the bob.
  const axis = [bob[0] - pivot[0], bob[1] - pivot[1], bob[2] - pivot[2]];
  const span = Math.hypot(...axis);
  const u = axis.map((c) => c / span);
  const helper = Math.abs(u[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
  const e1 = normalise(cross(u, helper));
  const e2 = cross(u, e1);
  const coils = 14;
  const radius = 0.035 * length;
  ctx.strokeStyle = "#5b6b82";
  ctx.lineWidth = 1.6;
  ctx.beginPath();
  const steps = coils * 16;
  for (let k = 0; k <= steps; k++) {
    const f = k / steps;
    const along = 0.08 + 0.84 * f;
    const wave = f === 0 || f === 1 ? 0 : radius;
    const angle = 2 * Math.PI * coils * f;
    const p = [0, 1, 2].map(
      (c) => pivot[c] + u[c] * along * span + wave * (Math.cos(angle) * e1[c] + Math.sin(angle) * e2[c]),
    );
    const q = project(p);
    if (k === 0) {
      const top = project(pivot);
      ctx.moveTo(top[0], top[1]);
    }
    ctx.lineTo(q[0], q[1]);
  }
  const end = project(bob);
  ctx.lineTo(end[0], end[1]);
  ctx.stroke();
  // The bob.
  const r = Math.max(4, 0.055 * length * end[2]);
  const gradient = ctx.createRadialGradient(end[0] - r / 3, end[1] - r / 3, r / 5, end[0], end[1], r);
  gradient.addColorStop(0, "#ffd27a");
  gradient.addColorStop(1, "#c27c0e");
  ctx.fillStyle = gradient;
  ctx.beginPath();
  ctx.arc(end[0], end[1], r, 0, 2 * Math.PI);
  ctx.fill();
  $("clock").textContent = `t = ${view.t.toFixed(2)} s of ${view.sim.tEnd.toFixed(1)} s`;
}

function line(ctx, p, q) {
  ctx.beginPath();
  ctx.moveTo(p[0], p[1]);
  ctx.lineTo(q[0], q[1]);
  ctx.stroke();
}

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

function normalise(v) {
  const m = Math.hypot(...v);
  return v.map((c) => c / m);
}

function drawBloom() {
  const { ctx, width, height } = context($("bloom-canvas"));
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, width, height);
  if (!view.sim || !view.sim.series.x) return;
  const s = view.sim.series;
  const half = Math.min(width, height) / 2 - 24;
  const scale = half / (1.08 * view.sim.horizontal);
  const [cx, cy] = [width / 2, height / 2];
  ctx.strokeStyle = COLOURS.grid;
  ctx.lineWidth = 1;
  line(ctx, [cx - half, cy], [cx + half, cy]);
  line(ctx, [cx, cy - half], [cx, cy + half]);
  ctx.fillStyle = COLOURS.muted;
  ctx.font = "12px system-ui, sans-serif";
  ctx.fillText("x", cx + half + 6, cy + 4);
  ctx.fillText("y", cx - 3, cy - half - 8);
  ctx.fillText(`${fmt(view.sim.horizontal, 3)} m`, cx + half - 40, cy + 16);
  const now = at(view.t);
  ctx.strokeStyle = COLOURS.a;
  ctx.lineWidth = 1.2;
  ctx.beginPath();
  for (let i = 0; i <= now.i; i++) {
    const X = cx + s.x[i] * scale;
    const Y = cy - s.y[i] * scale;
    if (i === 0) ctx.moveTo(X, Y);
    else ctx.lineTo(X, Y);
  }
  const X = cx + interpolate(s.x, view.t) * scale;
  const Y = cy - interpolate(s.y, view.t) * scale;
  ctx.lineTo(X, Y);
  ctx.stroke();
  ctx.fillStyle = "#c27c0e";
  ctx.beginPath();
  ctx.arc(X, Y, 5, 0, 2 * Math.PI);
  ctx.fill();
}

/** A time plot drawn once per trajectory (and size), then reused with a moving cursor. */
function timePlot(canvasId, columns, yLabel) {
  const canvas = $(canvasId);
  const { ctx, width, height } = context(canvas);
  view.plots = view.plots || {};
  const margin = { left: 54, right: 24, top: 18, bottom: 30 };
  const plotW = width - margin.left - margin.right;
  const plotH = height - margin.top - margin.bottom;
  const s = view.sim.series;
  const tStart = view.sim.tStart;
  const tSpan = view.sim.tEnd - tStart || 1;
  if (!view.plots[canvasId]) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const { data } of columns) for (const v of data) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(hi > lo)) { hi = lo + 1; }
    const pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    const xOf = (t) => margin.left + ((t - tStart) / tSpan) * plotW;
    const yOf = (v) => margin.top + (1 - (v - lo) / (hi - lo)) * plotH;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, width, height);
    ctx.strokeStyle = COLOURS.grid;
    ctx.fillStyle = COLOURS.muted;
    ctx.font = "11px system-ui, sans-serif";
    ctx.lineWidth = 1;
    for (let k = 0; k <= 4; k++) {
      const v = lo + ((hi - lo) * k) / 4;
      const y = yOf(v);
      line(ctx, [margin.left, y], [width - margin.right, y]);
      ctx.fillText(fmt(v, 3), 4, y + 4);
    }
    ctx.textAlign = "center";
    for (let k = 0; k <= 6; k++) {
      const t = tStart + (tSpan * k) / 6;
      const x = xOf(t);
      line(ctx, [x, margin.top], [x, height - margin.bottom]);
      ctx.fillText(fmt(t, 3), x, height - margin.bottom + 14);
    }
    ctx.textAlign = "right";
    ctx.fillText("t (s)", width - margin.right, height - 2);
    ctx.textAlign = "left";
    ctx.fillText(yLabel, margin.left + 4, margin.top - 5);
    for (const { data, colour } of columns) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 1.6;
      ctx.beginPath();
      data.forEach((v, i) => (i === 0 ? ctx.moveTo(xOf(s.t[i]), yOf(v)) : ctx.lineTo(xOf(s.t[i]), yOf(v))));
      ctx.stroke();
    }
    const copy = document.createElement("canvas");
    copy.width = canvas.width;
    copy.height = canvas.height;
    copy.getContext("2d").drawImage(canvas, 0, 0);
    view.plots[canvasId] = copy;
  } else {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(view.plots[canvasId], 0, 0);
    const ratio = window.devicePixelRatio || 1;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  }
  const x = margin.left + ((view.t - tStart) / tSpan) * plotW;
  ctx.strokeStyle = COLOURS.ink;
  ctx.lineWidth = 1;
  line(ctx, [x, margin.top], [x, height - margin.bottom]);
}

function drawPlots() {
  if (!view.sim) return;
  const s = view.sim.series;
  timePlot("amplitudes-canvas", [
    { data: s.abs_a, colour: COLOURS.a },
    { data: s.abs_b, colour: COLOURS.b },
    { data: s.abs_c, colour: COLOURS.c },
  ], "amplitude (s⁻¹)");
  timePlot("phi-canvas", [{ data: s.phi.map((v) => (v * 180) / Math.PI), colour: COLOURS.ink }], "φ (°)");
  const energy = interpolate(s.energy, view.t);
  $("energy-value").textContent = Number.isFinite(energy) ? `${fmt(energy)} J/kg` : "–";
}

function frame(now) {
  if (view.sim) {
    if (view.playing && view.lastFrame !== null) {
      const speed = Number($("speed").value) || 1;
      view.t += (Math.min(100, now - view.lastFrame) / 1000) * speed;
      if (view.t > view.sim.tEnd) view.t = view.sim.tStart; // loop, starting a fresh bloom
    }
    drawSpring();
    drawBloom();
    drawPlots();
  }
  view.lastFrame = now;
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------- controls

function setPlaying(playing) {
  view.playing = playing;
  const button = $("run");
  button.textContent = playing ? "Pause" : "Start";
  button.setAttribute("aria-pressed", String(playing));
}

/** When the user switches how to start, fill the new fields from the current motion. */
function switchMode() {
  const current = mode();
  for (const fieldset of document.querySelectorAll("fieldset[data-modes]")) {
    fieldset.hidden = !fieldset.dataset.modes.split(" ").includes(current);
  }
  const sim = view.sim;
  if (sim) {
    const round = (v) => String(Number(v.toPrecision(6)));
    if (current === "invariants") {
      const inv = sim.trajectory.invariants;
      $("n").value = round(inv.n);
      $("j").value = round(inv.j);
      $("h").value = round(inv.h);
    } else if (current === "envelope") {
      $("n").value = round(sim.trajectory.invariants.n);
      $("p").value = round(sim.envelope.pulsation.p);
      $("precession_deg").value = round(sim.precession.exact.deg);
    } else if (sim.series.x) {
      for (const id of ["x", "y", "z", "vx", "vy", "vz"]) $(id).value = round(sim.series[id][0]);
    }
  }
  requestCompute();
}

function init() {
  $("controls").addEventListener("submit", (event) => {
    event.preventDefault();
    requestCompute();
  });
  for (const id of FIELDS) $(id).addEventListener("change", requestCompute);
  for (const radio of document.querySelectorAll('input[name="mode"]')) radio.addEventListener("change", switchMode);
  $("run").addEventListener("click", () => setPlaying(!view.playing));
  $("reset").addEventListener("click", () => {
    view.t = view.sim ? view.sim.tStart : 0;
  });
  document.addEventListener("keydown", (event) => {
    const typing = event.target.closest && event.target.closest("input, select, textarea, button");
    if (typing || event.ctrlKey || event.metaKey || event.altKey) return;
    if (event.key === " " || event.key === "k") {
      event.preventDefault();
      setPlaying(!view.playing);
    } else if (event.key === "r") {
      view.t = view.sim ? view.sim.tStart : 0;
    }
  });
  window.addEventListener("resize", () => {
    view.plots = null;
  });
  compute();
  requestAnimationFrame(frame);
}

init();
