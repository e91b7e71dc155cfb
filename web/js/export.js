// Exporting the plots (issue 13): a line plot as PNG (uPlot draws on a canvas: the canvas
// with the legend drawn under it) and as SVG, rebuilt from the plotted series by `plotSvg()`
// (one <path> per series, axes with ticks, axis labels, the legend), which is also what the
// printable report shows. No library: the SVG is a string, so `plotSvg()` runs (and is
// tested) without a browser.

import { fmt } from './dom.js';
import { ticks, logTicks as heatLogTicks, normaliseMap, colour, indexOf, isLogSpaced, relativeDb, refText } from './heatmap.js';

const esc = (s) => String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
const num = (v) => (Math.round(v * 100) / 100).toString();

/** About `count` round ticks (1, 2, 5 times a power of ten) in [min, max] (the heat map's). */
export const linearTicks = (min, max, count = 6) => (max > min ? ticks(min, max, count) : Number.isFinite(min) ? [min] : []);

/** Ticks of a log axis in [min, max] (min > 0): 1, 2, 5 per decade, only the decades over two or more. */
export function logTicks(min, max) {
  if (!(min > 0) || !(max > min)) return [];
  const all = heatLogTicks(min, max);
  return Math.log10(max / min) < 2 ? all : all.filter((t) => Number.isInteger(Math.log10(t)) || Math.abs(Math.log10(t) - Math.round(Math.log10(t))) < 1e-9);
}

/** The finite range of the values of the series (positive only on a log axis). */
function rangeOf(series, key, log) {
  let lo = Infinity, hi = -Infinity;
  for (const s of series) {
    for (const v of s[key]) {
      if (v == null || !Number.isFinite(v) || (log && !(v > 0))) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (!(hi >= lo)) return null;
  if (hi === lo) return log ? [lo / 2, hi * 2] : [lo - 1, hi + 1];
  return [lo, hi];
}

/**
 * A line plot as a standalone SVG document (a string).
 *
 * spec: {title, xLabel, yLabel, logX, logY, width, height, x: [min, max], y: [min, max]
 *        (either range computed from the data when missing),
 *        series: [{label, stroke, dash, width, x: [...], y: [...]}],
 *        markers: [{x, label, color, dash}]}
 *
 * Each series is one <path> (class "series", `data-label` its label); a gap (null, NaN, or a
 * value a log axis cannot show) starts a new subpath. Axes, ticks, labels and the legend are
 * lines and text, so the paths are the series only.
 */
export function plotSvg(spec) {
  const W = spec.width ?? 900, H = spec.height ?? 420;
  const series = spec.series ?? [];
  const legendRows = Math.ceil(series.length / 4);
  const m = { left: 78, right: 16, top: spec.title ? 30 : 12, bottom: 46 + legendRows * 18 };
  const pw = W - m.left - m.right, ph = H - m.top - m.bottom;
  const [x0, x1] = spec.x ?? rangeOf(series, 'x', spec.logX) ?? [0, 1];
  const [y0, y1] = spec.y ?? rangeOf(series, 'y', spec.logY) ?? [0, 1];
  const tx = spec.logX ? (v) => (Math.log10(v) - Math.log10(x0)) / (Math.log10(x1) - Math.log10(x0)) : (v) => (v - x0) / (x1 - x0);
  const ty = spec.logY ? (v) => (Math.log10(v) - Math.log10(y0)) / (Math.log10(y1) - Math.log10(y0)) : (v) => (v - y0) / (y1 - y0);
  const px = (v) => m.left + tx(v) * pw;
  const py = (v) => m.top + ph - ty(v) * ph;
  const ok = (v, log) => v != null && Number.isFinite(v) && (!log || v > 0);
  const out = [];
  out.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="system-ui, sans-serif" font-size="12">`);
  if (spec.title) out.push(`<title>${esc(spec.title)}</title>`);
  out.push(`<rect x="0" y="0" width="${W}" height="${H}" fill="#fff"/>`);
  out.push(`<defs><clipPath id="plot-area"><rect x="${m.left}" y="${m.top}" width="${pw}" height="${ph}"/></clipPath></defs>`);
  if (spec.title) out.push(`<text x="${m.left}" y="18" font-size="14" font-weight="bold" fill="#222">${esc(spec.title)}</text>`);
  // grid and ticks
  const xt = spec.logX ? logTicks(x0, x1) : linearTicks(x0, x1, 8);
  const yt = spec.logY ? logTicks(y0, y1) : linearTicks(y0, y1, 6);
  out.push('<g class="axes" stroke="#ddd" stroke-width="1">');
  for (const t of xt) out.push(`<line x1="${num(px(t))}" x2="${num(px(t))}" y1="${m.top}" y2="${m.top + ph}"/>`);
  for (const t of yt) out.push(`<line x1="${m.left}" x2="${m.left + pw}" y1="${num(py(t))}" y2="${num(py(t))}"/>`);
  out.push(`<rect x="${m.left}" y="${m.top}" width="${pw}" height="${ph}" fill="none" stroke="#222"/>`);
  out.push('</g><g class="tick-labels" fill="#222">');
  for (const t of xt) out.push(`<text x="${num(px(t))}" y="${m.top + ph + 15}" text-anchor="middle">${esc(fmt(t, 3))}</text>`);
  for (const t of yt) out.push(`<text x="${m.left - 6}" y="${num(py(t) + 4)}" text-anchor="end">${esc(fmt(t, 3))}</text>`);
  out.push('</g>');
  if (spec.xLabel) out.push(`<text class="x-label" x="${m.left + pw / 2}" y="${m.top + ph + 33}" text-anchor="middle" fill="#222">${esc(spec.xLabel)}</text>`);
  if (spec.yLabel) out.push(`<text class="y-label" transform="translate(14 ${m.top + ph / 2}) rotate(-90)" text-anchor="middle" fill="#222">${esc(spec.yLabel)}</text>`);
  // markers (natural and mesh frequencies): lines, not paths
  out.push('<g class="markers" clip-path="url(#plot-area)">');
  for (const mk of spec.markers ?? []) {
    if (!ok(mk.x, spec.logX) || mk.x < x0 || mk.x > x1) continue;
    const x = num(px(mk.x));
    out.push(`<line x1="${x}" x2="${x}" y1="${m.top}" y2="${m.top + ph}" stroke="${esc(mk.color ?? '#666')}" stroke-dasharray="${(mk.dash ?? [4, 4]).join(' ')}"/>`);
  }
  out.push('</g>');
  // the series: one path each
  out.push('<g class="series" clip-path="url(#plot-area)" fill="none">');
  for (const s of series) {
    const d = [];
    let pen = false;
    const n = Math.min(s.x.length, s.y.length);
    for (let i = 0; i < n; i++) {
      if (!ok(s.x[i], spec.logX) || !ok(s.y[i], spec.logY)) { pen = false; continue; }
      d.push(`${pen ? 'L' : 'M'}${num(px(s.x[i]))} ${num(py(s.y[i]))}`);
      pen = true;
    }
    const dash = s.dash?.length ? ` stroke-dasharray="${s.dash.join(' ')}"` : '';
    out.push(`<path class="series" data-label="${esc(s.label)}" stroke="${esc(s.stroke ?? '#000')}" stroke-width="${s.width ?? 1.25}"${dash} d="${d.join('')}"/>`);
  }
  out.push('</g>');
  // legend: four entries a row
  out.push('<g class="legend" fill="#222">');
  const colW = pw / 4;
  series.forEach((s, i) => {
    const x = m.left + (i % 4) * colW, y = H - legendRows * 18 + Math.floor(i / 4) * 18 + 2;
    const dash = s.dash?.length ? ` stroke-dasharray="${s.dash.join(' ')}"` : '';
    out.push(`<line x1="${num(x)}" x2="${num(x + 22)}" y1="${y}" y2="${y}" stroke="${esc(s.stroke ?? '#000')}" stroke-width="2"${dash}/>`);
    out.push(`<text x="${num(x + 28)}" y="${y + 4}">${esc(s.label)}</text>`);
  });
  out.push('</g></svg>');
  return out.join('\n');
}

/**
 * A time-frequency map as an SVG document: one <rect> per cell at the map's own resolution,
 * coloured as on the page (viridis, dB relative to the map's largest value over `range` dB),
 * with the axes labelled where the grid's rows and columns are drawn, and the colour bar.
 */
export function heatMapSvg(rawMap, { range = 60, title = '', width = 900, height = 420 } = {}) {
  const map = normaliseMap(rawMap);
  if (!map) return null;
  const { rows } = map;
  const t = map.time_s, fr = map.frequency_hz;
  const nt = rows.length, nf = rows[0].length;
  const { max, rel } = relativeDb(map);
  const f = { left: 70, top: title ? 30 : 10, width: width - 70 - 90, height: height - (title ? 30 : 10) - 45 };
  const cw = f.width / nt, ch = f.height / nf;
  const rgb = (x) => { const [r, g, b] = colour(x); return `rgb(${r | 0},${g | 0},${b | 0})`; };
  const out = [`<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="system-ui, sans-serif" font-size="12">`];
  out.push(`<rect class="background" x="0" y="0" width="${width}" height="${height}" fill="#fff"/>`);
  if (title) out.push(`<title>${esc(title)}</title>`, `<text x="${f.left}" y="18" font-size="14" font-weight="bold" fill="#222">${esc(title)}</text>`);
  out.push('<g class="cells" shape-rendering="crispEdges">');
  for (let i = 0; i < nt; i++) {
    for (let j = 0; j < nf; j++) {
      const db = rel(rows[i][j]);
      out.push(`<rect x="${num(f.left + i * cw)}" y="${num(f.top + f.height - (j + 1) * ch)}" width="${num(cw + 0.05)}" height="${num(ch + 0.05)}" fill="${rgb(1 + db / range)}"/>`);
    }
  }
  out.push('</g>', `<rect x="${f.left}" y="${f.top}" width="${f.width}" height="${f.height}" fill="none" stroke="#222"/>`);
  out.push('<g class="tick-labels" fill="#222">');
  for (const v of ticks(t[0], t[nt - 1], 6)) {
    const x = f.left + ((indexOf(t, v) + 0.5) / nt) * f.width;
    out.push(`<text x="${num(x)}" y="${f.top + f.height + 16}" text-anchor="middle">${esc(fmt(v, 3))}</text>`);
  }
  const logF = isLogSpaced(fr);
  for (const v of logF ? heatLogTicks(fr[0], fr[nf - 1]) : ticks(fr[0], fr[nf - 1], 6)) {
    const y = f.top + f.height - ((indexOf(fr, v) + 0.5) / nf) * f.height;
    out.push(`<text x="${f.left - 6}" y="${num(y + 4)}" text-anchor="end">${esc(fmt(v, 4))}</text>`);
  }
  out.push('</g>');
  out.push(`<text x="${f.left + f.width / 2}" y="${f.top + f.height + 36}" text-anchor="middle" fill="#222">time (s)</text>`);
  out.push(`<text transform="translate(14 ${f.top + f.height / 2}) rotate(-90)" text-anchor="middle" fill="#222">${logF ? 'frequency (Hz, log)' : 'frequency (Hz)'}</text>`);
  const bx = f.left + f.width + 20;
  out.push(`<defs><linearGradient id="bar" x1="0" x2="0" y1="0" y2="1">${Array.from({ length: 10 }, (_, k) => `<stop offset="${num(k / 9)}" stop-color="${rgb(1 - k / 9)}"/>`).join('')}</linearGradient></defs>`);
  out.push(`<rect class="colour-bar" x="${bx}" y="${f.top}" width="14" height="${f.height}" fill="url(#bar)"/>`);
  const [top, bottom] = map.levels && Number.isFinite(max) ? [`${max.toFixed(1)} dB`, `${(max - range).toFixed(1)} dB`] : ['0 dB', `−${range} dB`];
  out.push(`<text x="${bx + 18}" y="${f.top + 8}" fill="#222">${top}</text><text x="${bx + 18}" y="${f.top + f.height}" fill="#222">${bottom}</text>`);
  if (map.levels) out.push(`<text transform="translate(${bx + 80} ${f.top + f.height / 2}) rotate(-90)" text-anchor="middle" fill="#222">${esc(refText(map))}</text>`);
  out.push('</svg>');
  return out.join('\n');
}

/** An SVG string as a data: URL (for an <img>). */
export const svgDataUrl = (text) => `data:image/svg+xml;charset=utf-8,${encodeURIComponent(text)}`;

/**
 * A uPlot canvas as a PNG blob, on white, with the legend (a line and the label of each shown
 * series) drawn under it; `title` above.
 */
export function canvasPng(canvas, { title = '', legend = [] } = {}) {
  const pr = canvas.width / Math.max(1, canvas.clientWidth || canvas.width);
  const rows = Math.ceil(legend.length / 4);
  const head = title ? 24 * pr : 0;
  const out = document.createElement('canvas');
  out.width = canvas.width;
  out.height = canvas.height + head + (rows * 18 + 8) * pr;
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = '#222';
  ctx.font = `bold ${14 * pr}px system-ui, sans-serif`;
  if (title) ctx.fillText(title, 8 * pr, 17 * pr);
  ctx.drawImage(canvas, 0, head);
  ctx.font = `${12 * pr}px system-ui, sans-serif`;
  const colW = out.width / 4;
  legend.forEach((s, i) => {
    const x = (i % 4) * colW + 8 * pr, y = head + canvas.height + (Math.floor(i / 4) * 18 + 12) * pr;
    ctx.strokeStyle = s.stroke ?? '#000';
    ctx.lineWidth = 2 * pr;
    ctx.setLineDash((s.dash ?? []).map((d) => d * pr));
    ctx.beginPath();
    ctx.moveTo(x, y - 4 * pr);
    ctx.lineTo(x + 22 * pr, y - 4 * pr);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#222';
    ctx.fillText(s.label, x + 28 * pr, y);
  });
  return new Promise((resolve, reject) => out.toBlob((b) => (b ? resolve(b) : reject(new Error('the canvas gave no PNG'))), 'image/png'));
}

/** A file name from a text: letters, digits, dots, dashes. */
export const fileName = (text) => String(text).replace(/[^A-Za-z0-9._-]+/g, '-').replace(/^-+|-+$/g, '').slice(0, 80) || 'plot';
