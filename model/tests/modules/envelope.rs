//! The tests of `model::envelope`.

use model::envelope::*;

#[test]
fn buckets_cover_the_window_and_hold_its_extremes() {
    let values: Vec<f64> = (0..1003).map(|i| ((i * 37) % 101) as f64 - 50.0).collect();
    let e = envelope(&values, 10);
    assert_eq!(e.starts.len(), 10);
    assert_eq!(e.starts[0], 0);
    for b in 0..10 {
        let end = e.starts.get(b + 1).copied().unwrap_or(values.len());
        let bucket = &values[e.starts[b]..end];
        assert!((100..=101).contains(&bucket.len()));
        assert_eq!(
            e.min[b],
            bucket.iter().copied().fold(f64::INFINITY, f64::min)
        );
        assert_eq!(
            e.max[b],
            bucket.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        );
    }
}

#[test]
fn short_windows_keep_every_sample_and_empty_gives_nothing() {
    let e = envelope(&[3.0, f64::NAN, -1.0], 8);
    assert_eq!(e.starts, vec![0, 1, 2]);
    assert_eq!(e.min[0], 3.0);
    assert!(e.min[1].is_nan());
    assert_eq!(e.max[2], -1.0);
    assert!(envelope(&[], 4).starts.is_empty());
    assert_eq!(envelope(&[1.0, 2.0], 0).max, vec![2.0]);
}
