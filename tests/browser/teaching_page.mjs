// Headless-Chromium test of the teaching page served at `GET /`.
//
//     BASE_URL=http://127.0.0.1:8080 [SCREENSHOT=/tmp/page.png] [CHROMIUM=/usr/bin/chromium] \
//         node tests/browser/teaching_page.mjs
//
// The service must already be running at BASE_URL (scripts/browser_test.sh starts it).
// Each step prints one `ok - ...` line; the run ends with `teaching_page: N passed, N failed`
// and exits non-zero if any step failed. Every wait is bounded (WAIT_MS).

import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { BASE_URL, Failure, Run, api as apiWithin, assert } from './harness.mjs';

const WAIT_MS = 20_000;
const TOL_DEG = 1e-9;

const run = new Run('teaching_page', WAIT_MS);
const SCREENSHOT = process.env.SCREENSHOT || join(run.workDir, 'screenshot.png');

// ---------------------------------------------------------------- helpers

/** GET `path` from the service: {status, body}. */
const api = (path) => apiWithin(path, WAIT_MS);

function precessionPath(n, j, h) {
  return '/precession?' + new URLSearchParams({ n, j, h }).toString();
}

/** The API's exact precession for (n, j, h), which must be valid. */
async function exactDeg(n, j, h) {
  const { status, body } = await api(precessionPath(n, j, h));
  assert(status === 200 && body.exact && typeof body.exact.deg === 'number',
    `GET ${precessionPath(n, j, h)} should give 200 with exact.deg, got ${status}: ${JSON.stringify(body).slice(0, 300)}`);
  return body.exact.deg;
}

/** A short number text for an input field. */
function fmt(x) {
  return String(Number(x.toPrecision(6)));
}

/** What the page shows now: state, counters, the precession element, errors. */
async function snapshot(page) {
  return page.evaluate(() => {
    const el = document.getElementById('precession-deg');
    const text = (id) => {
      const e = document.getElementById(id);
      return e ? e.textContent.trim() : null;
    };
    return {
      state: document.body.dataset.state ?? null,
      trajectories: Number(document.body.dataset.trajectories ?? 'NaN'),
      precessionText: el ? el.textContent.trim() : null,
      precessionValue: el ? el.getAttribute('data-value') : null,
      formError: text('form-error'),
      errH: text('err-h'),
      errJ: text('err-j'),
      errN: text('err-n'),
    };
  });
}

/** page.waitForFunction with a message that tells what the page showed on time-out. */
async function waitFor(page, what, fn, arg) {
  try {
    await page.waitForFunction(fn, arg, { timeout: WAIT_MS, polling: 50 });
  } catch (e) {
    if (!/Timeout/i.test(String(e && e.message))) throw e;
    const snap = await snapshot(page).catch(() => ({}));
    throw new Failure(`timed out after ${WAIT_MS / 1000} s waiting for ${what}; page shows ${JSON.stringify(snap)}`);
  }
}

/** Waits until a successful trajectory load beyond `before` whose precession is `expected`. */
async function waitForLoad(page, what, before, expected) {
  await waitFor(page, what, ([before, expected, tol]) => {
    const el = document.getElementById('precession-deg');
    return document.body.dataset.state === 'ready'
      && Number(document.body.dataset.trajectories) > before
      && el !== null
      && Math.abs(Number(el.getAttribute('data-value')) - expected) <= tol;
  }, [before, expected, TOL_DEG]);
}

/** Checks #precession-deg against the API's exact.deg. */
async function assertPrecessionMatches(page, deg, label) {
  const snap = await snapshot(page);
  assert(snap.precessionValue !== null, '#precession-deg is missing or has no data-value attribute');
  const value = Number(snap.precessionValue);
  assert(Number.isFinite(value) && Math.abs(value - deg) <= TOL_DEG,
    `${label}: #precession-deg data-value=${JSON.stringify(snap.precessionValue)} differs from the API's exact.deg=${deg} by more than ${TOL_DEG}`);
  const wanted = deg.toFixed(6) + '°';
  assert(snap.precessionText === wanted,
    `${label}: #precession-deg text is ${JSON.stringify(snap.precessionText)}, expected ${JSON.stringify(wanted)}`);
  return snap;
}

/** Types `value` into the field `#id` and presses Enter there. */
async function enter(page, id, value) {
  const field = page.locator('#' + id);
  await field.fill(String(value), { timeout: WAIT_MS });
  await field.press('Enter', { timeout: WAIT_MS });
}

/** Pixels of a canvas in the page: count of pixels unlike the most common colour.
 *  `host >>> inner` names a canvas inside an element's shadow root. */
async function canvasStats(page, selector) {
  return page.evaluate((selector) => {
    const [outer, inner] = selector.split(' >>> ');
    const c = inner ? document.querySelector(outer)?.shadowRoot?.querySelector(inner) : document.querySelector(outer);
    if (!c) return { error: `${selector} not found` };
    if (!(c instanceof HTMLCanvasElement)) return { error: `${selector} is a <${c.tagName.toLowerCase()}>, not a <canvas>` };
    if (c.width === 0 || c.height === 0) return { error: `${selector} has size ${c.width}x${c.height}` };
    let data;
    try {
      // Copy onto a fresh 2-D canvas: works whatever context the page's canvas uses.
      const copy = document.createElement('canvas');
      copy.width = c.width;
      copy.height = c.height;
      const ctx = copy.getContext('2d');
      ctx.drawImage(c, 0, 0);
      data = ctx.getImageData(0, 0, c.width, c.height).data;
    } catch (e) {
      return { error: `reading ${selector}: ${e}` };
    }
    const counts = new Map();
    for (let i = 0; i < data.length; i += 4) {
      const key = (data[i] << 24 | data[i + 1] << 16 | data[i + 2] << 8 | data[i + 3]) >>> 0;
      counts.set(key, (counts.get(key) || 0) + 1);
    }
    let background = 0;
    let backgroundCount = -1;
    for (const [key, n] of counts) if (n > backgroundCount) { background = key; backgroundCount = n; }
    return {
      width: c.width,
      height: c.height,
      colours: counts.size,
      foreground: data.length / 4 - backgroundCount,
      background: '#' + background.toString(16).padStart(8, '0'),
    };
  }, selector);
}

// ---------------------------------------------------------------- steps

const step = (name, fn, options) => run.step(name, fn, options);

const pageErrors = [];
let page; // the 1280×900 page used by steps a–e
const shared = {}; // values handed from step to step

async function newPage(width, height) {
  const p = await run.context.newPage();
  await p.setViewportSize({ width, height });
  p.setDefaultTimeout(WAIT_MS);
  p.on('pageerror', (e) => pageErrors.push(`${p.url()}: ${e.message}`));
  return p;
}

async function loadReady(p) {
  const res = await p.goto(BASE_URL + '/', { waitUntil: 'load', timeout: WAIT_MS });
  assert(res !== null, `GET / gave no response`);
  assert(res.status() === 200, `GET / answered ${res.status()}, expected 200`);
  const type = res.headers()['content-type'] || '';
  assert(/text\/html/i.test(type), `GET / has content-type ${JSON.stringify(type)}, expected text/html`);
  await waitFor(p, 'body[data-state=ready] after loading /', () =>
    document.body.dataset.state === 'ready' && Number(document.body.dataset.trajectories) >= 1);
}

step('a. GET / loads and reaches body[data-state=ready]', async () => {
  page = await newPage(1280, 900);
  await loadReady(page);
  const snap = await snapshot(page);
  assert(snap.trajectories >= 1, `data-trajectories is ${snap.trajectories} after the first load, expected ≥ 1`);
});

step('a2. the page has every element of the contract', async () => {
  const problems = await page.evaluate(() => {
    const out = [];
    const byId = (id) => document.getElementById(id);
    const textInputs = ['n', 'j', 'h', 'p', 'precession_deg', 'x', 'y', 'z', 'vx', 'vy', 'vz', 'g', 'length', 'periods'];
    for (const id of textInputs) {
      const e = byId(id);
      if (!e) { out.push(`#${id} missing`); continue; }
      if (e.tagName !== 'INPUT') { out.push(`#${id} is <${e.tagName.toLowerCase()}>, not <input>`); continue; }
      if (e.type !== 'text') out.push(`#${id} has type=${e.type}, expected text`);
      if (e.getAttribute('inputmode') !== 'decimal') out.push(`#${id} has inputmode=${e.getAttribute('inputmode')}, expected decimal`);
      if (!byId('err-' + id)) out.push(`#err-${id} missing`);
    }
    const modes = [...document.querySelectorAll('input[type=radio][name=mode]')].map((r) => r.value);
    for (const m of ['invariants', 'envelope', 'bob']) if (!modes.includes(m)) out.push(`radio name=mode value=${m} missing`);
    const checked = document.querySelector('input[type=radio][name=mode]:checked');
    if (!checked || checked.value !== 'invariants') out.push(`default mode is ${checked ? checked.value : 'none'}, expected invariants`);
    const model = byId('model');
    if (!model || model.tagName !== 'SELECT') out.push('<select id="model"> missing');
    else {
      const values = [...model.options].map((o) => o.value);
      for (const v of ['three_wave', 'full']) if (!values.includes(v)) out.push(`#model has no option ${v} (has ${values.join(', ')})`);
    }
    const compute = byId('compute');
    if (!compute || compute.tagName !== 'BUTTON') out.push('<button id="compute"> missing');
    else if (compute.type !== 'submit') out.push(`#compute has type=${compute.type}, expected submit`);
    for (const id of ['form-error', 'precession-deg']) if (!byId(id)) out.push(`#${id} missing`);
    // The spring and the bloom are the embeddable element's, with its controls.
    const spring = byId('spring');
    if (!spring || spring.tagName !== 'SWINGING-SPRING') out.push('<swinging-spring id="spring"> missing');
    else if (!spring.shadowRoot) out.push('#spring has no shadow root: the element is not defined');
    else {
      for (const inner of ['canvas.spring', 'canvas.bloom', 'button.play', 'button.reset', 'select.speed']) {
        if (!spring.shadowRoot.querySelector(inner)) out.push(`#spring has no ${inner}`);
      }
    }
    for (const id of ['amplitudes-canvas', 'phi-canvas']) {
      const e = byId(id);
      if (!e) out.push(`#${id} missing`);
      else if (e.tagName !== 'CANVAS') out.push(`#${id} is <${e.tagName.toLowerCase()}>, not <canvas>`);
    }
    return out;
  });
  assert(problems.length === 0, `contract not met: ${problems.join('; ')}`);
});

step('b. #precession-deg matches GET /precession for the default n, j, h', async () => {
  const n = await page.inputValue('#n');
  const j = await page.inputValue('#j');
  const h = await page.inputValue('#h');
  const deg = await exactDeg(n, j, h);
  const snap = await assertPrecessionMatches(page, deg, `defaults n=${n} j=${j} h=${h}`);
  Object.assign(shared, { n, j, h, deg, trajectories: snap.trajectories });
  return `n=${n} j=${j} h=${h}: ${snap.precessionText}`;
});

step('c. a new j (Enter) loads a new trajectory with the matching precession', async () => {
  const { n } = shared;
  const N = Number(n);
  const J = Number(shared.j);
  const H = Number(shared.h);
  assert(Number.isFinite(N) && N > 0 && Number.isFinite(J) && Number.isFinite(H),
    `default inputs are not numbers: n=${shared.n} j=${shared.j} h=${shared.h}`);
  // A different j inside |j| < n; then an h inside |h| ≤ h_max for both the old and the new j.
  let newJ = J * 1.5;
  if (!(Math.abs(newJ) < 0.95 * N) || Math.abs(newJ - J) < 1e-3 * N) newJ = J === 0.5 * N ? 0.25 * N : 0.5 * N;
  const j = fmt(newJ);
  const hMaxOf = async (jj) => {
    const { status, body } = await api(precessionPath(n, jj, 0));
    assert(status === 200 && body.invariants && typeof body.invariants.h_max === 'number',
      `GET ${precessionPath(n, jj, 0)} should give invariants.h_max, got ${status}: ${JSON.stringify(body).slice(0, 300)}`);
    return body.invariants.h_max;
  };
  const hMax = Math.min(await hMaxOf(shared.j), await hMaxOf(j));
  let h = shared.h;
  const before = shared.trajectories;
  if (!(Math.abs(H) < 0.9 * hMax)) {
    h = fmt(H === 0 ? 0 : Math.sign(H) * 0.5 * hMax);
    await page.locator('#h').fill(h);
  }
  const deg = await exactDeg(n, j, h);
  assert(Math.abs(deg - shared.deg) > 1e-6,
    `test setup: the API gives the same precession for j=${shared.j} and j=${j}; pick other values`);
  await enter(page, 'j', j);
  await waitForLoad(page, `a new trajectory (data-trajectories > ${before}) showing ${deg}° after j=${j}, h=${h} + Enter`, before, deg);
  const snap = await assertPrecessionMatches(page, deg, `n=${n} j=${j} h=${h}`);
  assert(Math.abs(Number(snap.precessionValue) - shared.deg) > 1e-6,
    `#precession-deg did not change: ${snap.precessionValue} (was ${shared.deg})`);
  Object.assign(shared, { j, h, deg, trajectories: snap.trajectories });
  return `j=${j} h=${h}: ${snap.precessionText}, data-trajectories=${snap.trajectories}`;
});

step('d. h = 1 (far above h_max) shows the API message in #err-h, state error', async () => {
  const { n, j } = shared;
  let bad = '1';
  let res = await api(precessionPath(n, j, bad));
  if (res.status === 200) {
    // n is large enough that h = 1 is valid: go well above h_max instead.
    bad = fmt(10 * res.body.invariants.h_max);
    res = await api(precessionPath(n, j, bad));
  }
  const error = res.body && res.body.error;
  assert(res.status >= 400 && error && typeof error.message === 'string' && error.message.length > 0,
    `GET ${precessionPath(n, j, bad)} should be an error with a message, got ${res.status}: ${JSON.stringify(res.body).slice(0, 300)}`);
  assert(error.field === 'h', `test setup: the API names field ${JSON.stringify(error.field)}, expected "h"`);
  await enter(page, 'h', bad);
  await waitFor(page, `#err-h to be non-empty and body[data-state=error] after h=${bad} + Enter`, () => {
    const e = document.getElementById('err-h');
    return e !== null && e.textContent.trim() !== '' && document.body.dataset.state === 'error';
  });
  const snap = await snapshot(page);
  assert(snap.errH.includes(error.message),
    `#err-h is ${JSON.stringify(snap.errH)}, expected it to contain the API's message ${JSON.stringify(error.message)}`);
  assert(snap.state === 'error', `body data-state is ${snap.state}, expected error`);
  assert(snap.trajectories === shared.trajectories,
    `data-trajectories went from ${shared.trajectories} to ${snap.trajectories} on a failed request`);
  return `#err-h: ${snap.errH}`;
});

step('d2. a g that is not a number is an error at #err-g, never a quiet 9.81', async () => {
  const before = (await snapshot(page)).trajectories;
  await enter(page, 'h', shared.h);
  await waitFor(page, 'a good h again', (n) => document.body.dataset.state === 'ready' && Number(document.body.dataset.trajectories) > n, before);
  const ready = (await snapshot(page)).trajectories;
  await enter(page, 'g', 'nine');
  await waitFor(page, '#err-g non-empty after g=nine + Enter', () => {
    const e = document.getElementById('err-g');
    return e !== null && e.textContent.trim() !== '' && document.body.dataset.state === 'error';
  });
  const text = await page.evaluate(() => document.getElementById('err-g').textContent);
  assert(/\bg\b|number|float/i.test(text), `#err-g says ${JSON.stringify(text)}`);
  assert((await snapshot(page)).trajectories === ready, 'a trajectory was loaded with g=nine');
  await enter(page, 'g', '9.81');
  await waitFor(page, 'ready after g=9.81', (n) => document.body.dataset.state === 'ready' && Number(document.body.dataset.trajectories) > n, ready);
  return `#err-g: ${text}`;
});

step('d3. measure: Compute to the first frame (median of 5)', async () => {
  const times = [];
  for (let k = 0; k < 5; k++) {
    const before = (await snapshot(page)).trajectories;
    const started = Date.now();
    await page.click('#compute');
    await waitFor(page, 'a new trajectory after Compute', (n) => Number(document.body.dataset.trajectories) > n, before);
    times.push(Date.now() - started);
  }
  times.sort((a, b) => a - b);
  console.log(`measure - page: Compute to the first frame, median ${times[2]} ms (all: ${times.join(', ')} ms)`);
});

step('e. 1280×900 full-page screenshot is not blank; the spring is drawn', async () => {
  if (!page) page = await newPage(1280, 900);
  await loadReady(page);
  // Let the page paint its canvases (two animation frames), then wait for the spring.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  let spring;
  const deadline = Date.now() + WAIT_MS;
  for (;;) {
    spring = await canvasStats(page, '#spring >>> canvas.spring');
    if (spring.error || spring.foreground >= 100 || Date.now() > deadline) break;
    await page.waitForTimeout(200);
  }
  assert(!spring.error, spring.error);
  assert(spring.foreground >= 100,
    `#spring canvas.spring (${spring.width}x${spring.height}) has only ${spring.foreground} pixels unlike its background ${spring.background} within ${WAIT_MS / 1000} s, expected ≥ 100`);

  mkdirSync(dirname(SCREENSHOT), { recursive: true });
  const png = await page.screenshot({ path: SCREENSHOT, fullPage: true, timeout: WAIT_MS });
  // Decode the PNG in a blank page (no CSP of the service's page applies there).
  const probe = await run.context.newPage();
  let stats;
  try {
    stats = await probe.evaluate(async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.naturalWidth;
      c.height = img.naturalHeight;
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const data = ctx.getImageData(0, 0, c.width, c.height).data;
      const colours = new Set();
      let nonWhite = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (!(data[i] === 255 && data[i + 1] === 255 && data[i + 2] === 255)) nonWhite++;
        colours.add(data[i] << 16 | data[i + 1] << 8 | data[i + 2]);
      }
      return { width: c.width, height: c.height, nonWhite, colours: colours.size };
    }, png.toString('base64'));
  } finally {
    await probe.close();
  }
  assert(stats.width === 1280, `screenshot is ${stats.width} px wide, expected 1280`);
  assert(stats.nonWhite >= 1000, `screenshot ${SCREENSHOT} looks blank: ${stats.nonWhite} non-white pixels, expected ≥ 1000`);
  assert(stats.colours >= 50, `screenshot ${SCREENSHOT} looks blank: ${stats.colours} distinct colours, expected ≥ 50`);
  return `${SCREENSHOT}: ${stats.width}x${stats.height}, ${stats.nonWhite} non-white pixels, ${stats.colours} colours; ` +
    `#spring canvas.spring ${spring.width}x${spring.height}: ${spring.foreground} drawn pixels, ${spring.colours} colours`;
}, { independent: true });

step('f. 390×844 (phone): ready, no horizontal scroll', async () => {
  const phone = await newPage(390, 844);
  try {
    await loadReady(phone);
    const { scrollWidth, widest } = await phone.evaluate(() => {
      // Name the widest element, for the message if the page overflows.
      let widest = null;
      let right = 0;
      for (const e of document.body.querySelectorAll('*')) {
        const r = e.getBoundingClientRect().right;
        if (r > right) { right = r; widest = e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') + (e.className && typeof e.className === 'string' ? '.' + e.className.trim().split(/\s+/).join('.') : ''); }
      }
      return { scrollWidth: document.documentElement.scrollWidth, widest: `${widest} (right edge ${Math.round(right)} px)` };
    });
    assert(scrollWidth <= 391, `at 390 px wide the page scrolls sideways: documentElement.scrollWidth=${scrollWidth}; widest element ${widest}`);
    return `scrollWidth=${scrollWidth}`;
  } finally {
    await phone.close();
  }
}, { independent: true });

step('g. no uncaught script errors on the page', async () => {
  assert(pageErrors.length === 0, `uncaught errors: ${pageErrors.join(' | ')}`);
}, { independent: true });

step('h. no request outside the service (the page is self-contained)', async () => {
  assert(run.foreign.length === 0, `refused requests: ${[...new Set(run.foreign)].slice(0, 5).join(', ')}`);
}, { independent: true });

// ---------------------------------------------------------------- run

// The page must be self-contained: anything outside BASE_URL is refused and
// reported.
await run.start({ origins: [new URL(BASE_URL).origin], viewport: { width: 1280, height: 900 } });
