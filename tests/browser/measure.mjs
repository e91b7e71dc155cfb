// Measures what a user waits for: click on Run to every first-view plot drawn, in headless
// Chromium against the real server on loopback, and the bytes transferred meanwhile (as
// Chromium counts them: headers and encoded bodies). Also the database growth per run.
// Prints a JSON line per scenario; timings are reported, never asserted.
//
//   cargo build --release -p rattle-server
//   RATTLE_BIN=target/release/rattle node tests/browser/measure.mjs [repeats]
//
// TIMELINE=1 prints each response's time after the click; PROFILE=1 the page's main-thread
// time by function.
//
// (after `npm ci` in web/ and tests/browser/, as tests/browser/run.sh does).

import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, statSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, '../..');
const BIN = process.env.RATTLE_BIN ?? join(root, 'target/release/rattle');
const repeats = Number(process.argv[2] ?? 3);
const tmp = mkdtempSync(join(tmpdir(), 'rattle-measure-'));
const data = join(tmp, 'data');

const server = spawn(BIN, ['serve', '--addr', '127.0.0.1:0', '--data-dir', data, '--web-dir', join(root, 'web')], { stdio: ['ignore', 'pipe', 'inherit'], env: { ...process.env, RUST_LOG: 'warn' } });
const base = await new Promise((ok, fail) => {
  let buf = '';
  server.stdout.on('data', (c) => { buf += c; const m = buf.match(/listening on (http:\/\/\S+)/); if (m) ok(m[1]); });
  server.on('exit', (code) => fail(new Error(`server exited ${code}`)));
});

function sizeOf(path) {
  let total = 0;
  for (const entry of readdirSync(path, { withFileTypes: true })) {
    const p = join(path, entry.name);
    total += entry.isDirectory() ? sizeOf(p) : statSync(p).size;
  }
  return total;
}
const dbBytes = () => readdirSync(data).filter((f) => f.startsWith('rattle.db')).reduce((s, f) => s + statSync(join(data, f)).size, 0);

const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });

async function scenario(label, duration, name) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready="true"]');
  if (duration !== 1) await page.locator('[data-path="simulation.duration_s"]').fill(String(duration));
  // a distinct configuration every time, so that nothing is reused
  await page.evaluate((n) => { const ed = document.getElementById('json-editor'); const c = JSON.parse(ed.value); c.name = n; ed.value = JSON.stringify(c); document.getElementById('json-apply').click(); }, name);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.enable');
  let bytes = 0, requests = 0;
  cdp.on('Network.loadingFinished', (e) => { bytes += e.encodedDataLength; requests++; });
  const db0 = dbBytes();
  const timeline = [];
  page.on('response', (r) => timeline.push(`${Date.now() - t0} ${new URL(r.url()).pathname.replace(/^\/api\/v1\/simulations\/[0-9a-f]{32}/, '…')}`));
  if (process.env.PROFILE) {
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
    await cdp.send('Profiler.start');
  }
  await page.evaluate(() => document.getElementById('run-button').addEventListener('click', () => { window.clickedAt = performance.now(); }, { once: true, capture: true }));
  const t0 = Date.now();
  await page.click('#run-button');
  await page.waitForSelector('#result-view[data-first-view-ms]', { timeout: 300_000 });
  await page.waitForSelector('#spectrum-plot canvas');
  await page.waitForSelector('#tf-canvas[data-cells]');
  const ms = Date.now() - t0;
  const id = await page.evaluate(() => document.body.dataset.resultId);
  const job = await (await context.request.get(`${base}/api/v1/simulations/${id}`)).json();
  const computeMs = new Date(job.finished_at) - new Date(job.started_at);
  const page_ms = await page.evaluate(() => ({ click_to_first_view: Math.round(Number(document.getElementById('result-view').dataset.firstViewAt) - window.clickedAt), first_view: Number(document.getElementById('result-view').dataset.firstViewMs), render: Number(document.getElementById('result-view').dataset.renderMs), fetch: Number(document.getElementById('history-plot').dataset.fetchMs) }));
  const out = { label, click_to_plots_ms: ms, page_ms, compute_ms: computeMs, transferred_bytes: bytes, requests, db_growth_bytes: dbBytes() - db0, files_bytes: sizeOf(join(data, 'artifacts', id)) };
  console.log(JSON.stringify(out));
  if (process.env.PROFILE) printProfile((await cdp.send('Profiler.stop')).profile);
  if (process.env.TIMELINE) console.log(timeline.filter((l) => !l.endsWith('…') || true).join('\n'));
  await context.close();
  return out;
}

// PROFILE=1: the page's main-thread time from the click to the plots, by function (self
// time, the 25 largest), from the V8 sampling profiler.
function printProfile(profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  const dt = profile.timeDeltas;
  profile.samples.forEach((id, i) => {
    const f = byId.get(id).callFrame;
    const key = `${f.functionName || '(anonymous)'} ${f.url.split('/').pop()}:${f.lineNumber + 1}`;
    self.set(key, (self.get(key) ?? 0) + (dt[i + 1] ?? 0) / 1000);
  });
  if (process.env.PROFILE_STACK) {
    const parent = new Map();
    for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
    const stacks = new Map();
    profile.samples.forEach((id, i) => {
      if (byId.get(id).callFrame.functionName !== process.env.PROFILE_STACK) return;
      const chain = [];
      for (let p = parent.get(id); p && chain.length < 6; p = parent.get(p)) chain.push(`${byId.get(p).callFrame.functionName}:${byId.get(p).callFrame.lineNumber + 1}`);
      const key = chain.join(' < ');
      stacks.set(key, (stacks.get(key) ?? 0) + (dt[i + 1] ?? 0) / 1000);
    });
    for (const [k, ms] of stacks) console.log(`  ${process.env.PROFILE_STACK} ${ms.toFixed(1)} ms from ${k}`);
  }
  const total = [...self.values()].reduce((a, b) => a + b, 0);
  console.log(`profile: ${total.toFixed(0)} ms sampled`);
  for (const [k, ms] of [...self].sort((a, b) => b[1] - a[1]).slice(0, 25)) console.log(`  ${ms.toFixed(1).padStart(7)} ms  ${k}`);
}

const results = [];
for (let i = 0; i < repeats; i++) {
  results.push(await scenario('reference 1 s', 1, `measure ref ${i} ${Date.now()}`));
  results.push(await scenario('5 s run', 5, `measure 5s ${i} ${Date.now()}`));
}
await browser.close();
server.kill('SIGTERM');
await new Promise((r) => server.on('exit', r));
rmSync(tmp, { recursive: true, force: true });
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (const label of ['reference 1 s', '5 s run']) {
  const rs = results.filter((r) => r.label === label);
  console.log(`${label}: click to plots median ${median(rs.map((r) => r.click_to_plots_ms))} ms (of ${rs.map((r) => r.click_to_plots_ms).join(', ')}), compute ${median(rs.map((r) => r.compute_ms))} ms, transferred ${median(rs.map((r) => r.transferred_bytes))} B, db growth ${median(rs.map((r) => r.db_growth_bytes))} B, files ${median(rs.map((r) => r.files_bytes))} B`);
}
