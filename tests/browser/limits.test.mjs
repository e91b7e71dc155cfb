// The form's limits are the server's (issue 15, "one range table feeding validation, the
// docs, the page's form limits and the schema"): every number input of the form carries the
// minimum and maximum of its field in the service's own OpenAPI document, and the server
// refuses a value just beyond them.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { withServers, openPage, field, ready } from './harness.mjs';

const env = withServers();

/** The schema of the field at `path` (`[0]` indexes an array's items). */
function schemaAt(doc, path) {
  let s = doc.components.schemas.GearboxConfig;
  for (const part of path.split('.')) {
    const m = part.match(/^([^[]+)((\[\d+\])*)$/);
    // a field of several forms (oneOf): the form that has the key
    s = s.properties?.[m[1]] ?? s.oneOf.map((form) => form.properties?.[m[1]]).find(Boolean);
    for (let i = 0; i < (m[2].match(/\[/g) ?? []).length; i += 1) s = s.items;
  }
  return s;
}

test('every number input has its field\'s minimum and maximum from /api/openapi.json', { timeout: 120_000 }, async () => {
  const doc = await (await fetch(`${env.server.base}/api/openapi.json`)).json();
  const { context, page, problems } = await openPage(env.browser);
  await ready(page, `${env.server.base}/`);
  await page.waitForSelector('[data-path="gear_pairs.3rd.backlash_um"][data-max]');
  const inputs = await page.$$eval('input[data-path]', (els) => els
    .filter((e) => e.inputMode === 'decimal')
    .map((e) => ({ path: e.dataset.path, min: e.dataset.min, max: e.dataset.max, open: e.dataset.minExclusive === 'true' })));
  assert.ok(inputs.length > 40, `${inputs.length} number inputs`);
  let compared = 0;
  for (const input of inputs) {
    const schema = schemaAt(doc, input.path);
    if (schema.maximum == null) {
      assert.equal(input.max, undefined, input.path);
      continue;
    }
    const low = schema.exclusiveMinimum ?? schema.minimum;
    assert.equal(Number(input.max), schema.maximum, `${input.path} max`);
    assert.equal(Number(input.min), low, `${input.path} min`);
    assert.equal(input.open, schema.exclusiveMinimum != null, `${input.path} open minimum`);
    compared += 1;
  }
  assert.ok(compared > 40, `${compared} inputs with limits`);

  // and those limits are the server's: just above the backlash's maximum, the server names it
  const max = Number(await field(page, 'gear_pairs.3rd.backlash_um').getAttribute('data-max'));
  const config = JSON.parse(await page.inputValue('#json-editor'));
  config.gear_pairs['3rd'].backlash_um = max * 1.001;
  const answer = await fetch(`${env.server.base}/api/v1/modal`, {
    method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(config),
  });
  assert.equal(answer.status, 422);
  const problem = await answer.json();
  assert.ok(problem.errors.some((e) => e.field === 'gear_pairs.3rd.backlash_um'), JSON.stringify(problem));
  assert.deepEqual(problems, []);
  await context.close();
});
