//! The error-controlled explicit Runge-Kutta pair DOP853 of Dormand and Prince, 8th order
//! with the embedded 5th- and 3rd-order error estimates and the 7th-order continuous
//! extension of Hairer's code DOP853 (Hairer, Norsett and Wanner, "Solving Ordinary
//! Differential Equations I", 2nd ed., Springer 1993, section II.10; the coefficients are
//! those of that code, the method of Prince and Dormand, J. Comp. Appl. Math. 7, 1981).
//!
//! It runs in the step loop of [`super::adaptive`], with the same error norm, tolerance and
//! rejections; what differs is the pair:
//!
//! - 12 stages a step, the last at the step's end, plus the end state's own evaluation,
//!   which is the next step's first stage;
//! - the error of the step is Hairer's blend of the two embedded estimates,
//!   err = err5^2 / sqrt(err5^2 + 0.01 err3^2), in the max norm of [`super::adaptive`];
//! - the controller is Hairer's for DOP853: exponent 1/8, no PI term, the step shrinks at
//!   most 3x and grows at most 6x;
//! - the continuous extension needs three more evaluations for each accepted step
//!   (stages 14-16), so an accepted step costs 15 evaluations and a rejected one 12;
//! - the stiffness estimate compares the 12th stage and the end state (same time), against
//!   the stability boundary 6.1 of Hairer's code.
//!
//! Run by [`super::adaptive::integrate`] with [`super::adaptive::PairKind::Dop853`], chosen
//! by `simulation.integrator = "dop853"`; `docs/performance.md` ("Integrator
//! choice") has the measured cost of both pairs at equal accuracy on the reference gearbox.

// The coefficients as the code publishes them (30 digits), rounded by the compiler.
#![allow(clippy::excessive_precision)]

use super::Dense;
use super::adaptive::{ControlConstants, EmbeddedPair, Norm, Pair, Rhs, Stages, Trial, combine};
use crate::system::{Dynamics, Evaluation};
use nalgebra::SVector;

// The nodes c_i of the stages (c1 = 0, c12 = c13 = 1).
const C: [f64; 16] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510e+00,
    0.281649658092772603273242802490e+00,
    0.333333333333333333333333333333e+00,
    0.25e+00,
    0.307692307692307692307692307692e+00,
    0.651282051282051282051282051282e+00,
    0.6e+00,
    0.857142857142857142857142857142e+00,
    1.0,
    1.0,
    0.1e+00,
    0.2e+00,
    0.777777777777777777777777777778e+00,
];

/// The non-zero coefficients a_ij of stage i (1-based as in the literature) as (j, a_ij).
const A2: [(usize, f64); 1] = [(1, 5.26001519587677318785587544488e-2)];
const A3: [(usize, f64); 2] = [
    (1, 1.97250569845378994544595329183e-2),
    (2, 5.91751709536136983633785987549e-2),
];
const A4: [(usize, f64); 2] = [
    (1, 2.95875854768068491816892993775e-2),
    (3, 8.87627564304205475450678981324e-2),
];
const A5: [(usize, f64); 3] = [
    (1, 2.41365134159266685502369798665e-1),
    (3, -8.84549479328286085344864962717e-1),
    (4, 9.24834003261792003115737966543e-1),
];
const A6: [(usize, f64); 3] = [
    (1, 3.7037037037037037037037037037e-2),
    (4, 1.70828608729473871279604482173e-1),
    (5, 1.25467687566822425016691814123e-1),
];
const A7: [(usize, f64); 4] = [
    (1, 3.7109375e-2),
    (4, 1.70252211019544039314978060272e-1),
    (5, 6.02165389804559606850219397283e-2),
    (6, -1.7578125e-2),
];
const A8: [(usize, f64); 5] = [
    (1, 3.70920001185047927108779319836e-2),
    (4, 1.70383925712239993810214054705e-1),
    (5, 1.07262030446373284651809199168e-1),
    (6, -1.53194377486244017527936158236e-2),
    (7, 8.27378916381402288758473766002e-3),
];
const A9: [(usize, f64); 6] = [
    (1, 6.24110958716075717114429577812e-1),
    (4, -3.36089262944694129406857109825e0),
    (5, -8.68219346841726006818189891453e-1),
    (6, 2.75920996994467083049415600797e1),
    (7, 2.01540675504778934086186788979e1),
    (8, -4.34898841810699588477366255144e1),
];
const A10: [(usize, f64); 7] = [
    (1, 4.77662536438264365890433908527e-1),
    (4, -2.48811461997166764192642586468e0),
    (5, -5.90290826836842996371446475743e-1),
    (6, 2.12300514481811942347288949897e1),
    (7, 1.52792336328824235832596922938e1),
    (8, -3.32882109689848629194453265587e1),
    (9, -2.03312017085086261358222928593e-2),
];
const A11: [(usize, f64); 8] = [
    (1, -9.3714243008598732571704021658e-1),
    (4, 5.18637242884406370830023853209e0),
    (5, 1.09143734899672957818500254654e0),
    (6, -8.14978701074692612513997267357e0),
    (7, -1.85200656599969598641566180701e1),
    (8, 2.27394870993505042818970056734e1),
    (9, 2.49360555267965238987089396762e0),
    (10, -3.0467644718982195003823669022e0),
];
const A12: [(usize, f64); 9] = [
    (1, 2.27331014751653820792359768449e0),
    (4, -1.05344954667372501984066689879e1),
    (5, -2.00087205822486249909675718444e0),
    (6, -1.79589318631187989172765950534e1),
    (7, 2.79488845294199600508499808837e1),
    (8, -2.85899827713502369474065508674e0),
    (9, -8.87285693353062954433549289258e0),
    (10, 1.23605671757943030647266201528e1),
    (11, 6.43392746015763530355970484046e-1),
];
/// The weights b_i of the 8th-order solution (the 13th stage is at the new state).
const B: [(usize, f64); 8] = [
    (1, 5.42937341165687622380535766363e-2),
    (6, 4.45031289275240888144113950566e0),
    (7, 1.89151789931450038304281599044e0),
    (8, -5.8012039600105847814672114227e0),
    (9, 3.1116436695781989440891606237e-1),
    (10, -1.52160949662516078556178806805e-1),
    (11, 2.01365400804030348374776537501e-1),
    (12, 4.47106157277725905176885569043e-2),
];
/// The weights of the 3rd-order solution that the first error estimate compares with b.
const BHH: [(usize, f64); 3] = [
    (1, 0.244094488188976377952755905512e+00),
    (9, 0.733846688281611857341361741547e+00),
    (12, 0.220588235294117647058823529412e-01),
];
/// The weights of the 5th-order error estimate (the difference of b and the 5th-order
/// weights).
const ER: [(usize, f64); 8] = [
    (1, 0.1312004499419488073250102996e-01),
    (6, -0.1225156446376204440720569753e+01),
    (7, -0.4957589496572501915214079952e+00),
    (8, 0.1664377182454986536961530415e+01),
    (9, -0.3503288487499736816886487290e+00),
    (10, 0.3341791187130174790297318841e+00),
    (11, 0.8192320648511571246570742613e-01),
    (12, -0.2235530786388629525884427845e-01),
];
/// The extra stages of the continuous extension (stage 13 is the new state).
const A14: [(usize, f64); 8] = [
    (1, 5.61675022830479523392909219681e-2),
    (7, 2.53500210216624811088794765333e-1),
    (8, -2.46239037470802489917441475441e-1),
    (9, -1.24191423263816360469010140626e-1),
    (10, 1.5329179827876569731206322685e-1),
    (11, 8.20105229563468988491666602057e-3),
    (12, 7.56789766054569976138603589584e-3),
    (13, -8.298e-3),
];
const A15: [(usize, f64); 8] = [
    (1, 3.18346481635021405060768473261e-2),
    (6, 2.83009096723667755288322961402e-2),
    (7, 5.35419883074385676223797384372e-2),
    (8, -5.49237485713909884646569340306e-2),
    (11, -1.08347328697249322858509316994e-4),
    (12, 3.82571090835658412954920192323e-4),
    (13, -3.40465008687404560802977114492e-4),
    (14, 1.41312443674632500278074618366e-1),
];
const A16: [(usize, f64); 8] = [
    (1, -4.28896301583791923408573538692e-1),
    (6, -4.69762141536116384314449447206e0),
    (7, 7.68342119606259904184240953878e0),
    (8, 4.06898981839711007970213554331e0),
    (9, 3.56727187455281109270669543021e-1),
    (13, -1.39902416515901462129418009734e-3),
    (14, 2.9475147891527723389556272149e0),
    (15, -9.15095847217987001081870187138e0),
];
/// The coefficients of the pair as its order conditions read them (`model/tests/modules`).
pub struct Tableau {
    /// The nodes c_1 .. c_16.
    pub nodes: &'static [f64; 16],
    /// The stages' rows, 1-based: (i, the non-zero (j, a_ij)) for stages 2-12 and 14-16
    /// (stage 13 is the new state, whose row is `b`).
    pub rows: [(usize, &'static [(usize, f64)]); 14],
    /// The weights of the 8th-order solution.
    pub b: &'static [(usize, f64)],
    /// The weights of the 3rd-order solution of the first error estimate.
    pub bhh: &'static [(usize, f64)],
    /// The weights of the 5th-order error estimate.
    pub er: &'static [(usize, f64)],
}

/// The pair's coefficients (above).
pub const TABLEAU: Tableau = Tableau {
    nodes: &C,
    rows: [
        (2, &A2),
        (3, &A3),
        (4, &A4),
        (5, &A5),
        (6, &A6),
        (7, &A7),
        (8, &A8),
        (9, &A9),
        (10, &A10),
        (11, &A11),
        (12, &A12),
        (14, &A14),
        (15, &A15),
        (16, &A16),
    ],
    b: &B,
    bhh: &BHH,
    er: &ER,
};

/// The weights d of the coefficients r4..r7 of the continuous extension, over the stages
/// 1, 6..16 (the stages 2..5 do not enter).
const D_STAGES: [usize; 12] = [1, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16];
const D: [[f64; 12]; 4] = [
    [
        -0.84289382761090128651353491142e+01,
        0.56671495351937776962531783590e+00,
        -0.30689499459498916912797304727e+01,
        0.23846676565120698287728149680e+01,
        0.21170345824450282767155149946e+01,
        -0.87139158377797299206789907490e+00,
        0.22404374302607882758541771650e+01,
        0.63157877876946881815570249290e+00,
        -0.88990336451333310820698117400e-01,
        0.18148505520854727256656404962e+02,
        -0.91946323924783554000451984436e+01,
        -0.44360363875948939664310572000e+01,
    ],
    [
        0.10427508642579134603413151009e+02,
        0.24228349177525818288430175319e+03,
        0.16520045171727028198505394887e+03,
        -0.37454675472269020279518312152e+03,
        -0.22113666853125306036270938578e+02,
        0.77334326684722638389603898808e+01,
        -0.30674084731089398182061213626e+02,
        -0.93321305264302278729567221706e+01,
        0.15697238121770843886131091075e+02,
        -0.31139403219565177677282850411e+02,
        -0.93529243588444783865713862664e+01,
        0.35816841486394083752465898540e+02,
    ],
    [
        0.19985053242002433820987653617e+02,
        -0.38703730874935176555105901742e+03,
        -0.18917813819516756882830838328e+03,
        0.52780815920542364900561016686e+03,
        -0.11573902539959630126141871134e+02,
        0.68812326946963000169666922661e+01,
        -0.10006050966910838403183860980e+01,
        0.77771377980534432092869265740e+00,
        -0.27782057523535084065932004339e+01,
        -0.60196695231264120758267380846e+02,
        0.84320405506677161018159903784e+02,
        0.11992291136182789328035130030e+02,
    ],
    [
        -0.25693933462703749003312586129e+02,
        -0.15418974869023643374053993627e+03,
        -0.23152937917604549567536039109e+03,
        0.35763911791061412378285349910e+03,
        0.93405324183624310003907691704e+02,
        -0.37458323136451633156875139351e+02,
        0.10409964950896230045147246184e+03,
        0.29840293426660503123344363579e+02,
        -0.43533456590011143754432175058e+02,
        0.96324553959188282948394950600e+02,
        -0.39177261675615439165231486172e+02,
        -0.14972683625798562581422125276e+03,
    ],
];

/// DOP853: sixteen stages (three of them for the extension) and the eight coefficients of
/// its extension.
#[derive(Default)]
pub(super) struct Dop853<const N: usize>(Stages<N, 16, 8>);

impl<const N: usize> Dop853<N> {
    /// y0 + dt sum_j a_j k_j over the (1-based) stages j of `a`: a stage's state, or with
    /// y0 = 0 a weighted sum of stages.
    fn combined(&self, y0: &Pair<N>, dt: f64, a: &[(usize, f64)]) -> Pair<N> {
        let mut y = *y0;
        for &(j, aj) in a {
            y.0.axpy(dt * aj, &self.0.k[j - 1].0, 1.0);
            y.1.axpy(dt * aj, &self.0.k[j - 1].1, 1.0);
        }
        y
    }
}

impl<const N: usize> EmbeddedPair<N> for Dop853<N> {
    const CONTROL: ControlConstants = ControlConstants {
        expo: 1.0 / 8.0 - 0.04 * 0.2,
        beta: 0.04,
        largest_divisor: 1.0 / 0.333,
        smallest_divisor: 1.0 / 6.0,
    };
    const STABILITY_BOUNDARY: f64 = 6.1;

    fn attempt<S: Dynamics<N>>(
        &mut self,
        rhs: &mut Rhs<'_, N, S>,
        norm: &Norm<N>,
        (t, dt, t1): (f64, f64, f64),
        y0: &Pair<N>,
        k1: &Pair<N>,
        end: &mut Evaluation<N>,
    ) -> Trial<N> {
        self.0.k[0] = *k1;
        // Stages 2..11 (1-based) from the tableau's rows; stage 12 is at the step's end.
        for &(i, a) in &TABLEAU.rows[..10] {
            let y = self.combined(y0, dt, a);
            self.0.k[i - 1] = rhs.stage(t + C[i - 1] * dt, &y);
        }
        let y12 = self.combined(y0, dt, &A12);
        self.0.k[11] = rhs.stage(t1, &y12);
        // The 8th-order increment sum_i b_i k_i, once for the new state and the estimate
        // (y1 = y0 + dt b, as Hairer's code forms it).
        let zero = (SVector::zeros(), SVector::zeros());
        let b = self.combined(&zero, 1.0, &B);
        let y1 = combine(y0, dt, &[(1.0, &b)]);
        let k13 = rhs.at(t1, &y1, end);
        self.0.k[12] = k13;
        // The two estimates: 5th order (ER) and 3rd order (b - BHH), each times dt.
        let e5 = norm.max(&self.combined(&zero, dt, &ER));
        let bhh = self.combined(&zero, 1.0, &BHH);
        let e3 = norm.max(&combine(&zero, dt, &[(1.0, &b), (-1.0, &bhh)]));
        let blend = (e5 * e5 + 0.01 * e3 * e3).sqrt();
        let error = if blend > 0.0 { e5 * e5 / blend } else { 0.0 };
        Trial::new(norm, dt, (y1, k13), error, (&y12, &self.0.k[11]))
    }

    fn dense<S: Dynamics<N>>(
        &mut self,
        rhs: &mut Rhs<'_, N, S>,
        (t, dt): (f64, f64),
        y0: &Pair<N>,
        trial: &Trial<N>,
    ) -> Dense<'_, N> {
        // Stages 14..16 (1-based), the tableau's last three rows.
        for &(i, a) in &TABLEAU.rows[11..] {
            let y = self.combined(y0, dt, a);
            self.0.k[i - 1] = rhs.stage(t + C[i - 1] * dt, &y);
        }
        let (y1, k1, k13) = (&trial.y1, &self.0.k[0], &trial.k_end);
        let ydiff = (y1.0 - y0.0, y1.1 - y0.1);
        let bspl = (k1.0 * dt - ydiff.0, k1.1 * dt - ydiff.1);
        let r3 = (ydiff.0 - k13.0 * dt - bspl.0, ydiff.1 - k13.1 * dt - bspl.1);
        let (rq, rv) = &mut self.0.r;
        [rq[0], rq[1], rq[2], rq[3]] = [y0.0, ydiff.0, bspl.0, r3.0];
        [rv[0], rv[1], rv[2], rv[3]] = [y0.1, ydiff.1, bspl.1, r3.1];
        for (row, d) in D.iter().enumerate() {
            let (mut q, mut v) = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
            for (&stage, &w) in D_STAGES.iter().zip(d) {
                q.axpy(dt * w, &self.0.k[stage - 1].0, 1.0);
                v.axpy(dt * w, &self.0.k[stage - 1].1, 1.0);
            }
            self.0.r.0[4 + row] = q;
            self.0.r.1[4 + row] = v;
        }
        Dense::Septic {
            q: &self.0.r.0,
            v: &self.0.r.1,
        }
    }
}
