// The share bar of a result: its permanent link /r/{id} with a copy button, downloads
// (the summary JSON, the time histories and spectra as Parquet and CSV), the printable report,
// and the runs to compare with (compare.js).

import * as api from './api.js';
import { h, announce } from './dom.js';
import { compareControls } from './compare.js';
import { renderReport } from './report.js';

/**
 * The downloads the server offers for a job (its `links.*_parquet` and `links.*_csv`), by
 * label: the bulk data of the run, full resolution.
 */
function downloadLinks(job) {
  const out = [];
  for (const [key, value] of Object.entries(job?.links ?? {})) {
    const href = typeof value === 'string' ? value : value?.href;
    const kind = /_(csv|parquet)$/.exec(key)?.[1];
    if (!href || !kind) continue;
    const label = key.slice(0, -kind.length - 1).replace(/_/g, ' ');
    out.push({ label: `${label.charAt(0).toUpperCase()}${label.slice(1)} ${kind === 'csv' ? 'CSV' : 'Parquet'}`, href, kind });
  }
  return out;
}

/**
 * Draws the share bar.
 * @param {HTMLElement} root
 * @param {{id, job, result, view}} opts `view`: the ResultView, whose runs are compared
 */
export function renderShareBar(root, { id, job, result, view }) {
  closeReport();
  const url = api.shareUrl(id);
  const files = downloadLinks(job);
  const status = h('span', { class: 'copy-status', role: 'status' });
  const link = h('input', { id: 'share-link', type: 'text', readOnly: true, value: url, 'aria-label': 'Permanent link to this result', onfocus: (e) => e.target.select() });
  const copy = h('button', {
    type: 'button', id: 'copy-link',
    onclick: async () => {
      try {
        await navigator.clipboard.writeText(url);
      } catch {
        link.select();
        document.execCommand?.('copy');
      }
      status.textContent = 'Link copied.';
      announce('Link copied');
      setTimeout(() => (status.textContent = ''), 3000);
    },
  }, 'Copy link');
  root.replaceChildren(
    h('div', { class: 'share-row' },
      h('label', { for: 'share-link' }, 'Share'), link, copy, status),
    // downloads only when there is a result: a cancelled, failed, running or expired run has none
    result ? h('div', { class: 'share-row', id: 'downloads' },
      h('span', { class: 'label' }, 'Download'),
      h('a', { class: 'button', id: 'download-json', href: api.resultUrl(id), download: `rattle-${id}.json` }, 'Summary JSON'),
      files.map((l) => h('a', { class: `button ${l.kind}`, href: l.href, download: '' }, l.label)),
      h('button', { type: 'button', id: 'report-button', onclick: () => openReport({ id, job, result }) }, 'Printable report')) : null,
    result && view ? compareControls(view, { id, name: job?.config?.name ?? '' }) : null,
  );
}

/** Leaves the report (if shown): the result view is shown again. */
function closeReport() {
  document.getElementById('report-view')?.remove();
  document.body.classList.remove('reporting');
  for (const id of ['result-header', 'share-bar', 'result-view']) {
    const el = document.getElementById(id);
    if (el) el.hidden = false;
  }
}

/** Shows the printable report of the open run in place of the result view. */
async function openReport({ id, job, result }) {
  closeReport();
  const box = h('div', { id: 'report-view' });
  document.getElementById('panel-result').append(box);
  document.body.classList.add('reporting');
  for (const el of ['result-header', 'share-bar', 'result-view']) document.getElementById(el).hidden = true;
  await renderReport(box, {
    id, job, result, name: job?.config?.name ?? '',
    tfChannel: document.getElementById('tf-channel')?.value,
    onClose: () => { closeReport(); document.getElementById('report-button')?.focus(); },
  });
  document.getElementById('report-print')?.focus();
}
