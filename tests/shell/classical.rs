//! GOAL: the shell as a checker of the classical mechanical problem: clamped shallow caps
//! under uniform follower pressure (R/h = 1e4), against the published tables of
//! snapcap::classical (Teng and Rotter 1989a/b with Budiansky 1959, Dumir and Nath 1984
//! and Huang 1964).
//! PARAMETERS: lambda = 4..8 (axisymmetric snap, nu = 0.3 and 1/3), 6..16 (bifurcation,
//! nu = 1/3); default meshes (at least 48 elements), n = 2..16.
//! CHECKS: the snap pressure within 0.25 % of Teng and Rotter's (their 3-digit rounding is
//! up to 0.09 %); Budiansky's values are met at nu = 1/3 (not 0.3: the clamped edge's
//! in-plane condition makes p_cr/p_cl depend on nu at fixed lambda) within 1 % away from
//! the steep jump at lambda = 5.5, where the references themselves scatter by 6 %; the
//! bifurcation pressure within the band of Huang's and Teng and Rotter's values widened
//! by 0.3 %, with their wave number (at lambda = 9, where n = 4 and 5 cross within 0.1 %
//! of each other, the published n = 4's own crossing); the bifurcation pressure converges
//! at order 4 under mesh refinement.

use snapcap::classical::{AXISYMMETRIC_SNAP, BIFURCATION, solve_clamped};

#[test]
fn axisymmetric_snap_pressures_match_the_published_tables() {
    for r in AXISYMMETRIC_SNAP {
        let p03 = solve_clamped(r.lambda, 0.3, None, 0).snap.expect("a fold");
        let p13 = solve_clamped(r.lambda, 1.0 / 3.0, None, 0)
            .snap
            .expect("a fold");
        let tr = r.teng_rotter_1989a;
        let b = r.budiansky_1959;
        println!(
            "lambda {}: nu 0.3 {p03:.4} (Teng & Rotter {tr}, {:+.2} %), nu 1/3 {p13:.4} \
             (Budiansky {b}, {:+.2} %; at nu 0.3 {:+.2} %)",
            r.lambda,
            100.0 * (p03 / tr - 1.0),
            100.0 * (p13 / b - 1.0),
            100.0 * (p03 / b - 1.0)
        );
        assert!((p03 / tr - 1.0).abs() < 2.5e-3);
        assert!((p13 - b).abs() < (p03 - b).abs(), "Budiansky's nu is 1/3");
        if r.lambda != 5.5 {
            assert!((p13 / b - 1.0).abs() < 1e-2);
        }
    }
}

#[test]
fn bifurcation_pressures_and_wave_numbers_match_huang() {
    for r in BIFURCATION {
        let s = solve_clamped(r.lambda, 1.0 / 3.0, None, 16);
        let (p, n) = s.bifurcation.expect("a bifurcation");
        assert!(s.before_fold, "bifurcation precedes the axisymmetric snap");
        let (ph, nh) = r.huang_1964;
        let (pt, nt) = r.teng_rotter_1989b;
        assert_eq!(nh, nt);
        println!(
            "lambda {}: p_b/p_cl = {p:.4} n = {n} (Huang {ph} n = {nh}, Teng & Rotter {pt}); \
             n-1: {:?}, n+1: {:?}; snap {:?}",
            r.lambda, s.neighbours.0, s.neighbours.1, s.snap
        );
        let in_band = |x: f64| x > ph.min(pt) * (1.0 - 3e-3) && x < ph.max(pt) * (1.0 + 3e-3);
        if n == nh {
            assert!(in_band(p), "{p} against {ph}..{pt}");
        } else {
            // A tie: the published harmonic crosses within 0.1 % of the first one, and
            // its own crossing is in the band.
            let other = if nh + 1 == n {
                s.neighbours.0
            } else {
                assert_eq!(nh, n + 1, "the published n is a neighbour");
                s.neighbours.1
            }
            .expect("the published harmonic crosses too");
            println!("  tie: n = {nh} crosses at {other:.5}, n = {n} at {p:.5}");
            assert!((other / p - 1.0).abs() < 1e-3 && in_band(other));
        }
    }
}

#[test]
fn bifurcation_pressures_converge_at_order_four() {
    for (lam, n_expected) in [(8.0, 4), (16.0, 11)] {
        let values: Vec<f64> = [16, 32, 64, 128]
            .iter()
            .map(|&e| {
                let (p, n) = solve_clamped(lam, 1.0 / 3.0, Some(e), 16)
                    .bifurcation
                    .expect("a bifurcation");
                assert_eq!(n, n_expected, "the mode does not depend on the mesh");
                p
            })
            .collect();
        let d: Vec<f64> = values.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
        let orders = [(d[0] / d[1]).log2(), (d[1] / d[2]).log2()];
        println!("lambda {lam}: p_b/p_cl = {values:?}, orders {orders:?}");
        assert!(orders.iter().all(|&o| o > 3.5), "{orders:?}");
    }
}
