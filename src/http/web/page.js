// The teaching page at `/`: a form around one <swinging-spring>, the time
// plots of its amplitudes and of the swing plane's azimuth, and the numbers
// of its envelope. The spring, the bloom and the fetching are the element's;
// the page only turns its form into the element's attributes and shows what
// the element reports. Inputs reach the API as typed: a value that is not a
// number is an error at its field, never a quiet default.

import { apiClient } from "./api.js";
import { DEFAULT_COLOURS, drawTimePlot, fmt } from "./draw.js";
import { BOB_FIELDS, INVARIANT_FIELDS } from "./state.js";
import "./swinging-spring.js";

const $ = (id) => document.getElementById(id);

/** Inputs that the API may name in an error. */
const FIELDS = ["n", "j", "h", "p", "precession_deg", "x", "y", "z", "vx", "vy", "vz", "g", "length", "periods", "model"];
/** Names in errors that belong to another input. */
const FIELD_ALIASES = { samples: "periods", t_end: "periods", t_start: "periods", omega_z: "g" };

const REGIMES = {
  pulsating: "pulsating, with stepwise precession",
  planar: "planar: J = 0, pulsation without precession",
  elliptic_parabolic: "elliptic-parabolic: |H| = h_max, no pulsation",
  conical: "conical: |J| = N, the bob circles",
  homoclinic: "homoclinic: J = H = 0, infinite period",
  cup: "cup (Vitt & Gorelik): J = 0, H = +h_max",
  cap: "cap (Vitt & Gorelik): J = 0, H = −h_max",
};

const api = apiClient(document.baseURI);
const spring = $("spring");
const view = { started: 0, token: 0, plots: { amplitudes: {}, phi: {} }, shownFor: null };

function raw(id) {
  return $(id).value.trim();
}

function mode() {
  return document.querySelector('input[name="mode"]:checked').value;
}

function status(text) {
  $("status").textContent = text;
}

// ---------------------------------------------------------------- errors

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

/** The API's error body `{ error: { message, field } }` next to the input it names. */
function showError(body) {
  const error = body.error;
  const last = (error.field || "").split(".").pop();
  const id = FIELD_ALIASES[last] || last;
  const out = FIELDS.includes(id) ? $(`err-${id}`) : null;
  if (out && visible(out)) {
    out.textContent = error.message;
    $(id).setAttribute("aria-invalid", "true");
  } else {
    $("form-error").textContent = error.field ? `${error.field}: ${error.message}` : error.message;
  }
  document.body.dataset.state = "error";
  status("Not computed: see the message above.");
}

// ---------------------------------------------------------------- computing

/** Give the element the attributes of one state form, removing the other's. */
function setState(attributes) {
  for (const name of [...INVARIANT_FIELDS, ...BOB_FIELDS]) {
    if (!(name in attributes)) spring.removeAttribute(name);
  }
  for (const [name, value] of Object.entries(attributes)) spring.setAttribute(name, value);
  spring.refresh(); // also when nothing changed: Compute always computes
}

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
  view.started = performance.now();
  const motion = { g: raw("g"), length: raw("length"), model: $("model").value, periods: raw("periods") };
  const current = mode();
  if (current === "invariants") {
    setState({ n: raw("n"), j: raw("j"), h: raw("h"), ...motion });
  } else if (current === "bob") {
    const bob = {};
    for (const id of BOB_FIELDS) bob[id] = raw(id);
    setState({ ...bob, ...motion });
  } else {
    // The envelope wanted: the inverse gives the bob, which the element plays.
    try {
      const inverse = await api.get("inverse", {
        n: raw("n"),
        p: raw("p"),
        precession_deg: raw("precession_deg"),
        g: raw("g"),
        length: raw("length"),
      });
      if (token !== view.token) return;
      const bob = {};
      for (const id of BOB_FIELDS) bob[id] = String(inverse.initial_conditions.pendulum[id]);
      setState({ ...bob, ...motion });
    } catch (error) {
      if (token !== view.token) return;
      showError(error.body && error.body.error ? error.body : { error: { code: error.status ? "http_error" : "unreachable", message: String(error.message), field: null } });
    }
  }
}

function onReady(event) {
  const { precession, trajectory } = event.detail;
  document.body.dataset.trajectories = String(Number(document.body.dataset.trajectories || 0) + 1);
  document.body.dataset.state = "ready";
  view.plots = { amplitudes: {}, phi: {} };
  showNumbers(precession, trajectory);
  const elapsed = Math.round(performance.now() - view.started);
  const model = trajectory.model === "full" ? "full elastic pendulum" : "three-wave envelope";
  const run = spring.trajectory;
  status(`${model}: ${fmt(run.tEnd, 4)} s in ${run.plan.length} window${run.plan.length === 1 ? "" : "s"} of ${run.plan[0].samples} samples; first frame ${elapsed} ms after Compute.`);
  // The plots are drawn now too (each in a task of its own), not only on
  // the spring's frames: a spring out of view draws none.
  drawPlots();
}

function showNumbers(precession, trajectory) {
  const deg = precession.exact.deg;
  const out = $("precession-deg");
  out.textContent = `${deg.toFixed(6)}°`;
  out.dataset.value = String(deg);
  const envelope = trajectory.envelope;
  $("p-value").textContent = fmt(envelope.p);
  $("period-value").textContent = envelope.period === null ? "∞ (homoclinic)" : `${fmt(envelope.period)} s`;
  $("regime-value").textContent = REGIMES[envelope.regime] || envelope.regime;
  const inv = precession.invariants;
  $("invariants-value").textContent = `${fmt(inv.n)}, ${fmt(inv.j)}, ${fmt(inv.h)}`;
  const physical = precession.physical;
  $("rate-value").textContent = `${fmt(physical.precession_rate_deg, 4)} °/s`;
  $("quarter-value").textContent = physical.quarter_turn_time === null ? "never (no precession)" : `${fmt(physical.quarter_turn_time, 4)} s`;
  $("excursion-value").textContent = `${fmt(physical.max_horizontal, 4)} m, ${fmt(physical.max_vertical, 4)} m`;
  $("epsilon-value").textContent = fmt(physical.epsilon, 3);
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

// ---------------------------------------------------------------- the time plots

// The plots follow the element's playhead: they are drawn on its
// `spring-frame` event (after each of its frames), and once more when their
// size changes. There is no animation loop of the page's own, so a paused
// or unseen spring leaves the page at rest.

/** The plots' CSS widths, from a ResizeObserver (no layout read per frame). */
const plotWidths = new Map();

/** The two plots: their canvas, curves and label, from the run's columns. */
const PLOTS = [
  {
    id: "amplitudes-canvas",
    cache: "amplitudes",
    label: "amplitude (s⁻¹)",
    curves: (s) => [
      { data: s.abs_a, colour: DEFAULT_COLOURS.a },
      { data: s.abs_b, colour: DEFAULT_COLOURS.b },
      { data: s.abs_c, colour: DEFAULT_COLOURS.c },
    ],
  },
  {
    id: "phi-canvas",
    cache: "phi",
    label: "φ (°)",
    curves: () => [{ data: view.plots.phiDeg, colour: DEFAULT_COLOURS.ink }],
  },
];

function drawPlot(plot, run) {
  const s = run.columns;
  const canvas = $(plot.id);
  drawTimePlot(canvas, {
    times: s.t,
    tStart: run.tStart,
    tEnd: run.tEnd,
    t: spring.currentTime,
    curves: plot.curves(s),
    label: plot.label,
    cache: view.plots[plot.cache],
    width: plotWidths.get(canvas),
  });
}

function drawPlots() {
  const run = spring.trajectory;
  if (!run || !run.columns || document.body.dataset.state === "computing") return;
  const s = run.columns;
  // Each window loaded once: φ in degrees for the plot, off the frames between.
  if (view.plots.phiKey !== s.t.length) {
    view.plots.phiDeg = s.phi.map((v) => (v * 180) / Math.PI);
    view.plots.phiKey = s.t.length;
  }
  for (const plot of PLOTS) {
    const cache = view.plots[plot.cache];
    if (cache.image && cache.key === s.t.length) {
      drawPlot(plot, run); // its curves cached: only the cursor moves
    } else if (!cache.pending) {
      // The curves of a new run or window: each plot in a task of its own,
      // not in the spring's frame (a long task holds up input).
      cache.pending = setTimeout(() => {
        cache.pending = null;
        if (spring.trajectory === run && view.plots[plot.cache] === cache) drawPlot(plot, run);
      }, 0);
    }
  }
  const energy = run.at("energy", spring.currentTime);
  const text = Number.isFinite(energy) ? `${fmt(energy)} J/kg` : "–";
  if ($("energy-value").textContent !== text) $("energy-value").textContent = text;
}

/** Draw the plots at their new size (and again from scratch: their cached curves are stale). */
function observePlots() {
  if (typeof ResizeObserver !== "function") return;
  const observer = new ResizeObserver((entries) => {
    let changed = false;
    for (const entry of entries) {
      const width = entry.contentBoxSize ? entry.contentBoxSize[0].inlineSize : entry.contentRect.width;
      if (Math.abs((plotWidths.get(entry.target) || 0) - width) > 0.25) {
        plotWidths.set(entry.target, width);
        changed = true;
      }
    }
    if (changed) {
      view.plots = { amplitudes: {}, phi: {} };
      drawPlots();
    }
  });
  observer.observe($("amplitudes-canvas"));
  observer.observe($("phi-canvas"));
}

// ---------------------------------------------------------------- controls

/** When the user switches how to start, fill the new fields from the current motion. */
function switchMode() {
  const current = mode();
  for (const fieldset of document.querySelectorAll("fieldset[data-modes]")) {
    fieldset.hidden = !fieldset.dataset.modes.split(" ").includes(current);
  }
  const run = spring.trajectory;
  const precession = spring.precession;
  if (run && run.first && precession) {
    const round = (v) => String(Number(v.toPrecision(6)));
    const inv = precession.invariants;
    if (current === "invariants") {
      $("n").value = round(inv.n);
      $("j").value = round(inv.j);
      $("h").value = round(inv.h);
    } else if (current === "envelope") {
      $("n").value = round(inv.n);
      $("p").value = round(run.first.envelope.p);
      $("precession_deg").value = round(precession.exact.deg);
    } else if (run.columns.x) {
      for (const id of BOB_FIELDS) $(id).value = round(run.columns[id][0]);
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
  spring.addEventListener("spring-ready", onReady);
  spring.addEventListener("spring-error", (event) => showError(event.detail));
  spring.addEventListener("spring-frame", drawPlots);
  observePlots();
  compute();
}

init();
