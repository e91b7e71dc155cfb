//! Tolerance bias of the full-run statistics (issue 14, item 5):
//! `cargo run --release -p rattle-model --example tolerance_bias -- MEMBERS TOL...`.
//!
//! Runs MEMBERS perturbed starts of the reference gearbox at each tolerance and prints, per
//! statistic, the mean and standard deviation at each tolerance and the shift of each mean
//! from the tightest tolerance's in units of the standard error of the difference.
//!
//! `-- range MEMBERS TOL REFERENCE_TOL`: the nominal run and 6 perturbed runs at TOL against
//! the range of MEMBERS runs at REFERENCE_TOL, statistic by statistic.

use model::ensemble::{self, RunStatistics};
use model::reference_gearbox;

fn range(args: &[String]) {
    let members: usize = args[0].parse().expect("MEMBERS");
    let (tol, reference): (f64, f64) = (args[1].parse().unwrap(), args[2].parse().unwrap());
    let gearbox = reference_gearbox();
    let cases: Vec<(f64, Option<usize>)> = (0..members)
        .map(|j| (reference, Some(j)))
        .chain([(tol, None)])
        .chain((0..6).map(|j| (tol, Some(100_000 + j))))
        .collect();
    let start = std::time::Instant::now();
    let runs = ensemble::run_many(&gearbox, &cases).expect("every run completes");
    println!(
        "{} runs in {:.1} s",
        runs.len(),
        start.elapsed().as_secs_f64()
    );
    let (refs, defaults) = runs.split_at(members);
    for (k, run) in defaults.iter().enumerate() {
        let rows = ensemble::compare(run, refs);
        let outside: Vec<String> = rows
            .iter()
            .filter(|r| !r.inside)
            .map(|r| {
                format!(
                    "{} ({:.4e} vs [{:.4e}, {:.4e}])",
                    r.name, r.value, r.range.0, r.range.1
                )
            })
            .collect();
        println!(
            "run {k}: {} of {} inside; outside: {outside:#?}",
            rows.len() - outside.len(),
            rows.len()
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("range") {
        return range(&args[1..]);
    }
    let members: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(16);
    let tolerances: Vec<f64> = args.iter().skip(1).filter_map(|a| a.parse().ok()).collect();
    let tolerances = if tolerances.is_empty() {
        vec![1e-6, 1e-7, 1e-8, 1e-9]
    } else {
        tolerances
    };
    let gearbox = reference_gearbox();
    let cases: Vec<(f64, Option<usize>)> = tolerances
        .iter()
        .flat_map(|&t| (0..members).map(move |j| (t, Some(j))))
        .collect();
    let start = std::time::Instant::now();
    let runs = ensemble::run_many(&gearbox, &cases).expect("every run completes");
    println!(
        "{} runs in {:.1} s wall",
        runs.len(),
        start.elapsed().as_secs_f64()
    );
    let groups: Vec<&[RunStatistics]> = runs.chunks(members).collect();
    let tightest = groups.last().unwrap();
    print!("{:38}", "statistic");
    for t in &tolerances {
        print!(" | tol {t:.0e}: mean (sd) shift/se");
    }
    println!();
    for (k, (name, _)) in tightest[0].iter().enumerate() {
        let column = |g: &[RunStatistics]| -> Vec<f64> { g.iter().map(|r| r[k].1).collect() };
        let (m_ref, s_ref) = ensemble::mean_sd(&column(tightest));
        print!("{name:38}");
        for g in &groups {
            let (m, s) = ensemble::mean_sd(&column(g));
            let se = ((s * s + s_ref * s_ref) / members as f64).sqrt();
            let shift = if se > 0.0 { (m - m_ref) / se } else { 0.0 };
            print!(" | {m:11.4e} ({s:8.2e}) {shift:+6.1}");
        }
        println!();
    }
}
