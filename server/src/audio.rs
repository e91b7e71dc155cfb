//! A channel of a run as sound: a 16-bit mono PCM WAV at an audio rate.
//!
//! What is rendered (docs/service.md, "Listen"): the channel's own signal over the recorded
//! window (`duration_s - discard_s`), played at real time: mean removed, optionally
//! A-weighted (`model::levels::a_weight_signal`, zero-phase), resampled to the audio rate by
//! Kaiser-windowed sinc interpolation (`model::resample`), faded in and out over
//! [`FADE_S`] (no click at the ends), and normalised so that its largest sample is at
//! [`PEAK_DBFS`]. There is no transfer path from the bearings to the housing surface or to
//! the air: it is the vibration of the model, not what a microphone would record.
//!
//! The file is written by the `hound` crate: the canonical 44-byte RIFF WAVE header (a
//! 16-byte `fmt ` chunk of PCM format 1, one channel, the rate, 16 bits) and the samples as
//! little-endian i16.

/// Fade-in and fade-out, s (raised cosine).
pub const FADE_S: f64 = 0.01;
/// Level of the largest sample, dB re full scale.
pub const PEAK_DBFS: f64 = -1.0;
/// Audio rates offered, Hz.
pub const RATES_HZ: [u32; 2] = [48_000, 44_100];

/// A rendered channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The samples.
    pub samples: Vec<i16>,
    /// Audio rate, Hz.
    pub rate_hz: u32,
    /// The physical value (in the channel's unit, after weighting) that full scale stands
    /// for (0 for a silent channel).
    pub full_scale: f64,
}

/// Renders `signal` (sampled at `fs_in`, Hz) at `rate_hz` (see the module docs).
pub fn render(signal: &[f64], fs_in: f64, rate_hz: u32, a_weighting: bool) -> Rendered {
    let n = signal.len().max(1) as f64;
    let mean = signal.iter().sum::<f64>() / n;
    let mut x: Vec<f64> = signal.iter().map(|v| v - mean).collect();
    if a_weighting {
        if let Ok(w) = model::levels::a_weight_signal(&x, fs_in) {
            x = w;
        }
    }
    let rate = f64::from(rate_hz);
    let mut y = model::resample::resample(&x, fs_in, rate);
    let fade = ((FADE_S * rate) as usize).min(y.len() / 2);
    for i in 0..fade {
        let g = 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / fade as f64).cos());
        let last = y.len() - 1 - i;
        y[i] *= g;
        y[last] *= g;
    }
    let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let target = 10f64.powf(PEAK_DBFS / 20.0);
    let (scale, full_scale) = if peak > 0.0 && peak.is_finite() {
        (target * f64::from(i16::MAX) / peak, peak / target)
    } else {
        (0.0, 0.0)
    };
    let samples = y
        .iter()
        .map(|v| {
            (v * scale)
                .round()
                .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
        })
        .collect();
    Rendered {
        samples,
        rate_hz,
        full_scale,
    }
}

/// The WAV file of `r`.
pub fn wav_bytes(r: &Rendered) -> Result<Vec<u8>, hound::Error> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: r.rate_hz,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut out = std::io::Cursor::new(Vec::with_capacity(44 + 2 * r.samples.len()));
    let mut writer = hound::WavWriter::new(&mut out, spec)?;
    for &s in &r.samples {
        writer.write_sample(s)?;
    }
    writer.finalize()?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_renders_normalised_faded_and_framed() {
        let fs = 12_000.0;
        let x: Vec<f64> = (0..9601)
            .map(|i| 3.0 + 2e-3 * (2.0 * std::f64::consts::PI * 440.0 * i as f64 / fs).sin())
            .collect();
        let r = render(&x, fs, 48_000, false);
        // 0.8 s at 12 kHz: 0.8 s at 48 kHz plus the first sample.
        assert_eq!(r.samples.len(), 38_401);
        let peak = r.samples.iter().map(|s| s.unsigned_abs()).max().unwrap();
        let target = (10f64.powf(PEAK_DBFS / 20.0) * 32767.0).round() as u16;
        assert_eq!(peak, target);
        // Full scale stands for the sine's amplitude over -1 dBFS (1e-3 relative).
        assert!((r.full_scale / (2e-3 / 10f64.powf(-0.05)) - 1.0).abs() < 1e-3);
        assert_eq!(r.samples[0], 0);
        let bytes = wav_bytes(&r).unwrap();
        assert_eq!(bytes.len(), 44 + 2 * 38_401);
        assert_eq!(&bytes[0..4], b"RIFF");
        assert_eq!(
            u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize,
            bytes.len() - 8
        );
        assert_eq!(&bytes[8..16], b"WAVEfmt ");
        assert_eq!(
            u32::from_le_bytes(bytes[24..28].try_into().unwrap()),
            48_000
        );
        assert_eq!(&bytes[36..40], b"data");
        // Silence stays silent.
        let quiet = render(&[1.0; 100], fs, 44_100, true);
        assert!(quiet.samples.iter().all(|s| *s == 0) && quiet.full_scale == 0.0);
    }
}
