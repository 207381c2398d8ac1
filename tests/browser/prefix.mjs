// Headless-Chromium test of the service mounted under a path prefix: a proxy
// (scripts/proxy_test.sh's nginx) maps `/spring/` to the service's `/`.
//
//     BASE_URL=http://127.0.0.1:PROXY HOST_PORT=PORT[,PORT...] node tests/browser/prefix.mjs
//
// The teaching page at `/spring/`, and `<swinging-spring>` on a page of
// another origin (served here on the first port of HOST_PORT that is free,
// each an origin the service's `--cors-origins` allows; any free port
// without HOST_PORT) loading `/spring/embed/swinging-spring.js` without
// `api-base`: every request they make to the proxy stays under `/spring/`,
// and the element shows the API's precession; the API documentation at
// `/spring/docs/` reads the document at `/spring/openapi.json`.

import { BASE_URL, Failure, Run, api, assert, serveHostPage } from './harness.mjs';

const WAIT_MS = 30_000;
const PREFIX = '/spring/';
const HOST_PORTS = (process.env.HOST_PORT || '0').split(',').map(Number);
const INVARIANTS = 'n="0.1" j="0.03" h="0.0016"';

const run = new Run('prefix', WAIT_MS);
const proxyOrigin = new URL(BASE_URL).origin;
let hostOrigin;

/** Paths the page asked of the proxy. */
function recorder(page) {
  const paths = [];
  page.on('request', (r) => {
    const url = new URL(r.url());
    if (url.origin === proxyOrigin) paths.push(url.pathname);
  });
  return paths;
}

function staysUnderPrefix(paths) {
  const outside = paths.filter((p) => !p.startsWith(PREFIX));
  assert(outside.length === 0, `requests outside ${PREFIX}: ${outside.join(', ')}`);
  for (const endpoint of ['precession', 'trajectory']) {
    assert(paths.includes(PREFIX + endpoint), `no request of ${PREFIX}${endpoint}: ${paths.join(', ')}`);
  }
}

const errors = [];
function watch(page) {
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
}

run.step('a. the teaching page at /spring/ calls the API under /spring/', async () => {
  const page = await run.context.newPage();
  watch(page);
  const paths = recorder(page);
  await page.goto(`${BASE_URL}${PREFIX}`, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.body.dataset.state === 'ready', null, { timeout: WAIT_MS, polling: 50 });
  } catch {
    throw new Failure(`the page did not become ready: state ${await page.evaluate(() => document.body.dataset.state)}, requests ${paths.join(', ')}`);
  }
  staysUnderPrefix(paths);
  await page.close();
  return `${paths.length} requests, all under ${PREFIX}`;
});

run.step('b. the element on another origin, loaded from /spring/embed/, calls /spring/', async () => {
  const page = await run.context.newPage();
  watch(page);
  const paths = recorder(page);
  await page.goto(`${hostOrigin}/`, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.getElementById('s').dataset.state === 'ready', null, { timeout: WAIT_MS, polling: 50 });
  } catch {
    const state = await page.evaluate(() => document.getElementById('s').dataset.state);
    throw new Failure(`the element did not become ready: state ${state}, requests ${paths.join(', ')}`);
  }
  staysUnderPrefix(paths);
  const { status, body } = await api(`${PREFIX}precession?n=0.1&j=0.03&h=0.0016&g=9.81&length=1`, WAIT_MS);
  assert(status === 200, `GET ${PREFIX}precession: ${status}`);
  const shown = await page.evaluate(() => Number(document.getElementById('s').shadowRoot.querySelector('output.precession').dataset.value));
  assert(Math.abs(shown - body.exact.deg) <= 1e-9, `the element shows ${shown}, the API ${body.exact.deg}`);
  const base = await page.evaluate(() => document.getElementById('s').apiBase);
  assert(base === `${BASE_URL}${PREFIX}`, `apiBase ${base}`);
  await page.close();
  return `apiBase ${base}`;
});

run.step('c. the API documentation at /spring/docs/ reads /spring/openapi.json', async () => {
  const page = await run.context.newPage();
  watch(page);
  const paths = recorder(page);
  await page.goto(`${BASE_URL}${PREFIX}docs/`, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.querySelectorAll('.opblock').length >= 10, null, { timeout: WAIT_MS, polling: 100 });
  } catch {
    throw new Failure(`Swagger UI shows no operations; requests ${paths.join(', ')}`);
  }
  const outside = paths.filter((p) => !p.startsWith(PREFIX));
  assert(outside.length === 0, `requests outside ${PREFIX}: ${outside.join(', ')}`);
  assert(paths.includes(`${PREFIX}openapi.json`), `no request of ${PREFIX}openapi.json: ${paths.join(', ')}`);
  const operations = await page.evaluate(() => document.querySelectorAll('.opblock').length);
  await page.close();
  return `${operations} operations shown`;
});

run.step('d. no console errors, no request to any other host', async () => {
  assert(errors.length === 0, `console errors: ${errors.join(' | ')}`);
  assert(run.foreign.length === 0, `requests to other hosts: ${run.foreign.join(', ')}`);
}, { independent: true });

const hostPage = () => `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>Prefix</title>
<script type="module" src="${BASE_URL}${PREFIX}embed/swinging-spring.js"></script></head>
<body><swinging-spring id="s" ${INVARIANTS}></swinging-spring></body></html>`;
// The ports were chosen before this process could bind them: one may have
// been taken since.
let host;
for (const port of HOST_PORTS) {
  try {
    host = await serveHostPage(hostPage, port);
    break;
  } catch (e) {
    if (e.code !== 'EADDRINUSE') throw e;
    console.log(`prefix: the host page's port ${port} is taken; trying the next one of HOST_PORT`);
  }
}
if (!host) {
  console.log(`FAIL - the host page: every port of HOST_PORT (${HOST_PORTS.join(', ')}) is taken`);
  process.exit(1);
}
hostOrigin = `http://127.0.0.1:${host.address().port}`;
await run.start({
  origins: [proxyOrigin, hostOrigin],
  viewport: { width: 1100, height: 900 },
  cleanup: () => host.close(),
});
