//! GOAL: thin caps inside the documented limit solve with the defaults (issue 23 #11: at
//! h/R = 1e-5 and below the shell exited 3, "Newton failed", with the default grading).
//!
//! The cause was the arclength's length scale: positions were measured against R on a
//! stimulus path, while a shallow cap's apex moves by about twice its height,
//! 2 R (1 - cos theta) ~ R depth^2 h/R: 1.6e-3 R at depth 4 and h/R = 1e-4, 1.6e-5 R at
//! 1e-6. Now the scale is that displacement (at most R).
//!
//! REFERENCE: at fixed depth theta/sqrt(h/R) the thin limit is a shallow shell whose
//! kappa_c R depends on the depth alone (Pezzulla et al. 2018); the first correction is of
//! order theta^2 = depth^2 h/R, so kappa_c R must converge to that limit at first order in
//! h/R: successive differences over decades of h/R fall tenfold.

use snapcap::case::Case;
use snapcap::harness::{Model, kappa_c};

fn kappa_c_r(h_over_r: f64, depth: f64) -> f64 {
    let radius = 1.0 / h_over_r;
    let case = Case::load(
        None,
        &[
            ("cap.R".into(), toml::Value::Float(radius)),
            ("cap.h".into(), toml::Value::Float(1.0)),
            (
                "cap.theta".into(),
                toml::Value::Float(depth * h_over_r.sqrt()),
            ),
        ],
    )
    .unwrap();
    kappa_c(Model::Shell, &case)
        .map(|k| k * radius)
        .unwrap_or_else(|| panic!("no fold at h/R = {h_over_r}, depth {depth}"))
}

#[test]
fn thin_caps_solve_down_to_the_limit_and_converge_to_the_shallow_limit() {
    for depth in [4.0, 10.0, 20.0] {
        let k: Vec<f64> = [1e-4, 1e-5, 1e-6]
            .iter()
            .map(|&h| kappa_c_r(h, depth))
            .collect();
        let mid = kappa_c_r(3e-6, depth);
        let (d1, d2) = (k[0] - k[1], k[1] - k[2]);
        println!(
            "depth {depth}: kappa_c R = {:.7}, {:.7}, {mid:.7}, {:.7} at h/R = 1e-4, 1e-5, 3e-6, 1e-6; differences {d1:.3e}, {d2:.3e}",
            k[0], k[1], k[2]
        );
        let order = (d1 / d2).log10();
        assert!(
            (order - 1.0).abs() < 0.1,
            "depth {depth}: order {order} ({d1:e}, {d2:e})"
        );
        assert!(
            (mid - k[1]) * (k[2] - mid) >= 0.0,
            "depth {depth}: 3e-6 out of order"
        );
    }
}

/// On fine meshes of thin caps the residual's round-off floor (membrane forces against
/// positions of order R, each keeping eps of its terms) rose above the residual tolerance:
/// a clamped cap at R/h = 1000 under pressure failed at the first step from 320 elements
/// on ("Newton failed ... after lambda = 0", its corrections 1e-12). Newton now stops at
/// the floor (continuation::workspace). The snap pressure must go on converging at the
/// Hermite elements' fourth order through those meshes: successive differences falling
/// by about 16 down to round-off.
#[test]
fn fine_meshes_of_thin_caps_converge_to_the_roundoff_floor() {
    let theta = 6.0 / (3.0f64 * 0.91).powf(0.25) * 1e-3f64.sqrt();
    let p_c = |elements: i64| {
        let case = Case::load(
            None,
            &[
                ("cap.R".into(), toml::Value::Float(1000.0)),
                ("cap.h".into(), toml::Value::Float(1.0)),
                ("cap.theta".into(), toml::Value::Float(theta)),
                ("material.nu".into(), toml::Value::Float(0.3)),
                ("edge.support".into(), toml::Value::String("clamped".into())),
                (
                    "load.parameter".into(),
                    toml::Value::String("pressure".into()),
                ),
                ("shell.elements".into(), toml::Value::Integer(elements)),
                ("shell.modes".into(), toml::Value::Integer(0)),
            ],
        )
        .unwrap();
        snapcap::harness::solve::<snapcap::models::shell::ShellProblem>(
            &case,
            &snapcap::harness::RunOptions {
                error_estimates: false,
                keep_path: false,
                after_fold: false,
            },
            &mut |_| {},
        )
        .unwrap()
        .result
        .critical()
        .1
        .expect("a snap pressure")
    };
    let p: Vec<f64> = [80, 160, 320, 640].iter().map(|&n| p_c(n)).collect();
    let d: Vec<f64> = p.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    println!("p_c {p:?}, differences {d:?}");
    assert!(d[0] / d[1] > 10.0, "{d:?}");
    assert!(d[2] < 1e-8 * p[3], "{d:?}");
}
