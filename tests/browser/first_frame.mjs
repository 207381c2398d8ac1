// Time from pressing Compute on the page at `/` to its first frame of the new
// motion, in headless Chromium (for BENCHMARKS.md; not a test).
//
//     BASE_URL=http://127.0.0.1:8080 [RUNS=11] [CHROMIUM=/usr/bin/chromium] \
//         node tests/browser/first_frame.mjs
//
// The page marks each motion it has loaded and drawn by incrementing
// `body[data-trajectories]`; each run sets a new `j` (0.03 + k·1e-5, so that
// nothing comes from the browser's cache), presses #compute and waits for it.
// Prints the median, the fastest and the slowest, and the API requests of one
// Compute.

import { chromium } from 'playwright-core';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { BASE_URL, CHROMIUM } from './harness.mjs';

const RUNS = Number(process.env.RUNS || 11);
const dir = mkdtempSync(join(tmpdir(), 'first-frame-'));

const context = await chromium.launchPersistentContext(dir, {
  executablePath: CHROMIUM,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'],
  viewport: { width: 1280, height: 900 },
});
try {
  const page = await context.newPage();
  const requests = [];
  page.on('request', (r) => {
    const path = new URL(r.url()).pathname;
    if (!/^\/(page|embed)\/|^\/$/.test(path)) requests.push(`${r.method()} ${path}`);
  });
  await page.goto(BASE_URL + '/', { waitUntil: 'load' });
  await page.waitForFunction(() => Number(document.body.dataset.trajectories) >= 1, null, { timeout: 30_000 });
  const times = [];
  let calls = [];
  for (let k = 0; k < RUNS; k++) {
    const before = await page.evaluate(() => Number(document.body.dataset.trajectories));
    requests.length = 0;
    // A new j each run, so that no answer comes from the browser's cache.
    await page.fill('#j', String(0.03 + 1e-5 * (k + 1)));
    const started = Date.now();
    await page.click('#compute');
    await page.waitForFunction((n) => Number(document.body.dataset.trajectories) > n, before, { timeout: 30_000, polling: 5 });
    times.push(Date.now() - started);
    if (k === 0) calls = [...requests];
  }
  const first = times[0];
  times.sort((a, b) => a - b);
  console.log(`first frame after Compute: median ${times[Math.floor(RUNS / 2)]} ms, fastest ${times[0]} ms, slowest ${times[RUNS - 1]} ms (${RUNS} runs, the first ${first} ms)`);
  console.log(`API requests of one Compute: ${calls.length} (${calls.join(', ')})`);
} finally {
  await context.close();
  rmSync(dir, { recursive: true, force: true });
}
