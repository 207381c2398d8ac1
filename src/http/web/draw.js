// Drawing, and only drawing: the spring in perspective, the bloom seen from
// above and the time plots, each from the samples it is handed. Nothing here
// fetches or computes the motion.
//
// A frame must stay cheap however long the run: what only grows (the bob's
// footprint, the bloom) is kept in an off-screen layer and extended by the
// samples since the last frame, instead of stroking thousands of points again;
// what never changes during a run (background, grid, axes, labels) is drawn
// once into a layer too. A frame then copies the layers and draws the spring
// and the bob.

/** Colours, overridable per element by CSS custom properties (see swinging-spring.js). */
export const DEFAULT_COLOURS = {
  background: "#fbfcfe",
  ink: "#1d2330",
  // #5e6878 on the background #fbfcfe: contrast 5.5:1 (WCAG 1.4.3 asks 4.5:1
  // for text: the clock, the bloom's labels). It was #8a93a3, 3.1:1.
  muted: "#5e6878",
  grid: "#e3e7ee",
  spring: "#5b6b82",
  trace: "#1f5fbf",
  bob: "#c27c0e",
  bobLight: "#ffd27a",
  a: "#1f5fbf",
  b: "#c0392b",
  c: "#1e8449",
};

/**
 * Size a canvas to its CSS width (keeping its aspect, and at least
 * `minHeight` CSS pixels tall) at the device's pixel ratio. `width` is the
 * CSS width when the caller knows it (from a ResizeObserver): reading
 * `clientWidth` in every frame would force a layout after each DOM change.
 */
export function fit(canvas, { width: known = 0, minHeight = 0 } = {}) {
  const ratio = globalThis.devicePixelRatio || 1;
  const aspect = Number(canvas.dataset.aspect || canvas.height / canvas.width);
  canvas.dataset.aspect = String(aspect);
  const width = Math.max(50, known || canvas.clientWidth || canvas.width);
  const height = Math.max(minHeight, Math.round(width * aspect));
  let resized = false;
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    resized = true;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, width, height, ratio, resized };
}

/** A number for a label: fixed or exponential, `digits` significant. */
export function fmt(x, digits = 6) {
  if (x === null || x === undefined || !Number.isFinite(x)) return "–";
  if (x === 0) return "0";
  const magnitude = Math.abs(x);
  return magnitude >= 1e-3 && magnitude < 1e6 ? Number(x.toPrecision(digits)).toString() : x.toExponential(digits - 1);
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

/** Perspective projection of world points (z up), the camera on a circle around the spring. */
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

/** A canvas off the page, for a layer (an OffscreenCanvas where there is one). */
function offscreen(width, height) {
  if (typeof OffscreenCanvas === "function") return new OffscreenCanvas(width, height);
  const canvas = document.createElement("canvas");
  canvas.width = width;
  canvas.height = height;
  return canvas;
}

/**
 * An off-screen copy of a drawing, in device pixels, redrawn only when its
 * `key` changes (a new run, size or colours). `paint(ctx)` draws it in CSS
 * pixels.
 */
export class Layer {
  constructor() {
    this.canvas = null;
    this.key = null;
  }

  /** The layer for `key`, painted by `paint(ctx)` if it is not already. */
  get(key, width, height, ratio, paint) {
    if (this.canvas === null || this.key !== key) {
      this.canvas = offscreen(Math.round(width * ratio), Math.round(height * ratio));
      const ctx = this.canvas.getContext("2d");
      ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
      paint(ctx);
      this.key = key;
    }
    return this.canvas;
  }
}

/**
 * A polyline in an off-screen canvas that only grows: points `0..upto`,
 * `point(i)` in CSS pixels. Each call strokes only the points added since the
 * last one; a smaller `upto` (the run looped, or restarted) or a new `key`
 * starts it again. `base(ctx)` paints what lies under the line, if anything.
 */
export class Trail {
  constructor() {
    this.canvas = null;
    this.key = null;
    this.upto = -1;
  }

  get(key, width, height, ratio, { upto, point, colour, lineWidth, base = null }) {
    if (this.canvas === null || this.key !== key || upto < this.upto) {
      const w = Math.round(width * ratio);
      const h = Math.round(height * ratio);
      if (this.canvas === null || this.canvas.width !== w || this.canvas.height !== h) this.canvas = offscreen(w, h);
      const ctx = this.canvas.getContext("2d");
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, w, h);
      ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
      if (base) base(ctx);
      this.key = key;
      this.upto = 0;
    }
    if (upto > this.upto) {
      const ctx = this.canvas.getContext("2d");
      ctx.strokeStyle = colour;
      ctx.lineWidth = lineWidth;
      // Round joins and caps: the pieces stroked in successive frames meet
      // without a seam.
      ctx.lineJoin = "round";
      ctx.lineCap = "round";
      ctx.beginPath();
      const start = point(this.upto);
      ctx.moveTo(start[0], start[1]);
      for (let i = this.upto + 1; i <= upto; i++) {
        const q = point(i);
        ctx.lineTo(q[0], q[1]);
      }
      ctx.stroke();
      this.upto = upto;
    }
    return this.canvas;
  }
}

/** Copy a layer (device pixels) onto `ctx` (in CSS pixels at `ratio`). */
function blit(ctx, layer, ratio, alpha = 1) {
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.globalAlpha = alpha;
  ctx.drawImage(layer, 0, 0);
  ctx.restore();
}

/** The layers of one element's canvases, kept between frames. */
export function drawCache() {
  return { grid: new Layer(), footprint: new Trail(), bloom: new Trail() };
}

/**
 * The spring in perspective: the pivot at `(0, 0, length)`, the bob at
 * `bob` (metres from its equilibrium, z up), its footprint so far (`x[0..upto]`,
 * `y[0..upto]`) on the floor, and its shadow. `cache` (from `drawCache`)
 * keeps the grid and the footprint between frames while `key` names the
 * same run, size and colours; without it everything is drawn afresh.
 * `ratio` is the device pixels per CSS pixel of `ctx` (its transform's scale
 * by default).
 */
export function drawSpring(ctx, width, height, { length, bob, x, y, upto, colours = DEFAULT_COLOURS, cache = drawCache(), key = "", ratio = ctx.getTransform().a }) {
  const project = camera(width, height, length);
  const floor = -0.3 * length;
  const layerKey = `${key}|${width}x${height}@${ratio}|${length}`;
  const grid = cache.grid.get(layerKey, width, height, ratio, (g) => {
    g.fillStyle = colours.background;
    g.fillRect(0, 0, width, height);
    g.strokeStyle = colours.grid;
    g.lineWidth = 1;
    const extent = 0.6 * length;
    for (let k = -4; k <= 4; k++) {
      const u = (k / 4) * extent;
      line(g, project([u, -extent, floor]), project([u, extent, floor]));
      line(g, project([-extent, u, floor]), project([extent, u, floor]));
    }
  });
  ctx.clearRect(0, 0, width, height);
  blit(ctx, grid, ratio);
  if (!bob || !bob.every(Number.isFinite)) return;
  // The footprint is stroked opaque into its layer and laid on at a quarter
  // opacity: where it crosses itself it does not darken (as one path would not).
  const footprint = cache.footprint.get(layerKey, width, height, ratio, {
    upto,
    point: (i) => project([x[i], y[i], floor]),
    colour: colours.trace,
    lineWidth: 1,
  });
  blit(ctx, footprint, ratio, 0.25);
  const pivot = [0, 0, length];
  ctx.strokeStyle = colours.ink;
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
  ctx.strokeStyle = colours.spring;
  ctx.lineWidth = 1.6;
  ctx.beginPath();
  const steps = coils * 16;
  const top = project(pivot);
  ctx.moveTo(top[0], top[1]);
  for (let k = 0; k <= steps; k++) {
    const f = k / steps;
    const along = 0.08 + 0.84 * f;
    const wave = f === 0 || f === 1 ? 0 : radius;
    const angle = 2 * Math.PI * coils * f;
    const p = [0, 1, 2].map(
      (c) => pivot[c] + u[c] * along * span + wave * (Math.cos(angle) * e1[c] + Math.sin(angle) * e2[c]),
    );
    const q = project(p);
    ctx.lineTo(q[0], q[1]);
  }
  const end = project(bob);
  ctx.lineTo(end[0], end[1]);
  ctx.stroke();
  const r = Math.max(4, 0.055 * length * end[2]);
  const gradient = ctx.createRadialGradient(end[0] - r / 3, end[1] - r / 3, r / 5, end[0], end[1], r);
  gradient.addColorStop(0, colours.bobLight);
  gradient.addColorStop(1, colours.bob);
  ctx.fillStyle = gradient;
  ctx.beginPath();
  ctx.arc(end[0], end[1], r, 0, 2 * Math.PI);
  ctx.fill();
}

/**
 * The bloom: the bob's horizontal path seen from above, `x[0..upto]`,
 * `y[0..upto]` then to `now` = `[x, y]`, scaled so that `reach` (metres)
 * fills the square. `cache` and `key` as for `drawSpring`.
 */
export function drawBloom(ctx, width, height, { x, y, upto, now, reach, colours = DEFAULT_COLOURS, cache = drawCache(), key = "", ratio = ctx.getTransform().a }) {
  const half = Math.min(width, height) / 2 - 24;
  const scale = half / (1.08 * Math.max(reach, 1e-300));
  const [cx, cy] = [width / 2, height / 2];
  const axes = (g) => {
    g.fillStyle = colours.background;
    g.fillRect(0, 0, width, height);
    g.strokeStyle = colours.grid;
    g.lineWidth = 1;
    line(g, [cx - half, cy], [cx + half, cy]);
    line(g, [cx, cy - half], [cx, cy + half]);
    g.fillStyle = colours.muted;
    g.font = "12px system-ui, sans-serif";
    g.fillText("x", cx + half + 6, cy + 4);
    g.fillText("y", cx - 3, cy - half - 8);
    g.fillText(`${fmt(reach, 3)} m`, cx + half - 40, cy + 16);
  };
  if (!now || !now.every(Number.isFinite)) {
    ctx.fillStyle = colours.background;
    ctx.fillRect(0, 0, width, height);
    return;
  }
  const layer = cache.bloom.get(`${key}|${width}x${height}@${ratio}|${reach}`, width, height, ratio, {
    upto,
    point: (i) => [cx + x[i] * scale, cy - y[i] * scale],
    colour: colours.trace,
    lineWidth: 1.2,
    base: axes,
  });
  blit(ctx, layer, ratio);
  const X = cx + now[0] * scale;
  const Y = cy - now[1] * scale;
  ctx.strokeStyle = colours.trace;
  ctx.lineWidth = 1.2;
  ctx.lineCap = "round";
  line(ctx, [cx + x[upto] * scale, cy - y[upto] * scale], [X, Y]);
  ctx.fillStyle = colours.bob;
  ctx.beginPath();
  ctx.arc(X, Y, 5, 0, 2 * Math.PI);
  ctx.fill();
}

/** Tick count for a span of `pixels`: one tick per `spacing` pixels, within [lo, hi]. */
function ticks(pixels, spacing, lo, hi) {
  return Math.max(lo, Math.min(hi, Math.floor(pixels / spacing)));
}

/**
 * A time plot: `curves` (`{ data, colour }`, sampled at `times`) over
 * `[tStart, tEnd]` with a cursor at `t`. The curves are drawn once into an
 * off-screen copy (`cache`), which later frames reuse under the cursor. The
 * plot is at least `minHeight` CSS pixels tall, and has as many ticks as its
 * width and height leave room for (labels never overlap on a phone).
 */
export function drawTimePlot(canvas, { times, curves, tStart, tEnd, t, label, cache, colours = DEFAULT_COLOURS, width: known = 0, minHeight = 140 }) {
  const { ctx, width, height, ratio, resized } = fit(canvas, { width: known, minHeight });
  const margin = { left: 54, right: 24, top: 18, bottom: 30 };
  const plotW = width - margin.left - margin.right;
  const plotH = height - margin.top - margin.bottom;
  const tSpan = tEnd - tStart || 1;
  const xOf = (s) => margin.left + ((s - tStart) / tSpan) * plotW;
  if (resized || !cache.image || cache.key !== times.length) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const { data } of curves) {
      for (const v of data) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
    if (!(hi > lo)) hi = lo + 1;
    const pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    const yOf = (v) => margin.top + (1 - (v - lo) / (hi - lo)) * plotH;
    ctx.fillStyle = colours.background;
    ctx.fillRect(0, 0, width, height);
    ctx.strokeStyle = colours.grid;
    ctx.fillStyle = colours.muted;
    ctx.font = "11px system-ui, sans-serif";
    ctx.lineWidth = 1;
    // A label of 3 significant digits is up to ~40 px wide (11 px type): a
    // time tick every 70 px at least, a value tick every 28 px.
    const yTicks = ticks(plotH, 28, 2, 4);
    for (let k = 0; k <= yTicks; k++) {
      const v = lo + ((hi - lo) * k) / yTicks;
      line(ctx, [margin.left, yOf(v)], [width - margin.right, yOf(v)]);
      ctx.fillText(fmt(v, 3), 4, yOf(v) + 4);
    }
    ctx.textAlign = "center";
    const tTicks = ticks(plotW, 70, 2, 6);
    for (let k = 0; k <= tTicks; k++) {
      const s = tStart + (tSpan * k) / tTicks;
      line(ctx, [xOf(s), margin.top], [xOf(s), height - margin.bottom]);
      ctx.fillText(fmt(s, 3), xOf(s), height - margin.bottom + 14);
    }
    ctx.textAlign = "right";
    ctx.fillText("t (s)", width - margin.right, height - 2);
    ctx.textAlign = "left";
    ctx.fillText(label, margin.left + 4, margin.top - 5);
    for (const { data, colour } of curves) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 1.6;
      ctx.beginPath();
      for (let i = 0; i < data.length; i++) {
        if (i === 0) ctx.moveTo(xOf(times[i]), yOf(data[i]));
        else ctx.lineTo(xOf(times[i]), yOf(data[i]));
      }
      ctx.stroke();
    }
    const copy = offscreen(canvas.width, canvas.height);
    copy.getContext("2d").drawImage(canvas, 0, 0);
    cache.image = copy;
    cache.key = times.length;
  } else {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(cache.image, 0, 0);
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  }
  ctx.strokeStyle = colours.ink;
  ctx.lineWidth = 1;
  line(ctx, [xOf(t), margin.top], [xOf(t), height - margin.bottom]);
}
