//! The solid's symmetry check (docs/MODEL.md §5): the harmonic operators K_n of
//! solid2d::harmonic at the path's states, as a [`ModeCheck`] for the path scan
//! ([`crate::continuation::scan`]), and the bifurcation mode.

use std::sync::Arc;

use super::SolidProblem;
use crate::continuation::scan::{
    LOWEST_TOLERANCE, MAX_INVERSE_ITERATIONS, MODE_TOLERANCE, ModeCheck, ModeLoss,
};
use crate::linalg::{SkylineLdlt, inverse_iteration};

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
        problem: &SolidProblem,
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
        problem: &SolidProblem,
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
        problem: &SolidProblem,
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
        problem: &SolidProblem,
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
pub fn solid_bifurcation_mode(problem: &SolidProblem, b: &ModeLoss) -> Option<Vec<[f64; 3]>> {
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

impl ModeCheck for SolidHarmonicCheck {
    type Problem = SolidProblem;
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
