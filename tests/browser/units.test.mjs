// The page's pure functions, without a browser: reading numbers as typed, server messages in
// plain words, the Walther viscosity line, the run estimate.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseNumber } from '../../web/js/form.js';
import { plainMessage, unitsText, waltherViscosity, estimateRun, MEASURED } from '../../web/js/explain.js';

test('numbers as typed: points and exponents are read, commas and empty fields refused', () => {
  for (const [text, value] of [['12', 12], ['-5', -5], ['0.05', 0.05], ['.5', 0.5], ['1e-6', 1e-6], ['+3', 3], ['\u22122.5', -2.5], [' 7 ', 7], ['5.', 5]]) {
    assert.deepEqual(parseNumber(text), { value }, text);
  }
  for (const [text, why] of [['', /empty/], ['  ', /empty/], ['1,5', /comma.*\(1\.5\)/], ['1,500', /comma/], ['-0,25', /comma/], ['8OO', /not a number/], ['1e', /not a number/], ['-', /not a number/], ['0x10', /not a number/], ['1e999', /out of range/]]) {
    const r = parseNumber(text);
    assert.equal(r.value, undefined, text);
    assert.match(r.error, why, text);
  }
});

test('server messages in plain words, units as the page writes them', () => {
  assert.equal(plainMessage('invalid type: null, expected f64 at line 5 column 20'), 'must be a number, got nothing (the field is empty)');
  assert.equal(plainMessage('invalid type: string "wide", expected f64 at line 1 column 9'), 'must be a number, got the text "wide"');
  assert.equal(plainMessage('missing field `backlash_um` at line 3 column 1'), '“backlash_um” is missing');
  assert.match(plainMessage('unknown field `foo`, expected one of `a`, `b`'), /^“foo” is not a setting here; the settings are a, b$/);
  assert.equal(plainMessage('must be less than the backlash (-5 um), got 2.5'), 'must be less than the backlash (-5 µm), got 2.5');
  assert.equal(unitsText('rad/s^2, backlash_um stays'), 'rad/s², backlash_um stays');
});

test('the Walther line goes through its two points and is refused without numbers', () => {
  const vt = { points: [{ temperature_c: 40, kinematic_viscosity_cst: 58 }, { temperature_c: 100, kinematic_viscosity_cst: 9.6 }], density_kg_m3: 870, oil_temperature_c: 40 };
  assert.ok(Math.abs(waltherViscosity(vt).nu_cst - 58) < 1e-9);
  assert.ok(Math.abs(waltherViscosity({ ...vt, oil_temperature_c: 100 }).nu_cst - 9.6) < 1e-9);
  assert.ok(Math.abs(waltherViscosity(vt).eta_pa_s - 58e-6 * 870) < 1e-12);
  const warm = waltherViscosity({ ...vt, oil_temperature_c: 70 }).nu_cst;
  assert.ok(warm < 58 && warm > 9.6);
  assert.equal(waltherViscosity({ ...vt, density_kg_m3: null }), null);
});

test('the run estimate: samples, time and size from the measured figures', () => {
  const e = estimateRun({ simulation: { duration_s: 1, discard_s: 0.2, sample_rate_hz: 12000 } });
  assert.equal(e.samples, 9601);
  assert.equal(e.seconds, MEASURED.wallPerSimSecond);
  assert.ok(Math.abs(e.fileBytes - 5.84e6) < 1e3, `reference run files ${e.fileBytes}`);
  assert.equal(estimateRun({ simulation: { duration_s: 1, discard_s: 1, sample_rate_hz: 12000 } }), null);
  assert.equal(estimateRun({ simulation: { duration_s: null, discard_s: 0, sample_rate_hz: 12000 } }), null);
});
