// The configuration form: the parameters engineers change most as labelled inputs with
// units, bound by field path to one configuration object (the same JSON the API takes),
// and the API's validation problems shown next to the field they name.

import { h, fmt } from './dom.js';
import { getPath, setPath, normalisePath, parentPath, parsePath, formatPath, pathId } from './paths.js';
import { waltherViscosity, plainMessage } from './explain.js';

export const GEARS = ['1st', '2nd', '3rd', '4th', '5th', '6th', 'reverse'];

/** Viscosity-temperature line offered when switching from a fixed viscosity: a 75W-80 gear
 * oil roughly matching the reference's 0.05122 Pa s at 39.4 C. */
const DEFAULT_VT = {
  points: [
    { temperature_c: 40, kinematic_viscosity_cst: 58 },
    { temperature_c: 100, kinematic_viscosity_cst: 9.6 },
  ],
  density_kg_m3: 870,
  oil_temperature_c: 40,
};

const PAIR_COLUMNS = [
  { key: 'backlash_um', label: 'Backlash', unit: 'µm' },
  { key: 'needle_bearing.shaft_radius_mm', label: 'Needle bearing shaft radius', short: 'Needle r', unit: 'mm' },
  { key: 'needle_bearing.length_mm', label: 'Needle bearing length', short: 'Needle length', unit: 'mm' },
  { key: 'needle_bearing.radial_clearance_um', label: 'Needle bearing radial clearance', short: 'Needle clearance', unit: 'µm' },
  { key: 'wheel_inertia_kg_m2', label: 'Wheel inertia', unit: 'kg·m²' },
];

const BEARING_COLUMNS = [
  { key: 'x.clearance_um', label: 'x clearance', unit: 'µm' },
  { key: 'y.clearance_um', label: 'y clearance', unit: 'µm' },
  { key: 'x.stiffness', label: 'x stiffness', unit: 'N/mⁿ' },
  { key: 'y.stiffness', label: 'y stiffness', unit: 'N/mⁿ' },
];

/**
 * Reads a number as typed. Accepted: `12`, `-5`, `0.05`, `.5`, `1e-6`, a leading `+`, the
 * minus sign `−`. Refused, with the reason: an empty field, and a decimal comma: "1,5" could be
 * 1.5 (a decimal comma) or 15 (a thousands separator, "1,500"), so the page does not guess and
 * asks for a point. Returns {value} or {error}.
 */
export function parseNumber(text) {
  const t = String(text ?? '').trim().replace(/\u2212/g, '-');
  if (t === '') return { error: 'enter a number: the field is empty' };
  if (/^[+-]?\d*,\d+$/.test(t) || /^[+-]?\d{1,3}(,\d{3})+(\.\d*)?$/.test(t)) {
    return { error: `“${text.trim()}” has a comma: write decimals with a point (${t.replace(',', '.')}) and no thousands separators` };
  }
  if (!/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(t)) return { error: `“${text.trim()}” is not a number` };
  const value = Number(t);
  if (!Number.isFinite(value)) return { error: `“${text.trim()}” is out of range` };
  return { value };
}

/**
 * The limits of every numeric field, from the service's own OpenAPI document (the
 * `GearboxConfig` schema, written from the range table validation checks against,
 * model/src/ranges.rs), so that the form's limits are the server's: field path with `[]` for
 * a list index -> {min, max, minExclusive}. Fetched once per page; empty when the document
 * cannot be had (the server still validates every submission).
 */
let limitsOnce = null;
function loadLimits() {
  limitsOnce ??= fetch('/api/openapi.json')
    .then((r) => (r.ok ? r.json() : null))
    .then((doc) => schemaLimits(doc?.components?.schemas?.GearboxConfig))
    .catch(() => new Map());
  return limitsOnce;
}

/** The limits of a JSON schema's numbers by field path (arrays' items under `[]`). */
function schemaLimits(schema, path = '', out = new Map()) {
  if (!schema) return out;
  for (const [key, child] of Object.entries(schema.properties ?? {})) {
    schemaLimits(child, path ? `${path}.${key}` : key, out);
  }
  if (schema.items) schemaLimits(schema.items, `${path}[]`, out);
  // A field of several forms (the lubricant, the excitation): the limits of each form's fields.
  for (const form of schema.oneOf ?? []) schemaLimits(form, path, out);
  const low = schema.minimum ?? schema.exclusiveMinimum;
  if ((schema.type === 'number' || schema.type === 'integer') && (low != null || schema.maximum != null)) {
    out.set(path, { min: low, max: schema.maximum, minExclusive: schema.exclusiveMinimum != null });
  }
  return out;
}

/** Plain names of fields the form has no input for, by their last key. */
const FIELD_NAMES = {
  reference_film_um: 'the reference film thickness of this pair for the linearised modes',
  reference_coast_film_um: 'the coast-flank reference film of this pair for the linearised modes',
  centre_distance_mm: 'the centre distance of this pair',
  pinion_clocking_deg: 'the clocking of this pair\'s pinion teeth',
};

/** "backlash_um" -> "backlash": a field's key as a message would mention it. */
const spokenKey = (key) => String(key).replace(/_(um|mm|m|s|hz|deg|rpm|pa_s|cst|c|kg_m2|kg_m3|n_m)$/, '').replace(/_/g, ' ');

export class ConfigForm {
  /**
   * @param {HTMLElement} root where the form is drawn
   * @param {{onChange: (config: object) => void}} options called after every edit
   */
  constructor(root, { onChange }) {
    this.root = root;
    this.onChange = onChange;
    this.config = null;
    /** normalised path -> {input, error} */
    this.fields = new Map();
    /** normalised path -> error element of a group (fieldset or table) */
    this.groups = new Map();
    /** normalised path -> the problem of what is typed there (not a number) */
    this.local = new Map();
    this.stash = {};
    /** field path (`[]` for an index) -> {min, max, minExclusive}, once loaded */
    this.limits = new Map();
    loadLimits().then((limits) => {
      this.limits = limits;
      if (this.config && limits.size) this.render();
    });
  }

  /** Draws the form for a configuration (the object is edited in place). */
  setConfig(config) {
    this.config = config;
    this.render();
  }

  render() {
    const focusedPath = document.activeElement?.dataset?.path;
    this.fields.clear();
    this.groups.clear();
    this.local.clear();
    const c = this.config;
    this.root.replaceChildren(
      h('div', { class: 'form-grid' },
        this.runSection(c),
        this.lubricantSection(c),
        this.excitationSection(c),
        this.pairsSection(c),
        this.bearingsSection(c),
      ),
    );
    if (focusedPath) this.root.querySelector(`[data-path="${CSS.escape(focusedPath)}"]`)?.focus();
  }

  // ---- sections ---------------------------------------------------------------------

  runSection(c) {
    return this.group('simulation', 'Run', [
      h('div', { class: 'field text' },
        h('label', { for: 'f-name' }, 'Name'),
        h('input', {
          id: 'f-name', type: 'text', value: c.name ?? '', dataset: { path: 'name' },
          oninput: (e) => { c.name = e.target.value; this.changed(); },
        })),
      this.numberField('simulation.duration_s', 'Run length (duration)', 's'),
      this.numberField('simulation.discard_s', 'Discarded start-up', 's'),
      this.numberField('simulation.sample_rate_hz', 'Output sample rate', 'Hz'),
      this.numberField('simulation.step_s', 'Largest time step', 's'),
    ]);
  }

  lubricantSection(c) {
    const lub = c.lubricant ?? (c.lubricant = {});
    const vt = lub.viscosity_temperature != null;
    const mode = (value, text) => h('label', { class: 'radio' },
      h('input', {
        type: 'radio', name: 'lub-mode', value, checked: (value === 'vt') === vt,
        dataset: { path: `lubricant#${value}` },
        onchange: () => this.setLubricantMode(value),
      }), text);
    const fields = vt
      ? [
        this.numberField('lubricant.viscosity_temperature.oil_temperature_c', 'Oil temperature', '°C'),
        (this.viscosityOut = h('p', { class: 'derived', id: 'oil-viscosity', 'aria-live': 'polite' })),
        this.numberField('lubricant.viscosity_temperature.points[0].temperature_c', 'Point 1 temperature', '°C'),
        this.numberField('lubricant.viscosity_temperature.points[0].kinematic_viscosity_cst', 'Point 1 kinematic viscosity', 'cSt'),
        this.numberField('lubricant.viscosity_temperature.points[1].temperature_c', 'Point 2 temperature', '°C'),
        this.numberField('lubricant.viscosity_temperature.points[1].kinematic_viscosity_cst', 'Point 2 kinematic viscosity', 'cSt'),
        this.numberField('lubricant.viscosity_temperature.density_kg_m3', 'Density', 'kg/m³'),
      ]
      : [this.numberField('lubricant.viscosity_pa_s', 'Dynamic viscosity η₀', 'Pa·s')];
    if (!vt) this.viscosityOut = null;
    this.showViscosity();
    return this.group('lubricant', 'Lubricant', [
      h('div', { class: 'radios', role: 'radiogroup', 'aria-label': 'Viscosity given as' },
        mode('direct', 'Viscosity'), mode('vt', 'Oil temperature + viscosity line')),
      ...fields,
    ]);
  }

  /** The viscosity the oil temperature gives, by the model's Walther line, next to it. */
  showViscosity() {
    const out = this.viscosityOut;
    if (!out) return;
    const vt = this.config.lubricant?.viscosity_temperature;
    const v = waltherViscosity(vt);
    if (!v) {
      out.textContent = 'Viscosity at the oil temperature: give every number of the line to see it.';
      delete out.dataset.etaPaS;
      return;
    }
    out.dataset.etaPaS = String(v.eta_pa_s);
    out.replaceChildren('At ', fmt(vt.oil_temperature_c), ' °C the oil has ',
      h('strong', {}, 'η₀ = ', fmt(v.eta_pa_s), ' Pa·s'), ` (ν = ${fmt(v.nu_cst)} cSt): the Walther (ASTM D341) line through the two points below, as the model computes it.`);
  }

  setLubricantMode(mode) {
    const lub = this.config.lubricant;
    if (mode === 'vt' && lub.viscosity_temperature == null) {
      this.stash.viscosity_pa_s = lub.viscosity_pa_s;
      delete lub.viscosity_pa_s;
      lub.viscosity_temperature = this.stash.viscosity_temperature ?? structuredClone(DEFAULT_VT);
    } else if (mode === 'direct' && lub.viscosity_temperature != null) {
      this.stash.viscosity_temperature = lub.viscosity_temperature;
      delete lub.viscosity_temperature;
      lub.viscosity_pa_s = this.stash.viscosity_pa_s ?? 0.05122;
    }
    this.render();
    this.changed();
  }

  excitationSection(c) {
    const ex = c.excitation ?? {};
    if (ex.kind !== 'fourier') {
      return this.group('excitation', 'Excitation', [
        h('p', { class: 'note' }, `A "${ex.kind}" excitation: edit it in the JSON editor below.`),
      ]);
    }
    const orders = ex.orders ?? (ex.orders = []);
    const rows = orders.map((o, i) => h('tr', {},
      h('th', { scope: 'row' }, `#${i + 1}`),
      this.numberCell(`excitation.orders[${i}].order`, `Order #${i + 1}`, '', { step: 0.5 }),
      this.numberCell(`excitation.orders[${i}].amplitude_rpm`, `Order #${i + 1} amplitude`, 'rpm'),
      this.numberCell(`excitation.orders[${i}].phase_deg`, `Order #${i + 1} phase`, '°'),
      h('td', {}, h('button', {
        type: 'button', class: 'small', 'aria-label': `Remove order #${i + 1}`, title: `Remove order #${i + 1}`,
        onclick: () => { orders.splice(i, 1); this.render(); this.changed(); this.root.querySelector('#add-order')?.focus(); },
      }, '✕')),
    ));
    return this.group('excitation', 'Excitation (input-shaft speed)', [
      this.numberField('excitation.mean_speed_rpm', 'Idle speed (mean)', 'rpm'),
      h('div', { class: 'table-scroll' }, h('table', { class: 'grid-table orders', 'aria-label': 'Engine orders of the speed fluctuation' },
        h('thead', {}, h('tr', {},
          h('th', { scope: 'col' }, h('span', { class: 'sr-only' }, 'Row')),
          h('th', { scope: 'col' }, 'Engine order'),
          h('th', { scope: 'col' }, 'Amplitude ', h('span', { class: 'unit' }, 'rpm')),
          h('th', { scope: 'col' }, 'Phase ', h('span', { class: 'unit' }, '°')),
          h('th', { scope: 'col' }, h('span', { class: 'sr-only' }, 'Actions')))),
        h('tbody', {}, rows))),
      this.groupError('excitation.orders'),
      h('button', {
        type: 'button', id: 'add-order', class: 'small',
        onclick: () => {
          const last = orders[orders.length - 1];
          orders.push({ order: last ? last.order + 2 : 2, amplitude_rpm: 1, phase_deg: 0 });
          this.render();
          this.changed();
          this.root.querySelector(`[data-path="excitation.orders[${orders.length - 1}].order"]`)?.focus();
        },
      }, 'Add order'),
    ]);
  }

  pairsSection(c) {
    const rows = GEARS.filter((g) => c.gear_pairs?.[g]).map((g) => h('tr', { dataset: { gear: g } },
      h('th', { scope: 'row' }, g),
      PAIR_COLUMNS.map((col) => this.numberCell(`gear_pairs.${g}.${col.key}`, `${g} ${col.label}`, col.unit, col)),
    ));
    return this.group('gear_pairs', 'Gear pairs: backlash and needle-bearing drag', [
      h('div', { class: 'table-scroll' },
        h('table', { class: 'grid-table' },
          h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Pair'),
            PAIR_COLUMNS.map((col) => h('th', { scope: 'col', title: col.label },
              col.short ?? col.label, ' ', h('span', { class: 'unit' }, col.unit))))),
          h('tbody', {}, rows))),
    ], true);
  }

  bearingsSection(c) {
    const rows = [];
    for (const shaft of ['shaft_1', 'shaft_2']) {
      (c.output_shafts?.[shaft]?.bearings ?? []).forEach((b, i) => {
        const base = `output_shafts.${shaft}.bearings[${i}]`;
        const name = `${shaft.replace('_', ' ')} bearing ${b.name ?? i + 1}`;
        rows.push(h('tr', {},
          h('th', { scope: 'row' }, name),
          BEARING_COLUMNS.map((col) => this.numberCell(`${base}.${col.key}`, `${name} ${col.label}`, col.unit, col)),
        ));
      });
    }
    return this.group('output_shafts', 'Output-shaft rolling bearings', [
      h('p', { class: 'note' }, 'Clearance per axis; a negative clearance is a preload.'),
      h('div', { class: 'table-scroll' },
        h('table', { class: 'grid-table' },
          h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Bearing'),
            BEARING_COLUMNS.map((col) => h('th', { scope: 'col' }, col.label, ' ', h('span', { class: 'unit' }, col.unit))))),
          h('tbody', {}, rows))),
    ], true);
  }

  // ---- building blocks --------------------------------------------------------------

  group(path, title, children, wide = false) {
    return h('fieldset', { class: wide ? 'group wide' : 'group', dataset: { group: path } },
      h('legend', {}, title),
      children,
      this.groupError(path));
  }

  groupError(path) {
    const el = h('div', { class: 'field-error group-error', role: 'alert', hidden: true, id: `${pathId(path)}-err` });
    this.groups.set(normalisePath(path), el);
    return el;
  }

  numberInput(path, label, opts = {}) {
    const id = pathId(path);
    const key = normalisePath(path);
    const value = getPath(this.config, path);
    const error = h('p', { class: 'field-error', id: `${id}-err`, role: 'alert', hidden: true });
    // a text input: a number input hides what was typed when it is not a number ("1,5"
    // reads as ''), so the page could not say what is wrong with it
    const input = h('input', {
      id, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: false,
      value: value == null ? '' : String(value),
      dataset: { path: key },
      'aria-describedby': `${id}-err`,
      'aria-label': opts.ariaLabel ?? null,
      oninput: (e) => {
        const read = parseNumber(e.target.value);
        this.clearFieldError(path);
        if (read.error) {
          // the configuration keeps its last number: nothing that is not a number is sent
          this.local.set(key, read.error);
          return;
        }
        this.local.delete(key);
        setPath(this.config, path, read.value);
        this.showViscosity();
        this.changed();
      },
      onchange: () => {
        const problem = this.local.get(key);
        if (problem) this.markField(key, problem);
      },
    });
    const limit = this.limits.get(String(path).replace(/\[\d+\]/g, '[]'));
    if (limit) {
      // a text input has no min/max of its own: the server's limits, for tools and tests
      if (limit.min != null) input.dataset.min = String(limit.min);
      if (limit.max != null) input.dataset.max = String(limit.max);
      if (limit.minExclusive) input.dataset.minExclusive = 'true';
    }
    this.fields.set(key, { input, error, label: opts.ariaLabel ?? label });
    return { input, error };
  }

  /**
   * The fields whose text is not a number, as problems {field, message} named by their label;
   * each is shown at its field. Empty when every field holds a number.
   */
  localProblems() {
    return [...this.local].map(([field, message]) => ({ field, message, label: this.fields.get(field)?.label ?? field }));
  }

  markField(key, message) {
    const f = this.fields.get(key);
    if (!f) return null;
    f.error.hidden = false;
    f.error.textContent = f.error.textContent ? `${f.error.textContent}; ${message}` : message;
    f.input.setAttribute('aria-invalid', 'true');
    return f.input;
  }

  numberField(path, label, unit, opts = {}) {
    const { input, error } = this.numberInput(path, label, opts);
    this.fields.get(normalisePath(path)).label = unit ? `${label} (${unit})` : label;
    return h('div', { class: 'field' },
      h('label', { for: input.id }, label, unit ? h('span', { class: 'unit' }, ` (${unit})`) : null),
      input,
      error);
  }

  numberCell(path, label, unit, opts = {}) {
    const { input, error } = this.numberInput(path, label, { ...opts, ariaLabel: unit ? `${label} (${unit})` : label });
    return h('td', {}, input, error);
  }

  changed() {
    this.onChange?.(this.config);
  }

  // ---- validation problems ------------------------------------------------------------

  clearFieldError(path) {
    const f = this.fields.get(normalisePath(path));
    if (f) {
      f.error.hidden = true;
      f.error.textContent = '';
      f.input.removeAttribute('aria-invalid');
    }
  }

  clearErrors() {
    for (const { input, error } of this.fields.values()) {
      error.hidden = true;
      error.textContent = '';
      input.removeAttribute('aria-invalid');
    }
    for (const el of this.groups.values()) {
      el.hidden = true;
      el.replaceChildren();
    }
  }

  /**
   * Shows each problem next to the input of its field, or else in the smallest enclosing
   * group that is on the form, in plain words. Returns every problem as {field, message,
   * label, placed, note}: `label` the field's label when it has an input, `note` why a field
   * that is not on the form has a problem; and the first element shown, to focus.
   */
  showErrors(errors) {
    this.clearErrors();
    const list = [];
    let first = null;
    const withInput = new Set(errors.map((e) => normalisePath(e.field)).filter((p) => this.fields.has(p)));
    for (const e of errors) {
      const path = normalisePath(e.field);
      const message = plainMessage(e.message);
      const f = path ? this.fields.get(path) : null;
      if (f) {
        const marked = this.markField(path, message);
        first ??= marked;
        list.push({ field: path, message, label: f.label, placed: 'input' });
        continue;
      }
      const note = this.noteFor(path, message, withInput);
      let p = path;
      let g = null;
      while (p && !(g = this.groups.get(p))) p = parentPath(p);
      if (g) {
        const rest = formatPath(parsePath(path).slice(parsePath(p).length));
        g.hidden = false;
        g.append(h('p', {}, rest ? h('code', {}, rest) : null, rest ? ': ' : null, message, note ? ` (${note})` : null));
        first ??= g;
      }
      list.push({ field: path, message, label: null, placed: g ? 'group' : null, note });
    }
    return { list, first };
  }

  /**
   * Why a field that has no input has a problem: what it is, that it is set in the JSON
   * editor, and, when its message names a field of the same group that has a problem too
   * (a reference film "must be less than the backlash" when the backlash is negative), that
   * correcting that field clears it.
   */
  noteFor(path, message, withInput) {
    const parts = parsePath(path);
    const key = parts[parts.length - 1];
    const what = FIELD_NAMES[key];
    const parent = parentPath(path);
    const cause = [...withInput].find((p) => parentPath(p) === parent && p !== path && message.includes(spokenKey(parsePath(p).pop())));
    const bits = [];
    if (path) bits.push(`${what ?? 'a setting'}, not on the form: it is set in the JSON editor below`);
    if (cause) bits.push(`it follows from the problem of “${this.fields.get(cause).label}”: correcting that clears it`);
    return bits.join('; ');
  }
}
