// Drawing, and only drawing: the spring in perspective, the bloom seen from
// above and the time plots, each from the samples it is handed. Nothing here
// fetches or computes the motion.

/** Colours, overridable per element by CSS custom properties (see swinging-spring.js). */
export const DEFAULT_COLOURS = {
  background: "#fbfcfe",
  ink: "#1d2330",
  muted: "#8a93a3",
  grid: "#e3e7ee",
  spring: "#5b6b82",
  trace: "#1f5fbf",
  bob: "#c27c0e",
  bobLight: "#ffd27a",
  a: "#1f5fbf",
  b: "#c0392b",
  c: "#1e8449",
};

/** Size a canvas to its CSS width (keeping its aspect) at the device's pixel ratio. */
export function fit(canvas) {
  const ratio = globalThis.devicePixelRatio || 1;
  const aspect = Number(canvas.dataset.aspect || canvas.height / canvas.width);
  canvas.dataset.aspect = String(aspect);
  const width = Math.max(50, canvas.clientWidth || canvas.width);
  const height = Math.round(width * aspect);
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

/**
 * The spring in perspective: the pivot at `(0, 0, length)`, the bob at
 * `bob` (metres from its equilibrium, z up), its footprint so far (`x[0..upto]`,
 * `y[0..upto]`) on the floor, and its shadow.
 */
export function drawSpring(ctx, width, height, { length, bob, x, y, upto, colours = DEFAULT_COLOURS }) {
  ctx.clearRect(0, 0, width, height);
  ctx.fillStyle = colours.background;
  ctx.fillRect(0, 0, width, height);
  if (!bob || !bob.every(Number.isFinite)) return;
  const project = camera(width, height, length);
  const floor = -0.3 * length;
  ctx.strokeStyle = colours.grid;
  ctx.lineWidth = 1;
  const extent = 0.6 * length;
  for (let k = -4; k <= 4; k++) {
    const u = (k / 4) * extent;
    line(ctx, project([u, -extent, floor]), project([u, extent, floor]));
    line(ctx, project([-extent, u, floor]), project([extent, u, floor]));
  }
  ctx.strokeStyle = colours.trace;
  ctx.globalAlpha = 0.25;
  ctx.beginPath();
  for (let i = 0; i <= upto; i++) {
    const q = project([x[i], y[i], floor]);
    if (i === 0) ctx.moveTo(q[0], q[1]);
    else ctx.lineTo(q[0], q[1]);
  }
  ctx.stroke();
  ctx.globalAlpha = 1;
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
 * fills the square.
 */
export function drawBloom(ctx, width, height, { x, y, upto, now, reach, colours = DEFAULT_COLOURS }) {
  ctx.fillStyle = colours.background;
  ctx.fillRect(0, 0, width, height);
  if (!now || !now.every(Number.isFinite)) return;
  const half = Math.min(width, height) / 2 - 24;
  const scale = half / (1.08 * Math.max(reach, 1e-300));
  const [cx, cy] = [width / 2, height / 2];
  ctx.strokeStyle = colours.grid;
  ctx.lineWidth = 1;
  line(ctx, [cx - half, cy], [cx + half, cy]);
  line(ctx, [cx, cy - half], [cx, cy + half]);
  ctx.fillStyle = colours.muted;
  ctx.font = "12px system-ui, sans-serif";
  ctx.fillText("x", cx + half + 6, cy + 4);
  ctx.fillText("y", cx - 3, cy - half - 8);
  ctx.fillText(`${fmt(reach, 3)} m`, cx + half - 40, cy + 16);
  ctx.strokeStyle = colours.trace;
  ctx.lineWidth = 1.2;
  ctx.beginPath();
  for (let i = 0; i <= upto; i++) {
    const X = cx + x[i] * scale;
    const Y = cy - y[i] * scale;
    if (i === 0) ctx.moveTo(X, Y);
    else ctx.lineTo(X, Y);
  }
  const X = cx + now[0] * scale;
  const Y = cy - now[1] * scale;
  ctx.lineTo(X, Y);
  ctx.stroke();
  ctx.fillStyle = colours.bob;
  ctx.beginPath();
  ctx.arc(X, Y, 5, 0, 2 * Math.PI);
  ctx.fill();
}

/**
 * A time plot: `curves` (`{ data, colour }`, sampled at `times`) over
 * `[tStart, tEnd]` with a cursor at `t`. The curves are drawn once into an
 * off-screen copy (`cache`), which later frames reuse under the cursor.
 */
export function drawTimePlot(canvas, { times, curves, tStart, tEnd, t, label, cache, colours = DEFAULT_COLOURS }) {
  const { ctx, width, height, ratio, resized } = fit(canvas);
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
    for (let k = 0; k <= 4; k++) {
      const v = lo + ((hi - lo) * k) / 4;
      line(ctx, [margin.left, yOf(v)], [width - margin.right, yOf(v)]);
      ctx.fillText(fmt(v, 3), 4, yOf(v) + 4);
    }
    ctx.textAlign = "center";
    for (let k = 0; k <= 6; k++) {
      const s = tStart + (tSpan * k) / 6;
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
    const copy = document.createElement("canvas");
    copy.width = canvas.width;
    copy.height = canvas.height;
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
