//! The DOP853 pair's coefficients against its order conditions.

use model::integrate::dop853::TABLEAU;

#[test]
fn each_stage_sits_at_its_node() {
    // sum_j a_ij = c_i (stage 13 is the new state: its row is b, its node 1).
    for &(i, row) in &TABLEAU.rows {
        let sum: f64 = row.iter().map(|&(_, a)| a).sum();
        assert!(
            (sum - TABLEAU.nodes[i - 1]).abs() < 1e-13,
            "stage {i}: {sum} vs {}",
            TABLEAU.nodes[i - 1]
        );
    }
}

#[test]
fn the_weights_integrate_polynomials_to_the_methods_orders() {
    // Quadrature conditions sum_i w_i c_i^k = 1 / (k + 1): b for k <= 7 (8th order),
    // the 3rd-order weights BHH for k <= 2, and the 5th-order error weights ER (b minus
    // the 5th-order weights) give 0 for k <= 4.
    let node = |j: usize| if j == 13 { 1.0 } else { TABLEAU.nodes[j - 1] };
    let moment =
        |w: &[(usize, f64)], k: i32| -> f64 { w.iter().map(|&(j, x)| x * node(j).powi(k)).sum() };
    for k in 0..=7 {
        let m = moment(TABLEAU.b, k);
        assert!((m - 1.0 / f64::from(k + 1)).abs() < 1e-13, "b, c^{k}: {m}");
    }
    for k in 0..=2 {
        let m = moment(TABLEAU.bhh, k);
        assert!(
            (m - 1.0 / f64::from(k + 1)).abs() < 1e-13,
            "bhh, c^{k}: {m}"
        );
    }
    for k in 0..=4 {
        let m = moment(TABLEAU.er, k);
        assert!(m.abs() < 1e-12, "er, c^{k}: {m}");
    }
}
