// Shared by the browser tests: starting the real server (`rattle serve` on port 0 with a
// temporary SQLite database, serving web/), launching Debian's headless Chromium through
// playwright-core, and pages that collect every page error and failed request.
//
// RATTLE_BIN overrides the binary (default target/debug/rattle). CHROMIUM overrides the
// browser (default Debian's `chromium-headless-shell`: Chromium's own headless build, the
// same Blink and V8 without the desktop browser's interface, at about 60 % of the full
// browser's CPU time for these tests, docs/performance.md "Test time"; CHROMIUM=/usr/bin/chromium
// runs them in the full browser).

import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';

export const here = dirname(fileURLToPath(import.meta.url));
export const root = resolve(here, '../..');
export const artifacts = join(here, 'artifacts');
// (a relative RATTLE_BIN is taken from the directory node runs in, not the server's cwd)
const BIN = process.env.RATTLE_BIN ? resolve(process.env.RATTLE_BIN) : join(root, 'target/debug/rattle');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium-headless-shell';
const ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

/**
 * Starts a server; resolves with {base, stop, log}. `args`: extra flags of `rattle serve`
 * (for example `['--api-tokens', 'secret']`).
 */
export function startServer(args = []) {
  const tmp = mkdtempSync(join(tmpdir(), 'rattle-browser-'));
  const log = [];
  const argv = ['serve', '--addr', '127.0.0.1:0', '--database', `sqlite://${join(tmp, 'rattle.db')}`, '--web-dir', join(root, 'web'), ...args];
  if (!existsSync(BIN)) throw new Error(`${BIN} is missing: build it with cargo build -p rattle-server --bin rattle`);
  const server = spawn(BIN, argv, { cwd: root, stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, RUST_LOG: process.env.RUST_LOG ?? 'info' } });
  const stop = async () => {
    if (server.exitCode === null) {
      server.removeAllListeners('exit');
      server.kill('SIGTERM');
      // (the timer is cleared on exit: a pending timer would keep the test file's process
      // alive for its whole 5 s after the last test)
      await new Promise((r) => {
        const timer = setTimeout(r, 5000);
        server.on('exit', () => { clearTimeout(timer); r(); });
      });
    }
    rmSync(tmp, { recursive: true, force: true });
  };
  return new Promise((resolveAddr, reject) => {
    const timer = setTimeout(() => reject(new Error(`server printed no address in 60 s:\n${log.join('')}`)), 60_000);
    let buffer = '';
    server.stdout.on('data', (chunk) => {
      buffer += chunk;
      log.push(String(chunk));
      const m = buffer.match(/rattle listening on (http:\/\/\S+)/);
      if (m) { clearTimeout(timer); resolveAddr({ base: m[1].replace(/\/$/, ''), stop, log }); }
    });
    server.stderr.on('data', (chunk) => log.push(String(chunk)));
    server.on('exit', (code) => { clearTimeout(timer); reject(new Error(`server exited with ${code}:\n${log.join('')}`)); });
  });
}

/** Launches headless Chromium (a fresh temporary profile every time). */
export async function launchBrowser() {
  mkdirSync(artifacts, { recursive: true });
  return chromium.launch({ executablePath: CHROMIUM, args: ARGS });
}

/**
 * A new context and page that collect any page error, failed request or console error in
 * `problems`; `expectedStatus` lists the HTTP statuses the test provokes (the browser logs
 * every 4xx/5xx answer as a console error); `bypassCSP` lets a test inject a script (axe-core)
 * that the page's Content-Security-Policy would refuse.
 */
export async function openPage(browser, { viewport = { width: 1440, height: 900 }, expectedStatus = [422, 501], context: existing, bypassCSP = false } = {}) {
  const context = existing ?? await browser.newContext({ viewport, bypassCSP });
  const page = await context.newPage();
  const problems = [];
  const provoked = new RegExp(`status of (${expectedStatus.join('|')})`);
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('console', (msg) => { if (msg.type() === 'error' && !provoked.test(msg.text())) problems.push(`console: ${msg.text()}`); });
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  return { context, page, problems };
}

/** The input bound to a configuration field path. */
export const field = (page, path) => page.locator(`[data-path="${path}"]`);

/** Opens the page and waits until the reference gearbox is in the form. */
export async function ready(page, url) {
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
}

/** Resolves with the answer to the next POST /api/v1/simulations. */
export const nextSubmission = (page) => page.waitForResponse((r) => r.url().endsWith('/api/v1/simulations') && r.request().method() === 'POST');

/**
 * Registers the test file's before/after hooks: one server per argument list (default one
 * plain server) and the browser. Returns {servers, server, browser}, filled in before the
 * first test runs.
 */
export function withServers(...argLists) {
  const lists = argLists.length ? argLists : [[]];
  const ctx = { servers: [], server: null, browser: null };
  before(async () => {
    ctx.servers = await Promise.all(lists.map((args) => startServer(args)));
    [ctx.server] = ctx.servers;
    ctx.browser = await launchBrowser();
  });
  after(async () => {
    await ctx.browser?.close();
    await Promise.all(ctx.servers.map((s) => s.stop()));
  });
  return ctx;
}
