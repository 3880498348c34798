//! GOAL: the two factorisations of the solid's mixed (u-p) tangent agree: the number of
//! negative pivots of each equals the number of negative eigenvalues of the dense matrix
//! (Sylvester's law of inertia, which the fold confirmation rests on), their solves agree,
//! and whole paths give the same kappa_c with the fold confirmed by one crossing.
//!
//! MESH: small built-in structured Qua9 caps and gmsh Tri6 caps (unstructured, where the
//! skyline's numbering is poor), nu = 1/2 (the pressure block's diagonal is zero) and
//! nu = 0.3.
//! STATES: path points before and beyond the first fold, and random perturbations of them.
//! REFERENCE: the dense symmetric eigenvalues (faer's self-adjoint eigensolver).

use snapcap::case::SolverChoice;
use snapcap::linalg::{SkylineLdlt, SparseLdlt, SymmetricSolver};
use snapcap::models::solid::{default_settings, solid_solver};
use snapcap::run::run_solid_cap;
use solid2d::cap::GmshElements;
use solid2d::cap::{SolidCap, SolidCapParams};

/// The dense matrix of a lower-triangle stream.
fn dense(n: usize, pattern: &[(usize, usize)], values: &[f64]) -> faer::Mat<f64> {
    let mut a = faer::Mat::<f64>::zeros(n, n);
    for (&(i, j), &v) in pattern.iter().zip(values) {
        a[(i, j)] += v;
        if i != j {
            a[(j, i)] += v;
        }
    }
    a
}

/// A deterministic generator in [-1, 1).
struct Xorshift(u64);
impl Xorshift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn caps() -> Vec<(&'static str, SolidCap)> {
    let small = |nu: f64| SolidCapParams {
        n_thick: 1,
        n_merid: 10,
        nu,
        ..SolidCapParams::reference_cap()
    };
    let tri = |nu: f64| {
        let p = SolidCapParams {
            n_merid: 8,
            ..small(nu)
        };
        let mesh = p
            .gmsh_mesh(GmshElements::Tri6)
            .expect("gmsh runs (apt-get install gmsh)");
        SolidCap::with_mesh(p, mesh).unwrap()
    };
    vec![
        ("quad9, nu = 0.5", SolidCap::new(small(0.5)).unwrap()),
        ("quad9, nu = 0.3", SolidCap::new(small(0.3)).unwrap()),
        ("tri6, nu = 0.5", tri(0.5)),
        ("tri6, nu = 0.3", tri(0.3)),
    ]
}

#[test]
fn negative_pivots_are_the_negative_eigenvalues_for_both_solvers() {
    let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
    let mut states_checked = 0;
    let mut beyond_pressure = 0;
    for (name, cap) in caps() {
        let mut s = default_settings(&cap.params);
        s.max_steps = 60;
        let run = run_solid_cap(cap, &s, &mut |_| {});
        let m = &run.model.cap.model;
        let (n, pattern) = (m.ndof(), m.tangent_pattern().to_vec());
        let pts = &run.path.points;
        assert!(run.snap.is_some(), "{name}: the path reaches its fold");
        // Five path points spread along the path (before and beyond the fold) and each
        // perturbed once: 20 states over the four meshes at least.
        let picks: Vec<usize> = (0..5).map(|k| k * (pts.len() - 1) / 4).collect();
        let mut skyline = SkylineLdlt::from_pattern(n, &pattern);
        let mut sparse = SparseLdlt::new(n, &pattern, &m.pressure_flags()).unwrap();
        for &i in &picks {
            for perturbed in [false, true] {
                let q = &pts[i];
                let mut u = q.u.clone();
                if perturbed {
                    let scale = m.unknown_scales();
                    for (k, v) in u.iter_mut().enumerate() {
                        *v += 1e-3 * scale[k] * rng.next();
                    }
                }
                let mut k = vec![0.0; pattern.len()];
                m.assemble(&u, q.lambda, None, Some(&mut k), None);
                let eig = dense(n, &pattern, &k)
                    .as_ref()
                    .self_adjoint_eigenvalues(faer::Side::Lower)
                    .unwrap();
                let negative = eig.iter().filter(|&&e| e < 0.0).count();
                let smallest = eig.iter().map(|e| e.abs()).fold(f64::MAX, f64::min);
                let largest = eig.iter().map(|e| e.abs()).fold(0.0, f64::max);
                // A state on an eigenvalue's zero (within round-off) has no sure count.
                if smallest < 1e-10 * largest {
                    continue;
                }
                for (solver, f) in [
                    ("skyline", &mut skyline as &mut dyn SymmetricSolver),
                    ("sparse", &mut sparse as &mut dyn SymmetricSolver),
                ] {
                    f.load(&k);
                    f.factor()
                        .unwrap_or_else(|e| panic!("{name} {solver}: {e}"));
                    assert_eq!(
                        f.negative_pivots(),
                        negative,
                        "{name}, point {i}{}, {solver}",
                        if perturbed { " perturbed" } else { "" }
                    );
                }
                // The two solves agree (to the conditioning's round-off).
                let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                let (mut x1, mut x2) = (b.clone(), b.clone());
                skyline.solve_in_place(&mut x1);
                sparse.solve_in_place(&mut x2);
                let diff = x1
                    .iter()
                    .zip(&x2)
                    .map(|(a, c)| (a - c).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let norm = x1.iter().map(|a| a * a).sum::<f64>().sqrt();
                assert!(
                    diff <= 1e-12 * (largest / smallest) * norm,
                    "{name}: solves differ by {diff:e} of {norm:e} (condition {:e})",
                    largest / smallest
                );
                states_checked += 1;
                if negative > m.n_pressure() {
                    beyond_pressure += 1;
                }
            }
        }
    }
    println!(
        "{states_checked} states checked, {beyond_pressure} with more negative eigenvalues than pressures"
    );
    assert!(states_checked >= 20, "{states_checked} states");
    assert!(
        beyond_pressure >= 4,
        "states beyond the fold were checked: {beyond_pressure}"
    );
}

#[test]
fn both_solvers_follow_the_same_path_and_confirm_the_fold_once() {
    let mut kappa: Vec<Vec<f64>> = Vec::new();
    for choice in [SolverChoice::Skyline, SolverChoice::Sparse] {
        let mut row = Vec::new();
        for (name, cap) in caps() {
            let s = default_settings(&cap.params);
            let pressures = cap.model.n_pressure();
            let p = snapcap::models::solid::SolidProblem::stimulus(cap, choice);
            let run = snapcap::run::CapRun::follow(p, s, &mut |_| {});
            let f = run.path.first_fold().expect("a fold");
            assert!(f.located, "{name} {choice:?}");
            let pts = &run.path.points;
            let before = pts[f.after - 1].negative_pivots;
            let beyond = pts[f.after..].iter().find(|q| !q.is_fold).unwrap();
            // One crossing: one more negative pivot past the fold than before it, and the
            // stress-free start has exactly the pressure block's.
            assert_eq!(pts[0].negative_pivots, pressures, "{name} {choice:?}");
            assert_eq!(before, pressures, "{name} {choice:?}");
            assert_eq!(beyond.negative_pivots, before + 1, "{name} {choice:?}");
            row.push(run.snap.unwrap().kappa_c.unwrap());
        }
        kappa.push(row);
    }
    for (a, b) in kappa[0].iter().zip(&kappa[1]) {
        assert!((a - b).abs() <= 1e-10 * a, "skyline {a} sparse {b}");
    }
}

/// `auto` takes the skyline on the structured reference cap (numbered along the
/// meridian, 2 000 unknowns), follows its rules on an unstructured mesh, and the sparse
/// factorisation on a large one.
#[test]
fn auto_chooses_by_profile() {
    let structured = SolidCap::new(SolidCapParams::reference_cap()).unwrap();
    let resolved =
        snapcap::models::solid::resolve_solver(&structured.model, SolverChoice::Auto).unwrap();
    assert_eq!(resolved, SolverChoice::Skyline);
    let p = SolidCapParams {
        n_merid: 40,
        n_thick: 4,
        ..SolidCapParams::reference_cap()
    };
    let mesh = p.gmsh_mesh(GmshElements::Tri6).expect("gmsh runs");
    let unstructured = SolidCap::with_mesh(p, mesh).unwrap();
    let m = &unstructured.model;
    let profile = SkylineLdlt::profile_len(m.ndof(), m.tangent_pattern());
    let sparse = SparseLdlt::new(m.ndof(), m.tangent_pattern(), &m.pressure_flags()).unwrap();
    println!(
        "tri6 cap, {} unknowns: skyline profile {profile}, sparse factor {}",
        m.ndof(),
        sparse.factor_len()
    );
    let resolved = snapcap::models::solid::resolve_solver(m, SolverChoice::Auto).unwrap();
    let expected = if m.ndof() >= snapcap::models::solid::AUTO_SPARSE_DIM
        || profile as f64 > snapcap::models::solid::AUTO_PROFILE_RATIO * sparse.factor_len() as f64
    {
        SolverChoice::Sparse
    } else {
        SolverChoice::Skyline
    };
    assert_eq!(resolved, expected);
    assert!(solid_solver(m, SolverChoice::Auto).is_ok());
    let large = SolidCap::new(SolidCapParams {
        n_thick: 4,
        n_merid: 640,
        ..SolidCapParams::reference_cap()
    })
    .unwrap();
    assert!(large.model.ndof() >= snapcap::models::solid::AUTO_SPARSE_DIM);
    assert_eq!(
        snapcap::models::solid::resolve_solver(&large.model, SolverChoice::Auto).unwrap(),
        SolverChoice::Sparse
    );
}

/// Modified Newton (the correctors of meshes from 100k unknowns on) follows the mixed
/// solid's path to the same located fold as full Newton, with the same inertia on both
/// sides of it, in fewer factorisations; the small caps here stand in for the large ones
/// the bench measures (docs/VALIDATION.md).
#[test]
fn kept_factorisations_reach_the_same_fold() {
    use snapcap::continuation::{Equilibrium, follow};
    // Each cap twice (gmsh meshes the same geometry the same way).
    for ((name, cap), (_, twin)) in caps().into_iter().zip(caps()) {
        let mut s = default_settings(&cap.params);
        s.stop_at_first_fold = false;
        let pressures = cap.model.n_pressure();
        let full = snapcap::models::solid::SolidProblem::stimulus(twin, SolverChoice::Auto);
        assert!(
            !full.reuses_factorisation(),
            "{name}: full Newton below the threshold"
        );
        let kept = snapcap::continuation::kept::KeptFactorisation(
            snapcap::models::solid::SolidProblem::stimulus(cap, SolverChoice::Auto),
        );
        let (a, b) = (
            follow(&full, &s, &mut |_| {}),
            follow(&kept, &s, &mut |_| {}),
        );
        let (fa, fb) = (a.first_fold().unwrap(), b.first_fold().unwrap());
        assert!(fa.located && fb.located, "{name}");
        assert!(
            (fa.lambda - fb.lambda).abs() <= 1e-12 * fa.lambda,
            "{name}: {} vs {}",
            fa.lambda,
            fb.lambda
        );
        let pts = &b.points;
        assert!(
            pts[..fb.after]
                .iter()
                .all(|q| q.negative_pivots == pressures),
            "{name}"
        );
        let beyond = pts[fb.after..].iter().find(|q| !q.is_fold).unwrap();
        assert_eq!(beyond.negative_pivots, pressures + 1, "{name}");
        assert_eq!(a.folds.len(), b.folds.len(), "{name}");
        println!(
            "{name}: kappa_c {:.12e} / {:.12e}, factorisations {} -> {}",
            fa.lambda, fb.lambda, a.factorisations, b.factorisations
        );
        assert!(b.factorisations < a.factorisations, "{name}");
    }
}
