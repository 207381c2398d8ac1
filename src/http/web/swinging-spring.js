// <swinging-spring>: a live resonant swinging spring for any web page.
//
//   <script type="module" src="https://HOST/embed/swinging-spring.js"></script>
//   <swinging-spring n="0.1" j="0.03" h="0.0016" model="three_wave"></swinging-spring>
//
// The state is either the invariants `n`, `j`, `h` (with the spring `g`,
// `length`, by default 9.81 and 1, which places the bob) or the bob's `x, y,
// z, vx, vy, vz` with `g` and `length`; `omega_z` detunes the cubic and full
// models. `model` and `method` are the trajectory's; `periods` (default 3)
// is how many pulsations play before the run starts again; `speed` (default
// 1) is simulated seconds per second; `controls` shows play/pause, speed and
// reset; `api-base` is the service (default: where this script came from, the URL
// before its `embed/` folder, path prefix included).
// Every attribute is live: changing one recomputes. Without any state
// attribute the element waits (data-state="idle").
//
// Events (bubbling, composed): `spring-ready` with `{ precession, trajectory }`
// (the /precession answer and the trajectory's first window), `spring-error`
// with the API's error body `{ error: { code, message, field } }`.
// CSS custom properties: --swinging-spring-background, -ink, -muted, -grid,
// -spring, -trace, -bob; the element's width sets its size. Keyboard: Space or
// K plays and pauses, R restarts, + and − change the speed. With
// `prefers-reduced-motion: reduce` it starts paused.
//
// Every number comes from the service's public API; nothing here solves an
// equation.

import { ApiError, apiClient } from "./api.js";
import { DEFAULT_COLOURS, drawBloom, drawSpring, fit, fmt } from "./draw.js";
import { PlaybackControls, SPEEDS } from "./controls.js";
import {
  BOB_FIELDS,
  DEFAULT_PERIODS,
  HOMOCLINIC_SWINGS,
  INVARIANT_FIELDS,
  MOTION_FIELDS,
  SPRING_FIELDS,
  Trajectory,
  stateParams,
  swingPeriod,
} from "./state.js";

const STYLE = `
:host { display: block; max-width: 720px; color: var(--swinging-spring-ink, ${DEFAULT_COLOURS.ink});
  font: 14px/1.4 system-ui, sans-serif; }
:host([hidden]) { display: none; }
:host(:focus-visible) { outline: 2px solid var(--swinging-spring-trace, ${DEFAULT_COLOURS.trace}); outline-offset: 2px; }
.views { display: grid; grid-template-columns: 8fr 7fr; gap: 8px; }
canvas { width: 100%; height: auto; display: block; border-radius: 6px;
  background: var(--swinging-spring-background, ${DEFAULT_COLOURS.background}); }
.readout { margin: 6px 0 0; display: flex; flex-wrap: wrap; gap: 4px 16px; align-items: baseline; }
.readout output { font-weight: 600; font-variant-numeric: tabular-nums; }
.clock { color: var(--swinging-spring-muted, ${DEFAULT_COLOURS.muted}); font-variant-numeric: tabular-nums; }
.controls { display: flex; gap: 8px; align-items: center; margin-top: 6px; }
.controls[hidden] { display: none; }
.message { margin: 6px 0 0; color: #b3261e; }
.message:empty { display: none; }
`;

const OBSERVED = [...INVARIANT_FIELDS, ...BOB_FIELDS, ...SPRING_FIELDS, ...MOTION_FIELDS, "speed", "controls", "api-base"];
/** Attributes that change the motion (the rest change only how it plays). */
const MOTION = new Set([...INVARIANT_FIELDS, ...BOB_FIELDS, ...SPRING_FIELDS, ...MOTION_FIELDS, "api-base"]);

/**
 * The service this module was loaded from, the default API base: its URL up
 * to the `embed/` folder, so that a service mounted under a path prefix
 * (`school.example/spring/embed/v/…/swinging-spring.js`) is called under
 * it (`school.example/spring/precession`).
 */
export function serviceRoot(moduleUrl) {
  const url = new URL(moduleUrl);
  const at = url.pathname.lastIndexOf("/embed/");
  return new URL(at < 0 ? "/" : url.pathname.slice(0, at + 1), url).href;
}

const SCRIPT_SERVICE = serviceRoot(import.meta.url);

let sheet = null;
function styleSheet() {
  if (sheet === null) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(STYLE);
  }
  return sheet;
}

/** An error body in the API's shape, for failures that are not API answers. */
function errorBody(error, field = "") {
  if (error instanceof ApiError && error.body && error.body.error) return error.body;
  const message = error instanceof ApiError ? error.message : `the service could not be reached (${error.message})`;
  return { error: { code: error instanceof ApiError ? "http_error" : "unreachable", message, field } };
}

export class SwingingSpring extends HTMLElement {
  static get observedAttributes() {
    return OBSERVED;
  }

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    root.adoptedStyleSheets = [styleSheet()];
    root.innerHTML = `
      <div class="views">
        <canvas class="spring" part="spring" width="480" height="420" role="img"
          aria-label="The spring and its bob in perspective"></canvas>
        <canvas class="bloom" part="bloom" width="420" height="420" role="img"
          aria-label="The bob's horizontal path seen from above"></canvas>
      </div>
      <p class="readout" part="readout">
        <span>Δφ per pulsation <output class="precession" data-value="">–</output></span>
        <span class="rate"></span>
        <span class="clock" aria-hidden="true"></span>
      </p>
      <div class="controls" part="controls" hidden></div>
      <p class="message" part="message" role="alert"></p>`;
    this.canvases = { spring: root.querySelector(".spring"), bloom: root.querySelector(".bloom") };
    this.readout = root.querySelector(".precession");
    this.rateOut = root.querySelector(".rate");
    this.clock = root.querySelector(".clock");
    this.messageOut = root.querySelector(".message");
    this.controlsBox = root.querySelector(".controls");
    this.controls = new PlaybackControls(this.controlsBox, {
      toggle: () => this.setPlaying(!this.playing),
      reset: () => this.restart(),
      speed: (value) => this.setAttribute("speed", String(value)),
    });
    this.reducedMotion = globalThis.matchMedia ? globalThis.matchMedia("(prefers-reduced-motion: reduce)") : null;
    this.playing = !(this.reducedMotion && this.reducedMotion.matches);
    this.time = 0;
    this.trajectory = null;
    this.precession = null;
    this.scale = { length: 1, reach: 1 };
    this.token = 0;
    this.scheduled = null;
    this.lastFrame = null;
    this.frameRequest = null;
    this.frame = this.frame.bind(this);
    this.onKey = this.onKey.bind(this);
  }

  connectedCallback() {
    if (!this.hasAttribute("tabindex")) this.tabIndex = 0;
    if (!this.hasAttribute("role")) this.setAttribute("role", "group");
    if (!this.hasAttribute("aria-label")) this.setAttribute("aria-label", "A swinging spring, animated");
    this.addEventListener("keydown", this.onKey);
    this.controlsBox.hidden = !this.hasAttribute("controls");
    this.controls.show(this.playing, this.speed);
    this.schedule();
    this.frameRequest = requestAnimationFrame(this.frame);
  }

  disconnectedCallback() {
    this.removeEventListener("keydown", this.onKey);
    cancelAnimationFrame(this.frameRequest);
    this.frameRequest = null;
    if (this.trajectory) this.trajectory.abort();
  }

  attributeChangedCallback(name, before, after) {
    if (before === after) return;
    if (name === "controls") this.controlsBox.hidden = after === null;
    if (name === "speed") this.controls.show(this.playing, this.speed);
    if (MOTION.has(name) && this.isConnected) this.schedule();
  }

  /** Simulated seconds per second (the `speed` attribute; 1 when absent). */
  get speed() {
    const raw = this.getAttribute("speed");
    const value = raw === null ? 1 : Number(raw);
    return Number.isFinite(value) && value > 0 ? value : NaN;
  }

  /** Simulated time now (s). */
  get currentTime() {
    return this.time;
  }

  /** The API the element calls. */
  get apiBase() {
    const given = this.getAttribute("api-base");
    if (given === null || given.trim() === "") return SCRIPT_SERVICE;
    return new URL(given, document.baseURI).href;
  }

  setPlaying(playing) {
    this.playing = playing;
    this.controls.show(this.playing, this.speed);
  }

  restart() {
    if (this.trajectory) this.time = this.trajectory.tStart;
    this.draw();
  }

  onKey(event) {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    if (event.composedPath()[0] !== this && event.composedPath()[0].closest?.("button, select")) return;
    const key = event.key.toLowerCase();
    if (key === " " || key === "k") this.setPlaying(!this.playing);
    else if (key === "r") this.restart();
    else if (key === "+" || key === "=" || key === "-") {
      const current = Number.isFinite(this.speed) ? this.speed : 1;
      const faster = SPEEDS.find((s) => s > current) ?? SPEEDS[SPEEDS.length - 1];
      const slower = [...SPEEDS].reverse().find((s) => s < current) ?? SPEEDS[0];
      this.setAttribute("speed", String(key === "-" ? slower : faster));
    } else return;
    event.preventDefault();
  }

  /** Compute again now (as a change of attribute does). */
  refresh() {
    this.schedule();
  }

  /** Recompute soon: the attribute changes of one task make one request. */
  schedule() {
    clearTimeout(this.scheduled);
    this.scheduled = setTimeout(() => this.compute(), 0);
  }

  fail(body) {
    this.messageOut.textContent = body.error.field ? `${body.error.field}: ${body.error.message}` : body.error.message;
    this.dataset.state = "error";
    this.dispatchEvent(new CustomEvent("spring-error", { detail: body, bubbles: true, composed: true }));
  }

  async compute() {
    const token = ++this.token;
    if (this.trajectory) this.trajectory.abort();
    if (![...INVARIANT_FIELDS, ...BOB_FIELDS].some((name) => this.hasAttribute(name))) {
      this.dataset.state = "idle"; // no state yet: nothing to ask for
      return;
    }
    this.dataset.state = "computing";
    this.messageOut.textContent = "";
    const speed = this.speed;
    if (!Number.isFinite(speed)) {
      this.fail({ error: { code: "invalid_attribute", field: "speed", message: `speed = "${this.getAttribute("speed")}" must be a number > 0` } });
      return;
    }
    const periodsRaw = this.getAttribute("periods");
    const periods = periodsRaw === null ? DEFAULT_PERIODS : Number(periodsRaw);
    if (!(Number.isFinite(periods) && periods > 0)) {
      this.fail({ error: { code: "invalid_attribute", field: "periods", message: `periods = "${periodsRaw}" must be a number > 0` } });
      return;
    }
    let api;
    try {
      api = apiClient(this.apiBase);
    } catch (error) {
      this.fail({ error: { code: "invalid_attribute", field: "api-base", message: `api-base is not a URL (${error.message})` } });
      return;
    }
    const { params } = stateParams((name) => this.getAttribute(name));
    const motion = {};
    for (const name of ["model", "method"]) {
      const value = this.getAttribute(name);
      if (value !== null) motion[name] = value.trim();
    }
    // The first window needs only the spring: it is fetched with the envelope,
    // whose pulsation period then plans the rest of the run.
    const swing = swingPeriod(params);
    const trajectory =
      swing === null
        ? null
        : new Trajectory(swing, (window, signal) => api.get("trajectory", { ...params, ...motion, ...window }, signal));
    if (trajectory) trajectory.loadNext().catch(() => {}); // its error is thrown below, after the envelope's
    try {
      const precession = await api.get("precession", params);
      if (token !== this.token) {
        if (trajectory) trajectory.abort();
        return;
      }
      const period = precession.physical.pulsation_period;
      trajectory.planTo(period === null ? HOMOCLINIC_SWINGS * swing : periods * period);
      await trajectory.loadNext();
      if (token !== this.token) {
        trajectory.abort();
        return;
      }
      this.precession = precession;
      this.trajectory = trajectory;
      // The bloom's scale for the whole run: the envelope's largest horizontal
      // excursion, with room for the full model's small departures from it.
      this.scale = { length: Number(params.length), reach: 1.1 * precession.physical.max_horizontal };
      this.time = trajectory.tStart;
      if (!this.playing) this.time = trajectory.loadedEnd; // paused: the whole first window's bloom
      this.showNumbers(precession);
      this.dataset.state = "ready";
      this.dispatchEvent(
        new CustomEvent("spring-ready", { detail: { precession, trajectory: trajectory.first }, bubbles: true, composed: true }),
      );
      this.draw();
    } catch (error) {
      if (trajectory) trajectory.abort();
      if (token !== this.token || error.name === "AbortError") return;
      this.fail(errorBody(error));
    }
  }

  showNumbers(precession) {
    const deg = precession.exact.deg;
    this.readout.textContent = `${deg.toFixed(6)}°`;
    this.readout.dataset.value = String(deg);
    const physical = precession.physical;
    this.rateOut.textContent =
      physical.quarter_turn_time === null
        ? "the swing plane does not turn"
        : `the swing plane turns 90° in ${fmt(physical.quarter_turn_time, 4)} s`;
  }

  colours() {
    const style = getComputedStyle(this);
    const colours = { ...DEFAULT_COLOURS };
    for (const name of ["background", "ink", "muted", "grid", "spring", "trace", "bob"]) {
      const value = style.getPropertyValue(`--swinging-spring-${name}`).trim();
      if (value) colours[name] = value;
    }
    return colours;
  }

  frame(now) {
    const run = this.trajectory;
    if (run && this.playing && this.lastFrame !== null) {
      const speed = Number.isFinite(this.speed) ? this.speed : 1;
      const next = this.time + (Math.min(100, now - this.lastFrame) / 1000) * speed;
      if (next > run.tEnd) {
        // Loop, starting a fresh bloom; a run too long to keep whole is
        // fetched again from its start (its windows are cached GETs).
        if (run.columns.t[0] > run.tStart) this.schedule();
        this.time = run.tStart;
      } else {
        this.time = Math.min(next, run.loadedEnd); // wait at the edge of what is loaded
      }
      run.ahead(this.time);
      if (run.error && this.dataset.state !== "error") this.fail(errorBody(run.error));
    }
    this.lastFrame = now;
    if (run) this.draw();
    this.frameRequest = requestAnimationFrame(this.frame);
  }

  draw() {
    const run = this.trajectory;
    if (!run || !run.columns || !run.columns.x) return;
    const s = run.columns;
    const colours = this.colours();
    const { length, reach } = this.scale;
    const { i } = run.locate(this.time);
    const now = [run.at("x", this.time), run.at("y", this.time), run.at("z", this.time)];
    const spring = fit(this.canvases.spring);
    drawSpring(spring.ctx, spring.width, spring.height, { length, bob: now, x: s.x, y: s.y, upto: i, colours });
    const bloom = fit(this.canvases.bloom);
    drawBloom(bloom.ctx, bloom.width, bloom.height, { x: s.x, y: s.y, upto: i, now, reach, colours });
    this.clock.textContent = `t = ${this.time.toFixed(2)} s of ${run.tEnd.toFixed(1)} s`;
  }
}

if (!customElements.get("swinging-spring")) customElements.define("swinging-spring", SwingingSpring);
