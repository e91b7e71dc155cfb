//! The tests of `model::math`.

use model::math::*;

#[test]
fn the_functions_agree_with_their_definitions() {
    for &x in &[1e-9, 0.3, 1.0, 2.5, 17.0, 1234.5] {
        let (s, c) = sin_cos(x);
        assert_eq!((s, c), (sin(x), cos(x)), "sin_cos({x})");
        assert!(
            (s * s + c * c - 1.0).abs() < 4.0 * f64::EPSILON,
            "sin^2 + cos^2 at {x}"
        );
        assert!(
            (exp(ln(x)) / x - 1.0).abs() < 4.0 * f64::EPSILON,
            "exp(ln {x})"
        );
        for &y in &[0.04, 0.17, 10.0 / 9.0, 1.5, 3.9] {
            let expected = libm::pow(x, y);
            assert!(
                (powf(x, y) / expected - 1.0).abs() < 1e-14,
                "{x}^{y}: {} against {expected}",
                powf(x, y)
            );
        }
    }
    assert_eq!(powf(0.0, 0.17), 0.0);
    assert!((powf(10.0, 2.0) - 100.0).abs() < 1e-12);
}
