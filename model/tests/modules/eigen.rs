//! The tests of `model::eigen`.

use model::eigen::*;
use model::math::powf;
use nalgebra::{Matrix1, Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};
use proptest::prelude::*;
use std::f64::consts::PI;

fn assert_close(a: f64, b: f64, rel: f64) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-300),
        "{a} vs {b} (rel {rel})"
    );
}

#[test]
fn single_dof_is_sqrt_k_over_m() {
    // f = sqrt(k/m) / (2 pi) = 400 / (2 pi) Hz; tolerance 1e-14 relative (round-off).
    let modes = natural_modes(&Matrix1::new(4.0e5), &Matrix1::new(2.5)).unwrap();
    assert_eq!(modes.len(), 1);
    assert_close(modes[0].frequency_hz, 400.0 / (2.0 * PI), 1e-14);
    assert_close(modes[0].omega_squared, 1.6e5, 1e-14);
    assert_close(modes[0].shape[0], 1.0 / 2.5f64.sqrt(), 1e-14);
    assert!(!modes[0].rigid_body);
}

#[test]
fn two_masses_three_springs() {
    // m1 = 1, m2 = 2; k1 = 100, k2 = 50 (coupling), k3 = 200 (to ground):
    // det(K - w^2 M) = 2 w^4 - 550 w^2 + 35000 = 0 -> w^2 = 100 and 175, shapes (1, 1) / sqrt 3
    // and (1, -1/2) / sqrt 1.5. Tolerance 1e-12 relative.
    let k = Matrix2::new(150.0, -50.0, -50.0, 250.0);
    let m = Matrix2::new(1.0, 0.0, 0.0, 2.0);
    let modes = natural_modes(&k, &m).unwrap();
    assert_close(modes[0].omega_squared, 100.0, 1e-12);
    assert_close(modes[1].omega_squared, 175.0, 1e-12);
    assert_close(modes[0].frequency_hz, 10.0 / (2.0 * PI), 1e-12);
    let expected = [
        Vector2::new(1.0, 1.0) / 3f64.sqrt(),
        Vector2::new(1.0, -0.5) / 1.5f64.sqrt(),
    ];
    for (mode, e) in modes.iter().zip(expected) {
        assert!((mode.shape - e).amax() < 1e-12, "{:?} vs {e:?}", mode.shape);
        assert!(!mode.rigid_body);
    }
}

#[test]
fn equal_masses_textbook_case_and_sign_tie_break() {
    // m = 3, k = 300 everywhere: w^2 = k/m = 100 (in phase) and 3k/m = 300 (antiphase);
    // shapes (1, 1) / sqrt(2m) and (1, -1) / sqrt(2m), the tie going to the first
    // component. Tolerance 1e-12.
    let k = Matrix2::new(600.0, -300.0, -300.0, 600.0);
    let m = Matrix2::new(3.0, 0.0, 0.0, 3.0);
    let modes = natural_modes(&k, &m).unwrap();
    assert_close(modes[0].omega_squared, 100.0, 1e-12);
    assert_close(modes[1].omega_squared, 300.0, 1e-12);
    let s = 1.0 / 6f64.sqrt();
    assert!((modes[0].shape - Vector2::new(s, s)).amax() < 1e-12);
    assert!((modes[1].shape - Vector2::new(s, -s)).amax() < 1e-12);
    assert_eq!(modes[1].largest_component(), 0);
}

#[test]
fn free_free_chain_has_a_rigid_body_mode() {
    // Three masses m = 2 joined by two springs k = 800, no ground: w^2 = 0, k/m, 3k/m with
    // shapes (1,1,1)/sqrt(3m), (1,0,-1)/sqrt(2m), (-1,2,-1)/sqrt(6m). The zero is within
    // 1e-9 Hz; the others and the shapes within 1e-10 relative/absolute.
    let (mass, k) = (2.0, 800.0);
    let stiffness = Matrix3::new(k, -k, 0.0, -k, 2.0 * k, -k, 0.0, -k, k);
    let m = Matrix3::from_diagonal_element(mass);
    let modes = natural_modes(&stiffness, &m).unwrap();
    assert!(modes[0].frequency_hz.abs() < 1e-9 * modes[2].frequency_hz.max(1.0));
    assert!(modes[0].rigid_body);
    assert!(!modes[1].rigid_body && !modes[2].rigid_body);
    assert_close(modes[1].omega_squared, k / mass, 1e-10);
    assert_close(modes[2].omega_squared, 3.0 * k / mass, 1e-10);
    let expected = [
        Vector3::new(1.0, 1.0, 1.0) / (3.0 * mass).sqrt(),
        Vector3::new(1.0, 0.0, -1.0) / (2.0 * mass).sqrt(),
        Vector3::new(-1.0, 2.0, -1.0) / (6.0 * mass).sqrt(),
    ];
    for (mode, e) in modes.iter().zip(expected) {
        assert!((mode.shape - e).amax() < 1e-10, "{:?} vs {e:?}", mode.shape);
    }
}

#[test]
fn zero_stiffness_is_all_rigid() {
    let modes = natural_modes(&Matrix2::zeros(), &Matrix2::identity()).unwrap();
    assert!(modes.iter().all(|m| m.rigid_body && m.frequency_hz == 0.0));
}

#[test]
fn invalid_inputs_are_refused() {
    let m = Matrix2::identity();
    let k = Matrix2::new(2.0, -1.0, -1.0, 2.0);
    let mut bad = k;
    bad[(1, 0)] = f64::NAN;
    assert_eq!(
        natural_modes(&bad, &m),
        Err(EigenError::NonFinite {
            matrix: "stiffness",
            row: 1,
            col: 0
        })
    );
    let asym = Matrix2::new(2.0, -1.0, -1.1, 2.0);
    assert!(matches!(
        natural_modes(&asym, &m),
        Err(EigenError::NotSymmetric {
            matrix: "stiffness",
            row: 0,
            col: 1,
            ..
        })
    ));
    let zero_mass = Matrix2::new(1.0, 0.0, 0.0, 0.0);
    assert_eq!(
        natural_modes(&k, &zero_mass),
        Err(EigenError::MassNotPositiveDefinite { dof: Some(1) })
    );
    let indefinite_mass = Matrix2::new(1.0, 2.0, 2.0, 1.0);
    assert_eq!(
        natural_modes(&k, &indefinite_mass),
        Err(EigenError::MassNotPositiveDefinite { dof: None })
    );
    let negative = Matrix2::new(1.0, 0.0, 0.0, -1.0);
    assert!(matches!(
        natural_modes(&negative, &m),
        Err(EigenError::StiffnessNotPositiveSemiDefinite { .. })
    ));
    let tol = EigenTolerances {
        rigid_body: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        natural_modes_with(&k, &m, &tol),
        Err(EigenError::InvalidTolerance { .. })
    ));
}

#[test]
fn round_off_negative_eigenvalue_is_clamped() {
    // A singular K whose zero eigenvalue comes out as a tiny negative: clamped to 0.
    let e = 1e-13;
    let k = Matrix2::new(1.0, 1.0 - e, 1.0 - e, 1.0 - 2.0 * e);
    let modes = natural_modes(&k, &Matrix2::identity()).unwrap();
    assert!(modes[0].omega_squared >= 0.0);
    assert!(modes[0].rigid_body);
}

/// A random symmetric positive semi-definite K = B^T B (times a scale) and diagonal M.
fn random_system<const N: usize>(
    b: &[f64],
    masses: &[f64],
    scale: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let b = SMatrix::<f64, N, N>::from_column_slice(b);
    let k = b.transpose() * b * scale;
    let m = SMatrix::<f64, N, N>::from_diagonal(&SVector::<f64, N>::from_column_slice(masses));
    (k, m)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_spd_twelve_dof_is_orthonormal_with_small_residual(
        b in prop::collection::vec(-1.0f64..1.0, 144),
        masses in prop::collection::vec(0.01f64..10.0, 12),
        log_scale in 0.0f64..8.0,
    ) {
        // Tolerances: |phi_i^T M phi_j - delta_ij| < 1e-10, |phi_i^T K phi_j - w_i^2
        // delta_ij| < 1e-10 ||K||, residual ||K phi - w^2 M phi|| < 1e-10 (||K|| + w^2
        // ||M||) ||phi||, all scaled by the largest entries (round-off ~1e-14).
        let (k, m) = random_system::<12>(&b, &masses, powf(10.0, log_scale));
        let modes = natural_modes(&k, &m).unwrap();
        prop_assert_eq!(modes.len(), 12);
        let k_norm = k.amax();
        let m_norm = m.amax();
        for (i, a) in modes.iter().enumerate() {
            if i > 0 {
                prop_assert!(a.omega_squared >= modes[i - 1].omega_squared);
            }
            prop_assert!(a.shape[a.largest_component()] > 0.0);
            let residual = (k * a.shape - m * a.shape * a.omega_squared).amax();
            prop_assert!(
                residual <= 1e-10 * (k_norm + a.omega_squared * m_norm) * a.shape.amax(),
                "mode {} residual {}", i, residual
            );
            for (j, b) in modes.iter().enumerate() {
                let delta = if i == j { 1.0 } else { 0.0 };
                let mm = a.shape.dot(&(m * b.shape));
                prop_assert!((mm - delta).abs() < 1e-10, "M-orth {} {}: {}", i, j, mm);
                let kk = a.shape.dot(&(k * b.shape));
                prop_assert!(
                    (kk - delta * a.omega_squared).abs() < 1e-10 * k_norm / masses.iter().copied().fold(f64::INFINITY, f64::min),
                    "K-orth {} {}: {}", i, j, kk
                );
            }
        }
    }
}
