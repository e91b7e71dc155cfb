// The one-page report of a run (issue 13): its configuration in short, the metrics per gear
// and the main plots as images (the spectra and the time histories of the shaft
// displacements as SVG rebuilt by plotSvg(), the time-frequency map by heatMapSvg()),
// laid out for print (style.css `@media print`): the browser's "Print" / "Save as PDF"
// makes the PDF. Drawn from the summary and four channel envelopes: no full result.

import * as api from './api.js';
import { h, fmt } from './dom.js';
import { GEARS } from './form.js';
import { PALETTE } from './plots.js';
import { plotSvg, svgDataUrl, heatMapSvg } from './export.js';

const DISPLACEMENTS = ['x1', 'y1', 'x2', 'y2'];

/** The configuration in short: [label, value] rows. */
export function configSummary(config) {
  if (!config || typeof config !== 'object') return [];
  const sim = config.simulation ?? {}, ex = config.excitation ?? {}, lub = config.lubricant ?? {};
  const vt = lub.viscosity_temperature;
  const orders = Array.isArray(ex.orders) ? ex.orders.map((o) => `order ${fmt(o.order)}: ${fmt(o.amplitude_rpm)} rpm`).join(', ') : '';
  const pairs = config.gear_pairs ?? {};
  return [
    ['Name', config.name || '–'],
    ['Run length', Number.isFinite(sim.duration_s) ? `${fmt(sim.duration_s)} s, of which ${fmt(sim.discard_s ?? 0)} s start-up discarded` : '–'],
    ['Sampling', [Number.isFinite(sim.sample_rate_hz) && `${fmt(sim.sample_rate_hz)} Hz`, sim.integrator && `integrator ${sim.integrator}`, Number.isFinite(sim.step_s) && `step ${fmt(sim.step_s)} s`].filter(Boolean).join(', ') || '–'],
    ['Excitation', [ex.kind, Number.isFinite(ex.mean_speed_rpm) && `idle ${fmt(ex.mean_speed_rpm)} rpm`, orders].filter(Boolean).join('; ') || '–'],
    ['Lubricant', vt ? `oil at ${fmt(vt.oil_temperature_c)} °C (viscosity-temperature line)` : Number.isFinite(lub.viscosity_pa_s) ? `η₀ = ${fmt(lub.viscosity_pa_s)} Pa·s` : '–'],
    ['Backlash (µm)', GEARS.filter((g) => pairs[g]).map((g) => `${g} ${fmt(pairs[g].backlash_um)}`).join(', ') || '–'],
  ];
}

function metricsTable(metrics) {
  const gears = GEARS.filter((g) => metrics?.gears?.[g]);
  const um = (v) => (Number.isFinite(v) ? fmt(v * 1e6) : '–');
  const cols = [
    ['Rattles', (g) => (g.rattles ? 'yes' : 'no')],
    ['Impacts / cycle, drive', (g) => fmt(g.impacts_per_cycle_drive)],
    ['Impacts / cycle, coast', (g) => fmt(g.impacts_per_cycle_coast)],
    ['Rattle power (W)', (g) => fmt(g.rattle_power_w)],
    ['Peak acceleration (rad/s²)', (g) => fmt(g.peak_acceleration_rad_s2)],
    ['Min film, drive (µm)', (g) => um(g.min_film_drive_m)],
    ['Min film, coast (µm)', (g) => um(g.min_film_coast_m)],
    ['Rattle ratio', (g) => fmt(g.rattle_ratio)],
  ];
  return h('table', { class: 'data-table compact', id: 'report-metrics' },
    h('caption', {}, 'Rattle metrics per gear'),
    h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Gear'), cols.map(([t]) => h('th', { scope: 'col' }, t)))),
    h('tbody', {}, gears.map((gear) => h('tr', { class: metrics.gears[gear].rattles ? 'rattling' : null },
      h('th', { scope: 'row' }, gear), cols.map(([, f], i) => h('td', { class: i ? 'num' : null }, f(metrics.gears[gear])))))));
}

/** The spectra of the shaft displacements (the summary's, at plot resolution) as SVG. */
function spectraSvg(result) {
  const sp = result?.spectra;
  const names = DISPLACEMENTS.filter((n) => sp?.channels?.[n]);
  if (!names.length) return null;
  return plotSvg({
    title: 'Spectra of the shaft displacements', xLabel: 'frequency (Hz)', yLabel: 'amplitude (m)', logY: true, width: 900, height: 330,
    series: names.map((n, i) => ({ label: n, stroke: PALETTE[i], x: sp.frequency_hz, y: sp.channels[n] })),
  });
}

/** The time histories of the shaft displacements (envelopes at 900 points) as SVG. */
async function historiesSvg(id, result) {
  const has = new Set((result?.channels ?? []).filter((c) => c.kind === 'time_history').map((c) => c.name));
  const names = DISPLACEMENTS.filter((n) => has.has(n));
  if (!names.length) return null;
  const answers = await Promise.all(names.map((n) => api.channel(id, n, { points: 900 })));
  const series = answers.map((a, i) => {
    const x = [], y = [];
    if (a.envelope) a.time_s.forEach((t, b) => { x.push(t, t); y.push(a.min[b], a.max[b]); });
    else { x.push(...a.time_s); y.push(...a.values); }
    return { label: names[i], stroke: PALETTE[i], x, y };
  });
  return plotSvg({ title: 'Shaft displacements against time', xLabel: 'time (s)', yLabel: 'displacement (m)', width: 900, height: 330, series });
}

/**
 * Draws the report of run `id` into `root`. `tfChannel`: the channel of the time-frequency map
 * shown on the result page (else an acceleration); `onClose` goes back to the result.
 */
export async function renderReport(root, { id, job, result, name, tfChannel, onClose }) {
  const config = job?.config ?? result?.config;
  const metrics = result?.metrics ?? {};
  const figures = h('div', { class: 'report-figures' }, h('p', { class: 'loading' }, 'Drawing the plots…'));
  const finished = job?.finished_at ? new Date(job.finished_at).toLocaleString() : '';
  root.replaceChildren(
    h('div', { class: 'report-actions toolbar' },
      h('button', { type: 'button', class: 'primary', id: 'report-print', onclick: () => window.print() }, 'Print or save as PDF'),
      h('button', { type: 'button', id: 'report-close', onclick: onClose }, 'Back to the result'),
      h('span', { class: 'hint' }, 'One page, A4 or Letter: the browser’s print dialog saves it as PDF.')),
    h('article', { class: 'report', id: 'report', 'aria-labelledby': 'report-title' },
      h('h2', { id: 'report-title' }, `Rattle report: ${name || config?.name || id}`),
      h('p', { class: 'report-meta' }, [`Run ${id}`, finished && `finished ${finished}`, result?.model_version && `model ${result.model_version}`, api.shareUrl(id)].filter(Boolean).join(' · ')),
      h('div', { class: 'report-top' },
        h('section', { 'aria-labelledby': 'report-h-config' }, h('h3', { id: 'report-h-config' }, 'Configuration'),
          h('dl', { class: 'report-config', id: 'report-config' }, configSummary(config).map(([k, v]) => [h('dt', {}, k), h('dd', {}, v)]))),
        h('section', { 'aria-labelledby': 'report-h-result' }, h('h3', { id: 'report-h-result' }, 'Result'),
          h('p', { id: 'report-summary' }, `Rattling gears: ${(metrics.rattling_gears ?? []).join(', ') || 'none'}. `,
            Number.isFinite(metrics.total_rattle_power_w) ? `Total rattle power ${fmt(metrics.total_rattle_power_w)} W. ` : '',
            Number.isFinite(metrics.engine_cycles) ? `${fmt(metrics.engine_cycles)} engine cycles in ${fmt(metrics.recorded_s)} s recorded.` : ''),
          (result?.warnings ?? []).length ? h('ul', { class: 'warnings' }, result.warnings.map((w) => h('li', {}, w))) : null)),
      metrics.gears ? metricsTable(metrics) : h('p', {}, 'Metrics: not available.'),
      figures));
  const images = [];
  const sp = spectraSvg(result);
  if (sp) images.push(h('img', { src: svgDataUrl(sp), alt: 'Amplitude spectra of the shaft displacements x1, y1, x2, y2 against frequency, log amplitude', class: 'report-plot' }));
  try {
    const th = await historiesSvg(id, result);
    if (th) images.push(h('img', { src: svgDataUrl(th), alt: 'Time histories of the shaft displacements x1, y1, x2, y2 (each pixel column’s minimum and maximum)', class: 'report-plot' }));
  } catch (err) {
    images.push(h('p', {}, `Time histories: ${err.message}`));
  }
  const maps = result?.time_frequency ?? {};
  const channel = maps[tfChannel] ? tfChannel : Object.keys(maps).find((c) => c.startsWith('accel_')) ?? Object.keys(maps)[0];
  const tf = channel ? heatMapSvg(maps[channel], { title: `Time-frequency map, ${channel} (dB relative to its largest value)`, width: 900, height: 330 }) : null;
  if (tf) images.push(h('img', { src: svgDataUrl(tf), alt: `Time-frequency map of ${channel}, in dB relative to its largest value over 60 dB`, class: 'report-plot tf' }));
  figures.replaceChildren(...images);
  root.dataset.ready = 'true';
}
