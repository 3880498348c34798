//! Probe: symmetry breaking on the shell issue's natural-curvature caps.
//!     cargo run --release --example probe
use shell1d::{Config, ShellParams};
use snapcap::models::shell::default_settings;
use snapcap::models::shell::symmetry::first_bifurcation;
use snapcap::run::run_shell;

fn main() {
    let deep = |c: Config, f: f64| {
        let mut p = ShellParams::reference_cap().with_active(c, f);
        (p.h, p.theta) = (0.5, 0.85);
        p.theta_a = p.theta * f;
        p
    };
    let r = ShellParams::reference_cap;
    let cases: Vec<(String, ShellParams)> = vec![
        ("reference full".into(), r()),
        (
            "reference edge 0.9".into(),
            r().with_active(Config::Edge, 0.9),
        ),
        (
            "reference edge 0.5".into(),
            r().with_active(Config::Edge, 0.5),
        ),
        (
            "reference edge 0.4".into(),
            r().with_active(Config::Edge, 0.4),
        ),
        (
            "reference bulk 0.9".into(),
            r().with_active(Config::Bulk, 0.9),
        ),
        (
            "reference bulk 0.5".into(),
            r().with_active(Config::Bulk, 0.5),
        ),
        (
            "deep (h 0.5, theta 0.85) full".into(),
            deep(Config::Full, 1.0),
        ),
        ("deep edge 0.9".into(), deep(Config::Edge, 0.9)),
        ("deep edge 0.5".into(), deep(Config::Edge, 0.5)),
        ("deep edge 0.3".into(), deep(Config::Edge, 0.3)),
        ("deep bulk 0.9".into(), deep(Config::Bulk, 0.9)),
        ("deep bulk 0.5".into(), deep(Config::Bulk, 0.5)),
    ];
    for (name, p) in cases {
        let radius = p.radius;
        let mut s = default_settings(&p);
        s.stop_at_first_fold = true;
        let run = run_shell(p, &s, &mut |_| {}).unwrap();
        let kc = run.snap.as_ref().map(|x| x.value * radius);
        match first_bifurcation(&run.model, &run.path, 16, &s) {
            Some(b) => println!(
                "{name}: kappa_c R {kc:?}, bifurcation n = {} at kappa R = {:.6}{}",
                b.n,
                b.value * radius,
                if b.before_fold {
                    ""
                } else {
                    " (after the fold)"
                }
            ),
            None => println!("{name}: kappa_c R {kc:?}, no bifurcation up to the fold"),
        }
    }
}
