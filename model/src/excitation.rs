//! The prescribed input-shaft motion (MODEL.md section 5).
//!
//! Either a Fourier series of speed, integrated and differentiated analytically, or measured
//! samples of speed or angle interpolated by a periodic cubic spline. A measured record is
//! one period, repeated to the run length (truncated if longer): its last sample is the first
//! sample of the next period. A speed record must therefore end at the speed it starts with
//! (validation allows a mismatch of 2 % of its fluctuation and interpolates through the mean of
//! the two ends); an angle record gains `angle[last] - angle[0]` per period, and its spline is
//! that of the angle less the mean rotation, which is periodic by construction. The periodic
//! spline keeps angle, speed and acceleration continuous across every repetition (a natural
//! spline would force the acceleration of an angle record to zero there, and make a speed
//! record's acceleration jump).

use crate::config::ExcitationConfig;
use crate::math::{sin, sin_cos};
use std::f64::consts::PI;

const RPM: f64 = 2.0 * PI / 60.0;

/// Angle (rad), speed (rad/s) and acceleration (rad/s^2) of the input shaft at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputState {
    /// Angle, rad.
    pub angle: f64,
    /// Angular speed, rad/s.
    pub speed: f64,
    /// Angular acceleration, rad/s^2.
    pub accel: f64,
}

/// One order of a Fourier excitation, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Order {
    /// k omega_e, rad/s.
    pub omega: f64,
    /// Speed amplitude A_k, rad/s.
    pub amplitude: f64,
    /// Phase psi_k, rad.
    pub phase: f64,
}

/// The input-shaft motion, ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// omega_in(t) = Omega0 + sum A_k cos(k omega_e t + psi_k), phi_in(0) = 0.
    Fourier {
        /// Mean speed Omega0, rad/s (also the crank speed omega_e).
        mean_speed: f64,
        /// The orders.
        orders: Vec<Order>,
        /// sum A_k / (k omega_e) sin(psi_k), rad: the constant that makes phi_in(0) = 0
        /// (kept so that an evaluation needs one sine and cosine per order).
        angle_offset: f64,
    },
    /// A measured record, repeated.
    Measured(Measured),
}

impl Excitation {
    /// Builds the excitation from its configuration; `None` for a measured record that gives
    /// neither `speed_rpm` nor `angle_rad` (validation refuses it; a validated
    /// [`crate::validate::Gearbox`] carries the excitation built here).
    pub fn from_config(c: &ExcitationConfig) -> Option<Excitation> {
        Some(match c {
            ExcitationConfig::Fourier {
                mean_speed_rpm,
                orders,
            } => {
                let mean_speed = mean_speed_rpm * RPM;
                Excitation::fourier(
                    mean_speed,
                    orders
                        .iter()
                        .map(|o| Order {
                            omega: o.order * mean_speed,
                            amplitude: o.amplitude_rpm * RPM,
                            phase: o.phase_deg.to_radians(),
                        })
                        .collect(),
                )
            }
            ExcitationConfig::Measured {
                time_s,
                speed_rpm,
                angle_rad,
            } => Excitation::Measured(match (speed_rpm, angle_rad) {
                (Some(v), _) => {
                    let rad: Vec<f64> = v.iter().map(|x| x * RPM).collect();
                    Measured::from_speed(time_s, &rad)
                }
                (None, Some(a)) => Measured::from_angle(time_s, a),
                (None, None) => return None,
            }),
        })
    }

    /// A Fourier excitation of mean speed `mean_speed` (rad/s) and the given orders.
    pub fn fourier(mean_speed: f64, orders: Vec<Order>) -> Excitation {
        let angle_offset = orders
            .iter()
            .map(|o| o.amplitude / o.omega * sin(o.phase))
            .sum();
        Excitation::Fourier {
            mean_speed,
            orders,
            angle_offset,
        }
    }

    /// Constant speed (no fluctuation), rad/s.
    pub fn constant(speed: f64) -> Excitation {
        Excitation::fourier(speed, Vec::new())
    }

    /// State at time t (s).
    pub fn eval(&self, t: f64) -> InputState {
        match self {
            Excitation::Fourier {
                mean_speed,
                orders,
                angle_offset,
            } => {
                let mut s = InputState {
                    angle: mean_speed * t - angle_offset,
                    speed: *mean_speed,
                    accel: 0.0,
                };
                for o in orders {
                    let (sin, cos) = sin_cos(o.omega * t + o.phase);
                    s.angle += o.amplitude / o.omega * sin;
                    s.speed += o.amplitude * cos;
                    s.accel -= o.amplitude * o.omega * sin;
                }
                s
            }
            Excitation::Measured(m) => m.eval(t),
        }
    }

    /// Mean input speed, rad/s (the crank speed that defines the engine cycle).
    pub fn mean_speed(&self) -> f64 {
        match self {
            Excitation::Fourier { mean_speed, .. } => *mean_speed,
            Excitation::Measured(m) => m.advance / m.period,
        }
    }

    /// Largest |angular acceleration| over [t0, t1], sampled finely (rad/s^2).
    pub fn max_abs_accel(&self, t0: f64, t1: f64) -> f64 {
        let n = 20_000;
        (0..=n)
            .map(|i| {
                self.eval(t0 + (t1 - t0) * f64::from(i) / f64::from(n))
                    .accel
                    .abs()
            })
            .fold(0.0, f64::max)
    }
}

/// A measured record over one period: a piecewise polynomial of angle against time
/// (a cubic spline of the angle, or the exact integral of a cubic spline of the speed).
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    period: f64,
    /// Angle gained over one period, rad.
    advance: f64,
    /// Knot times relative to the first sample.
    knots: Vec<f64>,
    /// Per segment: angle = c0 + c1 s + c2 s^2 + c3 s^3 + c4 s^4, s = t - knot.
    coeffs: Vec<[f64; 5]>,
}

impl Measured {
    /// Cubic-spline segments [y0, b, c, d] of the periodic spline through (knots, y), whose
    /// last value closes the period (it is taken as the mean of the two ends).
    fn cubic_segments(knots: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
        let n = y.len();
        let mut y = y.to_vec();
        let ends = 0.5 * (y[0] + y[n - 1]);
        (y[0], y[n - 1]) = (ends, ends);
        let m = periodic_spline_second_derivatives(knots, &y);
        (0..n - 1)
            .map(|i| {
                let h = knots[i + 1] - knots[i];
                let b = (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
                [y[i], b, m[i] / 2.0, (m[i + 1] - m[i]) / (6.0 * h)]
            })
            .collect()
    }

    fn from_angle(t: &[f64], angle: &[f64]) -> Measured {
        let knots: Vec<f64> = t.iter().map(|x| x - t[0]).collect();
        let period = knots[knots.len() - 1];
        let advance = angle[angle.len() - 1] - angle[0];
        let rate = advance / period;
        // The angle less the mean rotation repeats exactly; add the rotation back.
        let periodic: Vec<f64> = angle
            .iter()
            .zip(&knots)
            .map(|(a, k)| a - angle[0] - rate * k)
            .collect();
        let coeffs = Self::cubic_segments(&knots, &periodic)
            .into_iter()
            .zip(&knots)
            .map(|([a, b, c, d], k)| [angle[0] + rate * k + a, b + rate, c, d, 0.0])
            .collect();
        Measured {
            period,
            advance,
            knots,
            coeffs,
        }
    }

    fn from_speed(t: &[f64], speed: &[f64]) -> Measured {
        let knots: Vec<f64> = t.iter().map(|x| x - t[0]).collect();
        let mut angle = 0.0;
        let mut coeffs = Vec::with_capacity(knots.len() - 1);
        for (i, [a, b, c, d]) in Self::cubic_segments(&knots, speed).into_iter().enumerate() {
            let h = knots[i + 1] - knots[i];
            coeffs.push([angle, a, b / 2.0, c / 3.0, d / 4.0]);
            angle += h * (a + h * (b / 2.0 + h * (c / 3.0 + h * d / 4.0)));
        }
        Measured {
            period: knots[knots.len() - 1],
            advance: angle,
            knots,
            coeffs,
        }
    }

    /// The slowest and the fastest speed of the spline over one period (rad/s), each with
    /// the segment (between samples i and i + 1) where it occurs. A spline through samples
    /// that all turn forwards can still dip below them between two samples (overshoot), and
    /// a dip below zero would turn the input backwards: validation checks these extremes.
    pub fn speed_extremes(&self) -> ((usize, f64), (usize, f64)) {
        let mut slowest = (0, f64::INFINITY);
        let mut fastest = (0, f64::NEG_INFINITY);
        for (i, (c, w)) in self.coeffs.iter().zip(self.knots.windows(2)).enumerate() {
            let h = w[1] - w[0];
            let [_, c1, c2, c3, c4] = *c;
            let speed = |s: f64| c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * 4.0 * c4));
            // The speed's stationary points: roots of 2 c2 + 6 c3 s + 12 c4 s^2 inside (0, h).
            let (a, b, k) = (12.0 * c4, 6.0 * c3, 2.0 * c2);
            let mut candidates = [0.0, h, f64::NAN, f64::NAN];
            if a != 0.0 {
                let disc = b * b - 4.0 * a * k;
                if disc >= 0.0 {
                    let root = disc.sqrt();
                    candidates[2] = (-b + root) / (2.0 * a);
                    candidates[3] = (-b - root) / (2.0 * a);
                }
            } else if b != 0.0 {
                candidates[2] = -k / b;
            }
            for s in candidates.into_iter().filter(|s| (0.0..=h).contains(s)) {
                let v = speed(s);
                if v < slowest.1 {
                    slowest = (i, v);
                }
                if v > fastest.1 {
                    fastest = (i, v);
                }
            }
        }
        (slowest, fastest)
    }

    fn eval(&self, t: f64) -> InputState {
        let rel = t.max(0.0);
        let cycles = (rel / self.period).floor();
        let tau = rel - cycles * self.period;
        let last = self.coeffs.len() - 1;
        let i = self
            .knots
            .partition_point(|k| *k <= tau)
            .saturating_sub(1)
            .min(last);
        let s = tau - self.knots[i];
        let [c0, c1, c2, c3, c4] = self.coeffs[i];
        InputState {
            angle: cycles * self.advance + c0 + s * (c1 + s * (c2 + s * (c3 + s * c4))),
            speed: c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * 4.0 * c4)),
            accel: 2.0 * c2 + s * (6.0 * c3 + s * 12.0 * c4),
        }
    }
}

/// Second derivatives at the knots of the periodic cubic spline through (x, y), y[n-1] =
/// y[0]: the cyclic tridiagonal system of the spline's continuity conditions, solved with the
/// Thomas algorithm and the Sherman-Morrison correction for its two corner entries. Needs at
/// least four knots (three intervals).
fn periodic_spline_second_derivatives(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let m = n - 1; // unknowns m_0 .. m_{m-1}; m_m = m_0
    let h = |i: usize| x[i + 1] - x[i];
    let slope = |i: usize| (y[i + 1] - y[i]) / h(i);
    // Row i: h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1} = 6 (s_i - s_{i-1}),
    // indices modulo m.
    let (mut diag, mut upper, mut lower, mut rhs) =
        (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    for i in 0..m {
        let prev = (i + m - 1) % m;
        lower[i] = h(prev);
        upper[i] = h(i);
        diag[i] = 2.0 * (h(prev) + h(i));
        rhs[i] = 6.0 * (slope(i) - slope(prev));
    }
    // Corners: row 0 has lower[0] in column m-1, row m-1 has upper[m-1] in column 0.
    let (top_right, bottom_left) = (lower[0], upper[m - 1]);
    let gamma = -diag[0];
    diag[0] -= gamma;
    diag[m - 1] -= bottom_left * top_right / gamma;
    let solve = |rhs: &[f64]| -> Vec<f64> {
        let (mut c, mut d) = (vec![0.0; m], vec![0.0; m]);
        c[0] = upper[0] / diag[0];
        d[0] = rhs[0] / diag[0];
        for i in 1..m {
            let denom = diag[i] - lower[i] * c[i - 1];
            c[i] = upper[i] / denom;
            d[i] = (rhs[i] - lower[i] * d[i - 1]) / denom;
        }
        for i in (0..m - 1).rev() {
            d[i] -= c[i] * d[i + 1];
        }
        d
    };
    let sol = solve(&rhs);
    let mut u = vec![0.0; m];
    u[0] = gamma;
    u[m - 1] = bottom_left;
    let z = solve(&u);
    let factor =
        (sol[0] + top_right * sol[m - 1] / gamma) / (1.0 + z[0] + top_right * z[m - 1] / gamma);
    let mut out: Vec<f64> = sol.iter().zip(&z).map(|(s, z)| s - factor * z).collect();
    out.push(out[0]);
    out
}
