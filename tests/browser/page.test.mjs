// End-to-end test of the page in Debian's headless Chromium, against the real server:
// `rattle serve` on port 0 with a temporary SQLite database, serving web/.
//
//   node --test tests/browser/          (after `npm ci` here and in web/, and cargo build)
//
// RATTLE_BIN overrides the binary (default target/debug/rattle). Screenshots of the result
// view go to tests/browser/artifacts/.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { withServers, openPage as open, field, artifacts } from './harness.mjs';

const env = withServers();

/** A new context and page that fail the test on any page error or failed request. */
const openPage = (viewport) => open(env.browser, { viewport });

/** Number of canvas pixels close to a colour (the plot's first series is #0072B2). */
async function pixelsOfColour(page, selector, [r, g, b]) {
  return page.$eval(selector, (el, [r, g, b]) => {
    const canvas = el.querySelector('canvas');
    const ctx = canvas.getContext('2d');
    const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - r) < 40 && Math.abs(data[i + 1] - g) < 40 && Math.abs(data[i + 2] - b) < 40 && data[i + 3] > 128) n++;
    }
    return n;
  }, [r, g, b]);
}

/** Finite values per series of the uPlot instance of a plot box (index 0 is x). */
async function seriesData(page, selector) {
  return page.$eval(selector, (el) => {
    const u = el.__plot;
    return u.series.map((s, i) => ({
      label: s.label,
      show: s.show,
      finite: i === 0 ? u.data[0].length : u.data[i].filter((v) => v != null && Number.isFinite(v)).length,
      positive: i === 0 ? 0 : u.data[i].filter((v) => v > 0).length,
    }));
  });
}

test('configure, run a short reference run, read the spectra, share the link', { timeout: 300_000 }, async () => {
  const { base } = env.server;
  const { context, page, problems } = await openPage();
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready="true"]');

  // the reference gearbox is loaded into the form and the JSON editor
  const backlash = field(page, 'gear_pairs.1st.backlash_um');
  await assert.doesNotReject(backlash.waitFor());
  assert.equal(await backlash.inputValue(), '150');
  assert.match(await page.inputValue('#json-editor'), /"backlash_um": 150/);
  await page.screenshot({ path: join(artifacts, 'configure-1440.png'), fullPage: true });

  // change parameters: a parameter of the model, and the run length for a quick run
  await backlash.fill('140');
  await field(page, 'excitation.mean_speed_rpm').fill('800');
  await field(page, 'simulation.duration_s').fill('0.05');
  await field(page, 'simulation.discard_s').fill('0.01');
  const json = JSON.parse(await page.inputValue('#json-editor'));
  assert.equal(json.gear_pairs['1st'].backlash_um, 140, 'the form edit reaches the configuration JSON');
  assert.equal(json.excitation.mean_speed_rpm, 800);
  assert.equal(json.simulation.duration_s, 0.05);

  // record every value the progress bar takes
  await page.evaluate(() => {
    const bar = document.getElementById('run-progress');
    window.progressLog = [];
    new MutationObserver(() => window.progressLog.push(Number(bar.value)))
      .observe(bar, { attributes: true, attributeFilter: ['value'] });
  });
  const submitted = page.waitForResponse((r) => r.url().endsWith('/api/v1/simulations') && r.request().method() === 'POST');
  await page.click('#run-button');
  const response = await submitted;
  assert.equal(response.status(), 202, `submission answered ${response.status()}: ${await response.text()}`);
  const job = await response.json();
  assert.ok(job.id, 'the 202 body names the job');
  assert.match(response.request().headers()['idempotency-key'] ?? '', /^[0-9a-f]{32}$/, 'each submission carries an Idempotency-Key');
  await assert.doesNotReject(page.locator('#run-status').waitFor({ state: 'visible' }));

  // the finished run opens its share URL with the metrics
  await page.waitForURL(`**/r/${job.id}`, { timeout: 240_000 });
  await page.waitForSelector('#metrics-table tbody tr');
  const progress = await page.evaluate(() => window.progressLog);
  assert.ok(progress.length >= 1, 'the progress bar was updated');
  for (let i = 1; i < progress.length; i++) assert.ok(progress[i] >= progress[i - 1], `progress never goes back: ${progress}`);
  assert.equal(Math.max(...progress), 1, `progress ends full: ${progress}`);
  assert.equal(await page.$eval('#run-progress', (el) => el.value), 1);
  console.log(`progress values seen: ${progress.map((v) => v.toFixed(2)).join(' ')}`);
  assert.ok(progress.length >= 2 && Math.min(...progress) < 1, `the bar advanced from below full: ${progress}`);

  // metrics: a row per gear, rattling gears marked
  const rows = await page.$$eval('#metrics-table tbody tr', (trs) => trs.map((tr) => ({ gear: tr.dataset.gear, rattling: tr.classList.contains('rattling'), text: tr.innerText })));
  assert.deepEqual(rows.map((r) => r.gear), ['1st', '2nd', '3rd', '4th', '5th', '6th', 'reverse']);
  const result = await (await context.request.get(`${base}/api/v1/simulations/${job.id}/result`)).json();
  assert.deepEqual(rows.filter((r) => r.rattling).map((r) => r.gear), result.metrics.rattling_gears, 'the highlighted rows are the rattling gears');
  assert.ok(rows.every((r) => /\d/.test(r.text)));

  // spectra drawn with data: series hold positive amplitudes and the canvas shows them
  await page.waitForSelector('#spectrum-plot canvas');
  const spectra = await seriesData(page, '#spectrum-plot');
  assert.deepEqual(spectra.slice(1).map((s) => s.label), ['x1', 'y1', 'x2', 'y2']);
  assert.ok(spectra[0].finite > 20, `frequency points: ${spectra[0].finite}`);
  for (const s of spectra.slice(1)) assert.ok(s.positive > 20, `${s.label} has amplitudes: ${JSON.stringify(s)}`);
  assert.ok(Number(await page.getAttribute('#spectrum-plot', 'data-points')) > 80);
  assert.ok(await pixelsOfColour(page, '#spectrum-plot', [0, 114, 178]) > 100, 'the x1 line is drawn on the canvas');

  // the page draws the summary's sections: plot-resolution spectra, modes, maps
  assert.ok(result.spectra?.channels?.x1, 'the summary has spectra');
  assert.equal(result.time_histories.channels, undefined, 'the summary holds no sampled data');
  const elastic = (result.modal?.modes ?? []).filter((m) => !m.rigid_body && m.frequency_hz > 0).length;
  assert.match(await page.innerText('#spectra-side'), new RegExp(`Natural frequencies \\(${elastic}\\)`));
  if (result.modal?.modes?.length) {
    assert.equal(await page.locator('#modes-table tbody tr').count(), result.modal.modes.length);
  } else {
    assert.match(await page.innerText('#h-modes + *'), /not available/);
  }

  // channel toggle hides a series; log frequency re-draws with data
  await page.uncheck('input[data-channel="x1"]');
  assert.equal((await seriesData(page, '#spectrum-plot'))[1].show, false);
  await page.check('input[data-channel="x1"]');
  await page.check('#spectrum-logx');
  assert.ok((await seriesData(page, '#spectrum-plot'))[1].positive > 20);
  // zoom with the keyboard narrows the frequency range
  const before = await page.$eval('#spectrum-plot', (el) => el.__plot.scales.x.max - el.__plot.scales.x.min);
  await page.uncheck('#spectrum-logx');
  await page.focus('#spectrum-plot');
  await page.keyboard.press('+');
  const afterZoom = await page.$eval('#spectrum-plot', (el) => el.__plot.scales.x.max - el.__plot.scales.x.min);
  assert.ok(afterZoom < before * 0.6, `zoom: ${before} -> ${afterZoom}`);
  await page.keyboard.press('0');
  // the readout cursor moves by keyboard and reads values
  await page.keyboard.press('Shift+ArrowRight');
  const readout = await page.$$eval('#spectrum-plot .u-legend .u-value', (els) => els.map((e) => e.textContent));
  assert.match(readout[0], /\d/, `frequency readout: ${readout}`);
  assert.match(readout[1], /\d/, `x1 readout: ${readout}`);

  // time histories (fetched from the channel endpoint) and the time-frequency map have data
  await page.waitForSelector('#history-plot[data-loaded]');
  const history = await seriesData(page, '#history-plot');
  assert.ok(history[0].finite > 100 && history[1].finite > 100, `time history points: ${JSON.stringify(history.slice(0, 2))}`);
  assert.ok(Number(await page.getAttribute('#tf-canvas', 'data-cells')) > 10);

  const metricsText = await page.innerText('#metrics-table');
  // the run is listed among the recent runs
  await page.click('#tab-runs');
  await page.waitForSelector(`#runs-body a[href="/r/${job.id}"]`);
  assert.match(await page.innerText('#runs-body'), /succeeded/);
  await page.click('#tab-result');
  await page.waitForURL(`**/r/${job.id}`);
  await page.screenshot({ path: join(artifacts, 'result-1440.png'), fullPage: true });
  // a new width re-fetches the time histories at that width, and a newer request aborts an
  // older one (by design): each size waits for its own fetch, so none is cut off (an aborted
  // request counts as a failed one here)
  const resized = async (viewport) => {
    const loaded = Number(await page.getAttribute('#history-plot', 'data-loaded'));
    await page.setViewportSize(viewport);
    await page.waitForFunction((n) => Number(document.querySelector('#history-plot').dataset.loaded) > n, loaded);
  };
  await resized({ width: 1280, height: 720 });
  await page.screenshot({ path: join(artifacts, 'result-laptop-1280.png'), fullPage: false });
  await resized({ width: 2560, height: 1440 });
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(artifacts, 'result-monitor-2560.png'), fullPage: true });

  // share: the permanent link opens the same result for someone else
  const link = await page.inputValue('#share-link');
  assert.equal(link, `${base}/r/${job.id}`);
  const jsonHref = await page.getAttribute('#download-json', 'href');
  const downloaded = await (await context.request.get(new URL(jsonHref, base).href)).json();
  assert.deepEqual(downloaded.metrics, result.metrics, 'the JSON download is the result');
  const csvHref = await page.getAttribute('a.csv[href*="time-histories"]', 'href');
  const csv = await (await context.request.get(new URL(csvHref, base).href)).text();
  const csvLines = csv.trim().split('\n');
  assert.match(csvLines[0], /^time_s,/);
  assert.equal(csvLines.length, result.time_histories.sample_count + 1, 'a CSV row per sample');
  const parquetHref = await page.getAttribute('a.parquet[href*="time-histories"]', 'href');
  const parquet = await context.request.get(new URL(parquetHref, base).href);
  assert.equal(parquet.headers()['content-type'], 'application/vnd.apache.parquet');
  assert.equal((await parquet.body()).subarray(0, 4).toString(), 'PAR1');

  const other = await openPage({ width: 1366, height: 768 });
  await other.page.goto(link);
  await other.page.waitForSelector('#metrics-table tbody tr');
  assert.equal(await other.page.innerText('#metrics-table'), metricsText, 'the share link shows the same metrics');
  assert.equal(await other.page.getAttribute('#tab-result', 'aria-selected'), 'true');
  // comparing needs another run (compare.test.mjs): the open run itself is refused
  await other.page.fill('#compare-link', link);
  await other.page.click('#compare-add');
  await other.page.waitForFunction(() => /already in the comparison/.test(document.getElementById('compare-status').textContent));
  await other.page.screenshot({ path: join(artifacts, 'share-overlay-1366.png'), fullPage: true });
  // the shared result opens its configuration for editing: the edits made above
  await other.page.click('#result-header button:has-text("Edit this configuration")');
  await other.page.waitForURL(`${base}/`);
  assert.equal(await field(other.page, 'gear_pairs.1st.backlash_um').inputValue(), '140');
  assert.equal(await field(other.page, 'excitation.mean_speed_rpm').inputValue(), '800');
  assert.equal(JSON.parse(await other.page.inputValue('#json-editor')).simulation.duration_s, 0.05);
  assert.deepEqual(other.problems, []);
  await other.context.close();

  assert.deepEqual(problems, []);
  await context.close();
});

test('an invalid value shows the API error next to its field', { timeout: 120_000 }, async () => {
  const { base } = env.server;
  const { context, page, problems } = await openPage();
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready="true"]');
  // the modes of the configuration in the form (POST /api/v1/modal): a table, or the
  // server's reason when this model version has no modal analysis
  const modal = page.waitForResponse((r) => r.url().endsWith('/api/v1/modal'));
  await page.click('#modal-button');
  const modalResponse = await modal;
  if (modalResponse.ok()) {
    await page.waitForSelector('#config-modes-table tbody tr');
  } else {
    const problem = await modalResponse.json();
    await page.waitForFunction((t) => document.getElementById('modal-body').innerText.includes(t), problem.detail ?? problem.title);
  }

  // the lubricant by oil temperature: the viscosity line replaces the fixed viscosity
  await page.check('input[name="lub-mode"][value="vt"]');
  await field(page, 'lubricant.viscosity_temperature.oil_temperature_c').fill('60');
  const lub = JSON.parse(await page.inputValue('#json-editor')).lubricant;
  assert.equal(lub.viscosity_pa_s, undefined);
  assert.equal(lub.viscosity_temperature.oil_temperature_c, 60);
  assert.equal(lub.viscosity_temperature.points.length, 2);

  const input = field(page, 'gear_pairs.3rd.backlash_um');
  await input.fill('-5');
  await field(page, 'excitation.orders[0].amplitude_rpm').fill('-1');
  const answered = page.waitForResponse((r) => r.url().endsWith('/api/v1/simulations') && r.request().method() === 'POST');
  await page.click('#run-button');
  const response = await answered;
  assert.equal(response.status(), 422);
  assert.match(response.headers()['content-type'], /application\/problem\+json/);
  const body = await response.json();
  assert.ok(body.errors.some((e) => e.field === 'gear_pairs.3rd.backlash_um'), JSON.stringify(body));

  const error = page.locator('#f-gear_pairs_3rd_backlash_um-err');
  await error.waitFor({ state: 'visible' });
  // (the page writes the unit µm where the API writes um, issue 13)
  const apiMessage = body.errors.find((e) => e.field === 'gear_pairs.3rd.backlash_um').message.replace(/\bum\b/g, 'µm');
  assert.ok((await error.innerText()).includes(apiMessage), 'the API message is shown');
  assert.equal(await input.getAttribute('aria-invalid'), 'true');
  // next to the field: the message sits in the same table cell as the input, just below it
  assert.ok(await page.$eval('#f-gear_pairs_3rd_backlash_um', (el) => el.parentElement.contains(document.getElementById('f-gear_pairs_3rd_backlash_um-err'))));
  const [ib, eb] = await Promise.all([input.boundingBox(), error.boundingBox()]);
  assert.ok(eb.y >= ib.y + ib.height - 1 && eb.y - (ib.y + ib.height) < 40 && Math.abs(eb.x - ib.x) < 40, `error box ${JSON.stringify(eb)} below input ${JSON.stringify(ib)}`);
  // the other named field is marked too, and the rest of the form is not
  const orderError = body.errors.find((e) => e.field === 'excitation.orders[0].amplitude_rpm');
  if (orderError) await page.locator('#f-excitation_orders_0__amplitude_rpm-err').waitFor({ state: 'visible' });
  assert.equal(await field(page, 'gear_pairs.2nd.backlash_um').getAttribute('aria-invalid'), null);
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), 'gear_pairs.3rd.backlash_um', 'focus moves to the first field named');
  await page.screenshot({ path: join(artifacts, 'field-error.png') });

  // correcting the value clears its message
  await input.fill('110');
  assert.equal(await error.isVisible(), false);
  assert.deepEqual(problems, []);
  await context.close();
});

test('a result with 100 000-sample series draws from envelopes and fetches each zoomed window', { timeout: 120_000 }, async () => {
  const { base } = env.server;
  const { context, page, problems } = await openPage();
  // a synthetic run served in place of the API's, under an id the server does not know: its
  // summary, and a channel endpoint that answers envelopes as the server does
  const n = 100_000, fs = 12_000;
  const time_s = Array.from({ length: n }, (_, i) => i / fs);
  const wave = (f, a, k) => time_s.map((t) => a * Math.sin(2 * Math.PI * f * t + k) + 0.1 * a * Math.sin(2 * Math.PI * 7.3 * f * t));
  const channels = { x1: wave(173, 1e-6, 0), y1: wave(293, 8e-7, 1), x2: wave(466, 5e-7, 2), y2: wave(506, 4e-7, 3) };
  // one spike in x1 that a decimation by sampling would lose
  channels.x1[54_321] = 5e-6;
  const gears = ['1st', '2nd', '3rd', '4th', '5th', '6th', 'reverse'];
  const gm = { impacts_per_cycle_drive: 1, impacts_per_cycle_coast: 2, mean_impact_velocity_m_s: 0.02, rattle_power_w: 0.01, rms_acceleration_rad_s2: 700, peak_acceleration_rad_s2: 3e4, min_film_drive_m: 1e-7, min_film_coast_m: 2e-7, rattle_ratio: 4, rattles: true };
  const summary = {
    model_version: 'synthetic',
    metrics: { gears: Object.fromEntries(gears.map((g) => [g, gm])), rattling_gears: gears, engine_cycles: 55, recorded_s: n / fs, total_rattle_power_w: 0.07, film_floor_steps: 0 },
    time_histories: { sample_rate_hz: fs, sample_count: n, start_s: 0, end_s: time_s[n - 1] },
    channels: Object.keys(channels).map((name) => ({ name, unit: 'm', kind: 'time_history', group: 'displacement', axis: 'time_s', sample_rate_hz: fs, sample_count: n, first: 0, last: time_s[n - 1] })),
    geometry: Object.fromEntries(gears.map((g, i) => [g, { mesh_frequency_hz: 100 + 60 * i }])),
  };
  const requested = [];
  await page.route('**/r/synthetic-big', async (r) => r.fulfill({ response: await r.fetch({ url: `${base}/` }) }));
  await page.route('**/api/v1/simulations/synthetic-big', (r) => r.fulfill({ json: { id: 'synthetic-big', status: 'succeeded', progress: 1 } }));
  await page.route('**/api/v1/simulations/synthetic-big/result', (r) => r.fulfill({ json: summary }));
  await page.route('**/api/v1/simulations/synthetic-big/channels/*', (r) => {
    const url = new URL(r.request().url());
    const name = decodeURIComponent(url.pathname.split('/').pop());
    const q = url.searchParams;
    const i0 = Math.max(0, Math.ceil(Number(q.get('from_s') ?? 0) * fs - 1e-9));
    const i1 = Math.min(n - 1, Math.floor(Number(q.get('to_s') ?? time_s[n - 1]) * fs + 1e-9));
    const values = channels[name].slice(i0, i1 + 1), t = time_s.slice(i0, i1 + 1);
    const points = Number(q.get('points'));
    requested.push({ name, i0, i1, points, format: q.get('format') });
    const m = values.length;
    // as the server answers format=f32: little-endian floats described by headers
    const headers = { 'x-rattle-window-samples': String(m), 'x-rattle-axis-start': String(t[0]), 'x-rattle-axis-step': String(1 / fs), 'x-rattle-layout': 'samples' };
    let out = values;
    if (m > 2 * points) {
      out = [];
      for (let b = 0; b < points; b++) {
        const s = Math.floor((b * m) / points), e = Math.floor(((b + 1) * m) / points);
        let lo = Infinity, hi = -Infinity;
        for (let k = s; k < e; k++) { lo = Math.min(lo, values[k]); hi = Math.max(hi, values[k]); }
        out.push(lo, hi);
      }
      headers['x-rattle-layout'] = 'min-max';
    }
    return r.fulfill({ body: Buffer.from(new Float32Array(out).buffer), contentType: 'application/octet-stream', headers });
  });
  const t0 = Date.now();
  await page.goto(`${base}/r/synthetic-big`);
  await page.waitForSelector('#metrics-table tbody tr');
  await page.waitForSelector('#history-plot[data-loaded="1"] canvas');
  console.log(`100k samples x 4 channels from envelopes: page ${Date.now() - t0} ms, first view ${await page.getAttribute('#result-view', 'data-first-view-ms')} ms`);
  // one request per shown channel, at the plot's width, for the whole run
  assert.equal(requested.length, 4);
  assert.ok(requested.every((q) => q.i0 === 0 && q.i1 === n - 1 && q.points >= 300 && q.points < 3000 && q.format === 'f32'), JSON.stringify(requested));
  const drawn = Number(await page.getAttribute('#history-plot', 'data-points'));
  assert.ok(drawn > 1000 && drawn <= 4 * 2 * requested[0].points + 8, `history points drawn: ${drawn}`);
  const yRange = await page.$eval('#history-plot', (el) => [el.__plot.scales.y.min, el.__plot.scales.y.max]);
  assert.ok(yRange[1] >= 4.99e-6 && yRange[0] <= -0.99e-6, `the spike and the peaks survive: ${yRange}`);
  // zoom steps: the local data are re-decimated at once, then the last view is fetched
  requested.length = 0;
  const zoomMs = await page.$eval('#history-plot', (el) => {
    const t = performance.now();
    for (let i = 0; i < 6; i++) el.dispatchEvent(new KeyboardEvent('keydown', { key: '+', bubbles: true }));
    return (performance.now() - t) / 6;
  });
  assert.ok(zoomMs < 250, `one zoom step took ${zoomMs} ms`);
  // the window has fewer samples than 2 per pixel: they come as samples, drawn as they are
  await page.waitForSelector('#history-plot[data-envelope="false"]');
  const span = await page.$eval('#history-plot', (el) => el.__plot.scales.x.max - el.__plot.scales.x.min);
  assert.ok(span < (n / fs) / 50, `zoomed to ${span} s`);
  const last = requested.slice(-4);
  assert.ok(requested.length < 4 * 6, `a burst of zoom steps does not fetch every step: ${requested.length} requests`);
  assert.ok(last.every((q) => q.i1 - q.i0 + 1 < n / 50), `the zoomed window is fetched: ${JSON.stringify(last)}`);
  await page.screenshot({ path: join(artifacts, 'big-result.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await context.close();
});

test('a long run can be cancelled from the status bar', { timeout: 120_000 }, async () => {
  const { base } = env.server;
  const { context, page, problems } = await openPage();
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready="true"]');
  await field(page, 'simulation.duration_s').fill('20'); // about 4 s of wall time: surely still running when the cancel lands
  const answered = page.waitForResponse((r) => r.url().endsWith('/api/v1/simulations') && r.request().method() === 'POST');
  await page.click('#run-button');
  const job = await (await answered).json();
  await page.locator('#cancel-run').waitFor({ state: 'visible' });
  const cancelled = page.waitForResponse((r) => r.url().endsWith(`/api/v1/simulations/${job.id}/cancel`));
  await page.click('#cancel-run');
  assert.ok((await cancelled).ok(), 'the cancel request is accepted');
  await page.waitForFunction(() => document.getElementById('run-status').dataset.status === 'cancelled', null, { timeout: 60_000 });
  assert.match(await page.innerText('#run-percent'), /cancelled/);
  const status = await (await context.request.get(`${base}/api/v1/simulations/${job.id}`)).json();
  assert.equal(status.status, 'cancelled');
  assert.deepEqual(problems, []);
  await context.close();
});
