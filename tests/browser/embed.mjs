// Headless-Chromium test of <swinging-spring> on a page of another origin.
//
//     BASE_URL=http://127.0.0.1:8080 [SCREENSHOT=/tmp/embed.png] [CHROMIUM=/usr/bin/chromium] \
//         node tests/browser/embed.mjs
//
// A host page is served by this script from its own port (another origin than
// the service at BASE_URL) and embeds two elements with the README's two-line
// snippet: one from invariants, one from a bob with model="full". Each step
// prints `ok - ...`; the run ends with `embed: N passed, N failed` and exits
// non-zero if any step failed. It also prints the measurements BENCHMARKS.md
// records (`measure - ...` lines). Every wait is bounded (WAIT_MS).

import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { BASE_URL, Failure, Run, api as apiWithin, assert, serveHostPage } from './harness.mjs';

const WAIT_MS = 30_000;
const TOL_DEG = 1e-9;

const run = new Run('embed', WAIT_MS);
const SCREENSHOT = process.env.SCREENSHOT || join(run.workDir, 'embed.png');

/** GET `path` from the service: {status, body}. */
const api = (path) => apiWithin(path, WAIT_MS);

const INVARIANTS = { n: '0.1', j: '0.03', h: '0.0016' };
const BOB = { g: '9.81', length: '1', x: '0.05', y: '0', z: '0.03', vx: '0', vy: '0.1', vz: '0' };

function attributes(map) {
  return Object.entries(map).map(([k, v]) => `${k}="${v}"`).join(' ');
}

/** The host page: the README's snippet, twice, and a log of the elements' events. */
function hostPage() {
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>A teaching page</title>
<script type="module" src="${BASE_URL}/embed/swinging-spring.js"></script>
<style>
  body { font: 16px system-ui, sans-serif; margin: 24px; }
  swinging-spring { margin-bottom: 24px; }
  #b { --swinging-spring-bob: #b0004f; --swinging-spring-trace: #00796b; max-width: 560px; }
</style></head>
<body>
<h1>The swinging spring</h1>
<swinging-spring id="a" ${attributes(INVARIANTS)} model="three_wave" controls></swinging-spring>
<swinging-spring id="b" ${attributes(BOB)} model="full" periods="1"></swinging-spring>
<script type="module">
  window.springEvents = [];
  for (const element of document.querySelectorAll('swinging-spring')) {
    element.addEventListener('spring-ready', (event) => window.springEvents.push({
      id: element.id, type: 'ready', deg: event.detail.precession.exact.deg, at: performance.now() }));
    element.addEventListener('spring-error', (event) => window.springEvents.push({
      id: element.id, type: 'error', body: event.detail, at: performance.now() }));
  }
</script>
</body></html>`;
}

/** Events the host page logged for element `id`, of `type`. */
async function events(page, id, type) {
  return page.evaluate(([id, type]) => window.springEvents.filter((e) => e.id === id && e.type === type), [id, type]);
}

async function waitForEvents(page, id, type, count) {
  try {
    await page.waitForFunction(([id, type, count]) =>
      (window.springEvents || []).filter((e) => e.id === id && e.type === type).length >= count,
    [id, type, count], { timeout: WAIT_MS, polling: 50 });
  } catch (e) {
    const log = await page.evaluate(() => JSON.stringify(window.springEvents || null)).catch(() => '?');
    throw new Failure(`timed out waiting for ${count} ${type} event(s) of #${id}; events: ${log.slice(0, 500)}`);
  }
}

/** The element's readout (its data-value and text). */
async function readout(page, id) {
  return page.evaluate((id) => {
    const out = document.getElementById(id).shadowRoot.querySelector('output.precession');
    return { value: Number(out.dataset.value), text: out.textContent.trim() };
  }, id);
}

/** Pixels of one of an element's canvases unlike its most common colour. */
async function drawnPixels(page, id, which) {
  return page.evaluate(([id, which]) => {
    const c = document.getElementById(id).shadowRoot.querySelector(`canvas.${which}`);
    const copy = document.createElement('canvas');
    copy.width = c.width;
    copy.height = c.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const data = ctx.getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < data.length; i += 4) {
      const key = (data[i] << 24 | data[i + 1] << 16 | data[i + 2] << 8 | data[i + 3]) >>> 0;
      counts.set(key, (counts.get(key) || 0) + 1);
    }
    return data.length / 4 - Math.max(...counts.values());
  }, [id, which]);
}

function query(map) {
  return new URLSearchParams(map).toString();
}

// ---------------------------------------------------------------- steps

const step = (name, fn, options) => run.step(name, fn, options);

const consoleErrors = [];
const trajectoryRequests = [];
let page;
let host;
let hostOrigin;

step('a. the host page on another origin draws both elements', async () => {
  page = await run.context.newPage();
  page.setDefaultTimeout(WAIT_MS);
  // A 4xx answer is logged by the browser as a failed resource; step d asks
  // for one on purpose (its body is checked there). Any other error counts.
  page.on('console', (m) => {
    if (m.type() === 'error' && !/status of 422 \(Unprocessable Entity\)/.test(m.text())) consoleErrors.push(m.text());
  });
  page.on('pageerror', (e) => consoleErrors.push(e.message));
  page.on('request', (r) => { if (r.url().includes('/trajectory')) trajectoryRequests.push({ url: r.url(), at: Date.now() }); });
  const started = Date.now();
  await page.goto(hostOrigin + '/', { waitUntil: 'load' });
  assert(new URL(hostOrigin).origin !== new URL(BASE_URL).origin, 'the host page must be on another origin');
  await waitForEvents(page, 'a', 'ready', 1);
  await waitForEvents(page, 'b', 'ready', 1);
  const firstFrame = await page.evaluate(() => Math.min(...window.springEvents.filter((e) => e.type === 'ready').map((e) => e.at)));
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  for (const id of ['a', 'b']) {
    for (const which of ['spring', 'bloom']) {
      const drawn = await drawnPixels(page, id, which);
      assert(drawn >= 100, `#${id} canvas.${which}: only ${drawn} pixels drawn`);
    }
  }
  console.log(`measure - element: first spring-ready ${Math.round(firstFrame)} ms after navigation start (${Date.now() - started} ms wall, both elements)`);
});

step('b. the readouts equal the API\'s precession to 1e-9', async () => {
  const cases = [
    ['a', query({ ...INVARIANTS, g: '9.81', length: '1' })],
    ['b', query(BOB)],
  ];
  for (const [id, q] of cases) {
    const { status, body } = await api('/precession?' + q);
    assert(status === 200, `GET /precession?${q}: ${status}`);
    const shown = await readout(page, id);
    assert(Math.abs(shown.value - body.exact.deg) <= TOL_DEG, `#${id}: ${shown.value} vs ${body.exact.deg}`);
    // The live region holds the whole sentence, not the bare number.
    const sentence = `Precession per pulsation: ${body.exact.deg.toFixed(6)}°`;
    assert(shown.text === sentence, `#${id} shows ${JSON.stringify(shown.text)}, expected ${JSON.stringify(sentence)}`);
  }
});

step('c. changing an attribute recomputes', async () => {
  const before = (await events(page, 'a', 'ready')).length;
  await page.evaluate(() => document.getElementById('a').setAttribute('h', '0.0008'));
  await waitForEvents(page, 'a', 'ready', before + 1);
  const { body } = await api('/precession?' + query({ ...INVARIANTS, h: '0.0008', g: '9.81', length: '1' }));
  const shown = await readout(page, 'a');
  assert(Math.abs(shown.value - body.exact.deg) <= TOL_DEG, `after h=0.0008: ${shown.value} vs ${body.exact.deg}`);
});

step('d. a bad attribute gives spring-error with the API\'s error body', async () => {
  const { status, body } = await api('/precession?' + query({ ...INVARIANTS, h: '1', g: '9.81', length: '1' }));
  assert(status === 422 && body.error.field === 'h', `setup: ${status} ${JSON.stringify(body)}`);
  await page.evaluate(() => document.getElementById('a').setAttribute('h', '1'));
  await waitForEvents(page, 'a', 'error', 1);
  const [error] = await events(page, 'a', 'error');
  assert(JSON.stringify(error.body) === JSON.stringify(body), `spring-error detail ${JSON.stringify(error.body)} vs ${JSON.stringify(body)}`);
  const shown = await page.evaluate(() => document.getElementById('a').shadowRoot.querySelector('.message').textContent);
  assert(shown.includes(body.error.message), `the element shows ${JSON.stringify(shown)}`);
  await page.evaluate(() => document.getElementById('a').setAttribute('h', '0.0016'));
  await waitForEvents(page, 'a', 'ready', 3);
});

step('e. keyboard: Space pauses and plays, the controls are buttons', async () => {
  await page.focus('#a');
  const playing = () => page.evaluate(() => document.getElementById('a').playing);
  assert(await playing(), 'playing at first');
  await page.keyboard.press('Space');
  assert(!(await playing()), 'Space pauses');
  await page.keyboard.press('k');
  assert(await playing(), 'K plays');
  // The button says what a press does; its name changes, so it has no aria-pressed.
  const label = await page.evaluate(() => document.getElementById('a').shadowRoot.querySelector('button.play').textContent);
  assert(label === 'Pause', `the play button says ${JSON.stringify(label)} while playing`);
});

step('f. a long run is fetched in windows ahead of the playhead', async () => {
  const before = trajectoryRequests.length;
  await page.evaluate(() => {
    const a = document.getElementById('a');
    a.setAttribute('periods', '40');
    a.setAttribute('speed', '16');
  });
  await waitForEvents(page, 'a', 'ready', 4);
  const readyAt = Date.now();
  await page.waitForFunction(() => {
    const run = document.getElementById('a').trajectory;
    return run && run.loaded >= 3;
  }, null, { timeout: WAIT_MS, polling: 100 });
  const windows = trajectoryRequests.slice(before).map((r) => new URL(r.url).searchParams);
  const starts = windows.map((w) => Number(w.get('t_start')));
  assert(starts.length >= 3 && starts[0] === 0 && starts.slice(1).every((t) => t > 0), `windows start at ${starts}`);
  const plan = await page.evaluate(() => document.getElementById('a').trajectory.plan.length);
  assert(plan > 3, `a 40-pulsation run is ${plan} window(s)`);
  return `${plan} windows planned, ${starts.length} fetched so far; ready ${readyAt - trajectoryRequests[before].at} ms after the first window was asked for`;
});

step('g. script time per animation frame, 10 000 samples', async () => {
  const stats = await page.evaluate(async () => {
    const a = document.getElementById('a');
    // 250 pendular periods at 40 samples each: a run of 10 000 samples, all loaded.
    const swing = 2 * Math.PI * Math.sqrt(1 / 9.81);
    const period = a.precession.physical.pulsation_period;
    a.setAttribute('periods', String((250 * swing) / period));
    await new Promise((resolve) => a.addEventListener('spring-ready', resolve, { once: true }));
    while (!a.trajectory.complete) {
      await a.trajectory.loadNext();
    }
    const samples = a.trajectory.columns.t.length;
    const times = [];
    const draw = a.draw.bind(a);
    a.draw = () => {
      const t0 = performance.now();
      draw();
      times.push(performance.now() - t0);
    };
    a.setAttribute('speed', '1');
    a.time = 0.9 * a.trajectory.tEnd; // the longest footprint: the worst frames
    await new Promise((resolve) => setTimeout(resolve, 3000));
    delete a.draw;
    times.sort((x, y) => x - y);
    const at = (q) => times[Math.min(times.length - 1, Math.floor(q * times.length))];
    return { samples, frames: times.length, median: at(0.5), p99: at(0.99) };
  });
  assert(stats.frames >= 30, `only ${stats.frames} frames in 3 s`);
  console.log(`measure - element: ${stats.samples} samples, ${stats.frames} frames: script per frame median ${stats.median.toFixed(2)} ms, p99 ${stats.p99.toFixed(2)} ms`);
});

step('h. reduced motion starts paused, drawn', async () => {
  const reduced = await run.context.newPage();
  try {
    await reduced.emulateMedia({ reducedMotion: 'reduce' });
    await reduced.goto(hostOrigin + '/', { waitUntil: 'load' });
    await waitForEvents(reduced, 'b', 'ready', 1);
    const paused = await reduced.evaluate(() => !document.getElementById('b').playing);
    assert(paused, 'with prefers-reduced-motion the element plays');
    // A ready element draws in its next frame.
    await reduced.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const drawn = await drawnPixels(reduced, 'b', 'bloom');
    assert(drawn >= 100, `paused bloom: ${drawn} pixels`);
  } finally {
    await reduced.close();
  }
});

step('i. screenshot of the host page', async () => {
  await page.evaluate(() => document.getElementById('a').setAttribute('periods', '3'));
  await waitForEvents(page, 'a', 'ready', 6);
  await page.waitForTimeout(2500);
  mkdirSync(dirname(SCREENSHOT), { recursive: true });
  await page.screenshot({ path: SCREENSHOT, fullPage: true });
  return SCREENSHOT;
});

step('j. no console errors, no request to any other host', async () => {
  assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join(' | ')}`);
  assert(run.foreign.length === 0, `requests to other hosts: ${run.foreign.join(', ')}`);
});

step('k. the module\'s size', async () => {
  let bytes = 0;
  const names = ['swinging-spring', 'api', 'state', 'draw', 'controls'];
  for (const name of names) {
    // The unversioned URL is a loader of the versioned module: measure that.
    const loader = await fetch(`${BASE_URL}/embed/${name}.js`);
    assert(loader.status === 200, `/embed/${name}.js: ${loader.status}`);
    const target = /from "(\.\/v\/[0-9a-f]+\/[a-z-]+\.js)"/.exec(await loader.text());
    assert(target, `/embed/${name}.js is not a loader of a versioned module`);
    const res = await fetch(new URL(target[1], `${BASE_URL}/embed/`));
    assert(res.status === 200, `${target[1]}: ${res.status}`);
    bytes += (await res.arrayBuffer()).byteLength;
  }
  console.log(`measure - element: ${names.length} modules, ${bytes} bytes uncompressed`);
});

// ---------------------------------------------------------------- run

host = await serveHostPage(hostPage);
hostOrigin = `http://127.0.0.1:${host.address().port}`;
await run.start({
  origins: [new URL(BASE_URL).origin, hostOrigin],
  viewport: { width: 1100, height: 900 },
  cleanup: () => host.close(),
});
