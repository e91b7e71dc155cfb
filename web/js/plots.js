// Line plots (spectra, time histories) on uPlot, with decimation for drawing.
//
// uPlot draws to a canvas and is fast with long series, but drawing a 100 000-point
// series per channel on every zoom would still stall the page. So the plot never hands
// uPlot the full series: for the visible x range it keeps, per pixel column, the first
// and last sample positions with the smallest and largest value of each series (min/max
// decimation), which looks the same as the full series at that width, peaks included.
// Zooming (drag, keys or buttons) decimates the data again for the new range; a plot
// whose data come from the server (`onViewChange`) is handed the new window's data too.

// web/vendor/ is filled by `npm ci` in web/; without it the page works, without plots
const uPlot = await import('../vendor/uPlot.esm.js').then((m) => m.default, () => null);
import { fmt, h } from './dom.js';
import { plotSvg, canvasPng } from './export.js';

/** Colour-blind-safe palette (Okabe-Ito, then Tol's muted). */
export const PALETTE = [
  '#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000',
  '#882255', '#44AA99', '#999933', '#AA4499', '#332288', '#117733', '#661100',
];

/**
 * Min/max decimation of aligned series over x in [lo, hi] into `buckets` pixel columns.
 * x must be increasing. With `logX` the columns are equal in log x. Returns
 * [x, ...ys] as plain arrays (uPlot's aligned data).
 */
export function decimate(x, ys, lo, hi, buckets, logX = false) {
  const n = x.length;
  let i0 = lowerBound(x, lo);
  let i1 = upperBound(x, hi); // exclusive
  if (logX) while (i0 < i1 && !(x[i0] > 0)) i0++;
  // one sample beyond each edge, so lines run to the frame
  if (i0 > 0 && !(logX && !(x[i0 - 1] > 0))) i0--;
  if (i1 < n) i1++;
  const count = i1 - i0;
  if (count <= 2 * buckets + 2) {
    return [Array.from(x.slice(i0, i1)), ...ys.map((y) => Array.from(y.slice(i0, i1)))];
  }
  const pos = logX ? Math.log : (v) => v;
  const p0 = pos(Math.max(x[i0], logX ? Number.MIN_VALUE : -Infinity));
  const span = pos(x[i1 - 1]) - p0 || 1;
  const outX = [];
  const outY = ys.map(() => []);
  let i = i0;
  while (i < i1) {
    const b = Math.floor(((pos(x[i]) - p0) / span) * buckets);
    let j = i + 1;
    while (j < i1 && Math.floor(((pos(x[j]) - p0) / span) * buckets) === b) j++;
    // samples i .. j-1 fall into pixel column b
    if (j - i <= 2) {
      for (let k = i; k < j; k++) {
        outX.push(x[k]);
        ys.forEach((y, s) => outY[s].push(y[k]));
      }
    } else {
      outX.push(x[i], x[j - 1]);
      ys.forEach((y, s) => {
        let mn = Infinity, mx = -Infinity, imn = i, imx = i;
        for (let k = i; k < j; k++) {
          const v = y[k];
          if (v == null || Number.isNaN(v)) continue;
          if (v < mn) { mn = v; imn = k; }
          if (v > mx) { mx = v; imx = k; }
        }
        if (mn === Infinity) outY[s].push(null, null);
        else if (imn <= imx) outY[s].push(mn, mx);
        else outY[s].push(mx, mn);
      });
    }
    i = j;
  }
  return [outX, ...outY];
}

function lowerBound(a, v) {
  let lo = 0, hi = a.length;
  while (lo < hi) { const m = (lo + hi) >> 1; if (a[m] < v) lo = m + 1; else hi = m; }
  return lo;
}
function upperBound(a, v) {
  let lo = 0, hi = a.length;
  while (lo < hi) { const m = (lo + hi) >> 1; if (a[m] <= v) lo = m + 1; else hi = m; }
  return lo;
}

/**
 * A zoomable line plot of one or more tables (each its own x grid) on one pair of axes.
 *
 * tables: [{x, series: [{label, values, stroke, dash, width, show}]}]
 * options: {xLabel, yLabel, logX, logY, height, markers: [{x, label, color, dash}],
 *           points: [{x, y, series: label}], valueFormat,
 *           domain: {min, max} (the whole x range when the tables hold only a window of it),
 *           onViewChange: (view) => void (after every zoom or pan, to fetch that window)}
 */
export class LinePlot {
  constructor(container, options = {}) {
    this.container = container;
    this.options = { logX: false, logY: false, ...options };
    this.tables = [];
    this.plot = null;
    this.view = null;
    this.canvasBox = h('div', { class: 'plot-canvas' });
    this.status = h('p', { class: 'plot-status', 'aria-live': 'polite' });
    container.classList.add('line-plot');
    container.tabIndex = 0;
    container.setAttribute('role', 'group');
    container.setAttribute('aria-roledescription', 'plot');
    container.setAttribute(
      'aria-keyshortcuts', '+ - ArrowLeft ArrowRight 0');
    container.replaceChildren(this.canvasBox, this.status);
    container.addEventListener('keydown', (e) => this.onKey(e));
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
  }

  /** Replaces the data; keeps the zoom when `keepView`. */
  setTables(tables, { keepView = false } = {}) {
    this.tables = tables.filter((t) => t.x && t.x.length && t.series.length);
    this.full = this.fullRange();
    if (!keepView || !this.view) this.view = this.full ? { ...this.full } : null;
    this.build();
  }

  setOptions(patch) {
    Object.assign(this.options, patch);
    this.full = this.fullRange();
    if (patch.logX !== undefined) this.view = this.full ? { ...this.full } : null;
    this.build();
  }

  /** Shows or hides a series by label (in every table). */
  setShow(label, show) {
    for (const t of this.tables) for (const s of t.series) if (s.label === label) s.show = show;
    if (!this.plot) return;
    this.plot.series.forEach((s, i) => {
      if (i > 0 && s._label === label) this.plot.setSeries(i, { show });
    });
    this.updateStatus();
  }

  fullRange() {
    const d = this.options.domain;
    if (d && d.max > d.min) return { min: d.min, max: d.max };
    let lo = Infinity, hi = -Infinity;
    for (const t of this.tables) {
      const x = t.x;
      let first = 0;
      if (this.options.logX) while (first < x.length && !(x[first] > 0)) first++;
      if (first < x.length) {
        lo = Math.min(lo, x[first]);
        hi = Math.max(hi, x[x.length - 1]);
      }
    }
    if (!(hi > lo)) return null;
    return { min: lo, max: hi };
  }

  width() {
    return Math.max(300, this.container.clientWidth - 2);
  }

  height() {
    return this.options.height ?? Math.round(Math.min(520, Math.max(260, window.innerHeight * 0.42)));
  }

  /** The decimated, joined data for the current view. */
  data() {
    const buckets = Math.max(200, Math.round(this.width()));
    const parts = this.tables.map((t) => {
      const d = decimate(t.x, t.series.map((s) => s.values), this.view.min, this.view.max, buckets, this.options.logX);
      if (this.options.logY) for (let s = 1; s < d.length; s++) d[s] = d[s].map((v) => (v > 0 ? v : null));
      return d;
    });
    return parts.length === 1 ? parts[0] : uPlot.join(parts);
  }

  build() {
    this.plot?.destroy();
    this.plot = null;
    if (!uPlot) {
      this.canvasBox.replaceChildren(h('p', { class: 'error' }, 'The plotting library is not installed: run `npm ci` in web/ and reload.'));
      this.container.dataset.points = '0';
      return;
    }
    if (!this.tables.length || !this.view) {
      this.canvasBox.replaceChildren(h('p', { class: 'empty' }, this.options.emptyText ?? 'No data.'));
      this.container.dataset.points = '0';
      return;
    }
    const o = this.options;
    const valueFormat = o.valueFormat ?? ((v) => fmt(v));
    const series = [{
      label: o.xLabel ?? 'x',
      value: (u, v) => (v == null ? '–' : fmt(v, 5)),
    }];
    for (const t of this.tables) {
      for (const s of t.series) {
        series.push({
          label: s.label,
          _label: s.label,
          stroke: s.stroke,
          width: s.width ?? 1.25,
          dash: s.dash,
          show: s.show !== false,
          spanGaps: this.tables.length > 1,
          points: { show: false },
          value: (u, v) => valueFormat(v),
        });
      }
    }
    const self = this;
    const css = getComputedStyle(document.documentElement);
    const fg = css.getPropertyValue('--fg').trim() || '#222';
    const grid = css.getPropertyValue('--grid').trim() || '#ddd';
    const opts = {
      width: this.width(),
      height: this.height(),
      series,
      scales: {
        // exactly the view (a log scale would otherwise widen it to whole decades)
        x: { time: false, auto: false, distr: o.logX ? 3 : 1, log: 10, range: (u, min, max) => [min, max] },
        y: { distr: o.logY ? 3 : 1, log: 10 },
      },
      axes: [
        { label: o.xLabel, stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid } },
        { label: o.yLabel, stroke: fg, grid: { stroke: grid }, ticks: { stroke: grid }, size: 70,
          values: (u, splits) => splits.map((v) => (v == null ? '' : fmt(v, 3))) },
      ],
      cursor: {
        drag: { x: true, y: false, setScale: false },
        bind: {
          // double click resets the zoom to the whole data (uPlot would reset to the
          // decimated window it was given)
          dblclick: () => () => { self.reset(); return null; },
        },
      },
      legend: { live: true },
      hooks: {
        setSelect: [(u) => {
          if (u.select.width > 2) {
            const min = u.posToVal(u.select.left, 'x');
            const max = u.posToVal(u.select.left + u.select.width, 'x');
            u.setSelect({ left: 0, width: 0, top: 0, height: 0 }, false);
            self.zoomTo(min, max);
          }
        }],
        draw: [(u) => self.drawMarkers(u)],
        setSeries: [() => self.updateStatus()],
      },
    };
    this.canvasBox.replaceChildren();
    const data = this.data();
    this.plot = new uPlot(opts, data, this.canvasBox);
    this.plot.setScale('x', { min: this.view.min, max: this.view.max });
    this.container.__plot = this.plot;
    this.updateStatus();
  }

  /** Counts drawn points of the visible series (also read by the browser test). */
  updateStatus() {
    if (!this.plot) return;
    const d = this.plot.data;
    let points = 0;
    this.plot.series.forEach((s, i) => {
      if (i > 0 && s.show) for (const v of d[i]) if (v != null && Number.isFinite(v)) points++;
    });
    this.container.dataset.points = String(points);
    const shown = this.plot.series.filter((s, i) => i > 0 && s.show).length;
    const zoomed = this.full && (this.view.min > this.full.min || this.view.max < this.full.max);
    this.status.textContent = `${shown} series shown; ${this.options.xLabel ?? 'x'} from ${fmt(this.view.min, 5)} to ${fmt(this.view.max, 5)}${zoomed ? ' (zoomed)' : ''}.`;
  }

  zoomTo(min, max) {
    if (!this.full) return;
    const lo = Math.max(this.full.min, Math.min(min, max));
    const hi = Math.min(this.full.max, Math.max(min, max));
    if (!(hi > lo)) return;
    this.view = { min: lo, max: hi };
    if (this.plot) {
      this.plot.batch(() => {
        this.plot.setData(this.data(), false);
        this.plot.setScale('x', { min: lo, max: hi });
      });
      this.updateStatus();
    }
    this.options.onViewChange?.(this.view);
  }

  reset() {
    if (this.full) this.zoomTo(this.full.min, this.full.max);
  }

  /** Zooms by `factor` (< 1 zooms in) around the middle of the view. */
  zoomBy(factor) {
    const { min, max } = this.view;
    if (this.options.logX) {
      const a = Math.log(min), b = Math.log(max), m = (a + b) / 2, r = ((b - a) / 2) * factor;
      this.zoomTo(Math.exp(m - r), Math.exp(m + r));
    } else {
      const m = (min + max) / 2, r = ((max - min) / 2) * factor;
      this.zoomTo(m - r, m + r);
    }
  }

  /** Pans by a fraction of the view width. */
  panBy(fraction) {
    let { min, max } = this.view;
    const log = this.options.logX;
    const f = log ? Math.log : (v) => v, g = log ? Math.exp : (v) => v;
    let a = f(min), b = f(max);
    let d = (b - a) * fraction;
    const fa = f(this.full.min), fb = f(this.full.max);
    if (a + d < fa) d = fa - a;
    if (b + d > fb) d = fb - b;
    this.zoomTo(g(a + d), g(b + d));
  }

  /** Moves the readout cursor by `dx` CSS pixels (keyboard), onto the first shown series. */
  moveCursor(dx) {
    const u = this.plot;
    const w = u.bbox.width / uPlot.pxRatio;
    const left = Math.max(0, Math.min(w - 1, (u.cursor.left >= 0 ? u.cursor.left : w / 2) + dx));
    const i = u.posToIdx(left);
    const s = u.series.findIndex((x, k) => k > 0 && x.show && u.data[k][i] != null);
    const top = s > 0 ? u.valToPos(u.data[s][i], 'y') : (u.bbox.height / uPlot.pxRatio) / 2;
    u.setCursor({ left, top });
  }

  onKey(e) {
    if (!this.plot || e.altKey || e.ctrlKey || e.metaKey) return;
    if (e.shiftKey && (e.key === 'ArrowLeft' || e.key === 'ArrowRight')) {
      e.preventDefault();
      this.moveCursor(e.key === 'ArrowLeft' ? -3 : 3);
      return;
    }
    const actions = {
      '+': () => this.zoomBy(0.5), '=': () => this.zoomBy(0.5), '-': () => this.zoomBy(2),
      ArrowLeft: () => this.panBy(-0.25), ArrowRight: () => this.panBy(0.25),
      '0': () => this.reset(), Home: () => this.reset(),
    };
    const act = actions[e.key];
    if (act) { e.preventDefault(); act(); }
  }

  resize() {
    if (!this.plot) return;
    const w = this.width();
    if (Math.abs(w - this.plot.width) < 4) return;
    this.plot.setSize({ width: w, height: this.height() });
    this.zoomTo(this.view.min, this.view.max);
  }

  /** Vertical lines (natural and mesh frequencies) and peak markers, over the series. */
  drawMarkers(u) {
    const { ctx } = u;
    const { left, top, width, height } = u.bbox;
    const pr = uPlot.pxRatio;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    ctx.font = `${11 * pr}px system-ui, sans-serif`;
    ctx.textAlign = 'left'; // uPlot leaves the axes' alignment set
    ctx.textBaseline = 'alphabetic';
    const lastLabelX = [];
    const markers = [...(this.options.markers ?? [])].sort((a, b) => a.x - b.x);
    for (const m of markers) {
      if (m.x < this.view.min || m.x > this.view.max) continue;
      const px = u.valToPos(m.x, 'x', true);
      ctx.strokeStyle = m.color ?? '#666';
      ctx.lineWidth = pr;
      ctx.setLineDash((m.dash ?? [4, 4]).map((d) => d * pr));
      ctx.beginPath();
      ctx.moveTo(px, top);
      ctx.lineTo(px, top + height);
      ctx.stroke();
      // a label only where it does not run into the previous one of its row
      const row = m.row ?? 0;
      const w = ctx.measureText(m.label ?? '').width;
      if (m.label && px >= (lastLabelX[row] ?? -Infinity)) {
        ctx.fillStyle = m.color ?? '#666';
        ctx.fillText(m.label, px + 3 * pr, top + row * 13 * pr + 12 * pr);
        lastLabelX[row] = px + w + 8 * pr;
      }
    }
    ctx.setLineDash([]);
    const shown = new Map();
    u.series.forEach((s, i) => { if (i > 0 && s.show) shown.set(s._label, s.stroke()); });
    for (const p of this.options.points ?? []) {
      if (!shown.has(p.series) || p.x < this.view.min || p.x > this.view.max) continue;
      if (this.options.logY && !(p.y > 0)) continue;
      const px = u.valToPos(p.x, 'x', true);
      const py = u.valToPos(p.y, 'y', true);
      const r = 5 * pr;
      ctx.fillStyle = shown.get(p.series);
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = pr;
      ctx.beginPath();
      ctx.moveTo(px, py - 2 * pr);
      ctx.lineTo(px - r, py - 2 * pr - 1.7 * r);
      ctx.lineTo(px + r, py - 2 * pr - 1.7 * r);
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    }
    ctx.restore();
  }

  /**
   * What is drawn, for export: the shown series as plotted (decimated for the view), the
   * view, the y range uPlot chose, the axis labels and the markers.
   */
  exportSpec(title = '') {
    const u = this.plot;
    if (!u) return null;
    const meta = new Map();
    for (const t of this.tables) for (const s of t.series) meta.set(s.label, s);
    const series = [];
    u.series.forEach((s, i) => {
      if (i === 0 || !s.show) return;
      const m = meta.get(s._label) ?? {};
      series.push({ label: s._label, stroke: m.stroke, dash: m.dash, width: m.width, x: u.data[0], y: u.data[i] });
    });
    const o = this.options;
    return {
      title, xLabel: o.xLabel, yLabel: o.yLabel, logX: !!o.logX, logY: !!o.logY,
      x: [this.view.min, this.view.max], y: [u.scales.y.min, u.scales.y.max],
      series, markers: o.markers ?? [],
    };
  }

  /** The plot as an SVG document (string), rebuilt from the plotted series. */
  toSvg(title = '') {
    const spec = this.exportSpec(title);
    return spec ? plotSvg({ ...spec, width: Math.round(this.plot.width), height: Math.round(this.plot.height) + 60 }) : null;
  }

  /** The plot as a PNG blob: uPlot's canvas with the legend under it. */
  toPng(title = '') {
    const spec = this.exportSpec(title);
    if (!spec) return Promise.reject(new Error('nothing is drawn'));
    return canvasPng(this.plot.ctx.canvas, { title, legend: spec.series });
  }

  destroy() {
    this.resizeObserver.disconnect();
    this.plot?.destroy();
  }
}
