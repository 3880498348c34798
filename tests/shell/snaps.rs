//! GOAL: which fold is the snap (docs/MODEL.md §2). Every fold of a stimulus path is
//! classified by where the cap lands at its stimulus: `global` when it lands inverted,
//! `local` when the rim stays. Fully active and active-edge caps snap globally at their
//! first fold; small active bulks first invert their centre alone and snap globally later
//! (or not at all on the followed path). The landing state of the fully active cap is the
//! mirror image of the uninverted equilibrium at 2/R - kappa_c (an exact property of the
//! natural-curvature problem, tests/shell/findings.rs), and the energy the snap releases
//! converges with the mesh.
//!
//! PARAMETERS: the reference cap R = 25 mm, h = 1 mm, theta = 0.8 rad, nu = 0.5 (depth 4),
//! with edge and bulk active regions; fully active caps of the demo (h/R 0.015 to 0.135).
//! REFERENCES: Stein-Montalvo et al. (the source paper): the global snap of small active
//! bulks diverges; the mirror symmetry of the fully active cap.

use shell1d::ShellParams;

use crate::findings::mirrored;
use snapcap::case::Case;
use snapcap::harness::outcome_of;
use snapcap::record::{CapResult, FoldKind, Model};
use snapcap::run::{RunOptions, run_shell};

fn shell(config: &str, fraction: Option<f64>, cap: Option<(f64, f64, f64)>) -> CapResult {
    let mut o: Vec<(String, toml::Value)> = vec![
        ("active.config".into(), toml::Value::String(config.into())),
        ("shell.modes".into(), toml::Value::Integer(0)),
    ];
    if let Some(f) = fraction {
        o.push(("active.fraction".into(), toml::Value::Float(f)));
    }
    if let Some((r, h, theta)) = cap {
        o.extend([
            ("cap.R".into(), toml::Value::Float(r)),
            ("cap.h".into(), toml::Value::Float(h)),
            ("cap.theta".into(), toml::Value::Float(theta)),
        ]);
    }
    let case = Case::default().with_overrides(&o).unwrap();
    let options = RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: true,
    };
    outcome_of(Model::Shell, &case, &options)
        .result()
        .expect("solved")
        .clone()
}

#[test]
fn fully_active_and_active_edge_caps_snap_globally_at_their_first_fold() {
    for (config, fraction, cap) in [
        ("full", None, None),
        ("full", None, Some((45.25, 0.7, 0.52))),
        ("full", None, Some((9.65, 1.3, 1.14))),
        ("edge", Some(0.4), None),
        ("edge", Some(0.6), None),
        ("edge", Some(0.8), None),
    ] {
        let r = shell(config, fraction, cap);
        let g = r.global_snap.expect("a global snap");
        println!(
            "{config} {fraction:?} {cap:?}: kinds {:?}, global at kappa R {:.5}, lands at dbeta_out {:.4}, apex {:.4} mm, releases {:.4e} N mm",
            r.fold_kinds,
            g.kappa_r,
            g.landing.dbeta_out,
            g.landing.apex_deflection,
            g.energy_released
        );
        assert_eq!(r.fold_kinds.len(), r.folds.len());
        assert_eq!(r.fold_kinds[0], FoldKind::Global);
        assert_eq!(g.index, 0);
        assert_eq!(Some(g.kappa), r.kappa_c);
        assert_eq!(r.global_over_full, r.kappa_c_over_full);
        assert!(g.energy_released > 0.0);
    }
}

#[test]
fn small_active_bulks_invert_their_centre_first_and_snap_later_or_never() {
    // theta_a/theta = 0.5: the first fold lands dimpled (rim unflipped), a later fold met
    // on the dimpled branch inverts the cap; 0.45: the global snap needs about three times
    // the fully active stimulus; 0.4: none up to kappa_max_R (the source paper's
    // divergence). Measured ratios: 1.5347, 3.0466, none (docs/VALIDATION.md).
    let r50 = shell("bulk", Some(0.5), None);
    let r45 = shell("bulk", Some(0.45), None);
    let r40 = shell("bulk", Some(0.4), None);
    for r in [&r50, &r45, &r40] {
        assert_eq!(r.fold_kinds[0], FoldKind::Local, "{:?}", r.fold_kinds);
    }
    let (g50, g45) = (r50.global_snap.unwrap(), r45.global_snap.unwrap());
    assert!(g50.index > 0 && g50.kappa > r50.kappa_c.unwrap());
    assert!(g45.index > 0 && g45.kappa > r45.kappa_c.unwrap());
    let (q50, q45) = (r50.global_over_full.unwrap(), r45.global_over_full.unwrap());
    assert!(
        q45 > 1.5 * q50,
        "the global snap grows as theta_a falls: {q50} {q45}"
    );
    assert!(r40.global_snap.is_none() && r40.global_over_full.is_none());
    // The first fold (kappa_c) falls back as theta_a falls: it is a local inversion.
    assert!(r40.kappa_c_over_full.unwrap() < r50.kappa_c_over_full.unwrap());
}

#[test]
fn the_fully_active_cap_lands_on_the_mirror_of_its_state_at_two_over_r_minus_kappa_c() {
    use snapcap::continuation::landing::landing;
    use snapcap::continuation::solve_at;
    use snapcap::model::CapModel;
    let mut gaps = Vec::new();
    let mut released = Vec::new();
    for n in [16, 32, 64, 128] {
        let mut p = ShellParams::reference_cap();
        p.elements = n;
        let s = snapcap::models::shell::default_settings(&p);
        let run = run_shell(p.clone(), &s, &mut |_| {}).unwrap();
        let fold = run.path.first_fold().unwrap();
        let l = landing(&run.model, &run.path, fold, &run.settings).expect("a landing");
        // The uninverted equilibrium at 2/R - kappa_c, from the stress-free cap.
        let m = &run.model.model;
        let mirror_kappa = 2.0 / p.radius - fold.lambda;
        let u = solve_at(
            &run.model,
            &m.reference_state(),
            mirror_kappa,
            &run.settings,
        )
        .expect("the uninverted state at 2/R - kappa_c");
        let um = mirrored(m, &u);
        let gap =
            l.u.iter()
                .zip(&um)
                .zip(m.unknown_scales())
                .map(|((a, b), c)| ((a - b) * c).abs())
                .fold(0.0, f64::max);
        let (ol, om) = (run.model.observe(&l.u), run.model.observe(&um));
        let e = run.model.energy(&fold.u, fold.lambda) - run.model.energy(&l.u, l.lambda);
        println!(
            "N = {n}: landing dbeta_out {:.6} (mirror {:.6}), apex {:.6} (mirror {:.6}) mm, scaled gap {gap:.3e}, energy released {e:.8e} N mm",
            ol.dbeta_out, om.dbeta_out, ol.apex_deflection, om.apex_deflection
        );
        gaps.push(gap);
        released.push(e);
    }
    // The mirror symmetry holds up to the reference meridian's interpolation error,
    // O(le^2): the gap falls at second order; the energy released converges (its
    // differences fall by more than 4 per halving).
    for w in gaps.windows(2) {
        assert!((w[0] / w[1]).log2() > 1.5, "{gaps:?}");
    }
    assert!(gaps[3] < 1e-3, "{gaps:?}");
    assert!(released.iter().all(|&e| e > 0.0));
    let d: Vec<f64> = released.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
    assert!(d[1] < d[0] / 4.0 && d[2] < d[1] / 4.0, "{released:?}");
}
