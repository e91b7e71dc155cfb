//! The linearised model and its natural modes (paper eqs 19-32, MODEL.md section 8).
//!
//! Twelve coordinates: `phi_in` (the input shaft with inertia I_in) and the eleven of the
//! nonlinear model. Each film contributes its mean rolling stiffness K0 (eq 19 averaged over
//! one mesh cycle, eq 20's constant term) along its gap gradient g = dh/dq, so that
//! K = sum K0 g g^T + bearing tangents. The gradients are those of the nonlinear model
//! (base radii, cos(beta_b), the line-of-action vectors of both shafts), which differs from
//! the paper's printed eqs 21-28 (pitch radii, y only): MODEL.md section 10 asks for the
//! consistent linearisation. Friction and squeeze terms are damping and are left out, as in
//! the paper. Bearings are linearised at the centred shaft (finite with a preload).
//!
//! The reference film thickness at which K0 is taken is explicit (`modal.reference_film`):
//! - `per_mesh`: each pair's `reference_film_um` on the drive flank and
//!   `reference_coast_film_um` on the coast flank (when absent, the coast film is the
//!   rest of the backlash);
//! - `drag_balance`: the static drive film at which the rolling reaction balances the drag of
//!   the wheel (and, for the 1st wheel, of the reverse wheel it drives), the coast film the
//!   rest of the backlash; where the balance lies below the film floor on a flank (a drag
//!   that presses the wheel harder than any film the nonlinear model resolves), that flank's
//!   film is the floor ([`BalanceFilms`], `docs/model.md`);
//! - the time-mean of each film's rolling stiffness over a simulated run
//!   ([`FilmSource::Stiffness`], from the metrics of a run).
//!
//! Each mode's dominant DOF is the one with the largest share of its kinetic energy,
//! M_ii phi_i^2 (shapes mix rad and m, so the largest component would not do).

use crate::Gearbox;
use crate::config::{MeshId, ReferenceFilm};
use crate::eigen::{self, EigenError};
use crate::gear::Flank;
use crate::math::cos;
use crate::system::{GEARBOX_DOF, MeshModel, System};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Number of coordinates of the linearised model.
pub const MODAL_DOF: usize = GEARBOX_DOF + 1;
/// Names of the linearised coordinates.
pub const MODAL_DOF_NAMES: [&str; MODAL_DOF] = [
    "phi_in", "phi_1", "phi_2", "phi_3", "phi_4", "phi_5", "phi_6", "phi_rev", "x1", "y1", "x2",
    "y2",
];

/// Where the film stiffness of the linearisation comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum FilmSource {
    /// Each pair's `reference_film_um`.
    PerMesh,
    /// The static drag-balance film.
    DragBalance,
    /// Given mean stiffness per mesh, [drive, coast], N/m (e.g. the time mean of a run).
    Stiffness(BTreeMap<MeshId, [f64; 2]>),
}

impl FilmSource {
    fn name(&self) -> &'static str {
        match self {
            FilmSource::PerMesh => "per_mesh",
            FilmSource::DragBalance => "drag_balance",
            FilmSource::Stiffness(_) => "run_mean",
        }
    }
}

/// One natural mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeResult {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// The coordinate with the largest share of the mode's kinetic energy.
    pub dominant_dof: String,
    /// That share (0..1).
    pub dominant_energy_fraction: f64,
    /// Mass-normalised shape (phi^T M phi = 1) over the named coordinates, largest component
    /// positive.
    pub shape: BTreeMap<String, f64>,
    /// The rigid-body mode (all rotations together), at 0 Hz.
    pub rigid_body: bool,
}

/// Film data of one mesh used by the linearisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshFilm {
    /// Drive-flank reference film, um (for `run_mean`: the film whose cycle-mean stiffness
    /// equals the drive flank's time-mean stiffness).
    pub reference_film_um: f64,
    /// Coast-flank reference film, um (`per_mesh`: `reference_coast_film_um`, or the rest of
    /// the backlash; `run_mean`: the film whose cycle-mean stiffness equals the coast flank's
    /// time-mean stiffness).
    #[serde(default)]
    pub coast_film_um: f64,
    /// Mean film stiffness K0 of the drive and coast flanks, N/m.
    pub stiffness_n_per_m: [f64; 2],
    /// Where this pair's films come from: `per_mesh`, `run_mean`, `drag_balance`, or
    /// `film_floor` (asked for the drag balance, whose film lies below the film floor on a
    /// flank: that flank at the floor, the balance film in `balance_film_um`).
    #[serde(default)]
    pub source: String,
    /// The drag balance's own drive film, um, when it is not the one used (`film_floor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub balance_film_um: Option<f64>,
}

/// The result of `rattle modal`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalResult {
    /// Modes by increasing frequency.
    pub modes: Vec<ModeResult>,
    /// Mesh frequency of every pair at the mean input speed, Hz (paper Table 1).
    pub mesh_frequencies_hz: BTreeMap<MeshId, f64>,
    /// How the reference film was chosen (`per_mesh`, `drag_balance`, `run_mean`).
    pub reference_film: String,
    /// Film data per mesh.
    pub films: BTreeMap<MeshId, MeshFilm>,
}

impl ModalResult {
    /// Frequency of the (first) elastic mode whose dominant coordinate is `dof`, Hz.
    pub fn frequency_of(&self, dof: &str) -> Option<f64> {
        self.modes
            .iter()
            .find(|m| m.dominant_dof == dof && !m.rigid_body)
            .map(|m| m.frequency_hz)
    }
}

/// Why the modes could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// The eigen solver refused the matrices.
    #[error("eigen analysis failed: {0}")]
    Eigen(#[from] EigenError),
    /// A reference film is not inside the backlash.
    #[error("the reference film of the {mesh} pair ({film_um} um) must lie inside its backlash")]
    FilmOutsideBacklash {
        /// The pair.
        mesh: MeshId,
        /// The film, um.
        film_um: f64,
    },
    /// A flank's given (run-mean) stiffness corresponds to no film: the flank's cycle-mean
    /// rolling sum is not positive at these speeds, or the stiffness is not.
    #[error(
        "the {flank} flank of the {mesh} pair has no film for its run-mean stiffness \
         ({stiffness_n_per_m} N/m; cycle-mean rolling sum {rolling_sum_m3_s} m^3/s)"
    )]
    NoFilmForStiffness {
        /// The pair.
        mesh: MeshId,
        /// `drive` or `coast`.
        flank: &'static str,
        /// The given stiffness, N/m.
        stiffness_n_per_m: f64,
        /// The flank's cycle-mean rolling sum, m^3/s.
        rolling_sum_m3_s: f64,
    },
}

/// Cycle means of the rolling sums sum(L r_eq u) of both flanks of a mesh at the given
/// speeds, m^3/s (over one tooth period of the pinion, 256 points).
pub fn cycle_mean_rolling_sums<const N: usize>(
    mesh: &MeshModel<N>,
    speeds: (f64, f64),
) -> [f64; 2] {
    let n = 256;
    let period = 2.0 * PI / f64::from(mesh.contact().geometry().teeth.0);
    let mut sums = [0.0; 2];
    for i in 0..n {
        let theta = period * (i as f64 + 0.5) / n as f64;
        for (k, flank) in [(0, Flank::Drive), (1, Flank::Coast)] {
            let s = mesh.contact().flank_sums(flank, theta);
            sums[k] += (speeds.0 * s.s_up + speeds.1 * s.s_uw) / n as f64;
        }
    }
    sums
}

/// The drive films (m) at which the rolling reactions balance the drag each wheel carries
/// at its nominal speed ([`System::carried_drag_torques`], cycle-mean sums):
/// cos(beta_b) r_bw (W_d - W_c) = T with W_d = a / h, W_c = b / (j - h), that is
/// T h^2 - (T j + a + b) h + a j = 0, whose smaller root is the film inside the backlash j.
/// It is taken in the form 2 a j / (B + sqrt(B^2 - 4 T a j)), B = T j + a + b, which is exact
/// for a large drag: the textbook (B - sqrt(...)) / 2T cancels to 0 once T j outweighs a by
/// about 1e16 (a 422 "film (0 um)" the fuzzer found for a valid gearbox, issue 15), and it
/// is a j / (a + b) without drag (T = 0).
pub fn drag_balance_films(system: &System<GEARBOX_DOF>) -> Vec<f64> {
    let speeds = system.nominal_speeds();
    let eta = system.viscosity();
    let meshes = system.meshes();
    let torque = system.carried_drag_torques();
    meshes
        .iter()
        .zip(&speeds)
        .zip(torque)
        .map(|((m, s), t)| {
            let g = m.contact().geometry();
            let sums = cycle_mean_rolling_sums(m, *s);
            let j = 2.0 * m.half_backlash();
            let (a, b) = (2.0 * eta * sums[0], 2.0 * eta * sums[1]);
            let t = (t / (cos(g.beta_b) * g.base_radius.1)).max(0.0);
            let bb = t * j + a + b;
            2.0 * a * j / (bb + (bb * bb - 4.0 * t * a * j).max(0.0).sqrt())
        })
        .collect()
}

/// A pair's films for `drag_balance`: the balance's drive film and the rest of the backlash,
/// each flank at least the film floor (the nonlinear model never evaluates a film below it:
/// there its rolling force stays that of the floor, `system`), so that the linearisation is
/// of a state the nonlinear model has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceFilms {
    /// Drive and coast films, m.
    pub films: [f64; 2],
    /// The balance's own drive film, m, when a flank was raised to the floor.
    pub raised_from: Option<f64>,
}

impl BalanceFilms {
    /// From the balance film `h` (m) of a pair of backlash `j` and the film floor (m).
    pub fn new(h: f64, j: f64, floor: f64) -> BalanceFilms {
        let films = [h, j - h];
        if films.iter().all(|f| *f >= floor) {
            return BalanceFilms {
                films,
                raised_from: None,
            };
        }
        // A flank below the floor: there, the floor (a NaN balance, which no valid gearbox
        // gives, would take the floor too). With a backlash below two floors, both flanks are.
        let drive = if h >= floor {
            h.min(j - floor).max(floor)
        } else {
            floor
        };
        BalanceFilms {
            films: [drive, (j - drive).max(floor)],
            raised_from: Some(h),
        }
    }
}

/// The per-mesh reference films (um, [drive, coast]) that stand for a run's time-mean film
/// stiffness: each flank's film at which its cycle-mean stiffness equals the run's. What the
/// calibration of the reference gearbox sets `reference_film_um` and
/// `reference_coast_film_um` to, so that its shipped linearisation is the run's.
pub fn equivalent_reference_films(
    gearbox: &Gearbox,
    stiffness: &BTreeMap<MeshId, [f64; 2]>,
) -> Result<BTreeMap<MeshId, [f64; 2]>, ModalError> {
    let r = modal_with(gearbox, &FilmSource::Stiffness(stiffness.clone()))?;
    Ok(r.films
        .into_iter()
        .map(|(id, f)| (id, [f.reference_film_um, f.coast_film_um]))
        .collect())
}

/// The 12-coordinate gradient dh/dq of film `k` of a mesh, `phi_in` first.
pub fn modal_gradient(mesh: &MeshModel<GEARBOX_DOF>, k: usize) -> SVector<f64, MODAL_DOF> {
    let mut g = SVector::<f64, MODAL_DOF>::zeros();
    g[0] = mesh.input_gradient(k);
    g.fixed_rows_mut::<GEARBOX_DOF>(1)
        .copy_from(mesh.gradient(k));
    g
}

/// Mass and stiffness matrices of the linearised model for the given film stiffness per mesh
/// ([drive, coast], N/m).
pub fn linear_matrices(
    gearbox: &Gearbox,
    system: &System<GEARBOX_DOF>,
    stiffness: &[[f64; 2]],
) -> (
    SMatrix<f64, MODAL_DOF, MODAL_DOF>,
    SMatrix<f64, MODAL_DOF, MODAL_DOF>,
) {
    use crate::system::Dynamics;
    let mut k = SMatrix::<f64, MODAL_DOF, MODAL_DOF>::zeros();
    for (m, kf) in system.meshes().iter().zip(stiffness) {
        for (f, k0) in kf.iter().enumerate() {
            let g = modal_gradient(m, f);
            k.ger(*k0, &g, &g, 1.0);
        }
    }
    for (dof, _, da) in system.bearing_reactions(SVector::zeros()) {
        k[(dof + 1, dof + 1)] += da;
    }
    let mut mass = SMatrix::<f64, MODAL_DOF, MODAL_DOF>::zeros();
    mass[(0, 0)] = gearbox.config().input_shaft.inertia_kg_m2;
    let m = system.mass();
    for i in 0..GEARBOX_DOF {
        mass[(i + 1, i + 1)] = m[i];
    }
    (mass, k)
}

/// The modes with the film source named in the configuration (`modal.reference_film`).
pub fn modal(gearbox: &Gearbox) -> Result<ModalResult, ModalError> {
    let source = match gearbox.config().modal.reference_film {
        ReferenceFilm::PerMesh => FilmSource::PerMesh,
        ReferenceFilm::DragBalance => FilmSource::DragBalance,
    };
    modal_with(gearbox, &source)
}

/// The modes with the given film source.
pub fn modal_with(gearbox: &Gearbox, source: &FilmSource) -> Result<ModalResult, ModalError> {
    let system = System::gearbox(gearbox);
    let speeds = system.nominal_speeds();
    let eta = system.viscosity();
    let floor = gearbox.config().physics.film_floor_nm * 1e-9;
    let drag_films = match source {
        FilmSource::DragBalance => drag_balance_films(&system),
        _ => Vec::new(),
    };
    let mut stiffness = Vec::new();
    let mut films = BTreeMap::new();
    for (i, (m, s)) in system.meshes().iter().zip(&speeds).enumerate() {
        let sums = cycle_mean_rolling_sums(m, *s);
        let j = 2.0 * m.half_backlash();
        // Each flank's cycle-mean rolling stiffness at its film, and the inverse.
        let k_of = |flank: usize, h: f64| 2.0 * eta * sums[flank] / (h * h);
        let film_of = |flank: usize, k: f64| (2.0 * eta * sums[flank] / k).sqrt();
        let pair = gearbox.config().gear_pairs.get(m.id);
        let mut raised_from = None;
        let (h, k) = match source {
            FilmSource::DragBalance => {
                let b = BalanceFilms::new(drag_films[i], j, floor);
                raised_from = b.raised_from;
                (b.films, [k_of(0, b.films[0]), k_of(1, b.films[1])])
            }
            FilmSource::PerMesh => {
                let h = pair.reference_film_um.unwrap_or(f64::NAN) * 1e-6;
                let coast = pair.reference_coast_film_um.map_or(j - h, |c| c * 1e-6);
                if !(h > 0.0 && h < j) {
                    return Err(ModalError::FilmOutsideBacklash {
                        mesh: m.id,
                        film_um: h * 1e6,
                    });
                }
                if !(coast > 0.0 && coast < j) {
                    return Err(ModalError::FilmOutsideBacklash {
                        mesh: m.id,
                        film_um: coast * 1e6,
                    });
                }
                ([h, coast], [k_of(0, h), k_of(1, coast)])
            }
            FilmSource::Stiffness(given) => {
                let k = given
                    .get(&m.id)
                    .copied()
                    .unwrap_or_else(|| [k_of(0, 0.5 * j), k_of(1, 0.5 * j)]);
                let h = [film_of(0, k[0]), film_of(1, k[1])];
                for (flank, name) in [(0, "drive"), (1, "coast")] {
                    if !(h[flank].is_finite() && h[flank] > 0.0) {
                        return Err(ModalError::NoFilmForStiffness {
                            mesh: m.id,
                            flank: name,
                            stiffness_n_per_m: k[flank],
                            rolling_sum_m3_s: sums[flank],
                        });
                    }
                }
                (h, k)
            }
        };
        let used = match (source, raised_from) {
            (FilmSource::DragBalance, Some(_)) => "film_floor",
            _ => source.name(),
        };
        films.insert(
            m.id,
            MeshFilm {
                reference_film_um: h[0] * 1e6,
                coast_film_um: h[1] * 1e6,
                stiffness_n_per_m: k,
                source: used.to_string(),
                balance_film_um: raised_from.filter(|h| h.is_finite()).map(|h| h * 1e6),
            },
        );
        stiffness.push(k);
    }
    let (mass, k) = linear_matrices(gearbox, &system, &stiffness);
    let modes = eigen::natural_modes(&k, &mass)?
        .into_iter()
        .map(|mode| {
            let energy: Vec<f64> = (0..MODAL_DOF)
                .map(|i| mass[(i, i)] * mode.shape[i] * mode.shape[i])
                .collect();
            let total: f64 = energy.iter().sum();
            let (dominant, e) = energy
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, e)| (i, *e))
                .unwrap_or((0, 0.0));
            ModeResult {
                frequency_hz: mode.frequency_hz,
                dominant_dof: MODAL_DOF_NAMES[dominant].to_string(),
                dominant_energy_fraction: e / total,
                shape: MODAL_DOF_NAMES
                    .iter()
                    .zip(mode.shape.iter())
                    .map(|(n, x)| (n.to_string(), *x))
                    .collect(),
                rigid_body: mode.rigid_body,
            }
        })
        .collect();
    Ok(ModalResult {
        modes,
        mesh_frequencies_hz: mesh_frequencies(&system),
        reference_film: source.name().to_string(),
        films,
    })
}

/// Mesh frequency of every pair at the mean input speed, Hz: z_p times the pinion's
/// rotational frequency (the reverse pinion turns with wheel 1).
pub fn mesh_frequencies(system: &System<GEARBOX_DOF>) -> BTreeMap<MeshId, f64> {
    system
        .meshes()
        .iter()
        .zip(system.nominal_speeds())
        .map(|(m, (wp, _))| (m.id, m.contact().geometry().mesh_frequency_hz(wp)))
        .collect()
}
