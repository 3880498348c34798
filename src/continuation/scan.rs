//! The first loss of stability of a family of operators along a followed path: at every
//! point up to the path's first fold (the whole path without one) the family's operators
//! (indexed by a mode number n) are factorised; the first mode with more negative pivots
//! than at the start has lost stability. Between the last stable and the first unstable
//! point the loss is located on the corrector's path (not the step, [`Chord`]) by an
//! Illinois regula falsi on the smallest signed lowest eigenvalue of the modes unstable
//! there, the bracket kept by the inertia. Knows no model: a cap model's harmonic operators
//! K_n (docs/MODEL.md §5) are one such family.

use super::illinois::Illinois;
use super::{Chord, Path, Settings};

/// Iterations allowed to locate a crossing between two path points.
const MAX_LOCATION_ITERATIONS: usize = 60;

/// The location ends when successive estimates of the crossing differ by less than this
/// fraction of the bracketing step (the crossing's parameter is then within about 1e-8 of
/// the step's increment, far below a discretisation's error).
const LOCATION_TOLERANCE: f64 = 1e-7;

/// Inverse iteration for a family's eigenvalues: the largest number of iterations for a
/// lowest eigenvalue, and the direction tolerances for an eigenvalue (its Rayleigh quotient
/// is then accurate to about the square) and for a written mode.
pub const MAX_INVERSE_ITERATIONS: usize = 50;
pub const LOWEST_TOLERANCE: f64 = 1e-6;
pub const MODE_TOLERANCE: f64 = 1e-10;

/// The first loss of stability along a path, with the state where it was located.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeLoss {
    /// The path parameter there.
    pub value: f64,
    /// The mode that goes unstable first.
    pub n: usize,
    /// Whether it comes before the path's first fold.
    pub before_fold: bool,
    /// The path's state there (the first unstable point of the location).
    pub state: Vec<f64>,
}

/// What the scan needs of a family of operators indexed by a mode number n (a model's
/// harmonic operators K_n): the modes unstable at a state, and a signed margin (the
/// smallest lowest eigenvalue, negative when a mode is unstable) with the first unstable
/// mode; restricted to some modes for the bracket.
pub trait ModeCheck: Sized {
    type Problem: super::Equilibrium;
    fn restricted(&self, problem: &Self::Problem, ns: Vec<usize>) -> Self;
    fn unstable_at(&mut self, problem: &Self::Problem, u: &[f64], lambda: f64) -> Vec<usize>;
    fn margin_at(
        &mut self,
        problem: &Self::Problem,
        u: &[f64],
        lambda: f64,
    ) -> (f64, Option<usize>);
}

/// The first loss of stability of `check`'s harmonics along `path` (up to its first fold,
/// or the whole path without one), located between the last stable and the first
/// unstable point.
pub fn scan_path<C: ModeCheck>(
    problem: &C::Problem,
    mut check: C,
    path: &Path,
    settings: &Settings,
) -> Option<ModeLoss> {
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
            return Some(ModeLoss {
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
        return Some(ModeLoss {
            value,
            n: n_found,
            before_fold: fold.is_none_or(|k| value < k),
            state,
        });
    }
    None
}
