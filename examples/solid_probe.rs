use snapcap::solid::*;
use solid2d::cap::SolidCapParams;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let nt: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(2);
    let nm: usize = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(40);
    let nu: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.5);
    let h: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let mut p = SolidCapParams::reference_cap();
    p.n_thick = nt;
    p.n_merid = nm;
    p.nu = nu;
    p.h = h;
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_solid(p, &s, &mut |q| {
        if std::env::var("V").is_ok() {
            eprintln!(
                "kR {:.5} neg {} it {}",
                q.lambda * 25.0,
                q.negative_pivots,
                q.newton_iterations
            )
        }
    })
    .unwrap();
    println!(
        "dofs {} np {} points {} fact {} rej {} term {:?} time {:.3}s",
        run.problem.cap.model.ndof(),
        run.problem.cap.model.n_pressure(),
        run.path.points.len(),
        run.path.factorisations,
        run.path.rejected_steps,
        run.path.termination,
        run.seconds
    );
    if let Some(sn) = run.snap {
        println!(
            "kappa_c {:.10e} kR {:.6} located {} {:?}",
            sn.kappa_c,
            sn.kappa_c * 25.0,
            sn.located,
            sn.observables
        );
    }
    println!("{:?}", run.path.timings);
}
