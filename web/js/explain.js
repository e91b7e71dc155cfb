// What the page says about numbers it did not measure itself: the viscosity an oil
// temperature gives (the model's Walther line), the time and size a run will take (from the
// measured figures of docs/performance.md), and the server's messages in plain words.

/**
 * Dynamic viscosity (Pa s) at the oil temperature from the ASTM D341 (Walther) line
 * log10(log10(nu + 0.7)) = A - B log10(T) through the two points (nu in cSt, T in K): the
 * same formula, in the same order of operations, as the model's
 * `ViscosityTemperatureConfig::dynamic_viscosity_pa_s` (model/src/config.rs).
 * Returns {eta_pa_s, nu_cst}, or null when an input is not a usable number.
 */
export function waltherViscosity(vt) {
  const p = vt?.points;
  const nums = [p?.[0]?.temperature_c, p?.[0]?.kinematic_viscosity_cst, p?.[1]?.temperature_c, p?.[1]?.kinematic_viscosity_cst, vt?.density_kg_m3, vt?.oil_temperature_c];
  if (!nums.every((v) => typeof v === 'number' && Number.isFinite(v))) return null;
  const ll = (nu) => Math.log10(Math.log10(nu + 0.7));
  const lt = (tc) => Math.log10(tc + 273.15);
  const [x1, y1] = [lt(p[0].temperature_c), ll(p[0].kinematic_viscosity_cst)];
  const [x2, y2] = [lt(p[1].temperature_c), ll(p[1].kinematic_viscosity_cst)];
  const slope = (y2 - y1) / (x2 - x1);
  const y = y1 + slope * (lt(vt.oil_temperature_c) - x1);
  const nu = 10 ** (10 ** y) - 0.7;
  const eta = nu * 1e-6 * vt.density_kg_m3;
  return Number.isFinite(eta) && eta > 0 ? { eta_pa_s: eta, nu_cst: nu } : null;
}

/**
 * Measured figures the estimate before a run is made of (docs/performance.md, release build,
 * reference gearbox at the default tolerance): 0.209 s of wall time per simulated second on
 * an idle core, about twice that on a busy 2-core machine; the run's Parquet files (written
 * uncompressed since 2026-12-23) 5.06 + 0.78 MB for 9 601 samples per channel (28.3 + 4.6 MB
 * for 57 601, 116 + 19 MB for 240 001: 0.57-0.61 kB per sample), its summary 0.2 MB in the
 * database whatever the length.
 */
export const MEASURED = {
  wallPerSimSecond: 0.209,
  busyFactor: 2,
  bytesPerSample: (5.06e6 + 0.78e6) / 9601,
  summaryBytes: 0.2e6,
};

/**
 * Estimated run time and result size of a configuration: the samples per channel the run
 * records ((duration - discard) x sample rate + 1), the compute time (simulated seconds x the
 * measured wall time per simulated second), the files and the summary. Null when the run
 * settings are not numbers.
 */
export function estimateRun(config) {
  const s = config?.simulation ?? {};
  const { duration_s: d, discard_s: discard = 0, sample_rate_hz: fs } = s;
  if (![d, discard, fs].every((v) => typeof v === 'number' && Number.isFinite(v)) || d <= 0 || fs <= 0 || discard < 0 || discard >= d) return null;
  const samples = Math.floor((d - discard) * fs + 1e-9) + 1;
  const seconds = d * MEASURED.wallPerSimSecond;
  return {
    samples,
    seconds,
    secondsBusy: seconds * MEASURED.busyFactor,
    fileBytes: samples * MEASURED.bytesPerSample,
    summaryBytes: MEASURED.summaryBytes,
  };
}

/** Bytes as kB or MB, two significant digits. */
export function formatBytes(b) {
  if (b >= 1e6) return `${Number((b / 1e6).toPrecision(2))} MB`;
  return `${Math.max(1, Math.round(b / 1e3))} kB`;
}

/** Seconds as "0.2 s", "12 s", "3.5 min". */
export function formatSeconds(t) {
  if (t < 1) return `${Number(t.toPrecision(1))} s`;
  if (t < 90) return `${Number(t.toPrecision(2))} s`;
  return `${Number((t / 60).toPrecision(2))} min`;
}

/** Units as the page writes them: µm, not um; squares and cubes as superscripts. */
export function unitsText(text) {
  return String(text ?? '')
    .replace(/\bum\b/g, 'µm')
    .replace(/\^2\b/g, '²')
    .replace(/\^3\b/g, '³');
}

/**
 * A problem message of the server in plain words. The configuration's parser (serde) names
 * the field but speaks its own language ("invalid type: null, expected f64 at line 5
 * column 20"); validation messages are already plain and only get their units written as
 * the page writes them.
 */
export function plainMessage(message) {
  let m = String(message ?? '').replace(/ at line \d+ column \d+$/, '');
  const type = /^invalid type: (.*), expected (.*)$/.exec(m);
  if (type) {
    const [, got, want] = type;
    const wanted = /^(f64|f32|u\d+|i\d+|usize)$/.test(want) || /number/.test(want) ? 'a number' : want.replace(/^a /, 'a ').replace(/`/g, '');
    const what = got === 'null' ? 'nothing (the field is empty)' : got.replace(/^string /, 'the text ').replace(/^floating point `(.*)`$/, '$1').replace(/^integer `(.*)`$/, '$1');
    m = `must be ${wanted}, got ${what}`;
  }
  const unknown = /^unknown field `([^`]+)`, expected (?:one of )?(.*)$/.exec(m);
  if (unknown) m = `“${unknown[1]}” is not a setting here; the settings are ${unknown[2].replace(/`/g, '')}`;
  const missing = /^missing field `([^`]+)`$/.exec(m);
  if (missing) m = `“${missing[1]}” is missing`;
  const variant = /^unknown variant `([^`]+)`, expected (?:one of )?(.*)$/.exec(m);
  if (variant) m = `“${variant[1]}” is not one of the choices: ${variant[2].replace(/`/g, '')}`;
  return unitsText(m);
}
