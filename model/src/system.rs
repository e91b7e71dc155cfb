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

use crate::Gearbox;
use crate::bearing::BearingLaw;
use crate::config::{GearPairConfig, MeshId, PhysicsOptions};
use crate::excitation::{Excitation, InputState};
use crate::film::{self, FilmReaction};
use crate::gear::{ContactModel, DEFAULT_TABLE_CELLS, Flank, FlankTable, MeshGeometry};
use crate::math::{acos, chebyshev_cubic, cos, powf, sin, sin_cos};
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
/// Largest number of coordinates one film gap depends on (wheel, pinion, two shafts x 2).
const MAX_GRADIENT_ENTRIES: usize = 6;
/// Lanes of the force-only path's film arrays ([`FilmLanes`]): [`MAX_FLANKS`] rounded up to
/// whole AVX2 registers of four doubles.
const FILM_LANES: usize = 16;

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
    /// The drive and coast flank sums tabulated over one mesh cycle.
    tables: [FlankTable; 2],
    pinion: Pinion,
    wheel: usize,
    half_backlash: f64,
    /// dh/dq of the drive and coast films.
    gradient: [SVector<f64, N>; 2],
    /// The non-zero entries (index, value) of each gradient, for the force-only evaluation.
    sparse: [[(usize, f64); MAX_GRADIENT_ENTRIES]; 2],
    /// Number of entries in use in `sparse`.
    sparse_len: [usize; 2],
    /// dh/d(phi_in) of the drive and coast films (input pinions only).
    input_gradient: [f64; 2],
    friction_factor: f64,
    /// Pinion angle of the contact model minus the angle of the pinion's coordinate, rad.
    pinion_phase: f64,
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
    /// dh/d(phi_in) of the drive (0) and coast (1) films (0 unless the pinion is an input
    /// pinion).
    pub fn input_gradient(&self, flank: usize) -> f64 {
        self.input_gradient[flank]
    }
    /// The wheel's degree of freedom.
    pub fn wheel(&self) -> usize {
        self.wheel
    }
    /// Where the pinion sits.
    pub fn pinion(&self) -> Pinion {
        self.pinion
    }
    /// The tabulated sums of the drive (0) and coast (1) flank.
    pub fn table(&self, flank: usize) -> &FlankTable {
        &self.tables[flank]
    }
    /// Half the normal backlash, m.
    pub fn half_backlash(&self) -> f64 {
        self.half_backlash
    }
    /// Mesh phase of the pinion, rad: the contact model's pinion angle (a tooth centred on
    /// the line of centres at 0) is the angle of the pinion's coordinate plus this.
    pub fn pinion_phase(&self) -> f64 {
        self.pinion_phase
    }
}

/// A bearing acting on one lateral coordinate.
#[derive(Debug, Clone)]
struct BearingModel {
    dof: usize,
    law: BearingLaw,
    /// An earlier bearing with the same coordinate and law, whose reaction this one shares
    /// (the two bearings of a rigid shaft usually do: it saves the powers of eq 18).
    same_as: Option<usize>,
    /// The preloaded law tabulated near the centre (force-only evaluations).
    table: Option<PreloadTable>,
}

/// A preloaded bearing law A = K [(p + x)^n - (p - x)^n] written as K p^n g(x / p) with
/// g(u) = (1 + u)^n - (1 - u)^n, and g tabulated on |u| <= 0.9 by cubics through the exact
/// values at four Chebyshev points per cell (g is smooth there; its derivatives grow only
/// towards u = +-1, where a bracket of eq 18 vanishes, so the exact law is used beyond).
/// Saves the two powers per bearing and evaluation; relative error below 1e-10 (tested in
/// `model/tests/contact_table.rs` through the forces).
#[derive(Debug, Clone)]
struct PreloadTable {
    k_pn: f64,
    inv_p: f64,
    cells: Vec<[f64; 4]>,
    inv_width: f64,
}

const PRELOAD_TABLE_U: f64 = 0.9;
const PRELOAD_TABLE_CELLS: usize = 512;

impl PreloadTable {
    fn new(law: &BearingLaw) -> Option<PreloadTable> {
        if law.clearance >= 0.0 || law.exponent == 1.0 {
            return None;
        }
        let (p, n) = (-law.clearance, law.exponent);
        let g = |u: f64| powf(1.0 + u, n) - powf(1.0 - u, n);
        let (nodes, inverse) = chebyshev_cubic();
        let width = 2.0 * PRELOAD_TABLE_U / PRELOAD_TABLE_CELLS as f64;
        let cells = (0..PRELOAD_TABLE_CELLS)
            .map(|i| {
                let u0 = -PRELOAD_TABLE_U + i as f64 * width;
                let c = inverse * nalgebra::Vector4::from_fn(|j, _| g(u0 + nodes[j] * width));
                [c[0], c[1], c[2], c[3]]
            })
            .collect();
        Some(PreloadTable {
            k_pn: law.stiffness * powf(p, n),
            inv_p: 1.0 / p,
            cells,
            inv_width: 1.0 / width,
        })
    }

    /// A(x), or None outside the table.
    #[inline]
    fn reaction(&self, x: f64) -> Option<f64> {
        let u = x * self.inv_p;
        if u.abs() >= PRELOAD_TABLE_U {
            return None;
        }
        let r = (u + PRELOAD_TABLE_U) * self.inv_width;
        let i = (r as usize).min(self.cells.len() - 1);
        let s = r - i as f64;
        let c = &self.cells[i];
        Some(self.k_pn * (c[0] + s * (c[1] + s * (c[2] + s * c[3]))))
    }
}

/// The film gaps laid out for the force-only path, one lane per film in film order (unused
/// lanes zero). A gap is affine in the state, h = b/2 + (dh/dphi_in) phi_in + sum_j (dh/dq_j)
/// q_j, so the gaps and their rates are N updates of whole columns: array operations that the
/// compiler does two (SSE2) or four (AVX2) lanes at a time, with no indexing. The products with
/// the zero entries add exact zeros, so each gap is the sum over the non-zero entries in the
/// order of the coordinates, bit for bit: [`System::film_gap`]'s gap and rate to rounding (it
/// adds a dot product instead). (The generalised forces stay a scatter over the
/// non-zero entries: as whole rows they were slower, `docs/performance.md`, "Films as lanes".)
#[derive(Debug, Clone)]
struct FilmLanes<const N: usize> {
    /// Half the normal backlash of each film's mesh, m.
    half_backlash: [f64; FILM_LANES],
    /// dh/d(phi_in) (input pinions; zero elsewhere), m/rad.
    by_input: [f64; FILM_LANES],
    /// Column j: dh/dq_j of every film.
    columns: [[f64; FILM_LANES]; N],
}

impl<const N: usize> FilmLanes<N> {
    fn new(meshes: &[MeshModel<N>]) -> FilmLanes<N> {
        let mut lanes = FilmLanes {
            half_backlash: [0.0; FILM_LANES],
            by_input: [0.0; FILM_LANES],
            columns: [[0.0; FILM_LANES]; N],
        };
        let films = meshes.iter().flat_map(|m| (0..2).map(move |k| (m, k)));
        for (f, (m, k)) in films.enumerate() {
            lanes.half_backlash[f] = m.half_backlash;
            lanes.by_input[f] = m.input_gradient[k];
            for (j, &g) in m.gradient[k].iter().enumerate() {
                lanes.columns[j][f] = g;
            }
        }
        lanes
    }

    /// Gaps h (m) and rates dh/dt (m/s) of every lane at input state `input` and state (q, v).
    #[inline(always)]
    fn gaps(
        &self,
        input: &InputState,
        q: &[f64; N],
        v: &[f64; N],
    ) -> ([f64; FILM_LANES], [f64; FILM_LANES]) {
        let mut h = [0.0; FILM_LANES];
        let mut h_dot = [0.0; FILM_LANES];
        for f in 0..FILM_LANES {
            h[f] = self.half_backlash[f] + self.by_input[f] * input.angle;
            h_dot[f] = self.by_input[f] * input.speed;
        }
        for ((column, &qj), &vj) in self.columns.iter().zip(q).zip(v) {
            for f in 0..FILM_LANES {
                h[f] += column[f] * qj;
                h_dot[f] += column[f] * vj;
            }
        }
        (h, h_dot)
    }
}

/// The assembled system: N coordinates, its meshes, wheels, bearings and input.
#[derive(Debug, Clone)]
pub struct System<const N: usize> {
    mass: SVector<f64, N>,
    length_scale: SVector<f64, N>,
    meshes: Vec<MeshModel<N>>,
    /// The films' gaps as lanes, for the force-only path.
    film_lanes: FilmLanes<N>,
    /// (dof, Petrov viscous coefficient) of each idle wheel.
    drags: Vec<(usize, f64)>,
    bearings: Vec<BearingModel>,
    /// Names of the bearing channels (`a_x`, `a_y`, ...).
    bearing_names: Vec<String>,
    excitation: Excitation,
    eta0: f64,
    physics: PhysicsOptions,
    film_floor: f64,
    /// Evaluate the flank sums exactly instead of from the tables (for tests).
    exact_contact_sums: bool,
    /// Run the force-only path with the AVX2 instructions: true only where the processor has
    /// them ([`avx2_detected`]), which is what makes that path safe to call.
    wide_instructions: bool,
}

/// Whether the processor has AVX2, for the force-only path's wide variant (detected once per
/// assembled system, not per evaluation).
fn avx2_detected() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The unit vectors (x, y) of a frame in the global plane.
type Frame = (Vector2<f64>, Vector2<f64>);

fn frame(angle: f64) -> Frame {
    let (s, c) = sin_cos(angle);
    (Vector2::new(c, s), Vector2::new(-s, c))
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
    acos(((a1 * a1 + a2 * a2 - ar * ar) / (2.0 * a1 * a2)).clamp(-1.0, 1.0))
}

/// Mesh phase of the pinion of pair `id`, rad (see [`MeshModel::pinion_phase`]), from the
/// configured clocking of each pinion (`clocking`, rad) and the angle `gamma` of shaft 2 from
/// shaft 1. The 6th wheel meshes with the 4th pair's pinion: a tooth of that pinion centred
/// on the 4th line of centres (towards shaft 1) sits `gamma` before the 6th line of centres
/// (towards shaft 2) in the pinion's sense of rotation, so the 6th mesh sees the pinion at
/// its angle minus `gamma` (MODEL.md 11: frac(z_p gamma / 2 pi) base pitches apart).
pub fn pinion_phase(id: MeshId, clocking: impl Fn(MeshId) -> f64, gamma: f64) -> f64 {
    match id {
        MeshId::Sixth => clocking(MeshId::Fourth) - gamma,
        _ => clocking(id),
    }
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
    /// Mesh phase of the pinion, rad: its angle in the contact model (a tooth centred on the
    /// line of centres at 0) minus the angle of the coordinate that carries it.
    pub pinion_phase: f64,
}

impl<const N: usize> MeshModel<N> {
    /// Builds a mesh; the pair must have been validated.
    pub fn new(spec: MeshSpec<'_>, physics: &PhysicsOptions) -> MeshModel<N> {
        let geometry = MeshGeometry::new(spec.pair).expect("validated gear pair");
        let cb = cos(geometry.beta_b);
        let (rbp, rbw) = geometry.base_radius;
        let (s, c) = sin_cos(geometry.alpha_wt);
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
        let friction_factor =
            film::friction_torque_factor(geometry.alpha_n, geometry.beta, geometry.beta_b);
        let mut sparse = [[(0, 0.0); MAX_GRADIENT_ENTRIES]; 2];
        let mut sparse_len = [0; 2];
        for k in 0..2 {
            for (i, &g) in gradient[k].iter().enumerate() {
                if g != 0.0 {
                    sparse[k][sparse_len[k]] = (i, g);
                    sparse_len[k] += 1;
                }
            }
        }
        let contact = ContactModel::new(geometry, physics.contact_length)
            .with_film_options(physics.friction_arm, physics.squeeze_load);
        let tables =
            [Flank::Drive, Flank::Coast].map(|f| FlankTable::new(&contact, f, DEFAULT_TABLE_CELLS));
        MeshModel {
            id: spec.id,
            friction_factor,
            contact,
            tables,
            pinion: spec.pinion,
            wheel: spec.wheel,
            half_backlash: 0.5 * spec.pair.backlash_um * 1e-6,
            gradient,
            sparse,
            sparse_len,
            input_gradient,
            pinion_phase: spec.pinion_phase,
        }
    }
}

impl System<GEARBOX_DOF> {
    /// Assembles the 11-DOF gearbox of the paper from a validated configuration.
    pub fn gearbox(gearbox: &Gearbox) -> System<GEARBOX_DOF> {
        let cfg = gearbox.config();
        let eta0 = gearbox.lubricant().eta0;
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
        let p2 = cfg.gear_pairs.fifth.centre_distance_mm * Vector2::new(cos(gamma), sin(gamma));
        let mut meshes = Vec::with_capacity(7);
        let mut mass = SVector::<f64, GEARBOX_DOF>::zeros();
        let mut scale = SVector::<f64, GEARBOX_DOF>::repeat(1.0);
        let mut drags = Vec::new();
        for (wheel, id) in MeshId::ALL.into_iter().enumerate() {
            let pair = cfg.gear_pairs.get(id);
            let clocking = |id: MeshId| {
                cfg.gear_pairs
                    .get(id)
                    .pinion_clocking_deg
                    .unwrap_or(0.0)
                    .to_radians()
            };
            let pinion_phase = pinion_phase(id, clocking, gamma);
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
                    pinion_phase,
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
                    pinion_phase,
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
                    let law = BearingLaw {
                        stiffness: law.stiffness,
                        exponent: law.exponent,
                        clearance: law.clearance_um * 1e-6,
                    };
                    let same_as = bearings
                        .iter()
                        .position(|b: &BearingModel| b.dof == dof && b.law == law);
                    let table = PreloadTable::new(&law);
                    bearings.push(BearingModel {
                        dof,
                        law,
                        same_as,
                        table,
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
            gearbox.excitation().clone(),
            eta0,
            cfg.physics.clone(),
        )
    }

    /// The initial state: every film centred (h = j/2), every wheel at the speed the gear
    /// ratios give it, shafts at rest in their centres.
    pub fn initial_state(&self) -> (SVector<f64, GEARBOX_DOF>, SVector<f64, GEARBOX_DOF>) {
        let mut v = SVector::zeros();
        for (m, (_, wheel)) in self
            .meshes
            .iter()
            .zip(self.kinematic_speeds(self.excitation.eval(0.0).speed))
        {
            v[m.wheel] = wheel;
        }
        (SVector::zeros(), v)
    }

    /// (pinion, wheel) speeds of every mesh, rad/s, when the input turns at `omega_in` and
    /// every film keeps its gap: the kinematic chain (the reverse pinion turns with wheel 1).
    pub fn kinematic_speeds(&self, omega_in: f64) -> Vec<(f64, f64)> {
        let mut wheel = [0.0; GEARBOX_DOF];
        let ratio = |m: &MeshModel<GEARBOX_DOF>| {
            let (rbp, rbw) = m.contact.geometry().base_radius;
            rbp / rbw
        };
        // Input pinions first, then the pinions that ride on a wheel.
        for m in self.meshes.iter().filter(|m| m.pinion == Pinion::Input) {
            wheel[m.wheel] = omega_in * ratio(m);
        }
        for m in &self.meshes {
            if let Pinion::Dof(p) = m.pinion {
                wheel[m.wheel] = wheel[p] * ratio(m);
            }
        }
        self.meshes
            .iter()
            .map(|m| {
                let pinion = match m.pinion {
                    Pinion::Input => omega_in,
                    Pinion::Dof(p) => wheel[p],
                };
                (pinion, wheel[m.wheel])
            })
            .collect()
    }

    /// [`System::kinematic_speeds`] at the mean input speed.
    pub fn nominal_speeds(&self) -> Vec<(f64, f64)> {
        self.kinematic_speeds(self.excitation.mean_speed())
    }

    /// The drag torque (N m) that the wheel of every mesh must overcome at the nominal
    /// speeds: its own needle-bearing drag (eqs 16-17) plus the drag of every wheel it drives
    /// as a pinion, reflected through that mesh (T r_bp / r_bw). The 1st wheel carries the
    /// reverse pinion, so it carries the reverse wheel's drag too. Zero without
    /// `physics.needle_drag`.
    pub fn carried_drag_torques(&self) -> Vec<f64> {
        let speeds = self.nominal_speeds();
        let own = |dof: usize| {
            self.drags
                .iter()
                .filter(|(d, _)| *d == dof && self.physics.needle_drag)
                .map(|(_, c)| *c)
                .sum::<f64>()
        };
        let mut torque: Vec<f64> = self
            .meshes
            .iter()
            .zip(&speeds)
            .map(|(m, s)| own(m.wheel) * s.1)
            .collect();
        for i in 0..self.meshes.len() {
            if let Pinion::Dof(p) = self.meshes[i].pinion {
                let (rbp, rbw) = self.meshes[i].contact.geometry().base_radius;
                let carried = torque[i] * rbp / rbw;
                if let Some(j) = self.meshes.iter().position(|o| o.wheel == p) {
                    torque[j] += carried;
                }
            }
        }
        torque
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
            pinion_phase: pair.pinion_clocking_deg.unwrap_or(0.0).to_radians(),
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
            film_lanes: FilmLanes::new(&meshes),
            meshes,
            drags,
            bearings,
            bearing_names,
            excitation,
            eta0,
            film_floor: physics.film_floor_nm * 1e-9,
            physics,
            exact_contact_sums: false,
            wide_instructions: avx2_detected(),
        }
    }

    /// Evaluates the flank sums by walking the contact lines ([`ContactModel::flank_sums`])
    /// instead of from the tables ([`FlankTable`]), which agree to about 1e-10 relative. For
    /// tests that prove the two equivalent.
    pub fn use_exact_contact_sums(&mut self, exact: bool) {
        self.exact_contact_sums = exact;
    }

    /// Whether the force-only evaluation may use the AVX2 instructions where the processor has
    /// them (the default), or keeps to baseline x86-64. Both give bit-identical results (the
    /// same operations in the same order, only more of them per instruction; Rust never fuses a
    /// multiply and an add); for the test and the benchmark that show it.
    pub fn use_wide_instructions(&mut self, wide: bool) {
        self.wide_instructions = wide && avx2_detected();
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
            Pinion::Input => (input.angle + m.pinion_phase, input.speed),
            Pinion::Dof(i) => (q[i] + m.pinion_phase, v[i]),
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
        let tw = film::friction_reaction(eta, f, s.f_wp, s.f_ww, omega_p, omega_w, h).torque;
        let tp = film::friction_reaction(eta, f, s.f_pp, s.f_pw, omega_p, omega_w, h).torque;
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
        if !jacobian && !self.exact_contact_sums {
            self.evaluate_forces(t, q, v, out);
            return;
        }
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
                // The reverse pinion is a coordinate: the tangents need d(sums)/d(theta_p).
                let pinion_dof = matches!(m.pinion, Pinion::Dof(_)) && jacobian;
                let (s, ds) = if self.exact_contact_sums {
                    (m.contact.flank_sums(flank, theta_p), None)
                } else if pinion_dof {
                    let (s, ds) = m.tables[k].sums_and_derivative(theta_p);
                    (s, Some(ds))
                } else {
                    (m.tables[k].sums(theta_p), None)
                };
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
                    let tw = film::friction_reaction(eta, f, s.f_wp, s.f_ww, omega_p, omega_w, he);
                    out.force[m.wheel] += tw.torque;
                    if jacobian {
                        let dh = if h > self.film_floor { tw.d_h } else { 0.0 };
                        for i in 0..N {
                            out.stiffness[(m.wheel, i)] -= dh * g[i];
                        }
                        out.damping[(m.wheel, m.wheel)] -= tw.d_omega_w;
                        if let Pinion::Dof(p) = m.pinion {
                            out.damping[(m.wheel, p)] -= tw.d_omega_p;
                        }
                    }
                    if let Pinion::Dof(p) = m.pinion {
                        // The pinion's surface is dragged the opposite way (eq 15).
                        let tp =
                            film::friction_reaction(eta, f, s.f_pp, s.f_pw, omega_p, omega_w, he);
                        out.force[p] -= tp.torque;
                        if jacobian {
                            let dh = if h > self.film_floor { tp.d_h } else { 0.0 };
                            for i in 0..N {
                                out.stiffness[(p, i)] += dh * g[i];
                            }
                            out.damping[(p, p)] += tp.d_omega_p;
                            out.damping[(p, m.wheel)] += tp.d_omega_w;
                        }
                    }
                }
                if jacobian {
                    if let Pinion::Dof(p) = m.pinion {
                        // The contact sums move with the pinion angle when the pinion is a
                        // coordinate (the reverse mesh). Load and torques are linear in the
                        // sums, so their theta-derivatives are the same laws applied to the
                        // derivative of the sums (from the table), or, with exact sums, a
                        // central difference over theta_p.
                        let (d_load, d_tw, d_tp) = match ds {
                            Some(ds) => {
                                self.flank_load_and_torques(m, &ds, he, h_dot, omega_p, omega_w)
                            }
                            None => {
                                let eps = 1e-6;
                                let at = |theta: f64| {
                                    let s = m.contact.flank_sums(flank, theta);
                                    self.flank_load_and_torques(m, &s, he, h_dot, omega_p, omega_w)
                                };
                                let (plus, minus) = (at(theta_p + eps), at(theta_p - eps));
                                let d = |a: f64, b: f64| (a - b) / (2.0 * eps);
                                (d(plus.0, minus.0), d(plus.1, minus.1), d(plus.2, minus.2))
                            }
                        };
                        for i in 0..N {
                            out.stiffness[(i, p)] -= g[i] * d_load;
                        }
                        out.stiffness[(m.wheel, p)] -= d_tw;
                        out.stiffness[(p, p)] += d_tp;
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
        self.add_drag_and_bearings(q, v, jacobian, out);
    }
}

impl<const N: usize> System<N> {
    /// Needle-bearing drag (eqs 16-17) and rolling bearings (eq 18), with their tangents.
    #[inline]
    fn add_drag_and_bearings(
        &self,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
        jacobian: bool,
        out: &mut Evaluation<N>,
    ) {
        if self.physics.needle_drag {
            for &(dof, c) in &self.drags {
                // eqs 16-17: T_tract = c omega, opposing the wheel's rotation.
                out.force[dof] -= c * v[dof];
                if jacobian {
                    out.damping[(dof, dof)] += c;
                }
            }
        }
        let mut tangents = [0.0; MAX_BEARING_CHANNELS];
        let tabled = !jacobian && !self.exact_contact_sums;
        for (i, b) in self.bearings.iter().enumerate() {
            // eq 18: the bearing reaction A acts on the shaft as -A.
            let (a, da) = match (b.same_as, &b.table) {
                (Some(j), _) => (out.bearing_forces[j], tangents[j]),
                (None, Some(t)) if tabled => match t.reaction(q[b.dof]) {
                    Some(a) => (a, 0.0),
                    None => b.law.reaction(q[b.dof]),
                },
                (None, _) => b.law.reaction(q[b.dof]),
            };
            tangents[i] = da;
            out.force[b.dof] -= a;
            if jacobian {
                out.stiffness[(b.dof, b.dof)] += da;
            }
            out.bearing_forces[i] = a;
        }
        out.bearing_count = self.bearings.len();
    }

    /// The forces alone (no tangents), as the explicit integrator and the output sampling
    /// need them: the same `film.rs` laws as [`Dynamics::evaluate`] with the tangents,
    /// arranged to do the least work per flank. The flank sums come from the tables; the gaps
    /// are column updates over all films at once ([`FilmLanes`]), and the forces use only the
    /// non-zero entries of the film gradient; 1/h and 1/sqrt(2h)
    /// ([`film::GapPowers`]) are computed once per film and shared by the rolling, squeeze and
    /// friction terms. Agreement with the term-by-term evaluation over the exact contact sums
    /// is tested in `model/tests/contact_table.rs`.
    fn evaluate_forces(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
        out: &mut Evaluation<N>,
    ) {
        #[cfg(target_arch = "x86_64")]
        if self.wide_instructions {
            // SAFETY: `wide_instructions` is set only where the processor has AVX2 (its
            // field's invariant, kept by `assemble` and `use_wide_instructions`).
            #[allow(unsafe_code)]
            unsafe {
                self.evaluate_forces_avx2(t, q, v, out);
            }
            return;
        }
        self.forces(t, q, v, out);
    }

    /// [`Self::forces`] compiled for AVX2 (four lanes for the cubics of the flank tables and the
    /// film arithmetic, against SSE2's two). Not FMA: a fused multiply-add rounds once where
    /// the baseline rounds twice, and the results must not depend on the machine.
    ///
    /// # Safety
    ///
    /// The processor must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    #[target_feature(enable = "avx2")]
    unsafe fn evaluate_forces_avx2(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
        out: &mut Evaluation<N>,
    ) {
        self.forces(t, q, v, out);
    }

    /// The body of [`Self::evaluate_forces`], inlined into each instruction-set variant.
    #[inline(always)]
    fn forces(&self, t: f64, q: &SVector<f64, N>, v: &SVector<f64, N>, out: &mut Evaluation<N>) {
        let input = self.excitation.eval(t);
        out.input = input;
        out.force.fill(0.0);
        let eta = self.eta0;
        let squeeze = self.physics.squeeze_film;
        let friction = self.physics.flank_friction;
        // The table look-ups first: fourteen independent chains the processor overlaps.
        let mut sums = [crate::gear::FlankSums::default(); MAX_FLANKS];
        for (m, pair) in self.meshes.iter().zip(sums.chunks_exact_mut(2)) {
            let (theta_p, _) = Self::pinion_state(m, &input, q, v);
            pair[0] = m.tables[0].sums(theta_p);
            pair[1] = m.tables[1].sums(theta_p);
        }
        let (h_all, h_dot_all) = self.film_lanes.gaps(&input, &q.data.0[0], &v.data.0[0]);
        let mut film_index = 0;
        for m in &self.meshes {
            let (_, omega_p) = Self::pinion_state(m, &input, q, v);
            let omega_w = v[m.wheel];
            for k in 0..2 {
                let entries = &m.sparse[k][..m.sparse_len[k]];
                let (h, h_dot) = (h_all[film_index], h_dot_all[film_index]);
                let s = &sums[film_index];
                let gap = film::GapPowers::new(h.max(self.film_floor));
                let rolling =
                    film::rolling_load(eta, omega_p * s.s_up + omega_w * s.s_uw, gap.inv_h);
                let mut load = rolling;
                if squeeze {
                    load += film::squeeze_load(eta, s.s_sq, h_dot, gap);
                }
                for &(i, g) in entries {
                    out.force[i] += load * g;
                }
                if friction {
                    let (f, root) = (m.friction_factor, gap.inv_root_2h);
                    let wheel = omega_p * s.f_wp - omega_w * s.f_ww;
                    out.force[m.wheel] += film::friction_torque(eta, f, wheel, root);
                    if let Pinion::Dof(p) = m.pinion {
                        // The pinion's surface is dragged the opposite way (eq 15).
                        let pinion = omega_p * s.f_pp - omega_w * s.f_pw;
                        out.force[p] -= film::friction_torque(eta, f, pinion, root);
                    }
                }
                out.films[film_index] = FilmState {
                    h,
                    h_dot,
                    load,
                    rolling_stiffness: rolling * gap.inv_h,
                };
                film_index += 1;
            }
        }
        out.film_count = film_index;
        self.add_drag_and_bearings(q, v, false, out);
    }
}
