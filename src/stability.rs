//! Symmetry breaking along a shell path (natural curvature, and follower or dead pressure):
//! the inertia of the harmonic operators K_n (n = 2..N) of shell1d::fourier at the path's
//! states (not checked for edge-moment loads); the first harmonic to lose
//! positive definiteness is a bifurcation, located by bisection along the path on the
//! inertia of K_n (to the corrector's accuracy, not to the step).

use serde::Serialize;
use shell1d::fourier::Harmonic;

use crate::continuation::{Path, Settings, point_between};
use crate::linalg::SkylineLdlt;
use crate::shell::ShellProblem;

/// Default highest harmonic checked.
pub const DEFAULT_MODES: usize = 16;

/// The first non-axisymmetric bifurcation (DESIGN.md's `bifurcation`).
#[derive(Clone, Debug, Serialize)]
pub struct Bifurcation {
    /// The path parameter there (kappa in 1/mm for the stimulus).
    pub value: f64,
    /// The harmonic that goes unstable first.
    pub n: usize,
    /// Whether it comes before the first fold (then the axisymmetric kappa_c is not the snap).
    pub before_fold: bool,
    /// The axisymmetric state at the bifurcation (first unstable bisection point).
    #[serde(skip)]
    pub state: Vec<f64>,
}

/// K_n factors for n = 2..=n_max.
pub struct HarmonicCheck {
    pub harmonics: Vec<Harmonic>,
    factors: Vec<SkylineLdlt>,
}

impl HarmonicCheck {
    pub fn new(problem: &ShellProblem, n_max: usize) -> Self {
        let m = &problem.model;
        let harmonics: Vec<Harmonic> = (2..=n_max.max(2)).map(|n| m.harmonic(n)).collect();
        let factors = harmonics
            .iter()
            .map(|h| SkylineLdlt::from_pattern(h.ndof, &h.pattern))
            .collect();
        HarmonicCheck { harmonics, factors }
    }

    /// The lowest unstable harmonic at the state (u, lambda) of the path, if any (a zero
    /// pivot counts as unstable).
    pub fn unstable(&mut self, problem: &ShellProblem, u: &[f64], lambda: f64) -> Option<usize> {
        let m = &problem.model;
        let follower = m.loads.pressure_kind == shell1d::PressureKind::Follower;
        let (kappa, pressure) = match m.params.parameter {
            shell1d::LoadParameter::Pressure => (0.0, if follower { lambda } else { 0.0 }),
            _ => (lambda, if follower { m.loads.pressure } else { 0.0 }),
        };
        let vals = m.harmonic_tangents_with(&self.harmonics, u, kappa, pressure);
        for ((h, f), v) in self
            .harmonics
            .iter()
            .zip(self.factors.iter_mut())
            .zip(&vals)
        {
            f.load(v);
            if f.factor().is_err() || f.negative_pivots() > 0 {
                return Some(h.n);
            }
        }
        None
    }
}

/// Scans the path up to (and including) its first fold for the first harmonic
/// bifurcation, and locates it. None: no harmonic n = 2..=n_max loses stability there.
pub fn first_bifurcation(
    problem: &ShellProblem,
    path: &Path,
    n_max: usize,
    settings: &Settings,
) -> Option<Bifurcation> {
    // A dead edge moment's second variation for non-axisymmetric modes is not modelled.
    if problem.model.params.parameter == shell1d::LoadParameter::EdgeMoment
        || problem.model.params.edge_moment != 0.0
    {
        return None;
    }
    let mut check = HarmonicCheck::new(problem, n_max);
    let fold_at = path.first_fold().map(|f| f.after);
    let last = fold_at
        .unwrap_or(path.points.len() - 1)
        .min(path.points.len() - 1);
    let mut prev = 0;
    for i in 0..=last {
        let q = &path.points[i];
        let Some(n) = check.unstable(problem, &q.u, q.lambda) else {
            prev = i;
            continue;
        };
        if i == 0 {
            return Some(Bifurcation {
                value: 0.0,
                n,
                before_fold: true,
                state: q.u.clone(),
            });
        }
        // Bisection on the inertia between the last stable point and this one.
        let (a, b) = (&path.points[prev], &path.points[i]);
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut n_found = n;
        let mut value = b.lambda;
        let mut state = b.u.clone();
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let Some((u, l)) = point_between(problem, a, b, mid, settings) else {
                break;
            };
            match check.unstable(problem, &u, l) {
                Some(k) => {
                    hi = mid;
                    n_found = k;
                    value = l;
                    state = u;
                }
                None => lo = mid,
            }
            if hi - lo < 1e-10 {
                break;
            }
        }
        let fold = path.first_fold().map(|f| f.lambda);
        return Some(Bifurcation {
            value,
            n: n_found,
            before_fold: fold.is_none_or(|k| value < k),
            state,
        });
    }
    None
}

/// The bifurcation mode: the eigenvector of K_n's smallest eigenvalue at the bifurcation
/// state (inverse iteration in unit-free unknowns), as local element values
/// (a, a', b, b', c, c' at both ends) per element.
pub fn bifurcation_mode(problem: &ShellProblem, b: &Bifurcation) -> Option<Vec<Vec<f64>>> {
    let m = &problem.model;
    let h = m.harmonic(b.n);
    let follower = m.loads.pressure_kind == shell1d::PressureKind::Follower;
    let (kappa, pressure) = match m.params.parameter {
        shell1d::LoadParameter::Pressure => (0.0, if follower { b.value } else { 0.0 }),
        _ => (b.value, if follower { m.loads.pressure } else { 0.0 }),
    };
    let vals = m
        .harmonic_tangents_with(std::slice::from_ref(&h), &b.state, kappa, pressure)
        .pop()?;
    let mut f = SkylineLdlt::from_pattern(h.ndof, &h.pattern);
    f.load(&vals);
    f.factor().ok()?;
    let mut x: Vec<f64> = (0..h.ndof).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
    for _ in 0..30 {
        f.solve_in_place(&mut x);
        let nrm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(nrm.is_finite() && nrm > 0.0) {
            return None;
        }
        x.iter_mut().for_each(|v| *v /= nrm);
    }
    Some(h.local_values(&x))
}

/// The lowest eigenvalue (signed, by inverse iteration and its Rayleigh quotient, in the
/// harmonic's raw unknowns) of K_n for n = 2..=n_max at a path state; NaN where K_n is
/// singular. Its sign and zero crossings are what matter (the scale depends on the units).
pub fn lowest_eigenvalues(
    problem: &ShellProblem,
    check: &mut HarmonicCheck,
    u: &[f64],
    lambda: f64,
) -> Vec<f64> {
    let m = &problem.model;
    let follower = m.loads.pressure_kind == shell1d::PressureKind::Follower;
    let (kappa, pressure) = match m.params.parameter {
        shell1d::LoadParameter::Pressure => (0.0, if follower { lambda } else { 0.0 }),
        _ => (lambda, if follower { m.loads.pressure } else { 0.0 }),
    };
    let vals = m.harmonic_tangents_with(&check.harmonics, u, kappa, pressure);
    let mut out = Vec::with_capacity(vals.len());
    for ((h, f), v) in check
        .harmonics
        .iter()
        .zip(check.factors.iter_mut())
        .zip(&vals)
    {
        f.load(v);
        if f.factor().is_err() {
            out.push(f64::NAN);
            continue;
        }
        let mut x: Vec<f64> = (0..h.ndof).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
        for _ in 0..20 {
            f.solve_in_place(&mut x);
            let nrm = x.iter().map(|a| a * a).sum::<f64>().sqrt();
            x.iter_mut().for_each(|a| *a /= nrm);
        }
        let mut kx = vec![0.0; h.ndof];
        crate::linalg::stream_matvec(&h.pattern, v, &x, &mut kx);
        out.push(x.iter().zip(&kx).map(|(a, b)| a * b).sum::<f64>());
    }
    out
}
