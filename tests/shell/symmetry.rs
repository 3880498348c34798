//! GOAL: symmetry breaking along natural-curvature paths. The harmonic operators K_n of
//! the 2D Koiter energy (shell1d::fourier, checked there against K_0 = axisymmetric
//! tangent and direct 2D-energy differences) decide whether a non-axisymmetric mode goes
//! unstable before the fold.
//! PARAMETERS: fully active caps, R = 25 mm, nu = 0.5; depth theta/sqrt(h/R) = 4, 6, 8.
//! CHECKS: rigid tilt is a null mode of K_1 at every equilibrium; the bifurcation value
//! converges under mesh refinement and does not depend on the steps; deeper caps break
//! symmetry with more waves (the wavelength scales with the boundary layer sqrt(R h)).

use shell1d::{ShellModel, ShellParams};
use snapcap::models::shell::default_settings;
use snapcap::models::shell::symmetry::first_bifurcation;
use snapcap::run::run_shell;

fn cap(h: f64, theta: f64, elements: usize) -> ShellParams {
    let mut p = ShellParams::reference_cap();
    (p.h, p.theta, p.theta_a, p.elements) = (h, theta, theta, elements);
    p
}

fn bifurcation(
    p: ShellParams,
    ds_max: f64,
) -> (Option<snapcap::continuation::scan::ModeLoss>, f64) {
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    s.ds_max = ds_max;
    s.ds_initial = s.ds_initial.min(ds_max);
    let run = run_shell(p, &s, &mut |_| {}).unwrap();
    let kc = run.snap.as_ref().unwrap().value;
    (first_bifurcation(&run.model, &run.path, 16, &s), kc)
}

#[test]
fn tilt_is_a_null_mode_of_k1_at_equilibria() {
    // The full reference cap, and an edge cap whose interface splits stretch and shear.
    for p in [
        cap(1.0, 0.8, 16),
        ShellParams {
            elements: 16,
            ..ShellParams::reference_cap().with_active(shell1d::Config::Edge, 0.5)
        },
    ] {
        let run = run_shell(p.clone(), &default_settings(&p), &mut |_| {}).unwrap();
        let m: &ShellModel = &run.model.model;
        let h = m.harmonic(1);
        for q in run.path.points.iter().step_by(7).take(5) {
            let vals = m.harmonic_tangent(&h, &q.u, q.lambda);
            // Tilt about the y axis: a = z, b = -z, c = -r (and their S-derivatives).
            let nn = m.nodes_s.len();
            let node = |i: usize| -> [f64; 4] {
                let (e, off) = if i == 0 { (0, 0) } else { (i - 1, 4) };
                let a = m.element_dofs(e, &q.u);
                [a[off], a[off + 1], a[off + 2], a[off + 3]]
            };
            let mut v = Vec::new();
            let [_, r1, z, z1] = node(0);
            v.extend([z, z1, -z1, -r1]); // pole: a, a', b', c'
            for i in 1..nn {
                let [r, r1, z, z1] = node(i);
                if Some(i) == m.interface_node {
                    // (a, b, c, omega, t-, t+, b'-, b'+): a rigid rotation of the
                    // tangent (omega = 1) without stretch; b' = -z' on each side.
                    let zp = m.element_dofs(i, &q.u)[3];
                    v.extend([z, -z, -r, 1.0, 0.0, 0.0, -z1, -zp]);
                } else {
                    v.extend([z, z1, -z, -z1, -r, -r1]);
                }
            }
            assert_eq!(v.len(), h.ndof);
            let mut kv = vec![0.0; h.ndof];
            snapcap::linalg::stream_matvec(&h.pattern, &vals, &v, &mut kv);
            let scale = vals.iter().map(|x| x.abs()).fold(0.0, f64::max)
                * v.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let worst = kv.iter().map(|x| x.abs()).fold(0.0, f64::max);
            println!(
                "{:?}: kappa R = {:.3}: |K_1 tilt| = {worst:.2e} (scale {scale:.2e})",
                p.config,
                q.lambda * 25.0
            );
            // K_1 tilt = -(rotation generator)^T residual: zero to the Newton tolerance of
            // the path points (their residual is ~1e-7 of the force scale), exactly at
            // kappa = 0.
            assert!(worst < 1e-6 * scale, "{worst:e}");
        }
    }
}

#[test]
fn the_reference_cap_stays_axisymmetric_up_to_its_fold() {
    let (b, kc) = bifurcation(ShellParams::reference_cap(), 0.4);
    println!("depth 4: kappa_c R = {:.5}, bifurcation {b:?}", kc * 25.0);
    assert!(b.is_none());
}

#[test]
fn deep_caps_break_symmetry_before_the_fold_with_more_waves_when_deeper() {
    let mut found = Vec::new();
    for (h, theta) in [(0.5, 0.848528137423857), (0.25, 0.8)] {
        let mut values = Vec::new();
        for e in [24, 48, 96] {
            let (b, kc) = bifurcation(cap(h, theta, e), 0.4);
            let b = b.expect("a bifurcation");
            assert!(b.before_fold && b.value < kc);
            values.push((b.value, b.n, kc));
        }
        let errs = [
            (values[0].0 - values[2].0).abs(),
            (values[1].0 - values[2].0).abs(),
        ];
        let depth = theta / (h / 25.0f64).sqrt();
        println!(
            "depth {depth:.1}: kappa_b R = {:?} (n = {}), kappa_c R = {:.5}",
            values.iter().map(|v| v.0 * 25.0).collect::<Vec<_>>(),
            values[2].1,
            values[2].2 * 25.0
        );
        assert!(
            values.iter().all(|v| v.1 == values[2].1),
            "the mode is mesh independent"
        );
        assert!(errs[1] < errs[0] / 8.0, "converges: {errs:?}");
        // Steps do not matter.
        let (b2, _) = bifurcation(cap(h, theta, 48), 0.05);
        assert!((b2.unwrap().value - values[1].0).abs() < 1e-8 * values[1].0);
        found.push(values[2].1);
    }
    assert!(
        found[1] > found[0],
        "deeper caps wrinkle with more waves: {found:?}"
    );
}

#[test]
fn the_bifurcation_mode_is_a_null_vector_and_is_written() {
    use vtkio::model::{Attribute, DataSet};
    let p = cap(0.25, 0.8, 48);
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_shell(p, &s, &mut |_| {}).unwrap();
    let b = first_bifurcation(&run.model, &run.path, 16, &s).unwrap();
    let local = snapcap::models::shell::symmetry::bifurcation_mode(&run.model, &b).unwrap();
    // Rayleigh quotient of the mode at the bifurcation state, against K_n's diagonal scale:
    // the state is the first unstable bisection point, 1e-10 of a step past the crossing.
    let m = &run.model.model;
    let h = m.harmonic(b.n);
    let vals = m.harmonic_tangent(&h, &b.state, b.value);
    let diag = h
        .pattern
        .iter()
        .zip(&vals)
        .filter(|((i, j), _)| i == j)
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max);
    // Rebuild the unknowns' vector from the element values (first element's dofs and the
    // B-end of every element cover every unknown) by least squares through local_values.
    let n = h.ndof;
    let probe: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|i| {
            h.local_values(
                &(0..n)
                    .map(|j| if i == j { 1.0 } else { 0.0 })
                    .collect::<Vec<_>>(),
                &m.interface_factors(&b.state),
            )
        })
        .collect();
    let mut x = vec![0.0; n];
    for i in 0..n {
        // Take the first local slot where unknown i appears with coefficient 1.
        'found: for (e, loc) in probe[i].iter().enumerate() {
            for (k, &c) in loc.iter().enumerate() {
                if c == 1.0 {
                    x[i] = local[e][k];
                    break 'found;
                }
            }
        }
    }
    let mut kx = vec![0.0; n];
    snapcap::linalg::stream_matvec(&h.pattern, &vals, &x, &mut kx);
    let rq: f64 =
        x.iter().zip(&kx).map(|(a, b)| a * b).sum::<f64>() / x.iter().map(|a| a * a).sum::<f64>();
    println!(
        "n = {}: Rayleigh quotient {rq:e} against the diagonal scale {diag:e}",
        b.n
    );
    assert!(rq.abs() < 1e-6 * diag);
    let file = std::env::temp_dir().join(format!("snapcap-mode-{}.vtu", std::process::id()));
    let frame = run.model.mode_frame(&b.state, b.value, b.n, &local);
    snapcap::output::series::write_mode(&file, &frame, false).unwrap();
    let vtk = vtkio::Vtk::import(&file).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!()
    };
    let piece = pieces[0].load_piece_data(None).unwrap();
    assert!(
        piece
            .data
            .point
            .iter()
            .any(|a| matches!(a, Attribute::DataArray(d) if d.name == "mode"))
    );
    let _ = std::fs::remove_file(&file);
}

#[test]
fn partially_active_caps_bifurcate_with_fourth_order_convergence() {
    // K_n's interface keeps position and rotation common and lets the stretch and the
    // in-plane shear jump, with the constraint's curvature term (shell1d::fourier): the
    // bifurcation converges at the order of the axisymmetric kappa_c. (A C1 perturbation
    // converged too, but to a limit off by 3.3e-5 for this bulk cap.)
    let mut p = ShellParams::reference_cap().with_active(shell1d::Config::Bulk, 0.8);
    p.h = 0.25;
    // The harmonic is the other model's: the solid (h/R = 0.01, its own K_n on the
    // section) checked to n = 8 on the same cap, before its fold. (Both give n = 6.)
    let mut case = snapcap::case::Case::default();
    case.cap.h = 0.25;
    case.active.config = snapcap::case::ActiveConfig::Bulk;
    case.active.fraction = Some(0.8);
    case.solid.modes = Some(8);
    let options = snapcap::run::RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: false,
    };
    let solid = snapcap::harness::outcome_of(snapcap::record::Model::Solid, &case, &options);
    let solid = solid
        .result()
        .expect("solved")
        .solid()
        .unwrap()
        .bifurcation
        .clone();
    let solid = solid.expect("the solid loses symmetry");
    assert!(solid.before_fold);
    let values: Vec<f64> = [24, 48, 96, 192]
        .iter()
        .map(|&e| {
            let mut q = p.clone();
            q.elements = e;
            let (b, kc) = bifurcation(q, 0.4);
            let b = b.expect("a bifurcation");
            assert!(b.before_fold && b.value < kc);
            assert_eq!(
                b.n, solid.n,
                "the shell's harmonic on {e} elements against the solid's"
            );
            b.value
        })
        .collect();
    // And at the solid's kappa_b within the thin-shell reduction's difference at h/R = 0.01.
    assert!((solid.value / values[3] - 1.0).abs() < 1e-2);
    let d: Vec<f64> = values.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
    let orders = [(d[0] / d[1]).log2(), (d[1] / d[2]).log2()];
    println!(
        "bulk 0.8, depth 8: kappa_b R = {:?}, orders {orders:?}",
        values.iter().map(|v| v * 25.0).collect::<Vec<_>>()
    );
    assert!(orders.iter().all(|&o| o > 3.5), "{orders:?}");
}

/// A shallow cap without a fold (R = 25, h = 1, theta = 0.3, depth 1.5) everts smoothly;
/// its path goes on past the eversion and the symmetry check covers all of it: the
/// everted cap ovalises (n = 2), the loss of axisymmetry the Pezzulla et al. 2018 PRL
/// describes for shallow caps under natural curvature. Located after the eversion,
/// converged under mesh refinement, no kappa_c reported.
#[test]
fn a_shallow_cap_without_a_fold_ovalises_after_its_eversion() {
    let case = |elements: usize| {
        let mut c = snapcap::case::Case::default();
        c.cap.theta = 0.3;
        c.shell.elements = Some(elements);
        c.shell.modes = Some(8);
        c
    };
    let options = snapcap::run::RunOptions {
        error_estimates: false,
        keep_path: true,
        after_fold: false,
    };
    let mut values = Vec::new();
    for elements in [24, 48, 96, 192] {
        let r =
            snapcap::harness::outcome_of(snapcap::record::Model::Shell, &case(elements), &options);
        let r = r.result().expect("solved");
        assert!(!r.fold && r.kappa_c.is_none(), "no fold, no kappa_c");
        let outcome = r.outcome.as_str();
        assert!(
            outcome.starts_with("no fold: the cap everts smoothly")
                && outcome.contains("past the eversion"),
            "{outcome}"
        );
        let s = r.shell().unwrap();
        let b = s
            .bifurcation
            .as_ref()
            .expect("the everted cap loses axisymmetry");
        assert_eq!(b.n, 2, "ovalisation");
        // Past the eversion: the edge has turned past the mirrored orientation 2 theta.
        let path = r.path.as_ref().unwrap();
        let everted_at = path
            .kappa
            .iter()
            .zip(&path.dbeta_out)
            .find(|(_, d)| **d > 2.0 * 0.3)
            .map(|(k, _)| *k)
            .expect("the path passes the eversion");
        assert!(b.value > everted_at, "{} {everted_at}", b.value);
        println!(
            "{elements} elements: n = 2 at kappa R = {:.10} (edge past 2 theta by kappa R = {:.4})",
            b.value * 25.0,
            everted_at * 25.0
        );
        values.push(b.value);
    }
    let last = *values.last().unwrap();
    for v in &values {
        assert!((v - last).abs() < 1e-6 * last, "{values:?}");
    }
}
