// A stand-in for `rattle serve` for working on the page without the HTTP service:
// serves web/ like the real server and answers the /api/v1 routes the page uses, running
// the real `rattle simulate` CLI for the results. Progress is simulated (the CLI reports
// none). With MOCK_EXTRAS=1 it adds synthetic `spectra`, `peaks`, `time_frequency` and
// `modal` sections so that their views can be seen before the model produces them.
//
//   node tests/browser/mock-server.mjs [--bin target/debug/rattle] [--web web]
//
// Prints `rattle listening on http://127.0.0.1:PORT` like the real server. Not used by the
// browser test, which runs the real server.

import { createServer } from 'node:http';
import { execFile } from 'node:child_process';
import { readFile, writeFile, mkdtemp } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { join, extname, resolve, normalize } from 'node:path';
import { tmpdir } from 'node:os';
import { randomBytes } from 'node:crypto';

const arg = (name, def) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : def;
};
const root = resolve(new URL('../..', import.meta.url).pathname);
const BIN = resolve(arg('--bin', join(root, 'target/debug/rattle')));
const WEB = resolve(arg('--web', join(root, 'web')));
const EXTRAS = process.env.MOCK_EXTRAS === '1';
const work = await mkdtemp(join(tmpdir(), 'rattle-mock-'));
const jobs = new Map();

const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.svg': 'image/svg+xml' };

function run(args) {
  return new Promise((res) => execFile(BIN, args, { maxBuffer: 1 << 30 }, (err, stdout, stderr) => res({ code: err ? err.code ?? 1 : 0, stdout, stderr })));
}

function send(res, status, body, type = 'application/json') {
  res.writeHead(status, { 'Content-Type': type });
  res.end(typeof body === 'string' || Buffer.isBuffer(body) ? body : JSON.stringify(body));
}

function problem(res, status, title, errors) {
  send(res, status, { type: 'about:blank', title, status, errors }, 'application/problem+json');
}

function view(job) {
  const elapsed = (Date.now() - job.started) / 1000;
  if (job.status === 'running') job.progress = Math.min(job.done ? 1 : 0.95, elapsed / job.minSeconds);
  if (job.status === 'running' && job.done && elapsed >= job.minSeconds) {
    job.status = job.outcome;
    job.progress = job.outcome === 'succeeded' ? 1 : job.progress;
  }
  const { id, status, progress, error, created_at, name } = job;
  return { id, status, progress, error, created_at, name, links: { self: `/api/v1/simulations/${id}`, result: `/api/v1/simulations/${id}/result`, time_histories_csv: `/api/v1/simulations/${id}/result/time-histories.csv`, share: `/r/${id}` } };
}

function synthetic(result) {
  const th = result.time_histories;
  const n = 2048, fs = th.sample_rate_hz;
  const frequency_hz = Array.from({ length: n / 2 + 1 }, (_, k) => (k * fs) / n);
  const modes = [180, 420, 910, 1650, 2400, 3300].map((f, i) => ({
    frequency_hz: f, dominant_dof: ['phi_1', 'x1', 'phi_3', 'y2', 'phi_5', 'x2'][i],
    shape: Object.fromEntries(['phi_in', 'phi_1', 'phi_2', 'phi_3', 'phi_4', 'phi_5', 'phi_6', 'phi_rev', 'x1', 'y1', 'x2', 'y2'].map((k, j) => [k, Math.cos(0.7 * (i + 1) * j)])),
  }));
  modes.unshift({ frequency_hz: 0, dominant_dof: 'phi_in', rigid_body: true, shape: { phi_in: 1, phi_1: 0.3 } });
  const spectra = { frequency_hz, channels: {} };
  const peaks = {};
  for (const ch of ['x1', 'y1', 'x2', 'y2', 'bearing_a_x', 'accel_phi_1']) {
    const amp = frequency_hz.map((f) => 1e-8 * (1 + modes.slice(1).reduce((s, m) => s + 30 / (1 + ((f - m.frequency_hz) / 15) ** 2), 0)) * (1 + 0.2 * Math.random()));
    spectra.channels[ch] = amp;
    peaks[ch] = modes.slice(1, 4).map((m) => ({ frequency_hz: m.frequency_hz, amplitude: amp[Math.round((m.frequency_hz * n) / fs)] }));
  }
  const time_s = Array.from({ length: 40 }, (_, i) => i * 0.01);
  const tf = { time_s, frequency_hz: frequency_hz.slice(0, 200), magnitude: time_s.map((t) => frequency_hz.slice(0, 200).map((f) => Math.exp(-(((f - 800 - 300 * Math.sin(10 * t)) / 80) ** 2)) + 0.01)), method: 'synthetic' };
  const mesh = Object.fromEntries(Object.entries(result.geometry).map(([g, v]) => [g, v.mesh_frequency_hz]));
  const logF = Array.from({ length: 120 }, (_, j) => 50 * 1.04 ** j);
  const morlet = { time_s, frequency_hz: logF, magnitude: time_s.map((t) => logF.map((f) => Math.exp(-((Math.log(f / (300 + 2000 * t)) / 0.1) ** 2)) + 0.001)), method: 'morlet' };
  return { spectra, peaks, time_frequency: { accel_phi_1: morlet, x1: tf }, modal: { modes, mesh_frequencies_hz: mesh } };
}

async function simulate(job, config) {
  const file = join(work, `${job.id}.json`);
  await writeFile(file, JSON.stringify(config));
  const out = join(work, `${job.id}-result.json`);
  const r = await run(['simulate', '--config', file, '--out', out]);
  job.done = true;
  if (r.code === 0) {
    job.outcome = 'succeeded';
    if (EXTRAS) {
      const result = JSON.parse(await readFile(out, 'utf8'));
      await writeFile(out, JSON.stringify({ ...result, ...synthetic(result) }));
    }
    job.resultFile = out;
  } else {
    job.outcome = 'failed';
    job.error = r.stderr.trim();
  }
}

/** `rattle simulate` prints `  field: message` lines for an invalid configuration. */
function fieldErrors(stderr) {
  return stderr.split('\n').slice(1).map((l) => l.trim()).filter(Boolean).map((l) => {
    const i = l.indexOf(': ');
    return { field: l.slice(0, i) === '(document)' ? '' : l.slice(0, i), message: l.slice(i + 2) };
  });
}

async function body(req) {
  const chunks = [];
  for await (const c of req) chunks.push(c);
  return Buffer.concat(chunks).toString('utf8');
}

const server = createServer(async (req, res) => {
  const url = new URL(req.url, 'http://x');
  const p = url.pathname;
  try {
    if (p === '/api/v1/reference-config') {
      const r = await run(['reference-config']);
      return send(res, 200, r.stdout);
    }
    if (p === '/api/v1/modal' && req.method === 'POST') {
      return problem(res, 501, 'modal analysis is not available in the mock', []);
    }
    if (p === '/api/v1/simulations' && req.method === 'POST') {
      let config;
      try {
        config = JSON.parse(await body(req));
      } catch (e) {
        return problem(res, 400, 'invalid JSON', [{ field: '', message: e.message }]);
      }
      // the CLI validates before it runs: an invalid configuration fails within moments
      const id = randomBytes(9).toString('base64url');
      const job = { id, status: 'running', progress: 0, started: Date.now(), minSeconds: 1.5, created_at: new Date().toISOString(), name: config.name };
      const running = simulate(job, config);
      await Promise.race([running, new Promise((r) => setTimeout(r, 300))]);
      if (job.done && job.outcome === 'failed' && job.error.includes('invalid configuration')) {
        return problem(res, 422, 'invalid configuration', fieldErrors(job.error));
      }
      jobs.set(id, job);
      res.setHeader('Location', `/api/v1/simulations/${id}`);
      return send(res, 202, view(job));
    }
    if (p === '/api/v1/simulations' && req.method === 'GET') {
      return send(res, 200, { simulations: [...jobs.values()].reverse().slice(0, Number(url.searchParams.get('limit') || 20)).map(view) });
    }
    let m = p.match(/^\/api\/v1\/simulations\/([^/]+)(\/result|\/cancel|\/result\/time-histories\.csv)?$/);
    if (m) {
      const job = jobs.get(m[1]);
      if (!job) return problem(res, 404, 'not found', []);
      if (m[2] === '/cancel') { job.status = 'cancelled'; return send(res, 200, view(job)); }
      if (m[2] === '/result/time-histories.csv') {
        const th = JSON.parse(await readFile(job.resultFile, 'utf8')).time_histories;
        const names = Object.keys(th.channels);
        const lines = [['time_s', ...names].join(','), ...th.time_s.map((t, i) => [t, ...names.map((n) => th.channels[n][i])].join(','))];
        return send(res, 200, lines.join('\n') + '\n', 'text/csv');
      }
      if (m[2] === '/result') {
        view(job);
        if (job.status !== 'succeeded') return problem(res, 409, 'no result', []);
        return send(res, 200, await readFile(job.resultFile));
      }
      return send(res, 200, view(job));
    }
    let file = p.startsWith('/r/') || p === '/' ? 'index.html' : normalize(decodeURIComponent(p)).replace(/^\/+/, '');
    const full = join(WEB, file);
    if (!full.startsWith(WEB) || !existsSync(full)) return send(res, 404, 'not found', 'text/plain');
    return send(res, 200, await readFile(full), TYPES[extname(full)] ?? 'application/octet-stream');
  } catch (err) {
    return problem(res, 500, String(err), []);
  }
});

server.listen(Number(arg('--port', 0)), '127.0.0.1', () => {
  console.log(`rattle listening on http://127.0.0.1:${server.address().port}`);
});
