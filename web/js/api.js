// The HTTP client of the page: one function per endpoint of the Rattle API (/api/v1, issue 5).
//
// Every failure is thrown as an ApiError carrying the HTTP status and, for
// application/problem+json answers, the problem document, whose `errors` list
// ({field, message}) the configuration form shows next to the named fields.

const BASE = '/api/v1';

/** An HTTP or network failure; `problem` is the problem+json body when there is one. */
export class ApiError extends Error {
  constructor(message, { status = 0, problem = null, retryAfter = null } = {}) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.problem = problem;
    /** Seconds to wait before retrying (the Retry-After header of a 429 or 503). */
    this.retryAfter = retryAfter;
  }

  /** The field-level validation problems, `[{field, message}]` (empty when none). */
  get fieldErrors() {
    const list = this.problem && Array.isArray(this.problem.errors) ? this.problem.errors : [];
    return list.map((e) => ({ field: String(e.field ?? ''), message: String(e.message ?? '') }));
  }
}

// ---- the access token -------------------------------------------------------------------
//
// A server started with API tokens (`RATTLE_API_TOKENS`, server/src/auth.rs) wants
// `Authorization: Bearer <token>` for submitting and cancelling (and may want it for the list
// of runs). The page keeps the token the user gives in sessionStorage: this tab only, gone when
// the tab is closed, never in the URL or in localStorage. It is sent with every API request
// once given (reads ignore it), so any endpoint the server puts behind a token works.

const TOKEN_KEY = 'rattle.apiToken';

/** The access token of this tab's session, or ''. */
export function token() {
  try {
    return sessionStorage.getItem(TOKEN_KEY) ?? '';
  } catch {
    return '';
  }
}

/** Keeps (or, with '', forgets) the access token for this tab's session. */
export function setToken(value) {
  const t = String(value ?? '').trim();
  try {
    if (t) sessionStorage.setItem(TOKEN_KEY, t);
    else sessionStorage.removeItem(TOKEN_KEY);
  } catch {
    // storage refused (private mode): the token lasts as long as the page
  }
}

async function request(method, path, { body, signal, accept = 'application/json', headers: extra = {}, binary = false } = {}) {
  const headers = { Accept: `${accept}, application/problem+json`, ...extra };
  const bearer = token();
  if (bearer) headers.Authorization = `Bearer ${bearer}`;
  let payload;
  if (body !== undefined) {
    headers['Content-Type'] = 'application/json';
    payload = typeof body === 'string' ? body : JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path.startsWith('/') ? path : `${BASE}/${path}`, {
      method,
      headers,
      body: payload,
      signal,
    });
  } catch (err) {
    if (err.name === 'AbortError') throw err;
    throw new ApiError(`cannot reach the server (${err.message})`);
  }
  const type = response.headers.get('Content-Type') || '';
  if (!response.ok) {
    let problem = null;
    if (type.includes('json')) {
      try {
        problem = await response.json();
      } catch {
        problem = null;
      }
    }
    const detail = problem && (problem.detail || problem.title);
    const retry = Number(response.headers.get('Retry-After'));
    throw new ApiError(detail || `${method} ${path}: HTTP ${response.status}`, {
      status: response.status,
      problem,
      retryAfter: Number.isFinite(retry) && retry > 0 ? retry : null,
    });
  }
  if (response.status === 204) return null;
  if (binary) return { headers: response.headers, buffer: await response.arrayBuffer() };
  return type.includes('json') ? response.json() : response.text();
}

/** GET /api/v1/reference-config: the reference gearbox configuration. */
export function referenceConfig(opts) {
  return request('GET', 'reference-config', opts);
}

/** POST /api/v1/modal: the linearised modes of a configuration. */
export function modal(config, opts) {
  return request('POST', 'modal', { ...opts, body: config });
}

/**
 * POST /api/v1/simulations: submits a run; answers `{id, status, reused, links, ...}`.
 * One Idempotency-Key per submission, so a retried request cannot start a second run.
 */
export function submit(config, { idempotencyKey = randomKey(), ...opts } = {}) {
  return request('POST', 'simulations', { ...opts, body: config, headers: { 'Idempotency-Key': idempotencyKey } });
}

/** 128 random bits as hex (crypto.randomUUID needs a secure context; this does not). */
function randomKey() {
  return Array.from(crypto.getRandomValues(new Uint8Array(16)), (b) => b.toString(16).padStart(2, '0')).join('');
}

/** GET /api/v1/simulations/{id}: status, progress (0..1), timestamps, error. */
export function job(id, opts) {
  return request('GET', `simulations/${encodeURIComponent(id)}`, opts);
}

/**
 * GET /api/v1/simulations/{id}/result: the result summary (metrics, peaks, modes, the
 * channel index, spectra and time-frequency maps at plot resolution; no sampled data).
 */
export function result(id, opts) {
  return request('GET', `simulations/${encodeURIComponent(id)}/result`, opts);
}

/**
 * GET /api/v1/simulations/{id}/channels/{name}: one channel in the window [from, to] (s for
 * time histories, Hz for `spectrum:` channels), as every sample or, when the window holds
 * more than 2 x points samples, as `points` buckets with each bucket's exact min and max.
 *
 * Asked for as little-endian float32 (`format=f32`: 4 bytes a value, no compression to
 * undo; a third of the gzip JSON, see docs/performance.md) and answered in the JSON shape:
 * `{envelope, sample_count, time_s, values}` or `{envelope, sample_count, time_s, min, max}`
 * with `time_s` the time of each sample or of each bucket's first sample.
 */
export async function channel(id, name, { from, to, points, signal } = {}) {
  const spectrum = name.startsWith('spectrum:');
  const q = new URLSearchParams({ format: 'f32' });
  if (from != null) q.set(spectrum ? 'from_hz' : 'from_s', String(from));
  if (to != null) q.set(spectrum ? 'to_hz' : 'to_s', String(to));
  if (points != null) q.set('points', String(Math.max(1, Math.round(points))));
  const { headers, buffer } = await request('GET', `simulations/${encodeURIComponent(id)}/channels/${encodeURIComponent(name)}?${q}`, {
    signal, accept: 'application/octet-stream', binary: true,
  });
  const header = (k) => Number(headers.get(`x-rattle-${k}`));
  const values = new Float32Array(buffer);
  const n = header('window-samples'), start = header('axis-start'), step = header('axis-step');
  if (headers.get('x-rattle-layout') === 'min-max') {
    const buckets = values.length / 2;
    const time_s = new Array(buckets), min = new Array(buckets), max = new Array(buckets);
    for (let b = 0; b < buckets; b++) {
      // bucket b starts at sample floor(b n / buckets) of the window
      time_s[b] = start + Math.floor((b * n) / buckets) * step;
      min[b] = values[2 * b];
      max[b] = values[2 * b + 1];
    }
    return { envelope: true, sample_count: n, time_s, min, max };
  }
  return { envelope: false, sample_count: n, time_s: Array.from(values, (_, i) => start + i * step), values: Array.from(values) };
}

/** POST /api/v1/simulations/{id}/cancel. */
export function cancel(id, opts) {
  return request('POST', `simulations/${encodeURIComponent(id)}/cancel`, opts);
}

/** GET /api/v1/simulations?limit=N: recent jobs, newest first. */
export async function recent(limit = 20, opts) {
  const body = await request('GET', `simulations?limit=${limit}`, opts);
  // Accept a bare list or a list wrapped in an object.
  if (Array.isArray(body)) return body;
  for (const key of ['items', 'simulations', 'jobs', 'data']) {
    if (body && Array.isArray(body[key])) return body[key];
  }
  return [];
}

/** URL of the result summary JSON, for a download link. */
export function resultUrl(id) {
  return `${BASE}/simulations/${encodeURIComponent(id)}/result`;
}

/** The permanent share link of a result. */
export function shareUrl(id) {
  return `${location.origin}/r/${encodeURIComponent(id)}`;
}

/**
 * The job id named by a share link, a result URL or a bare id; null when none is found.
 * Accepts `https://host/r/ID`, `/r/ID`, `/api/v1/simulations/ID[/result]` and `ID`.
 */
export function idFromLink(text) {
  const s = String(text || '').trim();
  if (!s) return null;
  let path = s;
  try {
    path = new URL(s, location.origin).pathname;
  } catch {
    path = s;
  }
  const m = path.match(/\/r\/([^/?#]+)/) || path.match(/\/simulations\/([^/?#]+)/);
  if (m) return decodeURIComponent(m[1]);
  return /^[A-Za-z0-9_-]+$/.test(s) ? s : null;
}

/** Polls a job until it leaves queued/running; calls onUpdate with every status read. */
export async function pollUntilDone(id, { onUpdate, signal, intervalMs = 100 } = {}) {
  let failures = 0;
  for (;;) {
    let status;
    try {
      status = await job(id, { signal });
      failures = 0;
    } catch (err) {
      // ride out a few transient failures (a restarting server, a dropped connection)
      if (err.name === 'AbortError' || err.status === 404 || ++failures > 8) throw err;
    }
    if (status) {
      onUpdate?.(status);
      if (!['queued', 'running'].includes(status.status)) return status;
    }
    await new Promise((resolve, reject) => {
      const t = setTimeout(resolve, intervalMs * (1 + 2 * failures));
      signal?.addEventListener('abort', () => {
        clearTimeout(t);
        reject(new DOMException('aborted', 'AbortError'));
      });
    });
  }
}

// ---- studies (issue 11) -----------------------------------------------------------------

/** GET /healthz: `{workers, queued, running, ...}`, the service's capacity right now. */
export function health(opts) {
  return request('GET', '/healthz', opts);
}

/** GET /api/v1/studies/presets: study templates `[{name, description, spec}]`. */
export function studyPresets(opts) {
  return request('GET', 'studies/presets', opts);
}

/** POST /api/v1/studies: submits a study; answers the study view (202). */
export function submitStudy(spec, opts) {
  return request('POST', 'studies', { ...opts, body: spec });
}

/**
 * GET /api/v1/studies/{id}: status, progress `{done, total}`, the members (parameters,
 * status, simulation_id, metrics) and the model's `summary` of the members done so far.
 */
export function study(id, opts) {
  return request('GET', `studies/${encodeURIComponent(id)}`, opts);
}

/** POST /api/v1/studies/{id}/cancel: cancels the members not yet started. */
export function cancelStudy(id, opts) {
  return request('POST', `studies/${encodeURIComponent(id)}/cancel`, opts);
}

/** The permanent share link of a study (the page at /s/{id}). */
export function studyShareUrl(id) {
  return `${location.origin}/s/${encodeURIComponent(id)}`;
}

/** GET /api/v1/simulations/{id}/impacts: the impact log, `{count, impacts: [...]}`. */
export function impacts(id, opts) {
  return request('GET', `simulations/${encodeURIComponent(id)}/impacts`, opts);
}

/** URL of a channel as sound (GET .../audio.wav?channel=&a_weighting=). */
export function audioUrl(id, channel, aWeighting = false) {
  const q = new URLSearchParams({ channel, a_weighting: String(!!aWeighting) });
  return `${BASE}/simulations/${encodeURIComponent(id)}/audio.wav?${q}`;
}

/**
 * GET /api/v1/simulations/{id}/time-frequency/{name}?transform=: the channel's time-frequency
 * map, as levels in dB re the channel's reference (`{time_s, frequency_hz, level_db,
 * reference, label, ...}`), computed by the model on demand: `stft` (default, the fine
 * short-time FFT grid) or `morlet` (the wavelet map on a logarithmic frequency grid).
 */
export function timeFrequency(id, name, transform = 'stft', opts) {
  const q = new URLSearchParams({ transform });
  return request('GET', `simulations/${encodeURIComponent(id)}/time-frequency/${encodeURIComponent(name)}?${q}`, opts);
}
