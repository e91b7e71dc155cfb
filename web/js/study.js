// The Study tab (issue 11): build a study of the configuration in the form (grid or Monte
// Carlo scatter, from a preset or by picking form fields), see its member count and an
// estimated run time, submit it, and follow it at its share link /s/{id}: the maps fill in
// as the members finish, the instant margin map beside the simulated one, every cell and
// point opening its member's run.

import * as api from './api.js';
import { h, fmt, announce } from './dom.js';
import { GEARS } from './form.js';
import { getPath, normalisePath } from './paths.js';
import { gridMap, colourScale, colourBar, PointPlot, Histogram } from './study-plots.js';

/**
 * Wall time a member costs one worker, per simulated second, measured through the API on
 * this project's 2-core machine (release build, 2 workers): a 5 x 5 grid of 1 s runs took
 * 10.5 s and a 200-member Monte Carlo of 1 s runs 82.3 s (docs/studies.md, "Measured"):
 * 2 x 10.5 / 25 = 0.84 and 2 x 82.3 / 200 = 0.82 s per member-second, simulation and
 * storage included. See docs/web.md ("Study") for how the estimate is made.
 */
export const WALL_S_PER_SIMULATED_S = 0.83;

const GEAR_METRICS = [
  ['rattle_ratio', 'Rattle ratio'],
  ['impacts_per_cycle', 'Impacts per engine cycle'],
  ['rattle_power_w', 'Rattle power (W)'],
  ['min_film_m', 'Minimum film (m)'],
  ['rms_acceleration_rad_s2', 'RMS wheel acceleration (rad/s²)'],
  ['rattles', 'Rattles (0 or 1)'],
];
const TOTAL_METRICS = [['rattle_power_w', 'Total rattle power (W)'], ['rattling_gears', 'Rattling gears']];
const FINAL = ['succeeded', 'failed', 'cancelled'];

/**
 * A member's value of a study metric (`3rd.impacts_per_cycle`, `total.rattle_power_w`),
 * from its run's metrics: the definitions of `model::study::study_metrics`, which gives the
 * grid tables; a Monte Carlo summary carries statistics, not per-member tables.
 */
export function memberMetric(metrics, key) {
  if (!metrics) return null;
  const [gear, name] = key.split('.');
  if (gear === 'total') return name === 'rattling_gears' ? (metrics.rattling_gears ?? []).length : metrics.total_rattle_power_w ?? null;
  const g = metrics.gears?.[gear];
  if (!g) return null;
  switch (name) {
    case 'impacts_per_cycle': return g.impacts_per_cycle_drive + g.impacts_per_cycle_coast;
    case 'min_film_m': return Math.min(g.min_film_drive_m, g.min_film_coast_m);
    case 'rattles': return g.rattles ? 1 : 0;
    default: return g[name] ?? null;
  }
}

/** Number of values of a builder's grid parameter, or null when its text does not parse. */
function parseValues(text) {
  const parts = String(text ?? '').split(/[\s,;]+/).filter(Boolean);
  const values = parts.map(Number);
  const bad = parts.find((p, i) => !Number.isFinite(values[i]));
  return bad === undefined ? { values } : { bad };
}

const num = (v) => (v === '' || v == null ? null : Number(v));
const round = (v) => Number(Number(v).toPrecision(4));

/** A builder parameter (grid and Monte Carlo settings both kept) from a value in the form. */
function parameterFor(path, value) {
  const v = Number.isFinite(value) ? value : 0;
  const a = Math.abs(v) || 1;
  return {
    path,
    grid: { mode: 'range', values: [v * 0.8, v, v * 1.2].map(round).join(', '), start: round(v ? v * 0.8 : 0), stop: round(v ? v * 1.2 : 1), count: 3 },
    mc: {
      dist: 'tolerance',
      uniform: { low: round(v - 0.1 * a), high: round(v + 0.1 * a) },
      normal: { mean: v, sd: round(0.05 * a), low: '', high: '' },
      tolerance: { nominal: v, plus_minus: round(0.1 * a) },
    },
  };
}

/** A builder parameter from a spec's parameter. */
function parameterFromSpec(p, base) {
  const b = parameterFor(p.path, Number(getPath(base, p.path)));
  if (p.values) Object.assign(b.grid, { mode: 'values', values: p.values.join(', ') });
  else if (p.count != null) Object.assign(b.grid, { mode: 'range', start: p.start, stop: p.stop, count: p.count });
  const [dist, d] = Object.entries(p.distribution ?? {})[0] ?? [];
  if (dist) {
    b.mc.dist = dist;
    b.mc[dist] = { ...b.mc[dist], ...Object.fromEntries(Object.entries(d).map(([k, v]) => [k, v ?? ''])) };
  }
  return b;
}

// ---- the builder -----------------------------------------------------------------------

/**
 * The study builder: kind, parameters (each a field path), Monte Carlo settings, the member
 * count and the estimate, presets, submission.
 */
export class StudyBuilder {
  /**
   * @param {HTMLElement} root
   * @param {{getConfig: () => object|null, configForSubmit: () => object|null,
   *   setConfig: (c) => void, labelOf: (path) => string,
   *   paths: () => string[], startPicking: () => void, onSubmitted: (study) => void}} hooks
   */
  constructor(root, hooks) {
    this.root = root;
    this.hooks = hooks;
    this.kind = 'grid';
    this.name = '';
    this.parameters = [];
    this.samples = 20;
    this.seed = 1;
    this.sampling = 'latin_hypercube';
    this.presets = [];
    this.health = null;
    this.render();
  }

  async load() {
    const [presets, health] = await Promise.allSettled([api.studyPresets(), api.health()]);
    this.presets = presets.status === 'fulfilled' ? presets.value : [];
    this.presetError = presets.status === 'rejected' ? presets.reason.message : null;
    this.health = health.status === 'fulfilled' ? health.value : null;
    this.render();
  }

  /** Adds a parameter for a field of the form (its current value gives the defaults). */
  addParameter(path) {
    path = normalisePath(path);
    if (!path) return;
    const existing = this.parameters.findIndex((p) => p.path === path);
    if (existing < 0) this.parameters.push(parameterFor(path, Number(getPath(this.hooks.getConfig() ?? {}, path))));
    this.render();
    const i = existing < 0 ? this.parameters.length - 1 : existing;
    this.root.querySelector(`[data-param="${i}"] input, [data-param="${i}"] select`)?.focus();
    announce(existing < 0 ? `Parameter ${path} added to the study` : `${path} is already a parameter`);
  }

  /** Loads a study spec (a preset or a study to edit): its base into the form. */
  loadSpec(spec) {
    this.kind = spec.kind;
    this.name = spec.name ?? '';
    if (spec.samples != null) this.samples = spec.samples;
    if (spec.seed != null) this.seed = spec.seed;
    if (spec.sampling) this.sampling = spec.sampling;
    if (spec.base) this.hooks.setConfig(structuredClone(spec.base));
    this.parameters = (spec.parameters ?? []).map((p) => parameterFromSpec(p, spec.base ?? {}));
    this.render();
  }

  /** The member count, or the reason there is none. */
  memberCount() {
    if (!this.parameters.length) return { error: 'Add a parameter to sweep.' };
    if (this.kind === 'monte_carlo') return { count: Number(this.samples) || 0 };
    let n = 1;
    for (const p of this.parameters) {
      if (p.grid.mode === 'values') {
        const r = parseValues(p.grid.values);
        if (r.bad !== undefined) return { error: `${p.path}: “${r.bad}” is not a number` };
        n *= r.values.length;
      } else {
        n *= Number(p.grid.count) || 0;
      }
    }
    return { count: n };
  }

  /** Simulated seconds of all members: the base's run length, or the swept one's mean. */
  simulatedSeconds(members) {
    const config = this.hooks.getConfig() ?? {};
    let d = Number(getPath(config, 'simulation.duration_s')) || 0;
    const p = this.parameters.find((q) => q.path === 'simulation.duration_s');
    if (p && this.kind === 'grid') {
      const vs = p.grid.mode === 'values' ? parseValues(p.grid.values).values ?? []
        : Array.from({ length: Number(p.grid.count) || 0 }, (_, i, a) => Number(p.grid.start) + (a.length > 1 ? (i * (Number(p.grid.stop) - Number(p.grid.start))) / (a.length - 1) : 0));
      if (vs.length) d = vs.reduce((s, v) => s + v, 0) / vs.length;
    } else if (p) {
      const m = p.mc;
      d = { uniform: (Number(m.uniform.low) + Number(m.uniform.high)) / 2, normal: Number(m.normal.mean), tolerance: Number(m.tolerance.nominal) }[m.dist] ?? d;
    }
    return members * d;
  }

  /** The estimate before submitting: members in waves of `workers`, each its run length
   * times the measured wall time per simulated second. */
  estimate(members) {
    const workers = Math.max(1, Number(this.health?.workers) || 1);
    const perMember = members ? this.simulatedSeconds(members) / members : 0;
    const seconds = Math.ceil(members / workers) * perMember * WALL_S_PER_SIMULATED_S;
    return { seconds, workers, perMember };
  }

  /** The request, or null with the problems shown when a value does not parse. */
  toSpec() {
    const base = this.hooks.configForSubmit?.() ?? this.hooks.getConfig();
    if (!base) return null;
    const spec = { name: this.name || `${this.kind === 'grid' ? 'grid' : 'scatter'} of ${this.parameters.map((p) => p.path.split('.').pop()).join(', ')}`, kind: this.kind, base: structuredClone(base) };
    if (this.kind === 'grid') {
      spec.parameters = this.parameters.map((p) => (p.grid.mode === 'values'
        ? { path: p.path, values: parseValues(p.grid.values).values ?? [] }
        : { path: p.path, start: num(p.grid.start), stop: num(p.grid.stop), count: num(p.grid.count) }));
    } else {
      spec.samples = num(this.samples);
      spec.seed = num(this.seed);
      spec.sampling = this.sampling;
      spec.parameters = this.parameters.map((p) => {
        const d = p.mc[p.mc.dist];
        const args = Object.fromEntries(Object.entries(d).filter(([, v]) => v !== '' && v != null).map(([k, v]) => [k, Number(v)]));
        return { path: p.path, distribution: { [p.mc.dist]: args } };
      });
    }
    return spec;
  }

  async submit() {
    const count = this.memberCount();
    const problems = this.root.querySelector('#study-problems');
    if (count.error) { this.showProblems([{ field: '', message: count.error }]); return; }
    const spec = this.toSpec();
    if (!spec) { this.showProblems([{ field: '', message: 'The JSON editor of the Configure tab does not hold valid JSON.' }]); return; }
    problems.hidden = true;
    const status = this.root.querySelector('#study-submit-status');
    status.textContent = 'Submitting…';
    try {
      const study = await api.submitStudy(spec);
      status.textContent = `Submitted as ${study.id}.`;
      announce('Study submitted');
      this.hooks.onSubmitted(study);
    } catch (err) {
      status.textContent = '';
      this.showProblems(err.fieldErrors.length ? err.fieldErrors : [{ field: '', message: `Not submitted: ${err.message}` }]);
    }
  }

  /** The API's problems: those of a parameter (`parameters[i]...`) under its row. */
  showProblems(errors) {
    const box = this.root.querySelector('#study-problems');
    const rest = [];
    this.root.querySelectorAll('.param-error').forEach((el) => { el.hidden = true; el.textContent = ''; });
    let first = null;
    for (const e of errors) {
      const m = /^parameters\[(\d+)\]\.?(.*)$/.exec(e.field);
      const el = m && this.root.querySelector(`#study-param-${m[1]}-err`);
      if (el) {
        el.hidden = false;
        el.textContent = `${el.textContent ? `${el.textContent}; ` : ''}${m[2] ? `${m[2]}: ` : ''}${e.message}`;
        first ??= el.closest('tr').querySelector('input, select');
      } else rest.push(e);
    }
    box.replaceChildren(
      h('p', {}, `The study has ${errors.length} problem${errors.length === 1 ? '' : 's'}.`),
      rest.length ? h('ul', {}, rest.slice(0, 20).map((e) => h('li', {}, e.field ? h('code', {}, e.field) : null, e.field ? ': ' : '', e.message))) : null,
      rest.length > 20 ? h('p', {}, `… and ${rest.length - 20} more.`) : null);
    box.hidden = false;
    (first ?? box).focus?.();
    box.scrollIntoView({ block: 'nearest' });
  }

  /** Member count and estimate, redrawn on every edit. */
  updateCount() {
    const el = this.root.querySelector('#study-count');
    const est = this.root.querySelector('#study-estimate');
    if (!el) return;
    const c = this.memberCount();
    const cfg = this.hooks.getConfig?.() ?? {};
    this.root.querySelector('#study-base').textContent = `${cfg.name ? `“${cfg.name}”, ` : ''}${fmt(getPath(cfg, 'simulation.duration_s'))} s runs`;
    if (c.error || !c.count) { el.textContent = c.error ?? 'No members.'; est.textContent = ''; return; }
    el.textContent = `${c.count} member${c.count === 1 ? '' : 's'}`;
    const e = this.estimate(c.count);
    const busy = (this.health?.queued ?? 0) + (this.health?.running ?? 0);
    est.textContent = `estimated run time about ${duration(e.seconds)}: ${c.count} × ${fmt(e.perMember, 3)} s simulated × ${WALL_S_PER_SIMULATED_S} s of wall time per simulated second, on ${e.workers} worker${e.workers === 1 ? '' : 's'}${this.health ? '' : ' (the server did not say how many; 1 assumed)'}${busy ? `; ${busy} job${busy === 1 ? '' : 's'} ahead in the queue` : ''}. Members computed before are reused at once.`;
    this.root.querySelector('#study-count-box').dataset.members = String(c.count);
    this.root.querySelector('#study-count-box').dataset.estimateS = String(e.seconds);
  }

  render() {
    const focusId = document.activeElement?.id;
    const grid = this.kind === 'grid';
    const kindRadio = (value, text) => h('label', { class: 'radio' }, h('input', {
      type: 'radio', name: 'study-kind', value, checked: this.kind === value, id: `study-kind-${value}`,
      onchange: () => { this.kind = value; this.render(); },
    }), text);
    const presetSelect = h('select', { id: 'study-preset' },
      h('option', { value: '' }, this.presets.length ? 'Choose a preset…' : 'No presets'),
      this.presets.map((p, i) => h('option', { value: String(i) }, p.name)));
    const presetNote = h('p', { class: 'hint', id: 'study-preset-note' }, this.presetError ? `Presets not available: ${this.presetError}` : 'A preset replaces the parameters and loads its base gearbox into the form; edit both before running.');
    presetSelect.addEventListener('change', () => {
      const p = this.presets[Number(presetSelect.value)];
      presetNote.textContent = p ? p.description : '';
    });
    const rows = this.parameters.map((p, i) => this.parameterRow(p, i));
    this.root.replaceChildren(h('section', { class: 'card study-builder', 'aria-labelledby': 'h-study-builder' },
      h('h3', { id: 'h-study-builder' }, 'New study'),
      h('p', { class: 'hint' }, 'A study runs the configuration of the Configure tab (',
        h('span', { id: 'study-base' }), ') over the values of some of its fields. Each member is an ordinary run with its own link.'),
      h('div', { class: 'controls' },
        h('label', { for: 'study-preset' }, 'Start from a preset'), presetSelect,
        h('button', { type: 'button', id: 'study-load-preset', onclick: () => {
          const p = this.presets[Number(presetSelect.value)];
          if (!p) return;
          this.loadSpec(p.spec);
          announce(`Preset ${p.name} loaded`);
          this.root.querySelector('#study-preset-note').textContent = `${p.name}: ${p.description}`;
        } }, 'Load preset')),
      presetNote,
      h('div', { class: 'controls' },
        h('div', { class: 'radios', role: 'radiogroup', 'aria-label': 'Kind of study' },
          kindRadio('grid', 'Grid: every combination of the values'),
          kindRadio('monte_carlo', 'Scatter: Monte Carlo sample of distributions')),
        h('label', { for: 'study-name' }, 'Name'),
        h('input', { type: 'text', id: 'study-name', value: this.name, placeholder: 'optional', oninput: (e) => { this.name = e.target.value; } })),
      h('div', { class: 'table-scroll' }, h('table', { class: 'grid-table study-params', id: 'study-params', 'aria-label': 'Study parameters' },
        h('thead', {}, h('tr', {},
          h('th', { scope: 'col' }, 'Parameter (field path)'),
          h('th', { scope: 'col' }, grid ? 'Values' : 'Distribution'),
          h('th', { scope: 'col' }, h('span', { class: 'sr-only' }, 'Actions')))),
        h('tbody', {}, rows.length ? rows : h('tr', {}, h('td', { colspan: '3', class: 'hint' }, 'No parameter yet: pick one from the form or type its path below.'))))),
      h('div', { class: 'controls' },
        h('button', { type: 'button', id: 'study-pick', onclick: () => this.hooks.startPicking() }, 'Pick parameters from the form…'),
        h('form', { class: 'add-path', onsubmit: (e) => { e.preventDefault(); const inp = e.target.querySelector('input'); this.addParameter(inp.value); } },
          h('label', { for: 'study-path' }, 'or add a field path'),
          h('input', { type: 'text', id: 'study-path', list: 'study-paths', placeholder: 'gear_pairs.3rd.backlash_um', spellcheck: 'false' }),
          h('datalist', { id: 'study-paths' }, (this.hooks.paths?.() ?? []).map((p) => h('option', { value: p }))),
          h('button', { type: 'submit' }, 'Add'))),
      grid ? null : h('div', { class: 'controls' },
        this.numberControl('study-samples', 'Samples', this.samples, (v) => { this.samples = v; }),
        this.numberControl('study-seed', 'Seed', this.seed, (v) => { this.seed = v; }),
        h('label', { for: 'study-sampling' }, 'Sampling'),
        h('select', { id: 'study-sampling', onchange: (e) => { this.sampling = e.target.value; } },
          [['latin_hypercube', 'Latin hypercube'], ['random', 'independent random']].map(([v, t]) => h('option', { value: v, selected: v === this.sampling }, t)))),
      h('div', { id: 'study-count-box', class: 'study-count', role: 'status' },
        h('strong', { id: 'study-count' }), ' ', h('span', { id: 'study-estimate' })),
      h('div', { id: 'study-problems', class: 'problems', role: 'alert', tabindex: '-1', hidden: true }),
      h('div', { class: 'toolbar' },
        h('button', { type: 'button', id: 'study-submit', class: 'primary', onclick: () => this.submit() }, 'Run study'),
        h('span', { id: 'study-submit-status', role: 'status' }))));
    this.updateCount();
    if (focusId) document.getElementById(focusId)?.focus();
  }

  numberControl(id, label, value, set) {
    return [h('label', { for: id }, label), h('input', {
      type: 'number', id, value: String(value ?? ''), step: 'any', class: 'short',
      oninput: (e) => { set(e.target.value === '' ? '' : Number(e.target.value)); this.updateCount(); },
    })];
  }

  /** An input of a parameter's setting `obj[key]`, labelled for screen readers. */
  input(obj, key, label, i, type = 'number') {
    return h('label', { class: 'inline' }, h('span', { class: 'small-label' }, label), h('input', {
      type, value: obj[key] == null ? '' : String(obj[key]), step: 'any', class: type === 'number' ? 'short' : 'values',
      dataset: { param: String(i), key }, 'aria-describedby': `study-param-${i}-err`,
      oninput: (e) => { obj[key] = type === 'number' && e.target.value !== '' ? Number(e.target.value) : e.target.value; this.updateCount(); },
    }));
  }

  parameterRow(p, i) {
    const label = this.hooks.labelOf?.(p.path);
    const value = getPath(this.hooks.getConfig?.() ?? {}, p.path);
    let settings;
    if (this.kind === 'grid') {
      const g = p.grid;
      settings = [
        h('select', { 'aria-label': `${p.path}: values given as`, id: `study-param-${i}-mode`, dataset: { param: String(i) }, onchange: (e) => { g.mode = e.target.value; this.render(); } },
          h('option', { value: 'range', selected: g.mode === 'range' }, 'start, stop, count'),
          h('option', { value: 'values', selected: g.mode === 'values' }, 'list of values')),
        g.mode === 'values'
          ? this.input(g, 'values', 'values', i, 'text')
          : [this.input(g, 'start', 'start', i), this.input(g, 'stop', 'stop', i), this.input(g, 'count', 'count', i)],
      ];
    } else {
      const m = p.mc;
      const d = m[m.dist];
      const fields = {
        uniform: [['low', 'low'], ['high', 'high']],
        normal: [['mean', 'mean'], ['sd', 'sd'], ['low', 'low (optional)'], ['high', 'high (optional)']],
        tolerance: [['nominal', 'nominal'], ['plus_minus', '±']],
      }[m.dist];
      settings = [
        h('select', { 'aria-label': `${p.path}: distribution`, id: `study-param-${i}-mode`, dataset: { param: String(i) }, onchange: (e) => { m.dist = e.target.value; this.render(); } },
          [['uniform', 'uniform'], ['normal', 'normal (truncated)'], ['tolerance', 'tolerance (nominal ± , 3 sd)']].map(([v, t]) => h('option', { value: v, selected: v === m.dist }, t))),
        fields.map(([k, t]) => this.input(d, k, t, i)),
      ];
    }
    return h('tr', { dataset: { param: String(i), path: p.path } },
      h('th', { scope: 'row' }, h('code', {}, p.path), label ? h('div', { class: 'hint' }, label, value != null ? `: now ${fmt(value)}` : '') : null),
      h('td', {}, h('div', { class: 'param-settings' }, settings),
        h('p', { class: 'field-error param-error', id: `study-param-${i}-err`, role: 'alert', hidden: true })),
      h('td', {}, h('button', {
        type: 'button', class: 'small', 'aria-label': `Remove ${p.path}`, title: `Remove ${p.path}`,
        onclick: () => { this.parameters.splice(i, 1); this.render(); this.root.querySelector('#study-pick')?.focus(); },
      }, '✕')));
  }
}

/** Seconds as people read them. */
export function duration(s) {
  if (!Number.isFinite(s)) return '–';
  if (s < 60) return `${Math.max(1, Math.round(s))} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${Math.round(s % 60)} s`;
  return `${Math.floor(s / 3600)} h ${Math.round((s % 3600) / 60)} min`;
}

// ---- the study view ----------------------------------------------------------------------

/**
 * A study at /s/{id}: progress, cancel, share link, the maps (filled in while it runs) with
 * a metric and gear selector, and the members.
 */
export class StudyView {
  /** @param {{openRun: (id) => void, onEdit: (spec) => void}} hooks */
  constructor(root, hooks) {
    this.root = root;
    this.hooks = hooks;
    this.sel = { gear: '3rd', metric: 'rattle_ratio', marginGear: '3rd', slice: {} };
    this.study = null;
  }

  /** Opens a study and follows it until every member is done. */
  async open(id, { first = null } = {}) {
    this.abort?.abort();
    const abort = new AbortController();
    this.abort = abort;
    this.shownId = id;
    this.study = null;
    this.seen = null;
    this.root.replaceChildren(h('div', { class: 'result-header' }, h('h2', {}, 'Study ', h('code', {}, id)), h('p', { id: 'study-state' }, 'Loading…')));
    let study = first;
    let failures = 0;
    for (;;) {
      if (!study) {
        try {
          study = await api.study(id, { signal: abort.signal });
          failures = 0;
        } catch (err) {
          if (err.name === 'AbortError') return;
          if (err.status === 404 || ++failures > 8) {
            this.root.querySelector('#study-state').textContent = err.status === 404 ? 'No study has this id.' : `Cannot load the study: ${err.message}`;
            return;
          }
        }
      }
      if (study && abort.signal.aborted) return;
      if (study) this.show(study);
      if (study && FINAL.includes(study.status)) return;
      study = null;
      await new Promise((resolve) => setTimeout(resolve, 400 * (1 + 2 * failures)));
      if (abort.signal.aborted) return;
    }
  }

  /** Draws a study view: the frame when the study is new, the data when it has changed. */
  show(study) {
    const signature = JSON.stringify([study.status, study.members.map((m) => m.status)]);
    const fresh = !this.study || this.study.id !== study.id;
    if (!fresh && signature === this.signature) return;
    this.signature = signature;
    const now = performance.now();
    // time left from the rate seen here (a shared link opened late has its own clock)
    if (!this.seen) this.seen = { t: now, done: study.progress.done };
    this.study = study;
    if (fresh) {
      const gears = this.gearsOf(study);
      if (!gears.includes(this.sel.gear)) this.sel.gear = gears.includes('3rd') ? '3rd' : gears[0] ?? 'total';
      if (!gears.includes(this.sel.marginGear)) this.sel.marginGear = this.sel.gear === 'total' ? gears[0] : this.sel.gear;
      const list = this.sel.gear === 'total' ? TOTAL_METRICS : GEAR_METRICS;
      if (!list.some(([k]) => k === this.sel.metric)) this.sel.metric = list[0][0];
      this.frame();
    }
    this.update(now);
  }

  /** The gears of the study's gearbox (its base's pairs, and any a member reports). */
  gearsOf(study) {
    const m = study.members.find((x) => x.metrics)?.metrics;
    const have = new Set([...Object.keys(study.spec?.base?.gear_pairs ?? {}), ...Object.keys(m?.gears ?? {})]);
    return GEARS.filter((g) => have.has(g));
  }

  get key() {
    return `${this.sel.gear}.${this.sel.metric}`;
  }

  metricLabel() {
    const list = this.sel.gear === 'total' ? TOTAL_METRICS : GEAR_METRICS;
    const t = list.find(([k]) => k === this.sel.metric)?.[1] ?? this.sel.metric;
    return this.sel.gear === 'total' ? t : `${t}, ${this.sel.gear} gear`;
  }

  /** The header, controls and plot containers. */
  frame() {
    const s = this.study;
    const axes = s.summary.axes ?? [];
    const shareUrl = api.studyShareUrl(s.id);
    const status = h('span', { class: 'copy-status', role: 'status' });
    const gearSelect = h('select', { id: 'study-gear', onchange: (e) => {
      this.sel.gear = e.target.value;
      if (this.sel.gear !== 'total') this.sel.marginGear = this.sel.gear;
      const list = this.sel.gear === 'total' ? TOTAL_METRICS : GEAR_METRICS;
      if (!list.some(([k]) => k === this.sel.metric)) this.sel.metric = list[0][0];
      this.frame();
      this.update(performance.now());
      document.getElementById('study-gear')?.focus();
    } }, [...this.gearsOf(s), 'total'].map((g) => h('option', { value: g, selected: g === this.sel.gear }, g === 'total' ? 'all gears (total)' : `${g} gear`)));
    const metricSelect = h('select', { id: 'study-metric', onchange: (e) => { this.sel.metric = e.target.value; this.update(performance.now()); } },
      (this.sel.gear === 'total' ? TOTAL_METRICS : GEAR_METRICS).map(([k, t]) => h('option', { value: k, selected: k === this.sel.metric }, t)));
    // grids of more than two parameters: the map is a slice at chosen values of the rest
    const marginSelect = s.summary.kind === 'grid' ? [h('label', { for: 'study-margin-gear' }, 'Margin of the'), h('select', {
      id: 'study-margin-gear', onchange: (e) => { this.sel.marginGear = e.target.value; this.update(performance.now()); },
    }, this.gearsOf(s).map((g) => h('option', { value: g, selected: g === this.sel.marginGear }, `${g} gear`)))] : [];
    const sliceControls = s.summary.kind === 'grid' && axes.length > 2 ? axes.slice(2).map(([path, values], k) => h('label', {}, `${path} = `, h('select', {
      dataset: { slice: String(k + 2) },
      onchange: (e) => { this.sel.slice[k + 2] = Number(e.target.value); this.update(performance.now()); },
    }, values.map((v, i) => h('option', { value: String(i), selected: i === (this.sel.slice[k + 2] ?? 0) }, fmt(v, 6)))))) : [];
    this.plotsBox = h('div', { id: 'study-plots' });
    this.membersBox = h('div', { class: 'table-scroll' });
    this.root.replaceChildren(
      h('div', { class: 'result-header' },
        h('h2', {}, 'Study ', h('code', {}, s.id)),
        h('p', { id: 'study-state' }),
        h('button', { type: 'button', id: 'study-edit', onclick: () => this.hooks.onEdit(s.spec) }, 'Edit this study')),
      h('div', { class: 'study-progress' },
        h('label', { for: 'study-progress' }, 'Members done'),
        h('progress', { id: 'study-progress', max: String(s.progress.total), value: String(s.progress.done) }),
        h('span', { id: 'study-progress-text', 'aria-live': 'polite' }),
        h('span', { id: 'study-time-left', class: 'hint' }),
        h('button', { type: 'button', id: 'study-cancel', onclick: () => this.cancel() }, 'Cancel study')),
      h('div', { class: 'share-bar' }, h('div', { class: 'share-row' },
        h('label', { for: 'study-share-link' }, 'Share'),
        h('input', { id: 'study-share-link', type: 'text', readOnly: true, value: shareUrl, 'aria-label': 'Permanent link to this study', onfocus: (e) => e.target.select() }),
        h('button', { type: 'button', id: 'study-copy-link', onclick: async () => {
          try { await navigator.clipboard.writeText(shareUrl); } catch { /* not a secure context: the field is selected */ document.getElementById('study-share-link').select(); }
          status.textContent = 'Link copied.';
          setTimeout(() => (status.textContent = ''), 3000);
        } }, 'Copy link'), status,
        h('a', { class: 'button', href: `/api/v1/studies/${encodeURIComponent(s.id)}`, download: `rattle-study-${s.id}.json` }, 'Study JSON'))),
      h('div', { class: 'controls' },
        h('label', { for: 'study-gear' }, 'Gear'), gearSelect,
        h('label', { for: 'study-metric' }, 'Metric'), metricSelect,
        marginSelect,
        sliceControls),
      this.plotsBox,
      h('details', { class: 'card', open: s.progress.total <= 30, id: 'study-members-card' },
        h('summary', {}, h('strong', {}, `Members (${s.progress.total})`)),
        this.membersBox));
    this.plots = null;
  }

  /** Index of the member at positions `idx` (one per grid parameter), row-major. */
  memberAt(idx) {
    const axes = this.study.summary.axes;
    let k = 0;
    for (let p = 0; p < axes.length; p++) k = k * axes[p][1].length + idx[p];
    return k;
  }

  table(key) {
    const t = (this.study.summary.tables ?? {})[key];
    return Array.isArray(t?.[0]) ? t.flat() : t ?? [];
  }

  update(now) {
    const s = this.study;
    const { done, total } = s.progress;
    const state = this.root.querySelector('#study-state');
    state.textContent = [s.name && `“${s.name}”`, s.summary.kind === 'grid' ? `grid over ${s.summary.parameters.length} parameter${s.summary.parameters.length === 1 ? '' : 's'}` : `Monte Carlo, ${total} samples`, s.status].filter(Boolean).join(' · ');
    state.dataset.status = s.status;
    const bar = this.root.querySelector('#study-progress');
    bar.max = total;
    bar.value = done;
    this.root.querySelector('#study-progress-text').textContent = `${done} of ${total} members done (${s.status})`;
    const left = this.root.querySelector('#study-time-left');
    const seenDone = done - this.seen.done;
    if (FINAL.includes(s.status)) left.textContent = '';
    else if (seenDone > 0) left.textContent = `about ${duration(((now - this.seen.t) / 1000 / seenDone) * (total - done))} left`;
    else left.textContent = 'time left: once a member has finished';
    this.root.querySelector('#study-cancel').hidden = FINAL.includes(s.status);
    this.root.dataset.studyId = s.id;
    this.root.dataset.status = s.status;
    this.root.dataset.done = String(done);
    const focusId = document.activeElement?.id;
    const restore = document.activeElement?.closest?.('#study-plots a[data-index]');
    const restoreKey = restore && [restore.closest('table').id, restore.dataset.index];
    if (s.summary.kind === 'grid' && s.summary.axes.length >= 2) this.drawMap();
    else if (s.summary.kind === 'grid') this.drawLines();
    else this.drawScatter();
    if (restoreKey) this.root.querySelector(`#${restoreKey[0]} a[data-index="${restoreKey[1]}"]`)?.focus();
    else if (focusId && document.activeElement?.id !== focusId) document.getElementById(focusId)?.focus();
    this.drawMembers();
  }

  pick(index) {
    const m = this.study.members[index];
    if (m) this.hooks.openRun(m.simulation_id);
  }

  /** Two or more grid parameters: the simulated map and the margin map side by side. */
  drawMap() {
    const s = this.study;
    const [rows, cols] = s.summary.axes.map(([path, values]) => ({ path, values }));
    const values = this.table(this.key);
    const rattles = this.sel.gear === 'total' ? [] : this.table(`${this.sel.gear}.rattles`);
    const margins = s.summary.margins?.[this.sel.marginGear] ?? [];
    const idx = (i, j) => this.memberAt([i, j, ...s.summary.axes.slice(2).map((_, p) => this.sel.slice[p + 2] ?? 0)]);
    const pick = (k) => this.pick(k);
    const cell = (source, marked) => (i, j) => {
      const k = idx(i, j);
      const m = s.members[k];
      return { index: k, value: source[k], done: FINAL.includes(m.status), href: `/r/${encodeURIComponent(m.simulation_id)}`, marked: marked && rattles[k] === 1 };
    };
    // the same colours for both maps when they show the same quantity
    const same = this.sel.metric === 'rattle_ratio' && this.sel.gear === this.sel.marginGear;
    const scale = same ? colourScale(values, margins) : colourScale(values);
    const marginScale = same ? scale : colourScale(margins);
    const label = this.metricLabel();
    this.plotsBox.replaceChildren(h('div', { class: 'study-maps' },
      h('section', { class: 'card', 'aria-labelledby': 'h-study-map' },
        h('h3', { id: 'h-study-map' }, `Simulated: ${label}`),
        colourBar(scale, label),
        h('div', { class: 'table-scroll' }, gridMap({ id: 'study-map', caption: `${label} of each member, simulated; a cell opens its run`, rows, cols, cell: cell(values, true), scale, onPick: pick })),
        this.sel.gear === 'total' ? null : h('p', { class: 'hint' }, '● the gear rattles in this run. Cells fill in as members finish; click one (or Enter) to open its run.')),
      h('section', { class: 'card', 'aria-labelledby': 'h-study-margin' },
        h('h3', { id: 'h-study-margin' }, `Instant margin: rattle ratio, ${this.sel.marginGear} gear`),
        colourBar(marginScale, 'rattle ratio'),
        h('div', { class: 'table-scroll' }, gridMap({ id: 'study-margin-map', caption: `Rattle ratio of the ${this.sel.marginGear} gear without time integration; a cell opens its run`, rows, cols, cell: cell(margins, false), scale: marginScale, onPick: pick })),
        h('p', { class: 'hint' }, 'The wheel’s inertia torque at the largest input acceleration over its needle-bearing drag (above 1, rattle is expected), computed at submission without integrating: known at once for every member, equal to the runs’ rattle ratio.'))));
  }

  /** One grid parameter: the metric and the margin as lines over it. */
  drawLines() {
    const s = this.study;
    const [path, xs] = s.summary.axes[0];
    const order = xs.map((_, k) => k).sort((a, b) => xs[a] - xs[b]);
    const values = this.table(this.key);
    const margins = s.summary.margins?.[this.sel.marginGear] ?? [];
    if (!this.plots || this.plots.kind !== 'lines') {
      const a = h('div', { id: 'study-line' }), b = h('div', { id: 'study-margin-line' });
      this.plotsBox.replaceChildren(h('div', { class: 'study-maps' },
        h('section', { class: 'card', 'aria-labelledby': 'h-study-line' }, h('h3', { id: 'h-study-line' }), a),
        h('section', { class: 'card', 'aria-labelledby': 'h-study-margin' }, h('h3', { id: 'h-study-margin' }), b,
          h('p', { class: 'hint' }, 'Computed at submission without time integration.'))));
      this.plots = { kind: 'lines', a: new PointPlot(a, { xLabel: path, yLabel: 'metric', lines: true, onPick: (k) => this.pick(k) }), b: new PointPlot(b, { xLabel: path, yLabel: 'rattle ratio', lines: true, onPick: (k) => this.pick(k) }) };
    }
    const label = this.metricLabel();
    this.plotsBox.querySelector('#h-study-line').textContent = `Simulated: ${label}`;
    this.plotsBox.querySelector('#h-study-margin').textContent = `Instant margin: rattle ratio, ${this.sel.marginGear} gear`;
    this.plots.a.yLabel = label;
    this.plots.a.setData(order.map((k) => xs[k]), order, [{ label, values: order.map((k) => values[k] ?? null) }]);
    this.plots.b.setData(order.map((k) => xs[k]), order, [{ label: 'rattle ratio (instant)', values: order.map((k) => margins[k] ?? null), stroke: '#D55E00' }]);
  }

  /** Monte Carlo: the metric against each parameter, its histogram and statistics. */
  drawScatter() {
    const s = this.study;
    const paths = s.summary.parameters;
    const key = this.key;
    const label = this.metricLabel();
    if (!this.plots || this.plots.kind !== 'scatter') {
      const hist = h('div', { id: 'study-histogram' });
      this.statsBox = h('div', { id: 'study-statistics' });
      const boxes = paths.map((_, i) => h('div', { id: `study-scatter-${i}`, dataset: { path: paths[i] } }));
      this.plotsBox.replaceChildren(
        h('div', { class: 'study-maps' },
          h('section', { class: 'card', 'aria-labelledby': 'h-study-hist' }, h('h3', { id: 'h-study-hist' }), hist),
          h('section', { class: 'card', 'aria-labelledby': 'h-study-stats' }, h('h3', { id: 'h-study-stats' }, 'Statistics (the model’s, over the members done)'), this.statsBox)),
        h('section', { class: 'card', 'aria-labelledby': 'h-study-scatter' },
          h('h3', { id: 'h-study-scatter' }, 'Scatter: the metric against each parameter (click a point to open its run)'),
          h('div', { class: 'study-scatters' }, boxes)));
      this.plots = {
        kind: 'scatter',
        hist: new Histogram(hist, { xLabel: label }),
        scatters: boxes.map((b, i) => new PointPlot(b, { xLabel: paths[i], yLabel: label, onPick: (k) => this.pick(k), height: 230 })),
      };
    }
    this.plotsBox.querySelector('#h-study-hist').textContent = `Histogram: ${label}`;
    const values = s.members.map((m) => memberMetric(m.metrics, key));
    const stats = s.summary.statistics?.[key];
    this.plots.hist.xLabel = label;
    this.plots.hist.setData(values, stats);
    paths.forEach((path, i) => {
      const xs = s.members.map((m) => m.parameters[path]);
      const order = xs.map((_, k) => k).sort((a, b) => xs[a] - xs[b]);
      const p = this.plots.scatters[i];
      p.yLabel = label;
      p.setData(order.map((k) => xs[k]), order, [{ label, values: order.map((k) => values[k]) }]);
    });
    const prob = s.summary.rattle_probability ?? {};
    this.statsBox.replaceChildren(
      stats ? h('table', { class: 'data-table compact', id: 'study-stats-table' },
        h('caption', { class: 'sr-only' }, `Statistics of ${label}`),
        h('tbody', {},
          [['members with a value', stats.count], ['mean', stats.mean], ['standard deviation', stats.sd], ['5th percentile', stats.p5], ['median', stats.p50], ['95th percentile', stats.p95]]
            .map(([t, v]) => h('tr', {}, h('th', { scope: 'row' }, t), h('td', { class: 'num' }, fmt(v, 4)))),
          paths.map((p) => h('tr', { dataset: { sensitivity: p } }, h('th', { scope: 'row' }, 'rank correlation with ', h('code', {}, p)), h('td', { class: 'num' }, fmt(stats.sensitivity?.[p], 3))))))
        : h('p', { class: 'not-available' }, 'No member done yet.'),
      Object.keys(prob).length ? h('table', { class: 'data-table compact', id: 'study-rattle-probability' },
        h('caption', {}, 'Probability that each gear rattles'),
        h('tbody', {}, Object.entries(prob).map(([g, v]) => h('tr', {}, h('th', { scope: 'row' }, g), h('td', { class: 'num' }, `${fmt(100 * v, 3)} %`))))) : null);
  }

  drawMembers() {
    const s = this.study;
    const paths = s.summary.parameters;
    const key = this.key;
    const grid = s.summary.kind === 'grid';
    const values = grid ? this.table(key) : null;
    this.membersBox.replaceChildren(h('table', { class: 'data-table compact', id: 'study-members' },
      h('caption', { class: 'sr-only' }, 'The members of the study, each a run'),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, '#'),
        paths.map((p) => h('th', { scope: 'col' }, h('code', {}, p))),
        h('th', { scope: 'col' }, 'Status'),
        h('th', { scope: 'col' }, this.metricLabel()),
        h('th', { scope: 'col' }, 'Run'))),
      h('tbody', {}, s.members.map((m, k) => h('tr', { dataset: { index: String(k) } },
        h('td', { class: 'num' }, String(k + 1)),
        paths.map((p) => h('td', { class: 'num' }, fmt(m.parameters[p], 5))),
        h('td', { class: `status-${m.status}` }, m.status),
        h('td', { class: 'num' }, fmt(grid ? values[k] : memberMetric(m.metrics, key), 4)),
        h('td', {}, h('a', {
          href: `/r/${encodeURIComponent(m.simulation_id)}`,
          onclick: (e) => { if (e.ctrlKey || e.metaKey || e.shiftKey) return; e.preventDefault(); this.pick(k); },
        }, m.simulation_id)))))));
  }

  async cancel() {
    const btn = this.root.querySelector('#study-cancel');
    btn.disabled = true;
    try {
      this.show(await api.cancelStudy(this.study.id));
      announce('Study cancelled');
    } catch (err) {
      this.root.querySelector('#study-time-left').textContent = `cannot cancel: ${err.message}`;
      btn.disabled = false;
    }
  }
}
