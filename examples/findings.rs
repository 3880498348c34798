//! Prints the shell's version of the source paper's findings (docs/MODEL.md §9):
//! kappa_c / kappa_c^full over theta_a / theta for edge and bulk, for the reference cap and
//! a deeper one, and the prefactor C for fully active caps across the parameter ranges.
//!
//!     cargo run --release --example findings
use shell1d::{Config, ShellParams};
use snapcap::models::shell::default_settings;
use snapcap::run::run_shell;

fn snap(p: ShellParams) -> Option<(f64, f64, f64)> {
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_shell(p, &s, &mut |_| {}).ok()?;
    run.snap.map(|s| {
        (
            s.value,
            s.observables.dbeta_out,
            s.observables.dbeta_in.unwrap_or(f64::NAN),
        )
    })
}

fn main() {
    for (radius, h, theta) in [(25.0, 1.0, 0.8), (25.0, 0.5, 0.85), (45.25, 0.5, 0.85)] {
        let base = ShellParams::full_cap(radius, h, theta, 0.5);
        let sq = (h / radius).sqrt();
        let full = snap(base.clone()).expect("full cap snaps").0;
        println!(
            "\ncap R = {radius}, h = {h}, theta = {theta}: depth {:.3}, kappa_c^full R = {:.6}",
            theta / sq,
            full * radius
        );
        println!(
            "{:>8} {:>10} | {:>10} {:>10} {:>10} | {:>10} {:>10}",
            "ta/theta", "ta/sqrt", "edge", "dbeta_out", "dbeta_in", "bulk", "dbeta_out"
        );
        for k in 0..=14 {
            let f = 0.3 + 0.05 * k as f64;
            let e = snap(base.clone().with_active(Config::Edge, f));
            let b = snap(base.clone().with_active(Config::Bulk, f));
            let show = |v: Option<(f64, f64, f64)>| match v {
                Some((kc, db, _)) => format!("{:>10.5} {:>10.4}", kc / full, db),
                None => format!("{:>10} {:>10}", "no fold", "-"),
            };
            println!(
                "{:>8.2} {:>10.3} | {} {:>10.4} | {}",
                f,
                f * theta / sq,
                show(e),
                e.map(|v| v.2).unwrap_or(f64::NAN),
                show(b)
            );
        }
    }
    println!("\nprefactor C = kappa_c R (1+nu) sqrt(h/R) / theta, fully active caps");
    println!(
        "{:>7} {:>5} {:>5} {:>5} {:>7} {:>7} {:>10} {:>8}",
        "R", "h", "theta", "nu", "h/R", "depth", "kappa_c R", "C"
    );
    for (radius, h, theta, nu) in [
        (25.0, 1.0, 0.8, 0.5),
        (9.65, 1.3, 1.14, 0.5),
        (45.25, 0.7, 0.52, 0.5),
        (45.25, 0.7, 1.14, 0.3),
        (20.0, 0.5, 1.0, 0.4),
        (30.0, 1.2, 0.6, 0.25),
        (40.0, 0.6, 0.9, 0.5),
    ] {
        let p = ShellParams::full_cap(radius, h, theta, nu);
        let sq = (h / radius).sqrt();
        match snap(p) {
            Some((kc, _, _)) => println!(
                "{radius:>7} {h:>5} {theta:>5} {nu:>5} {:>7.4} {:>7.3} {:>10.5} {:>8.4}",
                h / radius,
                theta / sq,
                kc * radius,
                kc * radius * (1.0 + nu) * sq / theta
            ),
            None => println!(
                "{radius:>7} {h:>5} {theta:>5} {nu:>5} {:>7.4} {:>7.3}    no fold",
                h / radius,
                theta / sq
            ),
        }
    }
}
