// The life of a run in the page (issue 13): one job per click, a running job resumed after a
// reload with the form's edits, cancel offered only to whoever may cancel, the access token
// of a server that wants one, downloads only when there is a result. Against the real
// server (two of them: one open, one started with --api-tokens).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { withServers, openPage as openIn, field, ready, nextSubmission, artifacts } from './harness.mjs';

const TOKEN = 'team-secret-13';
// an open server, and one that wants a token to submit and cancel
const env = withServers([], ['--api-tokens', TOKEN]);
const openPage = (opts) => openIn(env.browser, opts);

const jobCount = async (context, base, headers = {}) =>
  (await (await context.request.get(`${base}/api/v1/simulations?limit=100`, { headers })).json()).simulations.length;

test('a double click makes one job; a reload resumes it with the edits; the share link cannot cancel; no downloads without a result', { timeout: 240_000 }, async () => {
  const { base } = env.servers[0];
  const { context, page, problems } = await openPage();
  await ready(page, `${base}/`);
  // a run long enough to be still going after the reload (a few seconds of wall time)
  await field(page, 'simulation.duration_s').fill('60');
  await field(page, 'simulation.sample_rate_hz').fill('1000');
  await field(page, 'gear_pairs.2nd.backlash_um').fill('133');
  const posts = [];
  page.on('request', (r) => { if (r.method() === 'POST' && r.url().endsWith('/api/v1/simulations')) posts.push(r); });
  const before = await jobCount(context, base);
  const submitted = nextSubmission(page);
  await page.dblclick('#run-button');
  const job = await (await submitted).json();
  await page.waitForURL(`**/r/${job.id}`);
  await page.waitForTimeout(400);
  assert.equal(posts.length, 1, 'a double click sends one submission');
  assert.equal(await jobCount(context, base), before + 1, 'and makes one job');
  // the page shows the cancel button once it follows the job, a moment after the address
  // changes (on a busy machine more than the 400 ms above); the run lasts far longer
  await page.locator('#cancel-run').waitFor({ state: 'visible', timeout: 10_000 }).catch(() => {});
  assert.equal(await page.isVisible('#cancel-run'), true, 'the browser that submitted the run may cancel it');
  assert.equal(await page.locator('#downloads').count(), 0, 'no downloads while the run has no result');

  // reload during the run: the page follows the same job, and the form keeps its edits
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.locator('#run-status').waitFor({ state: 'visible' });
  assert.equal(await page.innerText('#run-id'), job.id);
  await page.waitForFunction(() => /running|queued/.test(document.getElementById('run-percent').textContent));
  assert.equal(await page.isVisible('#cancel-run'), true, 'still the submitter after a reload');
  assert.match(await page.innerText('#result-state'), /running|queued/);

  // the share link, opened by someone else, shows the run but offers no cancel
  const other = await openPage();
  await other.page.goto(`${base}/r/${job.id}`);
  await other.page.locator('#run-status').waitFor({ state: 'visible' });
  await other.page.waitForFunction(() => /running|queued/.test(document.getElementById('run-percent').textContent));
  assert.equal(await other.page.isVisible('#cancel-run'), false, 'no cancel for a share link');
  assert.equal(await other.page.locator('#downloads').count(), 0);

  await page.click('#tab-configure');
  assert.equal(await field(page, 'gear_pairs.2nd.backlash_um').inputValue(), '133', 'the edits survive the reload');
  assert.equal(await field(page, 'simulation.duration_s').inputValue(), '60');
  assert.equal(JSON.parse(await page.inputValue('#json-editor')).gear_pairs['2nd'].backlash_um, 133);
  // on the Configure view (at /) a reload still follows the run in the status bar
  assert.equal(new URL(page.url()).pathname, '/');
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction((id) => document.getElementById('run-id').textContent === id
    && /running|queued/.test(document.getElementById('run-percent').textContent), job.id);
  assert.equal(await page.getAttribute('#tab-configure', 'aria-selected'), 'true');
  assert.equal(await field(page, 'gear_pairs.2nd.backlash_um').inputValue(), '133');

  // cancel: the run ends cancelled and its page offers no downloads (there is no result)
  const cancelled = page.waitForResponse((r) => r.url().endsWith(`/api/v1/simulations/${job.id}/cancel`));
  await page.click('#cancel-run');
  assert.ok((await cancelled).ok());
  await page.waitForFunction(() => document.getElementById('run-status').dataset.status === 'cancelled', null, { timeout: 60_000 });
  await page.goto(`${base}/r/${job.id}`);
  await page.waitForFunction(() => /was cancelled/.test(document.getElementById('result-state')?.textContent ?? ''));
  assert.equal(await page.locator('#downloads').count(), 0, 'a cancelled run offers no downloads');
  assert.equal(await page.locator('#download-json').count(), 0);
  await other.page.waitForFunction(() => /cancelled/.test(document.getElementById('result-state')?.textContent ?? ''), null, { timeout: 60_000 });
  assert.equal(await other.page.locator('#downloads').count(), 0);
  await other.page.screenshot({ path: join(artifacts, 'cancelled-share-link.png') });
  assert.deepEqual(other.problems, []);
  await other.context.close();
  // (a reload or a navigation aborts the poll in flight: that is the test's doing)
  assert.deepEqual(problems.filter((p) => !/^request failed: \S+\/api\/v1\/simulations\/[0-9a-f]+ net::ERR_ABORTED$/.test(p)), []);
  await context.close();
});

test('with tokens on the server: a 401 asks for the token, which is sent on submit and cancel', { timeout: 240_000 }, async () => {
  const { base } = env.servers[1];
  const { context, page, problems } = await openPage({ expectedStatus: [401] });
  await ready(page, `${base}/`);
  assert.equal(await page.isVisible('#token-bar'), false, 'no token field before the server asks');
  await field(page, 'simulation.duration_s').fill('60');
  await field(page, 'simulation.sample_rate_hz').fill('1000');
  const refused = nextSubmission(page);
  await page.click('#run-button');
  assert.equal((await refused).status(), 401);
  await page.locator('#token-bar').waitFor({ state: 'visible' });
  assert.equal(await page.evaluate(() => document.activeElement.id), 'api-token', 'the token field gets the focus');
  assert.match(await page.innerText('#token-reason'), /access token/);
  const tokenBar = await page.locator('#token-bar').boundingBox();
  await page.screenshot({ path: join(artifacts, 'token-asked.png'), clip: { x: 0, y: 0, width: 1440, height: tokenBar.y + tokenBar.height + 90 } });

  await page.fill('#api-token', TOKEN);
  await page.click('#token-form button[type="submit"]');
  const accepted = nextSubmission(page);
  await page.click('#run-button');
  const response = await accepted;
  assert.equal(response.status(), 202);
  assert.equal(response.request().headers().authorization, `Bearer ${TOKEN}`);
  assert.equal(await page.evaluate(() => sessionStorage.getItem('rattle.apiToken')), TOKEN, 'kept in the session');
  assert.equal(await page.evaluate(() => localStorage.getItem('rattle.apiToken')), null, 'and nowhere else');
  const job = await response.json();
  await page.locator('#cancel-run').waitFor({ state: 'visible' });

  // someone else opening the link: no cancel without a token ...
  const stranger = await openPage();
  await stranger.page.goto(`${base}/r/${job.id}`);
  await stranger.page.locator('#run-status').waitFor({ state: 'visible' });
  await stranger.page.waitForFunction(() => /running|queued/.test(document.getElementById('run-percent').textContent));
  assert.equal(await stranger.page.isVisible('#cancel-run'), false);
  assert.deepEqual(stranger.problems, []);
  await stranger.context.close();

  // ... the submitter without its token: the cancel asks for it, then goes through
  await page.click('#forget-token');
  const noToken = page.waitForResponse((r) => r.url().endsWith(`/api/v1/simulations/${job.id}/cancel`));
  await page.click('#cancel-run');
  assert.equal((await noToken).status(), 401);
  await page.waitForFunction(() => /access token/.test(document.getElementById('token-reason').textContent));
  assert.equal(await page.evaluate(() => document.activeElement.id), 'api-token');
  await page.fill('#api-token', TOKEN);
  await page.click('#token-form button[type="submit"]');
  const withToken = page.waitForResponse((r) => r.url().endsWith(`/api/v1/simulations/${job.id}/cancel`));
  await page.click('#cancel-run');
  const ok = await withToken;
  assert.ok(ok.ok(), `cancel answered ${ok.status()}`);
  assert.equal(ok.request().headers().authorization, `Bearer ${TOKEN}`);
  await page.waitForFunction(() => document.getElementById('run-status').dataset.status === 'cancelled', null, { timeout: 60_000 });
  assert.deepEqual(problems, []);
  await context.close();

  // a colleague with the token may cancel a run they did not submit
  const colleague = await openPage();
  await ready(colleague.page, `${base}/`);
  await colleague.page.click('#show-token');
  await colleague.page.fill('#api-token', TOKEN);
  await colleague.page.click('#token-form button[type="submit"]');
  const config = JSON.parse(await colleague.page.inputValue('#json-editor'));
  Object.assign(config.simulation, { duration_s: 60, sample_rate_hz: 1000 });
  config.name = 'submitted elsewhere';
  const second = await (await colleague.context.request.post(`${base}/api/v1/simulations`, {
    headers: { Authorization: `Bearer ${TOKEN}` }, data: config,
  })).json();
  await colleague.page.goto(`${base}/r/${second.id}`);
  await colleague.page.locator('#cancel-run').waitFor({ state: 'visible' });
  const c2 = colleague.page.waitForResponse((r) => r.url().endsWith(`/api/v1/simulations/${second.id}/cancel`));
  await colleague.page.click('#cancel-run');
  assert.ok((await c2).ok());
  assert.deepEqual(colleague.problems, []);
  await colleague.context.close();
});
