// The page: four views (Configure, Study, Runs, Result) as keyboard-navigable tabs, the run
// status bar, and routing (`/` configures, `/r/{id}` opens a result by its share link,
// `/s/{id}` a study).

import * as api from './api.js';
import { h, fmt, download, announce } from './dom.js';
import { ConfigForm } from './form.js';
import { ResultView, modesTable } from './results.js';
import { renderShareBar } from './share.js';
import { StudyBuilder, StudyView } from './study.js';

const $ = (id) => document.getElementById(id);

const state = {
  reference: null,
  config: null,
  jsonDirty: false,
  watching: null, // {id, abort}
  shownId: null,
};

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
  if (state.jsonDirty) return;
  $('json-editor').value = JSON.stringify(state.config, null, 2);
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

/** Shows the API's validation problems: next to their fields, the rest in a list on top. */
function showProblems(errors, title) {
  const { unplaced, first } = form.showErrors(errors);
  const box = $('general-errors');
  box.replaceChildren(
    h('p', {}, title ?? `The configuration has ${errors.length} problem${errors.length === 1 ? '' : 's'}${unplaced.length < errors.length ? ', shown next to the fields' : ''}.`),
    unplaced.length ? h('ul', {}, unplaced.map((e) => h('li', {}, e.field ? h('code', {}, e.field) : null, e.field ? ': ' : '', e.message))) : null,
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
    setConfig(structuredClone(state.reference));
  } catch (err) {
    $('config-form').replaceChildren(h('p', { class: 'error' }, `Cannot load the reference gearbox: ${err.message}`));
  }
}

// ---- running ----------------------------------------------------------------------------

async function runSimulation() {
  if (state.jsonDirty && !applyJson()) {
    showProblems([], 'The JSON editor does not hold valid JSON; fix it or reset to the reference.');
    return;
  }
  clearProblems();
  const status = $('submit-status');
  status.textContent = 'Submitting…';
  let job;
  try {
    job = await api.submit(state.config);
  } catch (err) {
    status.textContent = '';
    if (err.fieldErrors.length) showProblems(err.fieldErrors);
    else if (err.status === 429) showProblems([], `Not submitted: the queue is full; try again ${err.retryAfter ? `in ${err.retryAfter} s` : 'shortly'}.`);
    else showProblems([], `Not submitted: ${err.message}`);
    return;
  }
  status.textContent = `Submitted as ${job.id}${job.reused ? ' (an identical configuration was already computed: its stored result is reused)' : ''}.`;
  announce('Simulation submitted');
  watchJob(job.id, job);
}

/** Shows a job's progress in the status bar until it ends, then opens its result. */
async function watchJob(id, first) {
  state.watching?.abort.abort();
  const abort = new AbortController();
  state.watching = { id, abort };
  const bar = $('run-status');
  bar.hidden = false;
  bar.dataset.state = 'active';
  $('run-id').textContent = id;
  $('cancel-run').disabled = false;
  $('cancel-run').hidden = false;
  const show = (job) => {
    const p = Math.max(0, Math.min(1, Number(job.progress) || (job.status === 'succeeded' ? 1 : 0)));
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
    $('run-percent').textContent = `cannot follow the run: ${err.message}`;
    bar.dataset.state = 'done';
    return;
  }
  if (state.watching?.id === id) state.watching = null;
  bar.dataset.state = 'done';
  $('cancel-run').hidden = true;
  refreshRuns();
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
  return typeof e === 'string' ? e : e.message ?? e.detail ?? JSON.stringify(e);
}

async function cancelRun() {
  const w = state.watching;
  if (!w) return;
  $('cancel-run').disabled = true;
  try {
    await api.cancel(w.id);
    $('run-percent').textContent = 'cancelling…';
  } catch (err) {
    $('run-percent').textContent = `cannot cancel: ${err.message}`;
    $('cancel-run').disabled = false;
  }
}

/** POST /api/v1/modal for the configuration in the form: the natural frequencies now. */
async function computeModes() {
  if (state.jsonDirty && !applyJson()) return;
  clearProblems();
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
      body.replaceChildren(h('p', { class: 'not-available' }, `Not available: ${err.message}`));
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
    $('config-form').querySelector('input[type="number"]')?.focus();
  },
  stop({ back = true } = {}) {
    picking.on = false;
    $('config-form').classList.remove('picking');
    $('pick-banner').hidden = true;
    if (back) $('tab-study').click();
  },
  take(e) {
    if (!picking.on) return;
    const input = e.target.closest?.('input[type="number"][data-path]');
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

async function refreshRuns() {
  const body = $('runs-body');
  const note = $('runs-note');
  let jobs;
  try {
    jobs = await api.recent(25);
  } catch (err) {
    note.textContent = `Cannot list the runs: ${err.message}`;
    return;
  }
  note.textContent = jobs.length ? '' : 'No runs yet.';
  // while the list is on screen and a run in it is going, refresh it now and then
  clearTimeout(state.runsTimer);
  if (!$('panel-runs').hidden && jobs.some((j) => j.status === 'queued' || j.status === 'running')) {
    state.runsTimer = setTimeout(refreshRuns, 1500);
  }
  body.replaceChildren(...jobs.map((j) => h('tr', { class: j.id === state.shownId ? 'current' : null },
    h('td', {}, h('a', {
      href: `/r/${encodeURIComponent(j.id)}`,
      onclick: (e) => { if (e.ctrlKey || e.metaKey || e.shiftKey) return; e.preventDefault(); openResult(j.id, { push: true }); },
    }, j.id), j.name ? ` ${j.name}` : null, j.reused ? ' (reused)' : null),
    h('td', { class: `status-${j.status}` }, j.status, j.error ? h('span', { class: 'hint' }, `: ${j.error}`) : null),
    h('td', { class: 'num' }, j.progress != null ? `${Math.round(j.progress * 100)} %` : '–'),
    h('td', {}, timeOf(j.created_at ?? j.submitted_at)),
    h('td', {}, timeOf(j.finished_at)))));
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
    job = known?.config ? known : await api.job(id);
  } catch (err) {
    $('result-state').textContent = err.status === 404 ? 'No result has this id.' : `Cannot load: ${err.message}`;
    view.replaceChildren();
    $('share-bar').replaceChildren();
    return;
  }
  if (job.status === 'queued' || job.status === 'running') {
    $('result-state').textContent = `This run is ${job.status}; the result opens when it finishes.`;
    view.replaceChildren();
    if (state.watching?.id !== id) watchJob(id, job);
    return;
  }
  if (job.status === 'expired') {
    // deleted by the server's retention setting: the link says so, and offers the rerun
    $('result-state').textContent = `This result is no longer stored: ${errorText(job)}`;
    view.replaceChildren();
    renderShareBar($('share-bar'), { id, job, result: null, onOverlay: async () => {} });
    if (job.config) head.append(h('button', { type: 'button', onclick: () => { setConfig(structuredClone(job.config)); selectTab('configure', { focus: true }); history.pushState({}, '', '/'); } }, 'Edit this configuration'));
    return;
  }
  if (job.status !== 'succeeded') {
    $('result-state').textContent = `This run ${job.status === 'failed' ? 'failed' : `was ${job.status}`}${errorText(job) ? `: ${errorText(job)}` : '.'}`;
    view.replaceChildren();
    renderShareBar($('share-bar'), { id, job, result: null, onOverlay: async () => {} });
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
  if (state.shownId !== id) return;
  const name = job.name ?? job.config_name ?? result.name ?? '';
  const bits = [name && `“${name}”`, result.model_version, job.finished_at && `finished ${new Date(job.finished_at).toLocaleString()}`].filter(Boolean);
  $('result-state').textContent = bits.join(' · ');
  const config = job.config ?? result.config;
  if (config && typeof config === 'object') {
    head.append(h('button', { type: 'button', onclick: () => { setConfig(structuredClone(config)); selectTab('configure', { focus: true }); history.pushState({}, '', '/'); } }, 'Edit this configuration'));
  }
  renderShareBar($('share-bar'), {
    id, job, result,
    onOverlay: async (other) => {
      if (!other) { resultView.setOverlay(null); return; }
      // the other run's summary only: its spectra are there at plot resolution
      const o = await api.result(other);
      resultView.setOverlay(o, { id: other });
    },
  });
  const t0 = performance.now();
  const viewBox = $('result-view');
  delete viewBox.dataset.firstViewMs;
  // the first view is complete when the time histories (the one section fetched apart) are in
  resultView.onHistoriesDrawn = () => {
    viewBox.dataset.firstViewMs ??= String(Math.round(performance.now() - t0));
  };
  resultView.show(result, { id, name });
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
}

// ---- start ------------------------------------------------------------------------------

async function main() {
  setupTabs();
  setupConfigure();
  setupStudies();
  resultView = new ResultView($('result-view'));
  $('cancel-run').addEventListener('click', cancelRun);
  $('refresh-runs').addEventListener('click', refreshRuns);
  window.addEventListener('popstate', route);
  route();
  await loadReference();
  await studyBuilder.load();
  refreshRuns();
  document.body.dataset.ready = 'true';
}

main();

// for the console and the browser test
window.rattle = { state, api, fmt, studyBuilder: () => studyBuilder, studyView: () => studyView };
