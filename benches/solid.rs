//! Criterion benchmarks of the solid model: kappa_c of the reference cap on the default
//! mesh (target: within 1e-4 of the converged value in under 1 s), and one Newton
//! iteration (assembly, factorisation, solve) on a cap mesh of about 20 000 unknowns.
//!
//!     cargo bench --bench solid

use criterion::{Criterion, criterion_group, criterion_main};
use snapcap::linalg::SkylineLdlt;
use snapcap::solid::{default_settings, run_solid};
use solid2d::cap::{SolidCap, SolidCapParams};
use std::hint::black_box;

fn bench_kappa_c(c: &mut Criterion) {
    let p = SolidCapParams::reference_cap();
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_solid(p.clone(), &s, &mut |_| {}).unwrap();
    let t = &run.path.timings;
    eprintln!(
        "solid kappa_c = {:.10e}, {} unknowns, {} points, {} factorisations; assembly {:.1} ms, factorisation {:.1} ms, solves {:.1} ms, fold location {:.1} ms (within), total {:.1} ms",
        run.snap.as_ref().unwrap().value,
        run.model.cap.model.ndof(),
        run.path.points.len(),
        run.path.factorisations,
        t.assembly * 1e3,
        t.factorisation * 1e3,
        t.solves * 1e3,
        t.fold_location * 1e3,
        t.total * 1e3
    );
    let mut group = c.benchmark_group("solid");
    group.sample_size(10);
    group.bench_function("kappa_c/reference_cap_2x40", |b| {
        b.iter(|| {
            let mut s = default_settings(&p);
            s.stop_at_first_fold = true;
            black_box(
                run_solid(p.clone(), &s, &mut |_| {})
                    .unwrap()
                    .snap
                    .unwrap()
                    .value,
            )
        })
    });
    group.finish();
}

fn bench_newton_iteration(c: &mut Criterion) {
    let p = SolidCapParams {
        n_thick: 4,
        n_merid: 420,
        ..SolidCapParams::reference_cap()
    };
    let cap = SolidCap::new(p).unwrap();
    let m = &cap.model;
    let n = m.ndof();
    eprintln!("Newton iteration mesh: 4 x 420 cells, {n} unknowns");
    let mut u = m.reference_state();
    for (i, v) in u.iter_mut().enumerate() {
        *v += 1e-4 * (i as f64).sin();
    }
    let mut r = vec![0.0; n];
    let mut rl = vec![0.0; n];
    let mut k = vec![0.0; m.tangent_pattern().len()];
    let mut ldlt = SkylineLdlt::from_pattern(n, m.tangent_pattern());
    let mut group = c.benchmark_group("solid_20k");
    group.sample_size(10);
    group.bench_function("assembly", |b| {
        b.iter(|| black_box(m.assemble(&u, 0.05, Some(&mut r), Some(&mut k), Some(&mut rl))))
    });
    group.bench_function("factorisation", |b| {
        b.iter(|| {
            ldlt.load(&k);
            ldlt.factor().unwrap();
        })
    });
    let mut x = r.clone();
    group.bench_function("solve", |b| {
        b.iter(|| {
            x.copy_from_slice(&r);
            ldlt.solve_in_place(&mut x);
            black_box(&x);
        })
    });
    group.finish();
}

criterion_group!(benches, bench_kappa_c, bench_newton_iteration);
criterion_main!(benches);
