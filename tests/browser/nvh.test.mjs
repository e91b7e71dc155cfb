// The NVH views of a result (issue 13, web/js/results.js and nvh.js) against the real server:
// the Spectra plot as levels in dB re the ISO 1683 reference of the summary (the plotted
// values are 20 log10(A / ref) of the summary's amplitudes within 0.01 dB, RMS 3 dB below,
// A-weighted as IEC 61672-1 says), the engine-order axis with the firing harmonics labelled at
// their orders, the 1/3-octave band levels as bars at the IEC 61260-1 centre frequencies, the
// resonance list as the summary's, the fine time-frequency map over the spectra's range with
// levels re the reference in its readout, the Morlet wavelet map on its logarithmic grid (its
// readout the server's level within 0.01 dB), the wheel angles about their mean rotation (mean 0,
// the stored angle minus its least-squares line) and the speed in rpm, the impact log (its
// rows per gear and flank are the metrics' counts; sorting; a click moves the rattle view to
// the impact) and the audio player answering a RIFF WAV.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { createRequire } from 'node:module';
import { withServers, openPage, artifacts, root } from './harness.mjs';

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
const coarseTop = (s) => Math.min(...Object.values(s.time_frequency).map((m) => m.frequency_hz.at(-1)));
const close = (a, b, tol) => Math.abs(a - b) <= tol;
// Screenshots go to the artifacts; DOCS_SCREENSHOTS=1 writes the docs' pictures (docs/img) instead.
const shots = process.env.DOCS_SCREENSHOTS ? join(root, 'docs/img') : artifacts;

/**
 * The A-weighting of IEC 61672-1 eq E.6 with the rounded pole frequencies the standard prints
 * (20.598997, 107.65265, 737.86223, 12194.217 Hz) and A1000 = −2.000 dB: written here from the
 * standard, not taken from the page or the model.
 */
function aWeighting(f) {
  const f2 = f * f;
  const r = (12194.217 ** 2 * f2 * f2) / ((f2 + 20.598997 ** 2) * Math.sqrt((f2 + 107.65265 ** 2) * (f2 + 737.86223 ** 2)) * (f2 + 12194.217 ** 2));
  return 20 * Math.log10(r) + 2.0;
}

test('levels, orders, bands, resonances, time-frequency map, angles, impact log, rattle view and sound', { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser, { bypassCSP: true });
  run = await referenceRun(context);
  const s = run.summary;
  await page.goto(`${env.server.base}/r/${run.id}`);
  await page.waitForSelector('#spectrum-plot canvas');

  // ---- levels on the Spectra plot: dB re the summary's reference, peak and RMS, A-weighting
  await page.selectOption('#spectrum-group', 'accel');
  await page.selectOption('#spectrum-scale', 'db');
  const ref = s.levels.references.accel_phi_3;
  assert.ok(ref.reference > 0 && /dB re/.test(ref.label), JSON.stringify(ref));
  let p = await plotData(page, '#spectrum-plot');
  const refText = ref.label.replace(/^.*re\s+/, '').replace('^2', '²');
  assert.match(p.y, new RegExp(`^level, peak, dB re ${refText.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}$`));
  const col = p.labels.indexOf('accel_phi_3');
  assert.ok(col > 0, `accel_phi_3 plotted: ${p.labels}`);
  const f = s.spectra.frequency_hz, a = s.spectra.channels.accel_phi_3;
  const at = (x) => f.indexOf(x);
  // every drawn level is 20 log10(A / ref) of the linear data of the summary, within 0.01 dB
  const checkLevels = (data, want, tol, what) => {
    let checked = 0;
    for (let i = 0; i < data[0].length; i++) {
      const k = at(data[0][i]);
      assert.ok(k >= 0, `plotted frequency ${data[0][i]} is a summary frequency`);
      const w = want(k);
      if (w == null) { assert.equal(data[col][i], null, `${what} at ${f[k]} Hz`); continue; }
      assert.ok(close(data[col][i], w, tol), `${what} at ${f[k]} Hz: plotted ${data[col][i]}, expected ${w}`);
      checked++;
    }
    assert.ok(checked > 100, `${checked} ${what} levels checked`);
  };
  checkLevels(p.data, (k) => (a[k] > 0 ? 20 * Math.log10(a[k] / ref.reference) : null), 0.01, 'peak');
  await page.selectOption('#spectrum-amplitude', 'rms');
  p = await plotData(page, '#spectrum-plot');
  assert.match(p.y, /^level, RMS, dB re /);
  checkLevels(p.data, (k) => (a[k] > 0 ? 20 * Math.log10(a[k] / Math.SQRT2 / ref.reference) : null), 0.01, 'RMS');
  await page.check('#spectrum-aweighting');
  p = await plotData(page, '#spectrum-plot');
  assert.match(p.y, /A-weighted, dB\(A\) re /);
  // the A-weighting of the standard at each plotted frequency (0 Hz has none)
  checkLevels(p.data, (k) => (a[k] > 0 && f[k] > 0 ? 20 * Math.log10(a[k] / Math.SQRT2 / ref.reference) + aWeighting(f[k]) : null), 0.02, 'A-weighted RMS');
  assert.match(await page.innerText('#spectrum-hint'), /peak amplitudes of one Hann-windowed segment/);
  await page.locator('section[aria-labelledby="h-spectra"]').screenshot({ path: join(shots, 'spectra-levels.png') });
  // linear again: amplitudes in their unit, RMS = peak / √2
  await page.uncheck('#spectrum-aweighting');
  await page.selectOption('#spectrum-scale', 'linear');
  p = await plotData(page, '#spectrum-plot');
  assert.match(p.y, /^amplitude, RMS \(rad\/s²\)$/);
  assert.ok(close(p.data[col][50], a[at(p.data[0][50])] / Math.SQRT2, 1e-15));
  assert.equal(await page.isDisabled('#spectrum-aweighting'), true, 'no A-weighting of an amplitude');
  // displacements: the ISO 1683 reference 1e-12 m on the axis; no A-weighting offered
  await page.selectOption('#spectrum-group', 'displacement');
  await page.selectOption('#spectrum-scale', 'db');
  p = await plotData(page, '#spectrum-plot');
  assert.equal(p.y, 'level, RMS, dB re 1e-12 m');
  assert.equal(await page.isDisabled('#spectrum-aweighting'), true, 'A-weighting is for accelerations');
  const x1 = s.spectra.channels.x1, c1 = p.labels.indexOf('x1');
  const k2 = at(p.data[0][200]);
  assert.ok(close(p.data[c1][200], 20 * Math.log10(x1[k2] / Math.SQRT2 / 1e-12), 0.01), 'x1 level re 1e-12 m');
  await page.selectOption('#spectrum-group', 'accel');
  await page.selectOption('#spectrum-amplitude', 'peak');

  // ---- 1/3-octave band levels as bars at the IEC 61260-1 centre frequencies
  const bands = s.levels.third_octave;
  const chans = Object.keys(s.spectra.channels).filter((n) => n.startsWith('accel_phi')).sort();
  const bars = async () => page.$$eval('#band-chart rect[data-band]', (rs) => rs.map((r) => ({
    band: Number(r.dataset.band), centre: Number(r.dataset.centre), channel: r.dataset.channel, level: Number(r.dataset.level),
    x: Number(r.getAttribute('x')), w: Number(r.getAttribute('width')), y: Number(r.getAttribute('y')), h: Number(r.getAttribute('height')),
  })));
  const checkBars = async (key) => {
    assert.equal(await page.getAttribute('#band-chart', 'data-key'), key);
    const drawn = await bars();
    const floor = Number(await page.getAttribute('#band-chart', 'data-floor'));
    const top = Number(await page.getAttribute('#band-chart', 'data-top'));
    let n = 0;
    bands.bands.forEach((b, i) => {
      // base-10 centre frequencies: f_m = 1000 x 10^(x / 10) Hz, x a whole number (IEC 61260-1 eq 1)
      const x = 10 * Math.log10(b.centre_hz / 1000);
      assert.ok(close(x, Math.round(x), 1e-4), `${b.label}: centre ${b.centre_hz} Hz is 1000 x 10^(x/10)`);
      const mine = drawn.filter((d) => d.band === b.nominal_hz);
      for (const ch of chans) {
        const v = bands.channels[ch][key][i];
        const bar = mine.find((d) => d.channel === ch);
        if (v == null) { assert.equal(bar, undefined, `${ch} ${b.label}: no bar without power`); continue; }
        assert.ok(bar, `${ch} ${b.label}: a bar`);
        assert.equal(bar.level, v, `${ch} ${b.label}: the summary's level`);
        assert.equal(bar.centre, b.centre_hz);
        n++;
      }
      // the band's bars side by side across the band, higher levels taller
      if (mine.length > 1) {
        const sorted = [...mine].sort((p, q) => p.level - q.level);
        for (let j = 1; j < sorted.length; j++) assert.ok(sorted[j].h >= sorted[j - 1].h - 1e-9, `${b.label}: taller bar for a higher level`);
      }
    });
    assert.ok(n > 50, `${n} bars checked`);
    // heights proportional to level above the floor (clamped to the chart)
    const full = drawn.filter((d) => d.level >= floor && d.level <= top);
    const k = full[0].h / (full[0].level - floor);
    for (const d of full) assert.ok(close(d.h, k * (d.level - floor), 1e-6), `${d.channel} ${d.band}: height ${d.h} for ${d.level} dB`);
  };
  await checkBars('level_db');
  await page.selectOption('#spectrum-scale', 'db');
  await page.check('#spectrum-aweighting');
  await checkBars('a_weighted_level_db');
  // the values are in the table too (the chart's text alternative)
  const cells = await page.$$eval('#band-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  assert.equal(cells.length, bands.bands.length);
  cells.forEach((row, i) => chans.forEach((n, j) => {
    const v = bands.channels[n].a_weighted_level_db[i];
    assert.equal(row[j + 1], v == null ? '–' : v.toFixed(2));
  }));
  await page.locator('section[aria-labelledby="h-bands"]').screenshot({ path: join(shots, 'nvh-bands.png') });
  await page.uncheck('#spectrum-aweighting');
  await page.selectOption('#spectrum-scale', 'linear');

  // ---- orders: x in engine orders, firing harmonics labelled at their orders
  await page.selectOption('#spectrum-axis', 'order');
  p = await plotData(page, '#spectrum-plot');
  assert.match(p.x, /^engine order/);
  const eng = s.orders.engine_frequency_hz;
  assert.ok(close(p.data[0][10], f[10] / eng, 1e-12), 'x is f / engine frequency');
  const firing = s.orders.firing_harmonics;
  assert.equal(firing[0].label, `EO${s.orders.firing_order}`);
  assert.ok(close(firing[0].frequency_hz, s.orders.firing_order * eng, 1e-9 * eng), 'EO2 at twice the engine frequency');
  const drawn = await page.$eval('#spectrum-plot', (el) => el.__markers ?? null);
  assert.ok(drawn, 'the plot reports its markers');
  for (const m of firing) assert.ok(drawn.some((d) => d.label === m.label && close(d.x, m.order, 1e-9)), `${m.label} marked at order ${m.order}`);
  for (const m of s.orders.mesh) assert.ok(drawn.some((d) => d.label === `mesh ${m.label}` && close(d.x, m.order, 1e-9)), `mesh ${m.label} at ${m.order}`);
  assert.equal(new Set(drawn.map((d) => d.label)).size, drawn.length, 'no two marks share a label');
  await page.locator('section[aria-labelledby="h-spectra"]').screenshot({ path: join(shots, 'nvh-orders.png') });
  await page.selectOption('#spectrum-axis', 'hz');
  const inHz = await page.$eval('#spectrum-plot', (el) => el.__markers);
  const eo2 = inHz.find((d) => d.label === firing[0].label);
  assert.ok(close(eo2.x, s.orders.firing_frequency_hz, 1e-9), `${eo2.label} at the firing frequency ${s.orders.firing_frequency_hz} Hz on the Hz axis`);
  assert.match(await page.innerText('#spectrum-hint'), new RegExp(`Firing order ${s.orders.firing_order} \\(${s.orders.firing_frequency_hz} Hz`));

  // ---- time-frequency map: the fine map, over the spectra's range, levels re the reference
  await page.locator('#h-tf').scrollIntoViewIfNeeded();
  await page.selectOption('#tf-channel', 'accel_x1');
  await page.waitForSelector('#tf-canvas[data-fine="true"]');
  const fine = await (await context.request.get(`${env.server.base}/api/v1/simulations/${run.id}/time-frequency/accel_x1`)).json();
  // the same top frequency as the spectra: both end at their last bin below the Nyquist
  // frequency (an odd record has none on it), so within one bin of the spectra
  const index = s.channels.find((c) => c.name === 'spectrum:accel_phi_3');
  const nyquist = s.time_histories.sample_rate_hz / 2;
  assert.equal(Number(await page.getAttribute('#tf-canvas', 'data-top-hz')), fine.frequency_hz.at(-1));
  assert.ok(fine.frequency_hz.at(-1) <= nyquist && close(fine.frequency_hz.at(-1), index.last, index.resolution_hz),
    `map to ${fine.frequency_hz.at(-1)} Hz, spectra to ${index.last} Hz (bins ${index.resolution_hz} Hz apart)`);
  assert.ok(coarseTop(s) > 0.9 * nyquist, 'the summary\'s overview covers the range too');
  const coarse = s.time_frequency.accel_x1;
  assert.equal(Number(await page.getAttribute('#tf-canvas', 'data-cells')), fine.time_s.length * fine.frequency_hz.length);
  // every bin of the frames (23.4 Hz apart) and frames twice as dense in time as the
  // summary's overview
  assert.equal(fine.frequency_hz.length, fine.window_len / 2 + 1);
  assert.ok(fine.time_s.length >= coarse.time_s.length * 2 && fine.frequency_hz.length > coarse.frequency_hz.length * 4,
    `finer: ${fine.time_s.length} x ${fine.frequency_hz.length} against the summary's ${coarse.time_s.length} x ${coarse.frequency_hz.length}`);
  assert.equal(fine.label, 'dB re 1e-6 m/s^2');
  // its largest level is at least that of the summary's coarse map (every other frame of it)
  const coarseMax = Math.max(...coarse.magnitude.flat());
  assert.ok(fine.max_level_db >= 20 * Math.log10(coarseMax / 1e-6) - 0.01, `fine ${fine.max_level_db} dB, coarse ${20 * Math.log10(coarseMax / 1e-6)} dB`);
  // the readout: the cell's level with its unit and reference
  await page.focus('#tf-canvas');
  for (let i = 0; i < 3; i++) await page.keyboard.press('ArrowRight');
  for (let i = 0; i < 40; i++) await page.keyboard.press('ArrowUp');
  const readout = await page.innerText('section[aria-labelledby="h-tf"] .readout');
  const cell = fine.level_db[3][40];
  assert.ok(readout.includes(`f = `) && readout.includes(`${cell.toFixed(2)} dB re 1e-6 m/s²`), `readout: ${readout}`);
  assert.match(await page.innerText('#tf-method'), /dB re 1e-6 m\/s²/);
  assert.equal(await page.getAttribute('#tf-canvas', 'data-frequency-axis'), 'linear');
  await page.locator('section[aria-labelledby="h-tf"]').screenshot({ path: join(shots, 'tf-map.png') });

  // ---- the wavelet map: the server's Morlet levels on its logarithmic grid, same reference
  await page.selectOption('#tf-transform', 'morlet');
  await page.waitForSelector('#tf-canvas[data-fine="true"][data-method="morlet"]');
  const wavelet = await (await context.request.get(`${env.server.base}/api/v1/simulations/${run.id}/time-frequency/accel_x1?transform=morlet`)).json();
  assert.equal(wavelet.method, 'morlet');
  assert.equal(Number(await page.getAttribute('#tf-canvas', 'data-cells')), wavelet.time_s.length * wavelet.frequency_hz.length);
  assert.equal(Number(await page.getAttribute('#tf-canvas', 'data-top-hz')), wavelet.frequency_hz.at(-1));
  assert.equal(await page.getAttribute('#tf-canvas', 'data-frequency-axis'), 'log', 'equal ratios: a logarithmic frequency axis');
  assert.equal(wavelet.label, fine.label, 'the same reference as the STFT map');
  await page.focus('#tf-canvas');
  for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
  for (let i = 0; i < 120; i++) await page.keyboard.press('ArrowUp');
  const waveletReadout = await page.innerText('section[aria-labelledby="h-tf"] .readout');
  const m = waveletReadout.match(/f = ([\d.]+) Hz: (-?[\d.]+) dB re 1e-6 m\/s²/);
  assert.ok(m, `readout: ${waveletReadout}`);
  const waveletCell = wavelet.level_db[5][120];
  assert.ok(Number.isFinite(waveletCell), `cell [5][120]: ${waveletCell}`);
  assert.ok(Math.abs(Number(m[2]) - waveletCell) <= 0.01, `readout ${m[2]} dB, the server's ${waveletCell} dB`);
  assert.ok(Math.abs(Number(m[1]) / wavelet.frequency_hz[120] - 1) < 1e-4, `readout at ${m[1]} Hz, row 120 at ${wavelet.frequency_hz[120]} Hz`);
  assert.match(await page.innerText('#tf-method'), /Morlet wavelet, ω0 = 16, 256 frequencies with equal ratios/);
  await page.locator('section[aria-labelledby="h-tf"]').screenshot({ path: join(shots, 'tf-wavelet.png') });
  // and back: the STFT map again (from the page's cache)
  await page.selectOption('#tf-transform', 'stft');
  await page.waitForSelector('#tf-canvas[data-fine="true"][data-method="stft"]');
  assert.equal(Number(await page.getAttribute('#tf-canvas', 'data-cells')), fine.time_s.length * fine.frequency_hz.length);

  // ---- angles about the mean rotation, speeds in rpm
  await page.selectOption('#history-group', 'vibration');
  await page.waitForFunction(() => Number(document.querySelector('#history-plot')?.dataset.loaded ?? 0) > 0 && document.querySelector('#history-plot').__plot?.series.some((x) => x.label === 'vibration:phi_3'));
  p = await plotData(page, '#history-plot');
  assert.match(p.y, /about the mean rotation \(mrad\)/);
  const series = (data, labels, name) => data[labels.indexOf(name)].filter((v) => v != null);
  const vib = series(p.data, p.labels, 'vibration:phi_3');
  const mean = vib.reduce((x, y) => x + y, 0) / vib.length;
  const span = Math.max(...vib) - Math.min(...vib);
  assert.ok(span > 0 && Math.abs(mean) < 0.1 * span, `phi_3 about its mean rotation: mean ${mean} mrad over a span of ${span} mrad`);
  await page.locator('section[aria-labelledby="h-history"]').screenshot({ path: join(shots, 'history-angles.png') });
  await page.selectOption('#history-group', 'angle');
  await page.waitForFunction(() => document.querySelector('#history-plot').__plot?.series.some((x) => x.label === 'phi_3'));
  await page.waitForFunction(() => Number(document.querySelector('#history-plot')?.dataset.loaded ?? 0) > 0);
  p = await plotData(page, '#history-plot');
  const raw = series(p.data, p.labels, 'phi_3');
  const rise = raw.at(-1) - raw[0];
  assert.ok(Math.abs(rise) * 1e3 > 100 * span, `the total angle rises by ${rise} rad, the vibration spans ${span} mrad`);
  // the derived channel is the stored angle minus its least-squares line (from the API)
  const full = await page.evaluate(async (id) => {
    const get = async (n) => (await fetch(`/api/v1/simulations/${id}/channels/${n}`)).json();
    return { raw: await get('phi_3'), vib: await get('vibration:phi_3') };
  }, run.id);
  const ts = full.raw.time_s, y = full.raw.values;
  const tm = ts.reduce((x, v) => x + v, 0) / ts.length, ym = y.reduce((x, v) => x + v, 0) / y.length;
  let stt = 0, sty = 0;
  ts.forEach((ti, i) => { stt += (ti - tm) ** 2; sty += (ti - tm) * (y[i] - ym); });
  const omega = sty / stt;
  let worst = 0;
  ts.forEach((ti, i) => { worst = Math.max(worst, Math.abs(full.vib.values[i] - (y[i] - ym - omega * (ti - tm)))); });
  assert.ok(worst < 1e-9, `vibration:phi_3 = phi_3 minus its line (largest difference ${worst} rad)`);
  assert.deepEqual(full.vib.time_s, ts);
  // the input speed in rpm: its mean is the engine speed
  await page.selectOption('#history-group', 'speed');
  await page.waitForFunction(() => document.querySelector('#history-plot').__plot?.series.some((x) => x.label === 'speed_in'));
  await page.waitForFunction(() => Number(document.querySelector('#history-plot')?.dataset.loaded ?? 0) > 0);
  p = await plotData(page, '#history-plot');
  assert.match(p.y, /\(rpm\)$/);
  const rpm = series(p.data, p.labels, 'speed_in');
  const rpmMean = rpm.reduce((x, v) => x + v, 0) / rpm.length;
  assert.ok(close(rpmMean, s.orders.engine_speed_rpm, 0.05 * s.orders.engine_speed_rpm), `input speed ${rpmMean} rpm, engine ${s.orders.engine_speed_rpm} rpm`);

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
  await page.locator('#nvh-views section').nth(1).screenshot({ path: join(shots, 'nvh-rattle.png') });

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
  await page.locator('#nvh-views section').nth(2).screenshot({ path: join(shots, 'nvh-listen.png') });

  // ---- accessibility of the three cards, everything loaded (axe-core, as a11y.test.mjs)
  await page.addScriptTag({ path: createRequire(import.meta.url).resolve('axe-core/axe.min.js') });
  // (the Spectra card in dB with A-weighting, the fine map and the angles about the mean rotation)
  await page.selectOption('#spectrum-scale', 'db');
  await page.check('#spectrum-aweighting');
  await page.selectOption('#history-group', 'vibration');
  const found = await page.evaluate(async () => (await window.axe.run({ include: [['#nvh-views'], ['section[aria-labelledby="h-spectra"]'], ['section[aria-labelledby="h-tf"]'], ['section[aria-labelledby="h-history"]']] }, { resultTypes: ['violations'] })).violations
    .filter((v) => ['serious', 'critical'].includes(v.impact)).map((v) => `${v.impact} ${v.id} at ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`));
  assert.deepEqual(found, [], 'axe: nothing serious or critical in the NVH cards, the spectra in dB, the map and the angles');
  assert.deepEqual(problems, []);
  await context.close();
});
