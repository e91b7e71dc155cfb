// Comparing runs (issue 13): up to four runs, the open one first, overlaid on the spectra and
// the time histories, each named by its configuration's `name`, and a table of the
// difference of every metric of each run against the first (absolute and %).
//
// A compared run is fetched light: its job (`GET /api/v1/simulations/{id}`, for the name),
// its summary (`.../result`, where its spectra are) and, for the time histories, the channel
// envelopes of the shown window (`.../channels/{name}?points=W`); never a full result.

import * as api from './api.js';
import { h, fmt, announce } from './dom.js';
import { GEARS } from './form.js';

/** The most runs compared at once, the open one included. */
export const MAX_RUNS = 4;

/**
 * Colour and line style of each compared run, in order (the channels are told apart by
 * their toggles and the legend): blue solid, vermilion dashed, green dotted, purple dash-dot
 * (Okabe-Ito colours, and a dash too, for colour-blind readers and black-and-white print).
 */
export const RUN_COLOURS = ['#0072B2', '#D55E00', '#009E73', '#CC79A7'];
export const RUN_DASH = [undefined, [7, 4], [2, 3], [10, 3, 2, 3]];

const shortId = (id) => String(id).slice(0, 8);

/**
 * The name shown for each run: its configuration's name; a run without a name is called
 * `run <short id>`, and runs sharing a name get their short id after it; `note` says why.
 */
export function runLabels(runs) {
  const names = runs.map((r) => String(r.name ?? '').trim());
  const count = new Map();
  for (const n of names) if (n) count.set(n, (count.get(n) ?? 0) + 1);
  return runs.map((r, i) => {
    const n = names[i];
    if (!n) return { label: `run ${shortId(r.id)}`, note: 'its configuration has no name: named by its short id' };
    if (count.get(n) > 1) return { label: `${n} (${shortId(r.id)})`, note: `another compared run is also named “${n}”: its short id is added` };
    return { label: n, note: '' };
  });
}

/** The metrics the difference table compares: [key, label, scale to the shown unit]. */
const GEAR_METRICS = [
  ['impacts_per_cycle_drive', 'Impacts / cycle, drive', 1],
  ['impacts_per_cycle_coast', 'Impacts / cycle, coast', 1],
  ['mean_impact_velocity_m_s', 'Mean impact velocity (m/s)', 1],
  ['rattle_power_w', 'Rattle power (W)', 1],
  ['rms_acceleration_rad_s2', 'RMS acceleration (rad/s²)', 1],
  ['peak_acceleration_rad_s2', 'Peak acceleration (rad/s²)', 1],
  ['min_film_drive_m', 'Min film, drive (µm)', 1e6],
  ['min_film_coast_m', 'Min film, coast (µm)', 1e6],
  ['rattle_ratio', 'Rattle ratio', 1],
];

/**
 * The difference of a value against the first run's: `{diff, pct}`; `pct` is null when the
 * first is 0 (no relative change of nothing) and both are null when either value is missing.
 */
export function difference(first, value) {
  if (!Number.isFinite(first) || !Number.isFinite(value)) return { diff: null, pct: null };
  const diff = value - first;
  return { diff, pct: first !== 0 ? (diff / Math.abs(first)) * 100 : null };
}

const signed = (v, digits = 4) => (v == null ? '–' : `${v > 0 ? '+' : v < 0 ? '−' : ''}${fmt(Math.abs(v), digits)}`);

/** The rows of the difference table: the total rattle power, then each metric of each gear. */
function metricRows(runs) {
  const rows = [{ key: 'total_rattle_power_w', gear: null, label: 'Total rattle power (W)', scale: 1, get: (r) => r.result.metrics?.total_rattle_power_w }];
  const gears = GEARS.filter((g) => runs.some((r) => r.result.metrics?.gears?.[g]));
  for (const g of gears) {
    for (const [key, label, scale] of GEAR_METRICS) rows.push({ key: `${g}.${key}`, gear: g, label, scale, get: (r) => r.result.metrics?.gears?.[g]?.[key] });
  }
  return rows;
}

/** The card of a comparison: the runs by name, then the difference table. */
export function compareCard(runs) {
  const labels = runLabels(runs);
  const rows = metricRows(runs);
  const others = runs.slice(1);
  const head1 = h('tr', {}, h('td', {}), h('th', { scope: 'col', rowspan: 2, class: 'run-col' }, labels[0].label, h('br'), h('span', { class: 'hint' }, '(reference)')),
    others.map((r, k) => h('th', { scope: 'colgroup', colspan: 3, class: 'run-col' }, labels[k + 1].label)));
  const head2 = h('tr', {}, h('th', { scope: 'col' }, 'Metric'),
    others.map(() => [h('th', { scope: 'col' }, 'value'), h('th', { scope: 'col' }, 'Δ'), h('th', { scope: 'col' }, 'Δ %')]));
  const bodies = [];
  let group = null, body = null;
  for (const row of rows) {
    if (row.gear !== group || !body) {
      group = row.gear;
      body = h('tbody', {}, row.gear ? h('tr', { class: 'gear-row' }, h('th', { scope: 'rowgroup', colspan: 2 + 3 * others.length }, `${row.gear} gear`)) : null);
      bodies.push(body);
    }
    const first = row.get(runs[0]);
    const cells = [h('td', { class: 'num', dataset: { value: String(first ?? '') } }, fmt(first == null ? null : first * row.scale))];
    others.forEach((r, k) => {
      const v = row.get(r);
      const { diff, pct } = difference(first, v);
      const cls = diff == null || diff === 0 ? '' : diff > 0 ? ' up' : ' down';
      cells.push(
        h('td', { class: 'num', dataset: { value: String(v ?? '') } }, fmt(v == null ? null : v * row.scale)),
        h('td', { class: `num diff${cls}`, dataset: { run: String(k + 1), diff: String(diff ?? '') } }, signed(diff == null ? null : diff * row.scale)),
        h('td', { class: `num pct${cls}`, dataset: { run: String(k + 1), pct: String(pct ?? '') }, title: pct == null && diff != null ? 'the reference value is 0: no relative change' : null },
          pct == null ? '–' : `${signed(pct, 3)} %`));
    });
    body.append(h('tr', { dataset: { metric: row.key } }, h('th', { scope: 'row' }, row.label), cells));
  }
  const notes = labels.map((l, i) => (l.note ? h('li', {}, `“${l.label}”: ${l.note}.`) : null)).filter(Boolean);
  return h('div', { id: 'compare-body' },
    h('p', { class: 'hint' }, `Compared with “${labels[0].label}”: the spectra and the time histories draw each run in its own colour and line style (`,
      labels.map((l, i) => `${i ? ', ' : ''}${l.label}: ${['blue, solid', 'vermilion, dashed', 'green, dotted', 'purple, dash-dot'][i]}`), '); show one channel at a time to read them apart. The peak, natural-frequency and mesh marks are the first run’s. Rattling gears: ',
      runs.map((r, i) => `${i ? '; ' : ''}${labels[i].label}: ${(r.result.metrics?.rattling_gears ?? []).join(', ') || 'none'}`), '.'),
    notes.length ? h('ul', { class: 'compare-notes', id: 'compare-notes' }, notes) : null,
    h('div', { class: 'table-scroll' },
      h('table', { class: 'data-table compact', id: 'compare-table' },
        h('caption', {}, `Metrics of each run and their difference from “${labels[0].label}” (Δ = run − reference; Δ % relative to the reference)`),
        h('thead', {}, head1, head2), bodies)));
}

// ---- adding and removing runs -------------------------------------------------------------

const jobCache = new Map();
function jobOf(id) {
  if (!jobCache.has(id)) jobCache.set(id, api.job(id).catch((err) => { jobCache.delete(id); throw err; }));
  return jobCache.get(id);
}

/** Fetches a run to compare: its job (for the name) and its summary; never the full result. */
export async function loadRun(id) {
  const job = await jobOf(id);
  if (job.status !== 'succeeded') throw new Error(`run ${shortId(id)} has no result (it is ${job.status})`);
  const result = await api.result(id);
  return { id, name: job.config?.name ?? '', config: job.config, result };
}

/**
 * The compare controls of the share bar: a run by its link or id, or from the recent runs;
 * the list of compared runs, each with a remove button. `view` is the ResultView (its
 * `compared` list and `setCompared()`); `first` {id, name} the open run.
 */
export function compareControls(view, first) {
  const status = h('span', { id: 'compare-status', role: 'status' });
  const list = h('ul', { id: 'compare-list', class: 'compare-list', 'aria-label': 'Compared runs' });
  const input = h('input', { id: 'compare-link', type: 'text', placeholder: 'link /r/… or id of another result', 'aria-describedby': 'compare-status' });
  const recent = h('select', { id: 'compare-recent', 'aria-describedby': 'compare-status', onfocus: () => fillRecent(), onpointerdown: () => fillRecent() },
    h('option', { value: '' }, 'choose a recent run…'));
  let filled = null;
  const fillRecent = () => {
    filled ??= api.recent(25).then(async (jobs) => {
      const done = jobs.filter((j) => j.status === 'succeeded' && j.id !== first.id);
      const named = await Promise.all(done.map((j) => jobOf(j.id).then((d) => d, () => j)));
      recent.replaceChildren(h('option', { value: '' }, done.length ? 'choose a recent run…' : 'no other finished run'),
        ...named.map((j) => h('option', { value: j.id }, `${j.config?.name || `run ${shortId(j.id)}`} · ${j.finished_at ? new Date(j.finished_at).toLocaleString() : shortId(j.id)}`)));
      recent.dataset.loaded = 'true';
    }).catch((err) => { filled = null; status.textContent = `Cannot list the recent runs: ${err.message}`; });
    return filled;
  };
  const add = async (id) => {
    const runs = view.compareRuns();
    if (!id) { status.textContent = 'Give a share link or a result id.'; return; }
    if (runs.some((r) => r.id === id)) { status.textContent = 'That run is already in the comparison.'; return; }
    if (runs.length >= MAX_RUNS) { status.textContent = `At most ${MAX_RUNS} runs are compared at once: remove one first.`; return; }
    status.textContent = 'Loading…';
    try {
      const run = await loadRun(id);
      view.setCompared([...view.compared, run]);
      status.textContent = `Added “${runLabels(view.compareRuns()).at(-1).label}”.`;
      announce('Run added to the comparison');
      input.value = '';
      recent.value = '';
      draw();
    } catch (err) {
      status.textContent = `Cannot compare: ${err.message}`;
    }
  };
  const draw = () => {
    const runs = view.compareRuns();
    const labels = runLabels(runs);
    list.replaceChildren(...runs.slice(1).map((r, k) => h('li', { dataset: { id: r.id } }, labels[k + 1].label, ' ',
      h('button', {
        type: 'button', class: 'small', 'aria-label': `Remove “${labels[k + 1].label}” from the comparison`,
        onclick: () => {
          view.setCompared(view.compared.filter((x) => x.id !== r.id));
          status.textContent = `Removed “${labels[k + 1].label}”.`;
          draw();
          input.focus();
        },
      }, 'Remove'))));
    list.hidden = runs.length < 2;
  };
  draw();
  return h('div', { class: 'share-row compare-form', id: 'compare-controls' },
    h('form', { class: 'inline', onsubmit: (e) => { e.preventDefault(); add(api.idFromLink(input.value)); } },
      h('label', { for: 'compare-link' }, 'Compare with'), input,
      h('button', { type: 'submit', id: 'compare-add' }, 'Add')),
    h('form', { class: 'inline', onsubmit: (e) => { e.preventDefault(); add(recent.value); } },
      h('label', { for: 'compare-recent' }, 'or'), recent,
      h('button', { type: 'submit', id: 'compare-recent-add' }, 'Add')),
    h('span', { class: 'hint' }, `(up to ${MAX_RUNS} runs)`),
    list, status);
}
