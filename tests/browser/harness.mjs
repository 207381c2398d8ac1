// What the browser tests share: the service's address, the browser, assertions,
// a JSON GET of the API, and a runner of named steps in one headless-Chromium
// profile that refuses (and records) every request outside the allowed origins.
//
// A test script makes a `Run`, adds its steps, and awaits `run.start(...)`:
// each step prints `ok - ...` (or `FAIL - ...`; after a failure only the
// steps marked `independent` still run, the others print `skip - ...`), and
// the script exits with `NAME: N passed, N failed` and a non-zero status if
// any step failed.

import { chromium } from 'playwright-core';
import { createServer } from 'node:http';
import { mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const BASE_URL = (process.env.BASE_URL || 'http://127.0.0.1:8080').replace(/\/+$/, '');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** A failed check (reported by its message, without a stack). */
export class Failure extends Error {}

export function assert(cond, message) {
  if (!cond) throw new Failure(message);
}

/** GET `path` from the service with Node's fetch: {status, body}, the body JSON. */
export async function api(path, waitMs) {
  const res = await fetch(BASE_URL + path, { signal: AbortSignal.timeout(waitMs) });
  const text = await res.text();
  try {
    return { status: res.status, body: JSON.parse(text) };
  } catch {
    throw new Failure(`GET ${path}: ${res.status}, body is not JSON: ${text.slice(0, 200)}`);
  }
}

/**
 * Serve a host page (`html()` at `/`, a 404 elsewhere) on loopback `port`
 * (0: a free one): an origin other than the service's. Resolves to the server;
 * rejects with the listen error (`code` EADDRINUSE when the port is taken).
 */
export function serveHostPage(html, port = 0) {
  return new Promise((resolve, reject) => {
    const server = createServer((req, res) => {
      if (req.url === '/' || req.url.startsWith('/?')) {
        res.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
        res.end(html());
      } else {
        res.writeHead(404).end();
      }
    });
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve(server));
  });
}

/** Named steps run in order in one browser profile. */
export class Run {
  /**
   * @param {string} name printed in the summary line
   * @param {number} waitMs the bound of every wait (the browser's launch included)
   */
  constructor(name, waitMs) {
    this.name = name;
    this.waitMs = waitMs;
    this.workDir = mkdtempSync(join(tmpdir(), `${name}-`));
    this.steps = [];
    /** Requests refused for leaving the allowed origins. */
    this.foreign = [];
    /** The browser context, once started. */
    this.context = null;
  }

  /** A step; `independent` ones still run after an earlier step failed. */
  step(name, fn, { independent = false } = {}) {
    this.steps.push({ name, fn, independent });
  }

  /**
   * Launch Chromium, run the steps, close everything and exit.
   * @param {{origins: string[], viewport: {width: number, height: number}, cleanup?: () => void,
   *   contextOptions?: object, setup?: (context: object) => Promise<void>}} options
   *   the origins the pages may reach (data:, blob: and about: always), the
   *   viewport, what else to stop at the end, more options of the browser
   *   context (e.g. `hasTouch` for taps) and what to do with it before the
   *   steps (e.g. an init script)
   */
  async start({ origins, viewport, cleanup = () => {}, contextOptions = {}, setup = async () => {} }) {
    const userDataDir = join(this.workDir, 'profile');
    mkdirSync(userDataDir);
    let passed = 0;
    let failed = 0;
    let skipped = 0;
    try {
      this.context = await chromium.launchPersistentContext(userDataDir, {
        executablePath: CHROMIUM,
        headless: true,
        args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
          '--disable-component-update', '--disable-sync', '--no-first-run'],
        viewport,
        timeout: this.waitMs,
        ...contextOptions,
      });
      const allowed = new Set(origins);
      await this.context.route('**/*', (route) => {
        const url = route.request().url();
        if (/^(data|blob|about):/.test(url) || allowed.has(new URL(url).origin)) return route.continue();
        this.foreign.push(url);
        return route.abort();
      });
      await setup(this.context);
      let broken = false;
      for (const s of this.steps) {
        if (broken && !s.independent) {
          console.log(`skip - ${s.name} (an earlier step failed)`);
          skipped++;
          continue;
        }
        try {
          const detail = await s.fn();
          console.log(`ok - ${s.name}${detail ? ': ' + detail : ''}`);
          passed++;
        } catch (e) {
          console.log(`FAIL - ${s.name}: ${e instanceof Failure ? e.message : (e && e.stack) || e}`);
          failed++;
          broken = true;
        }
      }
    } catch (e) {
      console.log(`FAIL - could not run the browser (${CHROMIUM}): ${(e && e.stack) || e}`);
      failed++;
    } finally {
      if (this.context) await this.context.close().catch(() => {});
      cleanup();
      rmSync(userDataDir, { recursive: true, force: true });
    }
    console.log(`${this.name}: ${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ''}`);
    process.exit(failed ? 1 : 0);
  }
}
