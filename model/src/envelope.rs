//! Min/max envelopes of a sampled channel: the plot-resolution form of a long series.
//!
//! A window of `n` samples is split into `buckets` consecutive groups of nearly equal size
//! (bucket `b` holds the samples `floor(b n / buckets) .. floor((b + 1) n / buckets)`), and
//! each group is reduced to its smallest and its largest sample, exactly. Drawn as a line
//! through every bucket's minimum and maximum, the envelope covers the same vertical extent
//! as the full series in every bucket, so no impact spike disappears from a plot, with
//! `2 x buckets` values however long the series is.

/// The envelope of one window of a channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Index (into the window) of the first sample of every bucket, increasing; bucket `b`
    /// ends where bucket `b + 1` starts (the last one at the end of the window).
    pub starts: Vec<usize>,
    /// Smallest sample of every bucket.
    pub min: Vec<f64>,
    /// Largest sample of every bucket.
    pub max: Vec<f64>,
}

/// First index of bucket `b` when `n` samples are split into `buckets` buckets.
pub fn bucket_start(b: usize, n: usize, buckets: usize) -> usize {
    ((b as u128 * n as u128) / buckets.max(1) as u128) as usize
}

/// Builds the envelope of a window of `n` samples fed one at a time, in order (for windows
/// read in batches: memory stays that of the envelope).
#[derive(Debug, Clone)]
pub struct EnvelopeBuilder {
    n: usize,
    count: usize,
    bucket: usize,
    end: usize,
    seen: usize,
    out: Envelope,
}

impl EnvelopeBuilder {
    /// For a window of `n` samples in at most `buckets` buckets (see [`envelope`]).
    pub fn new(n: usize, buckets: usize) -> EnvelopeBuilder {
        let count = buckets.max(1).min(n);
        let mut out = Envelope {
            starts: Vec::with_capacity(count),
            min: Vec::with_capacity(count),
            max: Vec::with_capacity(count),
        };
        if count > 0 {
            out.starts.push(0);
            out.min.push(f64::NAN);
            out.max.push(f64::NAN);
        }
        EnvelopeBuilder {
            n,
            count,
            bucket: 0,
            end: bucket_start(1, n, count),
            seen: 0,
            out,
        }
    }

    /// The next sample of the window (samples beyond the `n` announced are ignored).
    pub fn push(&mut self, v: f64) {
        if self.seen >= self.n {
            return;
        }
        while self.seen >= self.end {
            self.bucket += 1;
            self.end = bucket_start(self.bucket + 1, self.n, self.count);
            self.out.starts.push(self.seen);
            self.out.min.push(f64::NAN);
            self.out.max.push(f64::NAN);
        }
        let b = self.bucket;
        self.out.min[b] = self.out.min[b].min(v);
        self.out.max[b] = self.out.max[b].max(v);
        self.seen += 1;
    }

    /// Buckets begun so far.
    pub fn buckets(&self) -> usize {
        self.out.starts.len()
    }

    /// The envelope of the samples pushed.
    pub fn finish(self) -> Envelope {
        self.out
    }
}

/// The min/max envelope of `values` in at most `buckets` buckets (fewer when there are fewer
/// samples than buckets: then every bucket holds one sample). NaN samples are skipped; a
/// bucket of NaN only gives NaN. `buckets` of 0 is taken as 1; empty `values` give an empty
/// envelope.
pub fn envelope(values: &[f64], buckets: usize) -> Envelope {
    let mut builder = EnvelopeBuilder::new(values.len(), buckets);
    values.iter().for_each(|&v| builder.push(v));
    builder.finish()
}
