//! GOAL: mesh convergence of the shell's kappa_c and interface rotation, with the observed
//! order, for the fully active reference cap and for edge and bulk active regions
//! (docs/MODEL.md §3: the split interface stretch must keep the full order).
//!
//! MESH: the default graded meridian mesh, N = 8, 16, 32, 64, 128 elements (each halving
//! the element sizes of the same family), reference N = 256.
//! BOUNDARY CONDITIONS: pole held (r = 0, z = R, phi = 0), free edge.
//! PARAMETERS: R = 25 mm, h = 1 mm, theta = 0.8 rad, nu = 0.5, E = 1 MPa.
//! REFERENCE: the theory of conforming Hermite-cubic (C1, p = 3) discretisations of a
//! fourth-order problem: strain errors O(le^2), energy and critical-load errors
//! O(le^(2(p-1))) = O(le^4). The tolerance on the observed order (>= 3.5) separates the
//! expected 4 from the 1 that a continuous interface stretch gives (shown below too).

use shell1d::{Config, ShellParams};
use snapcap::models::shell::default_settings;
use snapcap::run::run_shell;

fn fold(config: Config, fraction: f64, elements: usize, continuous: bool) -> (f64, f64) {
    let mut p = ShellParams::reference_cap().with_active(config, fraction);
    p.elements = elements;
    p.continuous_stretch = continuous;
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_shell(p, &s, &mut |_| {}).unwrap();
    let snap = run.snap.expect("the reference cap snaps");
    assert!(snap.located, "the fold must be located, not interpolated");
    (
        snap.value,
        snap.observables
            .dbeta_in
            .unwrap_or(snap.observables.dbeta_out),
    )
}

/// Observed orders log2(|e_N| / |e_2N|) against the finest mesh, and the values.
fn study(config: Config, fraction: f64, continuous: bool) -> (Vec<f64>, Vec<f64>, Vec<(f64, f64)>) {
    let meshes = [8, 16, 32, 64, 128];
    let reference = fold(config, fraction, 256, continuous);
    let vals: Vec<(f64, f64)> = meshes
        .iter()
        .map(|&n| fold(config, fraction, n, continuous))
        .collect();
    let order = |f: fn(&(f64, f64)) -> f64| -> Vec<f64> {
        vals.windows(2)
            .map(|w| ((f(&w[0]) - f(&reference)).abs() / (f(&w[1]) - f(&reference)).abs()).log2())
            .collect()
    };
    let ok = order(|v| v.0);
    let ob = order(|v| v.1);
    println!(
        "{config:?} {fraction} continuous={continuous}: reference kappa_c = {:.12e}, angle = {:.10}",
        reference.0, reference.1
    );
    for (k, (n, v)) in meshes.iter().zip(&vals).enumerate() {
        println!(
            "  N = {n:4}: kappa_c = {:.12e} (rel. err {:.2e}), angle = {:.10} (err {:.2e}){}",
            v.0,
            (v.0 - reference.0).abs() / reference.0,
            v.1,
            (v.1 - reference.1).abs(),
            if k > 0 {
                format!(", orders {:.2} / {:.2}", ok[k - 1], ob[k - 1])
            } else {
                String::new()
            }
        );
    }
    let mut all = vals.clone();
    all.push(reference);
    (ok, ob, all)
}

#[test]
fn full_cap_converges_at_fourth_order() {
    let (ok, ob, vals) = study(Config::Full, 1.0, false);
    // Orders between N = 16, 32, 64 (asymptotic, above the round-off of the finest pair).
    assert!(ok[1] > 3.5 && ok[2] > 3.5, "kappa_c orders {ok:?}");
    assert!(ob[1] > 3.0, "dbeta_out orders {ob:?}");
    // The default mesh (32 elements) is within 1e-4 of the converged kappa_c (here ~5e-7).
    let rel = (vals[2].0 - vals[5].0).abs() / vals[5].0;
    assert!(rel < 1e-5, "default-mesh error {rel:e}");
}

#[test]
fn edge_and_bulk_keep_the_order_with_the_split_stretch() {
    for (config, fraction) in [(Config::Edge, 0.5), (Config::Bulk, 0.5)] {
        let (ok, _ob, vals) = study(config, fraction, false);
        assert!(ok[2] > 3.5, "{config:?}: kappa_c orders {ok:?}");
        let rel = (vals[2].0 - vals[5].0).abs() / vals[5].0;
        assert!(rel < 1e-5, "{config:?}: default-mesh error {rel:e}");
        // dbeta_in converges as fast; its errors fall below 1e-8 rad at N = 64.
        assert!(
            (vals[3].1 - vals[5].1).abs() < 1e-7,
            "{config:?}: dbeta_in at N=64 off by {:e}",
            (vals[3].1 - vals[5].1).abs()
        );
    }
}

#[test]
fn a_continuous_interface_stretch_converges_at_first_order_only() {
    // docs/MODEL.md §3: forcing a continuous stretch where kappa jumps is a consistency
    // error of order le at the interface. Errors against the converged (split) solution.
    let truth = fold(Config::Edge, 0.5, 256, false);
    let errs: Vec<f64> = [32, 64, 128, 256]
        .iter()
        .map(|&n| (fold(Config::Edge, 0.5, n, true).1 - truth.1).abs())
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let shown: Vec<String> = errs.iter().map(|e| format!("{e:.3e}")).collect();
    println!("continuous stretch, dbeta_in errors {shown:?}, orders {orders:.3?}");
    for o in &orders {
        assert!(
            *o > 0.8 && *o < 1.2,
            "dbeta_in orders {orders:?} should be 1"
        );
    }
    // With the split, N = 32 is already better than the continuous stretch at N = 256.
    let split32 = (fold(Config::Edge, 0.5, 32, false).1 - truth.1).abs();
    assert!(split32 < errs[3], "{split32:e} vs {:e}", errs[3]);
}
