// The result view: rattle metrics per gear, mesh and natural frequencies, spectra with
// peaks and overlay, time histories, the time-frequency map and the mode shapes.
//
// The view works from the result summary (GET .../result: metrics, modes, peaks, the channel
// index, spectra and time-frequency maps at plot resolution) and fetches the time histories
// it shows from the channel endpoint, at the plot's width for the visible window: on first
// view the shown channels of the shown group, again for each zoom or pan. Sections the
// summary does not carry are shown as "not available".

import { h, svg, fmt, download, whenVisible } from './dom.js';
import { LinePlot, PALETTE } from './plots.js';
import { HeatMap, refText } from './heatmap.js';
import * as api from './api.js';
import { GEARS } from './form.js';
import { unitsText } from './explain.js';
import { compareCard, runLabels, RUN_DASH, RUN_COLOURS } from './compare.js';
import { canvasPng, fileName, heatMapSvg } from './export.js';
import { renderNvh, fmtRef } from './nvh.js';

const SPECTRUM_GROUPS = [
  { key: 'displacement', label: 'Shaft displacements x1, y1, x2, y2', unit: 'm', match: (n) => /^[xy][12]$/.test(n) },
  { key: 'bearing', label: 'Bearing forces', unit: 'N', match: (n) => n.startsWith('bearing_') },
  { key: 'accel', label: 'Wheel accelerations', unit: 'rad/s²', match: (n) => n.startsWith('accel_phi') },
  { key: 'shaft-accel', label: 'Shaft accelerations', unit: 'm/s²', match: (n) => /^accel_[xy][12]$/.test(n) },
];

const HISTORY_GROUPS = [
  { key: 'displacement', label: 'Shaft displacements', unit: 'm', match: (n) => /^[xy][12]$/.test(n) },
  { key: 'film', label: 'Film thickness per flank and mesh', unit: 'm', match: (n) => n.startsWith('film_'), logY: true, firstShown: 2 },
  { key: 'accel', label: 'Wheel accelerations', unit: 'rad/s²', match: (n) => n.startsWith('accel_phi') },
  { key: 'shaft-accel', label: 'Shaft accelerations', unit: 'm/s²', match: (n) => /^accel_[xy][12]$/.test(n) },
  { key: 'load', label: 'Mesh loads per flank', unit: 'N', match: (n) => n.startsWith('load_'), firstShown: 2 },
  { key: 'bearing', label: 'Bearing forces', unit: 'N', match: (n) => n.startsWith('bearing_') },
  // the angles about their mean rotation (the server's derived channels vibration:phi_*,
  // model::analysis::about_mean_rotation), in mrad; the rising angles themselves after them
  { key: 'vibration', label: 'Wheel angles about the mean rotation', unit: 'mrad', match: (n) => n.startsWith('vibration:phi_'), scale: 1e3 },
  { key: 'angle', label: 'Wheel angles (total rotation)', unit: 'rad', match: (n) => n.startsWith('phi_') },
  // the model records the input speed in rad/s; engineers read shaft speeds in rpm
  { key: 'speed', label: 'Input-shaft speed', unit: 'rpm', match: (n) => n === 'speed_in', scale: 60 / (2 * Math.PI) },
];

/** Kinds of the summary's channel index drawn as time histories. */
const HISTORY_KINDS = new Set(['time_history', 'derived_time_history']);

const ORDER = ['x1', 'y1', 'x2', 'y2'];
function channelOrder(a, b) {
  const ia = ORDER.indexOf(a), ib = ORDER.indexOf(b);
  if (ia >= 0 || ib >= 0) return (ia < 0 ? 99 : ia) - (ib < 0 ? 99 : ib);
  const key = (n) => n.replace(/1st|2nd|3rd|4th|5th|6th|rev(erse)?/, (g) => String(GEARS.findIndex((x) => x.startsWith(g.slice(0, 3))) + 1));
  return key(a).localeCompare(key(b), 'en', { numeric: true });
}

const notAvailable = (what) => h('p', { class: 'not-available' }, `${what}: not available in this result.`);

/** The natural frequencies of a modal result (elastic modes only). */
function naturalFrequencies(modal) {
  const modes = modal?.modes;
  if (!Array.isArray(modes)) return [];
  return modes.filter((m) => !m.rigid_body && Number.isFinite(m.frequency_hz) && m.frequency_hz > 0);
}

/** Mesh frequency per pair: the modal section's, else the geometry's. */
function meshFrequencies(result) {
  const out = {};
  const modal = result?.modal?.mesh_frequencies_hz;
  for (const g of GEARS) {
    const v = modal?.[g] ?? result?.geometry?.[g]?.mesh_frequency_hz;
    if (Number.isFinite(v)) out[g] = v;
  }
  return out;
}

export class ResultView {
  constructor(root) {
    this.root = root;
    this.result = null;
    this.compared = [];
    this.spectrumCache = new WeakMap();
  }

  /** Shows a result (`meta`: {id, name}). */
  show(result, meta) {
    this.fineMaps = new Map();
    this.tfSeen = false;
    this.result = result;
    this.meta = meta;
    this.compared = [];
    this.render();
  }

  /** The compared runs, the open one first: [{id, name, result}] with their labels. */
  compareRuns() {
    const runs = [{ id: this.meta?.id, name: this.meta?.name || this.meta?.config?.name || '', result: this.result }, ...this.compared];
    const labels = runLabels(runs);
    return runs.map((r, i) => ({ ...r, label: labels[i].label, dash: RUN_DASH[i], colour: RUN_COLOURS[i] }));
  }

  /** Sets the runs compared with the open one ([{id, name, result}], at most three). */
  setCompared(list) {
    this.compared = list;
    this.renderCompare();
    this.renderSpectra();
    this.renderHistories();
    this.nvh?.setCompared(this.compared.length ? this.compareRuns() : []);
  }

  /** The series labels of a channel: its name, or one per compared run (`x1 · name`). */
  seriesLabels(channel) {
    return this.compared.length ? this.compareRuns().map((r) => `${channel} · ${r.label}`) : [channel];
  }

  renderCompare() {
    const on = this.compared.length > 0;
    this.compareSection.hidden = !on;
    this.compareBox.replaceChildren(on ? compareCard(this.compareRuns()) : '');
  }

  render() {
    const r = this.result;
    this.spectraBox = h('div', { class: 'card-body' });
    this.historyBox = h('div', { class: 'card-body' });
    this.tfBox = h('div', { class: 'card-body' });
    this.compareBox = h('div', { class: 'card-body' });
    this.compareSection = h('section', { class: 'card', id: 'compare-card', 'aria-labelledby': 'h-compare', hidden: true },
      h('h3', { id: 'h-compare' }, 'Comparison'), this.compareBox);
    this.modesBox = h('div', { class: 'card-body' });
    this.root.replaceChildren(
      h('section', { class: 'card', 'aria-labelledby': 'h-metrics' },
        h('h3', { id: 'h-metrics' }, 'Rattle metrics per gear'),
        this.metricsSection(r)),
      this.compareSection,
      h('div', { class: 'plots' },
        h('section', { class: 'card', 'aria-labelledby': 'h-spectra' },
          h('h3', { id: 'h-spectra' }, 'Spectra'),
          this.spectraBox),
        h('section', { class: 'card', 'aria-labelledby': 'h-history' },
          h('h3', { id: 'h-history' }, 'Time histories'),
          this.historyBox)),
      h('div', { class: 'two-col' },
        h('section', { class: 'card', 'aria-labelledby': 'h-tf' },
          h('h3', { id: 'h-tf' }, 'Time-frequency map'),
          this.tfBox),
        h('section', { class: 'card', 'aria-labelledby': 'h-modes' },
          h('h3', { id: 'h-modes' }, 'Linearised modes'),
          this.modesBox)),
      (this.nvhBox = h('div', { class: 'nvh', id: 'nvh-views' })),
    );
    this.nvh = renderNvh(this.nvhBox, r, this.meta);
    // the time histories first: their channels are fetched while the rest is drawn
    this.renderHistories();
    this.renderModes();
    this.renderSpectra();
    this.renderTimeFrequency();
  }

  /** The linearisation shown: `modal` (the configured reference film) or `modal_run_mean`. */
  modalOf(r) {
    return (this.modalKey && r?.[this.modalKey]) || r?.modal || r?.modal_run_mean || null;
  }

  renderModes() {
    const r = this.result;
    const choices = [
      ['modal', `configured reference film${r?.modal?.reference_film ? ` (${r.modal.reference_film})` : ''}`],
      ['modal_run_mean', "each film's time-mean stiffness over this run"],
    ].filter(([k]) => r?.[k]?.modes);
    if (!choices.some(([k]) => k === this.modalKey)) this.modalKey = choices[0]?.[0];
    const pick = choices.length > 1 ? h('label', {}, 'Linearised about ', h('select', {
      id: 'modal-choice',
      onchange: (e) => { this.modalKey = e.target.value; this.renderModes(); this.renderSpectra(); },
    }, choices.map(([k, t]) => h('option', { value: k, selected: k === this.modalKey }, t)))) : null;
    this.modesBox.replaceChildren(...[pick, modesTable(this.modalOf(r))].filter(Boolean));
  }

  // ---- metrics ------------------------------------------------------------------------

  metricsSection(r) {
    const m = r?.metrics;
    if (!m?.gears) return notAvailable('Metrics');
    const mesh = meshFrequencies(r);
    const um = (v) => (Number.isFinite(v) ? fmt(v * 1e6) : '–');
    // [header, value, definition]: every column is defined under the table (docs/model.md,
    // "Metrics"; model/src/metrics.rs)
    const cols = [
      ['Rattles', (g) => (g.rattles ? 'yes' : 'no'), 'rattles'],
      ['Impacts / cycle, drive', (g) => fmt(g.impacts_per_cycle_drive), 'impacts'],
      ['Impacts / cycle, coast', (g) => fmt(g.impacts_per_cycle_coast), 'impacts'],
      ['Mean impact velocity (m/s)', (g) => fmt(g.mean_impact_velocity_m_s), 'velocity'],
      ['Rattle power (W)', (g) => fmt(g.rattle_power_w), 'power'],
      ['RMS acceleration (rad/s²)', (g) => fmt(g.rms_acceleration_rad_s2), 'acceleration'],
      ['Peak acceleration (rad/s²)', (g) => fmt(g.peak_acceleration_rad_s2), 'acceleration'],
      ['Min film, drive (µm)', (g) => um(g.min_film_drive_m), 'film'],
      ['Min film, coast (µm)', (g) => um(g.min_film_coast_m), 'film'],
      ['Rattle ratio', (g) => fmt(g.rattle_ratio), 'ratio'],
    ];
    const rattling = new Set(m.rattling_gears ?? GEARS.filter((g) => m.gears[g]?.rattles));
    const rows = GEARS.filter((g) => m.gears[g]).map((gear) => {
      const g = m.gears[gear];
      const rattles = rattling.has(gear);
      return h('tr', { class: rattles ? 'rattling' : null, dataset: { gear } },
        h('th', { scope: 'row' }, gear),
        cols.map(([, f], i) => h('td', { class: i === 0 ? 'rattles' : 'num' }, f(g))),
        h('td', { class: 'num' }, mesh[gear] != null ? fmt(mesh[gear], 5) : '–'));
    });
    const summary = [
      `Rattling gears: ${[...rattling].join(', ') || 'none'}.`,
      Number.isFinite(m.total_rattle_power_w) ? ` Total rattle power ${fmt(m.total_rattle_power_w)} W.` : '',
      Number.isFinite(m.engine_cycles) ? ` ${fmt(m.engine_cycles)} engine cycles in ${fmt(m.recorded_s)} s recorded.` : '',
      m.film_floor_steps ? ` ${m.film_floor_steps} steps reached the film floor.` : '',
    ].join('');
    const warnings = Array.isArray(r.warnings) ? r.warnings : [];
    return h('div', {},
      h('p', { id: 'rattling-summary', class: 'summary' }, summary),
      warnings.length ? h('ul', { class: 'warnings', 'aria-label': 'Warnings' }, warnings.map((w) => h('li', {}, unitsText(w)))) : null,
      h('div', { class: 'table-scroll' },
        h('table', { id: 'metrics-table', class: 'data-table' },
          h('caption', { class: 'sr-only' }, 'Rattle metrics per gear; rattling gears are marked'),
          h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Gear'),
            cols.map(([t, , def]) => h('th', { scope: 'col', 'aria-describedby': `def-${def}` }, h('a', { href: `#def-${def}`, class: 'def-link' }, t))),
            h('th', { scope: 'col', 'aria-describedby': 'def-mesh' }, h('a', { href: '#def-mesh', class: 'def-link' }, 'Mesh frequency (Hz)')))),
          h('tbody', {}, rows))),
      metricDefinitions(this.meta?.config));
  }

  // ---- spectra ------------------------------------------------------------------------

  /** The spectra of a result for one group (the summary's, at plot resolution). */
  spectraOf(result, group) {
    let cache = this.spectrumCache.get(result);
    if (!cache) this.spectrumCache.set(result, (cache = {}));
    if (cache[group.key] !== undefined) return cache[group.key];
    let out = null;
    const sp = result?.spectra;
    if (sp?.frequency_hz && sp.channels) {
      const names = Object.keys(sp.channels).filter(group.match).sort(channelOrder);
      if (names.length) out = { frequency_hz: sp.frequency_hz, channels: Object.fromEntries(names.map((n) => [n, sp.channels[n]])), fromResult: true };
    }
    cache[group.key] = out;
    return out;
  }

  /**
   * The level scale of a group's spectra: their common reference (the summary's
   * `levels.references`, ISO 1683; angular quantities as `model::levels` decides) and
   * whether A-weighting applies (accelerations); null when the group has no common one.
   */
  levelScaleOf(result, names) {
    const refs = result?.levels?.references ?? {};
    const db = result?.levels?.spectra_db ?? {};
    const ref = refs[names[0]];
    if (!(ref?.reference > 0) || !names.every((n) => refs[n]?.reference === ref.reference && Array.isArray(db[n]))) return null;
    return { ref, aWeighting: names.every((n) => refs[n]?.a_weighting) && Array.isArray(result.levels.a_weighting_db) };
  }

  /**
   * One spectrum as drawn: linear amplitudes (peak, or RMS = peak / √2), or levels in dB:
   * the summary's peak level of each point (`levels.spectra_db`, computed by model::levels),
   * plus the model's RMS offset and A-weighting at that point when chosen. The page adds
   * the model's numbers; it computes no level of its own.
   */
  spectrumValues(result, name, st) {
    const rms = st.amplitude === 'rms';
    if (st.scale !== 'db') {
      const a = result.spectra.channels[name];
      return rms ? a.map((v) => v / Math.SQRT2) : a;
    }
    const lv = result.levels;
    const offset = rms ? lv.rms_offset_db : 0;
    const aw = st.aWeighting ? lv.a_weighting_db : null;
    return lv.spectra_db[name].map((l, i) => (l == null || (aw && aw[i] == null) ? null : l + offset + (aw ? aw[i] : 0)));
  }

  renderSpectra() {
    const box = this.spectraBox;
    if (!box) return;
    const r = this.result;
    this.spectrumState ??= { group: 'displacement', logX: false, logY: true, scale: 'linear', amplitude: 'peak', aWeighting: false, axis: 'hz', hidden: new Set(), marks: { natural: true, mesh: true, firing: true, peaks: true } };
    const st = this.spectrumState;
    const group = SPECTRUM_GROUPS.find((g) => g.key === st.group);
    const sp = this.spectraOf(r, group);
    const names = sp ? Object.keys(sp.channels) : [];
    const scale = sp ? this.levelScaleOf(r, names) : null;
    if (!scale) st.scale = 'linear';
    const aOn = st.scale === 'db' && st.aWeighting && !!scale?.aWeighting;
    const orders = r?.orders;
    const engineHz = orders?.engine_frequency_hz;
    const byOrder = st.axis === 'order' && engineHz > 0;
    const again = () => this.renderSpectra();
    const select = (id, label, value, options, onchange, disabled = false) => h('label', {}, `${label} `, h('select', {
      id, disabled, onchange: (e) => { onchange(e.target.value); again(); },
    }, options.map(([v, t]) => h('option', { value: v, selected: v === value }, t))));
    const check = (id, label, checked, onchange, disabled = false) => h('label', { class: 'check' }, h('input', {
      type: 'checkbox', id, checked, disabled, onchange: (e) => onchange(e.target.checked),
    }), label);
    const refText = scale ? fmtRef(scale.ref) : '';
    const controls = h('div', { class: 'controls' },
      select('spectrum-group', 'Channels', st.group, SPECTRUM_GROUPS.map((g) => [g.key, g.label]), (v) => { st.group = v; }),
      select('spectrum-scale', 'Scale', st.scale, [['linear', 'linear amplitude'], ['db', `level in dB${scale ? ` re ${refText}` : ''}`]], (v) => { st.scale = v; }, !scale),
      select('spectrum-amplitude', 'Amplitude', st.amplitude, [['peak', 'peak'], ['rms', 'RMS (peak / √2)']], (v) => { st.amplitude = v; }),
      check('spectrum-aweighting', 'A-weighting (IEC 61672-1)', aOn, (on) => { st.aWeighting = on; again(); }, !(scale?.aWeighting && st.scale === 'db')),
      select('spectrum-axis', 'x axis', byOrder ? 'order' : 'hz', [['hz', 'frequency (Hz)'], ['order', 'engine order']], (v) => { st.axis = v; }, !(engineHz > 0)),
      check('spectrum-logx', byOrder ? 'Log order' : 'Log frequency', st.logX, (on) => { st.logX = on; this.plot?.setOptions({ logX: on }); }),
      st.scale === 'linear' ? check('spectrum-logy', 'Log amplitude', st.logY, (on) => { st.logY = on; this.plot?.setOptions({ logY: on }); }) : null,
      ['natural', 'mesh', 'firing', 'peaks'].map((k) => check(null, { natural: 'Natural frequencies', mesh: 'Mesh orders', firing: 'Firing harmonics', peaks: 'Peaks' }[k], st.marks[k], (on) => { st.marks[k] = on; again(); })),
    );
    if (!sp) {
      box.replaceChildren(controls, notAvailable(`Spectra of ${group.label.toLowerCase()}`));
      this.plot = null;
      this.nvh?.drawBands(null);
      return;
    }
    const colourOf = (n) => PALETTE[names.indexOf(n) % PALETTE.length];
    const toX = (f) => (byOrder ? f / engineHz : f);
    // one table per compared run (each its own frequency grid), the open run first; a
    // compared run without the levels of this scale is left out of a level plot
    const runs = this.compared.length ? this.compareRuns() : [{ result: r }];
    const tables = [];
    runs.forEach((run, i) => {
      const osp = i === 0 ? sp : this.spectraOf(run.result, group);
      if (!osp) return;
      const own = Object.keys(osp.channels).filter((n) => names.includes(n));
      if (st.scale === 'db' && this.levelScaleOf(run.result, own)?.ref.reference !== scale.ref.reference) return;
      tables.push({
        x: byOrder ? osp.frequency_hz.map(toX) : osp.frequency_hz,
        series: own.map((n) => ({ label: this.seriesLabels(n)[i], values: this.spectrumValues(run.result, n, { ...st, aWeighting: aOn }), stroke: run.colour ?? colourOf(n), dash: run.dash, width: i ? 1.5 : 1.25, show: !st.hidden.has(n) })),
      });
    });
    // peaks: the result's, drawn on the curve as plotted (the nearest plotted point)
    const peaks = [];
    for (const n of names) {
      const list = Array.isArray(r.peaks?.[n]) ? r.peaks[n] : [];
      for (const p of list.slice(0, 5)) peaks.push({ channel: n, ...p });
    }
    const markers = [];
    const natural = naturalFrequencies(this.modalOf(r));
    if (st.marks.natural) natural.forEach((m, i) => markers.push({ x: toX(m.frequency_hz), label: `f${i + 1}`, color: '#555', dash: [2, 3], row: 0 }));
    const mesh = meshFrequencies(r);
    // mesh marks: the model's deduplicated mesh orders (one mark per frequency, pairs that
    // share one named together), else one per pair
    const meshMarks = Array.isArray(orders?.mesh) ? orders.mesh.map((m) => ({ f: m.frequency_hz, label: `mesh ${m.label}` }))
      : Object.entries(mesh).map(([g, f]) => ({ f, label: g === 'reverse' ? 'rev' : g }));
    if (st.marks.mesh) meshMarks.forEach((m) => markers.push({ x: toX(m.f), label: m.label, color: '#8a4f00', dash: [8, 3], row: 1 }));
    if (st.marks.firing) (orders?.firing_harmonics ?? []).forEach((m) => markers.push({ x: toX(m.frequency_hz), label: m.label, color: '#0b5d1e', dash: [2, 3], row: 2 }));
    const first = tables[0];
    const nearest = (f) => {
      const x = sp.frequency_hz;
      let lo = 0, hi = x.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (x[m] < f) lo = m; else hi = m; }
      return Math.abs(x[lo] - f) <= Math.abs(x[hi] - f) ? lo : hi;
    };
    const points = st.marks.peaks && first ? peaks.map((p) => {
      const s = first.series.find((x) => x.label === this.seriesLabels(p.channel)[0]);
      return { x: toX(p.frequency_hz), y: s ? s.values[nearest(p.frequency_hz)] : null, series: this.seriesLabels(p.channel)[0] };
    }).filter((p) => p.y != null) : [];

    const toggles = h('fieldset', { class: 'toggles' }, h('legend', {}, 'Show channels'),
      names.map((n) => h('label', { class: 'check' },
        h('input', {
          type: 'checkbox', checked: !st.hidden.has(n), dataset: { channel: n },
          onchange: (e) => {
            if (e.target.checked) st.hidden.delete(n); else st.hidden.add(n);
            for (const l of this.seriesLabels(n)) this.plot.setShow(l, e.target.checked);
          },
        }),
        h('span', { class: 'swatch', style: { background: colourOf(n) } }), n)));
    const kind = st.amplitude === 'rms' ? 'RMS' : 'peak';
    const yLabel = st.scale === 'db'
      ? `level, ${kind}, ${aOn ? 'A-weighted, dB(A)' : 'dB'} re ${refText}`
      : `amplitude, ${kind} (${group.unit})`;
    const xLabel = byOrder ? `engine order (1 = ${fmt(orders.engine_speed_rpm, 4)} rpm = ${fmt(engineHz, 4)} Hz)` : 'frequency (Hz)';
    const plotBox = h('div', { id: 'spectrum-plot', 'aria-label': `Spectra of ${group.label} as ${st.scale === 'db' ? 'levels in dB' : 'amplitudes'}; keys: + and − zoom, arrows pan, 0 resets` });
    plotBox.dataset.scale = st.scale;
    plotBox.dataset.axis = byOrder ? 'order' : 'hz';
    plotBox.__markers = markers; // read by the browser test
    const bins = r.spectra?.bins;
    const source = bins > sp.frequency_hz.length ? ` Drawn at plot resolution: ${sp.frequency_hz.length.toLocaleString('en')} points, each the largest of its ${Math.ceil(bins / sp.frequency_hz.length)} bins; the full spectra are in the downloads.` : '';
    const lv = r.levels;
    const levelsNote = st.scale === 'db'
      ? ` Levels: 20 log10(A / ref) of each point by the model (dB re ${refText}, ${scale.ref.source ?? 'ISO 1683'})${st.amplitude === 'rms' ? `, RMS ${fmt(Math.abs(lv.rms_offset_db), 4)} dB below peak` : ''}${aOn ? ', plus the IEC 61672-1 A-weighting at the point\'s frequency' : ''}.`
      : '';
    const firing = orders?.firing_order != null ? ` Firing order ${fmt(orders.firing_order)} (${fmt(orders.firing_frequency_hz, 4)} Hz at ${fmt(orders.engine_speed_rpm, 4)} rpm; ${orders.firing_order_source}): its harmonics are marked EOk; mesh orders one mark per mesh frequency.` : '';
    box.replaceChildren(controls, toggles,
      h('p', { class: 'hint', id: 'spectrum-hint' }, `The spectra are ${lv?.amplitude ?? 'peak'} amplitudes of one Hann-windowed segment (a sine of amplitude A reads A; equivalent noise bandwidth ${fmt(lv?.enbw_bins ?? 1.5)} bins); RMS is peak / √2 (for the lines of a sine).${levelsNote}${firing} Drag to zoom, double-click or 0 to reset; with the plot focused + / − zoom and arrows pan.${source}`),
      plotBox,
      zoomButtons(() => this.plot, () => `spectra ${group.label}`),
      this.peaksTable(peaks, group.unit, natural, mesh));
    this.plot?.destroy();
    this.plot = new LinePlot(plotBox, {
      xLabel, yLabel, logX: st.logX, logY: st.scale === 'linear' && st.logY, markers, points,
    });
    this.plot.setTables(tables);
    this.nvh?.drawBands({ names, ref: scale?.ref ?? null, aWeighting: aOn, group: group.label });
  }

  peaksTable(peaks, unit, natural, mesh) {
    const peakRows = peaks.map((p) => h('tr', {}, h('td', {}, p.channel), h('td', { class: 'num' }, fmt(p.frequency_hz, 5)), h('td', { class: 'num' }, fmt(p.amplitude))));
    return h('div', { class: 'side-tables', id: 'spectra-side' },
      h('details', {}, h('summary', {}, `Main peaks (${peaks.length})`),
        h('table', { class: 'data-table compact', id: 'peaks-table' },
          h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Channel'), h('th', { scope: 'col' }, 'Frequency (Hz)'), h('th', { scope: 'col' }, `Amplitude (${unit})`))),
          h('tbody', {}, peakRows))),
      h('details', {}, h('summary', {}, `Natural frequencies (${natural.length})`),
        natural.length
          ? h('ol', { class: 'freq-list' }, natural.map((m) => h('li', {}, `${fmt(m.frequency_hz, 5)} Hz${m.dominant_dof ? ` (${m.dominant_dof})` : ''}`)))
          : notAvailable('Natural frequencies')),
      h('details', {}, h('summary', {}, 'Mesh frequencies'),
        h('ul', { class: 'freq-list', id: 'mesh-frequencies' }, Object.entries(mesh).map(([g, f]) => h('li', {}, `${g}: ${fmt(f, 5)} Hz`)))));
  }

  // ---- time histories -----------------------------------------------------------------

  renderHistories() {
    const box = this.historyBox;
    const th = this.result?.time_histories;
    // the stored time histories and the server's derived ones (the angles about the mean rotation)
    const index = (Array.isArray(this.result?.channels) ? this.result.channels : []).filter((c) => HISTORY_KINDS.has(c.kind));
    if (!index.length || !(th?.end_s > th?.start_s) || !this.meta?.id) {
      box.replaceChildren(notAvailable('Time histories'));
      return;
    }
    this.historyState ??= { group: 'displacement', hidden: {} };
    const st = this.historyState;
    const all = index.map((c) => c.name);
    const groups = HISTORY_GROUPS.filter((g) => all.some(g.match));
    if (!groups.some((g) => g.key === st.group)) st.group = groups[0]?.key;
    const group = groups.find((g) => g.key === st.group);
    const names = all.filter(group.match).sort(channelOrder);
    if (!st.hidden[group.key]) {
      st.hidden[group.key] = new Set(group.firstShown ? names.slice(group.firstShown) : []);
    }
    const hidden = st.hidden[group.key];
    const unitOf = (n) => unitsText(index.find((c) => c.name === n)?.unit || group.unit);
    const unit = group.unit || [...new Set(names.map(unitOf))].join(', ');
    const colourOf = (n) => PALETTE[names.indexOf(n) % PALETTE.length];
    let logY = !!group.logY;
    const controls = h('div', { class: 'controls' },
      h('label', {}, 'Channels ', h('select', {
        id: 'history-group',
        onchange: (e) => { st.group = e.target.value; this.renderHistories(); },
      }, groups.map((g) => h('option', { value: g.key, selected: g.key === st.group }, g.label)))),
      group.logY ? h('label', { class: 'check' }, h('input', {
        type: 'checkbox', checked: logY,
        onchange: (e) => { logY = e.target.checked; this.historyPlot.setOptions({ logY }); },
      }), 'Log scale') : null);
    const toggles = h('fieldset', { class: 'toggles' }, h('legend', {}, 'Show channels'),
      names.map((n) => h('label', { class: 'check' },
        h('input', {
          type: 'checkbox', checked: !hidden.has(n),
          onchange: (e) => {
            if (e.target.checked) hidden.delete(n); else hidden.add(n);
            for (const l of this.seriesLabels(n)) this.historyPlot.setShow(l, e.target.checked);
            if (e.target.checked) this.fetchHistories(this.historyPlot.view);
          },
        }),
        h('span', { class: 'swatch', style: { background: colourOf(n) } }), n)));
    const plotBox = h('div', { id: 'history-plot', 'aria-label': `Time histories of ${group.label}; keys: + and − zoom, arrows pan, 0 resets` });
    this.historyLoading = h('p', { class: 'loading', id: 'history-loading', 'aria-live': 'polite' });
    box.replaceChildren(controls, toggles,
      h('p', { class: 'hint' }, `${Number(th.sample_count).toLocaleString('en')} samples per channel at ${fmt(th.sample_rate_hz)} Hz, after the discarded start-up; fetched for the visible window at the plot's width (each pixel column's minimum and maximum, so no spike is lost).`),
      this.historyLoading, plotBox, zoomButtons(() => this.historyPlot, () => `time histories ${group.label}`));
    this.historyPlot?.destroy();
    this.history = { names, hidden, colourOf, group, scale: group.scale ?? 1 };
    // the compared runs' records together (each run's channels cover its own record)
    const spans = this.compareRuns().map((run) => run.result?.time_histories).filter((t) => t?.end_s > t?.start_s);
    const domain = { min: Math.min(...spans.map((t) => t.start_s)), max: Math.max(...spans.map((t) => t.end_s)) };
    this.historyPlot = new LinePlot(plotBox, {
      xLabel: 'time (s)', yLabel: unit ? `${group.label.toLowerCase()} (${unit})` : group.label, logY,
      domain, emptyText: 'Loading…', onViewChange: (view) => this.fetchHistories(view),
    });
    this.fetchHistories(domain);
  }

  /**
   * Fetches the shown channels of the time-history group for `view` at the plot's width and
   * draws them; a newer request (zoom, pan, toggle) supersedes an older one.
   */
  fetchHistories(view) {
    // the same window of the same plot while it is being fetched (a new width: the page
    // settling, or a resize): the request in flight finishes and the window is asked again
    // at the new width after it; any other window aborts it
    const pending = this.historyPending;
    if (pending && pending.plot === this.historyPlot && !pending.abort.signal.aborted && pending.min === view.min && pending.max === view.max) {
      pending.again = true;
      return;
    }
    clearTimeout(this.historyTimer);
    this.historyAbort?.abort();
    const abort = new AbortController();
    this.historyAbort = abort;
    // the first view asks at once; a burst of zoom steps asks once, for the last view
    if (!this.historyPlot?.plot) this.loadHistories(view, abort);
    else this.historyTimer = setTimeout(() => this.loadHistories(view, abort), 60);
  }

  async loadHistories(view, abort) {
    const plot = this.historyPlot;
    const pending = { plot, abort, min: view.min, max: view.max, again: false };
    this.historyPending = pending;
    try {
      await this.loadHistoryWindow(view, abort, plot);
    } finally {
      if (this.historyPending === pending) {
        this.historyPending = null;
        if (pending.again && plot === this.historyPlot && !abort.signal.aborted) this.fetchHistories(plot.view);
      }
    }
  }

  async loadHistoryWindow(view, abort, plot) {
    const { names, hidden, colourOf, scale } = this.history;
    const shown = names.filter((n) => !hidden.has(n));
    const points = Math.max(100, Math.round(plot.width()));
    const status = this.historyLoading;
    // each compared run's envelopes of the same window (the open run only, when none)
    const runs = this.compared.length ? this.compareRuns() : [{ id: this.meta.id, result: this.result }];
    const asks = [];
    runs.forEach((run, i) => {
      const th = run.result?.time_histories;
      const from = Math.max(th?.start_s, view.min), to = Math.min(th?.end_s, view.max);
      if (!(to > from)) return;
      const has = new Set((run.result.channels ?? []).filter((c) => HISTORY_KINDS.has(c.kind)).map((c) => c.name));
      for (const n of shown) if (has.has(n)) asks.push({ run: i, id: run.id, n, from, to });
    });
    let done = 0;
    status.textContent = `Loading ${asks.length} channel${asks.length === 1 ? '' : 's'}…`;
    const started = performance.now();
    let answers;
    try {
      answers = await Promise.all(asks.map((a) => api.channel(a.id, a.n, { from: a.from, to: a.to, points, signal: abort.signal }).then((ans) => {
        done++;
        status.textContent = `Loading channels: ${done} of ${asks.length}…`;
        return ans;
      })));
    } catch (err) {
      if (err.name !== 'AbortError') status.textContent = `Cannot load the time histories: ${err.message}`;
      return;
    }
    if (abort.signal.aborted || plot !== this.historyPlot) return;
    status.textContent = '';
    const tables = runs.map((run, i) => {
      const byName = new Map(asks.map((a, k) => [a, answers[k]]).filter(([a]) => a.run === i).map(([a, ans]) => [a.n, ans]));
      if (!byName.size) return null;
      const t = historyTable(names, byName, colourOf, hidden, scale);
      t.series.forEach((s) => { s.label = this.seriesLabels(s.label)[i]; s.dash = run.dash; s.stroke = run.colour ?? s.stroke; });
      return t;
    }).filter(Boolean);
    plot.setTables(tables, { keepView: true });
    plot.container.dataset.loaded = String(Number(plot.container.dataset.loaded ?? 0) + 1);
    plot.container.dataset.envelope = String(answers.some((a) => a.envelope));
    plot.container.dataset.runs = String(tables.length);
    plot.container.dataset.fetchMs = String(Math.round(performance.now() - started));
    this.onHistoriesDrawn?.();
  }

  // ---- time-frequency map ---------------------------------------------------------------

  renderTimeFrequency() {
    const box = this.tfBox;
    const maps = this.result?.time_frequency && typeof this.result.time_frequency === 'object' ? this.result.time_frequency : {};
    const channels = Object.keys(maps).sort(channelOrder);
    if (!channels.length) {
      box.replaceChildren(notAvailable('Time-frequency map'));
      return;
    }
    this.tfChannel = channels.includes(this.tfChannel) ? this.tfChannel : channels.find((c) => c.startsWith('accel_')) ?? channels[0];
    const readout = h('p', { class: 'readout', 'aria-live': 'polite' }, 'Point at the map, or focus it and use the arrow keys, to read a value.');
    const canvas = h('canvas', { id: 'tf-canvas', class: 'heatmap', 'aria-label': 'Time-frequency map; arrow keys move the readout cursor' });
    const method = h('p', { class: 'hint', id: 'tf-method' });
    // the summary's coarse map at once, then the fine map of GET .../time-frequency/{name}
    // (levels in dB re the channel's reference, computed by the model on demand): the
    // short-time FFT's, or the Morlet wavelet map on its logarithmic frequency grid
    this.fineMaps ??= new Map();
    this.tfTransform ??= 'stft';
    const settings = (map) => map.method === 'morlet'
      ? `Morlet wavelet, ω0 = ${fmt(map.omega0, 3)}, ${map.frequency_hz.length} frequencies with equal ratios (logarithmic axis)`
      : `Hann frames of ${map.window_len} samples, ${fmt(map.resolution_hz, 4)} Hz apart, every ${map.hop} samples`;
    const describe = (map, fine) => {
      const grid = `${map.time_s.length} × ${map.frequency_hz.length} cells, ${fmt(map.frequency_hz[0], 4)} – ${fmt(map.frequency_hz.at(-1), 5)} Hz`;
      method.textContent = fine
        ? `Method: ${map.method} (${settings(map)}), ${grid}; levels of the peak amplitude in ${refText(map)} (${map.reference_source ?? 'ISO 1683'}), coloured from the map's largest level down.`
        : `${map.method ? `Method: ${map.method}, ` : ''}coarse overview (${grid}, relative to its largest value)${this.meta?.id ? '; loading the fine map…' : '.'}`;
      canvas.dataset.fine = String(fine);
      canvas.dataset.method = map.method ?? '';
    };
    const load = async () => {
      const channel = this.tfChannel;
      const transform = this.tfTransform;
      const key = `${transform}:${channel}`;
      const current = () => this.tfChannel === channel && this.tfTransform === transform && this.heat.canvas === canvas;
      const coarse = maps[channel];
      const cached = this.fineMaps.get(key);
      if (cached) {
        describe(cached, true);
        this.heat.setMap(cached, channel);
        return;
      }
      describe(coarse, false);
      this.heat.setMap(coarse, channel);
      if (!this.meta?.id) return;
      // the fine map once the card is in view (it is below the first screen)
      if (!this.tfSeen) {
        await new Promise((resolve) => whenVisible(canvas, resolve));
        this.tfSeen = true;
        if (!current()) return;
      }
      let fine;
      try {
        fine = await api.timeFrequency(this.meta.id, channel, transform);
      } catch (err) {
        if (current()) method.textContent = `${method.textContent.replace(/; loading the fine map…$/, '.')} The fine map cannot be loaded: ${err.message}`;
        return;
      }
      this.fineMaps.set(key, fine);
      if (!current()) return;
      describe(fine, true);
      this.heat.setMap(fine, channel);
    };
    // exports are named after the map drawn (the wavelet's once it is loaded)
    const wavelet = () => canvas.dataset.method === 'morlet';
    const exportName = () => fileName(`rattle-${this.meta?.id ?? ''}-tf-${this.tfChannel}${wavelet() ? '-morlet' : ''}`);
    const exportTitle = () => `Time-frequency map, ${this.tfChannel}${wavelet() ? ' (Morlet wavelet)' : ''}`;
    box.replaceChildren(
      h('div', { class: 'controls' },
        h('label', {}, 'Channel ', h('select', {
          id: 'tf-channel',
          onchange: (e) => { this.tfChannel = e.target.value; load(); },
        }, channels.map((c) => h('option', { value: c, selected: c === this.tfChannel }, c)))),
        h('label', {}, 'Transform ', h('select', {
          id: 'tf-transform',
          title: 'Short-time FFT (equal frequency steps) or Morlet wavelet (equal frequency ratios, as the paper\'s measured maps)',
          onchange: (e) => { this.tfTransform = e.target.value; load(); },
        }, [['stft', 'STFT'], ['morlet', 'Wavelet (Morlet)']].map(([v, text]) => h('option', { value: v, selected: v === this.tfTransform }, text)))),
        h('label', {}, 'Range ', h('select', {
          onchange: (e) => this.heat.setRange(Number(e.target.value)),
        }, [40, 60, 80, 100].map((d) => h('option', { value: d, selected: d === 60 }, `${d} dB`))))),
      h('div', { class: 'heatmap-box' }, canvas),
      h('div', { class: 'zoom-buttons', role: 'toolbar', 'aria-label': 'Export the time-frequency map' },
        h('button', {
          type: 'button', class: 'small', id: 'tf-png',
          onclick: async () => download(`${exportName()}.png`, await canvasPng(canvas, { title: exportTitle() }), 'image/png'),
        }, 'PNG'),
        h('button', {
          type: 'button', class: 'small', id: 'tf-svg',
          onclick: () => download(`${exportName()}.svg`, heatMapSvg(this.fineMaps.get(`${this.tfTransform}:${this.tfChannel}`) ?? maps[this.tfChannel], { range: this.heat.range, title: exportTitle() }), 'image/svg+xml'),
        }, 'SVG')),
      readout, method);
    this.heat = new HeatMap(canvas, readout);
    load();
  }

}

/**
 * One plot table from channel answers of the same window (the server splits a window the
 * same way for every channel of a run): an envelope is drawn through each bucket's minimum
 * at its start and its maximum half-way, samples as they are; channels not fetched (hidden)
 * have no values.
 */
function historyTable(names, byName, colourOf, hidden, scale = 1) {
  const first = byName.values().next().value;
  let x = [];
  if (first?.envelope) {
    const t = first.time_s;
    const last = t.length - 1;
    for (let b = 0; b <= last; b++) {
      const next = b < last ? t[b + 1] : t[b] + (last > 0 ? t[b] - t[b - 1] : 0);
      x.push(t[b], (t[b] + next) / 2);
    }
  } else if (first) {
    x = first.time_s;
  }
  // (scale > 0: a unit conversion keeps each bucket's minimum below its maximum)
  const valuesOf = (a) => {
    if (!a) return new Array(x.length).fill(null);
    if (!a.envelope) return scale === 1 ? a.values : a.values.map((v) => v * scale);
    const out = new Array(2 * a.min.length);
    for (let b = 0; b < a.min.length; b++) { out[2 * b] = a.min[b] * scale; out[2 * b + 1] = a.max[b] * scale; }
    return out;
  };
  return {
    x,
    series: names.map((n) => ({ label: n, values: valuesOf(byName.get(n)), stroke: colourOf(n), show: !hidden.has(n) })),
  };
}

/**
 * What each metric is, as the model computes it (docs/model.md "Metrics", model/src/metrics.rs),
 * with the impact and re-arm levels of the run's configuration (the model's defaults, 5 and
 * 10 µm, when the job does not say).
 */
function metricDefinitions(config) {
  const physics = config?.physics ?? {};
  const impact = Number.isFinite(physics.impact_level_um) ? physics.impact_level_um : 5;
  const rearm = Number.isFinite(physics.rearm_level_um) ? physics.rearm_level_um : 10;
  const def = (id, term, ...text) => [h('dt', { id: `def-${id}` }, term), h('dd', {}, ...text)];
  return h('details', { class: 'definitions', open: true },
    h('summary', {}, 'What the metrics are'),
    h('dl', { id: 'metric-definitions' },
      def('rattles', 'Rattles', `“yes” when the gear has at least one impact per engine cycle, drive and coast flanks together (impacts / cycle, drive + coast ≥ 1). An engine cycle is two crankshaft revolutions at the mean input speed (four-stroke). This is what the simulation counted; the rattle ratio below is the prediction from the input.`),
      def('impacts', 'Impacts / cycle', `An impact is counted when a flank's oil film falls below ${fmt(impact)} µm after having risen above ${fmt(rearm)} µm since the last impact on that flank (so the mesh ripple of sustained contact is not counted); divided by the engine cycles recorded. Drive: the flank that carries the driving load; coast: the other one.`),
      def('velocity', 'Mean impact velocity', 'Per impact, the largest closing speed of the film along the transverse line of action, |dh/dt| / cos βb, from the moment it crosses the impact level until it stops closing; the mean over the impacts of both flanks.'),
      def('power', 'Rattle power', 'The impact energies ½ (I_w / r_bw²) v² of all the gear\'s impacts (I_w the wheel\'s inertia, r_bw its base radius, v the impact velocity), summed and divided by the recorded time. The total rattle power is the sum over the gears.'),
      def('acceleration', 'RMS and peak acceleration', 'Of the idle wheel\'s angular acceleration over the recorded time (after the discarded start-up), computed at every solver step.'),
      def('film', 'Min film', 'The smallest oil-film thickness reached on each flank (the model never goes below its film floor).'),
      def('ratio', 'Rattle ratio', 'R = I_w (r_bp / r_bw) max|pinion acceleration| / T_drag: the torque the idle wheel would need to follow the largest acceleration of its pinion, compared with the needle-bearing drag torque T_drag it carries at its nominal speed (its own; for the 1st wheel also the reverse wheel\'s, reflected through the reverse mesh). R > 1: the drag cannot hold the wheel on its flank, so it is expected to rattle. Absent without drag.'),
      def('mesh', 'Mesh frequency', 'Tooth-meshing frequency of the pair at the mean input speed: the pinion\'s tooth count times its rotation frequency (the reverse pinion turns with the 1st wheel).')));
}

/** The modes of a modal result (`{modes: [...]}`) as a table with each shape drawn. */
export function modesTable(modal, id = 'modes-table') {
  const modes = modal?.modes;
  if (!Array.isArray(modes) || !modes.length) return notAvailable('Modes');
  const rows = modes.map((m, i) => h('tr', { class: m.rigid_body ? 'rigid' : null },
    h('th', { scope: 'row' }, String(i + 1)),
    h('td', { class: 'num' }, fmt(m.frequency_hz, 5)),
    h('td', {}, m.dominant_dof ?? '–', m.rigid_body ? h('span', { class: 'hint' }, ' rigid body') : ''),
    h('td', { class: 'num' }, Number.isFinite(m.dominant_energy_fraction) ? `${Math.round(m.dominant_energy_fraction * 100)} %` : '–'),
    h('td', {}, m.shape && typeof m.shape === 'object' ? shapeDrawing(m.shape, i + 1) : '–')));
  return h('div', { class: 'table-scroll' },
    h('p', { class: 'hint' }, 'Shapes: the angles of the input shaft and the wheels (rad) and the displacements of the output shafts (m) are each drawn relative to their own largest component, since one scale cannot compare radians with metres; the largest values are in each bar\'s tooltip and the shape\'s description.'),
    h('table', { class: 'data-table', id },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Mode'), h('th', { scope: 'col' }, 'Frequency (Hz)'),
        h('th', { scope: 'col' }, 'Dominant coordinate'), h('th', { scope: 'col' }, 'Its energy share'),
        h('th', { scope: 'col' }, 'Shape (angles and displacements each relative to their largest component)'))),
      h('tbody', {}, rows)));
}

/**
 * A mode shape as a bar per coordinate. The coordinates have two units, the angles of the
 * shafts and wheels (rad) and the displacements of the output shafts (m), which one scale
 * cannot compare, so each group is drawn relative to its own largest component and labelled
 * with its unit and that largest value.
 */
const SHAPE_ORDER = ['phi_in', 'phi_1', 'phi_2', 'phi_3', 'phi_4', 'phi_5', 'phi_6', 'phi_rev', 'x1', 'y1', 'x2', 'y2'];
const SHAPE_GROUPS = [
  { key: 'angle', label: 'angles', unit: 'rad', match: (k) => k.startsWith('phi') },
  { key: 'displacement', label: 'displacements', unit: 'm', match: (k) => !k.startsWith('phi') },
];

function shapeDrawing(shape, index) {
  const rank = (k) => (SHAPE_ORDER.includes(k) ? SHAPE_ORDER.indexOf(k) : 99);
  const entries = Object.entries(shape).filter(([, v]) => Number.isFinite(v)).sort(([a], [b]) => rank(a) - rank(b) || a.localeCompare(b));
  const groups = SHAPE_GROUPS.map((g) => {
    const list = entries.filter(([k]) => g.match(k));
    return { ...g, list, max: Math.max(...list.map(([, v]) => Math.abs(v)), 0) };
  }).filter((g) => g.list.length);
  const bw = 22, top = 14, H = 70, mid = top + 34, gap = 14;
  let x = 2;
  const parts = [];
  for (const g of groups) {
    parts.push({ g, x0: x });
    x += g.list.length * bw + gap;
  }
  const width = x - gap + 2;
  const described = groups.map((g) => `${g.label} (${g.unit}, relative to the largest, ${fmt(g.max)} ${g.unit}): `
    + g.list.map(([k, v]) => `${k} ${(g.max > 0 ? v / g.max : 0).toFixed(2)}`).join(', ')).join('; ');
  // drawn at its own size and shrunk, never cut, when the cell is narrower
  // (CSSOM, not a style attribute: a strict Content-Security-Policy allows only the former)
  const el = svg('svg', { viewBox: `0 0 ${width} ${top + H + 14}`, width, height: top + H + 14, role: 'img', class: 'shape',
    'aria-label': `Mode ${index} shape: ${described}` });
  el.style.minWidth = `${Math.round(width * 0.6)}px`;
  for (const { g, x0 } of parts) {
    const w = g.list.length * bw;
    el.append(svg('text', { x: x0 + w / 2, y: 10, 'text-anchor': 'middle', 'font-size': 9, fill: 'currentColor' }, `${g.label} (${g.unit})`,
      svg('title', {}, `${g.label}, each relative to the largest, ${fmt(g.max, 3)} ${g.unit}`)));
    el.append(svg('line', { x1: x0, x2: x0 + w, y1: mid, y2: mid, stroke: 'currentColor', 'stroke-width': 0.5 }));
    g.list.forEach(([k, v], i) => {
      const a = g.max > 0 ? v / g.max : 0;
      const hgt = Math.abs(a) * (mid - top - 4);
      el.append(svg('rect', {
        x: x0 + i * bw + 3, width: bw - 6, y: a >= 0 ? mid - hgt : mid, height: Math.max(0.5, hgt),
        fill: a >= 0 ? '#0072B2' : '#D55E00',
      }, svg('title', {}, `${k}: ${fmt(v, 3)} ${g.unit} (${a.toFixed(3)} of the largest ${g.label})`)));
      el.append(svg('text', { x: x0 + i * bw + bw / 2, y: top + H + 10, 'text-anchor': 'middle', 'font-size': 8, fill: 'currentColor' }, k.replace('phi_', 'φ')));
    });
  }
  return el;
}

function zoomButtons(getPlot, titleOf) {
  const b = (text, label, f) => h('button', { type: 'button', class: 'small', 'aria-label': label, onclick: () => { const p = getPlot(); if (p?.plot) f(p); } }, text);
  // export: the plot as drawn (PNG from the canvas; SVG rebuilt from the plotted series)
  const name = () => fileName(`rattle-${titleOf()}`);
  const exports = titleOf ? [
    h('button', { type: 'button', class: 'small export-png', 'aria-label': 'Download this plot as PNG', onclick: async () => { const p = getPlot(); if (p?.plot) download(`${name()}.png`, await p.toPng(titleOf()), 'image/png'); } }, 'PNG'),
    h('button', { type: 'button', class: 'small export-svg', 'aria-label': 'Download this plot as SVG', onclick: () => { const p = getPlot(); if (p?.plot) download(`${name()}.svg`, p.toSvg(titleOf()), 'image/svg+xml'); } }, 'SVG'),
  ] : [];
  return h('div', { class: 'zoom-buttons', role: 'toolbar', 'aria-label': 'Zoom and export' },
    ...exports,
    b('Zoom in', 'Zoom in', (p) => p.zoomBy(0.5)),
    b('Zoom out', 'Zoom out', (p) => p.zoomBy(2)),
    b('◀', 'Pan left', (p) => p.panBy(-0.25)),
    b('▶', 'Pan right', (p) => p.panBy(0.25)),
    b('Reset zoom', 'Reset zoom', (p) => p.reset()));
}
