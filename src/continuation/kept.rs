//! A problem whose correctors keep their factorisation (modified Newton, [`super::correct`])
//! whatever its size: the models choose it by size ([`Equilibrium::reuses_factorisation`]),
//! this wrapper forces it, to compare the two correctors on the same problem.

use super::{Equilibrium, Verdict};
use crate::linalg::{LinalgError, SymmetricSolver};

/// `P` as it is, except that its correctors keep their factorisation.
pub struct KeptFactorisation<P>(pub P);

impl<P: Equilibrium> Equilibrium for KeptFactorisation<P> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        self.0.tangent_pattern()
    }
    fn unknown_scales(&self) -> &[f64] {
        self.0.unknown_scales()
    }
    fn lambda_scale(&self) -> f64 {
        self.0.lambda_scale()
    }
    fn force_scale_floor(&self) -> f64 {
        self.0.force_scale_floor()
    }
    fn initial_state(&self) -> Vec<f64> {
        self.0.initial_state()
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    ) {
        self.0
            .evaluate(u, lambda, residual, tangent, residual_lambda)
    }
    fn check(&self, u: &[f64], lambda: f64) -> Verdict {
        self.0.check(u, lambda)
    }
    fn solver(&self) -> Result<Box<dyn SymmetricSolver>, LinalgError> {
        self.0.solver()
    }
    fn reuses_factorisation(&self) -> bool {
        true
    }
}
