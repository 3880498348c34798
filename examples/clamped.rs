//! Clamped shallow caps under follower pressure: the axisymmetric snap pressure p_cr/p_cl
//! against the rise parameter lambda (lambda^2 = 4 sqrt(3 (1 - nu^2)) H / h), nu = 0.3.
//!     cargo run --release --example clamped [elements] [ds_max]
use shell1d::{LoadParameter, PressureKind, ShellParams, Support};
use snapcap::shell::{classical_pressure, default_settings, run_shell};
fn main() {
    let nu: f64 = 0.3;
    let elements = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(48);
    let ds = std::env::args().nth(2).map(|s| s.parse::<f64>().unwrap());
    for lam in [2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0] {
        let (radius, h) = (1.0e4, 1.0);
        let rise = lam * lam * h / (4.0 * (3.0 * (1.0 - nu * nu)).sqrt());
        let theta = (1.0 - rise / radius).acos();
        let mut p = ShellParams::reference_cap();
        p.radius = radius;
        p.h = h;
        p.theta = theta;
        p.theta_a = theta;
        p.nu = nu;
        p.support = Support::Clamped;
        p.parameter = LoadParameter::Pressure;
        p.pressure_kind = PressureKind::Follower;
        p.elements = elements;
        let mut s = default_settings(&p);
        s.stop_at_first_fold = true;
        if let Some(d) = ds {
            s.ds_max = d;
            s.ds_initial = s.ds_initial.min(d);
        }
        let pcl = classical_pressure(&p);
        let run = run_shell(p, &s, &mut |_| {}).unwrap();
        match run.snap {
            Some(sn) => println!(
                "lambda {lam}: p_cr/p_cl = {:.4} ({} points)",
                sn.kappa_c / pcl,
                run.path.points.len()
            ),
            None => println!("lambda {lam}: no fold ({:?})", run.path.termination),
        }
    }
}
