//! GOAL: the source paper's findings that the shell alone can show (docs/MODEL.md §9),
//! and two exact properties of the natural-curvature problem, as tests that fail if the
//! physics is wrong.
//!
//! BOUNDARY CONDITIONS: pole held, free edge. PARAMETERS: the reference cap R = 25 mm,
//! h = 1 mm, theta = 0.8 rad, nu = 0.5 (depth theta/sqrt(h/R) = 4), a deeper cap R = 25,
//! h = 0.5, theta = 0.85 (depth 6.01), and fully active caps across docs/MODEL.md's ranges.
//! REFERENCES: Stein-Montalvo et al. (the source paper) for the trends; Pezzulla et al.,
//! PRL 120, 048002 (2018) for kappa_c R ~ theta / ((1 + nu) sqrt(h/R)).

use shell1d::{Assembly, Config, NodeDofs, ShellModel, ShellParams};
use snapcap::models::shell::default_settings;
use snapcap::run::run_shell;

fn kappa_c(p: ShellParams) -> Option<f64> {
    snapcap::run::shell_fold_value(p).unwrap()
}

#[test]
fn active_bulk_raises_kappa_c_roughly_as_theta_over_theta_a() {
    let base = ShellParams::reference_cap();
    let full = kappa_c(base.clone()).unwrap();
    for f in [0.95, 0.9] {
        let ratio = kappa_c(base.clone().with_active(Config::Bulk, f)).unwrap() / full;
        // The passive rim is thinner than half a boundary layer here (theta_p/sqrt(h/R)
        // = 0.2, 0.4), where the paper finds kappa_c^bulk/kappa_c^full ~ theta/theta_a.
        println!(
            "bulk {f}: kappa_c/kappa_c^full = {ratio:.5}, theta/theta_a = {:.5}",
            1.0 / f
        );
        assert!(ratio > 1.02, "bulk {f}: ratio {ratio}");
        assert!(
            ratio < 1.0 / f + 0.01,
            "bulk {f}: ratio {ratio} above theta/theta_a"
        );
        assert!(
            ratio - 1.0 > 0.5 * (1.0 / f - 1.0),
            "bulk {f}: ratio {ratio} far below theta/theta_a"
        );
    }
}

/// kappa_c / kappa_c^full over theta_a/theta for the edge configuration.
fn edge_curve(base: &ShellParams, fractions: &[f64]) -> Vec<Option<f64>> {
    let full = kappa_c(base.clone()).unwrap();
    fractions
        .iter()
        .map(|&f| kappa_c(base.clone().with_active(Config::Edge, f)).map(|k| k / full))
        .collect()
}

#[test]
fn active_edge_minimum_below_one_near_theta_a_2_5_sqrt_h_over_r() {
    let fractions: Vec<f64> = (0..=8).map(|k| 0.5 + 0.05 * k as f64).collect();
    for (radius, h, theta) in [(25.0, 1.0, 0.8), (25.0, 0.5, 0.85)] {
        let base = ShellParams::full_cap(radius, h, theta, 0.5);
        let sq = (h / radius).sqrt();
        let fr: Vec<f64> = if theta / sq > 5.0 {
            fractions.iter().map(|f| f - 0.2).collect()
        } else {
            fractions.clone()
        };
        let curve = edge_curve(&base, &fr);
        let (imin, min) = curve
            .iter()
            .enumerate()
            .map(|(i, v)| (i, v.expect("these edge caps snap")))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let ta_star = fr[imin] * theta / sq;
        println!(
            "depth {:.2}: min kappa_c/kappa_c^full = {min:.4} at theta_a/theta = {:.2}, theta_a*/sqrt(h/R) = {ta_star:.2}",
            theta / sq,
            fr[imin]
        );
        assert!(
            min < 0.97,
            "the active edge must beat the full cap: min ratio {min}"
        );
        assert!(min > 0.85, "only slightly below 1 (paper: 0.95): {min}");
        assert!(imin > 0 && imin < fr.len() - 1, "an interior minimum");
        assert!(
            (ta_star - 2.5).abs() < 0.5,
            "theta_a* / sqrt(h/R) = {ta_star}, paper: 2.5"
        );
    }
}

#[test]
fn how_far_theta_a_can_shrink_depends_on_depth() {
    // Paper: kappa_c stays below kappa_c^full down to theta_a = 0.35 theta for deep caps
    // only. Reference cap (depth 4): above 1 already at 0.45; deeper cap (depth 6): below
    // 1 at 0.35.
    let shallow = edge_curve(&ShellParams::reference_cap(), &[0.45])[0].unwrap();
    let deep = edge_curve(&ShellParams::full_cap(25.0, 0.5, 0.85, 0.5), &[0.35])[0].unwrap();
    println!("ratio at 0.45 (depth 4): {shallow:.4}; at 0.35 (depth 6): {deep:.4}");
    assert!(shallow > 1.0 && deep < 1.0);
}

#[test]
fn no_fold_for_small_active_edges() {
    // Paper: no snapping for theta_a/theta < 0.3; the reference cap's fold has vanished
    // by 0.35 already. The path then ends with the edge rolled past the mirrored shape.
    for f in [0.35, 0.3, 0.25, 0.2] {
        let p = ShellParams::reference_cap().with_active(Config::Edge, f);
        let run = run_shell(p.clone(), &default_settings(&p), &mut |_| {}).unwrap();
        assert!(
            run.snap.is_none(),
            "fraction {f}: unexpected fold at {:?}",
            run.snap.map(|s| s.value)
        );
        assert!(
            matches!(
                run.path.termination,
                snapcap::continuation::Termination::Finished(_)
            ),
            "fraction {f}: {:?}",
            run.path.termination
        );
        assert!(run.outcome().starts_with("no fold"));
        assert!(
            run.path.points.iter().all(|q| q.negative_pivots == 0),
            "smooth eversion stays stable"
        );
    }
}

#[test]
fn prefactor_follows_the_pezzulla_scaling() {
    let caps = [
        (25.0, 1.0, 0.8, 0.5),
        (9.65, 1.3, 1.14, 0.5),
        (45.25, 0.7, 0.52, 0.5),
        (45.25, 0.7, 1.14, 0.3),
        (20.0, 0.5, 1.0, 0.4),
        (30.0, 1.2, 0.6, 0.25),
    ];
    let mut kr = Vec::new();
    let mut c = Vec::new();
    for (radius, h, theta, nu) in caps {
        let k = kappa_c(ShellParams::full_cap(radius, h, theta, nu)).unwrap() * radius;
        let pref = k * (1.0 + nu) * (h / radius).sqrt() / theta;
        println!("R {radius} h {h} theta {theta} nu {nu}: kappa_c R = {k:.4}, C = {pref:.4}");
        kr.push(k);
        c.push(pref);
    }
    let spread = |v: &[f64]| {
        v.iter().cloned().fold(f64::MIN, f64::max) / v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(spread(&kr) > 3.0, "the caps span a wide range of kappa_c R");
    assert!(
        spread(&c) < 1.4,
        "C = kappa_c R (1+nu) sqrt(h/R)/theta must vary little: {c:?}"
    );
    assert!(c.iter().all(|&v| v > 0.75 && v < 1.25), "{c:?}");
}

/// The mirrored cap: z -> 2R - z about the plane of the held pole (tests/shell/snaps.rs
/// checks the landing state against it too).
pub(crate) fn mirrored(m: &ShellModel, u: &[f64]) -> Vec<f64> {
    let mut v = u.to_vec();
    let rad = m.params.radius;
    for nd in &m.node_dofs {
        match *nd {
            NodeDofs::Hermite { z, dz, .. } => {
                v[z] = 2.0 * rad - u[z];
                v[dz] = -u[dz];
            }
            NodeDofs::Interface { z, phi, .. } => {
                v[z] = 2.0 * rad - u[z];
                v[phi] = -u[phi];
            }
            _ => {}
        }
    }
    v
}

#[test]
fn mirrored_cap_is_stress_free_at_kappa_two_over_r() {
    // A free strip under kappa takes the curvature 1/R - kappa: at kappa = 2/R the fully
    // active cap's mirror image is stress free. In the discrete model it is so up to the
    // isoparametric reference meridian's departure from the sphere (its curvature differs
    // from 1/R by the Hermite interpolation error), which must vanish under refinement.
    let mut residuals = Vec::new();
    for n in [8, 16, 32, 64] {
        let mut p = ShellParams::reference_cap();
        p.elements = n;
        let m = ShellModel::new(p.clone()).unwrap();
        let um = mirrored(&m, &m.reference_state());
        let kappa = 2.0 / p.radius;
        let mut r = vec![0.0; m.ndof()];
        let mut rk = vec![0.0; m.ndof()];
        m.assemble(
            &um,
            kappa,
            Assembly {
                residual: Some(&mut r),
                tangent: None,
                residual_kappa: Some(&mut rk),
            },
        );
        let scaled = |v: &[f64]| {
            v.iter()
                .zip(m.unknown_scales())
                .map(|(x, c)| (x * c).abs())
                .fold(0.0, f64::max)
        };
        let rel = scaled(&r) / (scaled(&rk) / p.radius);
        let energy = m.energy(&um, kappa) / m.energy(&m.reference_state(), 1.0 / p.radius);
        println!(
            "N = {n}: mirror at kappa = 2/R: |R| / |R_kappa / R| = {rel:.3e}, E / E(bent) = {energy:.3e}"
        );
        assert!(rel < 1e-3 && energy.abs() < 1e-6);
        // It is not stress free at other kappa.
        assert!(
            m.energy(&um, 1.5 / p.radius) > 0.1 * m.energy(&m.reference_state(), 1.0 / p.radius)
        );
        residuals.push((rel, energy));
    }
    // The reference curvature's interpolation error is O(le^2), so the residual falls at
    // second order and the energy (its square, integrated) at fourth.
    for w in residuals.windows(2) {
        let (rorder, eorder) = ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2());
        assert!(
            rorder > 1.5 && eorder > 3.5,
            "mirror residual must vanish under refinement: {residuals:?}"
        );
    }
}

#[test]
fn fully_active_path_is_symmetric_about_kappa_one_over_r() {
    // The mirror map sends equilibria at kappa to equilibria at 2/R - kappa, so the folds
    // of the whole path come in pairs kappa_i + kappa_j = 2/R.
    let p = ShellParams::reference_cap();
    let run = run_shell(p.clone(), &default_settings(&p), &mut |_| {}).unwrap();
    let folds: Vec<f64> = run.path.folds.iter().map(|f| f.lambda * p.radius).collect();
    println!("folds (kappa R): {folds:?}");
    assert!(
        folds.len() >= 2 && folds.len().is_multiple_of(2),
        "{folds:?}"
    );
    let n = folds.len();
    for i in 0..n / 2 {
        let sum = folds[i] + folds[n - 1 - i];
        assert!(
            (sum - 2.0).abs() < 1e-6,
            "fold pair {i}: {} + {} = {sum}",
            folds[i],
            folds[n - 1 - i]
        );
    }
}

#[test]
fn a_uniform_profile_factor_rescales_kappa_c_exactly() {
    let base = ShellParams::reference_cap().with_active(Config::Edge, 0.6);
    let k1 = kappa_c(base.clone()).unwrap();
    let mut twice = base.clone();
    twice.profile = Some(vec![(0.0, 2.0), (0.8, 2.0)]);
    let k2 = kappa_c(twice).unwrap();
    assert!((k2 * 2.0 - k1).abs() < 1e-9 * k1, "{k1} vs 2 x {k2}");
    // A profile that decays along the meridian changes kappa_c (the stimulus is weaker
    // away from the edge): a real shape, not ignored.
    let mut decaying = base;
    decaying.profile = Some(vec![(0.0, 0.2), (0.8, 1.0)]);
    let k3 = kappa_c(decaying).unwrap();
    assert!(k3 > 1.01 * k1, "{k3} vs {k1}");
}
