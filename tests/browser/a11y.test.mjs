// Accessibility (issue 13): axe-core (pinned in package.json and its lockfile) on every tab of
// the page, in the states a person meets: the configuration (by viscosity and by oil
// temperature, with the token field and with validation problems shown), the recent runs,
// a result, a result compared with a second run, and the printable report. No serious or critical finding is allowed; the others are printed.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { withServers, openPage, field, ready, nextSubmission } from './harness.mjs';

const axePath = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const env = withServers();

/** Runs axe on the page; returns the serious and critical violations, prints the others. */
async function audit(page, what) {
  if (!(await page.evaluate(() => typeof window.axe === 'object'))) await page.addScriptTag({ path: axePath });
  const { violations, passes } = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  assert.ok(passes.length > 20, `axe ran its rules (${passes.length} passed)`);
  for (const v of violations.filter((x) => !['serious', 'critical'].includes(x.impact))) {
    console.log(`axe (${what}), ${v.impact}: ${v.id} at ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  }
  return violations.filter((v) => ['serious', 'critical'].includes(v.impact))
    .map((v) => `${what}: ${v.impact} ${v.id} (${v.help}) at ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
}

test('axe finds nothing serious or critical on any tab', { timeout: 240_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser, { expectedStatus: [422], bypassCSP: true });
  await ready(page, `${env.server.base}/`);
  const found = [];
  found.push(...await audit(page, 'Configure'));

  await page.check('input[name="lub-mode"][value="vt"]');
  await page.click('#show-token');
  await page.click('#modal-button');
  await page.waitForFunction(() => !/Computing/.test(document.getElementById('modal-body').innerText));
  found.push(...await audit(page, 'Configure, oil temperature, token field, modes'));

  await field(page, 'gear_pairs.3rd.backlash_um').fill('-5');
  await field(page, 'simulation.discard_s').fill('1,5');
  await page.click('#run-button');
  await page.locator('#general-errors').waitFor({ state: 'visible' });
  found.push(...await audit(page, 'Configure, problems found in the page'));
  await field(page, 'simulation.discard_s').fill('0.01');
  const refused = nextSubmission(page);
  await page.click('#run-button');
  assert.equal((await refused).status(), 422);
  await page.locator('#f-gear_pairs_3rd_backlash_um-err').waitFor({ state: 'visible' });
  found.push(...await audit(page, 'Configure, problems found by the server'));

  await field(page, 'gear_pairs.3rd.backlash_um').fill('110');
  await field(page, 'simulation.duration_s').fill('0.05');
  const submitted = nextSubmission(page);
  await page.click('#run-button');
  const job = await (await submitted).json();
  await page.waitForSelector('#metrics-table tbody tr', { timeout: 120_000 });
  await page.waitForSelector('#history-plot[data-loaded]');
  found.push(...await audit(page, 'Result'));

  // compare with a second run (a different name), then the printable report
  const second = await context.request.post(`${env.server.base}/api/v1/simulations`, {
    data: { ...JSON.parse(await page.inputValue('#json-editor')), name: 'second design' },
  });
  const other = await second.json();
  for (let i = 0; i < 1200; i++) {
    const s = await (await context.request.get(`${env.server.base}/api/v1/simulations/${other.id}`)).json();
    if (s.status === 'succeeded') break;
    await new Promise((r) => setTimeout(r, 100));
  }
  await page.fill('#compare-link', other.id);
  await page.click('#compare-add');
  await page.waitForSelector('#compare-table');
  await page.waitForSelector('#history-plot[data-runs="2"]');
  found.push(...await audit(page, 'Result, compared with a second run'));
  await page.click('#report-button');
  await page.waitForSelector('#report-view[data-ready]');
  found.push(...await audit(page, 'Printable report'));
  await page.click('#report-close');

  await page.click('#tab-runs');
  await page.waitForSelector(`#runs-body a[href="/r/${job.id}"]`);
  found.push(...await audit(page, 'Recent runs'));

  await page.click('#tab-study');
  await page.waitForSelector('#study-builder #study-pick');
  found.push(...await audit(page, 'Study builder'));
  // a small grid study, opened by its share link once its maps are drawn
  const base = await (await context.request.get(`${env.server.base}/api/v1/reference-config`)).json();
  base.simulation.duration_s = 0.2;
  base.simulation.discard_s = 0.05;
  const created = await context.request.post(`${env.server.base}/api/v1/studies`, {
    data: { name: 'axe', kind: 'grid', base, parameters: [
      { path: 'gear_pairs.3rd.backlash_um', values: [100, 120] },
      { path: 'excitation.mean_speed_rpm', values: [750, 850] }] },
  });
  assert.equal(created.status(), 202);
  const study = await created.json();
  await page.goto(`${env.server.base}/s/${study.id}`);
  await page.waitForSelector('#study-map');
  await page.waitForSelector('#study-margin-map');
  found.push(...await audit(page, 'Study view'));

  assert.deepEqual(found, []);
  assert.deepEqual(problems, []);
  await context.close();
});
