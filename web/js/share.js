// The share bar of a result: its permanent link /r/{id} with a copy button, downloads
// (the summary JSON, the time histories and spectra as Parquet and CSV), and overlaying a
// second result, named by its link, on the spectra.

import * as api from './api.js';
import { h, announce } from './dom.js';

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
 * @param {{id, job, result, onOverlay: (id|null) => Promise<void>}} opts
 */
export function renderShareBar(root, { id, job, result, onOverlay }) {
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
  const overlayInput = h('input', { id: 'overlay-link', type: 'text', placeholder: 'link /r/… or id of another result', 'aria-label': 'Link of a result to overlay on the spectra' });
  const overlayStatus = h('span', { class: 'overlay-status', role: 'status' });
  const overlayForm = h('form', {
    class: 'overlay-form',
    onsubmit: async (e) => {
      e.preventDefault();
      const other = api.idFromLink(overlayInput.value);
      if (!other) { overlayStatus.textContent = 'Give a share link or a result id.'; return; }
      overlayStatus.textContent = 'Loading…';
      try {
        await onOverlay(other);
        overlayStatus.textContent = 'Overlaid on the spectra (dashed).';
      } catch (err) {
        overlayStatus.textContent = `Cannot overlay: ${err.message}`;
      }
    },
  },
  h('label', { for: 'overlay-link' }, 'Compare with'), overlayInput,
  h('button', { type: 'submit' }, 'Overlay'),
  h('button', { type: 'button', onclick: async () => { await onOverlay(null); overlayStatus.textContent = 'Overlay removed.'; overlayInput.value = ''; } }, 'Remove overlay'),
  overlayStatus);

  root.replaceChildren(
    h('div', { class: 'share-row' },
      h('label', { for: 'share-link' }, 'Share'), link, copy, status),
    // downloads only when there is a result: a cancelled, failed, running or expired run has none
    result ? h('div', { class: 'share-row', id: 'downloads' },
      h('span', { class: 'label' }, 'Download'),
      h('a', { class: 'button', id: 'download-json', href: api.resultUrl(id), download: `rattle-${id}.json` }, 'Summary JSON'),
      files.map((l) => h('a', { class: `button ${l.kind}`, href: l.href, download: '' }, l.label))) : null,
    result ? overlayForm : null,
  );
}
