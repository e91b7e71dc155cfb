// What the browser tests share: the real server (`rattle serve` on port 0 with a temporary
// SQLite database, serving web/), headless Chromium, and pages that record every page
// error, failed request and unexpected console error.
//
// RATTLE_BIN overrides the binary (default target/debug/rattle); RATTLE_TEST_SERVER=mock
// runs tests/browser/mock-server.mjs instead (only for working on the page before the
// service exists). CHROMIUM overrides /usr/bin/chromium.

import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const root = resolve(here, '../..');
/** Screenshots of a test run (ignored by git). */
export const artifacts = join(here, 'artifacts');
const BIN = process.env.RATTLE_BIN ?? join(root, 'target/debug/rattle');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

let server, browser, tmp;
const serverLog = [];

/** Starts the server and resolves with the address it prints. */
function startServer() {
  tmp = mkdtempSync(join(tmpdir(), 'rattle-browser-'));
  const [cmd, args] = process.env.RATTLE_TEST_SERVER === 'mock'
    ? [process.execPath, [join(here, 'mock-server.mjs'), '--bin', BIN, '--web', join(root, 'web')]]
    : [BIN, ['serve', '--addr', '127.0.0.1:0', '--database', `sqlite://${join(tmp, 'rattle.db')}`, '--web-dir', join(root, 'web')]];
  if (!existsSync(cmd)) throw new Error(`${cmd} is missing: build it with cargo build -p rattle-server --bin rattle`);
  server = spawn(cmd, args, { cwd: root, stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, RUST_LOG: process.env.RUST_LOG ?? 'info' } });
  return new Promise((resolveAddr, reject) => {
    const timer = setTimeout(() => reject(new Error(`server printed no address in 60 s:\n${serverLog.join('')}`)), 60_000);
    let buffer = '';
    server.stdout.on('data', (chunk) => {
      buffer += chunk;
      serverLog.push(String(chunk));
      const m = buffer.match(/rattle listening on (http:\/\/\S+)/);
      if (m) { clearTimeout(timer); resolveAddr(m[1].replace(/\/$/, '')); }
    });
    server.stderr.on('data', (chunk) => serverLog.push(String(chunk)));
    server.on('exit', (code) => { clearTimeout(timer); reject(new Error(`server exited with ${code}:\n${serverLog.join('')}`)); });
  });
}

/** Starts the server and the browser; resolves with the server's address. */
export async function setUp() {
  mkdirSync(artifacts, { recursive: true });
  const base = await startServer();
  // launch() gives every run a fresh temporary profile (user-data-dir)
  browser = await chromium.launch({ executablePath: CHROMIUM, args: ARGS });
  return base;
}

/** Stops the browser and the server, and removes the temporary database. */
export async function tearDown() {
  await browser?.close();
  if (server && server.exitCode === null) {
    server.removeAllListeners('exit');
    server.kill('SIGTERM');
    await new Promise((r) => { server.on('exit', r); setTimeout(r, 5000); });
  }
  if (tmp) rmSync(tmp, { recursive: true, force: true });
}

/** A new context and page that fail the test on any page error or failed request. */
export async function openPage(viewport = { width: 1440, height: 900 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  // (the browser logs every 4xx/5xx answer; the tests check those they provoke)
  page.on('console', (msg) => { if (msg.type() === 'error' && !/status of (422|501)/.test(msg.text())) problems.push(`console: ${msg.text()}`); });
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  return { context, page, problems };
}

/** The input bound to a configuration field path. */
export const field = (page, path) => page.locator(`[data-path="${path}"]`);
