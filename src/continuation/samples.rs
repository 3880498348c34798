//! Tiny problems with known folds for testing the path follower on its own.
//!
//! Each is the gradient system of an energy E(u) - lambda f . u, so the tangent is
//! symmetric, as for the shell and the solid.

use super::*;

/// A chain of `n` linear springs (stiffness k) ending in a softening spring:
/// R_0 = x_0 - x_0^2/2 - lambda + k (x_0 - x_1), R_i = k (2 x_i - x_{i-1} - x_{i+1}) ...
/// with the last node tied to the wall. On the path all springs but the softening one
/// carry the same force, and the fold sits where d/dx (x - x^2/2) = 0 in the softening
/// spring: lambda_c = 1/2 exactly, whatever n and k.
pub struct SoftChain {
    pub n: usize,
    pub k: f64,
    pattern: Vec<(usize, usize)>,
    scales: Vec<f64>,
}

impl SoftChain {
    pub fn new(n: usize, k: f64) -> Self {
        // Unknowns: x_0 (softening spring elongation) and the positions y_1..y_{n} of a
        // series chain from the load point: the load acts on y_n; spring i connects
        // y_{i-1} and y_i (y_0 = x_0), the softening spring connects the wall and x_0.
        let mut pattern = Vec::new();
        for i in 0..=n {
            pattern.push((i, i));
            if i > 0 {
                pattern.push((i, i - 1));
            }
        }
        SoftChain {
            n,
            k,
            pattern,
            scales: vec![1.0; n + 1],
        }
    }
}

impl Equilibrium for SoftChain {
    fn dim(&self) -> usize {
        self.n + 1
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }
    fn unknown_scales(&self) -> &[f64] {
        &self.scales
    }
    fn lambda_scale(&self) -> f64 {
        1.0
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.n + 1]
    }
    fn evaluate(
        &self,
        y: &[f64],
        lambda: f64,
        r: Option<&mut [f64]>,
        t: Option<&mut [f64]>,
        rl: Option<&mut [f64]>,
    ) {
        // E = x0^2/2 - x0^3/6 + sum_i k/2 (y_i - y_{i-1})^2 - lambda y_n.
        let m = self.n + 1;
        if let Some(r) = r {
            r.fill(0.0);
            r[0] = y[0] - 0.5 * y[0] * y[0];
            for i in 1..m {
                let f = self.k * (y[i] - y[i - 1]);
                r[i] += f;
                r[i - 1] -= f;
            }
            r[m - 1] -= lambda;
        }
        if let Some(t) = t {
            let mut pos = 0;
            for i in 0..m {
                let mut d = if i == 0 { 1.0 - y[0] } else { 0.0 };
                if i > 0 {
                    d += self.k;
                }
                if i + 1 < m {
                    d += self.k;
                }
                t[pos] = d;
                pos += 1;
                if i > 0 {
                    t[pos] = -self.k;
                    pos += 1;
                }
            }
        }
        if let Some(rl) = rl {
            rl.fill(0.0);
            rl[m - 1] = -1.0;
        }
    }
    fn check(&self, y: &[f64], _lambda: f64) -> Verdict {
        if y[0] > 1.5 {
            Verdict::Finished("x0 > 1.5".into())
        } else {
            Verdict::Continue
        }
    }
}

/// One unknown with R = g(x) - lambda, for a given g with g(0) = 0.
pub struct Scalar {
    pub g: fn(f64) -> f64,
    pub dg: fn(f64) -> f64,
    pub x_end: f64,
    pattern: Vec<(usize, usize)>,
}

impl Scalar {
    pub fn new(g: fn(f64) -> f64, dg: fn(f64) -> f64, x_end: f64) -> Self {
        Scalar {
            g,
            dg,
            x_end,
            pattern: vec![(0, 0)],
        }
    }
}

impl Equilibrium for Scalar {
    fn dim(&self) -> usize {
        1
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }
    fn unknown_scales(&self) -> &[f64] {
        &[1.0]
    }
    fn lambda_scale(&self) -> f64 {
        1.0
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn evaluate(
        &self,
        x: &[f64],
        lambda: f64,
        r: Option<&mut [f64]>,
        t: Option<&mut [f64]>,
        rl: Option<&mut [f64]>,
    ) {
        if let Some(r) = r {
            r[0] = (self.g)(x[0]) - lambda;
        }
        if let Some(t) = t {
            t[0] = (self.dg)(x[0]);
        }
        if let Some(rl) = rl {
            rl[0] = -1.0;
        }
    }
    fn check(&self, x: &[f64], _lambda: f64) -> Verdict {
        if x[0] > self.x_end {
            Verdict::Finished(format!("x > {}", self.x_end))
        } else {
            Verdict::Continue
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_fold_is_one_half_for_any_step() {
        for &(n, k) in &[(1, 1.0), (5, 3.0), (30, 0.5)] {
            for &ds in &[0.01, 0.1, 0.3] {
                let p = SoftChain::new(n, k);
                let s = Settings {
                    ds_initial: ds,
                    ds_max: ds,
                    max_steps: 100_000,
                    ..Settings::default()
                };
                let path = follow(&p, &s, &mut |_| {});
                let f = path.first_fold().expect("a fold");
                assert!(f.located);
                assert!(
                    (f.lambda - 0.5).abs() < 1e-12,
                    "n={n} ds={ds}: {}",
                    f.lambda
                );
                assert!((f.u[0] - 1.0).abs() < 1e-6, "x0 at the fold {}", f.u[0]);
                // Stable before, one negative eigenvalue after.
                assert_eq!(path.points[f.after - 1].negative_pivots, 0);
                let beyond = path.points[f.after..].iter().find(|q| !q.is_fold).unwrap();
                assert_eq!(beyond.negative_pivots, 1);
                assert!(
                    matches!(
                        path.termination,
                        Termination::Finished(_) | Termination::LambdaRange
                    ),
                    "n={n} ds={ds}: {:?} after {} points, last lambda {} x0 {}",
                    path.termination,
                    path.points.len(),
                    path.points.last().unwrap().lambda,
                    path.points.last().unwrap().u[0]
                );
            }
        }
    }

    use super::kept::KeptFactorisation as Reusing;

    /// Modified Newton finds the same folds as full Newton (the exact ones: lambda_c = 1/2
    /// on the chain, g at its extrema on the S-curve), every point an equilibrium with the
    /// same inertia as full Newton's there, with fewer factorisations.
    #[test]
    fn kept_factorisations_find_the_same_folds_with_fewer_factorisations() {
        let g = |x: f64| x * x * x - 3.0 * x * x + 2.5 * x;
        let (x1, x2) = (1.0 - 1.0 / 6f64.sqrt(), 1.0 + 1.0 / 6f64.sqrt());
        let chain = follow(&SoftChain::new(30, 0.5), &Settings::default(), &mut |_| {});
        let chain_kept = follow(
            &Reusing(SoftChain::new(30, 0.5)),
            &Settings::default(),
            &mut |_| {},
        );
        let curve = || Scalar::new(g, |x| 3.0 * x * x - 6.0 * x + 2.5, 2.5);
        let s_full = follow(&curve(), &Settings::default(), &mut |_| {});
        let s_kept = follow(&Reusing(curve()), &Settings::default(), &mut |_| {});
        for (full, kept, exact) in [
            (&chain, &chain_kept, vec![0.5]),
            (&s_full, &s_kept, vec![g(x1), g(x2)]),
        ] {
            assert_eq!(kept.folds.len(), exact.len());
            for (f, l) in kept.folds.iter().zip(&exact) {
                assert!(
                    f.located && (f.lambda - l).abs() < 1e-12,
                    "{} vs {l}",
                    f.lambda
                );
            }
            assert_eq!(kept.termination, full.termination);
            assert!(
                kept.factorisations < full.factorisations,
                "{} vs {}",
                kept.factorisations,
                full.factorisations
            );
            println!(
                "factorisations: full Newton {}, kept {}",
                full.factorisations, kept.factorisations
            );
        }
        // Every kept point is an equilibrium whose inertia is the exact one there: the
        // chain is stable before its fold and has one negative eigenvalue after it.
        let f = chain_kept.first_fold().unwrap();
        for (i, q) in chain_kept.points.iter().enumerate() {
            let mut r = vec![0.0; q.u.len()];
            SoftChain::new(30, 0.5).evaluate(&q.u, q.lambda, Some(&mut r), None, None);
            assert!(r.iter().all(|x| x.abs() < 1e-6), "point {i}: {r:?}");
            if !q.is_fold {
                assert_eq!(q.negative_pivots, usize::from(i >= f.after), "point {i}");
            }
        }
    }

    /// g(x) = x^3 - 3 x^2 + 2.5 x has a maximum at x = 1 - 1/sqrt(6) and a minimum at
    /// 1 + 1/sqrt(6): two folds; the first is the maximum.
    #[test]
    fn s_curve_has_two_folds_first_is_the_maximum() {
        let g = |x: f64| x * x * x - 3.0 * x * x + 2.5 * x;
        let p = Scalar::new(g, |x| 3.0 * x * x - 6.0 * x + 2.5, 2.5);
        let path = follow(&p, &Settings::default(), &mut |_| {});
        assert_eq!(path.folds.len(), 2);
        let x1 = 1.0 - 1.0 / 6f64.sqrt();
        let x2 = 1.0 + 1.0 / 6f64.sqrt();
        assert!((path.folds[0].lambda - g(x1)).abs() < 1e-13);
        assert!((path.folds[1].lambda - g(x2)).abs() < 1e-13);
        assert!(path.folds.iter().all(|f| f.located));
    }

    /// Every located fold is a point of `points_with_folds`, in path order: on the S-curve
    /// x grows along the path, so an inserted fold must sit between its neighbours in x
    /// and in arclength.
    #[test]
    fn points_with_folds_holds_every_fold_in_order() {
        let g = |x: f64| x * x * x - 3.0 * x * x + 2.5 * x;
        let p = Scalar::new(g, |x| 3.0 * x * x - 6.0 * x + 2.5, 2.5);
        let mut inserted = 0;
        for ds in [0.02, 0.1, 0.3, 0.45] {
            let s = Settings {
                ds_initial: ds,
                ds_max: ds,
                ..Settings::default()
            };
            let path = follow(&p, &s, &mut |_| {});
            let pts = path.points_with_folds();
            inserted += pts.len() - path.points.len();
            let folds: Vec<f64> = pts.iter().filter(|q| q.is_fold).map(|q| q.lambda).collect();
            let expected: Vec<f64> = path.folds.iter().map(|f| f.lambda).collect();
            assert_eq!(folds, expected, "ds = {ds}");
            for w in pts.windows(2) {
                assert!(w[1].s > w[0].s, "ds = {ds}: arclength not increasing");
                assert!(w[1].u[0] > w[0].u[0], "ds = {ds}: x not increasing");
            }
        }
        assert!(
            inserted > 0,
            "no step crossed a fold: the insertion was not exercised"
        );
    }

    #[test]
    fn monotonic_path_has_no_fold() {
        let p = Scalar::new(|x| x + x * x * x, |x| 1.0 + 3.0 * x * x, 2.0);
        let path = follow(&p, &Settings::default(), &mut |_| {});
        assert!(path.folds.is_empty());
        assert!(matches!(path.termination, Termination::Finished(_)));
        assert!(path.points.iter().all(|q| q.negative_pivots == 0));
    }

    #[test]
    fn failure_keeps_the_path() {
        // The residual becomes NaN beyond x = 0.5: the follower must stop with Failed and
        // keep the points it had.
        let p = Scalar::new(|x| if x < 0.5 { x } else { f64::NAN }, |_| 1.0, 10.0);
        let path = follow(&p, &Settings::default(), &mut |_| {});
        assert!(matches!(path.termination, Termination::Failed(_)));
        assert!(path.points.len() > 3);
        assert!(path.points.last().unwrap().lambda < 0.5);
    }

    /// A path that leaves its range ends on the range's end, not past it (issue 23 #7:
    /// a body's load factor range of 1 ended at 1.0615): R = x + x^3 - lambda to
    /// lambda_max = 1.3, whose state there is x^3 + x = 1.3.
    #[test]
    fn a_path_ends_on_its_range_end() {
        let p = Scalar::new(|x| x + x * x * x, |x| 1.0 + 3.0 * x * x, 100.0);
        let settings = Settings {
            lambda_max: 1.3,
            ..Settings::default()
        };
        let path = follow(&p, &settings, &mut |_| {});
        assert!(matches!(path.termination, Termination::LambdaRange));
        let last = path.points.last().unwrap();
        let before = &path.points[path.points.len() - 2];
        assert_eq!(last.lambda, 1.3);
        let x = last.u[0];
        assert!((x + x * x * x - 1.3).abs() < 1e-10, "{x}");
        assert!(before.lambda < 1.3 && before.s < last.s);
    }
}
