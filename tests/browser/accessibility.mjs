// Headless-Chromium test of the accessibility of the teaching page at `/` and
// of <swinging-spring> on a page of another origin, and of how they rest when
// nobody watches.
//
//     BASE_URL=http://127.0.0.1:8080 [NARROW_SCREENSHOT=docs/narrow.png] [CHROMIUM=/usr/bin/chromium] \
//         node tests/browser/accessibility.mjs
//
// - axe-core (WCAG 2.0/2.1 A and AA, 2.2 AA rules) finds no violation on `/`
//   and on the host page, each at 1280 and 360 px wide, once the elements are
//   ready (a violation is printed in full);
// - the play/pause button is always there and works by click and by tap; each
//   element has its own name, with its Δφ; the canvases' descriptions follow
//   playing and paused; a change to prefers-reduced-motion pauses (and its
//   end plays again what it paused); aria-keyshortcuts; an unreachable
//   api-base gives an error whose `field` is null;
// - no requestAnimationFrame callback in 1 s while every element is paused,
//   while the only playing one is scrolled out of view, and while the page is
//   hidden, and frames again once it is seen; the main thread's busy time
//   (CDP TaskDuration) paused and playing is printed (`measure -` lines);
// - at 360 px the element's views stack, the page's time plots keep 140 px,
//   every control is at least 24 × 24 px; a full-page screenshot is taken;
//   at 320 px `/` does not scroll sideways.
//
// Each step prints `ok - ...`; the run ends with `accessibility: N passed,
// N failed` and exits non-zero if any step failed. Every wait is bounded.

import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { AxeBuilder } from '@axe-core/playwright';
import { BASE_URL, Failure, Run, assert, serveHostPage } from './harness.mjs';

const WAIT_MS = 30_000;
const TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'wcag22aa'];
/** Nothing listens there: the element's fetch is refused, as for a service that is down. */
const UNREACHABLE = 'http://127.0.0.1:9';

const run = new Run('accessibility', WAIT_MS);
const NARROW_SCREENSHOT = process.env.NARROW_SCREENSHOT || join(run.workDir, 'narrow.png');
const HOST_NARROW_SCREENSHOT = process.env.HOST_NARROW_SCREENSHOT || join(run.workDir, 'host-narrow.png');

/** Elements that compute (the unreachable one only fails). */
const SPRINGS = ['a', 'b', 'c', 'far'];

/** The host page: several elements, one far below the fold, one whose service is down. */
function hostPage() {
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Springs on a page of another origin</title>
<script type="module" src="${BASE_URL}/embed/swinging-spring.js"></script>
<style>
  body { font: 16px system-ui, sans-serif; margin: 16px; color: #1d2330; background: #fff; }
  swinging-spring { margin-bottom: 24px; }
  #b { --swinging-spring-bob: #b0004f; --swinging-spring-trace: #00796b; max-width: 560px; }
  .spacer { height: 2400px; }
</style></head>
<body>
<main>
<h1>Swinging springs</h1>
<swinging-spring id="a" n="0.1" j="0.03" h="0.0016" controls></swinging-spring>
<swinging-spring id="b" x="0.05" y="0" z="0.03" vx="0" vy="0.1" vz="0" g="9.81" length="1" model="full" periods="1"></swinging-spring>
<swinging-spring id="c" n="0.1" j="0.05" h="0.0008"></swinging-spring>
<swinging-spring id="u" n="0.1" j="0.03" h="0.0016" api-base="${UNREACHABLE}/"></swinging-spring>
<div class="spacer"></div>
<h2>Further down</h2>
<swinging-spring id="far" n="0.08" j="0.02" h="0.001" controls></swinging-spring>
</main>
<script type="module">
  window.springEvents = [];
  for (const element of document.querySelectorAll('swinging-spring')) {
    element.addEventListener('spring-ready', () => window.springEvents.push({ id: element.id, type: 'ready' }));
    element.addEventListener('spring-error', (event) => window.springEvents.push({ id: element.id, type: 'error', body: event.detail }));
  }
</script>
</body></html>`;
}

// ---------------------------------------------------------------- helpers

/** Counts the requestAnimationFrame callbacks that run (installed before any script of the page). */
function countFrames() {
  const original = window.requestAnimationFrame.bind(window);
  window.__frames = 0;
  window.requestAnimationFrame = (callback) => original((t) => {
    window.__frames += 1;
    callback(t);
  });
}

async function waitFor(page, what, fn, arg) {
  try {
    await page.waitForFunction(fn, arg, { timeout: WAIT_MS, polling: 50 });
  } catch (e) {
    if (!/Timeout/i.test(String(e && e.message))) throw e;
    const log = await page.evaluate(() => JSON.stringify(window.springEvents ?? document.body.dataset)).catch(() => '?');
    throw new Failure(`timed out after ${WAIT_MS / 1000} s waiting for ${what}; ${log.slice(0, 600)}`);
  }
}

/** The host page at `width`, every element ready (and the unreachable one failed). */
async function openHost(width, height = 800) {
  const page = await run.context.newPage();
  page.setDefaultTimeout(WAIT_MS);
  await page.setViewportSize({ width, height });
  page.on('pageerror', (e) => pageErrors.push(`${page.url()}: ${e.message}`));
  await page.goto(hostOrigin + '/', { waitUntil: 'load' });
  await waitFor(page, 'every element ready, #u failed', (ids) =>
    ids.every((id) => document.getElementById(id).dataset.state === 'ready')
      && document.getElementById('u').dataset.state === 'error', SPRINGS);
  return page;
}

/** `/` at `width`, ready. */
async function openPage(width, height = 800) {
  const page = await run.context.newPage();
  page.setDefaultTimeout(WAIT_MS);
  await page.setViewportSize({ width, height });
  page.on('pageerror', (e) => pageErrors.push(`${page.url()}: ${e.message}`));
  await page.goto(BASE_URL + '/', { waitUntil: 'load' });
  await waitFor(page, '/ ready', () => document.body.dataset.state === 'ready');
  return page;
}

/** axe's violations, each printed in full. */
async function axe(page, label) {
  const results = await new AxeBuilder({ page }).withTags(TAGS).analyze();
  const lines = [];
  for (const v of results.violations) {
    lines.push(`  ${v.id} (${v.impact}): ${v.help} [${v.tags.join(', ')}] ${v.helpUrl}`);
    for (const node of v.nodes) lines.push(`    ${JSON.stringify(node.target)}: ${node.failureSummary.replace(/\n/g, ' ')} | ${node.html.slice(0, 200)}`);
  }
  console.log(`measure - axe ${axeVersion(results)}: ${label}: ${results.violations.length} violations` +
    ` (${results.violations.reduce((n, v) => n + v.nodes.length, 0)} nodes), ${results.passes.length} rules passed`);
  if (lines.length) console.log(lines.join('\n'));
  return results.violations;
}

function axeVersion(results) {
  return results.testEngine ? results.testEngine.version : '?';
}

/** requestAnimationFrame callbacks run during `ms`. */
async function framesDuring(page, ms) {
  const before = await page.evaluate(() => window.__frames);
  await page.waitForTimeout(ms);
  return (await page.evaluate(() => window.__frames)) - before;
}

const isPlaying = (page, id) => page.evaluate((id) => document.getElementById(id).playing, id);

/** Pause or play element `id` through its play/pause button. */
async function setPlaying(page, id, playing) {
  if ((await isPlaying(page, id)) !== playing) await page.locator(`#${id} button.play`).click();
  assert((await isPlaying(page, id)) === playing, `#${id} did not ${playing ? 'play' : 'pause'} on a click of its button`);
}

/** Main-thread busy time (s of tasks) over `ms`, from CDP Performance.getMetrics. */
async function taskDuration(cdp, page, ms) {
  const read = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  const before = await read();
  await page.waitForTimeout(ms);
  return (await read()) - before;
}

/** Every button, select and radio of the page and of the elements' shadow roots smaller than 24 × 24 px. */
async function smallTargets(page) {
  return page.evaluate(() => {
    const out = [];
    const roots = [document, ...[...document.querySelectorAll('swinging-spring')].map((e) => e.shadowRoot)];
    for (const root of roots) {
      for (const e of root.querySelectorAll('button, select, input[type=radio], input[type=text]')) {
        // A radio's target is its whole label.
        const target = e.type === 'radio' && e.closest('label') ? e.closest('label') : e;
        const r = target.getBoundingClientRect();
        if (r.width === 0 && r.height === 0) continue; // hidden
        if (r.width < 24 || r.height < 24) out.push(`${target.tagName.toLowerCase()}.${target.className || target.id} ${r.width.toFixed(0)}x${r.height.toFixed(0)}`);
      }
    }
    return out;
  });
}

// ---------------------------------------------------------------- steps

const step = (name, fn, options) => run.step(name, fn, options);
const pageErrors = [];
let host;
let hostOrigin;
let wide; // the host page at 1280 px

step('a. axe: no violation on the host page at 1280 px, every element ready', async () => {
  wide = await openHost(1280);
  const violations = await axe(wide, 'host page 1280 px');
  assert(violations.length === 0, `${violations.length} violations: ${violations.map((v) => v.id).join(', ')} (printed above)`);
}, { independent: true });

step('b. axe: no violation on the host page at 360 px', async () => {
  const page = await openHost(360);
  try {
    const violations = await axe(page, 'host page 360 px');
    assert(violations.length === 0, `${violations.length} violations: ${violations.map((v) => v.id).join(', ')} (printed above)`);
  } finally {
    await page.close();
  }
}, { independent: true });

step('c. axe: no violation on / at 1280 px and at 360 px', async () => {
  const found = [];
  for (const width of [1280, 360]) {
    const page = await openPage(width);
    try {
      const violations = await axe(page, `/ ${width} px`);
      if (violations.length) found.push(`${width} px: ${violations.map((v) => v.id).join(', ')}`);
    } finally {
      await page.close();
    }
  }
  assert(found.length === 0, `violations (printed above): ${found.join('; ')}`);
}, { independent: true });

step('d. each element has its own name, with its Δφ; aria-keyshortcuts and the keys are shown', async () => {
  const names = await wide.evaluate((ids) => ids.map((id) => {
    const e = document.getElementById(id);
    const deg = Number(e.shadowRoot.querySelector('output.precession').dataset.value);
    return { id, name: e.getAttribute('aria-label'), role: e.getAttribute('role'), deg,
      keys: e.getAttribute('aria-keyshortcuts'), hint: e.shadowRoot.querySelector('.keys')?.textContent ?? '' };
  }), SPRINGS);
  const distinct = new Set(names.map((n) => n.name));
  assert(distinct.size === names.length, `names are not distinct: ${JSON.stringify(names.map((n) => n.name))}`);
  for (const n of names) {
    assert(n.role === 'group', `#${n.id} has role ${n.role}`);
    assert(n.name.includes(`Δφ ${n.deg.toFixed(1)}°`), `#${n.id} is named ${JSON.stringify(n.name)}, without its Δφ ${n.deg.toFixed(1)}°`);
    // The name as the accessibility tree computes it (Playwright's role query).
    const count = await wide.getByRole('group', { name: n.name, exact: true }).count();
    assert(count === 1, `getByRole(group, ${JSON.stringify(n.name)}) finds ${count} elements`);
    assert(n.keys && /Space/.test(n.keys) && /\bR\b/.test(n.keys), `#${n.id} aria-keyshortcuts=${JSON.stringify(n.keys)}`);
    assert(/Space/.test(n.hint) && /R restarts/.test(n.hint), `#${n.id} shows no keys: ${JSON.stringify(n.hint)}`);
  }
  const readout = await wide.evaluate(() => document.getElementById('a').shadowRoot.querySelector('output.precession').textContent);
  assert(/^Precession per pulsation: -?\d+\.\d{6}°$/.test(readout), `#a's live readout says ${JSON.stringify(readout)}`);
  return names.map((n) => `#${n.id} "${n.name}"`).join('; ');
});

step('d2. a name the page gives stays, whatever the state', async () => {
  const name = await wide.evaluate(async () => {
    const c = document.getElementById('c');
    c.setAttribute('aria-label', 'The second spring');
    c.setPlaying(false);
    c.setPlaying(true);
    return c.getAttribute('aria-label');
  });
  assert(name === 'The second spring', `#c is named ${JSON.stringify(name)} after the page named it and it paused and played`);
});

step('e. play/pause by click and by tap, also without controls; the descriptions follow', async () => {
  const labels = (id) => wide.evaluate((id) => {
    const root = document.getElementById(id).shadowRoot;
    return [root.querySelector('canvas.spring').getAttribute('aria-label'), root.querySelector('canvas.bloom').getAttribute('aria-label'),
      document.getElementById(id).getAttribute('aria-label')];
  }, id);
  const out = [];
  for (const id of ['a', 'b']) {
    const button = wide.locator(`#${id} button.play`);
    const box = await button.boundingBox();
    assert(box && box.width >= 24 && box.height >= 24, `#${id} button.play is ${box && `${box.width}x${box.height}`}`);
    assert(await isPlaying(wide, id), `#${id} is not playing at first`);
    const playing = await labels(id);
    await button.click();
    assert(!(await isPlaying(wide, id)), `a click on #${id}'s play button does not pause`);
    assert((await button.textContent()) === 'Play', `#${id}'s button says ${await button.textContent()} while paused`);
    const paused = await labels(id);
    assert(playing[0] !== paused[0] && playing[1] !== paused[1], `#${id}'s canvas labels do not change when paused: ${JSON.stringify(paused)}`);
    assert(/paused/.test(paused[0]) && /paused/.test(paused[2]) && /playing/.test(playing[2]), `#${id} labels: ${JSON.stringify([playing, paused])}`);
    await button.tap();
    assert(await isPlaying(wide, id), `a tap on #${id}'s play button does not play`);
    assert((await button.textContent()) === 'Pause', `#${id}'s button says ${await button.textContent()} while playing`);
    out.push(`#${id} ${box.width.toFixed(0)}x${box.height.toFixed(0)}: "${paused[1]}"`);
  }
  const hasControls = await wide.evaluate(() => [!document.getElementById('a').shadowRoot.querySelector('.controls').hidden,
    !document.getElementById('b').shadowRoot.querySelector('.controls').hidden]);
  assert(hasControls[0] && !hasControls[1], `restart and speed shown: #a ${hasControls[0]}, #b ${hasControls[1]}`);
  return out.join('; ');
});

step('f. prefers-reduced-motion turned on pauses every element; turned off plays again what it paused', async () => {
  await setPlaying(wide, 'c', false); // the user pauses #c: the preference's end must not play it
  await wide.emulateMedia({ reducedMotion: 'reduce' });
  await waitFor(wide, 'every element paused', (ids) => ids.every((id) => !document.getElementById(id).playing), SPRINGS);
  await wide.emulateMedia({ reducedMotion: 'no-preference' });
  await waitFor(wide, '#a, #b, #far playing again', () => ['a', 'b', 'far'].every((id) => document.getElementById(id).playing));
  assert(!(await isPlaying(wide, 'c')), '#c, paused by the user, plays again when the preference goes');
});

step('g. an unreachable api-base: spring-error with field null', async () => {
  const [event] = await wide.evaluate(() => window.springEvents.filter((e) => e.id === 'u' && e.type === 'error'));
  assert(event, 'no spring-error from #u');
  const error = event.body.error;
  assert(error.code === 'unreachable' && error.field === null && typeof error.message === 'string',
    `#u's error is ${JSON.stringify(event.body)}, expected code "unreachable" and field null`);
  const name = await wide.evaluate(() => document.getElementById('u').getAttribute('aria-label'));
  assert(/error/.test(name), `#u is named ${JSON.stringify(name)}`);
  return JSON.stringify(event.body);
});

step('h. idle: no animation frame in 1 s with every element paused', async () => {
  for (const id of SPRINGS) await setPlaying(wide, id, false);
  await wide.waitForTimeout(200); // the frames already asked for
  const frames = await framesDuring(wide, 1000);
  assert(frames === 0, `${frames} requestAnimationFrame callbacks in 1 s with every element paused`);
  // Paused, a change still draws it once: the restart button.
  const before = await wide.evaluate(() => window.__frames);
  await wide.locator('#a button.reset').click();
  await waitFor(wide, 'one frame drawn for the restart', (n) => window.__frames > n, before);
  await wide.waitForTimeout(300);
  const after = await framesDuring(wide, 500);
  assert(after === 0, `${after} frames after the restart's`);
  return 'restart while paused: drawn once';
});

step('i. idle: the only playing element, scrolled out of view, asks for no frame; in view it plays', async () => {
  await setPlaying(wide, 'far', true); // the click scrolls it into view
  await wide.evaluate(() => window.scrollTo(0, 0));
  await wide.waitForTimeout(300);
  const out = await wide.evaluate(() => document.getElementById('far').getBoundingClientRect().top);
  assert(out > 800, `setup: #far is not out of view (top ${out} px)`);
  const frames = await framesDuring(wide, 1000);
  assert(frames === 0, `${frames} requestAnimationFrame callbacks in 1 s; #far plays, out of view`);
  const t0 = await wide.evaluate(() => document.getElementById('far').currentTime);
  await wide.locator('#far').scrollIntoViewIfNeeded();
  const seen = await framesDuring(wide, 1000);
  const t1 = await wide.evaluate(() => document.getElementById('far').currentTime);
  assert(seen > 10 && t1 > t0, `in view: ${seen} frames in 1 s, time ${t0} → ${t1}`);
  return `out of view 0 frames; in view ${seen} frames/s`;
});

step('j. idle: a hidden page asks for no frame; visible again, it plays', async () => {
  // The page is told it is hidden as a browser tells it (visibilitychange with
  // document.visibilityState "hidden"); headless Chromium keeps it visible.
  const setHidden = (page, hidden) => page.evaluate((hidden) => {
    if (hidden) Object.defineProperty(document, 'visibilityState', { value: 'hidden', configurable: true });
    else delete document.visibilityState;
    document.dispatchEvent(new Event('visibilitychange'));
  }, hidden);
  await setHidden(wide, true);
  await wide.waitForTimeout(200);
  const frames = await framesDuring(wide, 1000);
  await setHidden(wide, false);
  assert(frames === 0, `${frames} requestAnimationFrame callbacks in 1 s while hidden`);
  const again = await framesDuring(wide, 1000);
  assert(again > 10, `visible again: ${again} frames in 1 s`);
  return `hidden 0 frames; visible ${again} frames/s`;
});

step('k. measure: main-thread busy time (TaskDuration over 2 s), paused and playing', async () => {
  const cdp = await wide.context().newCDPSession(wide);
  await cdp.send('Performance.enable');
  for (const id of SPRINGS) await setPlaying(wide, id, false);
  await wide.evaluate(() => window.scrollTo(0, 0));
  await wide.waitForTimeout(300);
  const paused = await taskDuration(cdp, wide, 2000);
  await setPlaying(wide, 'a', true);
  await setPlaying(wide, 'b', true);
  await wide.waitForTimeout(300);
  const playing = await taskDuration(cdp, wide, 2000);
  console.log(`measure - host page, 1280 px: main thread busy ${(paused / 2 * 100).toFixed(1)} % with every element paused, ` +
    `${(playing / 2 * 100).toFixed(1)} % with two playing in view (TaskDuration ${Math.round(paused * 1000)} ms and ${Math.round(playing * 1000)} ms in 2 s)`);
  await cdp.detach();
});

step('l. / rests while its spring is paused: no frame of its own (the plots follow the spring)', async () => {
  const page = await openPage(1280);
  try {
    await page.locator('#spring button.play').click();
    assert(!(await isPlaying(page, 'spring')), 'the spring did not pause');
    await page.waitForTimeout(200);
    const frames = await framesDuring(page, 1000);
    assert(frames === 0, `${frames} requestAnimationFrame callbacks in 1 s on / with the spring paused`);
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Performance.enable');
    const paused = await taskDuration(cdp, page, 2000);
    await page.locator('#spring button.play').click();
    const playing = await taskDuration(cdp, page, 2000);
    console.log(`measure - page /, 1280 px: main thread busy ${(paused / 2 * 100).toFixed(1)} % paused, ${(playing / 2 * 100).toFixed(1)} % playing (TaskDuration over 2 s)`);
    await cdp.detach();
  } finally {
    await page.close();
  }
});

step('m. / at 360 px: the views stack, the plots keep 140 px, targets ≥ 24 px, no sideways scroll; screenshot', async () => {
  const page = await openPage(360, 780);
  try {
    // Let the spring play a moment in view, so that the picture shows a bloom.
    await page.locator('#spring').scrollIntoViewIfNeeded();
    await page.waitForTimeout(2500);
    await page.evaluate(() => window.scrollTo(0, 0));
    const layout = await page.evaluate(() => {
      const root = document.getElementById('spring').shadowRoot;
      const s = root.querySelector('canvas.spring').getBoundingClientRect();
      const b = root.querySelector('canvas.bloom').getBoundingClientRect();
      const plots = ['amplitudes-canvas', 'phi-canvas'].map((id) => document.getElementById(id).getBoundingClientRect());
      return { stacked: b.top >= s.bottom - 1, spring: [s.width, s.height], bloom: [b.width, b.height],
        plots: plots.map((r) => [r.width, r.height]), scrollWidth: document.documentElement.scrollWidth };
    });
    assert(layout.stacked, `the spring and the bloom do not stack at 360 px: ${JSON.stringify(layout)}`);
    assert(layout.plots.every(([, h]) => h >= 140), `time plots lower than 140 px: ${JSON.stringify(layout.plots)}`);
    assert(layout.scrollWidth <= 360, `scrolls sideways: scrollWidth ${layout.scrollWidth}`);
    const small = await smallTargets(page);
    assert(small.length === 0, `targets under 24 × 24 px: ${small.join(', ')}`);
    mkdirSync(dirname(NARROW_SCREENSHOT), { recursive: true });
    await page.screenshot({ path: NARROW_SCREENSHOT, fullPage: true });
    const px = (xs) => xs.map((x) => Math.round(x)).join('×');
    return `spring ${px(layout.spring)}, bloom ${px(layout.bloom)}, plots ${layout.plots.map(px).join(', ')}; ${NARROW_SCREENSHOT}`;
  } finally {
    await page.close();
  }
}, { independent: true });

step('m2. / at 320 px (WCAG 1.4.10 reflow): nothing scrolls sideways', async () => {
  const page = await openPage(320, 700);
  try {
    const { scrollWidth, widest } = await page.evaluate(() => {
      let widest = '';
      let right = 0;
      for (const e of document.body.querySelectorAll('*')) {
        const r = e.getBoundingClientRect().right;
        if (r > right) { right = r; widest = `${e.tagName.toLowerCase()}${e.id ? '#' + e.id : ''} (right edge ${Math.round(r)} px)`; }
      }
      return { scrollWidth: document.documentElement.scrollWidth, widest };
    });
    assert(scrollWidth <= 320, `at 320 px the page scrolls sideways: scrollWidth ${scrollWidth}; widest ${widest}`);
    return `scrollWidth ${scrollWidth}`;
  } finally {
    await page.close();
  }
}, { independent: true });

step('n. the host page at 360 px: every element stacks its views, targets ≥ 24 px; screenshot', async () => {
  const page = await openHost(360, 780);
  try {
    const unstacked = await page.evaluate((ids) => ids.filter((id) => {
      const root = document.getElementById(id).shadowRoot;
      return root.querySelector('canvas.bloom').getBoundingClientRect().top < root.querySelector('canvas.spring').getBoundingClientRect().bottom - 1;
    }), SPRINGS);
    assert(unstacked.length === 0, `not stacked at 360 px: ${unstacked.join(', ')}`);
    const small = await smallTargets(page);
    assert(small.length === 0, `targets under 24 × 24 px: ${small.join(', ')}`);
    mkdirSync(dirname(HOST_NARROW_SCREENSHOT), { recursive: true });
    await page.screenshot({ path: HOST_NARROW_SCREENSHOT, fullPage: true });
    return HOST_NARROW_SCREENSHOT;
  } finally {
    await page.close();
  }
}, { independent: true });

step('o. no uncaught script errors', async () => {
  assert(pageErrors.length === 0, `uncaught errors: ${pageErrors.join(' | ')}`);
}, { independent: true });

step('p. no request outside the service, the host page and the unreachable api-base', async () => {
  assert(run.foreign.length === 0, `refused requests: ${[...new Set(run.foreign)].slice(0, 5).join(', ')}`);
}, { independent: true });

// ---------------------------------------------------------------- run

host = await serveHostPage(hostPage);
hostOrigin = `http://127.0.0.1:${host.address().port}`;
await run.start({
  // The unreachable origin is allowed through, so that the element meets a
  // refused connection (not the harness's refusal).
  origins: [new URL(BASE_URL).origin, hostOrigin, UNREACHABLE],
  viewport: { width: 1280, height: 800 },
  contextOptions: { hasTouch: true },
  cleanup: () => host.close(),
  setup: (context) => context.addInitScript(countFrames),
});
