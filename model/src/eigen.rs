//! The undamped symmetric generalised eigenproblem `K phi = w^2 M phi` of a small linear
//! system (the linearised gearbox has 12 DOF).
//!
//! ## Method and conventions
//! - `M` must be symmetric positive definite (diagonal in practice), `K` symmetric positive
//!   semi-definite. With the Cholesky factor `M = L L^T` the problem becomes the standard
//!   symmetric one `A y = w^2 y`, `A = L^-1 K L^-T` (for diagonal `M` this is the
//!   `M^-1/2 K M^-1/2` reduction), solved by nalgebra's [`SymmetricEigen`]; `phi = L^-T y`.
//! - Modes are sorted by increasing frequency, `f = sqrt(w^2) / (2 pi)` in Hz.
//! - Eigenvalues `w^2` that are negative by less than `negative` x the largest `|w^2|` are
//!   round-off and are clamped to 0; a more negative one means `K` is not positive
//!   semi-definite, an error.
//! - Shapes are **mass-normalised**, `phi^T M phi = 1` (unit `1/sqrt(kg)` for a
//!   translational DOF, `1/sqrt(kg m^2)` for a rotational one), so that also
//!   `phi_i^T K phi_j = w_i^2 delta_ij`.
//! - **Sign:** the largest-magnitude component of each shape is positive (ties within
//!   `1e-8` relative go to the lowest index, so a symmetric and an antisymmetric pair of
//!   equal components both start positive).
//! - A mode is flagged **rigid-body** when its frequency is at most `rigid_body` x the
//!   largest frequency (or when all frequencies are 0). Repeated frequencies have shapes that
//!   are any M-orthonormal basis of their subspace.

use nalgebra::{DMatrix, SMatrix, SVector, SymmetricEigen};
use std::f64::consts::PI;

/// Why the modes could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    /// An entry of a matrix is NaN or infinite.
    #[error("{matrix} matrix entry ({row}, {col}) is not finite")]
    NonFinite {
        /// `"stiffness"` or `"mass"`.
        matrix: &'static str,
        /// Row of the first bad entry.
        row: usize,
        /// Column of the first bad entry.
        col: usize,
    },
    /// A matrix is not symmetric within the tolerance.
    #[error(
        "{matrix} matrix is not symmetric: |a({row},{col}) - a({col},{row})| = {asymmetry:.3e} \
         exceeds {tolerance:.3e}"
    )]
    NotSymmetric {
        /// `"stiffness"` or `"mass"`.
        matrix: &'static str,
        /// Row of the largest asymmetry.
        row: usize,
        /// Column of the largest asymmetry.
        col: usize,
        /// The asymmetry, in the matrix's unit.
        asymmetry: f64,
        /// The allowed asymmetry (relative tolerance x largest |entry|).
        tolerance: f64,
    },
    /// The mass matrix is not positive definite (its Cholesky factorisation failed).
    #[error("the mass matrix is not positive definite{}", match .dof {
        Some(d) => format!(" (diagonal entry {d} is not positive)"),
        None => String::new(),
    })]
    MassNotPositiveDefinite {
        /// The first DOF whose diagonal mass is not positive, if any.
        dof: Option<usize>,
    },
    /// `K` has a clearly negative eigenvalue: it is not positive semi-definite (an unstable
    /// linearisation or a sign error).
    #[error(
        "the stiffness matrix is not positive semi-definite: w^2 = {omega_squared:.6e} rad^2/s^2 \
         (largest |w^2| {largest:.6e})"
    )]
    StiffnessNotPositiveSemiDefinite {
        /// The most negative eigenvalue, rad^2/s^2.
        omega_squared: f64,
        /// The largest eigenvalue magnitude, rad^2/s^2.
        largest: f64,
    },
    /// The symmetric eigen solver did not converge.
    #[error("the symmetric eigen solver did not converge")]
    NoConvergence,
    /// A tolerance is not finite and non-negative.
    #[error("tolerance {name} = {value} must be finite and >= 0")]
    InvalidTolerance {
        /// Which tolerance.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Tolerances of [`natural_modes_with`], all relative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EigenTolerances {
    /// Largest accepted `|a_ij - a_ji|` as a fraction of the largest `|a_ij|` (default 1e-9).
    pub symmetry: f64,
    /// Negative eigenvalues down to this fraction of the largest `|w^2|` are clamped to 0
    /// (default 1e-9; round-off is ~1e-15).
    pub negative: f64,
    /// A mode is rigid-body when its frequency is at most this fraction of the largest
    /// (default 1e-6; round-off gives ~1e-8 for a true zero).
    pub rigid_body: f64,
}

impl Default for EigenTolerances {
    fn default() -> Self {
        Self {
            symmetry: 1e-9,
            negative: 1e-9,
            rigid_body: 1e-6,
        }
    }
}

/// One natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode<const N: usize> {
    /// Natural frequency, Hz (0 for a rigid-body mode up to round-off).
    pub frequency_hz: f64,
    /// Eigenvalue `w^2`, rad^2/s^2 (clamped to >= 0).
    pub omega_squared: f64,
    /// Mass-normalised shape, `phi^T M phi = 1`, largest component positive.
    pub shape: SVector<f64, N>,
    /// Whether this is a rigid-body (zero-frequency) mode.
    pub rigid_body: bool,
}

impl<const N: usize> Mode<N> {
    /// The index of the largest-magnitude component of the shape (the one made positive).
    pub fn largest_component(&self) -> usize {
        largest_component(self.shape.as_slice())
    }
}

/// Index of the largest |v_i|, ties within 1e-8 relative going to the lowest index.
fn largest_component(v: &[f64]) -> usize {
    let max = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    v.iter()
        .position(|x| x.abs() >= (1.0 - 1e-8) * max)
        .unwrap_or(0)
}

/// The natural modes of `K phi = w^2 M phi` with the default [`EigenTolerances`].
pub fn natural_modes<const N: usize>(
    stiffness: &SMatrix<f64, N, N>,
    mass: &SMatrix<f64, N, N>,
) -> Result<Vec<Mode<N>>, EigenError> {
    natural_modes_with(stiffness, mass, &EigenTolerances::default())
}

fn check_matrix<const N: usize>(
    matrix: &'static str,
    a: &SMatrix<f64, N, N>,
    relative: f64,
) -> Result<(), EigenError> {
    if let Some(i) = a.iter().position(|v| !v.is_finite()) {
        // Column-major storage.
        return Err(EigenError::NonFinite {
            matrix,
            row: i % N,
            col: i / N,
        });
    }
    let scale = a.amax();
    let tolerance = relative * scale;
    let mut worst = (0.0, 0, 0);
    for r in 0..N {
        for c in r + 1..N {
            let d = (a[(r, c)] - a[(c, r)]).abs();
            if d > worst.0 {
                worst = (d, r, c);
            }
        }
    }
    if worst.0 > tolerance {
        return Err(EigenError::NotSymmetric {
            matrix,
            row: worst.1,
            col: worst.2,
            asymmetry: worst.0,
            tolerance,
        });
    }
    Ok(())
}

/// The natural modes of `K phi = w^2 M phi` (see the module docs), sorted by frequency.
pub fn natural_modes_with<const N: usize>(
    stiffness: &SMatrix<f64, N, N>,
    mass: &SMatrix<f64, N, N>,
    tolerances: &EigenTolerances,
) -> Result<Vec<Mode<N>>, EigenError> {
    for (name, value) in [
        ("symmetry", tolerances.symmetry),
        ("negative", tolerances.negative),
        ("rigid_body", tolerances.rigid_body),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(EigenError::InvalidTolerance { name, value });
        }
    }
    check_matrix("stiffness", stiffness, tolerances.symmetry)?;
    check_matrix("mass", mass, tolerances.symmetry)?;
    if N == 0 {
        return Ok(Vec::new());
    }
    // nalgebra's SymmetricEigen needs `DimSub<U1>`, which a generic `Const<N>` does not
    // provide: work in DMatrix (a few hundred entries, allocated once per call).
    let k = DMatrix::from_column_slice(N, N, stiffness.as_slice());
    let m = DMatrix::from_column_slice(N, N, mass.as_slice());
    let l = nalgebra::Cholesky::new(m.clone())
        .ok_or_else(|| EigenError::MassNotPositiveDefinite {
            dof: (0..N).find(|&i| mass[(i, i)] <= 0.0),
        })?
        .l();
    // A = L^-1 K L^-T: X = L^-1 K, then A = L^-1 X^T (K symmetric, so X^T = K L^-T).
    let x = l
        .solve_lower_triangular(&k)
        .ok_or(EigenError::MassNotPositiveDefinite { dof: None })?;
    let a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or(EigenError::MassNotPositiveDefinite { dof: None })?;
    let a = (&a + a.transpose()) * 0.5;
    let eigen =
        SymmetricEigen::try_new(a, f64::EPSILON, 10_000).ok_or(EigenError::NoConvergence)?;

    let largest = eigen.eigenvalues.amax();
    let mut order: Vec<usize> = (0..N).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let most_negative = eigen.eigenvalues[order[0]];
    if most_negative < -tolerances.negative * largest {
        return Err(EigenError::StiffnessNotPositiveSemiDefinite {
            omega_squared: most_negative,
            largest,
        });
    }
    let f_max = largest.max(0.0).sqrt() / (2.0 * PI);
    let mut modes = Vec::with_capacity(N);
    for i in order {
        let omega_squared = eigen.eigenvalues[i].max(0.0);
        let frequency_hz = omega_squared.sqrt() / (2.0 * PI);
        // phi = L^-T y.
        let y = eigen.eigenvectors.column(i).into_owned();
        let mut phi = l
            .tr_solve_lower_triangular(&y)
            .ok_or(EigenError::MassNotPositiveDefinite { dof: None })?;
        // Re-normalise against M (y is unit up to round-off already).
        let norm = phi.dot(&(&m * &phi)).sqrt();
        phi /= norm;
        if phi[largest_component(phi.as_slice())] < 0.0 {
            phi = -phi;
        }
        modes.push(Mode {
            frequency_hz,
            omega_squared,
            shape: SVector::<f64, N>::from_column_slice(phi.as_slice()),
            rigid_body: frequency_hz <= tolerances.rigid_body * f_max,
        });
    }
    Ok(modes)
}
