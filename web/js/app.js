// The page: four views (Configure, Study, Runs, Result) as keyboard-navigable tabs, the run
// status bar, and routing (`/` configures, `/r/{id}` opens a result by its share link,
// `/s/{id}` a study).

import * as api from './api.js';
import { h, fmt, download, announce, holdLazyLoads, afterNextPaint } from './dom.js';
import { ConfigForm } from './form.js';
import { ResultView, modesTable } from './results.js';
import { renderShareBar } from './share.js';
import { estimateRun, formatBytes, formatSeconds, plainMessage, unitsText } from './explain.js';
import { StudyBuilder, StudyView } from './study.js';

const $ = (id) => document.getElementById(id);

const state = {
  reference: null,
  config: null,
  jsonDirty: false,
  watching: null, // {id, abort}
  shownId: null,
  submitting: false,
};

// ---- what this browser remembers ----------------------------------------------------------
//
// sessionStorage (this tab, survives a reload): the form's configuration as edited, so a
// reload during a run keeps the edits. localStorage (this browser): the ids of the runs it
// submitted, so that it, and only it (or whoever holds a token), is offered to cancel them.

const DRAFT_KEY = 'rattle.draft';
const WATCH_KEY = 'rattle.watching';
const MINE_KEY = 'rattle.submitted';

function store(kind, key, value) {
  try {
    if (value == null) kind.removeItem(key);
    else kind.setItem(key, JSON.stringify(value));
  } catch {
    // storage full or refused: the page works without it
  }
}

function stored(kind, key) {
  try {
    return JSON.parse(kind.getItem(key) ?? 'null');
  } catch {
    return null;
  }
}

const saveDraft = () => store(sessionStorage, DRAFT_KEY, state.config);

function submittedHere(id) {
  return (stored(localStorage, MINE_KEY) ?? []).includes(id);
}

function rememberSubmitted(id) {
  const ids = (stored(localStorage, MINE_KEY) ?? []).filter((x) => x !== id);
  ids.unshift(id);
  store(localStorage, MINE_KEY, ids.slice(0, 200));
}

/** Whether this page may offer to cancel a run: it submitted it, or it holds a token. */
const mayCancel = (id) => submittedHere(id) || !!api.token();

let form, resultView, studyBuilder, studyView;

// ---- tabs -------------------------------------------------------------------------------

const TABS = ['configure', 'study', 'runs', 'result'];

function selectTab(name, { focus = false } = {}) {
  for (const t of TABS) {
    const tab = $(`tab-${t}`), panel = $(`panel-${t}`);
    const on = t === name;
    tab.setAttribute('aria-selected', String(on));
    tab.tabIndex = on ? 0 : -1;
    panel.hidden = !on;
  }
  if (focus) $(`tab-${name}`).focus();
  if (name === 'runs') refreshRuns();
}

function setupTabs() {
  for (const t of TABS) {
    const tab = $(`tab-${t}`);
    tab.addEventListener('click', () => {
      selectTab(t);
      if (t === 'configure' && location.pathname !== '/') history.pushState({}, '', '/');
      if (t === 'study') {
        const path = studyView.shownId ? `/s/${encodeURIComponent(studyView.shownId)}` : '/';
        if (location.pathname !== path) history.pushState({}, '', path);
      }
      if (t === 'result' && state.shownId && location.pathname !== `/r/${state.shownId}`) history.pushState({}, '', `/r/${state.shownId}`);
    });
    tab.addEventListener('keydown', (e) => {
      const i = TABS.indexOf(t);
      const next = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: TABS.length - 1 }[e.key];
      if (next === undefined) return;
      e.preventDefault();
      const name = TABS[(next + TABS.length) % TABS.length];
      $(`tab-${name}`).click();
      $(`tab-${name}`).focus();
    });
  }
}

// ---- configuration ----------------------------------------------------------------------

function updateJson() {
  saveDraft();
  showEstimate();
  if (state.jsonDirty) return;
  $('json-editor').value = JSON.stringify(state.config, null, 2);
}

/** The estimate of run time and result size for the configuration in the form. */
function showEstimate() {
  const out = $('run-estimate');
  const e = estimateRun(state.config);
  if (!e) {
    out.textContent = 'Estimate: give the run length, the discarded start-up and the sample rate.';
    return;
  }
  out.dataset.seconds = String(e.seconds);
  out.dataset.bytes = String(e.fileBytes);
  out.textContent = `Estimate: about ${formatSeconds(e.seconds)} of computing (up to ${formatSeconds(e.secondsBusy)} on a busy server, plus any queue), `
    + `${e.samples.toLocaleString('en')} samples per channel, ${formatBytes(e.fileBytes)} of result files and a ${formatBytes(e.summaryBytes)} summary.`;
}

function setConfig(config) {
  state.config = config;
  state.jsonDirty = false;
  $('json-status').textContent = '';
  form.setConfig(config);
  updateJson();
  clearProblems();
  studyBuilder?.render();
}

/** Applies the JSON editor's text to the form; returns false when it does not parse. */
function applyJson() {
  const text = $('json-editor').value;
  try {
    const config = JSON.parse(text);
    if (!config || typeof config !== 'object' || Array.isArray(config)) throw new Error('the configuration must be a JSON object');
    setConfig(config);
    $('json-status').textContent = 'Applied to the form.';
    return true;
  } catch (err) {
    $('json-status').textContent = `Not applied: ${err.message}`;
    $('json-editor').setAttribute('aria-invalid', 'true');
    return false;
  }
}

function clearProblems() {
  form.clearErrors();
  const box = $('general-errors');
  box.hidden = true;
  box.replaceChildren();
}

/**
 * Shows validation problems (the API's, or the page's own for fields that do not hold a
 * number): each at its field, and all of them in the summary on top, each named by its
 * field's label and linked to it; a problem of a field that is not on the form says what the
 * field is and, when it follows from another problem, which.
 */
function showProblems(errors, title) {
  const { list, first } = form.showErrors(errors);
  const box = $('general-errors');
  const item = (e) => {
    if (e.label) {
      return h('li', {}, h('a', {
        href: `#${CSS.escape(form.fields.get(e.field).input.id)}`,
        onclick: (ev) => { ev.preventDefault(); form.fields.get(e.field)?.input.focus(); },
      }, e.label), `: ${e.message}`);
    }
    return h('li', {}, e.field ? h('code', {}, e.field) : 'The configuration', `: ${e.message}`, e.note ? h('span', { class: 'note-inline' }, ` (${e.note})`) : null);
  };
  const n = list.length;
  box.replaceChildren(
    h('p', {}, title ?? `The configuration has ${n} problem${n === 1 ? '' : 's'}; nothing was sent to run.`),
    n ? h('ul', {}, list.map(item)) : null,
  );
  box.hidden = false;
  (first ?? box).scrollIntoView({ block: 'center' });
  first?.focus?.();
}

function setupConfigure() {
  form = new ConfigForm($('config-form'), {
    onChange: () => {
      updateJson();
      if (state.jsonDirty) $('json-status').textContent = 'The JSON editor has edits not applied; the form changes are not shown in it.';
      studyBuilder?.updateCount();
    },
  });
  $('config-form').addEventListener('submit', (e) => { e.preventDefault(); runSimulation(); });
  $('run-button').addEventListener('click', () => runSimulation());
  $('modal-button').addEventListener('click', () => computeModes());
  $('reset-reference').addEventListener('click', () => {
    if (state.reference) setConfig(structuredClone(state.reference));
    announce('Reference gearbox loaded');
  });
  const editor = $('json-editor');
  editor.addEventListener('input', () => {
    state.jsonDirty = true;
    editor.removeAttribute('aria-invalid');
    $('json-status').textContent = 'Edited: apply to use it.';
  });
  $('json-apply').addEventListener('click', () => applyJson());
  $('json-export').addEventListener('click', () => {
    if (state.jsonDirty && !applyJson()) return;
    const name = (state.config.name || 'rattle-config').replace(/[^A-Za-z0-9._-]+/g, '-').slice(0, 60);
    download(`${name}.json`, JSON.stringify(state.config, null, 2) + '\n');
  });
  $('json-import').addEventListener('click', () => $('json-file').click());
  $('json-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    editor.value = await file.text();
    state.jsonDirty = true;
    if (applyJson()) $('json-status').textContent = `Imported ${file.name}.`;
    e.target.value = '';
  });
}

async function loadReference() {
  try {
    state.reference = await api.referenceConfig();
    // the edits of this tab survive a reload
    const draft = stored(sessionStorage, DRAFT_KEY);
    setConfig(draft && typeof draft === 'object' ? draft : structuredClone(state.reference));
  } catch (err) {
    $('config-form').replaceChildren(h('p', { class: 'error' }, `Cannot load the reference gearbox: ${err.message}`));
  }
}

// ---- running ----------------------------------------------------------------------------

/** Submits the configuration in the form: one job per click (the button waits for the answer). */
async function runSimulation() {
  if (state.submitting) return;
  if (state.jsonDirty && !applyJson()) {
    showProblems([], 'The JSON editor does not hold valid JSON; fix it or reset to the reference.');
    return;
  }
  clearProblems();
  const local = form.localProblems();
  if (local.length) {
    showProblems(local);
    return;
  }
  const status = $('submit-status');
  const button = $('run-button');
  state.submitting = true;
  button.disabled = true;
  status.textContent = 'Submitting…';
  let job;
  try {
    job = await api.submit(state.config);
  } catch (err) {
    status.textContent = '';
    if (err.status === 401) askForToken('The server asks for an access token to run simulations: enter it here and press Run again.');
    else if (err.fieldErrors.length) showProblems(err.fieldErrors);
    else if (err.status === 429) showProblems([], `Not submitted: the queue is full; try again ${err.retryAfter ? `in ${err.retryAfter} s` : 'shortly'}.`);
    else showProblems([], `Not submitted: ${plainMessage(err.message)}`);
    return;
  } finally {
    state.submitting = false;
    button.disabled = false;
  }
  rememberSubmitted(job.id);
  status.textContent = `Submitted as ${job.id}${job.reused ? ' (an identical configuration was already computed: its stored result is reused)' : ''}.`;
  announce('Simulation submitted');
  // the run's address from now on: a reload follows it, and it opens when it is done
  await openResult(job.id, { push: true, job });
}

// ---- the access token ------------------------------------------------------------------

/** Opens the token field with a reason (after a 401) and focuses it. */
function askForToken(reason) {
  const bar = $('token-bar');
  bar.hidden = false;
  $('token-reason').textContent = reason;
  $('api-token').focus();
}

function setupToken() {
  const bar = $('token-bar');
  bar.hidden = !api.token();
  $('api-token').value = api.token();
  $('token-form').addEventListener('submit', (e) => {
    e.preventDefault();
    api.setToken($('api-token').value);
    $('token-reason').textContent = api.token() ? 'Token kept for this tab; it is sent when you run or cancel.' : 'No token kept.';
    if (state.watching) showCancel(state.watching.id);
  });
  $('forget-token').addEventListener('click', () => {
    api.setToken('');
    $('api-token').value = '';
    $('token-reason').textContent = 'Token forgotten.';
    if (state.watching) showCancel(state.watching.id);
  });
  $('show-token').addEventListener('click', () => askForToken('For a server that needs one to run and cancel simulations.'));
}

function showCancel(id) {
  const may = mayCancel(id);
  $('cancel-run').hidden = !may;
  $('cancel-run').disabled = !may;
}

/** Shows a job's progress in the status bar until it ends, then opens its result. */
async function watchJob(id, first) {
  state.watching?.abort.abort();
  const abort = new AbortController();
  state.watching = { id, abort };
  // followed again after a reload of this tab, whichever view it is on
  store(sessionStorage, WATCH_KEY, id);
  const bar = $('run-status');
  bar.hidden = false;
  bar.dataset.state = 'active';
  $('run-id').textContent = id;
  // cancel only for whoever may: the browser that submitted the run, or one with a token
  showCancel(id);
  // the bar never goes back: between the end of a simulation and its stored status the
  // server may answer `running` with the stored progress (0) instead of the live one
  let highest = 0;
  const show = (job) => {
    const p = Math.max(highest, Math.min(1, Number(job.progress) || (job.status === 'succeeded' ? 1 : 0)));
    highest = p;
    $('run-progress').value = p;
    $('run-percent').textContent = `${job.status} ${Math.round(p * 100)} %`;
    bar.dataset.status = job.status;
  };
  if (first) show(first);
  let final;
  try {
    final = await api.pollUntilDone(id, { onUpdate: show, signal: abort.signal });
  } catch (err) {
    if (err.name === 'AbortError') return;
    store(sessionStorage, WATCH_KEY, null);
    $('run-percent').textContent = `cannot follow the run: ${plainMessage(err.message)}`;
    bar.dataset.state = 'done';
    return;
  }
  if (state.watching?.id === id) {
    state.watching = null;
    store(sessionStorage, WATCH_KEY, null);
  }
  bar.dataset.state = 'done';
  $('cancel-run').hidden = true;
  if (!$('panel-runs').hidden) refreshRuns();
  if (final.status === 'succeeded') {
    announce('Simulation finished');
    await openResult(id, { push: true, job: final });
  } else {
    const msg = errorText(final);
    $('run-percent').textContent = `${final.status}${msg ? `: ${msg}` : ''}`;
    announce(`Simulation ${final.status}`);
    if (state.shownId === id) await openResult(id, { push: false });
  }
}

function errorText(job) {
  const e = job?.error;
  if (!e) return '';
  return unitsText(typeof e === 'string' ? e : e.message ?? e.detail ?? JSON.stringify(e));
}

/** Job statuses after which a run changes no more. */
const TERMINAL = new Set(['succeeded', 'failed', 'cancelled', 'expired']);

async function cancelRun() {
  const w = state.watching;
  if (!w) return;
  $('cancel-run').disabled = true;
  try {
    await api.cancel(w.id);
    // The poll may have seen the run end while the cancel was answered: keep its status.
    const bar = $('run-status');
    if (bar.dataset.state !== 'done' && !TERMINAL.has(bar.dataset.status)) {
      $('run-percent').textContent = 'cancelling…';
    }
  } catch (err) {
    $('cancel-run').disabled = false;
    if (err.status === 401) {
      $('run-percent').textContent = 'cannot cancel: the server asks for an access token';
      askForToken('The server asks for an access token to cancel this run: enter it and press Cancel again.');
    } else {
      $('run-percent').textContent = `cannot cancel: ${plainMessage(err.message)}`;
    }
  }
}

/** POST /api/v1/modal for the configuration in the form: the natural frequencies now. */
async function computeModes() {
  if (state.jsonDirty && !applyJson()) return;
  clearProblems();
  const local = form.localProblems();
  if (local.length) {
    showProblems(local);
    return;
  }
  const card = $('modal-card'), body = $('modal-body');
  card.hidden = false;
  body.replaceChildren(h('p', {}, 'Computing…'));
  try {
    const modal = await api.modal(state.config);
    body.replaceChildren(modesTable(modal, 'config-modes-table'));
  } catch (err) {
    if (err.fieldErrors.length) {
      body.replaceChildren(h('p', {}, 'The configuration has problems; see the fields.'));
      showProblems(err.fieldErrors);
    } else {
      body.replaceChildren(h('p', { class: 'not-available' }, `Not available: ${plainMessage(err.message)}`));
    }
  }
}

// ---- studies ----------------------------------------------------------------------------

/** Picking study parameters: a click on a form field (or Enter in it) sweeps that field. */
const picking = {
  on: false,
  start() {
    picking.on = true;
    $('config-form').classList.add('picking');
    $('pick-banner').hidden = false;
    selectTab('configure');
    if (location.pathname !== '/') history.pushState({}, '', '/');
    announce('Click a field of the form, or press Enter in it, to sweep it in the study; Escape stops.');
    $('config-form').querySelector('input[inputmode="decimal"]')?.focus();
  },
  stop({ back = true } = {}) {
    picking.on = false;
    $('config-form').classList.remove('picking');
    $('pick-banner').hidden = true;
    if (back) $('tab-study').click();
  },
  take(e) {
    if (!picking.on) return;
    const input = e.target.closest?.('input[inputmode="decimal"][data-path]');
    if (!input) return;
    e.preventDefault();
    picking.stop();
    studyBuilder.addParameter(input.dataset.path);
  },
};

function setupStudies() {
  const configForm = $('config-form');
  configForm.addEventListener('click', picking.take, true);
  configForm.addEventListener('keydown', (e) => {
    if (picking.on && e.key === 'Enter') picking.take(e);
  }, true);
  document.addEventListener('keydown', (e) => {
    if (picking.on && e.key === 'Escape') picking.stop();
  });
  $('pick-stop').addEventListener('click', () => picking.stop());
  studyBuilder = new StudyBuilder($('study-builder'), {
    getConfig: () => state.config,
    configForSubmit: () => (state.jsonDirty && !applyJson() ? null : state.config),
    setConfig: (c) => setConfig(c),
    labelOf: (path) => form.fields.get(path)?.label ?? '',
    paths: () => [...form.fields.keys()],
    startPicking: () => picking.start(),
    onSubmitted: (study) => openStudy(study.id, { push: true, first: study }),
  });
  studyView = new StudyView($('study-view'), {
    openRun: (id) => openResult(id, { push: true }),
    onEdit: (spec) => {
      studyBuilder.loadSpec(spec);
      $('study-builder').hidden = false;
      $('study-builder').scrollIntoView({ block: 'start' });
      $('study-name')?.focus();
    },
  });
}

/** Opens a study at /s/{id}: its view above, the builder below for the next one. */
function openStudy(id, { push, first = null }) {
  if (push && location.pathname !== `/s/${id}`) history.pushState({}, '', `/s/${encodeURIComponent(id)}`);
  selectTab('study');
  studyView.open(id, { first });
}

// ---- recent runs ------------------------------------------------------------------------

function timeOf(t) {
  if (!t) return '–';
  const d = new Date(t);
  return Number.isNaN(d.getTime()) ? String(t) : d.toLocaleString();
}

/** The parameters a list of runs shows: idle speed, oil, run length. */
function keyParameters(config) {
  if (!config || typeof config !== 'object') return '';
  const ex = config.excitation, lub = config.lubricant ?? {}, sim = config.simulation ?? {};
  const vt = lub.viscosity_temperature;
  return [
    ex?.kind === 'fourier' && Number.isFinite(ex.mean_speed_rpm) ? `${fmt(ex.mean_speed_rpm)} rpm` : ex?.kind ? `${ex.kind} excitation` : null,
    vt ? `oil ${fmt(vt.oil_temperature_c)} °C` : Number.isFinite(lub.viscosity_pa_s) ? `η₀ ${fmt(lub.viscosity_pa_s)} Pa·s` : null,
    Number.isFinite(sim.duration_s) ? `${fmt(sim.duration_s)} s` : null,
  ].filter(Boolean).join(', ');
}

// The list endpoint gives each job's id, status and dates, not its configuration nor its
// metrics: the page asks each listed job once for its configuration (name, key parameters;
// a job's configuration never changes), and shows the total rattle power of the runs whose
// result this browser has opened (kept in localStorage), '–' for the others.
const POWER_KEY = 'rattle.totalPower';
const jobDetails = new Map();

function detailsOf(j) {
  if (j.config) return Promise.resolve(j);
  if (!jobDetails.has(j.id)) jobDetails.set(j.id, api.job(j.id).catch(() => { jobDetails.delete(j.id); return null; }));
  return jobDetails.get(j.id);
}

function rememberPower(id, metrics) {
  if (!Number.isFinite(metrics?.total_rattle_power_w)) return;
  const all = stored(localStorage, POWER_KEY) ?? {};
  all[id] = metrics.total_rattle_power_w;
  const ids = Object.keys(all);
  for (const old of ids.slice(0, Math.max(0, ids.length - 500))) delete all[old];
  store(localStorage, POWER_KEY, all);
}

function totalPowerOf(j) {
  const v = j.total_rattle_power_w ?? j.metrics?.total_rattle_power_w ?? (stored(localStorage, POWER_KEY) ?? {})[j.id];
  return Number.isFinite(v) ? `${fmt(v)} W` : '–';
}

async function refreshRuns() {
  const body = $('runs-body');
  const note = $('runs-note');
  let jobs;
  try {
    jobs = await api.recent(25);
  } catch (err) {
    note.textContent = err.status === 401 ? 'The server lists runs only with an access token: give it with “Access token…” on the Configure tab.' : `Cannot list the runs: ${plainMessage(err.message)}`;
    return;
  }
  note.textContent = jobs.length ? '' : 'No runs yet.';
  // while the list is on screen and a run in it is going, refresh it now and then
  clearTimeout(state.runsTimer);
  if (!$('panel-runs').hidden && jobs.some((j) => j.status === 'queued' || j.status === 'running')) {
    state.runsTimer = setTimeout(refreshRuns, 1500);
  }
  body.replaceChildren(...jobs.map((j) => {
    const name = h('span', { class: 'run-name' }, j.name ?? j.config?.name ?? '');
    const params = h('td', { class: 'params' }, keyParameters(j.config));
    detailsOf(j).then((d) => {
      if (!d?.config) return;
      name.textContent = d.config.name ?? '';
      params.textContent = keyParameters(d.config);
    });
    return h('tr', { class: j.id === state.shownId ? 'current' : null, dataset: { id: j.id } },
      h('td', {}, name, h('br'), h('a', {
        href: `/r/${encodeURIComponent(j.id)}`, class: 'run-id',
        onclick: (e) => { if (e.ctrlKey || e.metaKey || e.shiftKey) return; e.preventDefault(); openResult(j.id, { push: true }); },
      }, j.id), j.reused ? ' (reused)' : null),
      h('td', { class: `status-${j.status}` }, j.status, j.error ? h('span', { class: 'hint' }, `: ${plainMessage(errorText(j))}`) : null),
      h('td', { class: 'num' }, j.progress != null ? `${Math.round(j.progress * 100)} %` : '–'),
      params,
      h('td', { class: 'num power' }, totalPowerOf(j)),
      h('td', {}, timeOf(j.created_at ?? j.submitted_at)),
      h('td', {}, timeOf(j.finished_at)));
  }));
}

// ---- result -----------------------------------------------------------------------------

async function openResult(id, { push, job: known = null }) {
  state.shownId = id;
  if (push && location.pathname !== `/r/${id}`) history.pushState({}, '', `/r/${encodeURIComponent(id)}`);
  selectTab('result');
  const head = $('result-header');
  const view = $('result-view');
  head.replaceChildren(h('h2', {}, 'Result ', h('code', {}, id)), h('p', { id: 'result-state' }, 'Loading…'),
    h('progress', { id: 'result-loading', 'aria-label': 'Loading the result' }));
  let job;
  try {
    // the final status of a run just watched is the job already
    // (a run just submitted is queued: its 202 is enough to start following it)
    job = known?.config || ['queued', 'running'].includes(known?.status) ? known : await api.job(id);
  } catch (err) {
    $('result-state').textContent = err.status === 404 ? 'No result has this id.' : `Cannot load: ${err.message}`;
    view.replaceChildren();
    $('share-bar').replaceChildren();
    return;
  }
  if (job.status === 'queued' || job.status === 'running') {
    $('result-state').textContent = `This run is ${job.status}; the result opens when it finishes.`;
    $('result-loading')?.remove();
    view.replaceChildren();
    renderShareBar($('share-bar'), { id, job, result: null });
    if (state.watching?.id !== id) watchJob(id, job);
    return;
  }
  if (job.status === 'expired') {
    // deleted by the server's retention setting: the link says so, and offers the rerun
    $('result-state').textContent = `This result is no longer stored: ${errorText(job)}`;
    view.replaceChildren();
    renderShareBar($('share-bar'), { id, job, result: null });
    if (job.config) head.append(h('button', { type: 'button', onclick: () => { setConfig(structuredClone(job.config)); selectTab('configure', { focus: true }); history.pushState({}, '', '/'); } }, 'Edit this configuration'));
    return;
  }
  if (job.status !== 'succeeded') {
    $('result-state').textContent = `This run ${job.status === 'failed' ? 'failed' : `was ${job.status}`}${errorText(job) ? `: ${errorText(job)}` : '.'}`;
    view.replaceChildren();
    renderShareBar($('share-bar'), { id, job, result: null });
    return;
  }
  let result;
  $('result-state').textContent = 'Loading the result summary…';
  try {
    result = await api.result(id);
  } catch (err) {
    $('result-state').textContent = `Cannot load the result: ${err.message}`;
    $('result-loading')?.remove();
    return;
  }
  $('result-loading')?.remove();
  rememberPower(id, result.metrics);
  if (state.shownId !== id) return;
  const name = job.name ?? job.config_name ?? result.name ?? '';
  const bits = [name && `“${name}”`, result.model_version, job.finished_at && `finished ${new Date(job.finished_at).toLocaleString()}`].filter(Boolean);
  $('result-state').textContent = bits.join(' · ');
  const config = job.config ?? result.config;
  if (config && typeof config === 'object') {
    head.append(h('button', { type: 'button', onclick: () => { setConfig(structuredClone(config)); selectTab('configure', { focus: true }); history.pushState({}, '', '/'); } }, 'Edit this configuration'));
  }
  renderShareBar($('share-bar'), { id, job, result, view: resultView });
  const t0 = performance.now();
  const viewBox = $('result-view');
  delete viewBox.dataset.firstViewMs;
  delete viewBox.dataset.firstViewAt;
  // the first view is complete when the time histories (the one section fetched apart) are in
  const releaseLazyLoads = holdLazyLoads();
  resultView.onHistoriesDrawn = () => {
    // measured once the drawn first view is on the screen (the next frame painted)
    afterNextPaint((now) => {
      viewBox.dataset.firstViewAt ??= String(Math.round(now));
      viewBox.dataset.firstViewMs ??= String(Math.round(now - t0));
      releaseLazyLoads();
    });
  };
  resultView.show(result, { id, name, config });
  document.body.dataset.resultId = id;
  viewBox.dataset.renderMs = String(Math.round(performance.now() - t0));
}

function route() {
  const m = location.pathname.match(/^\/r\/([^/]+)\/?$/);
  const s = location.pathname.match(/^\/s\/([^/]+)\/?$/);
  if (m) openResult(decodeURIComponent(m[1]), { push: false });
  else if (s) {
    const id = decodeURIComponent(s[1]);
    if (studyView.shownId === id) selectTab('study');
    else openStudy(id, { push: false });
  } else selectTab('configure');
  // a run this tab was following when it was reloaded: follow it on in the status bar
  const following = stored(sessionStorage, WATCH_KEY);
  if (typeof following === 'string' && !state.watching && following !== m?.[1]) watchJob(following);
}

// ---- start ------------------------------------------------------------------------------

async function main() {
  setupTabs();
  setupConfigure();
  setupToken();
  setupStudies();
  resultView = new ResultView($('result-view'));
  $('cancel-run').addEventListener('click', cancelRun);
  $('refresh-runs').addEventListener('click', refreshRuns);
  window.addEventListener('popstate', route);
  route();
  await loadReference();
  await studyBuilder.load();
  // the runs list is fetched when its tab is shown (it may need a token: no 401 at start-up)
  document.body.dataset.ready = 'true';
}

main();

// for the console and the browser test
window.rattle = { state, api, fmt, studyBuilder: () => studyBuilder, studyView: () => studyView };
