//! GOAL: the edge-moment character of the stimulus (docs/MODEL.md §3). Linearised, the
//! stimulus' potential D (1+nu) kappa Int (p_s + p_t) dA is an edge moment per unit length
//! M = D (1+nu) kappa plus a bulk term (1/R) Int (e_s + e_t) dA against membrane strain,
//! which fades as h/R -> 0. So the small-kappa response of the fully active cap must
//! approach that of the passive cap under M as h/R decreases.
//!
//! MESH: default graded meshes. BOUNDARY CONDITIONS: pole held, free edge (moment at the
//! edge for the passive cap). PARAMETERS: R = 25 mm, theta = 0.8 rad, nu = 0.5, E = 1 MPa,
//! h = 1, 0.25, 0.0625 mm (h/R = 0.04, 0.01, 0.0025).
//! REFERENCE: the integration by parts of docs/MODEL.md §3 (exact); the test checks
//! the trend and that the discrepancy shrinks at least like sqrt(h/R).

use shell1d::{Assembly, ShellModel, ShellParams};
use snapcap::linalg::SkylineLdlt;

/// Linear responses (per unit kappa) of the fully active cap and of the passive cap under
/// the edge moment D (1 + nu); returns (edge rotations, relative field difference).
fn responses(h: f64) -> ((f64, f64), f64) {
    let r = ShellParams::reference_cap();
    let p = ShellParams::full_cap(r.radius, h, r.theta, r.nu);
    let m = ShellModel::new(p.clone()).unwrap();
    let u0 = m.reference_state();
    let n = m.ndof();
    let mut k = vec![0.0; m.tangent_pattern().len()];
    let mut rk = vec![0.0; n];
    m.assemble(
        &u0,
        0.0,
        Assembly {
            residual: None,
            tangent: Some(&mut k),
            residual_kappa: Some(&mut rk),
        },
    );
    let mut ldlt = SkylineLdlt::from_pattern(n, m.tangent_pattern());
    ldlt.load(&k);
    ldlt.factor().unwrap();
    assert_eq!(ldlt.negative_pivots(), 0);
    let d = p.e_active * h.powi(3) / (12.0 * (1.0 - p.nu * p.nu));
    let mut du_kappa: Vec<f64> = rk.iter().map(|v| -v).collect();
    ldlt.solve_in_place(&mut du_kappa);
    let fm = m.edge_moment_force(&u0);
    let mut du_moment: Vec<f64> = fm.iter().map(|v| -v * d * (1.0 + p.nu)).collect();
    ldlt.solve_in_place(&mut du_moment);
    let eps = 1e-7;
    let rot = |du: &[f64]| {
        let u: Vec<f64> = u0.iter().zip(du).map(|(a, b)| a + eps * b).collect();
        m.observe(&u).dbeta_out / eps
    };
    let sc = m.unknown_scales();
    let norm = |v: &[f64]| {
        v.iter()
            .zip(sc)
            .map(|(x, c)| (x / c).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let diff: Vec<f64> = du_kappa
        .iter()
        .zip(&du_moment)
        .map(|(a, b)| a - b)
        .collect();
    (
        (rot(&du_kappa), rot(&du_moment)),
        norm(&diff) / norm(&du_kappa),
    )
}

#[test]
fn full_stimulus_approaches_the_edge_moment_as_the_cap_thins() {
    let mut rel = Vec::new();
    for h in [1.0, 0.25, 0.0625] {
        let ((rk, rm), field) = responses(h);
        let rot_rel = (rk - rm).abs() / rk.abs();
        println!(
            "h/R = {:.4}: d(dbeta_out)/dkappa = {rk:.6e} (stimulus) vs {rm:.6e} (edge moment): rel. diff {rot_rel:.3e}; field diff {field:.3e}",
            h / 25.0
        );
        // Both curl the edge up (same sign).
        assert!(rk > 0.0 && rm > 0.0);
        // Geckeler's boundary layer: an edge moment M on a deep shell rotates the edge by
        // M / (D lambda_G), lambda_G = (3 (1 - nu^2))^(1/4) / sqrt(R h) (Timoshenko &
        // Woinowsky-Krieger, ch. 16); so d(dbeta_out)/dkappa -> (1 + nu) / lambda_G.
        let lambda_g = (3.0f64 * (1.0 - 0.25)).powf(0.25) / (25.0 * h).sqrt();
        let geckeler = 1.5 / lambda_g;
        let gerr = (rm - geckeler).abs() / geckeler;
        println!("        Geckeler (1+nu)/lambda_G = {geckeler:.6e}: rel. diff {gerr:.3e}");
        rel.push((rot_rel, field, gerr));
    }
    for w in rel.windows(2) {
        assert!(
            w[1].2 < 0.6 * w[0].2,
            "Geckeler must be approached: {rel:?}"
        );
    }
    assert!(rel[0].2 < 0.02 && rel[2].2 < 2e-3, "{rel:?}");
    for w in rel.windows(2) {
        // h/R falls by 4 per step: sqrt(h/R) by 2.
        assert!(w[1].0 < 0.5 * w[0].0 && w[1].1 < 0.5 * w[0].1, "{rel:?}");
    }
    assert!(rel[2].0 < 0.05, "{rel:?}");
}
