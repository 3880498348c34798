//! The shell's symmetry check (docs/MODEL.md §5): the harmonic operators K_n of
//! shell1d::fourier (n = 2..N) at the path's states, as a [`ModeCheck`] for the path scan
//! ([`crate::continuation::scan`]), the lowest eigenvalues for the path table, and the
//! bifurcation mode.

use std::sync::Arc;

use shell1d::fourier::Harmonic;

use super::ShellProblem;
use crate::continuation::scan::{
    LOWEST_TOLERANCE, MAX_INVERSE_ITERATIONS, MODE_TOLERANCE, ModeCheck, ModeLoss, scan_path,
};
use crate::continuation::{Path, Settings};
use crate::linalg::{SkylineLdlt, inverse_iteration};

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
        // Every harmonic n >= 3 has the n = 3 harmonic's dof map and pattern
        // (Harmonic::renamed): copied, not built again.
        let three = (n > 3)
            .then(|| self.entries.get(&model.harmonic_key(3)))
            .flatten()
            .and_then(|(h3, f3)| Some((Arc::new(h3.renamed(n)?), f3.clone())));
        let (h, f) = three.unwrap_or_else(|| {
            let h = Arc::new(model.harmonic(n));
            let f = SkylineLdlt::from_pattern(h.ndof, &h.pattern);
            (h, f)
        });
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

impl ModeCheck for HarmonicCheck {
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
) -> Option<ModeLoss> {
    first_bifurcation_among(problem, path, (2..=n_max.max(2)).collect(), settings)
}

/// As [`first_bifurcation`] over the harmonics `ns` only.
pub fn first_bifurcation_among(
    problem: &ShellProblem,
    path: &Path,
    ns: Vec<usize>,
    settings: &Settings,
) -> Option<ModeLoss> {
    let check = HarmonicCheck::of(problem, ns);
    scan_path(problem, check, path, settings)
}

/// The bifurcation mode: the eigenvector of K_n's smallest eigenvalue at the bifurcation
/// state (inverse iteration in unit-free unknowns, converged to 1e-10 in direction; None
/// when it does not converge), as local element values
/// (a, a', b, b', c, c' at both ends) per element.
pub fn bifurcation_mode(problem: &ShellProblem, b: &ModeLoss) -> Option<Vec<Vec<f64>>> {
    let (h, x) = bifurcation_mode_unknowns(problem, b)?;
    Some(h.local_values(&x, &problem.model.interface_factors(&b.state)))
}

/// As [`bifurcation_mode`], in the harmonic's own unknowns (with its dof map).
pub fn bifurcation_mode_unknowns(
    problem: &ShellProblem,
    b: &ModeLoss,
) -> Option<(Harmonic, Vec<f64>)> {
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
    ii.converged.then_some((h, ii.vector))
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
