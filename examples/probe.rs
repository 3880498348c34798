use shell1d::{Config, ShellParams};
use snapcap::shell::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cfg = match args.get(1).map(|s| s.as_str()) {
        Some("edge") => Config::Edge,
        Some("bulk") => Config::Bulk,
        _ => Config::Full,
    };
    let frac: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let ne: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(48);
    let dsmax: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(0.4);
    let tn: usize = args.get(5).map(|s| s.parse().unwrap()).unwrap_or(4);
    let mut p = ShellParams::reference_cap().with_active(cfg, frac);
    p.elements = ne;
    p.continuous_stretch = std::env::var("CONT").is_ok();
    p.grading = std::env::var("GRAD")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(p.grading);
    let mut s = default_settings(&p);
    s.ds_max = dsmax;
    s.target_newton = tn;
    s.stop_at_first_fold = true;
    let run = run_shell(p, &s, &mut |_| {}).unwrap();
    println!(
        "{} ; {:?} ; folds {:?}",
        run.outcome(),
        run.path.termination,
        run.path
            .folds
            .iter()
            .map(|f| (f.lambda * 25.0, f.located, f.iterations))
            .collect::<Vec<_>>()
    );
    println!(
        "rejected {} points {} time {:.3} ms, factorisations {}, {:?}",
        run.path.rejected_steps,
        run.path.points.len(),
        run.seconds * 1e3,
        run.path.factorisations,
        run.path.timings
    );
    if let Some(s) = &run.snap {
        println!(
            "{:.12e} {:.10} {:?}",
            s.kappa_c, s.observables.dbeta_out, s.observables.dbeta_in
        );
    }
}
