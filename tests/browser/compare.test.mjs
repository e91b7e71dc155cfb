// Compare and export (issue 13): three short runs with different names compared on one
// page (added by link and from the recent runs, one removed again), the legends named by the
// configurations' names, the rattle view with the three runs overlaid (each run's position
// from its own films), the difference table equal to the API's summaries (absolute and
// %), each plot downloaded as PNG (a valid PNG) and SVG (parses, one path per series), and the
// printable report with the metrics and the plot images.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { withServers, openPage, artifacts, root } from './harness.mjs';
import { fmt } from '../../web/js/dom.js';

const env = withServers();
// Screenshots go to the artifacts; DOCS_SCREENSHOTS=1 writes the docs' pictures (docs/img) instead.
const shots = process.env.DOCS_SCREENSHOTS ? join(root, 'docs/img') : artifacts;
const PNG_MAGIC = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];

/** Submits a configuration through the API and waits for its result summary. */
export async function runToEnd(request, base, config) {
  const job = await (await request.post(`${base}/api/v1/simulations`, { data: config })).json();
  for (let i = 0; i < 3000; i++) {
    const s = await (await request.get(`${base}/api/v1/simulations/${job.id}`)).json();
    if (s.status === 'succeeded') break;
    assert.ok(['queued', 'running'].includes(s.status), `run ended ${s.status}: ${JSON.stringify(s.error)}`);
    await new Promise((r) => setTimeout(r, 100));
  }
  return { id: job.id, result: await (await request.get(`${base}/api/v1/simulations/${job.id}/result`)).json() };
}

/** A 0.2 s run of the reference gearbox named `name`, changed by `edit`. */
export function variant(reference, name, edit = () => {}) {
  const c = structuredClone(reference);
  c.name = name;
  Object.assign(c.simulation, { duration_s: 0.2, discard_s: 0.05 });
  edit(c);
  return c;
}

/** Waits for a download started by clicking `selector`; resolves with its bytes. */
async function downloaded(page, selector) {
  const [file] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
}

const legendOf = (page, plot) => page.evaluate((sel) => document.querySelector(sel).__plot.series.slice(1).map((s) => s.label), plot);

test('compare three runs by name, difference table, PNG and SVG export, printable report', { timeout: 300_000 }, async () => {
  const base = env.server.base;
  const { context, page, problems } = await openPage(env.browser);
  const reference = await (await context.request.get(`${base}/api/v1/reference-config`)).json();
  const configs = [
    variant(reference, 'baseline'),
    variant(reference, 'tight backlash', (c) => { for (const p of Object.values(c.gear_pairs)) p.backlash_um *= 0.5; }),
    variant(reference, 'faster idle', (c) => { c.excitation.mean_speed_rpm += 100; }),
  ];
  // submitted together: the server runs them side by side
  const runs = await Promise.all(configs.map((c) => runToEnd(context.request, base, c)));
  const names = configs.map((c) => c.name);

  const asked = [];
  page.on('request', (req) => { if (req.url().includes('/api/v1/')) asked.push(new URL(req.url())); });
  await page.goto(`${base}/r/${runs[0].id}`);
  await page.waitForSelector('#history-plot[data-loaded]');
  // one by its share link, one from the recent runs list
  await page.fill('#compare-link', `${base}/r/${runs[1].id}`);
  await page.click('#compare-add');
  await page.waitForSelector('#compare-table');
  await page.focus('#compare-recent');
  await page.waitForSelector('#compare-recent[data-loaded]');
  assert.ok(await page.locator(`#compare-recent option[value="${runs[2].id}"]`).count(), `the third run is in the recent list: ${await page.$$eval("#compare-recent option", (o) => o.map((x) => x.value + "=" + x.textContent).join("; "))} ${runs[2].id}`);
  assert.match(await page.locator(`#compare-recent option[value="${runs[2].id}"]`).innerText(), /faster idle/);
  await page.selectOption('#compare-recent', runs[2].id);
  await page.click('#compare-recent-add');
  await page.waitForFunction(() => document.querySelectorAll('#compare-list li').length === 2);
  await page.waitForSelector('#history-plot[data-runs="3"]');

  // each compared run is fetched light: its job, its summary, channel windows at a width
  for (const r of runs.slice(1)) {
    const mine = asked.filter((u) => u.pathname.includes(`/simulations/${r.id}`));
    const kinds = new Set(mine.map((u) => u.pathname.replace(`/api/v1/simulations/${r.id}`, '').replace(/\/channels\/.*/, '/channels')));
    assert.deepEqual([...kinds].sort(), ['', '/channels', '/result'], `${r.id}: job, summary and channels only`);
    for (const u of mine.filter((x) => x.pathname.includes('/channels/'))) {
      assert.ok(Number(u.searchParams.get('points')) > 0, `a channel of a compared run is asked at the plot's width: ${u}`);
    }
  }

  // the legends are named by the configurations' names, not by ids
  const spectrum = await legendOf(page, '#spectrum-plot');
  const history = await legendOf(page, '#history-plot');
  for (const n of names) {
    for (const ch of ['x1', 'y1', 'x2', 'y2']) {
      assert.ok(spectrum.includes(`${ch} · ${n}`), `spectrum legend has ${ch} · ${n}: ${spectrum}`);
      assert.ok(history.includes(`${ch} · ${n}`), `history legend has ${ch} · ${n}: ${history}`);
    }
  }
  assert.ok(!spectrum.some((l) => runs.some((r) => l.includes(r.id.slice(0, 8)))), 'no id in the legend when the names differ');
  const legendText = await page.innerText('#spectrum-plot .u-legend');
  for (const n of names) assert.ok(legendText.includes(n), `the drawn legend shows ${n}`);
  // the compared runs' spectra and envelopes have data
  const drawn = await page.evaluate(() => {
    const u = document.querySelector('#history-plot').__plot;
    return u.series.slice(1).map((s, i) => ({ label: s.label, n: u.data[i + 1].filter((v) => v != null && Number.isFinite(v)).length }));
  });
  for (const s of drawn.filter((d) => /^x1 /.test(d.label))) assert.ok(s.n > 100, `${s.label} has data (${s.n})`);

  // the rattle view: the three runs overlaid, each run's position from its own films
  await page.locator('#h-impacts').scrollIntoViewIfNeeded();
  await page.waitForSelector('#rattle-plot[data-runs="3"][data-loaded]');
  const rattle = await page.$eval('#rattle-plot', (el) => ({
    gear: el.dataset.gear, data: el.__plot.data.map((a) => Array.from(a)), labels: el.__plot.series.map((x) => x.label),
  }));
  for (const n of names) {
    for (const what of ['position x', 'drive flank', 'coast flank']) assert.ok(rattle.labels.includes(`${what} · ${n}`), `rattle legend has ${what} · ${n}: ${rattle.labels}`);
  }
  // each run's drawn position is (h_c − h_d) / 2 of its own film channels, in µm
  for (const [k, r] of runs.entries()) {
    const col = rattle.labels.indexOf(`position x · ${names[k]}`);
    const th = r.result.time_histories;
    const film = async (flank) => (await (await context.request.get(`${base}/api/v1/simulations/${r.id}/channels/film_${rattle.gear}_${flank}?from_s=${th.start_s}&to_s=${th.end_s}`)).json());
    const [hd, hc] = [await film('drive'), await film('coast')];
    // (the page's times are rebuilt from the binary answer's start and step: the sample
    // nearest, within a quarter of a sample)
    const sampleAt = (t) => Math.round((t - hd.time_s[0]) * th.sample_rate_hz);
    let checked = 0;
    rattle.data[0].forEach((t, i) => {
      const v = rattle.data[col][i];
      const j = sampleAt(t);
      if (v == null || !(Math.abs(hd.time_s[j] - t) < 0.25 / th.sample_rate_hz)) return;
      const want = ((hc.values[j] - hd.values[j]) / 2) * 1e6;
      assert.ok(Math.abs(v - want) < 1e-3, `${names[k]} at ${t} s: drawn ${v} µm, films ${want} µm`);
      checked++;
    });
    assert.ok(checked > 100, `${names[k]}: ${checked} positions checked`);
  }
  const spreads = runs.map((r, k) => {
    const v = rattle.data[rattle.labels.indexOf(`drive flank · ${names[k]}`)].filter((x) => x != null);
    return v.reduce((a, b) => a + b, 0) / v.length;
  });
  assert.ok(spreads[1] < 0.75 * spreads[0], `the tight backlash's drive flank is nearer the middle (${spreads.map((x) => x.toFixed(1)).join(', ')} µm)`);
  await page.locator('#nvh-views section').nth(1).screenshot({ path: join(shots, 'compare-rattle.png') });

  // the difference table: every metric of each run against the first, as the API gives it
  const cells = await page.$$eval('#compare-table tbody tr[data-metric]', (rows) => rows.map((tr) => ({
    metric: tr.dataset.metric,
    first: tr.querySelector('td').dataset.value,
    diffs: [...tr.querySelectorAll('td.diff')].map((td) => ({ run: Number(td.dataset.run), diff: td.dataset.diff, text: td.innerText })),
    pcts: [...tr.querySelectorAll('td.pct')].map((td) => ({ run: Number(td.dataset.run), pct: td.dataset.pct, text: td.innerText })),
  })));
  const valueOf = (r, key) => {
    const [a, b] = key.split('.');
    return b ? r.result.metrics.gears[a]?.[b] : r.result.metrics[a];
  };
  const signed = (v, d) => `${v > 0 ? '+' : v < 0 ? '−' : ''}${fmt(Math.abs(v), d)}`;
  assert.ok(cells.length >= 1 + 7 * 9, `a row per metric (${cells.length})`);
  assert.ok(cells.some((c) => c.metric === 'total_rattle_power_w'));
  let nonZero = 0;
  for (const c of cells) {
    const a = valueOf(runs[0], c.metric);
    assert.equal(Number(c.first), a, `${c.metric} of the first run`);
    const scale = /min_film/.test(c.metric) ? 1e6 : 1;
    for (const k of [1, 2]) {
      const b = valueOf(runs[k], c.metric);
      const d = c.diffs.find((x) => x.run === k), p = c.pcts.find((x) => x.run === k);
      if (!Number.isFinite(a) || !Number.isFinite(b)) { assert.equal(d.diff, ''); continue; }
      assert.equal(Number(d.diff), b - a, `${c.metric}, run ${k}: difference`);
      assert.equal(d.text, signed((b - a) * scale, 4), `${c.metric}, run ${k}: difference as shown`);
      if (a === 0) assert.equal(p.text, '–', `${c.metric}: no % of 0`);
      else {
        assert.equal(Number(p.pct), ((b - a) / Math.abs(a)) * 100, `${c.metric}, run ${k}: %`);
        assert.equal(p.text, `${signed(((b - a) / Math.abs(a)) * 100, 3)} %`);
      }
      if (b !== a) nonZero++;
    }
  }
  assert.ok(nonZero > 10, `the runs differ (${nonZero} differences)`);
  // the doc's picture: x1 of the three runs
  for (const ch of ['y1', 'x2', 'y2']) await page.uncheck(`section[aria-labelledby="h-spectra"] input[data-channel="${ch}"]`);
  await page.locator('#compare-card').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(artifacts, 'compare-page.png'), fullPage: true });
  await page.locator('#compare-card').screenshot({ path: join(shots, 'compare-table.png') });
  await page.locator('#share-bar').screenshot({ path: join(shots, 'compare-controls.png') });
  await page.locator('section[aria-labelledby="h-spectra"]').screenshot({ path: join(shots, 'compare-spectra.png') });

  // export: PNG from the canvas, SVG rebuilt with one path per shown series
  const png = await downloaded(page, 'section[aria-labelledby="h-spectra"] .export-png');
  assert.match(png.name, /\.png$/);
  assert.deepEqual([...png.bytes.subarray(0, 8)], PNG_MAGIC, 'a PNG file');
  assert.ok(png.bytes.length > 5000, `the PNG holds a drawing (${png.bytes.length} bytes)`);
  for (const plot of ['spectra', 'history']) {
    const sel = plot === 'spectra' ? 'section[aria-labelledby="h-spectra"]' : 'section[aria-labelledby="h-history"]';
    const svg = await downloaded(page, `${sel} .export-svg`);
    assert.match(svg.name, /\.svg$/);
    const shown = await page.evaluate((s) => document.querySelector(s).__plot.series.slice(1).filter((x) => x.show).map((x) => x.label), plot === 'spectra' ? '#spectrum-plot' : '#history-plot');
    const parsed = await page.evaluate((text) => {
      const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
      return {
        error: doc.querySelector('parsererror')?.textContent ?? null,
        root: doc.documentElement.nodeName,
        paths: [...doc.querySelectorAll('path')].map((p) => ({ label: p.getAttribute('data-label'), segments: (p.getAttribute('d').match(/L/g) ?? []).length })),
        texts: [...doc.querySelectorAll('text')].map((t) => t.textContent),
      };
    }, svg.bytes.toString('utf8'));
    assert.equal(parsed.error, null, `${plot} SVG parses`);
    if (plot === 'spectra') writeFileSync(join(shots, 'export-spectra.svg'), svg.bytes);
    assert.equal(parsed.root, 'svg');
    assert.deepEqual(parsed.paths.map((p) => p.label), shown, `${plot}: one path per shown series`);
    for (const p of parsed.paths.filter((x) => x.label.startsWith('x1'))) assert.ok(p.segments > 50, `${p.label} is drawn (${p.segments})`);
    for (const n of names) assert.ok(parsed.texts.some((t) => t.includes(n)), `${plot} SVG legend names ${n}`);
    assert.ok(parsed.texts.some((t) => t === (plot === 'spectra' ? 'frequency (Hz)' : 'time (s)')), `${plot} SVG has its x label`);
  }
  const tf = await downloaded(page, '#tf-png');
  assert.deepEqual([...tf.bytes.subarray(0, 8)], PNG_MAGIC, 'the heat map as PNG');
  const tfSvg = await downloaded(page, '#tf-svg');
  const tfChannel = await page.inputValue('#tf-channel');
  // the map drawn: the fine one of the endpoint once loaded, else the summary's overview
  const fineShown = (await page.getAttribute('#tf-canvas', 'data-fine')) === 'true';
  const tfMap = fineShown ? await (await context.request.get(`${base}/api/v1/simulations/${runs[0].id}/time-frequency/${tfChannel}`)).json() : runs[0].result.time_frequency[tfChannel];
  const tfParsed = await page.evaluate((text) => {
    const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
    return { error: doc.querySelector('parsererror')?.textContent ?? null, cells: doc.querySelectorAll('g.cells rect').length };
  }, tfSvg.bytes.toString('utf8'));
  assert.equal(tfParsed.error, null, 'the heat map SVG parses');
  assert.equal(tfParsed.cells, tfMap.time_s.length * tfMap.frequency_hz.length, 'a cell per map value');

  // remove a run: its series and its columns go
  await page.click('#compare-list button[aria-label*="faster idle"]');
  await page.waitForFunction(() => document.querySelectorAll('#compare-list li').length === 1);
  assert.ok(!(await legendOf(page, '#spectrum-plot')).some((l) => l.includes('faster idle')));
  await page.waitForSelector('#history-plot[data-runs="2"]');
  assert.equal(await page.locator('#compare-table thead th[scope="colgroup"]').count(), 1);
  // the same run twice is refused
  await page.fill('#compare-link', runs[1].id);
  await page.click('#compare-add');
  await page.waitForFunction(() => /already/.test(document.getElementById('compare-status').textContent));
  // a duplicated name and an empty one are told apart by the short id, and the page says so
  const [twin, nameless] = await Promise.all([
    runToEnd(context.request, base, variant(reference, 'baseline', (c) => { c.excitation.mean_speed_rpm += 50; })),
    runToEnd(context.request, base, variant(reference, '', (c) => { c.excitation.mean_speed_rpm -= 50; })),
  ]);
  for (const r of [twin, nameless]) {
    const before = await page.locator('#compare-list li').count();
    await page.fill('#compare-link', r.id);
    await page.click('#compare-add');
    await page.waitForFunction((n) => document.querySelectorAll('#compare-list li').length === n, before + 1);
  }
  const labels = await legendOf(page, '#spectrum-plot');
  const short = (r) => r.id.slice(0, 8);
  assert.ok(labels.includes(`x1 · baseline (${short(runs[0])})`) && labels.includes(`x1 · baseline (${short(twin)})`), `duplicated names get the short id: ${labels}`);
  assert.ok(labels.includes(`x1 · run ${short(nameless)}`), `an empty name is the short id: ${labels}`);
  assert.ok(labels.includes('x1 · tight backlash'), 'a unique name stays as it is');
  const notes = await page.innerText('#compare-notes');
  assert.match(notes, /also named “baseline”: its short id is added/);
  assert.match(notes, /has no name: named by its short id/);
  // four at most
  await page.fill('#compare-link', runs[2].id);
  await page.click('#compare-add');
  await page.waitForFunction(() => /At most 4 runs/.test(document.getElementById('compare-status').textContent));
  assert.equal(await page.locator('#compare-list li').count(), 3);

  // the printable report
  await page.click('#report-button');
  await page.waitForSelector('#report-view[data-ready]');
  assert.ok(await page.locator('#result-view').isHidden(), 'the report replaces the result view');
  const gears = Object.keys(runs[0].result.metrics.gears);
  assert.equal(await page.locator('#report-metrics tbody tr').count(), gears.length, 'a row per gear');
  const powers = await page.$$eval('#report-metrics tbody tr', (rows) => rows.map((r) => [r.querySelector('th').innerText, r.cells[4].innerText]));
  for (const [gear, text] of powers) assert.equal(text, fmt(runs[0].result.metrics.gears[gear].rattle_power_w), `${gear} rattle power in the report`);
  assert.match(await page.innerText('#report-summary'), new RegExp(`Total rattle power ${fmt(runs[0].result.metrics.total_rattle_power_w).replace('.', '\\.')} W`));
  assert.match(await page.innerText('#report-config'), /baseline/);
  const images = await page.$$eval('#report img', (imgs) => imgs.map((i) => ({ alt: i.alt, w: i.naturalWidth, src: i.src.slice(0, 20) })));
  assert.ok(images.length >= 3, `spectra, time histories and map (${images.length})`);
  for (const i of images) assert.ok(i.w > 100 && i.alt, `image ${i.alt} is drawn`);
  await page.screenshot({ path: join(artifacts, 'report.png'), fullPage: true });
  // printed: one page
  await page.emulateMedia({ media: 'print' });
  assert.ok(await page.locator('nav.tabs').isHidden(), 'printing hides the page around the report');
  const pdf = await page.pdf({ format: 'A4' });
  writeFileSync(join(artifacts, 'report.pdf'), pdf);
  await page.setViewportSize({ width: 718, height: 1047 });
  await page.screenshot({ path: join(shots, 'report-print.png'), fullPage: true });
  await page.emulateMedia({ media: 'screen' });
  await page.setViewportSize({ width: 1440, height: 900 });
  const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) ?? []).length;
  assert.equal(pages, 1, `the report prints on one page (${pages})`);
  await page.click('#report-close');
  assert.ok(await page.locator('#result-view').isVisible());

  assert.deepEqual(problems, []);
  await context.close();
});
