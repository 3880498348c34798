//! GOAL: kappa_c is exact to the discretisation, not to the step size (relative 1e-8 for
//! a fixed mesh), every fold is confirmed by the tangent's inertia, and the path goes on
//! past the fold onto the inverted branch.
//! PARAMETERS: the reference cap, edge 0.6 and full; default mesh.

use shell1d::{Config, ShellParams};
use snapcap::continuation::Termination;
use snapcap::models::shell::default_settings;
use snapcap::run::run_shell;

#[test]
fn kappa_c_does_not_depend_on_the_steps() {
    for p in [
        ShellParams::reference_cap(),
        ShellParams::reference_cap().with_active(Config::Edge, 0.6),
    ] {
        let mut values = Vec::new();
        for (ds0, dsmax) in [(0.05, 0.4), (0.01, 0.05), (0.2, 1.0), (0.003, 0.02)] {
            let mut s = default_settings(&p);
            s.ds_initial = ds0;
            s.ds_max = dsmax;
            s.stop_at_first_fold = true;
            let run = run_shell(p.clone(), &s, &mut |_| {}).unwrap();
            let snap = run.snap.unwrap();
            assert!(snap.located);
            values.push((snap.value, run.path.points.len()));
        }
        println!("{:?}: kappa_c with various steps {values:?}", p.config);
        let k0 = values[0].0;
        for (k, _) in &values {
            assert!((k - k0).abs() < 1e-9 * k0, "{values:?}");
        }
        // The step sizes differed (different numbers of points).
        assert!(values.iter().any(|v| v.1 != values[0].1));
    }
}

#[test]
fn folds_are_confirmed_by_inertia_and_the_path_continues_past_them() {
    let p = ShellParams::reference_cap().with_active(Config::Edge, 0.6);
    let run = run_shell(p.clone(), &default_settings(&p), &mut |_| {}).unwrap();
    assert!(
        matches!(run.path.termination, Termination::Finished(_)),
        "{:?}",
        run.path.termination
    );
    let pts = &run.path.points;
    let first = run.path.first_fold().unwrap();
    // Stable up to the first fold, one negative eigenvalue right after it.
    assert!(pts[..first.after].iter().all(|q| q.negative_pivots == 0));
    let next = pts[first.after..].iter().find(|q| !q.is_fold).unwrap();
    assert_eq!(next.negative_pivots, 1);
    // kappa_c is the largest kappa of the stable pre-fold branch.
    let kmax = pts[..first.after]
        .iter()
        .map(|q| q.lambda)
        .fold(f64::MIN, f64::max);
    assert!(first.lambda >= kmax);
    // The path ends everted and stable on the inverted branch, beyond the mirrored shape.
    let last = pts.last().unwrap();
    assert_eq!(last.negative_pivots, 0);
    let o = run.model.model.observe(&last.u);
    assert!(o.dbeta_out > 2.0 * p.theta);
    // Along a path the folds alternate between maxima and minima of kappa.
    let kinds: Vec<f64> = run
        .path
        .folds
        .iter()
        .map(|f| pts[f.after - 1].dlambda_ds.signum())
        .collect();
    assert_eq!(kinds[0], 1.0, "the first fold is a maximum");
    for w in kinds.windows(2) {
        assert_eq!(w[0], -w[1], "{kinds:?}");
    }
    for (f, k) in run.path.folds.iter().zip(&kinds) {
        let before = pts[f.after - 1].lambda;
        assert!(
            (f.lambda - before) * k >= 0.0,
            "a maximum lies above its neighbours, a minimum below"
        );
    }
}

/// Every record says where its path ended and why (`end`): a path stopped at its first
/// fold ends there; one cut by `path.max_steps` says so, with the steps it accepted and
/// the parameter it reached (below the fold's), and its outcome names the key.
#[test]
fn the_record_says_where_the_path_ended_and_why() {
    use snapcap::case::Case;
    use snapcap::harness::{RunOptions, solve};
    use snapcap::models::shell::ShellProblem;
    use snapcap::record::EndReason;
    let opts = RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: false,
    };
    let case = Case::default();
    let full = solve::<ShellProblem>(&case, &opts, &mut |_| {})
        .unwrap()
        .result;
    let end = full.end.unwrap();
    assert_eq!(end.reason, EndReason::Fold);
    assert_eq!(end.steps + 1, full.path_points);
    let mut short = case.clone();
    short.path.max_steps = 3;
    let cut = solve::<ShellProblem>(&short, &opts, &mut |_| {})
        .unwrap()
        .result;
    let e = cut.end.unwrap();
    println!("{}: {e:?}", cut.outcome);
    assert!(!cut.fold && e.reason == EndReason::StepLimit, "{e:?}");
    assert!(e.steps <= 3 && e.kappa.unwrap() < full.kappa_c.unwrap());
    assert!(
        cut.outcome.contains("path.max_steps = 3"),
        "{}",
        cut.outcome
    );
}

/// GOAL: the membrane strain (lambda^2 - 1)/2 cannot tell a stretch from its negative, so
/// the interface's split stretches admit states the material never reaches (the meridian
/// squeezed to a point and turned back on itself, the same curve as (phi + pi, -lambda)).
/// A path that passed through lambda = 0 used to go round a loop of such states for
/// ever: the bulk cap below listed its 14 folds four times over and ended at the step
/// limit (1534 points). Now such a state ends the path as inadmissible, every point kept
/// has positive stretches, and every fold is listed once.
/// PARAMETERS: R = 25 mm, h = 2 mm, theta = 0.8 rad, nu = 0.3, active bulk 0.5125 theta.
#[test]
fn a_meridian_folded_over_through_a_vanishing_stretch_ends_the_path() {
    use shell1d::model::NodeDofs;
    let p = ShellParams::full_cap(25.0, 2.0, 0.8, 0.3).with_active(Config::Bulk, 0.5125);
    let run = run_shell(p.clone(), &default_settings(&p), &mut |_| {}).unwrap();
    let model = &run.model.model;
    let Some(NodeDofs::Interface {
        phi,
        lam_minus,
        lam_plus,
        ..
    }) = model.interface_node.map(|i| model.node_dofs[i])
    else {
        panic!("a split interface")
    };
    // The spurious symmetry itself: (phi + pi, -lambda-, -lambda+) is the same meridian,
    // with the same energy, at any state.
    let q = &run.path.points[run.path.points.len() / 2];
    let mut mirrored = q.u.clone();
    mirrored[phi] += std::f64::consts::PI;
    mirrored[lam_minus] = -mirrored[lam_minus];
    mirrored[lam_plus] = -mirrored[lam_plus];
    let (e, e_m) = (
        model.energy(&q.u, q.lambda),
        model.energy(&mirrored, q.lambda),
    );
    assert!((e - e_m).abs() <= 1e-12 * e.abs(), "{e} vs {e_m}");
    assert!(model.folded_over(&mirrored).is_some());

    match &run.path.termination {
        Termination::Inadmissible(why) => assert!(why.contains("folds over"), "{why}"),
        t => panic!("the path should end where the meridian folds over, not at {t:?}"),
    }
    assert!(
        run.path
            .points
            .iter()
            .all(|q| q.u[lam_minus] > 0.0 && q.u[lam_plus] > 0.0)
    );
    let folds: Vec<f64> = run.path.folds.iter().map(|f| f.lambda).collect();
    for (i, a) in folds.iter().enumerate() {
        for b in &folds[i + 1..] {
            assert!(
                (a - b).abs() > 1e-9 * a.abs(),
                "a fold listed twice: {folds:?}"
            );
        }
    }
    // The snap itself is unchanged: the first fold, landing inverted.
    assert!(run.path.folds.len() >= 2 && run.path.points.len() < 500);
    println!(
        "{} folds, {} points, kappa_c = {:.10e}",
        folds.len(),
        run.path.points.len(),
        folds[0]
    );
}
