// The page explains what it shows (issue 13): the viscosity an oil temperature gives (the
// same number the server runs with), the estimate of run time and result size before Run,
// the definition of every metric next to the table, mode shapes whose bars are neither cut
// off nor mix rad and m on one scale, the input speed in rpm, and what the recent runs list.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { withServers, openPage, field, ready, nextSubmission, artifacts } from './harness.mjs';

const env = withServers();

/** Submits a configuration through the API and waits for its result summary. */
async function runToEnd(context, config) {
  const job = await (await context.request.post(`${env.server.base}/api/v1/simulations`, { data: config })).json();
  for (let i = 0; i < 1200; i++) {
    const s = await (await context.request.get(`${env.server.base}/api/v1/simulations/${job.id}`)).json();
    if (s.status === 'succeeded') break;
    assert.ok(['queued', 'running'].includes(s.status), `run ended ${s.status}: ${JSON.stringify(s.error)}`);
    await new Promise((r) => setTimeout(r, 100));
  }
  return { id: job.id, result: await (await context.request.get(`${env.server.base}/api/v1/simulations/${job.id}/result`)).json() };
}

const short = (config) => {
  const c = structuredClone(config);
  Object.assign(c.simulation, { duration_s: 0.03, discard_s: 0.01 });
  return c;
};

test('the viscosity shown at an oil temperature is the one the server runs with', { timeout: 180_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser);
  await ready(page, `${env.server.base}/`);
  const reference = JSON.parse(await page.inputValue('#json-editor'));
  await page.check('input[name="lub-mode"][value="vt"]');
  await field(page, 'lubricant.viscosity_temperature.oil_temperature_c').fill('70');
  const out = page.locator('#oil-viscosity');
  const shown = Number(await out.getAttribute('data-eta-pa-s'));
  assert.ok(shown > 0 && shown < reference.lubricant.viscosity_pa_s, `70 °C thins the oil: ${shown}`);
  assert.match(await out.innerText(), /At 70 °C the oil has η₀ = [\d.]+ Pa·s \(ν = [\d.]+ cSt\)/);
  // it follows the inputs
  await field(page, 'lubricant.viscosity_temperature.oil_temperature_c').fill('20');
  assert.ok(Number(await out.getAttribute('data-eta-pa-s')) > shown * 2, 'colder oil, thicker');
  await field(page, 'lubricant.viscosity_temperature.oil_temperature_c').fill('70');
  await page.locator('fieldset[data-group="lubricant"]').screenshot({ path: join(artifacts, 'viscosity-field.png') });

  // what the server uses: the needle-bearing drag torque of each gear (a run's metrics) is
  // proportional to the viscosity (Petrov: T = pi eta l r^3 omega / C), so a run by the
  // temperature line against a run at the reference viscosity gives the server's viscosity
  const byTemperature = short(JSON.parse(await page.inputValue('#json-editor')));
  const byViscosity = short(reference);
  const [a, b] = await Promise.all([runToEnd(context, byTemperature), runToEnd(context, byViscosity)]);
  for (const gear of ['1st', '3rd', 'reverse']) {
    const ta = a.result.metrics.gears[gear].drag_torque_n_m, tb = b.result.metrics.gears[gear].drag_torque_n_m;
    const server = reference.lubricant.viscosity_pa_s * ta / tb;
    assert.ok(Math.abs(shown / server - 1) < 1e-9, `${gear}: page ${shown} Pa s, server ${server} Pa s`);
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('an estimate before Run; metric definitions at the table; mode shapes per unit; speed in rpm; recent runs', { timeout: 240_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser);
  await ready(page, `${env.server.base}/`);
  const estimate = page.locator('#run-estimate');
  const cfg = JSON.parse(await page.inputValue('#json-editor')).simulation;
  const samples = Math.floor((cfg.duration_s - cfg.discard_s) * cfg.sample_rate_hz + 1e-9) + 1;
  assert.match(await estimate.innerText(), new RegExp(`${samples.toLocaleString('en')} samples per channel`));
  assert.match(await estimate.innerText(), /about [\d.]+ s of computing .* MB of result files/);
  const secondsRef = Number(await estimate.getAttribute('data-seconds'));
  const bytesRef = Number(await estimate.getAttribute('data-bytes'));
  await field(page, 'simulation.duration_s').fill(String(cfg.duration_s * 2));
  assert.ok(Math.abs(Number(await estimate.getAttribute('data-seconds')) / secondsRef - 2) < 1e-9, 'time scales with the simulated time');
  assert.ok(Number(await estimate.getAttribute('data-bytes')) > bytesRef * 2, 'size with the recorded samples');
  await field(page, 'simulation.duration_s').fill('0.05');
  await field(page, 'simulation.discard_s').fill('0.01');
  await field(page, 'simulation.sample_rate_hz').fill('12000');
  assert.match(await estimate.innerText(), /481 samples per channel/);
  const [bar, est] = await Promise.all([page.locator('.toolbar.sticky').boundingBox(), estimate.boundingBox()]);
  await page.screenshot({ path: join(artifacts, 'estimate.png'), clip: { x: bar.x, y: bar.y, width: Math.max(bar.width, est.width), height: est.y + est.height - bar.y + 4 } });
  await page.fill('#f-name', 'explain test');

  const submitted = nextSubmission(page);
  await page.click('#run-button');
  const job = await (await submitted).json();
  await page.waitForSelector('#metrics-table tbody tr', { timeout: 120_000 });

  // every column header points to a definition shown under the table
  const heads = await page.$$eval('#metrics-table thead th[aria-describedby]', (ths) => ths.map((th) => {
    const def = document.getElementById(th.getAttribute('aria-describedby'));
    return { head: th.innerText, term: def?.innerText, text: def?.nextElementSibling?.innerText ?? '' };
  }));
  assert.equal(heads.length, 11, JSON.stringify(heads));
  for (const d of heads) assert.ok(d.term && d.text.length > 40, `defined: ${JSON.stringify(d)}`);
  const defs = await page.innerText('#metric-definitions');
  assert.match(defs, /at least one impact per engine cycle/);
  assert.match(defs, /falls below 5 µm after having risen above 10 µm/);
  assert.match(defs, /½ \(I_w \/ r_bw²\) v²/);
  assert.match(defs, /R > 1/);
  await page.locator('#h-metrics').locator('..').screenshot({ path: join(artifacts, 'metric-definitions.png') });

  // the modes: every bar inside its cell, angles and displacements each on their own scale
  for (const width of [1440, 1280, 1024]) {
    await page.setViewportSize({ width, height: 900 });
    await page.waitForTimeout(200);
    const cut = await page.$$eval('#modes-table svg.shape', (svgs) => svgs.map((s) => {
      const box = s.getBoundingClientRect();
      const scroll = s.closest('.table-scroll');
      const outer = scroll.getBoundingClientRect();
      return { right: box.right, limit: outer.right, overflow: scroll.scrollWidth - scroll.clientWidth };
    }).filter((b) => b.right > b.limit + 1 || b.overflow > 1));
    assert.deepEqual(cut, [], `no shape is cut at ${width} px`);
  }
  const labels = await page.$$eval('#modes-table svg.shape', (svgs) => svgs.map((s) => s.getAttribute('aria-label')));
  assert.ok(labels.length > 0);
  for (const l of labels) {
    assert.match(l, /angles \(rad, relative to the largest, .* rad\): .*displacements \(m, relative to the largest, .* m\): .*x2 -?[\d.]+, y2 -?[\d.]+/, l);
  }
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.locator('#h-modes').locator('..').screenshot({ path: join(artifacts, 'modes.png') });

  // the input speed in rpm about the idle speed of the run
  await page.selectOption('#history-group', 'speed');
  await page.waitForFunction(() => document.querySelector('#history-plot')?.__plot?.series?.[1]?.label === 'speed_in'
    && document.querySelector('#history-plot').__plot.data[1].some((v) => v != null));
  const speeds = await page.$eval('#history-plot', (el) => el.__plot.data[1].filter((v) => v != null));
  const mean = speeds.reduce((a, v) => a + v, 0) / speeds.length;
  const rpm = JSON.parse(await page.inputValue('#json-editor')).excitation.mean_speed_rpm;
  assert.ok(Math.abs(mean / rpm - 1) < 0.1, `input speed ${mean} rpm about ${rpm} rpm`);
  assert.match(await page.$eval('#history-plot', (el) => el.__plot.axes[1].label), /rpm/);

  // recent runs: the name, key parameters (from each job's configuration), the total rattle
  // power of a run this browser has opened, the dates
  const total = (await (await context.request.get(`${env.server.base}/api/v1/simulations/${job.id}/result`)).json()).metrics.total_rattle_power_w;
  await page.click('#tab-runs');
  const row = page.locator(`#runs-body tr[data-id="${job.id}"]`);
  await row.waitFor();
  await page.waitForFunction((id) => /rpm/.test(document.querySelector(`#runs-body tr[data-id="${id}"] .params`)?.textContent ?? ''), job.id);
  const text = await row.innerText();
  assert.match(text, /explain test/);
  assert.match(text, new RegExp(`${rpm} rpm, η₀ [\\d.]+ Pa·s, 0\\.05 s`));
  const shownPower = await row.locator('.power').innerText();
  assert.ok(Math.abs(Number(shownPower.replace(/ W$/, '').replace('e', 'e')) / total - 1) < 1e-3 || (total === 0 && shownPower === '0 W'), `power ${shownPower} against ${total}`);
  assert.match(text, /\d{4}.*\d{4}/, 'submitted and finished dates');
  await page.screenshot({ path: join(artifacts, 'recent-runs.png') });
  assert.deepEqual(problems, []);
  await context.close();
});
