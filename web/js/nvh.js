// The NVH views of a result (issue 13): the 1/3-octave band levels as a bar chart and the
// resonances of the firing comb (of the channels the Spectra card shows: the spectra
// themselves, as levels or amplitudes on a frequency or engine-order axis, are drawn there,
// results.js), the impact log as a sortable table linked to the rattle view (a gear inside
// its backlash, the compared runs overlaid), and the run to listen to.
//
// The page computes nothing of its own here: the band levels and the resonances come from
// the summary (the model's `levels.rs` and `orders.rs`), the impacts from GET .../impacts
// and the sound from GET .../audio.wav.

import { h, svg, fmt, whenVisible } from './dom.js';
import { LinePlot, PALETTE } from './plots.js';
import * as api from './api.js';

/** Renders the NVH cards of `result` (job `meta.id`) into `root`. */
export function renderNvh(root, result, meta) {
  const bands = h('div', { class: 'card-body' });
  const impacts = h('div', { class: 'card-body' });
  const listen = h('div', { class: 'card-body' });
  root.replaceChildren(
    h('section', { class: 'card', 'aria-labelledby': 'h-bands' }, h('h3', { id: 'h-bands' }, '1/3-octave band levels and resonances'), bands),
    h('section', { class: 'card', 'aria-labelledby': 'h-impacts' }, h('h3', { id: 'h-impacts' }, 'Impact log and rattle view'), impacts),
    h('section', { class: 'card', 'aria-labelledby': 'h-listen' }, h('h3', { id: 'h-listen' }, 'Listen'), listen));
  const view = { result, meta, compared: [] };
  view.drawBands = (opts) => drawBands(bands, view, opts);
  /** Overlays the compared runs ([{id, label, colour, dash, result}], the open one first) on the rattle view. */
  view.setCompared = (runs) => { view.compared = runs; view.redrawRattle?.(); };
  renderImpacts(impacts, view);
  renderListen(listen, view);
  return view;
}

// ---- 1/3-octave bands and resonances -----------------------------------------------------

/**
 * Draws the 1/3-octave band levels and the resonances of the channels shown in the Spectra
 * card (`opts`: {names, ref, aWeighting, group}; null: nothing to show), which owns the
 * choice of channels and of A-weighting: one set of controls for both.
 */
function drawBands(box, view, opts) {
  const r = view.result;
  if (!opts?.names?.length) {
    box.replaceChildren(h('p', { class: 'not-available' }, '1/3-octave band levels: not available for these spectra.'));
    return;
  }
  const { names, ref, aWeighting } = opts;
  box.replaceChildren(
    h('p', { class: 'hint' }, `The channels and the A-weighting chosen in the Spectra card (${opts.group}).`),
    bandChart(r, names, ref, aWeighting) ?? h('p', { class: 'not-available' }, '1/3-octave band levels: no common level reference for these channels.'),
    bandTable(r, names, ref, aWeighting),
    resonanceTable(r, names));
}

/**
 * The summary's 1/3-octave band levels as a bar chart (an SVG): the bands at their IEC
 * 61260-1 centre frequencies on a logarithmic axis, each band a bar per channel spanning the
 * band's width, from the chart's floor up to the band level. Each bar carries its band,
 * channel and level (`data-*`) and a tooltip.
 */
function bandChart(r, names, ref, aOn) {
  const t = r.levels?.third_octave;
  if (!Array.isArray(t?.bands) || !t.channels || !ref) return null;
  const shown = names.filter((n) => t.channels[n]);
  const key = aOn ? 'a_weighted_level_db' : 'level_db';
  if (!shown.length || !shown.every((n) => Array.isArray(t.channels[n][key]))) return null;
  const all = shown.flatMap((n) => t.channels[n][key]).filter((v) => v != null);
  if (!all.length) return null;
  const top = Math.ceil(Math.max(...all) / 10) * 10;
  // the floor: 60 dB below the top, or the lowest level, whichever is higher
  const floor = Math.max(top - 60, Math.floor(Math.min(...all) / 10) * 10);
  const W = 860, H = 300, L = 64, R = 12, T = 12, B = 46;
  const lo = Math.log10(t.bands[0].lower_hz), hi = Math.log10(t.bands.at(-1).upper_hz);
  const xOf = (f) => L + ((Math.log10(f) - lo) / (hi - lo)) * (W - L - R);
  const yOf = (v) => T + (1 - (Math.min(top, Math.max(floor, v)) - floor) / (top - floor)) * (H - T - B);
  const dbText = `${aOn ? 'dB(A)' : 'dB'} re ${fmtRef(ref)}`;
  const el = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'band-chart', id: 'band-chart', role: 'img', 'aria-label': `1/3-octave band levels, RMS, ${dbText}, of ${shown.join(', ')}; the values are in the table below`, 'data-key': key, 'data-floor': floor, 'data-top': top });
  for (let v = floor; v <= top; v += 10) {
    el.append(svg('line', { x1: L, x2: W - R, y1: yOf(v), y2: yOf(v), stroke: 'currentColor', 'stroke-opacity': 0.15 }));
    el.append(svg('text', { x: L - 6, y: yOf(v) + 4, 'text-anchor': 'end', 'font-size': 11, fill: 'currentColor' }, String(v)));
  }
  t.bands.forEach((b, i) => {
    const x0 = xOf(b.lower_hz), x1 = xOf(b.upper_hz);
    const w = (x1 - x0) / shown.length;
    shown.forEach((n, j) => {
      const v = t.channels[n][key][i];
      if (v == null) return;
      const y = yOf(v);
      el.append(svg('rect', {
        x: x0 + j * w + 0.5, width: Math.max(0.5, w - 1), y, height: Math.max(0, yOf(floor) - y), fill: PALETTE[j % PALETTE.length],
        'data-band': b.nominal_hz, 'data-centre': b.centre_hz, 'data-channel': n, 'data-level': v,
      }, svg('title', {}, `${n}, ${b.label} Hz band (${fmt(b.lower_hz, 4)} – ${fmt(b.upper_hz, 4)} Hz): ${v.toFixed(2)} ${dbText}`)));
    });
    // a label every other band (every band is in the table)
    if (i % 2 === 0) el.append(svg('text', { x: (x0 + x1) / 2, y: H - B + 14, 'text-anchor': 'middle', 'font-size': 10, fill: 'currentColor' }, b.label));
  });
  el.append(svg('line', { x1: L, x2: W - R, y1: yOf(floor), y2: yOf(floor), stroke: 'currentColor' }));
  el.append(svg('text', { x: (L + W - R) / 2, y: H - 8, 'text-anchor': 'middle', 'font-size': 12, fill: 'currentColor' }, '1/3-octave band, nominal centre frequency (Hz, IEC 61260-1)'));
  el.append(svg('text', { transform: `translate(14 ${(T + H - B) / 2}) rotate(-90)`, 'text-anchor': 'middle', 'font-size': 12, fill: 'currentColor' }, `band level, RMS, ${dbText}`));
  const legend = h('p', { class: 'legend' }, shown.map((n, j) => h('span', { class: 'legend-item' }, h('span', { class: 'swatch', style: { background: PALETTE[j % PALETTE.length] } }), n)));
  return h('figure', { class: 'band-figure' }, el, legend);
}

/** "1e-6 m/s²" from a reference entry. */
export function fmtRef(ref) {
  if (!ref) return '';
  const label = String(ref.label ?? '');
  const m = label.match(/re\s+(.*)$/);
  return (m ? m[1] : `${ref.reference} ${ref.unit ?? ''}`.trim()).replace(/\^2/g, '²');
}

/** The summary's resonances of the shown channels. */
function resonanceTable(r, names) {
  const res = r.resonances ?? {};
  const rows = [];
  for (const n of names) {
    for (const x of Array.isArray(res[n]) ? res[n] : []) {
      rows.push(h('tr', { dataset: { channel: n } },
        h('td', {}, n),
        h('td', { class: 'num' }, `${fmt(x.band_hz[0], 5)} – ${fmt(x.band_hz[1], 5)}`),
        h('td', { class: 'num' }, fmt(x.centre_hz, 5)),
        h('td', { class: 'num' }, String(x.lines)),
        h('td', { class: 'num' }, fmt(x.strongest.frequency_hz, 5)),
        h('td', { class: 'num' }, `EO${fmt(x.strongest.order, 4)} (k = ${x.strongest.harmonic})`),
        h('td', { class: 'num' }, fmt(x.strongest.amplitude))));
    }
  }
  return h('details', { open: true }, h('summary', {}, `Resonances of the firing comb (${rows.length})`),
    h('p', { class: 'hint' }, 'Neighbouring firing harmonics on one hump of the spectrum are one resonance (the model\'s grouping, docs/model.md “Orders and resonances”): its band, centre and strongest harmonic.'),
    h('div', { class: 'table-scroll' }, h('table', { class: 'data-table compact', id: 'resonance-table' },
      h('thead', {}, h('tr', {}, ['Channel', 'Band (Hz)', 'Centre (Hz)', 'Lines', 'Strongest (Hz)', 'Its order', 'Its amplitude (peak)'].map((t) => h('th', { scope: 'col' }, t)))),
      h('tbody', {}, rows))));
}

/**
 * The summary's 1/3-octave band levels (IEC 61260-1 bands, RMS, dB re the reference; the
 * model's `levels.rs` from the full-resolution spectra), A-weighted when that is chosen.
 */
function bandTable(r, names, ref, aOn) {
  const t = r.levels?.third_octave;
  if (!Array.isArray(t?.bands) || !t.channels || !ref) return null;
  const shown = names.filter((n) => t.channels[n]);
  const key = aOn ? 'a_weighted_level_db' : 'level_db';
  const dbText = `${aOn ? 'dB(A)' : 'dB'} re ${fmtRef(ref)}`;
  const rows = t.bands.map((b, i) => h('tr', {},
    h('th', { scope: 'row' }, b.label),
    shown.map((n) => {
      const v = t.channels[n][key]?.[i];
      return h('td', { class: 'num' }, v == null ? '–' : v.toFixed(2));
    })));
  return h('details', {}, h('summary', {}, `1/3-octave band levels (${t.bands.length} bands, ${dbText})`),
    h('p', { class: 'hint' }, `IEC 61260-1 bands up to the Nyquist frequency; RMS band levels in ${dbText}, computed by the model from the full-resolution spectra (the bins of each band summed; – for a band without power${aOn ? '; A-weighted by IEC 61672-1' : ''}).`),
    h('div', { class: 'table-scroll' }, h('table', { class: 'data-table compact', id: 'band-table', dataset: { key } },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Band (Hz)'), shown.map((n) => h('th', { scope: 'col' }, n)))),
      h('tbody', {}, rows))));
}

// ---- impact log and rattle view --------------------------------------------------------

/** Rows drawn at most (a long run logs tens of thousands of impacts). */
const MAX_ROWS = 2000;

const IMPACT_COLUMNS = [
  ['time_s', 'Time (s)', (v) => fmt(v, 6)],
  ['gear', 'Gear', String],
  ['flank', 'Flank', String],
  ['approach_velocity_m_s', 'Approach velocity (m/s)', (v) => fmt(v)],
  ['energy_j', 'Energy (J)', (v) => fmt(v)],
  ['min_film_m', 'Smallest film (µm)', (v) => fmt(v * 1e6)],
  ['peak_load_n', 'Load peak (N)', (v) => fmt(v)],
];

function renderImpacts(box, view) {
  // the log is detected on the film channels: a result without them has none
  const films = (view.result?.channels ?? []).some((c) => c.name?.startsWith?.('film_'));
  if (!view.meta?.id || !films) {
    box.replaceChildren(h('p', { class: 'not-available' }, 'Impact log: not available in this result.'));
    return;
  }
  box.replaceChildren(h('p', { class: 'loading' }, 'Loading the impact log…'));
  whenVisible(box, () => loadImpacts(box, view));
}

async function loadImpacts(box, view) {
  let log;
  try {
    log = await api.impacts(view.meta.id);
  } catch (err) {
    box.replaceChildren(h('p', { class: 'not-available' }, `Impact log: ${err.message}`));
    return;
  }
  const list = Array.isArray(log?.impacts) ? log.impacts : [];
  const gears = Object.keys(view.result?.metrics?.gears ?? {});
  const sort = { key: 'time_s', dir: 1 };
  const tbody = h('tbody');
  const headRow = h('tr');
  const rattleBox = h('div', { class: 'rattle' });
  const shownNote = h('p', { class: 'hint', id: 'impact-shown' });
  const fill = () => {
    const rows = [...list].sort((a, b) => {
      const x = a[sort.key], y = b[sort.key];
      return (typeof x === 'number' ? x - y : String(x).localeCompare(String(y))) * sort.dir || a.time_s - b.time_s;
    });
    shownNote.textContent = rows.length > MAX_ROWS ? `Showing the first ${MAX_ROWS.toLocaleString('en')} of ${rows.length.toLocaleString('en')} impacts in this order; the whole log is in the CSV.` : '';
    tbody.replaceChildren(...rows.slice(0, MAX_ROWS).map((imp) => h('tr', { dataset: { gear: imp.gear, flank: imp.flank, time: String(imp.time_s) } },
      IMPACT_COLUMNS.map(([k, , f], i) => (i === 0
        ? h('td', { class: 'num' }, h('button', { type: 'button', class: 'link', title: 'Show in the rattle view', onclick: () => showRattle(rattleBox, view, imp.gear, imp.time_s) }, f(imp[k])))
        : h('td', { class: typeof imp[k] === 'number' ? 'num' : null }, f(imp[k])))))));
    headRow.replaceChildren(...IMPACT_COLUMNS.map(([k, t]) => h('th', { scope: 'col', 'aria-sort': sort.key === k ? (sort.dir > 0 ? 'ascending' : 'descending') : 'none' },
      h('button', { type: 'button', class: 'sort', dataset: { key: k }, onclick: () => { sort.dir = sort.key === k ? -sort.dir : 1; sort.key = k; fill(); } }, t))));
  };
  fill();
  box.replaceChildren(
    h('p', { class: 'hint' }, `${list.length} impacts recorded (every impact the metrics counted; time on the time-history axis). Click a header to sort, a time to show the impact in the rattle view. `,
      h('a', { href: `/api/v1/simulations/${encodeURIComponent(view.meta.id)}/impacts?format=csv`, download: `impacts-${view.meta.id}.csv`, id: 'impact-csv' }, 'Impact log as CSV')),
    shownNote,
    h('div', { class: 'table-scroll impact-scroll' }, h('table', { class: 'data-table compact', id: 'impact-table' },
      h('caption', { class: 'sr-only' }, 'Impact log'), h('thead', {}, headRow), tbody)),
    rattleBox);
  view.impacts = list;
  showRattle(rattleBox, view, view.result?.metrics?.rattling_gears?.[0] ?? gears[0], null, gears);
}

/**
 * The rattle view of `gear`: its position in the backlash against time. From the model's film
 * gaps (docs/model.md, "Films and forces"), h_d = j/2 − s + t_d and h_c = j/2 + s + t_c, with
 * s = cos βb (r_bp θp − r_bw θw) the relative displacement along the line of action and t_d,
 * t_c the transverse terms, so x = (h_c − h_d) / 2 = s + (t_c − t_d)/2 is the gear's position
 * from the middle of the backlash, w = h_d + h_c its momentary width (j when the shafts are
 * centred); the drive flank is at +w/2 (h_d = 0) and the coast flank at −w/2 (h_c = 0).
 */
function showRattle(box, view, gear, centre, gearList) {
  const th = view.result?.time_histories;
  const channels = (view.result?.channels ?? []).map((c) => c.name);
  const gears = gearList ?? view.rattleGears ?? [];
  view.rattleGears = gears;
  if (!gear || !th || !channels.includes(`film_${gear}_drive`)) {
    box.replaceChildren(h('p', { class: 'not-available' }, 'Rattle view: no film channels in this result.'));
    return;
  }
  // the whole record, or its first 100 000 samples for a long run (the films come as samples)
  const window = centre == null ? { min: th.start_s, max: Math.min(th.end_s, th.start_s + 1e5 / th.sample_rate_hz) }
    : { min: Math.max(th.start_s, centre - 0.01), max: Math.min(th.end_s, centre + 0.01) };
  // the compared runs (the open one first) that have this gear's films; none: the open run
  const compared = (view.compared?.length ? view.compared : [{ id: view.meta.id, result: view.result }])
    .filter((run) => (run.result?.channels ?? []).some((c) => c.name === `film_${gear}_drive`) && run.result?.time_histories);
  const many = compared.length > 1;
  view.redrawRattle = () => showRattle(box, view, gear, centre);
  const plotBox = h('div', { id: 'rattle-plot', 'aria-label': `Rattle view of the ${gear} gear${many ? `, ${compared.length} runs overlaid` : ''}; keys: + and − zoom, arrows pan, 0 resets` });
  plotBox.dataset.gear = gear;
  plotBox.dataset.runs = String(compared.length);
  if (centre != null) plotBox.dataset.centre = String(centre);
  box.replaceChildren(
    h('div', { class: 'controls' }, h('label', {}, 'Gear ', h('select', {
      id: 'rattle-gear', onchange: (e) => showRattle(box, view, e.target.value, null),
    }, gears.map((g) => h('option', { value: g, selected: g === gear }, g))))),
    h('p', { class: 'hint', id: 'rattle-note' }, `The ${gear} wheel's position along the line of action inside the backlash, x = (h_c − h_d) / 2 from the drive film h_d and the coast film h_c (the middle of the backlash is 0); the flanks are where a film closes: drive at +(h_d + h_c)/2, coast at −(h_d + h_c)/2 (±j/2 when the shafts are centred). Triangles: the impacts of the log${many ? ' (of the open run)' : ''}.${many ? ` ${compared.length} runs overlaid, each in its colour and line style: its position (thick) and its flanks (thin), on its own time axis.` : ''}`),
    plotBox);
  view.rattlePlot?.destroy();
  const spans = compared.map((run) => run.result.time_histories);
  const plot = new LinePlot(plotBox, {
    xLabel: 'time (s)', yLabel: 'position in the backlash (µm)', domain: { min: Math.min(...spans.map((t) => t.start_s)), max: Math.max(...spans.map((t) => t.end_s)) },
    emptyText: 'Loading…', onViewChange: (v) => load(v),
  });
  view.rattlePlot = plot;
  plot.view = { ...window };
  let abort = null;
  // one run's position and flanks in [v.min, v.max] (raw samples: the position is a
  // difference of two films, which a min/max envelope of each cannot give; 2 x points
  // samples are sent as they are)
  const fetchRun = async (run, v, signal) => {
    const t = run.result.time_histories;
    const from = Math.max(t.start_s, v.min), to = Math.min(t.end_s, v.max);
    if (!(to > from)) return null;
    const n = Math.ceil((to - from) * t.sample_rate_hz) + 2;
    const points = Math.min(100000, Math.max(100, Math.ceil(n / 2) + 1));
    const [d, c] = await Promise.all(['drive', 'coast'].map((f) => api.channel(run.id, `film_${gear}_${f}`, { from, to, points, signal })));
    const pair = (a) => (a.envelope ? a.min.map((m, i) => (m + a.max[i]) / 2) : a.values);
    const hd = pair(d), hc = pair(c);
    const um = 1e6;
    const pos = hd.map((x, i) => ((hc[i] - x) / 2) * um);
    const drive = hd.map((x, i) => ((hc[i] + x) / 2) * um);
    return { t: d.time_s, pos, drive, coast: drive.map((x) => -x) };
  };
  // the window being fetched: asked again for the same window (the plot settling to its
  // width; the samples do not depend on it), the request in flight is kept
  let pending = null;
  const load = async (v) => {
    if (pending && pending.min === v.min && pending.max === v.max) return;
    abort?.abort();
    abort = new AbortController();
    const signal = abort.signal;
    const mine = { min: v.min, max: v.max };
    pending = mine;
    let answers;
    try {
      answers = await Promise.all(compared.map((run) => fetchRun(run, v, signal)));
    } catch (err) {
      if (err.name !== 'AbortError') plotBox.dataset.error = err.message;
      return;
    } finally {
      if (pending === mine) pending = null;
    }
    if (signal.aborted || view.rattlePlot !== plot) return;
    const own = answers[0];
    const nearest = (time) => {
      const t = own.t;
      let lo = 0, hi = t.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (t[m] < time) lo = m; else hi = m; }
      return Math.abs(t[lo] - time) < Math.abs(t[hi] - time) ? lo : hi;
    };
    plot.options.points = own ? (view.impacts ?? []).filter((imp) => imp.gear === gear && imp.time_s >= v.min && imp.time_s <= v.max)
      .map((imp) => {
        const i = nearest(imp.time_s);
        return { x: imp.time_s, y: imp.flank === 'drive' ? own.drive[i] : own.coast[i], series: `${imp.flank} flank${many ? ` · ${compared[0].label}` : ''}` };
      }) : [];
    const tables = answers.map((a, k) => {
      if (!a) return null;
      const run = compared[k];
      const name = (label) => (many ? `${label} · ${run.label}` : label);
      if (!many) {
        return { x: a.t, series: [
          { label: 'position x', values: a.pos, stroke: PALETTE[0], width: 1.5 },
          { label: 'drive flank', values: a.drive, stroke: PALETTE[1], dash: [6, 3] },
          { label: 'coast flank', values: a.coast, stroke: PALETTE[2], dash: [6, 3] },
        ] };
      }
      return { x: a.t, series: [
        { label: name('position x'), values: a.pos, stroke: run.colour, dash: run.dash, width: 1.75 },
        { label: name('drive flank'), values: a.drive, stroke: run.colour, dash: run.dash, width: 0.75 },
        { label: name('coast flank'), values: a.coast, stroke: run.colour, dash: run.dash, width: 0.75 },
      ] };
    }).filter(Boolean);
    plot.setTables(tables, { keepView: true });
    plotBox.dataset.from = String(plot.view.min);
    plotBox.dataset.to = String(plot.view.max);
    plotBox.dataset.loaded = String(Number(plotBox.dataset.loaded ?? 0) + 1);
  };
  load(window);
  if (centre != null) box.scrollIntoView?.({ block: 'nearest' });
}

// ---- listen -----------------------------------------------------------------------------

function renderListen(box, view) {
  const channels = (view.result?.channels ?? []).filter((c) => c.kind === 'time_history' && (c.name.startsWith('accel_') || c.name.startsWith('bearing_'))).map((c) => c.name);
  if (!view.meta?.id || !channels.length) {
    box.replaceChildren(h('p', { class: 'not-available' }, 'Listen: not available.'));
    return;
  }
  const st = view.listenState ??= { channel: 'housing', aWeighting: true };
  const audio = h('audio', { id: 'nvh-audio', controls: true, preload: 'none' });
  const set = () => { audio.src = api.audioUrl(view.meta.id, st.channel, st.aWeighting); };
  box.replaceChildren(
    h('div', { class: 'controls' },
      h('label', {}, 'Channel ', h('select', { id: 'listen-channel', onchange: (e) => { st.channel = e.target.value; set(); } },
        [['housing', 'housing (sum of the bearing forces)'], ...channels.map((c) => [c, c])].map(([v, t]) => h('option', { value: v, selected: v === st.channel }, t)))),
      h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'listen-aweighting', checked: st.aWeighting, onchange: (e) => { st.aWeighting = e.target.checked; set(); } }), 'A-weighting')),
    audio,
    h('p', { class: 'hint', id: 'listen-note' }, 'What the sound is: the channel\'s own signal over the recorded window, played at real time (a 0.8 s run is a 0.8 s sound), mean removed, optionally A-weighted, resampled to 48 kHz and normalised to −1 dBFS. There is no transfer path: not the housing\'s surface, nor the air, nor a microphone; “housing” is a proxy that weights every bearing-force component alike. The run holds nothing above half its sample rate (6 kHz at 12 kHz).'));
  set();
}
