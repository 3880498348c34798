//! Clamped shallow caps under follower pressure (h/R = 1e-4): the axisymmetric snap
//! pressure p_cr/p_cl against the rise parameter lambda (lambda^2 = 4 sqrt(3 (1 - nu^2))
//! H/h), and the first non-axisymmetric bifurcation (pressure and harmonic n).
//!     cargo run --release --example clamped [nu] [elements]
use shell1d::{LoadParameter, PressureKind, ShellParams, Support};
use snapcap::shell::{classical_pressure, default_settings, run_shell};
fn main() {
    let nu: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.3);
    let elements = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(48);
    println!("nu = {nu}, {elements} elements");
    for lam in [3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 14.0, 16.0] {
        let (radius, h) = (1.0e4, 1.0);
        let rise = lam * lam * h / (4.0 * (3.0 * (1.0 - nu * nu)).sqrt());
        let theta = (1.0 - rise / radius).acos();
        let mut p = ShellParams::reference_cap();
        (p.radius, p.h, p.theta, p.theta_a, p.nu) = (radius, h, theta, theta, nu);
        p.support = Support::Clamped;
        p.parameter = LoadParameter::Pressure;
        p.pressure_kind = PressureKind::Follower;
        p.elements = elements.max(shell1d::default_elements(radius, h, theta));
        let mut s = default_settings(&p);
        s.stop_at_first_fold = true;
        let pcl = classical_pressure(&p);
        let run = run_shell(p, &s, &mut |_| {}).unwrap();
        let snap = run
            .snap
            .as_ref()
            .map(|sn| format!("{:.4}", sn.kappa_c / pcl))
            .unwrap_or("no fold".into());
        let bif = snapcap::stability::first_bifurcation(&run.problem, &run.path, 16, &s)
            .map(|b| {
                format!(
                    "n = {} at p/p_cl = {:.4}{}",
                    b.n,
                    b.value / pcl,
                    if b.before_fold {
                        ""
                    } else {
                        " (after the fold)"
                    }
                )
            })
            .unwrap_or("none up to the fold".into());
        println!("lambda {lam:5}: axisymmetric snap p_cr/p_cl = {snap}; bifurcation: {bif}");
    }
}
