//! Symmetry breaking along a path (the shell: natural curvature, follower or dead pressure,
//! edge moment; the solid: a stimulus without boundary loads):
//! the inertia of the harmonic operators K_n (n = 2..N) of shell1d::fourier at the path's
//! states; the first harmonic to lose positive
//! definiteness is a bifurcation. Between the last stable and the first unstable path
//! point it is located on the corrector's path (not the step) by an Illinois regula falsi
//! on the lowest eigenvalue of the harmonics unstable there, the bracket kept by the
//! inertia, to 1e-10 of the step.
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use shell1d::fourier::Harmonic;

use crate::continuation::illinois::Illinois;
use crate::continuation::{Chord, Path, Settings};
use crate::linalg::{SkylineLdlt, inverse_iteration};
use crate::shell::ShellProblem;

/// Default highest harmonic checked.
pub const DEFAULT_MODES: usize = 16;

/// Iterations allowed to locate a crossing between two path points.
const MAX_LOCATION_ITERATIONS: usize = 60;

/// The location ends when successive estimates of the bifurcation differ by less than
/// this fraction of the bracketing step (kappa_b is then within about 1e-8 of the step's
/// kappa increment, far below the discretisation's error).
const LOCATION_TOLERANCE: f64 = 1e-7;

/// Inverse iteration: the largest number of iterations for a lowest eigenvalue, and the
/// direction tolerances for an eigenvalue (its Rayleigh quotient is then accurate to about
/// the square) and for a written mode.
const MAX_INVERSE_ITERATIONS: usize = 50;
const LOWEST_TOLERANCE: f64 = 1e-6;
const MODE_TOLERANCE: f64 = 1e-10;

/// The first non-axisymmetric bifurcation (DESIGN.md's `bifurcation`).
#[derive(Clone, Debug, Serialize, Deserialize)]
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

/// Harmonics kept per thread, the oldest dropped first: the caps of a sweep that share a
/// structure (cap size, material and load varied at a fixed active region) run one after
/// another on a thread, so a few structures' worth (15 harmonics each) is enough, and
/// bounds the memory (an entry, dof map and skyline, is some 0.5 to 1 MB at 182
/// axisymmetric unknowns; the dof map is shared, the skyline copied).
const HARMONIC_CACHE_SIZE: usize = 64;

/// The per-thread cache of [`HarmonicCheck::of`]: entries by key, and the keys in the
/// order they were added.
#[derive(Default)]
struct HarmonicCache {
    entries: std::collections::HashMap<shell1d::fourier::HarmonicKey, (Arc<Harmonic>, SkylineLdlt)>,
    order: std::collections::VecDeque<shell1d::fourier::HarmonicKey>,
}

impl HarmonicCache {
    fn get(&mut self, model: &shell1d::ShellModel, n: usize) -> (Arc<Harmonic>, SkylineLdlt) {
        let key = model.harmonic_key(n);
        if let Some((h, f)) = self.entries.get(&key) {
            return (Arc::clone(h), f.clone());
        }
        let h = Arc::new(model.harmonic(n));
        let f = SkylineLdlt::from_pattern(h.ndof, &h.pattern);
        if self.order.len() >= HARMONIC_CACHE_SIZE
            && let Some(old) = self.order.pop_front()
        {
            self.entries.remove(&old);
        }
        self.order.push_back(key);
        self.entries.insert(key, (Arc::clone(&h), f.clone()));
        (h, f)
    }
}

thread_local! {
    static HARMONICS: std::cell::RefCell<HarmonicCache> = Default::default();
}

/// K_n factors for n = 2..=n_max.
pub struct HarmonicCheck {
    /// Shared with the thread's cache (and other checks of the same structure).
    pub harmonics: Vec<Arc<Harmonic>>,
    factors: Vec<SkylineLdlt>,
    /// K_n's stream values at the last state checked.
    values: Vec<Vec<f64>>,
    /// The last state's moments (storage reused from state to state).
    state: shell1d::fourier::StateMoments,
}

impl HarmonicCheck {
    pub fn new(problem: &ShellProblem, n_max: usize) -> Self {
        Self::of(problem, (2..=n_max.max(2)).collect())
    }

    /// The check restricted to the harmonics `ns`. Each harmonic's dof map and its
    /// factorisation's symbolic structure are built once per thread and key
    /// ([`shell1d::fourier::HarmonicKey`]) and copied for later models of the same
    /// structure: the caps of a sweep, or the bracket of a bifurcation.
    pub fn of(problem: &ShellProblem, ns: Vec<usize>) -> Self {
        let m = &problem.model;
        let (harmonics, factors): (Vec<Arc<Harmonic>>, Vec<SkylineLdlt>) = ns
            .into_iter()
            .map(|n| HARMONICS.with_borrow_mut(|cache| cache.get(m, n)))
            .unzip();
        let values = harmonics
            .iter()
            .map(|h| vec![0.0; h.pattern.len()])
            .collect();
        HarmonicCheck {
            harmonics,
            factors,
            values,
            state: Default::default(),
        }
    }

    /// The lowest unstable harmonic at the state (u, lambda) of the path, if any (a zero
    /// pivot counts as unstable).
    pub fn unstable(&mut self, problem: &ShellProblem, u: &[f64], lambda: f64) -> Option<usize> {
        self.unstable_set(problem, u, lambda).first().copied()
    }

    /// The smallest lowest eigenvalue over the harmonics, with the sign of the inertia
    /// (negative when a harmonic is unstable), and the first unstable harmonic.
    pub fn margin(
        &mut self,
        problem: &ShellProblem,
        u: &[f64],
        lambda: f64,
    ) -> (f64, Option<usize>) {
        let lowest = self.lowest(problem, u, lambda);
        let first = self
            .harmonics
            .iter()
            .zip(&lowest)
            .find(|(_, (_, unstable))| *unstable)
            .map(|(h, _)| h.n);
        let g = lowest
            .iter()
            .map(|&(mu, unstable)| {
                let mu = if mu.is_nan() { 0.0 } else { mu.abs() };
                if unstable { -mu } else { mu }
            })
            .fold(f64::INFINITY, f64::min);
        (g, first)
    }

    /// Per harmonic: the eigenvalue of K_n nearest zero (inverse iteration and its
    /// Rayleigh quotient, in the harmonic's raw unknowns; NaN where K_n is singular) and
    /// whether K_n has a negative (or zero) pivot. The state's moments are integrated
    /// once; the harmonics are assembled and factorised in parallel.
    fn lowest(&mut self, problem: &ShellProblem, u: &[f64], lambda: f64) -> Vec<(f64, bool)> {
        self.each_harmonic(problem, u, lambda, |h, f, v| {
            if f.factor().is_err() {
                return (f64::NAN, true);
            }
            let unstable = f.negative_pivots() > 0;
            // The eigenvalue's sign is the inertia's; its value only sets the rate of the
            // bifurcation's location and the CSV column, so an unconverged estimate
            // (a near-double lowest eigenvalue) is still used.
            let Some(ii) = inverse_iteration(f, h.ndof, LOWEST_TOLERANCE, MAX_INVERSE_ITERATIONS)
            else {
                return (f64::NAN, unstable);
            };
            let x = ii.vector;
            let mut kx = vec![0.0; h.ndof];
            crate::linalg::stream_matvec(&h.pattern, v, &x, &mut kx);
            (x.iter().zip(&kx).map(|(a, b)| a * b).sum::<f64>(), unstable)
        })
    }

    /// Every unstable harmonic at (u, lambda), in increasing n.
    fn unstable_set(&mut self, problem: &ShellProblem, u: &[f64], lambda: f64) -> Vec<usize> {
        let flags = self.each_harmonic(problem, u, lambda, |_, f, _| {
            f.factor().is_err() || f.negative_pivots() > 0
        });
        self.harmonics
            .iter()
            .zip(flags)
            .filter(|(_, unstable)| *unstable)
            .map(|(h, _)| h.n)
            .collect()
    }

    /// Assembles and loads every K_n at the state (u, lambda) and applies `f` to each
    /// harmonic, its (loaded, unfactorised) LDL^T and its stream, in parallel.
    fn each_harmonic<T: Send>(
        &mut self,
        problem: &ShellProblem,
        u: &[f64],
        lambda: f64,
        f: impl Fn(&Harmonic, &mut SkylineLdlt, &[f64]) -> T + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        let m = &problem.model;
        let (kappa, loads) = problem.loads_at(lambda);
        m.state_moments_into(u, kappa, &loads, &self.harmonics, &mut self.state);
        let state = &self.state;
        self.harmonics
            .par_iter()
            .zip(self.factors.par_iter_mut())
            .zip(self.values.par_iter_mut())
            .map(|((h, ldlt), v)| {
                m.harmonic_tangent_from(h, state, v);
                ldlt.load(v);
                f(h, ldlt, v)
            })
            .collect()
    }
}

/// What the path scan needs of a model's harmonic check: the harmonics unstable at a
/// state, and a signed margin (the smallest lowest eigenvalue, negative when a harmonic is
/// unstable) with the first unstable harmonic; restricted to some harmonics for the
/// bracket. The shell's [`HarmonicCheck`] and the solid's [`SolidHarmonicCheck`].
pub trait SymmetryCheck: Sized {
    type Problem: crate::continuation::Equilibrium;
    fn restricted(&self, problem: &Self::Problem, ns: Vec<usize>) -> Self;
    fn unstable_at(&mut self, problem: &Self::Problem, u: &[f64], lambda: f64) -> Vec<usize>;
    fn margin_at(
        &mut self,
        problem: &Self::Problem,
        u: &[f64],
        lambda: f64,
    ) -> (f64, Option<usize>);
}

impl SymmetryCheck for HarmonicCheck {
    type Problem = ShellProblem;
    fn restricted(&self, problem: &ShellProblem, ns: Vec<usize>) -> Self {
        HarmonicCheck::of(problem, ns)
    }
    fn unstable_at(&mut self, problem: &ShellProblem, u: &[f64], lambda: f64) -> Vec<usize> {
        self.unstable_set(problem, u, lambda)
    }
    fn margin_at(
        &mut self,
        problem: &ShellProblem,
        u: &[f64],
        lambda: f64,
    ) -> (f64, Option<usize>) {
        self.margin(problem, u, lambda)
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
    first_bifurcation_among(problem, path, (2..=n_max.max(2)).collect(), settings)
}

/// As [`first_bifurcation`] over the harmonics `ns` only.
pub fn first_bifurcation_among(
    problem: &ShellProblem,
    path: &Path,
    ns: Vec<usize>,
    settings: &Settings,
) -> Option<Bifurcation> {
    let check = HarmonicCheck::of(problem, ns);
    scan_path(problem, check, path, settings)
}

/// The first loss of stability of `check`'s harmonics along `path` (up to its first fold,
/// or the whole path without one), located between the last stable and the first
/// unstable point.
pub fn scan_path<C: SymmetryCheck>(
    problem: &C::Problem,
    mut check: C,
    path: &Path,
    settings: &Settings,
) -> Option<Bifurcation> {
    // The points before the first fold and the fold itself (not the point past it, on the
    // branch beyond the snap, whose harmonics say nothing of the loading path's).
    let points = path.points_with_folds();
    let last = match path.first_fold() {
        None => points.len() - 1,
        Some(f) => points
            .iter()
            .position(|q| q.is_fold)
            .unwrap_or(f.after.saturating_sub(1)),
    }
    .min(points.len() - 1);
    let mut prev = 0;
    for i in 0..=last {
        let q = &points[i];
        // Every unstable harmonic at once (the bracket below needs them all).
        let ns = check.unstable_at(problem, &q.u, q.lambda);
        let Some(&n) = ns.first() else {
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
        // Bisection on the inertia between the last stable point and this one, over the
        // harmonics unstable at this point (one that is stable at both ends but not in
        // between would take two crossings within one step).
        let mut check = check.restricted(problem, ns);
        let (a, b) = (&points[prev], &points[i]);
        // Illinois regula falsi on the smallest signed lowest eigenvalue g(t) along the
        // corrector's path between a (t = 0, stable) and b (t = 1, unstable); the bracket
        // is kept by the inertia, so the signs are exact and only the rate uses g's value.
        let (g_a, _) = check.margin_at(problem, &a.u, a.lambda);
        let (g_b, _) = check.margin_at(problem, &b.u, b.lambda);
        let mut bracket = Illinois::new((0.0, g_a), (1.0, g_b));
        let mut n_found = n;
        let mut value = b.lambda;
        let mut state = b.u.clone();
        let mut chord = Chord::new(problem, a, b);
        let mut t_prev = f64::NAN;
        for _ in 0..MAX_LOCATION_ITERATIONS {
            let t = bracket.next();
            let Some((u, l)) = chord.as_mut().and_then(|c| c.point(problem, t, settings)) else {
                break;
            };
            let (g, unstable) = check.margin_at(problem, &u, l);
            bracket.update(t, g, unstable.is_none());
            // Regula falsi converges superlinearly: a step below the tolerance leaves an
            // error far below it, on either side of the crossing.
            let converged = (t - t_prev).abs() < LOCATION_TOLERANCE;
            if let Some(k) = unstable {
                n_found = k;
            }
            if unstable.is_some() || converged {
                value = l;
                state = u;
            }
            if converged || bracket.width() < 1e-10 {
                break;
            }
            t_prev = t;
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

/// The solid's harmonic check (solid2d::harmonic): K_n for each n of the check, its
/// pattern's symbolic factorisation built once; a harmonic is unstable where K_n has
/// more negative pivots than at the stress-free state (the mixed form's pressure block
/// has its own, the same at every stable state). At each state K_n's three polynomial
/// coefficients are assembled once per set of axis conditions (one set for n >= 2) and
/// each harmonic only adds them and factors, the harmonics in parallel.
pub struct SolidHarmonicCheck {
    /// The operators, one per set of axis conditions among the harmonics.
    models: Vec<Arc<solid2d::harmonic::HarmonicModel>>,
    /// Per harmonic: n, the index of its operator, its factorisation, its baseline count.
    harmonics: Vec<(usize, usize, SkylineLdlt, usize)>,
}

impl SolidHarmonicCheck {
    /// The check of harmonics `ns` on the solid `problem`; Err where K_n cannot be built
    /// (boundary loads).
    pub fn of(
        problem: &crate::solid::SolidProblem,
        ns: Vec<usize>,
    ) -> Result<Self, solid2d::harmonic::HarmonicError> {
        let m = &problem.cap.model;
        let mut models: Vec<Arc<solid2d::harmonic::HarmonicModel>> = Vec::new();
        let mut harmonics = Vec::with_capacity(ns.len());
        for n in ns {
            let k = match models.iter().position(|h| h.covers(n)) {
                Some(k) => k,
                None => {
                    models.push(Arc::new(solid2d::harmonic::HarmonicModel::new(m, n)?));
                    models.len() - 1
                }
            };
            let h = &models[k];
            harmonics.push((n, k, SkylineLdlt::from_pattern(h.ndof(), h.pattern()), 0));
        }
        let mut check = SolidHarmonicCheck { models, harmonics };
        let u0 = m.reference_state();
        let coefficients = check.coefficients(problem, &u0, 0.0)?;
        for (n, k, f, baseline) in &mut check.harmonics {
            f.load(&coefficients[*k].at(*n));
            *baseline = match f.factor() {
                Ok(()) => f.negative_pivots(),
                Err(_) => check.models[*k].n_pressure(),
            };
        }
        Ok(check)
    }

    /// K_n's coefficients of each operator at the state (u, lambda).
    fn coefficients(
        &self,
        problem: &crate::solid::SolidProblem,
        u: &[f64],
        lambda: f64,
    ) -> Result<Vec<solid2d::harmonic::KnCoefficients>, solid2d::harmonic::HarmonicError> {
        let m = &problem.cap.model;
        self.models
            .iter()
            .map(|h| h.coefficients(m, u, lambda))
            .collect()
    }

    /// Per harmonic: (n, lowest eigenvalue nearest zero, NaN if unknown; unstable).
    fn each(
        &mut self,
        problem: &crate::solid::SolidProblem,
        u: &[f64],
        lambda: f64,
        with_eigenvalue: bool,
    ) -> Vec<(usize, f64, bool)> {
        use rayon::prelude::*;
        let Ok(coefficients) = self.coefficients(problem, u, lambda) else {
            return self
                .harmonics
                .iter()
                .map(|h| (h.0, f64::NAN, true))
                .collect();
        };
        let models = &self.models;
        self.harmonics
            .par_iter_mut()
            .map(|(n, k, f, baseline)| {
                let v = coefficients[*k].at(*n);
                f.load(&v);
                if f.factor().is_err() {
                    return (*n, f64::NAN, true);
                }
                let unstable = f.negative_pivots() > *baseline;
                if !with_eigenvalue {
                    return (*n, f64::NAN, unstable);
                }
                let h = &models[*k];
                let mu = inverse_iteration(f, h.ndof(), LOWEST_TOLERANCE, MAX_INVERSE_ITERATIONS)
                    .map(|ii| {
                        let mut kx = vec![0.0; h.ndof()];
                        crate::linalg::stream_matvec(h.pattern(), &v, &ii.vector, &mut kx);
                        ii.vector.iter().zip(&kx).map(|(a, b)| a * b).sum::<f64>()
                    })
                    .unwrap_or(f64::NAN);
                (*n, mu, unstable)
            })
            .collect()
    }

    /// Per harmonic n of the check, in order: the eigenvalue of K_n nearest zero at the
    /// state (u, lambda) (inverse iteration's Rayleigh quotient, in the model's unknowns;
    /// its sign is the inertia's once the pressure block's own negative pivots are
    /// discounted, NaN where it did not converge).
    pub fn lowest_eigenvalues(
        &mut self,
        problem: &crate::solid::SolidProblem,
        u: &[f64],
        lambda: f64,
    ) -> Vec<f64> {
        self.each(problem, u, lambda, true)
            .into_iter()
            .map(|(_, mu, unstable)| if unstable { -mu.abs() } else { mu.abs() })
            .collect()
    }

    /// The harmonics checked.
    pub fn harmonics(&self) -> Vec<usize> {
        self.harmonics.iter().map(|h| h.0).collect()
    }
}

/// The solid's bifurcation mode: the eigenvector of K_n's eigenvalue nearest zero at the
/// bifurcation state (inverse iteration converged to 1e-10 in direction; None when it
/// does not converge), as the amplitudes (a, b, c) at every mesh node (0 where held).
pub fn solid_bifurcation_mode(
    problem: &crate::solid::SolidProblem,
    b: &Bifurcation,
) -> Option<Vec<[f64; 3]>> {
    let m = &problem.cap.model;
    let h = solid2d::harmonic::HarmonicModel::new(m, b.n).ok()?;
    let mut f = SkylineLdlt::from_pattern(h.ndof(), h.pattern());
    f.load(&h.assemble(m, &b.state, b.value).ok()?);
    f.factor().ok()?;
    let ii = inverse_iteration(&f, h.ndof(), MODE_TOLERANCE, 10 * MAX_INVERSE_ITERATIONS)?;
    ii.converged.then(|| {
        (0..m.mesh.nodes.len())
            .map(|node| {
                std::array::from_fn(|c| h.slot(node, c).map_or(0.0, |(i, f)| f * ii.vector[i]))
            })
            .collect()
    })
}

impl SymmetryCheck for SolidHarmonicCheck {
    type Problem = crate::solid::SolidProblem;
    fn restricted(&self, _problem: &Self::Problem, ns: Vec<usize>) -> Self {
        SolidHarmonicCheck {
            models: self.models.clone(),
            harmonics: self
                .harmonics
                .iter()
                .filter(|h| ns.contains(&h.0))
                .cloned()
                .collect(),
        }
    }
    fn unstable_at(&mut self, problem: &Self::Problem, u: &[f64], lambda: f64) -> Vec<usize> {
        self.each(problem, u, lambda, false)
            .into_iter()
            .filter(|x| x.2)
            .map(|x| x.0)
            .collect()
    }
    fn margin_at(
        &mut self,
        problem: &Self::Problem,
        u: &[f64],
        lambda: f64,
    ) -> (f64, Option<usize>) {
        let all = self.each(problem, u, lambda, true);
        let first = all.iter().find(|x| x.2).map(|x| x.0);
        let g = all
            .iter()
            .map(|&(_, mu, unstable)| {
                let mu = if mu.is_nan() { 0.0 } else { mu.abs() };
                if unstable { -mu } else { mu }
            })
            .fold(f64::INFINITY, f64::min);
        (g, first)
    }
}

/// The bifurcation mode: the eigenvector of K_n's smallest eigenvalue at the bifurcation
/// state (inverse iteration in unit-free unknowns, converged to 1e-10 in direction; None
/// when it does not converge), as local element values
/// (a, a', b, b', c, c' at both ends) per element.
pub fn bifurcation_mode(problem: &ShellProblem, b: &Bifurcation) -> Option<Vec<Vec<f64>>> {
    let m = &problem.model;
    let h = m.harmonic(b.n);
    let (kappa, loads) = problem.loads_at(b.value);
    let vals = m
        .harmonic_tangents_with(std::slice::from_ref(&h), &b.state, kappa, &loads)
        .pop()?;
    let mut f = SkylineLdlt::from_pattern(h.ndof, &h.pattern);
    f.load(&vals);
    f.factor().ok()?;
    let ii = inverse_iteration(&f, h.ndof, MODE_TOLERANCE, 10 * MAX_INVERSE_ITERATIONS)?;
    ii.converged
        .then(|| h.local_values(&ii.vector, &m.interface_factors(&b.state)))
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
    check
        .lowest(problem, u, lambda)
        .into_iter()
        .map(|(mu, _)| mu)
        .collect()
}
