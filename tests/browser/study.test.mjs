// End-to-end test of the Study tab (issue 11) in headless Chromium against the real server:
// a two-parameter grid built from the form fills its map in as the members finish, the
// margin map beside it, a cell opens its member's run, the share link shows the same maps;
// a Monte Carlo scatter shows its histogram, statistics and scatter plots.
//
//   cd tests/browser && node --test study.test.mjs   (after npm ci here and in web/, and
//                                                     cargo build -p rattle-server --bin rattle)
//
// STUDY_SCREENSHOTS=DIR writes the maps' screenshots there as well (docs/img for the docs).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { withServers, openPage as openIn, field, artifacts } from './harness.mjs';
import { fmt } from '../../web/js/dom.js';

const ctx = withServers();
const openPage = (viewport) => openIn(ctx.browser, viewport ? { viewport } : {});

const screenshots = [artifacts, process.env.STUDY_SCREENSHOTS].filter(Boolean);

/** Screenshot of an element into the artifacts (and STUDY_SCREENSHOTS). */
async function shoot(page, selector, name) {
  for (const dir of screenshots) await page.locator(selector).screenshot({ path: join(dir, name) });
}

/** The cells of a map: member index, state and value, in reading order. */
function cells(page, id) {
  return page.$$eval(`#${id} td[data-index]`, (tds) => tds.map((td) => ({
    index: Number(td.dataset.index),
    state: td.dataset.state,
    value: td.dataset.value === '' ? null : Number(td.dataset.value),
    href: td.querySelector('a').getAttribute('href'),
  })));
}

/** Short runs with their own run length, so that no member is reused from another test. */
async function shortRuns(page, discard, duration = 0.2) {
  await page.goto(`${ctx.server.base}/`);
  await page.waitForSelector('body[data-ready="true"]');
  await field(page, 'simulation.duration_s').fill(String(duration));
  await field(page, 'simulation.discard_s').fill(String(discard));
}

/** Picks a form field as a study parameter: the Configure tab, a click, back to the Study. */
async function pick(page, path) {
  await page.click('#study-pick');
  await page.locator('#pick-banner').waitFor({ state: 'visible' });
  assert.equal(await page.getAttribute('#tab-configure', 'aria-selected'), 'true');
  await field(page, path).click();
  await page.waitForSelector(`#study-params tr[data-path="${path}"]`);
  assert.equal(await page.getAttribute('#tab-study', 'aria-selected'), 'true');
  assert.equal(await page.locator('#pick-banner').isVisible(), false);
}

/**
 * The page's problems, less the time-history requests of a result view that the view itself
 * aborted: a hidden result tab re-fetches its time histories at the smallest plot width
 * (its plots resize to it when hidden) and opening the next run aborts that request. These
 * tests go from runs back to the study and on to other runs, which the page tests do not.
 */
const unexpected = (problems) => problems.filter((p) => !/^request failed: \S+\/channels\/\S+ net::ERR_ABORTED$/.test(p));

/** Adds a grid parameter by typing its path, with a list of values; returns its row. */
async function addByPath(page, path, values) {
  await page.fill('#study-path', path);
  await page.click('.add-path button[type="submit"]');
  const row = page.locator(`#study-params tr[data-path="${path}"]`);
  await row.locator('select').selectOption('values');
  await row.locator('input[data-key="values"]').fill(values);
  return row;
}

/** Clicks "Run study" and answers the submission's body (a study, 202). */
async function submitStudy(page) {
  const submitted = page.waitForResponse((r) => r.url().endsWith('/api/v1/studies') && r.request().method() === 'POST');
  await page.click('#study-submit');
  const response = await submitted;
  assert.equal(response.status(), 202, await response.text());
  return response.json();
}

test('a 2-parameter grid from the form fills in its map, opens members and is shared by link', { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage();
  // 0.4 s runs: a wave of members takes longer than the page's poll, so the map is seen
  // filling in
  await shortRuns(page, 0.05, 0.4);
  await page.click('#tab-study');

  // a preset fills the builder (and its base the form); then a study of our own
  const presets = await (await context.request.get(`${ctx.server.base}/api/v1/studies/presets`)).json();
  const envelope = presets.findIndex((p) => p.name === 'operating-envelope');
  await page.selectOption('#study-preset', String(envelope));
  await page.click('#study-load-preset');
  assert.equal(await page.locator('#study-params tbody tr[data-path]').count(), 2);
  assert.match(await page.innerText('#study-count'), /^9 members$/);
  assert.equal(Number(await page.inputValue('[data-path="lubricant.viscosity_temperature.oil_temperature_c"]')), 39.4, 'the preset base is in the form');
  await page.click('#study-params button[aria-label^="Remove"]');
  await page.click('#study-params button[aria-label^="Remove"]');
  await page.click('#tab-configure');
  await page.click('#reset-reference');
  await field(page, 'simulation.duration_s').fill('0.4');
  await field(page, 'simulation.discard_s').fill('0.05');
  await page.click('#tab-study');

  // picking can be left without a parameter (Escape)
  await page.click('#study-pick');
  await page.locator('#pick-banner').waitFor({ state: 'visible' });
  await page.keyboard.press('Escape');
  assert.equal(await page.getAttribute('#tab-study', 'aria-selected'), 'true');
  assert.equal(await page.locator('#study-params tbody tr[data-path]').count(), 0);

  // two parameters picked from the form: the firing order's speed fluctuation (2 values) x
  // the 3rd gear's needle-bearing clearance (3 values)
  await page.fill('#study-name', 'irregularity x clearance');
  await pick(page, 'excitation.orders[0].amplitude_rpm');
  const amplitude = page.locator('#study-params tr[data-path="excitation.orders[0].amplitude_rpm"]');
  await amplitude.locator('select').selectOption('values');
  await amplitude.locator('input[data-key="values"]').fill('20, 35');
  await pick(page, 'gear_pairs.3rd.needle_bearing.radial_clearance_um');
  const clearance = page.locator('#study-params tr[data-path="gear_pairs.3rd.needle_bearing.radial_clearance_um"]');
  await clearance.locator('input[data-key="start"]').fill('10');
  await clearance.locator('input[data-key="stop"]').fill('30');
  await clearance.locator('input[data-key="count"]').fill('3');
  assert.match(await page.innerText('#study-count'), /^6 members$/);
  // the estimate: waves of as many members as the server has workers, each 0.4 s simulated
  // at the measured wall time per simulated second
  const estimate = Number(await page.getAttribute('#study-count-box', 'data-estimate-s'));
  const health = await (await context.request.get(`${ctx.server.base}/healthz`)).json();
  const perSimulatedS = await page.evaluate(() => import('/js/study.js').then((m) => m.WALL_S_PER_SIMULATED_S));
  assert.ok(Math.abs(estimate - Math.ceil(6 / health.workers) * 0.4 * perSimulatedS) < 1e-9, `estimate ${estimate} s`);
  assert.match(await page.innerText('#study-estimate'), new RegExp(`on ${health.workers} workers?`));
  await shoot(page, '#study-builder', 'study-builder.png');

  // watch the simulated map: how many cells are filled at every change
  await page.evaluate(() => {
    window.filledLog = [];
    new MutationObserver(() => {
      const n = document.querySelectorAll('#study-map td[data-state="filled"]').length;
      const all = document.querySelectorAll('#study-map td[data-index]').length;
      if (all && window.filledLog.at(-1) !== n) window.filledLog.push(n);
    }).observe(document.getElementById('study-view'), { childList: true, subtree: true });
  });
  const { id } = await submitStudy(page);
  await page.waitForURL(`**/s/${id}`);
  // a screenshot while the map fills in (when a poll catches it part-way)
  const partial = await page.waitForFunction(() => {
    const n = document.querySelectorAll('#study-map td[data-state="filled"]').length;
    return (n > 0 && n < 6) || document.getElementById('study-view').dataset.status === 'succeeded' ? n : false;
  }, null, { timeout: 540_000, polling: 50 });
  if (await partial.jsonValue() < 6) await shoot(page, '#study-plots', 'study-grid-running.png');
  await page.waitForSelector('#study-view[data-status="succeeded"]', { timeout: 540_000 });
  const filled = await page.evaluate(() => window.filledLog);
  console.log(`filled cells seen: ${filled.join(' ')}`);
  assert.equal(filled[0], 0, `the map starts empty: ${filled}`);
  assert.equal(filled.at(-1), 6, `and ends full: ${filled}`);
  assert.ok(filled.length >= 3, `it fills in as members finish: ${filled}`);
  for (let i = 1; i < filled.length; i++) assert.ok(filled[i] > filled[i - 1], `cells only fill: ${filled}`);
  assert.match(await page.innerText('#study-progress-text'), /^6 of 6 members done/);
  await page.screenshot({ path: join(artifacts, 'study-view-1440.png'), fullPage: true });

  // the cells are the API's study view: the 3rd gear's rattle ratio, rows the amplitudes
  const study = await (await context.request.get(`${ctx.server.base}/api/v1/studies/${id}`)).json();
  const map = await cells(page, 'study-map');
  assert.deepEqual(map.map((c) => c.index), [0, 1, 2, 3, 4, 5]);
  assert.deepEqual(map.map((c) => c.value), study.summary.tables['3rd.rattle_ratio']);
  assert.deepEqual(map.map((c) => c.href), study.members.map((m) => `/r/${m.simulation_id}`));
  assert.deepEqual(await page.$$eval('#study-map tbody th', (ths) => ths.map((t) => Number(t.textContent))), [20, 35]);
  // the instant margin map beside it, with the model's margins
  const margin = await cells(page, 'study-margin-map');
  assert.deepEqual(margin.map((c) => c.value), study.summary.margins['3rd']);
  const [a, b] = [await page.locator('#study-map').boundingBox(), await page.locator('#study-margin-map').boundingBox()];
  assert.ok(b.x > a.x + a.width && Math.abs(b.y - a.y) < 80, `side by side: ${JSON.stringify([a, b])}`);
  // another metric: the impacts per cycle
  await page.selectOption('#study-metric', 'impacts_per_cycle');
  assert.deepEqual((await cells(page, 'study-map')).map((c) => c.value), study.summary.tables['3rd.impacts_per_cycle']);
  await page.selectOption('#study-metric', 'rattle_ratio');
  await shoot(page, '#study-plots', 'study-grid.png');

  // keyboard: one tab stop, the arrows move between the cells
  await page.focus('#study-map a[data-index="0"]');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowDown');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.index), '4');
  assert.equal(await page.$$eval('#study-map a[tabindex="0"]', (as) => as.length), 1);

  // the share link shows the same maps to someone else
  const link = await page.inputValue('#study-share-link');
  assert.equal(link, `${ctx.server.base}/s/${id}`);
  const other = await openPage({ width: 1366, height: 768 });
  await other.page.goto(link);
  await other.page.waitForSelector('#study-view[data-status="succeeded"] #study-map td[data-state="filled"]');
  assert.equal(await other.page.getAttribute('#tab-study', 'aria-selected'), 'true');
  assert.deepEqual(await cells(other.page, 'study-map'), map);
  assert.deepEqual(await cells(other.page, 'study-margin-map'), margin);
  assert.deepEqual(unexpected(other.problems), []);
  await other.context.close();

  // a cell opens its member's run (Enter on the focused cell)
  await page.keyboard.press('Enter');
  await page.waitForURL(`**/r/${study.members[4].simulation_id}`);
  await page.waitForSelector('#metrics-table tbody tr');
  // (the run's time histories in, or opening the next run would abort their requests)
  await page.waitForSelector('#history-plot[data-loaded]');
  // back: the study again
  await page.goBack();
  await page.waitForSelector('#study-map td[data-state="filled"]');
  await page.click('#study-margin-map a[data-index="2"]');
  await page.waitForURL(`**/r/${study.members[2].simulation_id}`);
  await page.waitForSelector('#metrics-table tbody tr');
  assert.deepEqual(unexpected(problems), []);
  await context.close();
});

test('a Monte Carlo scatter shows its histogram, statistics and scatter; a point opens its run', { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage();
  await shortRuns(page, 0.06);
  await page.click('#tab-study');
  await page.check('input[name="study-kind"][value="monte_carlo"]');
  await pick(page, 'gear_pairs.3rd.needle_bearing.radial_clearance_um');
  const row = page.locator('#study-params tr[data-path="gear_pairs.3rd.needle_bearing.radial_clearance_um"]');
  assert.equal(await row.locator('select').inputValue(), 'tolerance');
  await row.locator('select').selectOption('uniform');
  await row.locator('input[data-key="low"]').fill('10');
  await row.locator('input[data-key="high"]').fill('30');
  await page.fill('#study-samples', '6');
  await page.fill('#study-seed', '7');
  assert.match(await page.innerText('#study-count'), /^6 members$/);
  const { id, spec } = await submitStudy(page);
  assert.deepEqual(spec.parameters, [{ path: 'gear_pairs.3rd.needle_bearing.radial_clearance_um', distribution: { uniform: { low: 10, high: 30 } } }]);
  assert.equal(spec.samples, 6);
  assert.equal(spec.seed, 7);
  await page.waitForSelector('#study-view[data-status="succeeded"]', { timeout: 540_000 });
  const study = await (await context.request.get(`${ctx.server.base}/api/v1/studies/${id}`)).json();
  const stats = study.summary.statistics['3rd.rattle_ratio'];

  // the histogram holds every member, the statistics table the model's numbers
  await page.waitForSelector('#study-histogram canvas');
  assert.equal(await page.getAttribute('#study-histogram', 'data-count'), '6');
  const counts = await page.$eval('#study-histogram', (el) => el.__plot.data[1]);
  assert.equal(counts.reduce((s, c) => s + c, 0), 6);
  const statsText = await page.innerText('#study-stats-table');
  assert.ok(statsText.includes(`mean\t${fmt(stats.mean, 4)}`), `${statsText} has the mean ${stats.mean}`);
  assert.match(statsText, /rank correlation with gear_pairs\.3rd\.needle_bearing\.radial_clearance_um\s+\S+/);
  // the scatter: one point per member at its parameter value and rattle ratio
  const scatter = await page.$eval('#study-scatter-0', (el) => [el.__plot.data[0], el.__plot.data[1]]);
  const expected = study.members.map((m) => [m.parameters[spec.parameters[0].path], m.metrics.gears['3rd'].rattle_ratio]).sort((p, q) => p[0] - q[0]);
  assert.deepEqual(scatter[0], expected.map((p) => p[0]));
  assert.deepEqual(scatter[1], expected.map((p) => p[1]));
  await shoot(page, '#study-plots', 'study-scatter.png');

  // a click on a point opens that member's run
  const target = await page.$eval('#study-scatter-0', (el) => {
    const u = el.__plot;
    const r = u.over.getBoundingClientRect();
    return { x: r.left + u.valToPos(u.data[0][2], 'x'), y: r.top + u.valToPos(u.data[1][2], 'y') };
  });
  const member = study.members.find((m) => m.parameters[spec.parameters[0].path] === expected[2][0]);
  await page.mouse.move(target.x, target.y);
  await page.mouse.click(target.x, target.y);
  await page.waitForURL(`**/r/${member.simulation_id}`);
  await page.waitForSelector('#metrics-table tbody tr');
  assert.deepEqual(unexpected(problems), []);
  await context.close();
});

test('a one-parameter grid draws lines, a three-parameter grid maps a slice, a long study is cancelled', { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage();
  await shortRuns(page, 0.07);
  await page.click('#tab-study');
  // the API's problems: a path that leads to no field under its row, an invalid member listed
  await addByPath(page, 'gear_pairs.3rd.no_such_field', '1, 2');
  const bad = await addByPath(page, 'gear_pairs.3rd.backlash_um', '100, -5');
  const refused = page.waitForResponse((r) => r.url().endsWith('/api/v1/studies') && r.request().method() === 'POST');
  await page.click('#study-submit');
  const problem = await (await refused).json();
  assert.equal((await refused).status(), 422);
  await page.locator('#study-problems').waitFor({ state: 'visible' });
  const pathError = problem.errors.find((e) => e.field.startsWith('parameters[0]'));
  assert.ok(pathError, JSON.stringify(problem));
  assert.ok((await page.innerText('#study-param-0-err')).includes(pathError.message));
  await page.click('#study-params tr[data-path="gear_pairs.3rd.no_such_field"] button[aria-label^="Remove"]');
  await page.click('#study-submit');
  await page.waitForFunction(() => /members\[\d+\]\.gear_pairs\.3rd\.backlash_um/.test(document.getElementById('study-problems').innerText));
  assert.match(await page.innerText('#study-problems'), /gear_pairs\.3rd\.backlash_um = -5/);
  await bad.locator('button[aria-label^="Remove"]').click();

  // typed instead of picked: the path field
  const row = await addByPath(page, 'gear_pairs.3rd.needle_bearing.radial_clearance_um', '30, 10, 20');
  assert.match(await page.innerText('#study-count'), /^3 members$/);
  const { id } = await submitStudy(page);
  await page.waitForSelector('#study-view[data-status="succeeded"]', { timeout: 540_000 });
  const study = await (await context.request.get(`${ctx.server.base}/api/v1/studies/${id}`)).json();
  // the points in increasing clearance, whatever the order of the values given
  const line = await page.$eval('#study-line', (el) => [el.__plot.data[0], el.__plot.data[1]]);
  const margin = await page.$eval('#study-margin-line', (el) => el.__plot.data[1]);
  const order = [1, 2, 0];
  assert.deepEqual(line[0], [10, 20, 30]);
  assert.deepEqual(line[1], order.map((k) => study.summary.tables['3rd.rattle_ratio'][k]));
  assert.deepEqual(margin, order.map((k) => study.summary.margins['3rd'][k]));
  // the keyboard picks a point: Home, then Enter opens the smallest clearance's run
  await page.focus('#study-line');
  await page.keyboard.press('Home');
  assert.match(await page.innerText('#study-line .plot-status'), /^Member 2: /);
  await page.keyboard.press('Enter');
  await page.waitForURL(`**/r/${study.members[1].simulation_id}`);
  await page.waitForSelector('#history-plot[data-loaded]');

  // three parameters: the map over the first two, at a chosen value of the third
  await page.goBack();
  await page.waitForSelector('#study-line canvas');
  await page.click('#study-edit');
  assert.equal(await page.inputValue('#study-params tr[data-path="gear_pairs.3rd.needle_bearing.radial_clearance_um"] input[data-key="values"]'), '30, 10, 20', 'Edit this study loads its parameters');
  await row.locator('input[data-key="values"]').fill('10, 20');
  await addByPath(page, 'excitation.orders[0].amplitude_rpm', '25');
  await addByPath(page, 'gear_pairs.3rd.backlash_um', '100, 120');
  assert.match(await page.innerText('#study-count'), /^4 members$/);
  const { id: threeId } = await submitStudy(page);
  await page.waitForSelector(`#study-view[data-study-id="${threeId}"][data-status="succeeded"]`, { timeout: 540_000 });
  const s3 = await (await context.request.get(`${ctx.server.base}/api/v1/studies/${threeId}`)).json();
  // member k at the row-major index (clearance, amplitude, backlash): backlash 100 is 0, 2
  assert.deepEqual((await cells(page, 'study-map')).map((c) => c.index), [0, 2]);
  await page.selectOption('select[data-slice="2"]', '1');
  const slice = await cells(page, 'study-map');
  assert.deepEqual(slice.map((c) => c.index), [1, 3]);
  assert.deepEqual(slice.map((c) => c.value), [1, 3].map((k) => s3.summary.tables['3rd.rattle_ratio'][k]));
  assert.ok([1, 3].every((k) => s3.members[k].parameters['gear_pairs.3rd.backlash_um'] === 120));

  // a study of long runs: cancelled from its view, the members not started are cancelled
  await page.click('#study-params tr[data-path="gear_pairs.3rd.backlash_um"] button[aria-label^="Remove"]');
  await page.click('#study-params tr[data-path="excitation.orders[0].amplitude_rpm"] button[aria-label^="Remove"]');
  await page.click('#tab-configure');
  await field(page, 'simulation.duration_s').fill('8');
  await page.click('#tab-study');
  await row.locator('input[data-key="values"]').fill('11, 13, 15, 17, 19, 21');
  const { id: longId } = await submitStudy(page);
  await page.waitForURL(`**/s/${longId}`);
  await page.locator('#study-cancel').waitFor({ state: 'visible' });
  const cancelled = page.waitForResponse((r) => r.url().endsWith(`/api/v1/studies/${longId}/cancel`));
  await page.click('#study-cancel');
  assert.equal((await cancelled).status(), 200);
  await page.waitForSelector('#study-view[data-status="cancelled"]');
  assert.equal(await page.locator('#study-cancel').isVisible(), false);
  const after = await (await context.request.get(`${ctx.server.base}/api/v1/studies/${longId}`)).json();
  assert.equal(after.status, 'cancelled');
  assert.ok(after.members.filter((m) => m.status === 'cancelled').length >= 4, JSON.stringify(after.members.map((m) => m.status)));
  assert.deepEqual(unexpected(problems), []);
  await context.close();
});
