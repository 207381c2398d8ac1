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
// The play/pause button is there with or without `controls` (which adds
// restart and speed beside it).
//
// Events: `spring-ready` with `{ precession, trajectory }` (the /precession
// answer and the trajectory's first window) and `spring-error` with the
// API's error body `{ error: { code, message, field } }` (`field` null when
// no attribute is to blame, as in the API's own errors), both bubbling and
// composed; `spring-frame` with `{ time }` after each drawn frame, on the
// element only (not bubbling): a page that draws along with the playhead
// listens to it instead of running an animation loop of its own.
// CSS custom properties: --swinging-spring-background, -ink, -muted, -grid,
// -spring, -trace, -bob (read when the element connects, computes, resizes,
// or its class or style attribute changes); the element's width sets its
// size, and below 480 px its two views stack. Parts: spring, bloom, readout,
// play, controls, keys, message.
//
// Accessibility (WCAG 2.2 AA): the element is a group named by its state
// ("Swinging spring: Δφ 65.8° per pulsation, P 0.63, playing") unless the page
// names it; each canvas is an image whose description follows the motion's
// state (ready, playing or paused, looped, error; never per frame); the
// readout is a live region holding the whole sentence; the keyboard
// shortcuts (Space or K plays and pauses, R restarts, + and − change the
// speed) are in `aria-keyshortcuts` and shown; `prefers-reduced-motion:
// reduce` pauses it, at start and whenever the preference changes (and
// playing resumes when the preference goes, unless the user paused).
//
// It rests when nobody watches: no animation frame while paused, scrolled
// out of view or in a hidden tab; a paused element draws once when something
// changes, an unseen one when it comes into view (or the page is printed).
//
// Every number comes from the service's public API; nothing here solves an
// equation.

import { ApiError, apiClient } from "./api.js";
import { DEFAULT_COLOURS, drawBloom, drawCache, drawSpring, fit, fmt } from "./draw.js";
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

// Contrast (WCAG 1.4.3 text 4.5:1, 1.4.11 components and focus 3:1), with the
// default colours on a white page: ink #1d2330 15.3:1; muted #5e6878 (the
// clock, the keys) 5.6:1; the error #b3261e 6.5:1; the focus ring and the
// buttons' borders in the trace colour #1f5fbf 6.1:1.
const STYLE = `
:host { display: block; max-width: 720px; color: var(--swinging-spring-ink, ${DEFAULT_COLOURS.ink});
  font: 14px/1.4 system-ui, sans-serif; container-type: inline-size; }
:host([hidden]) { display: none; }
:host(:focus-visible) { outline: 2px solid var(--swinging-spring-trace, ${DEFAULT_COLOURS.trace}); outline-offset: 2px; }
.views { display: grid; grid-template-columns: 8fr 7fr; gap: 8px; }
@container (max-width: 480px) {
  .views { grid-template-columns: minmax(0, 1fr); }
}
canvas { width: 100%; height: auto; display: block; border-radius: 6px;
  background: var(--swinging-spring-background, ${DEFAULT_COLOURS.background}); }
.readout { margin: 6px 0 0; display: flex; flex-wrap: wrap; gap: 4px 16px; align-items: baseline; }
.readout output b { font-weight: 600; font-variant-numeric: tabular-nums; }
.clock, .keys { color: var(--swinging-spring-muted, ${DEFAULT_COLOURS.muted}); font-variant-numeric: tabular-nums; }
.bar { display: flex; flex-wrap: wrap; gap: 6px 8px; align-items: center; margin-top: 6px; }
.controls { display: contents; }
.controls[hidden] { display: none; }
.keys { font-size: 12px; }
/* Targets of at least 24 × 24 CSS pixels (WCAG 2.5.8): 30 px tall here. */
button, select { font: inherit; min-height: 30px; min-width: 30px; padding: 2px 12px; border-radius: 6px;
  border: 1px solid var(--swinging-spring-trace, ${DEFAULT_COLOURS.trace});
  background: var(--swinging-spring-background, ${DEFAULT_COLOURS.background});
  color: var(--swinging-spring-ink, ${DEFAULT_COLOURS.ink}); cursor: pointer; }
select { padding: 2px 6px; }
button.play { min-width: 72px; font-weight: 600; }
button:focus-visible, select:focus-visible { outline: 2px solid var(--swinging-spring-trace, ${DEFAULT_COLOURS.trace}); outline-offset: 2px; }
label { display: inline-flex; gap: 4px; align-items: center; min-height: 30px; }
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

/** An error body in the API's shape, for failures that are not API answers
 * (no attribute is to blame: `field` is null, as in the API's own errors). */
function errorBody(error, field = null) {
  if (error instanceof ApiError && error.body && error.body.error) return error.body;
  const message = error instanceof ApiError ? error.message : `the service could not be reached (${error.message})`;
  return { error: { code: error instanceof ApiError ? "http_error" : "unreachable", message, field } };
}

/** The shortcuts, as `aria-keyshortcuts` has them: keys, not characters
 * ("+" is Shift and "=" on most keyboards; "=" alone is faster too). */
const KEYSHORTCUTS = "Space K R = Shift+= -";
const NAME = "Swinging spring";
const SPRING_LABEL = "The spring and its bob in perspective";
const BLOOM_LABEL = "The bob's horizontal path seen from above";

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
          aria-label="${SPRING_LABEL}"></canvas>
        <canvas class="bloom" part="bloom" width="420" height="420" role="img"
          aria-label="${BLOOM_LABEL}"></canvas>
      </div>
      <p class="readout" part="readout">
        <output class="precession" data-value="">Precession per pulsation: <b>–</b></output>
        <span class="rate"></span>
        <span class="clock" aria-hidden="true"></span>
      </p>
      <div class="bar">
        <div class="controls" part="controls" hidden></div>
        <span class="keys" part="keys">Keys: Space or K play and pause, R restarts, + and − change the speed</span>
      </div>
      <p class="message" part="message" role="alert"></p>`;
    this.canvases = { spring: root.querySelector(".spring"), bloom: root.querySelector(".bloom") };
    this.readout = root.querySelector(".precession");
    this.rateOut = root.querySelector(".rate");
    this.clock = root.querySelector(".clock");
    this.messageOut = root.querySelector(".message");
    this.controlsBox = root.querySelector(".controls");
    this.controls = new PlaybackControls(root.querySelector(".bar"), this.controlsBox, {
      toggle: () => this.setPlaying(!this.playing),
      reset: () => this.restart(),
      speed: (value) => this.setAttribute("speed", String(value)),
    });
    this.reducedMotion = globalThis.matchMedia ? globalThis.matchMedia("(prefers-reduced-motion: reduce)") : null;
    this.playing = !(this.reducedMotion && this.reducedMotion.matches);
    // Who paused: "preference" (reduced motion, which may later let it play
    // again) or null (the user, or nobody).
    this.pausedBy = this.playing ? null : "preference";
    this.time = 0;
    this.trajectory = null;
    this.precession = null;
    this.scale = { length: 1, reach: 1 };
    this.token = 0;
    this.scheduled = null;
    this.lastFrame = null;
    this.frameRequest = null; // the animation loop's next frame
    this.drawRequest = null; // one frame to draw a change while not animating
    this.dirty = false; // something changed while nobody could see it
    this.loops = 0; // times the run started again since it was computed
    this.generation = 0; // bumped for each new run: the cached layers' key
    this.cache = drawCache();
    this.colourSet = null;
    this.coloursKey = "";
    this.lastName = null; // the name this element last gave itself
    this.widths = { spring: 0, bloom: 0 };
    // Until the IntersectionObserver has said, the element is taken as off
    // screen (it says within the first frame); without one, as on screen.
    this.onScreen = typeof IntersectionObserver !== "function";
    this.frame = this.frame.bind(this);
    this.onKey = this.onKey.bind(this);
    this.onVisibility = () => this.wake();
    this.onPrint = () => this.dirty && this.draw();
    this.onMotionPreference = this.onMotionPreference.bind(this);
    this.intersection =
      typeof IntersectionObserver === "function"
        ? new IntersectionObserver((entries) => {
            this.onScreen = entries[entries.length - 1].isIntersecting;
            this.wake();
          })
        : null;
    this.resize =
      typeof ResizeObserver === "function"
        ? new ResizeObserver((entries) => {
            let changed = false;
            for (const entry of entries) {
              const box = entry.contentBoxSize && entry.contentBoxSize[0];
              const width = box ? box.inlineSize : entry.contentRect.width;
              const which = entry.target === this.canvases.spring ? "spring" : "bloom";
              if (Math.abs(width - this.widths[which]) > 0.25) {
                this.widths[which] = width;
                changed = true;
              }
            }
            if (changed) this.change();
          })
        : null;
    // A new class or style may bring new --swinging-spring-* colours.
    this.restyle = typeof MutationObserver === "function" ? new MutationObserver(() => this.change({ colours: true })) : null;
  }

  connectedCallback() {
    if (!this.hasAttribute("tabindex")) this.tabIndex = 0;
    if (!this.hasAttribute("role")) this.setAttribute("role", "group");
    // The page's own name wins; otherwise the element names itself by its state.
    this.namedByPage ??= this.hasAttribute("aria-label");
    if (!this.hasAttribute("aria-keyshortcuts")) this.setAttribute("aria-keyshortcuts", KEYSHORTCUTS);
    this.addEventListener("keydown", this.onKey);
    document.addEventListener("visibilitychange", this.onVisibility);
    globalThis.addEventListener("beforeprint", this.onPrint);
    if (this.reducedMotion && this.reducedMotion.addEventListener) this.reducedMotion.addEventListener("change", this.onMotionPreference);
    if (this.intersection) this.intersection.observe(this);
    if (this.resize) for (const canvas of Object.values(this.canvases)) this.resize.observe(canvas);
    if (this.restyle) this.restyle.observe(this, { attributes: true, attributeFilter: ["class", "style"] });
    this.controlsBox.hidden = !this.hasAttribute("controls");
    this.controls.show(this.playing, this.speed);
    this.colourSet = null;
    this.describe();
    this.schedule();
  }

  disconnectedCallback() {
    this.removeEventListener("keydown", this.onKey);
    document.removeEventListener("visibilitychange", this.onVisibility);
    globalThis.removeEventListener("beforeprint", this.onPrint);
    if (this.reducedMotion && this.reducedMotion.removeEventListener) this.reducedMotion.removeEventListener("change", this.onMotionPreference);
    if (this.intersection) this.intersection.disconnect();
    if (this.resize) this.resize.disconnect();
    if (this.restyle) this.restyle.disconnect();
    cancelAnimationFrame(this.frameRequest);
    cancelAnimationFrame(this.drawRequest);
    this.frameRequest = null;
    this.drawRequest = null;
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
    this.pausedBy = null;
    this.controls.show(this.playing, this.speed);
    this.describe();
    this.wake();
  }

  /** Reduced motion asked for: pause; asked no more: play again if it was what paused. */
  onMotionPreference() {
    if (this.reducedMotion.matches) {
      if (this.playing) {
        this.setPlaying(false);
        this.pausedBy = "preference";
      }
    } else if (!this.playing && this.pausedBy === "preference") {
      this.setPlaying(true);
    }
  }

  restart() {
    if (this.trajectory) this.time = this.trajectory.tStart;
    this.loops = 0;
    this.describe();
    this.change();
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
    this.describe(body.error.message);
    this.wake();
    this.dispatchEvent(new CustomEvent("spring-error", { detail: body, bubbles: true, composed: true }));
  }

  async compute() {
    const token = ++this.token;
    if (this.trajectory) this.trajectory.abort();
    if (![...INVARIANT_FIELDS, ...BOB_FIELDS].some((name) => this.hasAttribute(name))) {
      this.dataset.state = "idle"; // no state yet: nothing to ask for
      this.describe();
      this.wake();
      return;
    }
    this.dataset.state = "computing";
    this.messageOut.textContent = "";
    this.wake();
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
      this.generation += 1;
      this.loops = 0;
      this.colourSet = null; // read again: the page may have restyled the element since
      // The bloom's scale for the whole run: the envelope's largest horizontal
      // excursion, with room for the full model's small departures from it.
      this.scale = { length: Number(params.length), reach: 1.1 * precession.physical.max_horizontal };
      this.time = trajectory.tStart;
      if (!this.playing) this.time = trajectory.loadedEnd; // paused: the whole first window's bloom
      this.showNumbers(precession);
      this.dataset.state = "ready";
      this.describe();
      this.dispatchEvent(
        new CustomEvent("spring-ready", { detail: { precession, trajectory: trajectory.first }, bubbles: true, composed: true }),
      );
      // Drawn in the next frame, not in this task, which has parsed the
      // answers and run the listeners of spring-ready (one long task would
      // hold up the page's input): the loop's first frame if it plays and is
      // seen, else one frame; unseen (below the fold of a phone), when it
      // comes into view or the page is printed.
      this.dirty = true;
      this.wake();
    } catch (error) {
      if (trajectory) trajectory.abort();
      if (token !== this.token || error.name === "AbortError") return;
      this.fail(errorBody(error));
    }
  }

  showNumbers(precession) {
    const deg = precession.exact.deg;
    this.readout.firstChild.data = "Precession per pulsation: ";
    this.readout.lastChild.textContent = `${deg.toFixed(6)}°`;
    this.readout.dataset.value = String(deg);
    const physical = precession.physical;
    this.rateOut.textContent =
      physical.quarter_turn_time === null
        ? "the swing plane does not turn"
        : `the swing plane turns 90° in ${fmt(physical.quarter_turn_time, 4)} s`;
  }

  /**
   * The element's name and its canvases' descriptions, from the motion's
   * state: called when that state changes (computed, played, paused, looped,
   * failed), never per frame, so that a screen reader is not flooded.
   */
  describe(error = null) {
    const state = this.dataset.state;
    let name;
    let spring;
    let bloom;
    if (error !== null || state === "error") {
      const message = error ?? this.messageOut.textContent;
      name = `${NAME}: error, ${message}`;
      spring = `${SPRING_LABEL}: not drawn, ${message}`;
      bloom = `${BLOOM_LABEL}: not drawn, ${message}`;
    } else if (state === "ready" && this.precession && this.trajectory) {
      const deg = this.precession.exact.deg;
      const physical = this.precession.physical;
      const p = this.trajectory.first && this.trajectory.first.envelope ? this.trajectory.first.envelope.p : null;
      const run = this.loops > 0 ? `, run ${this.loops + 1} from the start` : "";
      const how = this.playing ? `playing${run}` : `paused at t = ${this.time.toFixed(1)} s of ${this.trajectory.tEnd.toFixed(1)} s`;
      name = `${NAME}: Δφ ${deg.toFixed(1)}° per pulsation${p === null ? "" : `, P ${p.toFixed(2)}`}, ${this.playing ? "playing" : "paused"}`;
      spring = `${SPRING_LABEL}, ${how}: the bob swings up to ${fmt(physical.max_horizontal, 3)} m out and ${fmt(physical.max_vertical, 3)} m up and down`;
      bloom = `${BLOOM_LABEL}, ${how}: a bloom whose petals turn ${deg.toFixed(1)}° per pulsation, ${fmt(2 * physical.max_horizontal, 3)} m across`;
    } else {
      const what = state === "idle" ? "waiting for a state" : "computing";
      name = `${NAME}: ${what}`;
      spring = `${SPRING_LABEL}: ${what}`;
      bloom = `${BLOOM_LABEL}: ${what}`;
    }
    // A name the page set since (not the one written here last) is the page's.
    if (this.hasAttribute("aria-label") && this.getAttribute("aria-label") !== this.lastName) this.namedByPage = true;
    if (!this.namedByPage && this.isConnected) {
      this.setAttribute("aria-label", name);
      this.lastName = name;
    }
    this.canvases.spring.setAttribute("aria-label", spring);
    this.canvases.bloom.setAttribute("aria-label", bloom);
  }

  colours() {
    if (this.colourSet === null) {
      const style = getComputedStyle(this);
      const colours = { ...DEFAULT_COLOURS };
      for (const name of ["background", "ink", "muted", "grid", "spring", "trace", "bob"]) {
        const value = style.getPropertyValue(`--swinging-spring-${name}`).trim();
        if (value) colours[name] = value;
      }
      this.colourSet = colours;
      this.coloursKey = JSON.stringify(colours);
    }
    return this.colourSet;
  }

  /** Whether anyone can see the element now. */
  get seen() {
    return this.isConnected && this.onScreen && document.visibilityState !== "hidden";
  }

  /** Whether the animation loop should run: playing a ready run that someone sees. */
  get animating() {
    return this.playing && this.trajectory !== null && this.dataset.state === "ready" && this.seen;
  }

  /**
   * Start or stop the animation loop as the state asks, and draw what changed
   * while nobody saw it. Called on every change of playing, visibility or
   * state: there is no frame callback that only finds out that it has
   * nothing to do.
   */
  wake() {
    if (this.animating) {
      if (this.frameRequest === null) {
        this.lastFrame = null; // no jump for the time it did not play
        this.frameRequest = requestAnimationFrame(this.frame);
      }
    } else {
      if (this.frameRequest !== null) cancelAnimationFrame(this.frameRequest);
      this.frameRequest = null;
      if (this.dirty) this.change();
    }
  }

  /** Something drawn changed (size, colours, the playhead while paused): one frame. */
  change({ colours = false } = {}) {
    if (colours) this.colourSet = null;
    if (this.frameRequest !== null || this.drawRequest !== null) return; // a frame is coming
    if (!this.seen || !this.trajectory) {
      this.dirty = this.trajectory !== null;
      return;
    }
    this.drawRequest = requestAnimationFrame(() => {
      this.drawRequest = null;
      this.draw();
    });
  }

  frame(now) {
    this.frameRequest = null;
    if (!this.animating) return;
    const run = this.trajectory;
    if (this.lastFrame !== null) {
      const speed = Number.isFinite(this.speed) ? this.speed : 1;
      const next = this.time + (Math.min(100, now - this.lastFrame) / 1000) * speed;
      if (next > run.tEnd) {
        // Loop, starting a fresh bloom; a run too long to keep whole is
        // fetched again from its start (its windows are cached GETs).
        if (run.columns.t[0] > run.tStart) this.schedule();
        this.time = run.tStart;
        this.loops += 1;
        this.describe();
      } else {
        this.time = Math.min(next, run.loadedEnd); // wait at the edge of what is loaded
      }
      run.ahead(this.time);
      if (run.error && this.dataset.state !== "error") this.fail(errorBody(run.error));
    }
    this.lastFrame = now;
    this.draw();
    if (this.animating) this.frameRequest = requestAnimationFrame(this.frame);
  }

  draw() {
    const run = this.trajectory;
    if (!run || !run.columns || !run.columns.x) return;
    this.dirty = false;
    const s = run.columns;
    const colours = this.colours();
    // The layers (grid, footprint, bloom) last while the run, its first kept
    // sample and the colours do.
    const key = `${this.generation}|${s.t[0]}|${this.coloursKey}`;
    const { length, reach } = this.scale;
    const { i } = run.locate(this.time);
    const now = [run.at("x", this.time), run.at("y", this.time), run.at("z", this.time)];
    const spring = fit(this.canvases.spring, { width: this.widths.spring });
    drawSpring(spring.ctx, spring.width, spring.height, {
      length, bob: now, x: s.x, y: s.y, upto: i, colours, cache: this.cache, key, ratio: spring.ratio,
    });
    const bloom = fit(this.canvases.bloom, { width: this.widths.bloom });
    drawBloom(bloom.ctx, bloom.width, bloom.height, {
      x: s.x, y: s.y, upto: i, now, reach, colours, cache: this.cache, key, ratio: bloom.ratio,
    });
    this.clock.textContent = `t = ${this.time.toFixed(2)} s of ${run.tEnd.toFixed(1)} s`;
    // For whoever draws along (the page's time plots): on the element only.
    this.dispatchEvent(new CustomEvent("spring-frame", { detail: { time: this.time } }));
  }
}

if (!customElements.get("swinging-spring")) customElements.define("swinging-spring", SwingingSpring);
