// The plots of a study: the map of a metric over two grid parameters (a table of coloured
// cells, each a link to its member's run), lines over one parameter and scatter plots and
// histograms of a Monte Carlo sample (uPlot). Every point and cell opens its member's run
// (`onPick(index)`), by pointer or keyboard.

// web/vendor/ is filled by `npm ci` in web/; without it the maps work, the uPlot plots say so
const uPlot = await import('../vendor/uPlot.esm.js').then((m) => m.default, () => null);
import { h, fmt } from './dom.js';
import { colour } from './heatmap.js';
import { PALETTE } from './plots.js';

/**
 * A colour scale over the finite values of one or more arrays: linear, or logarithmic
 * when every value is positive and they span at least a factor 20 (rattle power, ratios).
 */
export function colourScale(...arrays) {
  const values = arrays.flat().filter((v) => v != null && Number.isFinite(v));
  if (!values.length) return null;
  const min = Math.min(...values), max = Math.max(...values);
  const log = min > 0 && max / min >= 20;
  const f = log ? Math.log10 : (v) => v;
  const a = f(min), b = f(max);
  return {
    min, max, log,
    /** Position of v on the scale, 0 to 1 (0.5 when all values are equal). */
    at: (v) => (b > a ? (f(v) - a) / (b - a) : 0.5),
  };
}

/** `rgb(...)` of a scale position, and a text colour readable on it. */
function cellColours(t) {
  const [r, g, b] = colour(t);
  const light = 0.2126 * r + 0.7152 * g + 0.0722 * b > 140;
  return { background: `rgb(${r | 0},${g | 0},${b | 0})`, color: light ? '#111' : '#fff' };
}

/** A colour bar with the scale's ends. */
export function colourBar(scale, label) {
  if (!scale) return h('p', { class: 'hint' }, 'No values yet.');
  const stops = Array.from({ length: 11 }, (_, i) => {
    const [r, g, b] = colour(i / 10);
    return `rgb(${r | 0},${g | 0},${b | 0}) ${i * 10}%`;
  });
  return h('div', { class: 'colour-bar' },
    h('span', {}, fmt(scale.min, 3)),
    h('span', { class: 'bar', style: { background: `linear-gradient(to right, ${stops.join(', ')})` }, 'aria-hidden': 'true' }),
    h('span', {}, fmt(scale.max, 3)),
    h('span', { class: 'hint' }, `${label}${scale.log ? ' (log colour scale)' : ''}`));
}

/**
 * A map of one metric over two parameters as a table: rows are the first parameter's values,
 * columns the second's, each cell coloured by its value and a link to its member's run. The
 * cells form one tab stop; the arrow keys move between them, Enter opens the run.
 *
 * @param {{id, caption, rows: {path, values}, cols: {path, values}, cell: (i, j) => {index,
 *   value, href, done, marked, label}, scale, onPick: (index, event) => void}} o
 */
export function gridMap(o) {
  const { rows, cols } = o;
  let focusable = null;
  const body = rows.values.map((rv, i) => h('tr', {},
    h('th', { scope: 'row' }, fmt(rv, 4)),
    cols.values.map((cv, j) => {
      const c = o.cell(i, j);
      const filled = c.value != null && Number.isFinite(c.value);
      const style = filled && o.scale ? cellColours(o.scale.at(c.value)) : null;
      const text = filled ? fmt(c.value, 3) : (c.done ? 'n/a' : '…');
      // the visible text first (an accessible name must contain it), then the exact value
      const label = `${text}${filled ? ` (${fmt(c.value, 6)})` : (c.done ? ' (no value)' : ' (not done yet)')} at ${rows.path} = ${fmt(rv, 6)}, ${cols.path} = ${fmt(cv, 6)}${c.marked ? ', rattles' : ''}`;
      const link = h('a', {
        href: c.href, tabindex: '-1', 'aria-label': label, title: label,
        dataset: { index: String(c.index) },
        onclick: (e) => { if (e.ctrlKey || e.metaKey || e.shiftKey || e.button) return; e.preventDefault(); o.onPick(c.index, e); },
      }, text, c.marked ? h('span', { class: 'mark', 'aria-hidden': 'true' }, ' ●') : null);
      focusable ??= link;
      return h('td', {
        class: filled ? 'filled' : 'empty',
        style,
        dataset: { index: String(c.index), state: filled ? 'filled' : 'empty', value: filled ? String(c.value) : '' },
      }, link);
    })));
  if (focusable) focusable.tabIndex = 0;
  const table = h('table', { class: 'study-map', id: o.id, role: 'grid', 'aria-label': o.caption },
    h('caption', { class: 'sr-only' }, o.caption),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col', class: 'corner' }, h('span', { class: 'axis-row' }, rows.path, ' ↓'), h('br'), h('span', { class: 'axis-col' }, cols.path, ' →')),
      cols.values.map((cv) => h('th', { scope: 'col' }, fmt(cv, 4))))),
    h('tbody', {}, body));
  // roving focus over the cells (one tab stop for the whole map)
  table.addEventListener('keydown', (e) => {
    const link = e.target.closest('a[data-index]');
    if (!link) return;
    const td = link.parentElement, tr = td.parentElement;
    const j = [...tr.children].indexOf(td) - 1, i = [...tr.parentElement.children].indexOf(tr);
    const moves = { ArrowLeft: [0, -1], ArrowRight: [0, 1], ArrowUp: [-1, 0], ArrowDown: [1, 0], Home: [0, -j], End: [0, cols.values.length - 1 - j] };
    const m = moves[e.key];
    if (!m) return;
    e.preventDefault();
    const ni = Math.max(0, Math.min(rows.values.length - 1, i + m[0]));
    const nj = Math.max(0, Math.min(cols.values.length - 1, j + m[1]));
    const next = tr.parentElement.children[ni].children[nj + 1].querySelector('a');
    link.tabIndex = -1;
    next.tabIndex = 0;
    next.focus();
  });
  return table;
}

/**
 * A uPlot plot of points over one parameter: `lines` joins them (a one-parameter grid),
 * otherwise each member is a dot (a Monte Carlo scatter). Click a point, or focus the plot
 * and move with the arrow keys and press Enter, to open that member's run.
 *
 * series: [{label, values (per point, null for none), stroke}]; x: per point, increasing;
 * members: the member index of each point.
 */
export class PointPlot {
  constructor(container, { xLabel, yLabel, lines = false, logY = false, onPick, height = 260 }) {
    Object.assign(this, { container, xLabel, yLabel, lines, logY, onPick, heightPx: height });
    this.canvasBox = h('div', { class: 'plot-canvas' });
    this.status = h('p', { class: 'plot-status', 'aria-live': 'polite' });
    container.classList.add('line-plot', 'point-plot');
    container.tabIndex = 0;
    container.setAttribute('role', 'group');
    container.setAttribute('aria-roledescription', 'plot');
    container.setAttribute('aria-label', `${yLabel} against ${xLabel}: arrow keys choose a point, Enter opens its run`);
    container.setAttribute('aria-keyshortcuts', 'ArrowLeft ArrowRight Enter');
    container.replaceChildren(this.canvasBox, this.status);
    container.addEventListener('keydown', (e) => this.onKey(e));
    this.cursor = -1;
    new ResizeObserver(() => this.resize()).observe(container);
  }

  setData(x, members, series) {
    this.x = x;
    this.members = members;
    this.series = series;
    this.build();
  }

  width() {
    return Math.max(260, this.container.clientWidth - 2);
  }

  build() {
    this.plot?.destroy();
    this.plot = null;
    if (!uPlot) {
      this.canvasBox.replaceChildren(h('p', { class: 'error' }, 'The plotting library is not installed: run `npm ci` in web/ and reload.'));
      return;
    }
    const data = [this.x, ...this.series.map((s) => s.values.map((v) => (v == null || !Number.isFinite(v) || (this.logY && !(v > 0)) ? null : v)))];
    const points = data.slice(1).reduce((n, d) => n + d.filter((v) => v != null).length, 0);
    this.container.dataset.points = String(points);
    if (!this.x.length) {
      this.canvasBox.replaceChildren(h('p', { class: 'empty' }, 'No members yet.'));
      return;
    }
    const css = getComputedStyle(document.documentElement);
    const fg = css.getPropertyValue('--fg').trim() || '#222';
    const grid = css.getPropertyValue('--grid').trim() || '#ddd';
    const self = this;
    const opts = {
      width: this.width(),
      height: this.heightPx,
      scales: { x: { time: false }, y: { distr: this.logY ? 3 : 1, log: 10 } },
      series: [
        { label: this.xLabel, value: (u, v) => (v == null ? '–' : fmt(v, 5)) },
        ...this.series.map((s, i) => ({
          label: s.label,
          stroke: s.stroke ?? PALETTE[i % PALETTE.length],
          fill: s.stroke ?? PALETTE[i % PALETTE.length],
          width: this.lines ? 1.5 : 1,
          dash: s.dash,
          spanGaps: true,
          paths: this.lines ? undefined : () => null,
          points: { show: true, size: this.lines ? 7 : 6, fill: s.stroke ?? PALETTE[i % PALETTE.length] },
          value: (u, v) => (v == null ? '–' : fmt(v, 4)),
        })),
      ],
      axes: [
        { label: this.xLabel, stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid } },
        { label: this.yLabel, stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid }, size: 70,
          values: (u, splits) => splits.map((v) => (v == null ? '' : fmt(v, 3))) },
      ],
      cursor: { drag: { x: false, y: false }, points: { size: 10 } },
      legend: { live: true },
      hooks: { setCursor: [(u) => { if (u.cursor.idx != null) self.describe(u.cursor.idx); }] },
    };
    this.canvasBox.replaceChildren();
    this.plot = new uPlot(opts, data, this.canvasBox);
    this.container.__plot = this.plot;
    this.plot.over.addEventListener('click', (e) => {
      const i = this.plot.cursor.idx;
      if (i != null && i >= 0) this.onPick(this.members[i], e);
    });
    if (this.cursor >= 0 && this.cursor < this.x.length) this.moveTo(this.cursor);
    else this.status.textContent = `${points} point${points === 1 ? '' : 's'}; click one to open its run.`;
  }

  describe(i) {
    const ys = this.series.map((s) => `${s.label} ${fmt(s.values[i], 4)}`).join(', ');
    this.status.textContent = `Member ${this.members[i] + 1}: ${this.xLabel} ${fmt(this.x[i], 5)}; ${ys}. Enter opens its run.`;
  }

  moveTo(i) {
    const u = this.plot;
    if (!u) return;
    this.cursor = i;
    const s = this.series.findIndex((_, k) => u.data[k + 1][i] != null);
    const top = s >= 0 ? u.valToPos(u.data[s + 1][i], 'y') : u.bbox.height / uPlot.pxRatio / 2;
    u.setCursor({ left: u.valToPos(this.x[i], 'x'), top });
    this.describe(i);
  }

  onKey(e) {
    if (!this.plot || !this.x.length || e.altKey || e.ctrlKey || e.metaKey) return;
    const n = this.x.length;
    const i = this.cursor;
    const to = { ArrowRight: Math.min(n - 1, i + 1), ArrowLeft: Math.max(0, i - 1), Home: 0, End: n - 1 }[e.key];
    if (to !== undefined) { e.preventDefault(); this.moveTo(to); return; }
    if (e.key === 'Enter' && i >= 0) { e.preventDefault(); this.onPick(this.members[i], e); }
  }

  resize() {
    if (this.plot && Math.abs(this.width() - this.plot.width) >= 4) this.plot.setSize({ width: this.width(), height: this.heightPx });
  }
}

/**
 * A histogram of a sample as uPlot bars: `bins` equal bins over [min, max] (Sturges' rule
 * when not given), with the 5/50/95 percentiles of the model's statistics as lines.
 */
export class Histogram {
  constructor(container, { xLabel, height = 220 }) {
    Object.assign(this, { container, xLabel, heightPx: height });
    container.classList.add('line-plot');
    container.setAttribute('role', 'img');
    new ResizeObserver(() => {
      if (this.plot && Math.abs(this.width() - this.plot.width) >= 4) this.plot.setSize({ width: this.width(), height: this.heightPx });
    }).observe(container);
  }

  width() {
    return Math.max(260, this.container.clientWidth - 2);
  }

  setData(values, stats) {
    this.plot?.destroy();
    this.plot = null;
    const xs = values.filter((v) => v != null && Number.isFinite(v));
    this.container.dataset.count = String(xs.length);
    const describe = stats ? `; mean ${fmt(stats.mean, 4)}, 5 % ${fmt(stats.p5, 4)}, median ${fmt(stats.p50, 4)}, 95 % ${fmt(stats.p95, 4)}` : '';
    this.container.setAttribute('aria-label', `Histogram of ${this.xLabel} over ${xs.length} members${describe}`);
    if (!uPlot) {
      this.container.replaceChildren(h('p', { class: 'error' }, 'The plotting library is not installed: run `npm ci` in web/ and reload.'));
      return;
    }
    if (!xs.length) {
      this.container.replaceChildren(h('p', { class: 'empty' }, 'No members done yet.'));
      this.container.dataset.bins = '0';
      return;
    }
    const min = Math.min(...xs), max = Math.max(...xs);
    const bins = max > min ? Math.max(1, Math.ceil(Math.log2(xs.length) + 1)) : 1;
    const width = max > min ? (max - min) / bins : 1;
    const counts = new Array(bins).fill(0);
    for (const v of xs) counts[Math.min(bins - 1, Math.floor((v - min) / width))]++;
    const centres = counts.map((_, b) => (max > min ? min + (b + 0.5) * width : min));
    this.container.dataset.bins = String(bins);
    const css = getComputedStyle(document.documentElement);
    const fg = css.getPropertyValue('--fg').trim() || '#222';
    const grid = css.getPropertyValue('--grid').trim() || '#ddd';
    const marks = stats ? [['5 %', stats.p5], ['median', stats.p50], ['95 %', stats.p95]] : [];
    this.container.replaceChildren();
    this.plot = new uPlot({
      width: this.width(),
      height: this.heightPx,
      scales: { x: { time: false, range: (u, a, b) => [a - width / 2, b + width / 2] }, y: { range: (u, a, b) => [0, Math.max(1, b)] } },
      series: [
        { label: this.xLabel, value: (u, v) => (v == null ? '–' : fmt(v, 4)) },
        { label: 'members', stroke: PALETTE[0], fill: `${PALETTE[0]}99`, paths: uPlot.paths.bars({ size: [0.95, Infinity], align: 0 }), points: { show: false } },
      ],
      axes: [
        { label: this.xLabel, stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid } },
        { label: 'members', stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid }, size: 50 },
      ],
      legend: { live: true },
      hooks: {
        draw: [(u) => {
          const { ctx } = u;
          const { top, height } = u.bbox;
          const pr = uPlot.pxRatio;
          ctx.save();
          ctx.strokeStyle = PALETTE[1];
          ctx.fillStyle = PALETTE[1];
          ctx.setLineDash([4 * pr, 3 * pr]);
          ctx.font = `${11 * pr}px system-ui, sans-serif`;
          ctx.textAlign = 'left';
          marks.forEach(([label, v], k) => {
            const x = u.valToPos(v, 'x', true);
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, top + height);
            ctx.stroke();
            ctx.fillText(label, x + 3 * pr, top + (12 + 13 * k) * pr);
          });
          ctx.restore();
        }],
      },
    }, [centres, counts], this.container);
    this.container.__plot = this.plot;
  }
}
