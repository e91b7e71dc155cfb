// The NVH views of a result (issue 13): spectra as levels (dB re the ISO 1683 reference, peak
// or RMS, A-weighted for accelerations) on a frequency or engine-order axis with the firing
// comb and the mesh orders marked, the resonances of the firing comb, the impact log as a
// sortable table linked to the rattle view (a gear inside its backlash), and the run to listen
// to.
//
// The page computes nothing of its own here: the references, the A-weighting at each point of
// the spectra, the order marks and the resonances come from the summary (the model's
// `levels.rs` and `orders.rs`), the impacts from GET .../impacts and the sound from
// GET .../audio.wav. The page only converts an amplitude to a level, 20 log10(A / ref)
// (RMS: A / √2), and adds the summary's A-weighting in dB.

import { h, fmt } from './dom.js';
import { LinePlot, PALETTE } from './plots.js';
import * as api from './api.js';

const GROUPS = [
  { key: 'shaft-accel', label: 'Shaft accelerations', match: (n) => /^accel_[xy][12]$/.test(n) },
  { key: 'accel', label: 'Wheel accelerations', match: (n) => n.startsWith('accel_phi') },
  { key: 'bearing', label: 'Bearing forces', match: (n) => n.startsWith('bearing_') },
  { key: 'displacement', label: 'Shaft displacements x1, y1, x2, y2', match: (n) => /^[xy][12]$/.test(n) },
];

/** Level in dB of a peak amplitude `a` against `ref` (RMS: of a / √2); null for a ≤ 0. */
export function levelDb(a, ref, rms = false) {
  if (!(a > 0) || !(ref > 0)) return null;
  return 20 * Math.log10((rms ? a / Math.SQRT2 : a) / ref);
}

/** Renders the NVH cards of `result` (job `meta.id`) into `root`. */
export function renderNvh(root, result, meta) {
  const levels = h('div', { class: 'card-body' });
  const impacts = h('div', { class: 'card-body' });
  const listen = h('div', { class: 'card-body' });
  root.replaceChildren(
    h('section', { class: 'card', 'aria-labelledby': 'h-levels' }, h('h3', { id: 'h-levels' }, 'Levels and engine orders'), levels),
    h('section', { class: 'card', 'aria-labelledby': 'h-impacts' }, h('h3', { id: 'h-impacts' }, 'Impact log and rattle view'), impacts),
    h('section', { class: 'card', 'aria-labelledby': 'h-listen' }, h('h3', { id: 'h-listen' }, 'Listen'), listen));
  const view = { result, meta };
  renderLevels(levels, view);
  renderImpacts(impacts, view);
  renderListen(listen, view);
  return view;
}

// ---- levels and orders ----------------------------------------------------------------

function renderLevels(box, view) {
  const r = view.result;
  const sp = r?.spectra;
  if (!sp?.frequency_hz || !sp.channels) {
    box.replaceChildren(h('p', { class: 'not-available' }, 'Spectra: not available in this result.'));
    return;
  }
  const refs = r.levels?.references ?? {};
  const aw = Array.isArray(r.levels?.a_weighting_db) ? r.levels.a_weighting_db : null;
  const orders = r.orders;
  const st = view.levelState ??= { group: 'accel', scale: refs && Object.keys(refs).length ? 'db' : 'linear', amplitude: 'peak', aWeighting: false, axis: 'hz', logX: false };
  const groups = GROUPS.filter((g) => Object.keys(sp.channels).some(g.match));
  if (!groups.some((g) => g.key === st.group)) st.group = groups[0]?.key;
  const group = groups.find((g) => g.key === st.group);
  const names = Object.keys(sp.channels).filter(group.match).sort();
  const ref = refs[names[0]];
  const canDb = names.every((n) => refs[n]?.reference > 0 && refs[n].reference === ref?.reference);
  const canA = canDb && !!aw && names.every((n) => refs[n]?.a_weighting);
  if (!canDb) st.scale = 'linear';
  const aOn = st.scale === 'db' && st.aWeighting && canA;
  const unit = (ref?.unit ?? r.channels?.find?.((c) => c.name === names[0])?.unit ?? '').replace(/\^2/g, '²');
  const engineHz = orders?.engine_frequency_hz;
  const byOrder = st.axis === 'order' && engineHz > 0;
  const rerender = () => renderLevels(box, view);
  const select = (id, label, value, options, onchange, disabled = false) => h('label', {}, `${label} `, h('select', { id, disabled, onchange: (e) => { onchange(e.target.value); rerender(); } },
    options.map(([v, t]) => h('option', { value: v, selected: v === value }, t))));
  const controls = h('div', { class: 'controls' },
    select('nvh-group', 'Channels', st.group, groups.map((g) => [g.key, g.label]), (v) => { st.group = v; }),
    select('nvh-scale', 'Scale', st.scale, [['linear', 'linear amplitude'], ['db', `level in dB${ref ? ` (re ${fmtRef(ref)})` : ''}`]], (v) => { st.scale = v; }, !canDb),
    select('nvh-amplitude', 'Amplitude', st.amplitude, [['peak', 'peak'], ['rms', 'RMS (peak / √2)']], (v) => { st.amplitude = v; }),
    h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'nvh-aweighting', checked: aOn, disabled: !(canA && st.scale === 'db'), onchange: (e) => { st.aWeighting = e.target.checked; rerender(); } }), 'A-weighting (IEC 61672-1)'),
    select('nvh-axis', 'x axis', byOrder ? 'order' : 'hz', [['hz', 'frequency (Hz)'], ['order', 'engine order']], (v) => { st.axis = v; }, !(engineHz > 0)),
    h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'nvh-logx', checked: st.logX, onchange: (e) => { st.logX = e.target.checked; rerender(); } }), 'Log x'));

  const rms = st.amplitude === 'rms';
  const x = byOrder ? sp.frequency_hz.map((f) => f / engineHz) : sp.frequency_hz;
  const conv = (values) => (st.scale === 'db'
    ? values.map((a, i) => {
      const l = levelDb(a, ref.reference, rms);
      if (l == null) return null;
      if (!aOn) return l;
      return aw[i] == null ? null : l + aw[i];
    })
    : (rms ? values.map((a) => a / Math.SQRT2) : values));
  const tables = [{ x, series: names.map((n, i) => ({ label: n, values: conv(sp.channels[n]), stroke: PALETTE[i % PALETTE.length] })) }];
  const kind = rms ? 'RMS' : 'peak';
  const yLabel = st.scale === 'db'
    ? `level, ${kind}, ${aOn ? 'A-weighted, dB(A)' : 'dB'} re ${fmtRef(ref)}`
    : `amplitude, ${kind} (${unit})`;
  const xLabel = byOrder ? `engine order (1 = ${fmt(orders.engine_speed_rpm, 4)} rpm = ${fmt(engineHz, 4)} Hz)` : 'frequency (Hz)';
  const markers = [];
  const at = (f, o) => (byOrder ? o : f);
  for (const m of orders?.firing_harmonics ?? []) markers.push({ x: at(m.frequency_hz, m.order), label: m.label, color: '#0b5d1e', dash: [2, 3], row: 0 });
  for (const m of orders?.mesh ?? []) markers.push({ x: at(m.frequency_hz, m.order), label: `mesh ${m.label}`, color: '#8a4f00', dash: [8, 3], row: 1 });
  const plotBox = h('div', { id: 'nvh-plot', 'aria-label': `Spectra of ${group.label} as ${st.scale === 'db' ? 'levels' : 'amplitudes'}; keys: + and − zoom, arrows pan, 0 resets` });
  plotBox.dataset.scale = st.scale;
  plotBox.dataset.axis = byOrder ? 'order' : 'hz';
  plotBox.__markers = markers; // read by the browser test
  const firing = orders ? `Firing order ${fmt(orders.firing_order)} (${fmt(orders.firing_frequency_hz, 4)} Hz at ${fmt(orders.engine_speed_rpm, 4)} rpm; ${orders.firing_order_source}): its harmonics are marked EOk; mesh orders below them, one mark per mesh frequency.` : 'No engine orders in this result.';
  box.replaceChildren(controls,
    h('p', { class: 'hint', id: 'nvh-note' }, `The spectra are ${r.levels?.amplitude ?? 'peak'} amplitudes of one Hann-windowed segment (a sine of amplitude A reads A; equivalent noise bandwidth ${fmt(r.levels?.enbw_bins ?? 1.5)} bins); RMS is peak / √2 (for the lines of a sine). ${ref ? `Reference: ${fmtRef(ref)} (${ref.source ?? 'ISO 1683'}).` : ''} ${aOn ? 'A-weighting: the model\'s IEC 61672-1 values at each frequency.' : ''} ${firing}`),
    plotBox,
    resonanceTable(r, names),
    bandTable(r, names, ref, aOn));
  view.levelPlot?.destroy();
  view.levelPlot = new LinePlot(plotBox, { xLabel, yLabel, logX: st.logX, logY: st.scale === 'linear', markers });
  view.levelPlot.setTables(tables);
}

/** "1e-6 m/s²" from a reference entry. */
function fmtRef(ref) {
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

/** Calls `f` once, when `el` first comes into view (the page fetches only what it shows). */
function whenVisible(el, f) {
  if (typeof IntersectionObserver !== 'function') { f(); return; }
  const io = new IntersectionObserver((entries) => {
    if (entries.some((e) => e.isIntersecting)) { io.disconnect(); f(); }
  }, { rootMargin: '200px' });
  io.observe(el);
}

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
  const plotBox = h('div', { id: 'rattle-plot', 'aria-label': `Rattle view of the ${gear} gear; keys: + and − zoom, arrows pan, 0 resets` });
  plotBox.dataset.gear = gear;
  if (centre != null) plotBox.dataset.centre = String(centre);
  box.replaceChildren(
    h('div', { class: 'controls' }, h('label', {}, 'Gear ', h('select', {
      id: 'rattle-gear', onchange: (e) => showRattle(box, view, e.target.value, null),
    }, gears.map((g) => h('option', { value: g, selected: g === gear }, g))))),
    h('p', { class: 'hint', id: 'rattle-note' }, `The ${gear} wheel's position along the line of action inside the backlash, x = (h_c − h_d) / 2 from the drive film h_d and the coast film h_c (the middle of the backlash is 0); the flanks are where a film closes: drive at +(h_d + h_c)/2, coast at −(h_d + h_c)/2 (±j/2 when the shafts are centred). Triangles: the impacts of the log.`),
    plotBox);
  view.rattlePlot?.destroy();
  const plot = new LinePlot(plotBox, {
    xLabel: 'time (s)', yLabel: 'position in the backlash (µm)', domain: { min: th.start_s, max: th.end_s },
    emptyText: 'Loading…', onViewChange: (v) => load(v),
  });
  view.rattlePlot = plot;
  plot.view = { ...window };
  let abort = null;
  const load = async (v) => {
    abort?.abort();
    abort = new AbortController();
    const signal = abort.signal;
    // raw samples: the position is a difference of two films, which a min/max envelope of
    // each cannot give; 2 x points samples are sent as they are
    const n = Math.ceil((v.max - v.min) * th.sample_rate_hz) + 2;
    const points = Math.min(100000, Math.max(100, Math.ceil(n / 2) + 1));
    let d, c;
    try {
      [d, c] = await Promise.all(['drive', 'coast'].map((f) => api.channel(view.meta.id, `film_${gear}_${f}`, { from: v.min, to: v.max, points, signal })));
    } catch (err) {
      if (err.name !== 'AbortError') plotBox.dataset.error = err.message;
      return;
    }
    if (signal.aborted || view.rattlePlot !== plot) return;
    const pair = (a) => (a.envelope ? a.min.map((m, i) => (m + a.max[i]) / 2) : a.values);
    const hd = pair(d), hc = pair(c);
    const um = 1e6;
    const pos = hd.map((x, i) => ((hc[i] - x) / 2) * um);
    const drive = hd.map((x, i) => ((hc[i] + x) / 2) * um);
    const coast = drive.map((x) => -x);
    const t = d.time_s;
    const nearest = (time) => {
      let lo = 0, hi = t.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (t[m] < time) lo = m; else hi = m; }
      return Math.abs(t[lo] - time) < Math.abs(t[hi] - time) ? lo : hi;
    };
    plot.options.points = (view.impacts ?? []).filter((imp) => imp.gear === gear && imp.time_s >= v.min && imp.time_s <= v.max)
      .map((imp) => {
        const i = nearest(imp.time_s);
        return { x: imp.time_s, y: imp.flank === 'drive' ? drive[i] : coast[i], series: `${imp.flank} flank` };
      });
    plot.setTables([{ x: t, series: [
      { label: 'position x', values: pos, stroke: PALETTE[0], width: 1.5 },
      { label: 'drive flank', values: drive, stroke: PALETTE[1], dash: [6, 3] },
      { label: 'coast flank', values: coast, stroke: PALETTE[2], dash: [6, 3] },
    ] }], { keepView: true });
    plotBox.dataset.from = String(plot.view.min);
    plotBox.dataset.to = String(plot.view.max);
    plotBox.dataset.loaded = String(Number(plotBox.dataset.loaded ?? 0) + 1);
  };
  load(window);
  box.scrollIntoView?.({ block: 'nearest' });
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
