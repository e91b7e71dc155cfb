//! Involute helical gear geometry and the tooth-pair contacts along the mesh cycle
//! (MODEL.md sections 2 and 3, paper section 2).
//!
//! Conventions. In the transverse plane the line of action runs from the pinion's base-circle
//! tangent point T1 to the wheel's T2, a length `a sin(alpha_wt)`. A contact point is located
//! by its distance `rho_p` from T1 (the pinion's radius of curvature there); the wheel's is
//! `rho_w = a sin(alpha_wt) - rho_p`. The path of contact runs from A (`rho_a`, where the
//! wheel tip cuts the line of action) to E (`rho_e`, the pinion tip).
//!
//! The pinion angle `theta` is measured in its driving sense, with `theta = 0` when one pinion
//! tooth is centred on the line of centres. At the face z = 0 the drive-flank contacts then
//! lie at `rho = r_bp (alpha_wt + psi_b + theta) + k p_bt` and the coast-flank contacts, by
//! the tooth's mirror symmetry, at `rho = r_bp (alpha_wt + psi_b - theta) + k p_bt`
//! (`psi_b` the half tooth-thickness angle of the pinion at its base circle). Along the face
//! the helix moves a contact line by `tan(beta_b)` per unit width, forwards on the drive
//! flank and backwards on the coast flank.

use crate::config::{ContactLength, GearPairConfig};
use std::f64::consts::PI;

/// Involute function inv(alpha) = tan(alpha) - alpha.
pub fn involute(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

/// The fixed geometry of one gear pair, SI, computed once per run.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshGeometry {
    /// Normal module, m.
    pub normal_module: f64,
    /// Pinion and wheel tooth numbers.
    pub teeth: (u32, u32),
    /// Normal pressure angle, rad.
    pub alpha_n: f64,
    /// Reference helix angle, rad.
    pub beta: f64,
    /// Base helix angle, rad: sin(beta_b) = sin(beta) cos(alpha_n).
    pub beta_b: f64,
    /// Transverse pressure angle, rad: tan(alpha_t) = tan(alpha_n) / cos(beta).
    pub alpha_t: f64,
    /// Working transverse pressure angle, rad, from the centre distance.
    pub alpha_wt: f64,
    /// Face width, m.
    pub face_width: f64,
    /// Working centre distance, m.
    pub centre_distance: f64,
    /// Reference (pitch) radii of pinion and wheel, m.
    pub pitch_radius: (f64, f64),
    /// Base radii of pinion and wheel, m.
    pub base_radius: (f64, f64),
    /// Tip radii of pinion and wheel, m.
    pub tip_radius: (f64, f64),
    /// Transverse base pitch p_bt, m.
    pub base_pitch: f64,
    /// Pinion curvature radius at the start of contact A, m.
    pub rho_a: f64,
    /// Pinion curvature radius at the end of contact E, m.
    pub rho_e: f64,
    /// Length of the line of action between the tangent points, a sin(alpha_wt), m.
    pub line_of_action: f64,
    /// Pinion base half tooth-thickness angle psi_b, rad.
    pub psi_b: f64,
}

impl MeshGeometry {
    /// Computes the geometry; an error message says why a pair cannot mesh.
    pub fn new(p: &GearPairConfig) -> Result<MeshGeometry, String> {
        let mn = p.normal_module_mm * 1e-3;
        let (zp, zw) = (f64::from(p.pinion_teeth), f64::from(p.wheel_teeth));
        let alpha_n = p.normal_pressure_angle_deg.to_radians();
        let beta = p.helix_angle_deg.to_radians();
        let alpha_t = (alpha_n.tan() / beta.cos()).atan();
        let beta_b = (beta.sin() * alpha_n.cos()).asin();
        let rp = zp * mn / (2.0 * beta.cos());
        let rw = zw * mn / (2.0 * beta.cos());
        let (rbp, rbw) = (rp * alpha_t.cos(), rw * alpha_t.cos());
        let a = p.centre_distance_mm * 1e-3;
        let a0 = rp + rw;
        let cos_wt = a0 * alpha_t.cos() / a;
        if !(cos_wt > 35f64.to_radians().cos() && cos_wt < 8f64.to_radians().cos()) {
            return Err(format!(
                "gives a working pressure angle outside 8-35 deg: the reference centre distance \
                 of this pair is {:.3} mm, got {} mm",
                a0 * 1e3,
                p.centre_distance_mm
            ));
        }
        let alpha_wt = cos_wt.acos();
        let ha = p.addendum_coefficient;
        let rap = rp + mn * (ha + p.pinion_profile_shift);
        let raw = rw + mn * (ha + p.wheel_profile_shift);
        let rfp = rp - mn * (1.25 - p.pinion_profile_shift);
        let rfw = rw - mn * (1.25 - p.wheel_profile_shift);
        if rap + rfw > a || raw + rfp > a {
            return Err(format!(
                "is too small for the tip circles: a tip would touch the mating root circle \
                 (need at least {:.3} mm)",
                (rap + rfw).max(raw + rfp) * 1e3
            ));
        }
        let line = a * alpha_wt.sin();
        let rho_e = (rap * rap - rbp * rbp).sqrt();
        let rho_a = line - (raw * raw - rbw * rbw).sqrt();
        if rho_a <= 0.0 || rho_e >= line {
            return Err(
                "gives involute interference: the path of contact leaves the line of action \
                 between the base-circle tangent points (adjust profile shifts or centre distance)"
                    .to_string(),
            );
        }
        let base_pitch = PI * mn * alpha_t.cos() / beta.cos();
        let eps_alpha = (rho_e - rho_a) / base_pitch;
        let eps_beta = p.face_width_mm * 1e-3 * beta_b.tan() / base_pitch;
        if eps_alpha + eps_beta < 1.0 {
            return Err(format!(
                "gives a total contact ratio of {:.3}; at least 1 is needed",
                eps_alpha + eps_beta
            ));
        }
        let psi_b =
            (PI / 2.0 + 2.0 * p.pinion_profile_shift * alpha_n.tan()) / zp + involute(alpha_t);
        Ok(MeshGeometry {
            normal_module: mn,
            teeth: (p.pinion_teeth, p.wheel_teeth),
            alpha_n,
            beta,
            beta_b,
            alpha_t,
            alpha_wt,
            face_width: p.face_width_mm * 1e-3,
            centre_distance: a,
            pitch_radius: (rp, rw),
            base_radius: (rbp, rbw),
            tip_radius: (rap, raw),
            base_pitch,
            rho_a,
            rho_e,
            line_of_action: line,
            psi_b,
        })
    }

    /// Transverse contact ratio eps_alpha = (length of path of contact) / p_bt.
    pub fn transverse_contact_ratio(&self) -> f64 {
        (self.rho_e - self.rho_a) / self.base_pitch
    }

    /// Overlap ratio eps_beta = b tan(beta_b) / p_bt.
    pub fn overlap_ratio(&self) -> f64 {
        self.face_width * self.beta_b.tan() / self.base_pitch
    }

    /// Mesh frequency at pinion speed `omega_p` (rad/s): z_p times the rotational frequency.
    pub fn mesh_frequency_hz(&self, omega_p: f64) -> f64 {
        f64::from(self.teeth.0) * omega_p / (2.0 * PI)
    }

    /// Equivalent radius of curvature in the normal plane at pinion curvature radius `rho_p`:
    /// r_eq = rho_p rho_w / (rho_p + rho_w) / cos(beta_b).
    pub fn equivalent_radius(&self, rho_p: f64) -> f64 {
        let rho_w = self.line_of_action - rho_p;
        rho_p * rho_w / (self.line_of_action * self.beta_b.cos())
    }
}

/// Geometric sums over the contact points of one flank, weighted by contact length. They
/// depend on the pinion angle only; the film laws combine them with speeds and the gap
/// (see [`crate::film`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlankSums {
    /// sum L r_eq rho_p / 2 (m^3): the rolling term's share of the pinion speed,
    /// sum L r_eq u = omega_p * s_up + omega_w * s_uw.
    pub s_up: f64,
    /// sum L r_eq rho_w / 2 (m^3): the rolling term's share of the wheel speed.
    pub s_uw: f64,
    /// sum L r_eq^1.5 (m^2.5): the squeeze term.
    pub s_sq: f64,
    /// sum L sqrt(r_eq) r_cw rho_p (m^3.5): friction torque on the wheel, pinion-speed share.
    pub f_wp: f64,
    /// sum L sqrt(r_eq) r_cw rho_w (m^3.5): friction torque on the wheel, wheel-speed share.
    pub f_ww: f64,
    /// sum L sqrt(r_eq) r_cp rho_p (m^3.5): friction torque on the pinion, pinion-speed share.
    pub f_pp: f64,
    /// sum L sqrt(r_eq) r_cp rho_w (m^3.5): friction torque on the pinion, wheel-speed share.
    pub f_pw: f64,
    /// Total contact length sum L (m).
    pub length: f64,
}

/// Which flank of the wheel tooth: drive (pinion pushes wheel forwards) or coast.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flank {
    /// The pinion's leading flank pushes the wheel in its driving sense.
    Drive,
    /// The opposite flank pair: the wheel's leading flank meets the pinion's trailing one.
    Coast,
}

/// Precomputed contact model of one mesh: everything about the contact lines that does not
/// change during a run.
#[derive(Debug, Clone)]
pub struct ContactModel {
    geometry: MeshGeometry,
    mode: ContactLength,
    /// b tan(beta_b): transverse spread of one contact line across the face, m.
    spread: f64,
    /// 1 / sin(beta_b): contact length per unit of transverse extent.
    length_per_rho: f64,
    /// b / cos(beta_b): the constant length of one pair (option), m.
    pair_length: f64,
}

/// Two-point Gauss-Legendre abscissae on [-1, 1].
const GAUSS: f64 = 0.577_350_269_189_625_8;

impl ContactModel {
    /// Prepares the contact model of a mesh.
    pub fn new(geometry: MeshGeometry, mode: ContactLength) -> ContactModel {
        let spread = geometry.face_width * geometry.beta_b.tan();
        // A spur pair (beta_b = 0) has straight contact lines across the face.
        let mode = if spread < 1e-9 {
            ContactLength::Constant
        } else {
            mode
        };
        ContactModel {
            length_per_rho: 1.0 / geometry.beta_b.sin().max(1e-12),
            pair_length: geometry.face_width / geometry.beta_b.cos(),
            spread,
            mode,
            geometry,
        }
    }

    /// The mesh geometry.
    pub fn geometry(&self) -> &MeshGeometry {
        &self.geometry
    }

    /// Sums over the contacts of `flank` with the pinion at angle `theta` (rad, driving sense).
    pub fn flank_sums(&self, flank: Flank, theta: f64) -> FlankSums {
        let g = &self.geometry;
        let (rbp, rbw) = g.base_radius;
        let sign = match flank {
            Flank::Drive => 1.0,
            Flank::Coast => -1.0,
        };
        // Position of a contact line at face z = 0, then the start of its band
        // [u, u + spread] of transverse positions across the face.
        let rho0 = rbp * (g.alpha_wt + g.psi_b + sign * theta);
        let band_offset = match flank {
            Flank::Drive => 0.0,
            Flank::Coast => -self.spread,
        };
        let pbt = g.base_pitch;
        let start = g.rho_a - self.spread;
        // First band start at or above `start`.
        let phase = (rho0 + band_offset - start).rem_euclid(pbt);
        let mut u = start + phase;
        let mut sums = FlankSums::default();
        let cos_bb = g.beta_b.cos();
        let line = g.line_of_action;
        let mut add_point = |rho_p: f64, weight: f64| {
            let rho_w = line - rho_p;
            let r_eq = rho_p * rho_w / (line * cos_bb);
            let sq = r_eq.sqrt();
            let r_cw = (rbw * rbw + rho_w * rho_w).sqrt();
            let r_cp = (rbp * rbp + rho_p * rho_p).sqrt();
            sums.s_up += weight * r_eq * rho_p * 0.5;
            sums.s_uw += weight * r_eq * rho_w * 0.5;
            sums.s_sq += weight * r_eq * sq;
            sums.f_wp += weight * sq * r_cw * rho_p;
            sums.f_ww += weight * sq * r_cw * rho_w;
            sums.f_pp += weight * sq * r_cp * rho_p;
            sums.f_pw += weight * sq * r_cp * rho_w;
            sums.length += weight;
        };
        while u < g.rho_e {
            match self.mode {
                ContactLength::Helical => {
                    let lo = u.max(g.rho_a);
                    let hi = (u + self.spread).min(g.rho_e);
                    if hi > lo {
                        let half = 0.5 * (hi - lo);
                        let mid = 0.5 * (hi + lo);
                        let w = half * self.length_per_rho; // each Gauss point carries L/2
                        add_point(mid - GAUSS * half, w);
                        add_point(mid + GAUSS * half, w);
                    }
                }
                ContactLength::Constant => {
                    let mid = u + 0.5 * self.spread;
                    if mid >= g.rho_a && mid < g.rho_e {
                        add_point(mid, self.pair_length);
                    }
                }
            }
            u += pbt;
        }
        sums
    }
}
