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

use crate::config::{ContactLength, FrictionArm, GearPairConfig, SqueezeLoad};
use crate::math::{acos, asin, atan, chebyshev_cubic, cos, sin, tan};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU32, Ordering};

/// Involute function inv(alpha) = tan(alpha) - alpha.
pub fn involute(alpha: f64) -> f64 {
    tan(alpha) - alpha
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
        let alpha_t = atan(tan(alpha_n) / cos(beta));
        let beta_b = asin(sin(beta) * cos(alpha_n));
        let rp = zp * mn / (2.0 * cos(beta));
        let rw = zw * mn / (2.0 * cos(beta));
        let (rbp, rbw) = (rp * cos(alpha_t), rw * cos(alpha_t));
        let a = p.centre_distance_mm * 1e-3;
        let a0 = rp + rw;
        let cos_wt = a0 * cos(alpha_t) / a;
        if !(cos_wt > cos(35f64.to_radians()) && cos_wt < cos(8f64.to_radians())) {
            return Err(format!(
                "gives a working pressure angle outside 8-35 deg: the reference centre distance \
                 of this pair is {:.3} mm, got {} mm",
                a0 * 1e3,
                p.centre_distance_mm
            ));
        }
        let alpha_wt = acos(cos_wt);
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
        let line = a * sin(alpha_wt);
        let rho_e = (rap * rap - rbp * rbp).sqrt();
        let rho_a = line - (raw * raw - rbw * rbw).sqrt();
        if rho_a <= 0.0 || rho_e >= line {
            return Err(
                "gives involute interference: the path of contact leaves the line of action \
                 between the base-circle tangent points (adjust profile shifts or centre distance)"
                    .to_string(),
            );
        }
        let base_pitch = PI * mn * cos(alpha_t) / cos(beta);
        let eps_alpha = (rho_e - rho_a) / base_pitch;
        let eps_beta = p.face_width_mm * 1e-3 * tan(beta_b) / base_pitch;
        if eps_alpha + eps_beta < 1.0 {
            return Err(format!(
                "gives a total contact ratio of {:.3}; at least 1 is needed",
                eps_alpha + eps_beta
            ));
        }
        let psi_b =
            (PI / 2.0 + 2.0 * p.pinion_profile_shift * tan(alpha_n)) / zp + involute(alpha_t);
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
        self.face_width * tan(self.beta_b) / self.base_pitch
    }

    /// Mesh frequency at pinion speed `omega_p` (rad/s): z_p times the rotational frequency.
    pub fn mesh_frequency_hz(&self, omega_p: f64) -> f64 {
        f64::from(self.teeth.0) * omega_p / (2.0 * PI)
    }

    /// Equivalent radius of curvature in the normal plane at pinion curvature radius `rho_p`:
    /// r_eq = rho_p rho_w / (rho_p + rho_w) / cos(beta_b).
    pub fn equivalent_radius(&self, rho_p: f64) -> f64 {
        let rho_w = self.line_of_action - rho_p;
        rho_p * rho_w / (self.line_of_action * cos(self.beta_b))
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
    /// Moment arm of the friction force (eq 15).
    friction_arm: FrictionArm,
    /// Factor on the squeeze sum: 1 for the inlet half of eq 12, 2 for the whole film.
    squeeze_extent: f64,
}

/// Two-point Gauss-Legendre abscissae on [-1, 1].
const GAUSS: f64 = 0.577_350_269_189_625_8;

impl ContactModel {
    /// Prepares the contact model of a mesh.
    pub fn new(geometry: MeshGeometry, mode: ContactLength) -> ContactModel {
        let spread = geometry.face_width * tan(geometry.beta_b);
        // A spur pair (beta_b = 0) has straight contact lines across the face.
        let mode = if spread < 1e-9 {
            ContactLength::Constant
        } else {
            mode
        };
        ContactModel {
            length_per_rho: 1.0 / sin(geometry.beta_b).max(1e-12),
            pair_length: geometry.face_width / cos(geometry.beta_b),
            spread,
            mode,
            geometry,
            friction_arm: FrictionArm::ContactRadius,
            squeeze_extent: 1.0,
        }
    }

    /// The same contacts with the friction arm of eq 15 and the squeeze extent of eq 12
    /// chosen by `physics.friction_arm` and `physics.squeeze_load` (the defaults are the
    /// paper's reading: contact radius, inlet half).
    pub fn with_film_options(mut self, arm: FrictionArm, squeeze: SqueezeLoad) -> ContactModel {
        self.friction_arm = arm;
        self.squeeze_extent = match squeeze {
            SqueezeLoad::InletHalf => 1.0,
            SqueezeLoad::WholeFilm => 2.0,
        };
        self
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
        let cos_bb = cos(g.beta_b);
        let line = g.line_of_action;
        let arm = self.friction_arm;
        let squeeze_extent = self.squeeze_extent;
        let mut add_point = |rho_p: f64, weight: f64| {
            let rho_w = line - rho_p;
            let r_eq = rho_p * rho_w / (line * cos_bb);
            let sq = r_eq.sqrt();
            let (r_cw, r_cp) = match arm {
                FrictionArm::ContactRadius => (
                    (rbw * rbw + rho_w * rho_w).sqrt(),
                    (rbp * rbp + rho_p * rho_p).sqrt(),
                ),
                FrictionArm::CurvatureRadius => (rho_w, rho_p),
            };
            sums.s_up += weight * r_eq * rho_p * 0.5;
            sums.s_uw += weight * r_eq * rho_w * 0.5;
            sums.s_sq += squeeze_extent * weight * r_eq * sq;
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

/// Names of the sums of [`FlankSums`] in table order.
const SUM_COUNT: usize = 8;

fn sums_to_array(s: &FlankSums) -> [f64; SUM_COUNT] {
    [
        s.s_up, s.s_uw, s.s_sq, s.f_wp, s.f_ww, s.f_pp, s.f_pw, s.length,
    ]
}

fn array_to_sums(a: &[f64; SUM_COUNT]) -> FlankSums {
    FlankSums {
        s_up: a[0],
        s_uw: a[1],
        s_sq: a[2],
        f_wp: a[3],
        f_ww: a[4],
        f_pp: a[5],
        f_pw: a[6],
        length: a[7],
    }
}

/// One cell of a [`FlankTable`]: a cubic in the local coordinate s in [0, 1] per sum.
#[derive(Debug, Clone, Copy)]
struct Cell {
    /// 1 / width, 1/m.
    inv_width: f64,
    /// Monomial coefficients c0 + s (c1 + s (c2 + s c3)) of the sums, by power: `coef[j][k]`
    /// is c_j of sum k (this layout lets the compiler evaluate all sums at once in SIMD).
    coef: [[f64; SUM_COUNT]; 4],
}

impl Cell {
    /// Every sum at local coordinate `s`.
    #[inline(always)]
    fn values(&self, s: f64) -> [f64; SUM_COUNT] {
        let c = &self.coef;
        std::array::from_fn(|k| c[0][k] + s * (c[1][k] + s * (c[2][k] + s * c[3][k])))
    }
}

/// The flank sums of one flank tabulated over one mesh cycle, so that an evaluation of the
/// equations of motion costs one table look-up per flank instead of a walk over the contact
/// lines with their square roots.
///
/// The sums are periodic in the phase `p` (the position of the contact-line lattice along the
/// path of contact, modulo the base pitch) and smooth between a few breakpoints per cycle
/// (where an end of a contact line crosses an end of the path of contact, or, with the
/// constant contact length, where a pair enters or leaves). The table splits the cycle at
/// those breakpoints and into cells of at most `period / cells` in between; in each cell every
/// sum is the cubic through the exact sums at the four Chebyshev points of the cell, so that a
/// kink or jump is never smoothed over and the interpolation error is of fourth order in the
/// cell width (relative error about 1e-10 at the default 64 cells per cycle; tested in
/// `model/tests/contact_table.rs`). The derivative with respect to the pinion angle comes from
/// the same cubics.
#[derive(Debug, Clone)]
pub struct FlankTable {
    /// Base pitch p_bt: the period in phase, m.
    period: f64,
    /// 1 / period, 1/m.
    inv_period: f64,
    /// Phase at theta = 0, m.
    phase0: f64,
    /// dp/dtheta: +r_bp on the drive flank, -r_bp on the coast flank, m/rad.
    phase_rate: f64,
    /// Phase at the start of each cell, m (kept apart from the coefficients so that the
    /// search touches few cache lines), and +inf after the last.
    starts: Vec<f64>,
    cells: Vec<Cell>,
    /// For each of `bins` equal bins of the period, the first cell that overlaps it.
    bin_cell: Vec<u32>,
    inv_bin_width: f64,
    /// The cell of the last look-up, tried first (see [`CellHint`]).
    hint: CellHint,
}

/// The cell a [`FlankTable`] found last. Between two evaluations of a run the phase moves by
/// about half a cell (forwards on the drive flank, backwards on the coast flank), so the next
/// look-up usually lands in that cell or a neighbour; trying those first replaces the
/// dependent loads of the bin search by comparisons whose operands are already in cache. The
/// hint changes only the search, never the cell found (each phase lies in exactly one cell),
/// so results do not depend on it. Relaxed atomics keep the table shareable between threads;
/// on x86-64 they are plain moves.
#[derive(Debug, Default)]
struct CellHint(AtomicU32);

impl CellHint {
    #[inline(always)]
    fn get(&self) -> usize {
        self.0.load(Ordering::Relaxed) as usize
    }

    #[inline(always)]
    fn set(&self, cell: usize) {
        // A table has a few hundred cells: the index fits.
        self.0.store(cell as u32, Ordering::Relaxed);
    }
}

impl Clone for CellHint {
    fn clone(&self) -> Self {
        CellHint(AtomicU32::new(self.0.load(Ordering::Relaxed)))
    }
}

/// Default number of cells per mesh cycle of a [`FlankTable`].
pub const DEFAULT_TABLE_CELLS: usize = 64;

impl FlankTable {
    /// Tabulates the sums of `flank` of `contact` with about `cells` cells per mesh cycle.
    pub fn new(contact: &ContactModel, flank: Flank, cells: usize) -> FlankTable {
        let g = &contact.geometry;
        let pbt = g.base_pitch;
        let rbp = g.base_radius.0;
        let (sign, band_offset) = match flank {
            Flank::Drive => (1.0, 0.0),
            Flank::Coast => (-1.0, -contact.spread),
        };
        let start = g.rho_a - contact.spread;
        // flank_sums(theta) depends on theta only through this phase in [0, pbt).
        let phase0 = rbp * (g.alpha_wt + g.psi_b) + band_offset - start;
        let phase_rate = sign * rbp;
        // The exact sums at phase p: the theta that gives p.
        let exact = |p: f64| contact.flank_sums(flank, (p - phase0) / phase_rate);
        let spread = contact.spread;
        let mut breaks: Vec<f64> = [
            g.rho_a,
            g.rho_e,
            g.rho_a - spread,
            g.rho_e - spread,
            g.rho_a - 0.5 * spread,
            g.rho_e - 0.5 * spread,
        ]
        .iter()
        .map(|x| (x - start).rem_euclid(pbt))
        .chain([0.0, pbt])
        .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12 * pbt);
        let target = pbt / cells.max(4) as f64;
        let (nodes, inverse) = chebyshev_cubic();
        let mut table_cells = Vec::new();
        let mut starts = Vec::new();
        for w in breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b - a <= 0.0 {
                continue;
            }
            let n = ((b - a) / target).ceil().max(1.0) as usize;
            let width = (b - a) / n as f64;
            for i in 0..n {
                let x0 = a + i as f64 * width;
                let samples: [[f64; SUM_COUNT]; 4] =
                    std::array::from_fn(|j| sums_to_array(&exact(x0 + nodes[j] * width)));
                let mut coef = [[0.0; SUM_COUNT]; 4];
                for k in 0..SUM_COUNT {
                    let y = nalgebra::Vector4::from_fn(|j, _| samples[j][k]);
                    let c = inverse * y;
                    for (power, row) in coef.iter_mut().enumerate() {
                        row[k] = c[power];
                    }
                }
                starts.push(x0);
                table_cells.push(Cell {
                    inv_width: 1.0 / width,
                    coef,
                });
            }
        }
        // Bins narrower than the narrowest cell hold at most one cell start each, so that the
        // look-up is one compare (a few cells squeezed between close breakpoints may make
        // that too many bins; they are capped and the look-up then walks on).
        let narrowest = starts
            .windows(2)
            .map(|w| w[1] - w[0])
            .chain([pbt - starts.last().copied().unwrap_or(0.0)])
            .fold(pbt, f64::min);
        let bins = ((pbt / narrowest).ceil() as usize + 1)
            .clamp(2 * table_cells.len(), 16 * table_cells.len());
        let bin_width = pbt / bins as f64;
        let mut bin_cell = Vec::with_capacity(bins);
        let mut c = 0usize;
        for i in 0..bins {
            let x = i as f64 * bin_width;
            while c + 1 < starts.len() && starts[c + 1] <= x {
                c += 1;
            }
            bin_cell.push(c as u32);
        }
        // A sentinel start past the end: the look-up compares with the next start unguarded.
        starts.push(f64::INFINITY);
        FlankTable {
            period: pbt,
            inv_period: 1.0 / pbt,
            phase0,
            phase_rate,
            starts,
            cells: table_cells,
            bin_cell,
            inv_bin_width: 1.0 / bin_width,
            hint: CellHint::default(),
        }
    }

    /// The cell and local coordinate of pinion angle `theta`.
    #[inline(always)]
    fn locate(&self, theta: f64) -> (&Cell, f64) {
        let x = self.phase0 + self.phase_rate * theta;
        // x mod period; the truncating cast is one instruction where floor() is a call.
        let mut p = x - (x * self.inv_period) as i64 as f64 * self.period;
        if p < 0.0 {
            p += self.period;
        }
        if !(0.0..self.period).contains(&p) {
            p = p.clamp(0.0, self.period * (1.0 - f64::EPSILON));
        }
        // The last cell or a neighbour, else the bins. `starts` ends with +inf, so
        // `starts[h + 1]` is in bounds and `starts[h + 2]` is read only when it is.
        let h = self.hint.get();
        let c = if self.starts[h] <= p {
            if p < self.starts[h + 1] {
                h
            } else if p < self.starts[h + 2] {
                h + 1
            } else {
                self.search(p)
            }
        } else if h > 0 && self.starts[h - 1] <= p {
            h - 1
        } else {
            self.search(p)
        };
        self.hint.set(c);
        let cell = &self.cells[c];
        (cell, (p - self.starts[c]) * cell.inv_width)
    }

    /// The cell holding phase `p` in [0, period), by the bins.
    #[inline]
    fn search(&self, p: f64) -> usize {
        let bin = ((p * self.inv_bin_width) as usize).min(self.bin_cell.len() - 1);
        let mut c = self.bin_cell[bin] as usize;
        // Branch-free for the one start a bin may hold (the outcome is a coin toss, which a
        // branch would mispredict half the time); the loop is for capped bins only.
        c += usize::from(self.starts[c + 1] <= p);
        while self.starts[c + 1] <= p {
            c += 1;
        }
        c
    }

    /// The sums at pinion angle `theta` (rad, driving sense).
    #[inline(always)]
    pub fn sums(&self, theta: f64) -> FlankSums {
        let (cell, s) = self.locate(theta);
        array_to_sums(&cell.values(s))
    }

    /// The sums and their derivatives with respect to the pinion angle, per rad.
    #[inline]
    pub fn sums_and_derivative(&self, theta: f64) -> (FlankSums, FlankSums) {
        let (cell, s) = self.locate(theta);
        let scale = cell.inv_width * self.phase_rate;
        let v = cell.values(s);
        let c = &cell.coef;
        let d =
            std::array::from_fn(|k| scale * (c[1][k] + s * (2.0 * c[2][k] + s * 3.0 * c[3][k])));
        (array_to_sums(&v), array_to_sums(&d))
    }

    /// Number of cells (for tests and benchmarks).
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }
}
