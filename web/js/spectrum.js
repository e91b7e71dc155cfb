// Spectra, peaks and time-frequency maps computed in the browser from the time histories,
// used only when a result does not carry its own (`spectra`, `peaks`, `time_frequency`
// sections, computed by the model). The page says so wherever it uses them.
//
// Convention (same as the model's): Hann window, one-sided amplitude spectrum scaled so
// that a sine of amplitude A shows as A at its bin: |X_k| * 2 / sum(w); the mean is removed.

/** In-place radix-2 complex FFT of (re, im), length a power of two. */
function fft(re, im) {
  const n = re.length;
  for (let i = 1, j = 0; i < n; i++) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      [re[i], re[j]] = [re[j], re[i]];
      [im[i], im[j]] = [im[j], im[i]];
    }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const ang = (-2 * Math.PI) / len;
    const wr = Math.cos(ang), wi = Math.sin(ang);
    for (let i = 0; i < n; i += len) {
      let cr = 1, ci = 0;
      for (let k = 0; k < len / 2; k++) {
        const a = i + k, b = a + len / 2;
        const tr = re[b] * cr - im[b] * ci;
        const ti = re[b] * ci + im[b] * cr;
        re[b] = re[a] - tr; im[b] = im[a] - ti;
        re[a] += tr; im[a] += ti;
        const ncr = cr * wr - ci * wi;
        ci = cr * wi + ci * wr;
        cr = ncr;
      }
    }
  }
}

function nextPow2(n) {
  let p = 1;
  while (p < n) p <<= 1;
  return p;
}

/** One-sided Hann-windowed amplitude spectrum of `y` (zero-padded to a power of two). */
export function amplitudeSpectrum(y, sampleRate, nfft = nextPow2(y.length)) {
  const n = y.length;
  const re = new Float64Array(nfft), im = new Float64Array(nfft);
  let mean = 0;
  for (let i = 0; i < n; i++) mean += y[i];
  mean /= n || 1;
  let wsum = 0;
  for (let i = 0; i < n; i++) {
    const w = 0.5 - 0.5 * Math.cos((2 * Math.PI * i) / Math.max(1, n - 1));
    re[i] = (y[i] - mean) * w;
    wsum += w;
  }
  fft(re, im);
  const bins = nfft / 2 + 1;
  const amp = new Float64Array(bins);
  for (let k = 0; k < bins; k++) amp[k] = (Math.hypot(re[k], im[k]) * (k === 0 ? 1 : 2)) / (wsum || 1);
  return amp;
}

/** Spectra of the named channels of a result's time histories, in the result's shape. */
export function spectraFromHistories(th, names) {
  const n = th.time_s.length;
  if (n < 8) return null;
  const nfft = nextPow2(n);
  const fs = th.sample_rate_hz;
  const frequency_hz = Array.from({ length: nfft / 2 + 1 }, (_, k) => (k * fs) / nfft);
  const channels = {};
  for (const name of names) {
    const y = th.channels[name];
    if (y && y.length === n) channels[name] = amplitudeSpectrum(y, fs, nfft);
  }
  return { frequency_hz, channels, computed_in_browser: true };
}

/** The `count` largest local maxima of a spectrum, above 1 % of the largest, by amplitude. */
export function findPeaks(freq, amp, count = 5) {
  let max = 0;
  for (let k = 1; k < amp.length; k++) if (amp[k] > max) max = amp[k];
  const found = [];
  for (let k = 2; k < amp.length - 1; k++) {
    if (amp[k] > amp[k - 1] && amp[k] >= amp[k + 1] && amp[k] > 0.01 * max) {
      found.push({ frequency_hz: freq[k], amplitude: amp[k] });
    }
  }
  found.sort((a, b) => b.amplitude - a.amplitude);
  return found.slice(0, count);
}

/** Short-time Fourier transform magnitude: {time_s, frequency_hz, magnitude[time][freq]}. */
export function stft(y, sampleRate, t0 = 0, window = 256) {
  const n = y.length;
  let win = Math.min(window, nextPow2(Math.max(16, n >> 3)));
  if (win > n) win = nextPow2(n) >> 1;
  if (win < 16) return null;
  const hop = win >> 2;
  const time_s = [], magnitude = [];
  for (let start = 0; start + win <= n; start += hop) {
    magnitude.push(Array.from(amplitudeSpectrum(y.slice(start, start + win), sampleRate, win)));
    time_s.push(t0 + (start + win / 2) / sampleRate);
  }
  const frequency_hz = Array.from({ length: win / 2 + 1 }, (_, k) => (k * sampleRate) / win);
  return { time_s, frequency_hz, magnitude, method: `STFT in the browser, Hann ${win} samples, hop ${hop}` };
}
