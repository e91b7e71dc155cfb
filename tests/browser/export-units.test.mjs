// Compare and export without a browser (issue 13): plotSvg() draws each series as one path
// whose points map back to the data, with gaps and log axes; ticks; the names of compared
// runs (falling back to a short id only when a name is empty or duplicated); differences.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { plotSvg, linearTicks, logTicks, heatMapSvg } from '../../web/js/export.js';
import { colour } from '../../web/js/heatmap.js';
import { runLabels, difference } from '../../web/js/compare.js';

/** The subpaths of each <path> of an SVG string, as [[x, y], ...] lists. */
function paths(svg) {
  return [...svg.matchAll(/<path class="series" data-label="([^"]*)"[^>]* d="([^"]*)"/g)].map(([, label, d]) => ({
    label,
    parts: d.split('M').filter(Boolean).map((p) => p.split('L').map((xy) => xy.trim().split(' ').map(Number))),
  }));
}

test('plotSvg: one path per series, its points where the values are, gaps start a new subpath', () => {
  const W = 900, H = 420;
  const svg = plotSvg({
    width: W, height: H, xLabel: 'time (s)', yLabel: 'x (m)', x: [0, 4], y: [-1, 1],
    series: [
      { label: 'a · baseline', stroke: '#0072B2', x: [0, 1, 2, 3, 4], y: [-1, 0.5, null, 0.25, 1] },
      { label: 'b', stroke: '#D55E00', dash: [7, 4], x: [0, 4], y: [0, 0] },
    ],
  });
  const p = paths(svg);
  assert.deepEqual(p.map((s) => s.label), ['a · baseline', 'b']);
  assert.equal((svg.match(/<path/g) ?? []).length, 2, 'no other path than the series');
  // the plot area: left 78, right 16, top 12, bottom 46 + one legend row of 18
  const left = 78, top = 12, pw = W - 78 - 16, ph = H - 12 - 64;
  const back = ([px, py]) => [((px - left) / pw) * 4, 1 - ((py - top) / ph) * 2];
  const a = p[0].parts.map((part) => part.map(back));
  assert.equal(a.length, 2, 'the null splits the first series');
  const expected = [[[0, -1], [1, 0.5]], [[3, 0.25], [4, 1]]];
  a.forEach((part, i) => part.forEach(([x, y], j) => {
    assert.ok(Math.abs(x - expected[i][j][0]) < 1e-4 && Math.abs(y - expected[i][j][1]) < 1e-4, `point ${i}.${j}: ${x}, ${y}`);
  }));
  assert.match(svg, /stroke-dasharray="7 4" d=/, 'a dashed series keeps its dash');
  assert.match(svg, />time \(s\)</);
  assert.match(svg, />x \(m\)</);
  assert.match(svg, />a · baseline</, 'the legend names the series');
});

test('plotSvg: a log axis leaves out what it cannot show; the range comes from the data', () => {
  const svg = plotSvg({ logY: true, series: [{ label: 's', x: [1, 2, 3, 4], y: [1e-6, 0, 1e-4, 1e-5] }] });
  const [s] = paths(svg);
  assert.equal(s.parts.length, 2, 'the 0 is a gap on a log axis');
  assert.equal(s.parts.flat().length, 3);
  for (const t of ['1e-6', '1e-5', '1e-4']) assert.ok(svg.includes(`>${t}<`), `decade tick ${t}`);
  assert.ok(!/NaN|Infinity/.test(svg));
});

test('ticks are round numbers inside the range', () => {
  assert.deepEqual(linearTicks(0, 1, 5), [0, 0.2, 0.4, 0.6, 0.8, 1]);
  assert.deepEqual(linearTicks(-0.33, 0.71, 8), [-0.2, 0, 0.2, 0.4, 0.6]);
  assert.deepEqual(linearTicks(-0.33, 0.71, 5), [0, 0.5]);
  assert.deepEqual(logTicks(3e-8, 2e-5), [1e-7, 1e-6, 1e-5]);
  assert.deepEqual(logTicks(1.5, 40), [2, 5, 10, 20]);
});

test('compared runs are named by their configuration, a short id only when needed', () => {
  const labels = runLabels([
    { id: 'aaaaaaaa1111', name: 'baseline' },
    { id: 'bbbbbbbb2222', name: 'stiff' },
    { id: 'cccccccc3333', name: 'stiff' },
    { id: 'dddddddd4444', name: '  ' },
  ]);
  assert.deepEqual(labels.map((l) => l.label), ['baseline', 'stiff (bbbbbbbb)', 'stiff (cccccccc)', 'run dddddddd']);
  assert.equal(labels[0].note, '');
  assert.match(labels[1].note, /also named “stiff”/);
  assert.match(labels[3].note, /no name/);
});

test('differences against the first run: absolute and %, none of 0 or of a missing value', () => {
  assert.deepEqual(difference(2, 3), { diff: 1, pct: 50 });
  assert.deepEqual(difference(-4, -2), { diff: 2, pct: 50 });
  assert.deepEqual(difference(0, 1), { diff: 1, pct: null });
  assert.deepEqual(difference(null, 1), { diff: null, pct: null });
});

test('heatMapSvg: a cell per map value, coloured by its level below the largest', () => {
  // time across (3 columns), frequency up (2 rows): the largest value, 60 dB below, nothing
  const map = { time_s: [0, 0.1, 0.2], frequency_hz: [100, 200], magnitude: [[1, 1e-3], [1e-3, 0], [1e-3, 1e-3]] };
  const svg = heatMapSvg(map, { range: 60 });
  const cells = [...svg.matchAll(/<rect x="([\d.]+)" y="([\d.]+)" width="[\d.]+" height="[\d.]+" fill="(rgb\([^)]*\))"\/>/g)];
  assert.equal(cells.length, 6, 'one rect per cell');
  const rgb = (x) => { const [r, g, b] = colour(x); return `rgb(${r | 0},${g | 0},${b | 0})`; };
  // cell order: time i outer, frequency j inner; j = 0 is the lower row
  assert.equal(cells[0][3], rgb(1), 'the largest value is the top of the scale');
  assert.equal(cells[1][3], rgb(0), '60 dB below is the bottom');
  assert.equal(cells[3][3], rgb(0), 'zero is below the range');
  assert.ok(Number(cells[0][2]) > Number(cells[1][2]), 'frequency goes up');
  assert.ok(Number(cells[2][1]) > Number(cells[0][1]), 'time goes right');
  assert.match(svg, />time \(s\)</);
  assert.match(svg, />−60 dB</);
  assert.equal(heatMapSvg({ time_s: [0], frequency_hz: [1, 2], magnitude: [[1, 2, 3]] }), null, 'a map that does not fit its axes');
});
