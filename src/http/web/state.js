// What a spring is and what has been fetched of its motion: the state's
// query parameters (exactly as the API's GET forms take them), and the
// trajectory, fetched in windows ahead of the playhead.

/** The invariants form of a state. */
export const INVARIANT_FIELDS = ["n", "j", "h"];
/** The bob's form of a state (with `g` and `length`). */
export const BOB_FIELDS = ["x", "y", "z", "vx", "vy", "vz"];
/** The spring (with either form; `omega_z` detunes the cubic and full models). */
export const SPRING_FIELDS = ["g", "length", "omega_z"];
/** How the motion is computed. */
export const MOTION_FIELDS = ["model", "method", "periods"];

/** Samples per pendular period `2π√(ℓ/g)`: smooth curves and animation. */
export const SAMPLES_PER_SWING = 40;
/** Pendular periods per fetched window of the trajectory. */
export const SWINGS_PER_WINDOW = 25;
/** Pulsations shown when `periods` is not given. */
export const DEFAULT_PERIODS = 3;
/** Pendular periods shown at the homoclinic point, which has no pulsation period. */
export const HOMOCLINIC_SWINGS = 20;
/** The most samples kept for the drawing (older windows are dropped beyond it). */
export const MAX_KEPT_SAMPLES = 200_000;

/**
 * The query parameters of a state from raw input strings (attributes or form
 * fields), by name. Values are sent as typed: a value that is not a number
 * reaches the API, which names the field and says what is wrong. Nothing is
 * filled in except the documented spring of an invariants state (`g = 9.81`,
 * `length = 1`), which places the bob.
 *
 * @param {(name: string) => (string|null)} read the raw text of an input, or null when absent
 * @returns {{ form: "invariants"|"pendulum", params: Record<string, string> }}
 */
export function stateParams(read) {
  const given = (names) => names.filter((name) => present(read(name)));
  const bob = given(BOB_FIELDS);
  const params = {};
  const form = bob.length > 0 ? "pendulum" : "invariants";
  const names = form === "pendulum" ? BOB_FIELDS : INVARIANT_FIELDS;
  for (const name of names) params[name] = text(read(name));
  // Both forms given: send both, and the API says that a state takes one.
  if (form === "pendulum") for (const name of given(INVARIANT_FIELDS)) params[name] = text(read(name));
  for (const name of SPRING_FIELDS) {
    if (present(read(name))) params[name] = text(read(name));
  }
  if (form === "invariants") {
    params.g ??= "9.81";
    params.length ??= "1";
  }
  return { form, params };
}

function present(raw) {
  return raw !== null && raw !== undefined && String(raw).trim() !== "";
}

/** The trimmed text of an input; an absent one is sent empty, and the API says it is required. */
function text(raw) {
  return raw === null || raw === undefined ? "" : String(raw).trim();
}

/** The pendular period `2π√(ℓ/g)` of numeric `g` and `length`, or null. */
export function swingPeriod(params) {
  const g = Number(params.g);
  const length = Number(params.length);
  return g > 0 && length > 0 && Number.isFinite(g / length) ? 2 * Math.PI * Math.sqrt(length / g) : null;
}

/**
 * The first window of a run, `[0, SWINGS_PER_WINDOW` pendular periods`]` at
 * SAMPLES_PER_SWING samples a period: known from the spring alone, so that it
 * can be fetched together with the envelope.
 */
export function firstWindow(swing) {
  return { t_start: 0, t_end: SWINGS_PER_WINDOW * swing, samples: SWINGS_PER_WINDOW * SAMPLES_PER_SWING + 1 };
}

/**
 * The time windows `[t_start, t_end]` covering `[0, span]`: the first window,
 * then windows of its length, the last one ending at the first sample at or
 * after `span`; all on the first window's grid, so that their samples join
 * into one uniform series. At least the first window.
 */
export function windows(span, swing) {
  const first = firstWindow(swing);
  const length = first.t_end;
  const dt = length / (first.samples - 1);
  const count = Math.max(1, Math.ceil(span / length - 1e-9));
  return Array.from({ length: count }, (_, k) => {
    const t_start = k * length;
    if (k === 0 || k < count - 1) return { t_start, t_end: t_start + length, samples: first.samples };
    const steps = Math.max(1, Math.ceil((span - t_start) / dt - 1e-9));
    return { t_start, t_end: t_start + steps * dt, samples: steps + 1 };
  });
}

/**
 * A trajectory fetched window by window: the columns of the windows loaded
 * so far, joined (each window after the first drops its first sample, which
 * is the previous window's last), and the next window fetched once the
 * playhead enters the last loaded one.
 */
export class Trajectory {
  /**
   * The run is the first window until `planTo` plans the rest.
   *
   * @param {number} swing the pendular period `2π√(ℓ/g)`
   * @param {(window: object, signal: AbortSignal) => Promise<object>} fetchWindow a trajectory answer
   */
  constructor(swing, fetchWindow) {
    this.swing = swing;
    this.plan = [firstWindow(swing)];
    this.fetchWindow = fetchWindow;
    this.columns = null;
    this.loaded = 0; // windows joined so far
    this.pending = null; // the window being fetched
    this.controller = new AbortController();
    this.first = null; // the first answer (model, invariants, envelope summary)
    this.error = null;
  }

  /** Plan the windows of a run of length `span` (the first one kept). */
  planTo(span) {
    this.plan = windows(span, this.swing);
  }

  /** Start of the whole run. */
  get tStart() {
    return this.plan[0].t_start;
  }

  /** End of the whole run. */
  get tEnd() {
    return this.plan[this.plan.length - 1].t_end;
  }

  /** End of what has been loaded (the playhead waits there for the next window). */
  get loadedEnd() {
    return this.loaded === 0 ? this.tStart : this.plan[this.loaded - 1].t_end;
  }

  /** Whether the whole run is loaded. */
  get complete() {
    return this.loaded === this.plan.length;
  }

  /** Stop fetching (a newer computation replaces this one). */
  abort() {
    this.controller.abort();
  }

  /** Fetch and join the next window; resolves when it is joined. */
  loadNext() {
    if (this.error) return Promise.reject(this.error);
    if (this.pending || this.complete) return this.pending ?? Promise.resolve();
    const window = this.plan[this.loaded];
    this.pending = this.fetchWindow(window, this.controller.signal)
      .then((answer) => {
        this.join(answer);
        this.pending = null;
      })
      .catch((error) => {
        this.pending = null;
        this.error = error;
        throw error;
      });
    return this.pending;
  }

  /** Fetch ahead: the next window once the playhead is inside the last loaded one. */
  ahead(t) {
    if (this.complete || this.pending || this.error) return;
    const last = this.plan[Math.max(0, this.loaded - 1)];
    if (this.loaded === 0 || t >= last.t_start) this.loadNext().catch(() => {});
  }

  join(answer) {
    const series = answer.series;
    if (this.columns === null) {
      this.first = answer;
      this.columns = {};
      for (const [name, column] of Object.entries(series)) {
        if (Array.isArray(column)) this.columns[name] = column.slice();
      }
    } else {
      for (const [name, column] of Object.entries(this.columns)) {
        const next = series[name];
        if (Array.isArray(next)) for (let i = 1; i < next.length; i++) column.push(next[i]);
      }
    }
    this.loaded += 1;
    this.trim();
  }

  /** Keep at most MAX_KEPT_SAMPLES samples, dropping the oldest. */
  trim() {
    const extra = this.columns.t.length - MAX_KEPT_SAMPLES;
    if (extra > 0) for (const column of Object.values(this.columns)) column.splice(0, extra);
  }

  /** Index and fraction of time `t` in the joined, uniform samples. */
  locate(t) {
    const times = this.columns.t;
    const count = times.length;
    if (count < 2) return { i: 0, f: 0 };
    const dt = (times[count - 1] - times[0]) / (count - 1);
    const position = Math.min(count - 1, Math.max(0, (t - times[0]) / dt));
    const i = Math.min(count - 2, Math.floor(position));
    return { i, f: position - i };
  }

  /** Column `name` at time `t`, linearly interpolated (NaN if absent). */
  at(name, t) {
    const column = this.columns && this.columns[name];
    if (!column || column.length === 0) return NaN;
    if (column.length === 1) return column[0];
    const { i, f } = this.locate(t);
    return column[i] + f * (column[i + 1] - column[i]);
  }
}
