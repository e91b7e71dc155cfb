//! The elementary functions of the model, the same on every machine.
//!
//! `f64::sin`, `cos`, `powf`, `exp` and the like call the platform's C library, and that
//! picks its code per processor: glibc on x86-64 has FMA variants of `sin`, `cos` and `pow`
//! that its loader chooses where the processor has FMA, and another operating system or an
//! aarch64 machine brings other code altogether. Those differ in the last bit for some
//! arguments (glibc's and musl's `sincos` disagree on 6 % of the excitation's arguments),
//! and one bit is enough for a different step sequence of the error-controlled integrator,
//! so a run recomputed elsewhere would not reproduce its stored data (`data_sha256`).
//!
//! Every elementary function of the model therefore comes from the `libm` crate, Rust's
//! port of musl's libm: plain IEEE arithmetic, which Rust never contracts or reorders, so
//! its results are the same bits on every processor and every operating system. `sqrt` is
//! IEEE's correctly rounded square root everywhere and stays `f64::sqrt`. Clippy refuses the
//! `f64` methods in this crate (`model/clippy.toml`).
//!
//! Spectra are computed by `rustfft` and `num-complex`, whose twiddle factors and magnitudes
//! still use the platform's functions: their last bits may depend on the machine, the time
//! histories' do not.

pub use libm::{acos, asin, atan, cos, exp, log10, sin, tan};

/// sin x and cos x.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// x^y for x > 0 (and x = 0 with y > 0), as exp(y ln x).
///
/// `libm::pow` is exact to within an ulp but takes three times as long as glibc's `pow`
/// (56-70 ns against 19-24 ns on this project's machine), and the step controller calls a
/// power twice per step. exp(y ln x) costs what glibc's `pow` does; its relative error, a few
/// ulp times |y ln x|, is below 1e-14 for every use in the model (controller exponents,
/// bearing exponents, decibels, the Walther line).
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::exp(y * libm::log(x))
}

/// The four Chebyshev points on [0, 1] and the inverse of their Vandermonde matrix: the
/// coefficients c0..c3 of the cubic through values y_j at the points are `inverse * y`. The
/// flank tables (`gear::FlankTable`) and the bearings' preload table fit their cells with it.
pub fn chebyshev_cubic() -> ([f64; 4], nalgebra::Matrix4<f64>) {
    let nodes: [f64; 4] =
        std::array::from_fn(|j| 0.5 * (1.0 - cos((2 * j + 1) as f64 * std::f64::consts::PI / 8.0)));
    let inverse = nalgebra::Matrix4::from_fn(|r, c| nodes[r].powi(c as i32))
        .try_inverse()
        .expect("Chebyshev Vandermonde matrix is regular");
    (nodes, inverse)
}
