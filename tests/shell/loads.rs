//! GOAL: the pressure load is the right physics: a deep hinged cap under a small follower
//! pressure deflects at its apex as the membrane solution of a pressurised sphere,
//! w = p R^2 (1 - nu) / (2 E h) (Timoshenko & Woinowsky-Krieger, ch. 14), the edge's
//! bending boundary layer being far away; and a dead pressure agrees with it in the linear
//! range.

use shell1d::{PressureKind, ShellModel, ShellParams, Support};
use snapcap::linalg::SkylineLdlt;

fn apex_deflection(kind: PressureKind, support: Support, h: f64) -> (f64, f64) {
    let mut p = ShellParams::full_cap(25.0, h, 1.0, 0.3);
    p.support = support;
    let m = ShellModel::new(p.clone()).unwrap();
    let u0 = m.reference_state();
    let n = m.ndof();
    let mut k = vec![0.0; m.tangent_pattern().len()];
    m.assemble(
        &u0,
        0.0,
        shell1d::Assembly {
            residual: None,
            tangent: Some(&mut k),
            residual_kappa: None,
        },
    );
    let mut ldlt = SkylineLdlt::from_pattern(n, m.tangent_pattern());
    ldlt.load(&k);
    ldlt.factor().unwrap();
    assert_eq!(
        ldlt.negative_pivots(),
        0,
        "the supported cap has no rigid mode"
    );
    let pr = 1e-9;
    let mut du: Vec<f64> = m
        .pressure_force(&u0, kind)
        .iter()
        .map(|v| -pr * v)
        .collect();
    ldlt.solve_in_place(&mut du);
    let u: Vec<f64> = u0.iter().zip(&du).map(|(a, b)| a + b).collect();
    let w = m.observe(&u).apex_deflection;
    let membrane = pr * p.radius.powi(2) * (1.0 - p.nu) / (2.0 * p.e_passive * h);
    (w, membrane)
}

#[test]
fn hinged_deep_cap_under_pressure_matches_the_membrane_sphere() {
    let mut errs = Vec::new();
    for h in [0.25, 0.0625] {
        let (w, m) = apex_deflection(PressureKind::Follower, Support::Hinged, h);
        let (wd, _) = apex_deflection(PressureKind::Dead, Support::Hinged, h);
        let (wc, _) = apex_deflection(PressureKind::Follower, Support::Clamped, h);
        println!(
            "h/R = {}: apex deflection {w:.6e} (dead {wd:.6e}, clamped {wc:.6e}), membrane {m:.6e}",
            h / 25.0
        );
        errs.push((w - m).abs() / m);
        assert!(w > 0.0, "a pressure pushing inward moves the apex down");
    }
    // The edge's bending boundary layer (width sqrt(R h)) adds to the apex's deflection
    // relative to the edge a part of relative size O(sqrt(h/R)): quartering h/R halves it.
    let ratio = errs[0] / errs[1];
    println!("relative differences {errs:?}, ratio {ratio:.3}");
    assert!(errs[1] < 0.035 && (1.8..2.2).contains(&ratio), "{errs:?}");
}

/// A clamped shallow cap of rise parameter `lam` (lambda^2 = 4 sqrt(3 (1 - nu^2)) H/h),
/// h/R = 1e-4, nu = 0.3, under follower pressure: p_cr / p_cl at the first fold, if any.
fn clamped_snap(lam: f64, ds_max: f64) -> Option<f64> {
    let p = snapcap::classical::clamped_cap(lam, 0.3, Some(48));
    let mut s = snapcap::models::shell::default_settings(&p);
    s.stop_at_first_fold = true;
    s.ds_max = ds_max;
    s.ds_initial = s.ds_initial.min(ds_max);
    let pcl = snapcap::models::shell::classical_pressure(&p);
    let run = snapcap::run::run_shell(p, &s, &mut |_| {}).unwrap();
    run.snap.map(|sn| sn.value / pcl)
}

#[test]
fn clamped_shallow_caps_snap_only_above_the_rise_threshold() {
    // Axisymmetric snap-through of clamped shallow caps under pressure exists only above
    // lambda ~ 3.2 (Budiansky 1959; Weinitschke 1960).
    assert!(clamped_snap(2.5, 0.4).is_none() && clamped_snap(3.0, 0.4).is_none());
    let p35 = clamped_snap(3.5, 0.4).expect("a fold above the threshold");
    println!("lambda 3.5: p_cr/p_cl = {p35:.4}");
    assert!(p35 > 0.3 && p35 < 1.2);
    // The fold's pressure does not depend on the steps (positions are scaled by the cap
    // height for mechanical loads; against R a shallow cap's motion would be invisible).
    for lam in [5.0, 7.0] {
        let (a, b) = (
            clamped_snap(lam, 0.4).unwrap(),
            clamped_snap(lam, 0.02).unwrap(),
        );
        println!("lambda {lam}: p_cr/p_cl = {a:.6} (ds_max 0.4), {b:.6} (0.02)");
        assert!((a - b).abs() < 1e-8 * a);
    }
}

/// (axisymmetric snap p_cr/p_cl, first bifurcation (n, p_b/p_cl, before the fold)).
fn clamped_stability(lam: f64) -> (Option<f64>, Option<(usize, f64, bool)>) {
    let p = snapcap::classical::clamped_cap(lam, 1.0 / 3.0, Some(48));
    let mut s = snapcap::models::shell::default_settings(&p);
    s.stop_at_first_fold = true;
    let pcl = snapcap::models::shell::classical_pressure(&p);
    let run = snapcap::run::run_shell(p, &s, &mut |_| {}).unwrap();
    let b = snapcap::models::shell::symmetry::first_bifurcation(&run.model, &run.path, 16, &s);
    (
        run.snap.map(|sn| sn.value / pcl),
        b.map(|b| (b.n, b.value / pcl, b.before_fold)),
    )
}

#[test]
fn clamped_caps_bifurcate_asymmetrically_before_snapping_above_lambda_5_5() {
    // Huang (1964): asymmetric bifurcation precedes the axisymmetric snap of clamped
    // shallow caps under pressure for lambda beyond ~5.5, with more waves as lambda grows.
    let (_, b5) = clamped_stability(5.0);
    assert!(
        b5.is_none_or(|b| !b.2),
        "lambda 5 stays axisymmetric up to its snap: {b5:?}"
    );
    let mut modes = Vec::new();
    for lam in [6.0, 8.0, 12.0] {
        let (snap, b) = clamped_stability(lam);
        let (n, pb, before) = b.expect("a bifurcation");
        println!(
            "lambda {lam}: axisymmetric snap {snap:?}, bifurcation n = {n} at p/p_cl = {pb:.4}"
        );
        assert!(before && pb < snap.unwrap());
        modes.push(n);
    }
    assert!(modes.windows(2).all(|w| w[1] > w[0]), "{modes:?}");
}
