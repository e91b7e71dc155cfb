// Input on the page (issue 13): a field that does not hold a number is caught in the page
// and named (nothing, and no `null`, is sent); a decimal comma is refused, not read as a
// thousands separator; every server problem is shown in plain words under its field and in
// the summary; a problem of a field not on the form says what it is and what it follows
// from; units are written µm.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { withServers, openPage, field, ready, nextSubmission, artifacts } from './harness.mjs';

const env = withServers();

/** The page's text as a person reads it (not the JSON editor's content). */
const visibleText = (page) => page.evaluate(() => document.body.innerText);

test('empty and malformed numbers are caught in the page, with the field named', { timeout: 120_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser);
  await ready(page, `${env.server.base}/`);
  const posts = [];
  page.on('request', (r) => { if (r.method() === 'POST') posts.push(r.url()); });
  const discardBefore = JSON.parse(await page.inputValue('#json-editor')).simulation.discard_s;

  await field(page, 'simulation.duration_s').fill('');
  await field(page, 'simulation.discard_s').fill('1,5');
  await field(page, 'excitation.mean_speed_rpm').fill('8OO');
  await page.click('#run-button');
  const summary = page.locator('#general-errors');
  await summary.waitFor({ state: 'visible' });
  await page.waitForTimeout(300);
  assert.deepEqual(posts, [], 'nothing is sent while a field does not hold a number');
  const text = await summary.innerText();
  assert.match(text, /3 problems/);
  assert.match(text, /Run length \(duration\) \(s\): enter a number: the field is empty/);
  assert.match(text, /Discarded start-up \(s\): “1,5” has a comma: write decimals with a point \(1\.5\)/);
  assert.match(text, /Idle speed \(mean\) \(rpm\): “8OO” is not a number/);
  assert.doesNotMatch(text, /null|undefined|NaN/, 'no stray null in the summary');
  // each at its field too, marked, the first one focused
  for (const path of ['simulation.duration_s', 'simulation.discard_s', 'excitation.mean_speed_rpm']) {
    assert.equal(await field(page, path).getAttribute('aria-invalid'), 'true', path);
  }
  assert.match(await page.innerText('#f-simulation_discard_s-err'), /comma/);
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), 'simulation.duration_s');
  // the configuration keeps numbers: no null, and "1,5" did not become 15
  const json = JSON.parse(await page.inputValue('#json-editor'));
  assert.equal(typeof json.simulation.duration_s, 'number');
  assert.equal(json.simulation.discard_s, discardBefore);
  assert.doesNotMatch(await page.inputValue('#json-editor'), /null/);
  // the summary's links lead to the fields
  await page.click('#general-errors a:has-text("Idle speed")');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), 'excitation.mean_speed_rpm');
  await page.screenshot({ path: join(artifacts, 'input-errors.png') });

  // a point is fine; leaving a field with a bad value shows its problem at once
  await field(page, 'simulation.discard_s').fill('0.01');
  assert.equal(JSON.parse(await page.inputValue('#json-editor')).simulation.discard_s, 0.01);
  await field(page, 'simulation.duration_s').fill('abc');
  await field(page, 'simulation.duration_s').blur();
  await page.locator('#f-simulation_duration_s-err').waitFor({ state: 'visible' });
  assert.match(await page.innerText('#f-simulation_duration_s-err'), /“abc” is not a number/);
  assert.deepEqual(posts, []);
  assert.deepEqual(problems, []);
  await context.close();
});

test('server problems are listed under their fields in plain words, with µm, and explained when off the form', { timeout: 120_000 }, async () => {
  const { context, page, problems } = await openPage(env.browser, { expectedStatus: [422] });
  await ready(page, `${env.server.base}/`);

  // a negative backlash: reported on the backlash only (the model no longer also reports the
  // pair's reference film, which is not on the form, as "not less than the backlash")
  await field(page, 'gear_pairs.3rd.backlash_um').fill('-5');
  const answered = nextSubmission(page);
  await page.click('#run-button');
  const response = await answered;
  assert.equal(response.status(), 422);
  const body = await response.json();
  await page.locator('#general-errors').waitFor({ state: 'visible' });
  const summary = await page.innerText('#general-errors');
  assert.match(summary, new RegExp(`${body.errors.length} problem`));
  assert.doesNotMatch(summary, /null|undefined/);
  const text = await visibleText(page);
  for (const e of body.errors) {
    const plain = e.message.replace(/\bum\b/g, 'µm');
    assert.ok(summary.includes(plain), `the summary lists ${e.field}: ${plain}`);
  }
  const backlash = body.errors.find((e) => e.field === 'gear_pairs.3rd.backlash_um');
  assert.ok(backlash, JSON.stringify(body));
  assert.equal(await page.innerText('#f-gear_pairs_3rd_backlash_um-err'), backlash.message.replace(/\bum\b/g, 'µm'));
  assert.equal(body.errors.find((e) => e.field === 'gear_pairs.3rd.reference_film_um'), undefined, JSON.stringify(body));
  assert.doesNotMatch(text, /\bum\b/, 'units are written µm');

  // a valid backlash below the pair's reference film (3.2 µm): a problem of a field that is
  // not on the form, listed with what it is and where it is set
  await field(page, 'gear_pairs.3rd.backlash_um').fill('2');
  const again = nextSubmission(page);
  await page.click('#run-button');
  const second = await again;
  assert.equal(second.status(), 422);
  const films = (await second.json()).errors.filter((e) => e.field === 'gear_pairs.3rd.reference_film_um');
  assert.equal(films.length, 1);
  const item = await page.locator('#general-errors li', { hasText: 'reference_film_um' }).innerText();
  assert.match(item, /reference film thickness of this pair for the linearised modes, not on the form: it is set in the JSON editor/);
  await page.screenshot({ path: join(artifacts, 'server-errors.png') });

  // a parser problem (a text where a number belongs, from the JSON editor) in plain words
  await field(page, 'gear_pairs.3rd.backlash_um').fill('110');
  const json = JSON.parse(await page.inputValue('#json-editor'));
  json.gear_pairs['4th'].backlash_um = 'wide';
  await page.fill('#json-editor', JSON.stringify(json, null, 2));
  await page.click('#json-apply');
  const parsed = nextSubmission(page);
  await page.click('#run-button');
  const answer = await parsed;
  assert.ok([400, 422].includes(answer.status()), `answered ${answer.status()}`);
  const err = page.locator('#f-gear_pairs_4th_backlash_um-err');
  await err.waitFor({ state: 'visible' });
  assert.equal(await err.innerText(), 'must be a number, got the text "wide"');
  const after = await visibleText(page);
  assert.doesNotMatch(after, /line \d+ column \d+|expected f64|invalid type/, 'no raw parser message');
  assert.deepEqual(problems.filter((p) => !/status of 400/.test(p)), []);
  await context.close();
});
