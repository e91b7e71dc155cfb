// The NVH views of a result (issue 13, web/js/nvh.js) against the real server: levels in dB
// re the ISO 1683 reference of the summary (the plotted values are 20 log10(A / ref) of the
// summary's amplitudes, RMS 3 dB below, A-weighted by the summary's weights), the engine-order
// axis with the firing harmonics labelled at their orders, the resonance list as the summary's,
// the impact log (its rows per gear and flank are the metrics' counts; sorting; a click moves
// the rattle view to the impact) and the audio player answering a RIFF WAV.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { createRequire } from 'node:module';
import { withServers, openPage, artifacts } from './harness.mjs';

const env = withServers();

/** Runs the reference gearbox (0.3 s, 0.1 s discarded) through the API; its id and summary. */
async function referenceRun(context) {
  const base = env.server.base;
  const config = await (await context.request.get(`${base}/api/v1/reference-config`)).json();
  Object.assign(config.simulation, { duration_s: 0.3, discard_s: 0.1 });
  const job = await (await context.request.post(`${base}/api/v1/simulations`, { data: config })).json();
  for (let i = 0; i < 3000; i++) {
    const s = await (await context.request.get(`${base}/api/v1/simulations/${job.id}`)).json();
    if (s.status === 'succeeded') break;
    assert.ok(['queued', 'running'].includes(s.status), `run ended ${s.status}: ${JSON.stringify(s.error)}`);
    await new Promise((r) => setTimeout(r, 100));
  }
  return { id: job.id, summary: await (await context.request.get(`${base}/api/v1/simulations/${job.id}/result`)).json() };
}

/** The uPlot data ([x, ...series]) and axis labels of the plot in `selector`. */
const plotData = (page, selector) => page.$eval(selector, (el) => ({
  data: el.__plot.data.map((a) => Array.from(a)),
  labels: el.__plot.series.map((s) => s.label),
  x: el.__plot.axes[0].label,
  y: el.__plot.axes[1].label,
}));

let run;
const close = (a, b, tol) => Math.abs(a - b) <= tol;

test('levels, orders, resonances, impact log, rattle view and sound', { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser, { bypassCSP: true });
  run = await referenceRun(context);
  const s = run.summary;
  await page.goto(`${env.server.base}/r/${run.id}`);
  await page.waitForSelector('#nvh-plot canvas');

  // ---- levels: dB re the summary's reference, peak and RMS, A-weighting
  await page.selectOption('#nvh-group', 'accel');
  await page.selectOption('#nvh-scale', 'db');
  const ref = s.levels.references.accel_phi_3;
  assert.ok(ref.reference > 0 && /dB re/.test(ref.label), JSON.stringify(ref));
  let p = await plotData(page, '#nvh-plot');
  const refText = ref.label.replace(/^.*re\s+/, '').replace('^2', '²');
  assert.match(p.y, new RegExp(`^level, peak, dB re ${refText.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}$`));
  const col = p.labels.indexOf('accel_phi_3');
  assert.ok(col > 0, `accel_phi_3 plotted: ${p.labels}`);
  const f = s.spectra.frequency_hz, a = s.spectra.channels.accel_phi_3;
  const at = (x) => f.indexOf(x);
  let checked = 0;
  for (let i = 0; i < p.data[0].length; i++) {
    const k = at(p.data[0][i]);
    assert.ok(k >= 0, `plotted frequency ${p.data[0][i]} is a summary frequency`);
    const want = a[k] > 0 ? 20 * Math.log10(a[k] / ref.reference) : null;
    if (want == null) { assert.equal(p.data[col][i], null); continue; }
    assert.ok(close(p.data[col][i], want, 1e-9), `${f[k]} Hz: plotted ${p.data[col][i]}, 20 log10(A/ref) ${want}`);
    checked++;
  }
  assert.ok(checked > 100, `${checked} levels checked`);
  await page.selectOption('#nvh-amplitude', 'rms');
  p = await plotData(page, '#nvh-plot');
  assert.match(p.y, /^level, RMS, dB re /);
  const k0 = at(p.data[0][50]);
  assert.ok(close(p.data[col][50], 20 * Math.log10(a[k0] / Math.SQRT2 / ref.reference), 1e-9), 'RMS is peak / √2');
  await page.check('#nvh-aweighting');
  p = await plotData(page, '#nvh-plot');
  assert.match(p.y, /A-weighted, dB\(A\) re /);
  const w = s.levels.a_weighting_db;
  const k1 = at(p.data[0][50]);
  assert.ok(close(p.data[col][50], 20 * Math.log10(a[k1] / Math.SQRT2 / ref.reference) + w[k1], 1e-9), 'A-weighting from the summary');
  assert.match(await page.innerText('#nvh-note'), /peak amplitudes of one Hann-windowed segment/);
  // the 1/3-octave band levels are the summary's (A-weighted while A-weighting is on)
  const bandCells = async () => page.$$eval('#band-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  const bands = s.levels.third_octave;
  const chans = Object.keys(s.spectra.channels).filter((n) => n.startsWith('accel_phi')).sort();
  const checkBands = async (key) => {
    const cells = await bandCells();
    assert.equal(cells.length, bands.bands.length);
    cells.forEach((row, i) => {
      assert.equal(row[0], bands.bands[i].label);
      chans.forEach((n, j) => {
        const v = bands.channels[n][key][i];
        assert.equal(row[j + 1], v == null ? '–' : v.toFixed(2), `${n} band ${bands.bands[i].label} ${key}`);
      });
    });
  };
  await checkBands('a_weighted_level_db');
  await page.uncheck('#nvh-aweighting');
  await checkBands('level_db');
  await page.selectOption('#nvh-amplitude', 'peak');

  // ---- orders: x in engine orders, firing harmonics labelled at their orders
  await page.selectOption('#nvh-axis', 'order');
  p = await plotData(page, '#nvh-plot');
  assert.match(p.x, /^engine order/);
  const eng = s.orders.engine_frequency_hz;
  assert.ok(close(p.data[0][10], f[10] / eng, 1e-12), 'x is f / engine frequency');
  const firing = s.orders.firing_harmonics;
  assert.equal(firing[0].label, `EO${s.orders.firing_order}`);
  assert.ok(close(firing[0].frequency_hz, s.orders.firing_order * eng, 1e-9 * eng), 'EO2 at twice the engine frequency');
  const drawn = await page.$eval('#nvh-plot', (el) => el.__markers ?? null);
  assert.ok(drawn, 'the plot reports its markers');
  for (const m of firing) assert.ok(drawn.some((d) => d.label === m.label && close(d.x, m.order, 1e-12)), `${m.label} marked at order ${m.order}`);
  for (const m of s.orders.mesh) assert.ok(drawn.some((d) => d.label === `mesh ${m.label}` && close(d.x, m.order, 1e-12)), `mesh ${m.label} at ${m.order}`);
  assert.equal(new Set(drawn.map((d) => d.label)).size, drawn.length, 'no two marks share a label');
  await page.locator('#nvh-views section').first().screenshot({ path: join(artifacts, 'nvh-orders.png') });
  await page.selectOption('#nvh-axis', 'hz');
  const inHz = await page.$eval('#nvh-plot', (el) => el.__markers);
  const eo2 = inHz.find((d) => d.label === firing[0].label);
  assert.ok(close(eo2.x, s.orders.firing_frequency_hz, 1e-9), `${eo2.label} at the firing frequency ${s.orders.firing_frequency_hz} Hz on the Hz axis`);
  assert.match(await page.innerText('#nvh-note'), new RegExp(`Firing order ${s.orders.firing_order} \\(${s.orders.firing_frequency_hz} Hz`));

  // ---- resonances: the summary's
  const rows = await page.$$eval('#resonance-table tbody tr', (trs) => trs.map((tr) => [tr.dataset.channel, ...[...tr.cells].map((c) => c.textContent)]));
  const want = Object.keys(s.spectra.channels).filter((n) => n.startsWith('accel_phi')).sort().flatMap((n) => (s.resonances[n] ?? []).map((r) => [n, r.strongest.harmonic]));
  assert.equal(rows.length, want.length, 'one row per resonance of the shown channels');
  assert.ok(rows.length > 0, 'the run has resonances');
  rows.forEach((r, i) => { assert.equal(r[0], want[i][0]); assert.match(r[6], new RegExp(`\\(k = ${want[i][1]}\\)`)); });

  // ---- impact log (fetched when its card comes into view): rows per gear and flank = the metrics' counts
  await page.locator('#h-impacts').scrollIntoViewIfNeeded();
  await page.waitForSelector('#impact-table tbody tr');
  const impacts = await page.$$eval('#impact-table tbody tr', (trs) => trs.map((tr) => ({ ...tr.dataset })));
  let total = 0;
  for (const [gear, g] of Object.entries(s.metrics.gears)) {
    for (const flank of ['drive', 'coast']) {
      const n = impacts.filter((r) => r.gear === gear && r.flank === flank).length;
      assert.equal(n, g[`impacts_${flank}`], `${gear} ${flank}: ${n} rows, metrics ${g[`impacts_${flank}`]}`);
      total += n;
    }
  }
  assert.ok(total > 0, 'the reference run rattles');
  // the CSV link is the endpoint's, as many lines as impacts
  const csv = await page.evaluate(async (u) => (await fetch(u)).text(), await page.getAttribute('#impact-csv', 'href'));
  assert.equal(csv.trim().split('\n').length, total + 1, 'header and one line per impact');
  // sorting by energy, descending on the second click
  await page.click('#impact-table button.sort[data-key="energy_j"]');
  await page.click('#impact-table button.sort[data-key="energy_j"]');
  const energies = await page.$$eval('#impact-table tbody tr td:nth-child(5)', (tds) => tds.map((td) => Number(td.textContent)));
  for (let i = 1; i < energies.length; i++) assert.ok(energies[i] <= energies[i - 1], 'sorted by energy, descending');
  assert.equal(await page.getAttribute('#impact-table th:nth-child(5)', 'aria-sort'), 'descending');

  // ---- a click moves the rattle view to the impact
  const row = page.locator('#impact-table tbody tr').nth(3);
  const t = Number(await row.getAttribute('data-time'));
  const gear = await row.getAttribute('data-gear');
  const loaded = Number(await page.getAttribute('#rattle-plot', 'data-loaded') ?? 0);
  await row.locator('button').click();
  await page.waitForFunction(([g, tt]) => {
    const el = document.querySelector('#rattle-plot');
    return el && el.dataset.gear === g && Number(el.dataset.centre) === tt && Number(el.dataset.loaded ?? 0) >= 1;
  }, [gear, t]);
  const view = await page.$eval('#rattle-plot', (el) => ({ from: Number(el.dataset.from), to: Number(el.dataset.to) }));
  assert.ok(view.from <= t && t <= view.to && view.to - view.from <= 0.0201, `view ${view.from} - ${view.to} around ${t}`);
  assert.equal(await page.inputValue('#rattle-gear'), gear);
  p = await plotData(page, '#rattle-plot');
  assert.deepEqual(p.labels.slice(1), ['position x', 'drive flank', 'coast flank']);
  // the position stays inside the band between the flanks
  for (let i = 0; i < p.data[0].length; i++) {
    if (p.data[1][i] == null) continue;
    assert.ok(p.data[1][i] <= p.data[2][i] + 1e-6 && p.data[1][i] >= p.data[3][i] - 1e-6, `inside the backlash at ${p.data[0][i]}`);
  }
  assert.ok(loaded >= 0);
  await page.locator('#nvh-views section').nth(1).screenshot({ path: join(artifacts, 'nvh-rattle.png') });

  // ---- listen: the player's source is a RIFF WAV
  await page.selectOption('#listen-channel', 'housing');
  const src = await page.$eval('#nvh-audio', (el) => el.src);
  assert.match(src, /audio\.wav\?channel=housing&a_weighting=true/);
  const head = await page.evaluate(async (u) => {
    const r = await fetch(u);
    const b = new Uint8Array(await r.arrayBuffer());
    return { status: r.status, type: r.headers.get('content-type'), riff: String.fromCharCode(...b.slice(0, 4)), wave: String.fromCharCode(...b.slice(8, 12)) };
  }, src);
  assert.deepEqual(head, { status: 200, type: 'audio/wav', riff: 'RIFF', wave: 'WAVE' });
  assert.match(await page.innerText('#listen-note'), /no transfer path/);
  await page.locator('#nvh-views section').nth(2).screenshot({ path: join(artifacts, 'nvh-listen.png') });

  // ---- accessibility of the three cards, everything loaded (axe-core, as a11y.test.mjs)
  await page.addScriptTag({ path: createRequire(import.meta.url).resolve('axe-core/axe.min.js') });
  const found = await page.evaluate(async () => (await window.axe.run('#nvh-views', { resultTypes: ['violations'] })).violations
    .filter((v) => ['serious', 'critical'].includes(v.impact)).map((v) => `${v.impact} ${v.id} at ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`));
  assert.deepEqual(found, [], 'axe: nothing serious or critical in the NVH cards');
  assert.deepEqual(problems, []);
  await context.close();
});
