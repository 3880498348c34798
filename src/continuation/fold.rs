//! Exact location of a fold by the minimally augmented system (Govaerts 2000, ch. 4).
//!
//! With a border vector b (an approximation of the null vector; here the weighted path
//! tangent), the bordered matrix
//!
//! ```text
//! M(u, lambda) = [ K   b ]        M [v; g] = [0; 1]                              (5)
//!                [ b^T 0 ]
//! ```
//!
//! is regular at a fold, and g(u, lambda) = 0 exactly where K is singular (v is then its
//! null vector). The fold is the regular solution of the n + 1 equations
//!
//! ```text
//! R(u, lambda) = 0,   g(u, lambda) = 0,                                           (6)
//! ```
//!
//! solved by Newton with the Jacobian [K R_lambda; g_u^T g_lambda]. For a symmetric K the
//! left and right null vectors coincide, and
//!
//! ```text
//! g_u      = -v^T (dK/du) v      = -d/de [K(u + e v) v]  at e = 0                 (7)
//! g_lambda = -v^T (dK/dlambda) v = -v . d/de [R_lambda(u + e v)]                  (8)
//! ```
//!
//! (mixed derivatives commute), taken here by central differences of the model's exact
//! tangent and R_lambda: only the Newton matrix is approximate, not the equations (6), so
//! the located lambda is exact to the Newton tolerance.

use super::{Equilibrium, Fold, PathPoint, Settings, Workspace};
use crate::linalg::stream_matvec;

/// The augmented Newton iteration ends after a scaled correction below this: with
/// quadratic convergence the remaining error is of order its square, below round-off.
/// (The correction itself cannot go much lower: its round-off floor is 1e-11 to 1e-10.)
const FOLD_STEP_TOLERANCE: f64 = 1e-8;
const MAX_ITERATIONS: usize = 30;

/// A converged solution of the augmented system (6).
pub(crate) struct Augmented {
    pub u: Vec<f64>,
    pub lambda: f64,
    pub null_vector: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

/// Newton on (6) from (u0, lambda0) with the initial border `t_u` (a path tangent's u part).
pub(crate) fn solve_augmented<P: Equilibrium>(
    p: &P,
    ws: &mut Workspace,
    u0: &[f64],
    lambda0: f64,
    t_u: &[f64],
    settings: &Settings,
) -> Option<Augmented> {
    let n = p.dim();
    let mut u = u0.to_vec();
    let mut lambda = lambda0;
    let mut border: Vec<f64> = t_u.iter().zip(&ws.w).map(|(t, w)| t * w).collect();
    let pattern = p.tangent_pattern();
    let mut kp = vec![0.0; pattern.len()];
    let mut km = vec![0.0; pattern.len()];
    let mut rlp = vec![0.0; n];
    let mut rlm = vec![0.0; n];
    let mut mv_p = vec![0.0; n];
    let mut mv_m = vec![0.0; n];
    let zeros = vec![0.0; n];
    let mut last_step = f64::INFINITY;
    let mut null = vec![0.0; n];
    let mut g_scale: Option<f64> = None;
    let eps = 1e-6;
    for it in 0..MAX_ITERATIONS {
        let singular = ws.linearise(p, &u, lambda).is_err();
        let res = ws.residual_norm(p);
        if singular {
            // K exactly singular in floating point: we stand on the fold if the previous
            // Newton step was already small (quadratic convergence makes the next tiny).
            if res <= settings.residual_tolerance && last_step < 1e-3 {
                return Some(Augmented {
                    u,
                    lambda,
                    null_vector: null,
                    iterations: it,
                    residual: res,
                });
            }
            return None;
        }
        let (v, g) = ws.ldlt.solve_bordered(&border, &border, 0.0, &zeros, 1.0);
        log::debug!(
            "fold location: iteration {it} lambda {lambda:.15e} residual {res:e} g {g:e} step {last_step:e}"
        );
        let nv = ws.dot_u(&v, &v).sqrt();
        if !(nv.is_finite() && nv > 0.0) {
            return None;
        }
        let vh: Vec<f64> = v.iter().map(|x| x / nv).collect();
        null.clone_from(&vh);
        if res <= settings.residual_tolerance && last_step < FOLD_STEP_TOLERANCE {
            return Some(Augmented {
                u,
                lambda,
                null_vector: null,
                iterations: it,
                residual: res,
            });
        }
        // (7) and (8) by central differences along the unit null direction.
        let up: Vec<f64> = u.iter().zip(&vh).map(|(x, d)| x + eps * d).collect();
        let um: Vec<f64> = u.iter().zip(&vh).map(|(x, d)| x - eps * d).collect();
        p.evaluate(&up, lambda, None, Some(&mut kp), Some(&mut rlp));
        p.evaluate(&um, lambda, None, Some(&mut km), Some(&mut rlm));
        stream_matvec(pattern, &kp, &vh, &mut mv_p);
        stream_matvec(pattern, &km, &vh, &mut mv_m);
        let g_u: Vec<f64> = (0..n)
            .map(|i| -nv * nv * (mv_p[i] - mv_m[i]) / (2.0 * eps))
            .collect();
        let g_l: f64 = -nv
            * nv
            * (0..n)
                .map(|i| vh[i] * (rlp[i] - rlm[i]) / (2.0 * eps))
                .sum::<f64>();
        let rhs: Vec<f64> = ws.r.iter().map(|x| -x).collect();
        let rl = ws.rl.clone();
        let (du, dl) = ws.ldlt.solve_bordered(&rl, &g_u, g_l, &rhs, -g);
        if !dl.is_finite() {
            return None;
        }
        let g_scale = *g_scale.get_or_insert(g.abs().max(1e-300));
        let full = ws.norm(&du, dl);
        // Far from the fold the augmented Newton step can overshoot: backtrack on the
        // merit |R|^2 + (g/g_0)^2 while the steps are large (quadratic regime left alone).
        let mut alpha = 1.0;
        if full > 1e-3 {
            let merit0 = res * res + (g / g_scale).powi(2);
            let new_border: Vec<f64> = vh.iter().zip(&ws.w).map(|(x, w)| x * w).collect();
            for _ in 0..8 {
                let ut: Vec<f64> = u.iter().zip(&du).map(|(a, d)| a + alpha * d).collect();
                if let Some(mt) = merit(
                    p,
                    ws,
                    &ut,
                    lambda + alpha * dl,
                    &new_border,
                    g_scale,
                    &zeros,
                ) && mt < merit0
                {
                    break;
                }
                alpha *= 0.5;
            }
        }
        last_step = alpha * full;
        for i in 0..n {
            u[i] += alpha * du[i];
        }
        lambda += alpha * dl;
        border = vh.iter().zip(&ws.w).map(|(x, w)| x * w).collect();
        if last_step > 1.0 {
            return None;
        }
    }
    None
}

/// The merit |R|^2 + (g / g_scale)^2 of the augmented system (6) at (u, lambda).
fn merit<P: Equilibrium>(
    p: &P,
    ws: &mut Workspace,
    u: &[f64],
    lambda: f64,
    border: &[f64],
    g_scale: f64,
    zeros: &[f64],
) -> Option<f64> {
    ws.linearise(p, u, lambda).ok()?;
    let res = ws.residual_norm(p);
    let (_, g) = ws.ldlt.solve_bordered(border, border, 0.0, zeros, 1.0);
    let m = res * res + (g / g_scale).powi(2);
    m.is_finite().then_some(m)
}

/// Confirms a located fold by the tangent passing through singularity: the inertia of K
/// on either side of the fold along its null vector differs by exactly one (the
/// nondegeneracy condition v^T (dK/du)[v] v != 0 of a fold). Returns the two counts.
pub(crate) fn confirm<P: Equilibrium>(
    p: &P,
    ws: &mut Workspace,
    f: &Augmented,
) -> Option<(usize, usize)> {
    let delta = 1e-4;
    let mut counts = [0usize; 2];
    for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
        let u: Vec<f64> =
            f.u.iter()
                .zip(&f.null_vector)
                .map(|(x, v)| x + sign * delta * v)
                .collect();
        ws.linearise(p, &u, f.lambda).ok()?;
        counts[k] = ws.ldlt.negative_pivots();
    }
    (counts[0].abs_diff(counts[1]) == 1).then_some((counts[0], counts[1]))
}

/// Locates the fold between `a` and `b` (consecutive path points with opposite
/// d lambda / ds), starting from the one closer to it. `ws` is left linearised anywhere.
pub(crate) fn locate<P: Equilibrium>(
    p: &P,
    ws: &mut Workspace,
    a: &PathPoint,
    b: &PathPoint,
    ta: (&[f64], f64),
    tb: (&[f64], f64),
    settings: &Settings,
) -> Fold {
    let (start, t_start) = if a.dlambda_ds.abs() <= b.dlambda_ds.abs() {
        (a, ta)
    } else {
        (b, tb)
    };
    if let Some(f) = solve_augmented(p, ws, &start.u, start.lambda, t_start.0, settings)
        && inside_bracket(f.lambda, a, b)
    {
        return Fold {
            lambda: f.lambda,
            u: f.u,
            null_vector: f.null_vector,
            after: 0,
            located: true,
            iterations: f.iterations,
            residual: f.residual,
        };
    }
    // Fallback: narrow the bracket along the path itself, by the Illinois variant of
    // regula falsi on h(sigma) = d lambda/ds of the point corrected at distance sigma from
    // `a` along its tangent, then retry (6) from close by. Every evaluation is a regular
    // corrector solve, so this converges where (6) started too far away.
    let sigma_b = {
        let du: Vec<f64> = b.u.iter().zip(&a.u).map(|(x, y)| x - y).collect();
        ws.dot_u(ta.0, &du) + ta.1 * (b.lambda - a.lambda) * ws.wl
    };
    let mut bracket = super::illinois::Illinois::new((0.0, a.dlambda_ds), (sigma_b, b.dlambda_ds));
    let mut best: Option<(PathPoint, (Vec<f64>, f64))> = None;
    for _ in 0..60 {
        let sigma = bracket.next();
        let Some(c) = super::correct(p, ws, a, ta, sigma, settings) else {
            break;
        };
        let (tu, tl) = ws.tangent(Some(ta));
        let point = PathPoint {
            s: a.s + sigma,
            lambda: c.lambda,
            u: c.u,
            dlambda_ds: tl,
            negative_pivots: ws.ldlt.negative_pivots(),
            newton_iterations: c.iterations,
            is_fold: false,
        };
        bracket.update(sigma, tl, tl * bracket.lo.1 > 0.0);
        let done = tl.abs() < 1e-10 || bracket.width() < 1e-12;
        best = Some((point, (tu, tl)));
        if done {
            break;
        }
        if tl.abs() < 1e-3 {
            let (pt, t) = best.as_ref().unwrap();
            if let Some(f) = solve_augmented(p, ws, &pt.u, pt.lambda, &t.0, settings)
                && inside_bracket(f.lambda, a, b)
            {
                return Fold {
                    lambda: f.lambda,
                    u: f.u,
                    null_vector: f.null_vector,
                    after: 0,
                    located: true,
                    iterations: f.iterations,
                    residual: f.residual,
                };
            }
        }
    }
    match best {
        // kappa is stationary at the fold, so a zero of d lambda/ds to 1e-10 gives lambda
        // to the corrector's accuracy: the fold is located, by the path instead of (6).
        Some((pt, t)) if t.1.abs() < 1e-8 => Fold {
            lambda: pt.lambda,
            u: pt.u,
            null_vector: t.0,
            after: 0,
            located: true,
            iterations: MAX_ITERATIONS,
            residual: f64::NAN,
        },
        _ => {
            // Last resort, flagged as not located: the extremum of the cubic Hermite
            // interpolant of lambda(s) between a and b.
            let h = b.s - a.s;
            let cubic = |t: f64| {
                let (t2, t3) = (t * t, t * t * t);
                (2.0 * t3 - 3.0 * t2 + 1.0) * a.lambda
                    + (t3 - 2.0 * t2 + t) * h * a.dlambda_ds
                    + (-2.0 * t3 + 3.0 * t2) * b.lambda
                    + (t3 - t2) * h * b.dlambda_ds
            };
            let extremum = (0..=1000)
                .map(|k| cubic(k as f64 / 1000.0))
                .fold(f64::NEG_INFINITY, f64::max);
            let nearer = if a.dlambda_ds.abs() <= b.dlambda_ds.abs() {
                a
            } else {
                b
            };
            Fold {
                lambda: extremum,
                u: nearer.u.clone(),
                null_vector: Vec::new(),
                after: 0,
                located: false,
                iterations: MAX_ITERATIONS,
                residual: f64::NAN,
            }
        }
    }
}

/// A located maximum fold must not lie below the bracketing points (a minimum, above).
pub(crate) fn inside_bracket(lambda: f64, a: &PathPoint, b: &PathPoint) -> bool {
    let tol = 1e-9 * (a.lambda.abs() + b.lambda.abs()).max(1e-300);
    if a.dlambda_ds > 0.0 {
        lambda >= a.lambda.max(b.lambda) - tol
    } else {
        lambda <= a.lambda.min(b.lambda) + tol
    }
}
