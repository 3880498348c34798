//! GOAL: a held load is applied first by a preload path, then the stimulus is followed
//! from that state (pressure plus natural curvature, as Holmes et al. 2018 load caps).
//! Checked at the two ends of the range against the shell's own pure folds: as the held
//! follower pressure p goes to 0, kappa_c goes to the pure-stimulus kappa_c; as p goes to
//! the pure-pressure fold p_c, kappa_c goes to 0; beyond p_c the preload itself folds, at
//! exactly p_c (the preload path and the pressure path are two routes to one fold).
//!
//! MESH: the default (32 elements). BOUNDARY CONDITIONS: free edge, sealed cap (the
//! follower pressure's volume closed by the edge plane). PARAMETERS: the reference cap
//! (R = 25 mm, h = 1 mm, theta = 0.8, nu = 0.5).

use snapcap::case::{Case, parse_value};
use snapcap::record::Model;

fn case(overrides: &[(&str, String)]) -> Case {
    let o: Vec<(String, toml::Value)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), parse_value(v)))
        .collect();
    Case::default().with_overrides(&o).unwrap()
}

#[test]
fn held_pressure_then_stimulus_meets_both_pure_folds() {
    let kappa_pure = snapcap::harness::kappa_c(Model::Shell, &Case::default()).unwrap();
    let p_c = {
        let c = case(&[("load.parameter", "\"pressure\"".into())]);
        let run = snapcap::run::CapRun::<snapcap::models::shell::ShellProblem>::of_case(
            &c,
            &snapcap::run::RunOptions {
                after_fold: false,
                ..snapcap::run::RunOptions::single()
            },
            &mut |_| {},
        )
        .unwrap();
        run.snap.unwrap().value
    };
    let mut previous = kappa_pure;
    let mut table = Vec::new();
    for f in [0.001, 0.25, 0.5, 0.75, 0.9, 0.99] {
        let c = case(&[("load.pressure", format!("{}", f * p_c))]);
        let k = snapcap::harness::kappa_c(Model::Shell, &c).expect("a fold");
        table.push((f, k / kappa_pure));
        assert!(k < previous, "kappa_c falls as the held pressure grows");
        previous = k;
    }
    println!("p / p_c, kappa_c / kappa_c(p = 0): {table:?}");
    // The ends: continuity at p -> 0, and kappa_c -> 0 as p -> p_c (to first order in
    // 1 - p/p_c: the fold is a smooth curve in the (p, kappa) plane crossing both axes).
    assert!((table[0].1 - 1.0).abs() < 2e-3, "{:?}", table[0]);
    let (f, r) = table[5];
    assert!(r < 2.0 * (1.0 - f), "{r}");
    // Beyond p_c there is no preloaded equilibrium: the preload folds at p_c itself.
    let over = case(&[("load.pressure", format!("{}", 1.01 * p_c))]);
    let e = snapcap::harness::outcome_of(Model::Shell, &over, &snapcap::run::RunOptions::single());
    let msg = e.error().expect("refused").to_string();
    assert!(msg.contains("snaps under them"), "{msg}");
    let at: f64 = msg
        .split("a fold at ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(
        (at * 1.01 - 1.0).abs() < 2e-6,
        "preload fold at {at} of 1.01 p_c"
    );
}

#[test]
fn a_held_edge_moment_lowers_kappa_c() {
    let kappa_pure = snapcap::harness::kappa_c(Model::Shell, &Case::default()).unwrap();
    let k = snapcap::harness::kappa_c(Model::Shell, &case(&[("load.edge_moment", "0.002".into())]))
        .unwrap();
    // The stimulus acts on a free cap like the edge moment D (1 + nu) kappa (docs/MODEL.md
    // section 3): a held moment M that curls the edge up stands in for part of it.
    assert!(k < kappa_pure, "{k} vs {kappa_pure}");
}
