// The time-frequency map as a heat map on a canvas: time across, frequency up, coloured by
// its level relative to the map's largest value (viridis colours, 60 dB range by default),
// with axes, a colour bar and a readout under the pointer or keyboard cursor. A map of levels
// (`level_db`, dB re `reference`: the fine map of GET .../time-frequency/{name}, computed by
// the model) is drawn and read out in dB re its reference; a map of magnitudes (the
// summary's coarse maps) relative to its largest value.

import { fmt } from './dom.js';

// Viridis at 10 stops; linear interpolation between them (also the study maps' colours).
const VIRIDIS = [
  [68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [110, 206, 88], [181, 222, 43], [253, 231, 37],
];

export function colour(t) {
  const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  const a = VIRIDIS[i], b = VIRIDIS[i + 1];
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}

/**
 * Normalises a map to rows = time, columns = frequency, whichever way it is stored.
 * Returns null when the shape does not fit its axes.
 */
export function normaliseMap(map) {
  if (!map || !map.time_s || !map.frequency_hz) return null;
  const levels = Array.isArray(map.level_db);
  if (!levels && !Array.isArray(map.magnitude)) return null;
  const nt = map.time_s.length, nf = map.frequency_hz.length;
  const m = levels ? map.level_db : map.magnitude;
  const out = normaliseRows(map, m, nt, nf);
  if (out) out.levels = levels;
  return out;
}

/**
 * Each cell's level relative to the map's largest, dB (−∞ where there is nothing): the
 * model's levels minus their maximum, or 20 log10 of magnitude over its maximum.
 */
export function relativeDb(map) {
  const { rows } = map;
  if (map.levels) {
    let max = -Infinity;
    for (const r of rows) for (const v of r) if (v != null && v > max) max = v;
    return { max, rel: (v) => (v == null || !Number.isFinite(max) ? -Infinity : v - max) };
  }
  let max = 0;
  for (const r of rows) for (const v of r) if (v > max) max = v;
  return { max, rel: (v) => (v > 0 && max > 0 ? 20 * Math.log10(v / max) : -Infinity) };
}

function normaliseRows(map, m, nt, nf) {
  if (m.length === nt && m[0]?.length === nf) return { ...map, rows: m };
  if (m.length === nf && m[0]?.length === nt) {
    const rows = Array.from({ length: nt }, (_, i) => m.map((r) => r[i]));
    return { ...map, rows };
  }
  return null;
}

export class HeatMap {
  constructor(canvas, readout) {
    this.canvas = canvas;
    this.readout = readout;
    this.map = null;
    this.range = 60;
    this.cursor = null;
    canvas.tabIndex = 0;
    canvas.addEventListener('mousemove', (e) => this.onPointer(e));
    canvas.addEventListener('mouseleave', () => { this.cursor = null; this.draw(); });
    canvas.addEventListener('keydown', (e) => this.onKey(e));
    new ResizeObserver(() => this.draw()).observe(canvas.parentElement);
  }

  setMap(map, label) {
    this.map = normaliseMap(map);
    this.label = label;
    this.cursor = null;
    this.image = null;
    this.draw();
  }

  setRange(db) {
    this.range = db;
    this.image = null;
    this.draw();
  }

  /** The map at its own resolution as an image (recomputed when the map or range changes). */
  buildImage() {
    const { rows } = this.map;
    const nt = rows.length, nf = rows[0].length;
    const { max, rel } = relativeDb(this.map);
    this.max = max;
    this.rel = rel;
    const img = new ImageData(nt, nf);
    for (let i = 0; i < nt; i++) {
      for (let j = 0; j < nf; j++) {
        const db = rel(rows[i][j]);
        const [r, g, b] = colour(1 + db / this.range);
        const o = ((nf - 1 - j) * nt + i) * 4; // frequency up
        img.data[o] = r; img.data[o + 1] = g; img.data[o + 2] = b; img.data[o + 3] = 255;
      }
    }
    const off = document.createElement('canvas');
    off.width = nt;
    off.height = nf;
    off.getContext('2d').putImageData(img, 0, 0);
    this.image = off;
  }

  frame() {
    const w = this.canvas.clientWidth, hgt = this.canvas.clientHeight;
    // the right margin holds the colour bar and its labels (with the reference for levels)
    const right = this.map?.levels ? 150 : 90;
    return { left: 70, top: 10, width: Math.max(50, w - 70 - right), height: Math.max(50, hgt - 10 - 45), w, h: hgt };
  }

  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, hgt = c.clientHeight;
    if (!w || !hgt) return;
    c.width = Math.round(w * dpr);
    c.height = Math.round(hgt * dpr);
    const ctx = c.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, hgt);
    const css = getComputedStyle(document.documentElement);
    const fg = css.getPropertyValue('--fg').trim() || '#222';
    ctx.fillStyle = fg;
    ctx.font = '12px system-ui, sans-serif';
    if (!this.map) {
      ctx.fillText('No time-frequency map.', 10, 20);
      c.dataset.cells = '0';
      return;
    }
    if (!this.image) this.buildImage();
    const f = this.frame();
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(this.image, f.left, f.top, f.width, f.height);
    c.dataset.cells = String(this.map.rows.length * this.map.rows[0].length);
    // axes: ticks placed by the grid's own values, so that a non-uniform (for example a
    // wavelet's logarithmic) frequency grid is labelled where its rows are drawn
    const t = this.map.time_s, fr = this.map.frequency_hz;
    const nt = t.length, nf = fr.length;
    ctx.strokeStyle = fg;
    ctx.strokeRect(f.left, f.top, f.width, f.height);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const v of ticks(t[0], t[nt - 1], 6)) {
      const x = f.left + ((indexOf(t, v) + 0.5) / nt) * f.width;
      ctx.fillRect(x, f.top + f.height, 1, 4);
      ctx.fillText(fmt(v, 3), x, f.top + f.height + 6);
    }
    ctx.fillText('time (s)', f.left + f.width / 2, f.top + f.height + 24);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    const logF = isLogSpaced(fr);
    c.dataset.frequencyAxis = logF ? 'log' : 'linear';
    for (const v of logF ? logTicks(fr[0], fr[nf - 1]) : ticks(fr[0], fr[nf - 1], 6)) {
      const y = f.top + f.height - ((indexOf(fr, v) + 0.5) / nf) * f.height;
      ctx.fillRect(f.left - 4, y, 4, 1);
      ctx.fillText(fmt(v, 4), f.left - 6, y);
    }
    ctx.save();
    ctx.translate(14, f.top + f.height / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText(logF ? 'frequency (Hz, log)' : 'frequency (Hz)', 0, 0);
    ctx.restore();
    // colour bar
    const bx = f.left + f.width + 20, bw = 14;
    for (let i = 0; i < f.height; i++) {
      const [r, g, b] = colour(1 - i / f.height);
      ctx.fillStyle = `rgb(${r | 0},${g | 0},${b | 0})`;
      ctx.fillRect(bx, f.top + i, bw, 1);
    }
    ctx.fillStyle = fg;
    ctx.textAlign = 'left';
    if (this.map.levels && Number.isFinite(this.max)) {
      // absolute levels: the top of the bar is the map's largest level, re its reference
      ctx.fillText(`${this.max.toFixed(1)} dB`, bx + bw + 4, f.top + 4);
      ctx.fillText(`${(this.max - this.range).toFixed(1)} dB`, bx + bw + 4, f.top + f.height - 4);
      ctx.save();
      ctx.translate(bx + bw + 72, f.top + f.height / 2);
      ctx.rotate(-Math.PI / 2);
      ctx.textAlign = 'center';
      ctx.fillText(refText(this.map), 0, 0);
      ctx.restore();
    } else {
      ctx.fillText('0 dB', bx + bw + 4, f.top + 4);
      ctx.fillText(`−${this.range} dB`, bx + bw + 4, f.top + f.height - 4);
    }
    c.dataset.topHz = String(fr[nf - 1]);
    // cursor
    if (this.cursor) {
      const { i, j } = this.cursor;
      const x = f.left + ((i + 0.5) / nt) * f.width;
      const y = f.top + f.height - ((j + 0.5) / nf) * f.height;
      ctx.strokeStyle = '#fff';
      ctx.strokeRect(x - 4, y - 4, 8, 8);
      const v = this.map.rows[i][j];
      const db = this.rel(v);
      const below = Number.isFinite(db) ? `${(-db).toFixed(1)} dB below the map's largest` : 'nothing';
      this.readout.textContent = this.map.levels
        ? `t = ${fmt(t[i], 4)} s, f = ${fmt(fr[j], 5)} Hz: ${v == null ? 'no level (zero)' : `${v.toFixed(2)} ${refText(this.map)}`} (peak, ${below})`
        : `t = ${fmt(t[i], 4)} s, f = ${fmt(fr[j], 5)} Hz: ${fmt(v)}${this.map.unit ? ` ${this.map.unit.replace(/\^2/g, '²')}` : ''} (${Number.isFinite(db) ? db.toFixed(1) : '−∞'} dB re the map's largest)`;
      this.readout.dataset.level = v == null ? '' : String(v);
    }
  }

  onPointer(e) {
    if (!this.map) return;
    const r = this.canvas.getBoundingClientRect();
    const f = this.frame();
    const x = e.clientX - r.left - f.left, y = e.clientY - r.top - f.top;
    if (x < 0 || y < 0 || x > f.width || y > f.height) return;
    const nt = this.map.time_s.length, nf = this.map.frequency_hz.length;
    this.cursor = {
      i: Math.min(nt - 1, Math.floor((x / f.width) * nt)),
      j: Math.min(nf - 1, Math.floor(((f.height - y) / f.height) * nf)),
    };
    this.draw();
  }

  onKey(e) {
    if (!this.map) return;
    const nt = this.map.time_s.length, nf = this.map.frequency_hz.length;
    const c = this.cursor ?? { i: 0, j: 0 };
    const step = e.shiftKey ? 10 : 1;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    const m = moves[e.key];
    if (!m) return;
    e.preventDefault();
    this.cursor = { i: Math.max(0, Math.min(nt - 1, c.i + m[0])), j: Math.max(0, Math.min(nf - 1, c.j + m[1])) };
    this.draw();
  }
}

/** "dB re 1e-6 m/s²" of a level map (its `label`, else re its reference). */
export function refText(map) {
  return String(map.label ?? `dB re ${map.reference ?? 1}`).replace(/\^2/g, '²');
}

/** Fractional index of value v in the increasing grid a (linear between grid points). */
export function indexOf(a, v) {
  let lo = 0, hi = a.length - 1;
  if (v <= a[0]) return 0;
  if (v >= a[hi]) return hi;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (a[m] <= v) lo = m; else hi = m; }
  return lo + (v - a[lo]) / (a[hi] - a[lo] || 1);
}

/** Whether a grid has (nearly) equal ratios rather than equal steps. */
export function isLogSpaced(a) {
  if (a.length < 3 || !(a[0] > 0)) return false;
  const r1 = a[1] / a[0], r2 = a[a.length - 1] / a[a.length - 2];
  const d1 = a[1] - a[0], d2 = a[a.length - 1] - a[a.length - 2];
  return Math.abs(r1 - r2) < 1e-3 * r1 && Math.abs(d2 - d1) > 0.1 * d1;
}

/** 1-2-5 ticks per decade in [a, b]. */
export function logTicks(a, b) {
  const out = [];
  for (let e = Math.floor(Math.log10(a)); e <= Math.ceil(Math.log10(b)); e++) {
    for (const m of [1, 2, 5]) { const v = m * 10 ** e; if (v >= a && v <= b) out.push(Number(v.toPrecision(6))); }
  }
  return out;
}

/** About `count` round tick values in [a, b]. */
export function ticks(a, b, count) {
  const span = b - a;
  if (!(span > 0)) return [a];
  const raw = span / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? raw;
  const out = [];
  for (let v = Math.ceil(a / step) * step; v <= b + 1e-9 * span; v += step) out.push(Number(v.toPrecision(12)));
  return out;
}
