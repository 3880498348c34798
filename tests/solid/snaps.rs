//! GOAL: the solid classifies its folds as the shell does (docs/MODEL.md §2: the same
//! analysis of the path for every model): the fully active reference cap snaps globally
//! at its first fold and lands inverted; at theta_a/theta = 0.5 the two models' global
//! snaps agree to the thin-shell reduction's error although their first folds differ in
//! kind (the shell's first fold only dimples the cap, the solid's inverts it); at 0.4 the
//! first fold is a local inversion in both.
//!
//! MESH: the solid's default (2 x 10 theta/sqrt(h/R) elements). REFERENCES: the shell
//! (tests/shell/snaps.rs).

use snapcap::case::Case;
use snapcap::harness::outcome_of;
use snapcap::record::{CapResult, FoldKind, Model};
use snapcap::run::RunOptions;

fn run(model: Model, config: &str, fraction: Option<f64>) -> CapResult {
    let mut c = Case::default();
    c.active.config = match config {
        "full" => snapcap::case::ActiveConfig::Full,
        _ => snapcap::case::ActiveConfig::Bulk,
    };
    c.active.fraction = fraction;
    c.shell.modes = Some(0);
    c.solid.modes = Some(0);
    let options = RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: true,
    };
    outcome_of(model, &c, &options)
        .result()
        .expect("solved")
        .clone()
}

#[test]
fn the_solid_tells_the_global_snap_from_a_local_inversion_as_the_shell() {
    let full = run(Model::Solid, "full", None);
    let g = full
        .global_snap
        .expect("the fully active cap snaps globally");
    assert_eq!(full.fold_kinds[0], FoldKind::Global);
    assert_eq!((g.index, Some(g.kappa)), (0, full.kappa_c));
    assert!(g.energy_released > 0.0 && g.landing.dbeta_out > 0.8);
    let (solid, shell) = (
        run(Model::Solid, "bulk", Some(0.5)),
        run(Model::Shell, "bulk", Some(0.5)),
    );
    let (gs, gh) = (solid.global_snap.unwrap(), shell.global_snap.unwrap());
    println!(
        "bulk 0.5: solid kinds {:?} global kappa R {:.5} ({:.5} of full); shell kinds {:?} global kappa R {:.5} ({:.5}); solid/shell {:.5}",
        &solid.fold_kinds[..3],
        gs.kappa_r,
        solid.global_over_full.unwrap(),
        &shell.fold_kinds[..3],
        gh.kappa_r,
        shell.global_over_full.unwrap(),
        gs.kappa / gh.kappa
    );
    assert_eq!(shell.fold_kinds[0], FoldKind::Local);
    assert!((gs.kappa / gh.kappa - 1.0).abs() < 2e-2);
    for model in [Model::Solid, Model::Shell] {
        let r = run(model, "bulk", Some(0.4));
        assert_eq!(
            r.fold_kinds[0],
            FoldKind::Local,
            "{model:?}: {:?}",
            r.fold_kinds
        );
    }
}
