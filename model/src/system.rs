//! Assembly of the equations of motion (paper eqs 1-11): the only place where the forces meet.
//!
//! Degrees of freedom of the gearbox (`N = 11`), in this order: `phi_1` (1st wheel with the
//! reverse pinion), `phi_2` .. `phi_6`, `phi_rev`, `x1`, `y1`, `x2`, `y2`. Angles are measured
//! in each gear's own driving sense; lateral displacements in each shaft's local frame, x
//! from the input-shaft axis to the shaft's axis, y = z cross x, z the axis about which the
//! input shaft turns positively. Output shaft 2 lies at the angle gamma from shaft 1 (counted
//! in the input's sense of rotation), fixed by the three centre distances.
//!
//! Each film gap is linear in the coordinates (MODEL.md section 3):
//!
//! ```text
//! h_drive = j/2 - cos(beta_b) (r_bp theta_p - r_bw theta_w) + cos(beta_b) (d_w - d_p) . e_drive
//! h_coast = j/2 + cos(beta_b) (r_bp theta_p - r_bw theta_w) + cos(beta_b) (d_w - d_p) . e_coast
//! ```
//!
//! with `e_drive`, `e_coast` the transverse directions in which each film pushes the wheel:
//! both lean away from the pinion, mirrored about the line of centres, so that moving a shaft
//! away from the input opens both films. A film of reaction W then contributes the generalised
//! force `W dh/dq` to every coordinate q.

use crate::bearing::BearingLaw;
use crate::config::{GearPairConfig, Gearbox, MeshId, PhysicsOptions};
use crate::excitation::{Excitation, InputState};
use crate::film::{self, FilmReaction};
use crate::gear::{ContactModel, Flank, MeshGeometry};
use nalgebra::{SMatrix, SVector, Vector2};

/// Number of degrees of freedom of the gearbox model.
pub const GEARBOX_DOF: usize = 11;
/// Names of the gearbox degrees of freedom, in state order.
pub const DOF_NAMES: [&str; GEARBOX_DOF] = [
    "phi_1", "phi_2", "phi_3", "phi_4", "phi_5", "phi_6", "phi_rev", "x1", "y1", "x2", "y2",
];
/// Largest number of films (two flanks per mesh).
pub const MAX_FLANKS: usize = 14;
/// Largest number of bearing force channels (4 bearings x 2 axes x 2 shafts).
pub const MAX_BEARING_CHANNELS: usize = 16;

/// The state of one film at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FilmState {
    /// Gap h, m (may fall below the floor numerically; the load is evaluated at the floor).
    pub h: f64,
    /// dh/dt, m/s.
    pub h_dot: f64,
    /// Normal load W on the flank, N.
    pub load: f64,
    /// Film stiffness of the rolling term |dW/dh| = 2 eta0 sum(L r_eq u) / h^2, N/m (the
    /// quantity the linearised model averages, paper eq 19).
    pub rolling_stiffness: f64,
}

/// Everything one evaluation of the equations of motion gives.
#[derive(Debug, Clone)]
pub struct Evaluation<const N: usize> {
    /// Generalised forces F(t, q, v) (N or N m), so that M a = F.
    pub force: SVector<f64, N>,
    /// Tangent stiffness -dF/dq.
    pub stiffness: SMatrix<f64, N, N>,
    /// Tangent damping -dF/dv.
    pub damping: SMatrix<f64, N, N>,
    /// Films, two per mesh (drive, coast), in mesh order.
    pub films: [FilmState; MAX_FLANKS],
    /// Number of films in use.
    pub film_count: usize,
    /// Bearing reactions passed to the housing, N, in channel order.
    pub bearing_forces: [f64; MAX_BEARING_CHANNELS],
    /// Number of bearing channels in use.
    pub bearing_count: usize,
    /// The input-shaft state used.
    pub input: InputState,
}

impl<const N: usize> Default for Evaluation<N> {
    fn default() -> Self {
        Evaluation {
            force: SVector::zeros(),
            stiffness: SMatrix::zeros(),
            damping: SMatrix::zeros(),
            films: [FilmState::default(); MAX_FLANKS],
            film_count: 0,
            bearing_forces: [0.0; MAX_BEARING_CHANNELS],
            bearing_count: 0,
            input: InputState::default(),
        }
    }
}

/// A second-order system M a = F(t, q, v) with diagonal mass, as the integrators see it.
pub trait Dynamics<const N: usize> {
    /// The diagonal of the mass matrix (kg or kg m^2).
    fn mass(&self) -> SVector<f64, N>;
    /// A length per unit of each coordinate (m per rad for angles: the base radius), used to
    /// express errors and tolerances as displacements.
    fn length_scale(&self) -> SVector<f64, N>;
    /// Evaluates forces (and, if `jacobian`, the tangents) at (t, q, v).
    fn evaluate(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
        jacobian: bool,
        out: &mut Evaluation<N>,
    );
    /// The film floor, m (0 for systems without films).
    fn film_floor(&self) -> f64 {
        0.0
    }
}

/// Where the pinion of a mesh sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pinion {
    /// On the input shaft: its angle is prescribed.
    Input,
    /// On a degree of freedom (the reverse pinion turns with wheel 1).
    Dof(usize),
}

/// One mesh with everything fixed precomputed.
#[derive(Debug, Clone)]
pub struct MeshModel<const N: usize> {
    /// Which pair.
    pub id: MeshId,
    contact: ContactModel,
    pinion: Pinion,
    wheel: usize,
    half_backlash: f64,
    /// dh/dq of the drive and coast films.
    gradient: [SVector<f64, N>; 2],
    /// dh/d(phi_in) of the drive and coast films (input pinions only).
    input_gradient: [f64; 2],
    friction_factor: f64,
}

impl<const N: usize> MeshModel<N> {
    /// The contact model of the mesh.
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }
    /// dh/dq of the drive (0) and coast (1) films.
    pub fn gradient(&self, flank: usize) -> &SVector<f64, N> {
        &self.gradient[flank]
    }
    /// The wheel's degree of freedom.
    pub fn wheel(&self) -> usize {
        self.wheel
    }
    /// Where the pinion sits.
    pub fn pinion(&self) -> Pinion {
        self.pinion
    }
    /// Half the normal backlash, m.
    pub fn half_backlash(&self) -> f64 {
        self.half_backlash
    }
}

/// A bearing acting on one lateral coordinate.
#[derive(Debug, Clone)]
struct BearingModel {
    dof: usize,
    law: BearingLaw,
}

/// The assembled system: N coordinates, its meshes, wheels, bearings and input.
#[derive(Debug, Clone)]
pub struct System<const N: usize> {
    mass: SVector<f64, N>,
    length_scale: SVector<f64, N>,
    meshes: Vec<MeshModel<N>>,
    /// (dof, Petrov viscous coefficient) of each idle wheel.
    drags: Vec<(usize, f64)>,
    bearings: Vec<BearingModel>,
    /// Names of the bearing channels (`a_x`, `a_y`, ...).
    bearing_names: Vec<String>,
    excitation: Excitation,
    eta0: f64,
    physics: PhysicsOptions,
    film_floor: f64,
}

/// The unit vectors (x, y) of a frame in the global plane.
type Frame = (Vector2<f64>, Vector2<f64>);

fn frame(angle: f64) -> Frame {
    let (s, c) = angle.sin_cos();
    (Vector2::new(c, s), Vector2::new(-s, c))
}

/// Viscosity of the configured lubricant, Pa s.
pub fn viscosity(gearbox: &Gearbox) -> f64 {
    let l = &gearbox.config().lubricant;
    match (&l.viscosity_pa_s, &l.viscosity_temperature) {
        (Some(eta), _) => *eta,
        (None, Some(vt)) => film::walther_viscosity(vt),
        (None, None) => unreachable!("validated lubricant"),
    }
}

/// Angle of output shaft 2 from output shaft 1 about the input axis, rad (law of cosines on
/// the three centre distances).
pub fn shaft_2_angle(gearbox: &Gearbox) -> f64 {
    let p = &gearbox.config().gear_pairs;
    let (a1, a2, ar) = (
        p.first.centre_distance_mm,
        p.fifth.centre_distance_mm,
        p.reverse.centre_distance_mm,
    );
    ((a1 * a1 + a2 * a2 - ar * ar) / (2.0 * a1 * a2))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Needle-bearing Petrov coefficient of a pair's wheel, N m s.
pub fn needle_coefficient(pair: &GearPairConfig, eta0: f64) -> f64 {
    let n = &pair.needle_bearing;
    film::petrov_drag_coefficient(
        eta0,
        n.shaft_radius_mm * 1e-3,
        n.length_mm * 1e-3,
        n.radial_clearance_um * 1e-6,
    )
}

/// Lateral attachment of a gear: its shaft's (x, y) coordinates and frame.
#[derive(Debug, Clone, Copy)]
pub struct Lateral {
    /// Degrees of freedom of the shaft's x and y.
    pub dofs: (usize, usize),
    /// The shaft's local frame in the global plane.
    pub frame: (Vector2<f64>, Vector2<f64>),
}

/// What it takes to build one mesh.
#[derive(Debug, Clone, Copy)]
pub struct MeshSpec<'a> {
    /// Which pair.
    pub id: MeshId,
    /// Its configuration.
    pub pair: &'a GearPairConfig,
    /// Where the pinion sits.
    pub pinion: Pinion,
    /// The wheel's angle coordinate.
    pub wheel: usize,
    /// The pinion's shaft, if it moves laterally.
    pub pinion_lateral: Option<Lateral>,
    /// The wheel's shaft, if it moves laterally.
    pub wheel_lateral: Option<Lateral>,
    /// Unit vector of the line of centres, pinion to wheel, global frame.
    pub centre_line: Vector2<f64>,
    /// Whether the pinion turns positively (counter-clockwise) about z.
    pub pinion_ccw: bool,
}

impl<const N: usize> MeshModel<N> {
    /// Builds a mesh; the pair must have been validated.
    pub fn new(spec: MeshSpec<'_>, physics: &PhysicsOptions) -> MeshModel<N> {
        let geometry = MeshGeometry::new(spec.pair).expect("validated gear pair");
        let cb = geometry.beta_b.cos();
        let (rbp, rbw) = geometry.base_radius;
        let (s, c) = geometry.alpha_wt.sin_cos();
        let u = spec.centre_line;
        let v = Vector2::new(-u.y, u.x);
        let turn = if spec.pinion_ccw { 1.0 } else { -1.0 };
        // Directions in which the drive and coast films push the wheel (global frame).
        let e = [s * u + turn * c * v, s * u - turn * c * v];
        let mut gradient = [SVector::<f64, N>::zeros(); 2];
        let mut input_gradient = [0.0; 2];
        for (k, sign) in [(0, -1.0), (1, 1.0)] {
            let g = &mut gradient[k];
            g[spec.wheel] -= sign * cb * rbw;
            match spec.pinion {
                Pinion::Input => input_gradient[k] = sign * cb * rbp,
                Pinion::Dof(i) => g[i] += sign * cb * rbp,
            }
            if let Some(l) = spec.wheel_lateral {
                g[l.dofs.0] += cb * e[k].dot(&l.frame.0);
                g[l.dofs.1] += cb * e[k].dot(&l.frame.1);
            }
            if let Some(l) = spec.pinion_lateral {
                g[l.dofs.0] -= cb * e[k].dot(&l.frame.0);
                g[l.dofs.1] -= cb * e[k].dot(&l.frame.1);
            }
        }
        MeshModel {
            id: spec.id,
            friction_factor: film::friction_torque_factor(
                geometry.alpha_n,
                geometry.beta,
                geometry.beta_b,
            ),
            contact: ContactModel::new(geometry, physics.contact_length),
            pinion: spec.pinion,
            wheel: spec.wheel,
            half_backlash: 0.5 * spec.pair.backlash_um * 1e-6,
            gradient,
            input_gradient,
        }
    }
}

impl System<GEARBOX_DOF> {
    /// Assembles the 11-DOF gearbox of the paper from a validated configuration.
    pub fn gearbox(gearbox: &Gearbox) -> System<GEARBOX_DOF> {
        let cfg = gearbox.config();
        let eta0 = viscosity(gearbox);
        let gamma = shaft_2_angle(gearbox);
        let shaft = [
            Lateral {
                dofs: (7, 8),
                frame: frame(0.0),
            },
            Lateral {
                dofs: (9, 10),
                frame: frame(gamma),
            },
        ];
        let p1 = Vector2::new(cfg.gear_pairs.first.centre_distance_mm, 0.0);
        let p2 = cfg.gear_pairs.fifth.centre_distance_mm * Vector2::new(gamma.cos(), gamma.sin());
        let mut meshes = Vec::with_capacity(7);
        let mut mass = SVector::<f64, GEARBOX_DOF>::zeros();
        let mut scale = SVector::<f64, GEARBOX_DOF>::repeat(1.0);
        let mut drags = Vec::new();
        for (wheel, id) in MeshId::ALL.into_iter().enumerate() {
            let pair = cfg.gear_pairs.get(id);
            let spec = if id == MeshId::Reverse {
                MeshSpec {
                    id,
                    pair,
                    pinion: Pinion::Dof(0),
                    wheel,
                    pinion_lateral: Some(shaft[0]),
                    wheel_lateral: Some(shaft[1]),
                    centre_line: (p2 - p1).normalize(),
                    pinion_ccw: false,
                }
            } else {
                let s = shaft[id.wheel_shaft() - 1];
                MeshSpec {
                    id,
                    pair,
                    pinion: Pinion::Input,
                    wheel,
                    pinion_lateral: None,
                    wheel_lateral: Some(s),
                    centre_line: s.frame.0,
                    pinion_ccw: true,
                }
            };
            let mesh = MeshModel::new(spec, &cfg.physics);
            mass[wheel] += pair.wheel_inertia_kg_m2;
            scale[wheel] = mesh.contact.geometry().base_radius.1;
            if let Some(ip) = pair.pinion_inertia_kg_m2 {
                if id == MeshId::Reverse {
                    mass[0] += ip;
                }
            }
            drags.push((wheel, needle_coefficient(pair, eta0)));
            meshes.push(mesh);
        }
        let mut bearings = Vec::new();
        let mut bearing_names = Vec::new();
        for (s, sc) in [&cfg.output_shafts.shaft_1, &cfg.output_shafts.shaft_2]
            .into_iter()
            .enumerate()
        {
            let (dx, dy) = shaft[s].dofs;
            mass[dx] = sc.mass_kg;
            mass[dy] = sc.mass_kg;
            for b in &sc.bearings {
                for (dof, axis, law) in [(dx, "x", &b.x), (dy, "y", &b.y)] {
                    bearings.push(BearingModel {
                        dof,
                        law: BearingLaw {
                            stiffness: law.stiffness,
                            exponent: law.exponent,
                            clearance: law.clearance_um * 1e-6,
                        },
                    });
                    bearing_names.push(format!("{}_{axis}", b.name));
                }
            }
        }
        System::assemble(
            mass,
            scale,
            meshes,
            drags,
            bearings,
            bearing_names,
            Excitation::from_config(&cfg.excitation),
            eta0,
            cfg.physics.clone(),
        )
    }

    /// The initial state: every film centred (h = j/2), every wheel at the speed the gear
    /// ratios give it, shafts at rest in their centres.
    pub fn initial_state(&self) -> (SVector<f64, GEARBOX_DOF>, SVector<f64, GEARBOX_DOF>) {
        let input = self.excitation.eval(0.0);
        let q = SVector::zeros();
        let mut v = SVector::zeros();
        for m in &self.meshes {
            let (rbp, rbw) = m.contact.geometry().base_radius;
            if m.pinion == Pinion::Input {
                v[m.wheel] = input.speed * rbp / rbw;
            }
        }
        for m in &self.meshes {
            if let Pinion::Dof(p) = m.pinion {
                let (rbp, rbw) = m.contact.geometry().base_radius;
                v[m.wheel] = v[p] * rbp / rbw;
            }
        }
        (q, v)
    }
}

impl System<1> {
    /// One idle gear pair alone: the pinion driven by `excitation`, the wheel (the single
    /// coordinate) on its needle bearing, no lateral motion.
    pub fn single_pair(
        pair: &GearPairConfig,
        eta0: f64,
        physics: &PhysicsOptions,
        excitation: Excitation,
    ) -> System<1> {
        let spec = MeshSpec {
            id: MeshId::Third,
            pair,
            pinion: Pinion::Input,
            wheel: 0,
            pinion_lateral: None,
            wheel_lateral: None,
            centre_line: Vector2::new(1.0, 0.0),
            pinion_ccw: true,
        };
        let mesh = MeshModel::new(spec, physics);
        let scale = SVector::<f64, 1>::repeat(mesh.contact.geometry().base_radius.1);
        System::assemble(
            SVector::<f64, 1>::repeat(pair.wheel_inertia_kg_m2),
            scale,
            vec![mesh],
            vec![(0, needle_coefficient(pair, eta0))],
            Vec::new(),
            Vec::new(),
            excitation,
            eta0,
            physics.clone(),
        )
    }
}

impl<const N: usize> System<N> {
    #[expect(
        clippy::too_many_arguments,
        reason = "private constructor of the assembled parts"
    )]
    fn assemble(
        mass: SVector<f64, N>,
        length_scale: SVector<f64, N>,
        meshes: Vec<MeshModel<N>>,
        drags: Vec<(usize, f64)>,
        bearings: Vec<BearingModel>,
        bearing_names: Vec<String>,
        excitation: Excitation,
        eta0: f64,
        physics: PhysicsOptions,
    ) -> System<N> {
        assert!(2 * meshes.len() <= MAX_FLANKS && bearings.len() <= MAX_BEARING_CHANNELS);
        System {
            mass,
            length_scale,
            meshes,
            drags,
            bearings,
            bearing_names,
            excitation,
            eta0,
            film_floor: physics.film_floor_nm * 1e-9,
            physics,
        }
    }

    /// The meshes, in film order.
    pub fn meshes(&self) -> &[MeshModel<N>] {
        &self.meshes
    }
    /// The input-shaft motion.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }
    /// Lubricant viscosity eta0, Pa s.
    pub fn viscosity(&self) -> f64 {
        self.eta0
    }
    /// Names of the bearing force channels.
    pub fn bearing_names(&self) -> &[String] {
        &self.bearing_names
    }
    /// Needle-bearing Petrov coefficients (dof, N m s).
    pub fn drags(&self) -> &[(usize, f64)] {
        &self.drags
    }
    /// The physics options.
    pub fn physics(&self) -> &PhysicsOptions {
        &self.physics
    }

    /// Bearing reactions and tangents (dof, A, dA/dx) at displacement q.
    pub fn bearing_reactions(
        &self,
        q: SVector<f64, N>,
    ) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        self.bearings.iter().map(move |b| {
            let (a, da) = b.law.reaction(q[b.dof]);
            (b.dof, a, da)
        })
    }

    /// The pinion angle and speed of a mesh.
    fn pinion_state(
        m: &MeshModel<N>,
        input: &InputState,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
    ) -> (f64, f64) {
        match m.pinion {
            Pinion::Input => (input.angle, input.speed),
            Pinion::Dof(i) => (q[i], v[i]),
        }
    }

    /// Load of one flank and its friction torques on wheel and pinion, for given sums.
    fn flank_load_and_torques(
        &self,
        m: &MeshModel<N>,
        s: &crate::gear::FlankSums,
        h: f64,
        h_dot: f64,
        omega_p: f64,
        omega_w: f64,
    ) -> (f64, f64, f64) {
        let eta = self.eta0;
        let mut load = film::rolling_reaction(eta, s.s_up, s.s_uw, omega_p, omega_w, h).load;
        if self.physics.squeeze_film {
            load += film::squeeze_reaction(eta, s.s_sq, h, h_dot).load;
        }
        if !self.physics.flank_friction {
            return (load, 0.0, 0.0);
        }
        let f = m.friction_factor;
        let tw = film::friction_torque(eta, f, s.f_wp, s.f_ww, omega_p, omega_w, h).0;
        let tp = film::friction_torque(eta, f, s.f_pp, s.f_pw, omega_p, omega_w, h).0;
        (load, tw, tp)
    }

    /// Gap and its rate of film `k` (0 drive, 1 coast) of mesh `m`.
    pub fn film_gap(
        m: &MeshModel<N>,
        k: usize,
        input: &InputState,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
    ) -> (f64, f64) {
        let g = &m.gradient[k];
        let ig = m.input_gradient[k];
        (
            m.half_backlash + ig * input.angle + g.dot(q),
            ig * input.speed + g.dot(v),
        )
    }
}

impl<const N: usize> Dynamics<N> for System<N> {
    fn mass(&self) -> SVector<f64, N> {
        self.mass
    }

    fn length_scale(&self) -> SVector<f64, N> {
        self.length_scale
    }

    fn film_floor(&self) -> f64 {
        self.film_floor
    }

    fn evaluate(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
        jacobian: bool,
        out: &mut Evaluation<N>,
    ) {
        let input = self.excitation.eval(t);
        out.input = input;
        out.force.fill(0.0);
        if jacobian {
            out.stiffness.fill(0.0);
            out.damping.fill(0.0);
        }
        let eta = self.eta0;
        let mut film_index = 0;
        for m in &self.meshes {
            let (theta_p, omega_p) = Self::pinion_state(m, &input, q, v);
            let omega_w = v[m.wheel];
            for (k, flank) in [(0, Flank::Drive), (1, Flank::Coast)] {
                let (h, h_dot) = Self::film_gap(m, k, &input, q, v);
                let he = h.max(self.film_floor);
                let s = m.contact.flank_sums(flank, theta_p);
                let mut r: FilmReaction =
                    film::rolling_reaction(eta, s.s_up, s.s_uw, omega_p, omega_w, he);
                let rolling_stiffness = -r.d_h;
                if self.physics.squeeze_film {
                    let sq = film::squeeze_reaction(eta, s.s_sq, he, h_dot);
                    r.load += sq.load;
                    r.d_h += sq.d_h;
                    r.d_h_dot += sq.d_h_dot;
                }
                let g = &m.gradient[k];
                out.force.axpy(r.load, g, 1.0);
                if jacobian {
                    // dF/dq = dW/dh g g^T; dF/dv = dW/dh_dot g g^T + g (dW/domega)^T.
                    out.stiffness.ger(-r.d_h, g, g, 1.0);
                    out.damping.ger(-r.d_h_dot, g, g, 1.0);
                    for i in 0..N {
                        out.damping[(i, m.wheel)] -= g[i] * r.d_omega_w;
                        if let Pinion::Dof(p) = m.pinion {
                            out.damping[(i, p)] -= g[i] * r.d_omega_p;
                        }
                    }
                }
                if self.physics.flank_friction {
                    let f = m.friction_factor;
                    let (tw, tw_h, tw_p, tw_w) =
                        film::friction_torque(eta, f, s.f_wp, s.f_ww, omega_p, omega_w, he);
                    out.force[m.wheel] += tw;
                    if jacobian {
                        let dh = if h > self.film_floor { tw_h } else { 0.0 };
                        for i in 0..N {
                            out.stiffness[(m.wheel, i)] -= dh * g[i];
                        }
                        out.damping[(m.wheel, m.wheel)] -= tw_w;
                        if let Pinion::Dof(p) = m.pinion {
                            out.damping[(m.wheel, p)] -= tw_p;
                        }
                    }
                    if let Pinion::Dof(p) = m.pinion {
                        // The pinion's surface is dragged the opposite way (eq 15).
                        let (tp, tp_h, tp_p, tp_w) =
                            film::friction_torque(eta, f, s.f_pp, s.f_pw, omega_p, omega_w, he);
                        out.force[p] -= tp;
                        if jacobian {
                            let dh = if h > self.film_floor { tp_h } else { 0.0 };
                            for i in 0..N {
                                out.stiffness[(p, i)] += dh * g[i];
                            }
                            out.damping[(p, p)] += tp_p;
                            out.damping[(p, m.wheel)] += tp_w;
                        }
                    }
                }
                if jacobian {
                    if let Pinion::Dof(p) = m.pinion {
                        // The contact sums move with the pinion angle when the pinion is a
                        // coordinate (the reverse mesh): central difference over theta_p.
                        let eps = 1e-6;
                        let at = |theta: f64| {
                            let s = m.contact.flank_sums(flank, theta);
                            self.flank_load_and_torques(m, &s, he, h_dot, omega_p, omega_w)
                        };
                        let (plus, minus) = (at(theta_p + eps), at(theta_p - eps));
                        let d = |a: f64, b: f64| (a - b) / (2.0 * eps);
                        let d_load = d(plus.0, minus.0);
                        for i in 0..N {
                            out.stiffness[(i, p)] -= g[i] * d_load;
                        }
                        out.stiffness[(m.wheel, p)] -= d(plus.1, minus.1);
                        out.stiffness[(p, p)] += d(plus.2, minus.2);
                    }
                }
                out.films[film_index] = FilmState {
                    h,
                    h_dot,
                    load: r.load,
                    rolling_stiffness,
                };
                film_index += 1;
            }
        }
        out.film_count = film_index;
        if self.physics.needle_drag {
            for &(dof, c) in &self.drags {
                // eqs 16-17: T_tract = c omega, opposing the wheel's rotation.
                out.force[dof] -= c * v[dof];
                if jacobian {
                    out.damping[(dof, dof)] += c;
                }
            }
        }
        for (i, b) in self.bearings.iter().enumerate() {
            // eq 18: the bearing reaction A acts on the shaft as -A.
            let (a, da) = b.law.reaction(q[b.dof]);
            out.force[b.dof] -= a;
            if jacobian {
                out.stiffness[(b.dof, b.dof)] += da;
            }
            out.bearing_forces[i] = a;
        }
        out.bearing_count = self.bearings.len();
    }
}
