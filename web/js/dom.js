// Small DOM helpers shared by the modules of the page.

/**
 * Creates an element: h('td', {class: 'num', onclick: f}, 'text', child).
 * Attributes starting with `on` become listeners; `dataset` and `style` take objects;
 * `null`/`false` attributes and children are skipped.
 */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v == null || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k === 'style' && typeof v === 'object') Object.assign(el.style, v);
    else if (k === 'class') el.className = v;
    else if (k in el && typeof v !== 'string') el[k] = v;
    else el.setAttribute(k, v === true ? '' : v);
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children) {
    if (c == null || c === false) continue;
    if (Array.isArray(c)) append(el, c);
    else el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

/** An SVG element with attributes. */
export function svg(tag, attrs = {}, ...children) {
  const el = document.createElementNS('http://www.w3.org/2000/svg', tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null) el.setAttribute(k, v);
  for (const c of children) if (c != null) el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return el;
}

/** Formats a number for a table: 4 significant digits, exponent for very small or large. */
export function fmt(v, digits = 4) {
  if (v == null || Number.isNaN(v)) return '–';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(digits - 1).replace(/\.?0+e/, 'e').replace('e+', 'e');
  return Number(v.toPrecision(digits)).toString();
}

/** Offers text as a file download. */
export function download(filename, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h('a', { href: url, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Says something to screen-reader users through the page's live region. */
export function announce(text) {
  const region = document.getElementById('announcer');
  if (region) {
    region.textContent = '';
    requestAnimationFrame(() => (region.textContent = text));
  }
}

// While a result's first view loads, the sections below it wait (their fetches and drawing
// would compete with it for the one main thread): `holdLazyLoads` closes the gate until the
// returned function is called (or 3 s have passed), `whenVisible` waits for it.
let gate = Promise.resolve();

/** Holds `whenVisible` callbacks back until the returned function is called (at most 3 s). */
export function holdLazyLoads() {
  let release;
  gate = new Promise((resolve) => { release = resolve; setTimeout(resolve, 3000); });
  return release;
}

/**
 * Calls `f` once, when `el` first comes into view (the page fetches only what it shows), and
 * not before the first view of a result is drawn (`holdLazyLoads`).
 */
export function whenVisible(el, f) {
  if (typeof IntersectionObserver !== 'function') { gate.then(f); return; }
  const io = new IntersectionObserver((entries) => {
    if (entries.some((e) => e.isIntersecting)) { io.disconnect(); gate.then(f); }
  }, { rootMargin: '200px' });
  io.observe(el);
}

/** Calls `f` with the time just after the next frame is painted. */
export function afterNextPaint(f) {
  requestAnimationFrame(() => setTimeout(() => f(performance.now()), 0));
}
