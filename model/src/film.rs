//! The lubricant film between the teeth (paper eqs 12-15) and the needle-bearing drag
//! (eqs 16-17).
//!
//! Each function is one force law for one flank, summed over its tooth pairs through the
//! geometric sums of [`crate::gear::FlankSums`]. Sign conventions: `h` is the gap (m),
//! `h_dot` its rate (m/s, negative while the film closes); loads are positive when they push
//! the teeth apart.

use crate::math::{cos, sin};
use std::f64::consts::PI;

/// The reciprocal powers of one film's gap that its laws share, computed once per film and
/// evaluation (one division and one square root serve the rolling, squeeze and friction terms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapPowers {
    /// 1 / h, 1/m.
    pub inv_h: f64,
    /// 1 / sqrt(2 h), 1/sqrt(m).
    pub inv_root_2h: f64,
}

impl GapPowers {
    /// The powers of gap `h` (m, > 0).
    #[inline]
    pub fn new(h: f64) -> GapPowers {
        let inv_h = 1.0 / h;
        GapPowers {
            inv_h,
            inv_root_2h: (0.5 * inv_h).sqrt(),
        }
    }
}

/// Eq 12, rolling term, summed over the flank's pairs: W = 2 eta0 sum(L r_eq u) / h, with
/// `sum_lru` = sum(L r_eq u) = omega_p s_up + omega_w s_uw (m^3/s).
#[inline]
pub fn rolling_load(eta0: f64, sum_lru: f64, inv_h: f64) -> f64 {
    2.0 * eta0 * sum_lru * inv_h
}

/// Eq 12, squeeze term (only while the film closes, h_dot < 0), summed over the pairs:
/// W = -3 pi eta0 sum(L r_eq sqrt(r_eq)) h_dot / (h sqrt(2 h)), with `s_sq` = sum(L r_eq^1.5).
///
/// Departure from the printed paper: it has 3 pi / sqrt(2h), which is not dimensionally
/// consistent; the rigid-cylinder squeeze solution carries sqrt(r_eq / (2h)) (MODEL.md 4).
#[inline]
pub fn squeeze_load(eta0: f64, s_sq: f64, h_dot: f64, gap: GapPowers) -> f64 {
    if h_dot < 0.0 {
        -(3.0 * PI * eta0 * s_sq * h_dot * gap.inv_h * gap.inv_root_2h)
    } else {
        0.0
    }
}

/// Eqs 14-15: torque of the flank friction on one member, summed over the pairs.
///
/// Eq 14 per pair: F_f = L pi eta0 u_s sqrt(r_eq / (2h)) (departure: the printed formula lacks
/// the contact length L; it is a force per unit length). Eq 15: T_f = r_c F_f sin(alpha_n)
/// sin(beta) / (cos(beta) / cos(beta_b)), `factor` the constant
/// [`friction_torque_factor`]. `sum_us` = sum(L sqrt(r_eq) r_c u_s) = omega_p f_p - omega_w f_w
/// with the member's sums f_p, f_w (m^3.5 / s); the torque acts on the member in the direction
/// of the pinion surface's sliding relative to the wheel's (u_s = v_p - v_w).
#[inline]
pub fn friction_torque(eta0: f64, factor: f64, sum_us: f64, inv_root_2h: f64) -> f64 {
    factor * PI * eta0 * inv_root_2h * sum_us
}

/// Reaction of a flank and its partial derivatives, for the Newton tangent.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FilmReaction {
    /// Normal load W, N.
    pub load: f64,
    /// dW/dh, N/m.
    pub d_h: f64,
    /// dW/d(h_dot), N s/m.
    pub d_h_dot: f64,
    /// dW/d(omega_p), N s (through the entraining speed).
    pub d_omega_p: f64,
    /// dW/d(omega_w), N s.
    pub d_omega_w: f64,
}

/// [`rolling_load`] at gap `h` with its derivatives (the load is linear in the speeds, so
/// those derivatives are the same law applied to each speed's sum).
pub fn rolling_reaction(
    eta0: f64,
    s_up: f64,
    s_uw: f64,
    omega_p: f64,
    omega_w: f64,
    h: f64,
) -> FilmReaction {
    let inv_h = 1.0 / h;
    let load = rolling_load(eta0, omega_p * s_up + omega_w * s_uw, inv_h);
    FilmReaction {
        load,
        d_h: -load * inv_h,
        d_h_dot: 0.0,
        d_omega_p: rolling_load(eta0, s_up, inv_h),
        d_omega_w: rolling_load(eta0, s_uw, inv_h),
    }
}

/// [`squeeze_load`] at gap `h` with its derivatives (W ~ h_dot h^-1.5 while closing).
pub fn squeeze_reaction(eta0: f64, s_sq: f64, h: f64, h_dot: f64) -> FilmReaction {
    if h_dot >= 0.0 {
        return FilmReaction::default();
    }
    let gap = GapPowers::new(h);
    let load = squeeze_load(eta0, s_sq, h_dot, gap);
    FilmReaction {
        load,
        d_h: -1.5 * load * gap.inv_h,
        d_h_dot: -squeeze_load(eta0, s_sq, -1.0, gap),
        d_omega_p: 0.0,
        d_omega_w: 0.0,
    }
}

/// [`friction_torque`] at gap `h` with its derivatives, for the member whose sums are
/// `f_p`, `f_w`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrictionReaction {
    /// Torque on the member, N m.
    pub torque: f64,
    /// dT/dh, N m / m.
    pub d_h: f64,
    /// dT/d(omega_p), N m s.
    pub d_omega_p: f64,
    /// dT/d(omega_w), N m s.
    pub d_omega_w: f64,
}

/// [`friction_torque`] at gap `h` with its derivatives (T ~ h^-0.5, linear in the speeds).
pub fn friction_reaction(
    eta0: f64,
    factor: f64,
    f_p: f64,
    f_w: f64,
    omega_p: f64,
    omega_w: f64,
    h: f64,
) -> FrictionReaction {
    let gap = GapPowers::new(h);
    let torque = friction_torque(eta0, factor, omega_p * f_p - omega_w * f_w, gap.inv_root_2h);
    FrictionReaction {
        torque,
        d_h: -0.5 * torque * gap.inv_h,
        d_omega_p: friction_torque(eta0, factor, f_p, gap.inv_root_2h),
        d_omega_w: -friction_torque(eta0, factor, f_w, gap.inv_root_2h),
    }
}

/// The constant factor of eq 15: sin(alpha_n) sin(beta) cos(beta_b) / cos(beta).
pub fn friction_torque_factor(alpha_n: f64, beta: f64, beta_b: f64) -> f64 {
    sin(alpha_n) * sin(beta) * cos(beta_b) / cos(beta)
}

/// Eqs 16-17: Petrov traction of an idle wheel on its stationary shaft, as a viscous torque
/// coefficient: T_tract = F r_os = pi eta0 (r_os omega) l1 r_os / C * r_os = c omega.
/// (The paper has pi where textbook Petrov has 2 pi; the paper's value is kept.)
pub fn petrov_drag_coefficient(eta0: f64, shaft_radius: f64, length: f64, clearance: f64) -> f64 {
    PI * eta0 * length * shaft_radius.powi(3) / clearance
}
