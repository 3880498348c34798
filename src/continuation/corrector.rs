//! Newton on the corrector (3) from a predicted point, and Newton at a fixed parameter:
//! the two solves the follower, the fold location and the mode scan share.

use super::workspace::Workspace;
use super::{Equilibrium, PathPoint, Settings};

/// A corrected point (3) and its predictor (2).
pub(crate) struct Corrected {
    pub u: Vec<f64>,
    pub lambda: f64,
    pub iterations: usize,
    /// The iterations in full-Newton terms, for the step-size control: `iterations`, or
    /// half of them where the corrector kept a factorisation over its iterations
    /// (modified Newton converges linearly, each iteration a solve, not a factorisation).
    pub effort: usize,
    pub u_pred: Vec<f64>,
    pub lambda_pred: f64,
}

/// How long Newton on the corrector keeps going without converging quadratically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Patience {
    /// Give up once it twice fails to halve its correction: for the follower's steps,
    /// where a failure only halves the step.
    Step,
    /// Up to `max_newton` iterations: for the point a location needs (a chord's, a fold
    /// bracket's), where a failure ends the location.
    Location,
}

/// Predictor (2) from `from` along the unit tangent `(tu, tl)` by `ds`, then Newton on
/// (3) with block elimination on K. On success `ws` holds the factorisation of the last
/// Newton iterate (a correction below `step_tolerance` away from the point).
///
/// For a model that [`Equilibrium::reuses_factorisation`] the corrector is modified
/// Newton: it starts from the factorisation of `from` where the workspace has it (a step
/// from the previous point, kept by the last step) and keeps a factorisation while each
/// correction is under half the one before (linear convergence at a rate below 1/2, so
/// the last correction bounds the error), factorising afresh at the iterate where it is not; at convergence after a kept
/// iteration it factorises at the corrected point and takes one full Newton correction
/// from there (so the point is as exact as full Newton's), and the follower and the next
/// step use that factorisation, its tangent and inertia. Fold locations and chords use
/// the same correctors. The whole Jacobian (K, R_lambda) is frozen with the
/// factorisation, so K^-1 R_lambda is solved once per factorisation and each further
/// iteration costs an assembly and one solve instead of a factorisation.
pub(crate) fn correct<P: Equilibrium>(
    p: &P,
    ws: &mut Workspace,
    from: &PathPoint,
    (tu, tl): (&[f64], f64),
    ds: f64,
    settings: &Settings,
    patience: Patience,
) -> Option<Corrected> {
    let n = p.dim();
    let mut u: Vec<f64> = from.u.iter().zip(tu).map(|(a, t)| a + ds * t).collect();
    let mut lambda = from.lambda + ds * tl;
    let (up, lp) = (u.clone(), lambda);
    // Newton near a solution at least halves its correction at every iteration (it
    // converges quadratically); a step's corrector that twice fails to is wandering, and
    // is abandoned there rather than after `max_newton` iterations: on the 32k-unknown
    // Tri6 thick cap such correctors went on for 12 factorisations each, a fifth of the
    // path's (docs/VALIDATION.md). Corrections below the tolerance, at the residual's
    // round-off floor, are not counted.
    let mut previous_step = f64::INFINITY;
    let mut not_halving = 0;
    let reuse = p.reuses_factorisation();
    // Whether this iteration solves with a factorisation of an earlier point.
    let mut kept = reuse && ws.factorised_at(&from.u, from.lambda);
    let max_newton = if reuse {
        2 * settings.max_newton
    } else {
        settings.max_newton
    };
    // K^-1 R_lambda with the kept factorisation: the whole Jacobian (K, R_lambda) is
    // frozen with it, so this solve is done once per factorisation, not per iteration.
    let mut b_kept: Option<Vec<f64>> = None;
    for it in 0..max_newton {
        let kept_last = kept;
        if kept {
            ws.evaluate(p, &u, lambda);
        } else {
            ws.linearise(p, &u, lambda).ok()?;
            b_kept = None;
        }
        let res = ws.residual_norm(p);
        if !res.is_finite() {
            return None;
        }
        let (du, dl, b) = bordered_correction(ws, (tu, tl), (&u, lambda), (&up, lp), b_kept.take());
        if reuse {
            b_kept = Some(b);
        }
        let step = ws.norm(&du, dl);
        for i in 0..n {
            u[i] += du[i];
        }
        lambda += dl;
        log::trace!("corrector: iteration {it} step {step:.3e} residual {res:.3e}");
        if !step.is_finite() || step > 10.0 * ds.abs().max(0.1) {
            return None;
        }
        if kept {
            // A kept factorisation that no longer halves the correction is refreshed at
            // the next iterate (not counted as the corrector wandering).
            if step >= settings.step_tolerance && step > 0.5 * previous_step {
                kept = false;
            }
        } else {
            if patience == Patience::Step
                && step >= settings.step_tolerance
                && step > 0.5 * previous_step
            {
                not_halving += 1;
                if not_halving >= 2 {
                    return None;
                }
            }
            kept = reuse;
        }
        previous_step = step;
        // Quadratic convergence: after a correction of size `step` the error is of order
        // step^2, so a small correction ends the iteration without another evaluation.
        if step < settings.step_tolerance
            // The floor at the corrected u: it moved by less than the step tolerance.
            && ws.residual_converged(p, &u, settings.residual_tolerance)
        {
            if reuse && kept_last {
                // The factorisation at the corrected point (its tangent and inertia, and
                // the next step's start), and with it one full Newton correction: the
                // kept iterations converge linearly (the point within about the last
                // correction), this one quadratically, so the point is as exact as full
                // Newton's, its factorisation a correction away as there.
                ws.linearise(p, &u, lambda).ok()?;
                let (du, dl, _) = bordered_correction(ws, (tu, tl), (&u, lambda), (&up, lp), None);
                u.iter_mut().zip(&du).for_each(|(x, d)| *x += d);
                lambda += dl;
            }
            if reuse {
                ws.keep_point(&u, lambda);
            }
            return Some(Corrected {
                u,
                lambda,
                iterations: it + 1,
                effort: if reuse { (it + 2) / 2 } else { it + 1 },
                u_pred: up,
                lambda_pred: lp,
            });
        }
    }
    None
}

/// The Newton correction (du, dlambda) of the corrector (3) at (u, lambda) with the
/// residual, R_lambda and factorisation in `ws`, by block elimination on K:
/// du = a - dlambda b with K a = -R, K b = R_lambda, and dlambda from the arclength
/// equation <t, y - y_p>_W = 0 along the tangent (tu, tl) from the predictor (up, lp).
/// `b` is reused when given (a kept factorisation freezes R_lambda with K); returned for
/// the next iteration.
fn bordered_correction(
    ws: &mut Workspace,
    (tu, tl): (&[f64], f64),
    (u, lambda): (&[f64], f64),
    (up, lp): (&[f64], f64),
    b: Option<Vec<f64>>,
) -> (Vec<f64>, f64, Vec<f64>) {
    let du_pred: Vec<f64> = u.iter().zip(up).map(|(a, b)| a - b).collect();
    let c = ws.dot_u(tu, &du_pred) + tl * (lambda - lp) * ws.wl;
    let mut a: Vec<f64> = ws.r.iter().map(|v| -v).collect();
    ws.solve(&mut a);
    let b = b.unwrap_or_else(|| {
        let mut b = ws.rl.clone();
        ws.solve(&mut b);
        b
    });
    let dl = (-c - ws.dot_u(tu, &a)) / (tl * ws.wl - ws.dot_u(tu, &b));
    let du: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a - dl * b).collect();
    (du, dl, b)
}

/// The equilibrium at the fixed parameter `lambda` near `u0`, by Newton's method on
/// R(u, lambda) = 0 (load control: valid away from folds, where K is regular), converged
/// by the criteria of [`Settings`] with the force scale of a unit scaled parameter at
/// `u0`. None when Newton does not converge in `max_newton` (times 4) iterations or K is
/// singular.
pub fn solve_at<P: Equilibrium>(
    p: &P,
    u0: &[f64],
    lambda: f64,
    settings: &Settings,
) -> Option<Vec<f64>> {
    let mut ws = Workspace::new(p).ok()?;
    let mut u = u0.to_vec();
    ws.linearise(p, &u, lambda).ok()?;
    ws.set_force_scale(p);
    if !(ws.force_scale > 0.0 && ws.force_scale.is_finite()) {
        return None;
    }
    for _ in 0..4 * settings.max_newton {
        let mut du: Vec<f64> = ws.r.iter().map(|v| -v).collect();
        ws.solve(&mut du);
        u.iter_mut().zip(&du).for_each(|(a, b)| *a += b);
        ws.linearise(p, &u, lambda).ok()?;
        if ws.norm(&du, 0.0) < settings.step_tolerance
            && ws.residual_converged(p, &u, settings.residual_tolerance)
        {
            return Some(u);
        }
    }
    None
}

/// The path between two nearby path points `from` (t = 0) and `to` (t = 1): the point at
/// the fraction t of their chord is the corrector (3) on the hyperplane normal to the
/// chord there. One workspace (its symbolic factorisation) and one force scale serve
/// every point, and each corrector starts from the point already found nearest to t on
/// the same hyperplane family, so that a converging search costs one or two Newton
/// iterations per point.
pub struct Chord {
    ws: Workspace,
    tu: Vec<f64>,
    tl: f64,
    len: f64,
    /// The points found so far, with their t (from and to first).
    known: Vec<(f64, PathPoint)>,
}

impl Chord {
    /// The chord from `from` to `to`; None where the tangent cannot be built.
    pub fn new<P: Equilibrium>(p: &P, from: &PathPoint, to: &PathPoint) -> Option<Self> {
        let mut ws = Workspace::new(p).ok()?;
        ws.linearise(p, &from.u, from.lambda).ok()?;
        ws.set_force_scale(p);
        if ws.force_scale.is_nan() || ws.force_scale <= 0.0 {
            ws.force_scale = 1.0;
        }
        let du: Vec<f64> = to.u.iter().zip(&from.u).map(|(a, b)| a - b).collect();
        let dl = to.lambda - from.lambda;
        let len = ws.norm(&du, dl);
        let tu: Vec<f64> = du.iter().map(|x| x / len).collect();
        Some(Chord {
            ws,
            tu,
            tl: dl / len,
            len,
            known: vec![(0.0, from.clone()), (1.0, to.clone())],
        })
    }

    /// The equilibrium (u, lambda) at the fraction `t` of the chord; None where the
    /// corrector does not converge. Where it does not from the nearest point known, the
    /// point halfway there is found first (recursively, to an eighth of the distance): on
    /// a long chord of a curved path the hyperplane at t can meet the path far from the
    /// chord's point, and Newton from the chord's ends then wanders (a deep cap as a
    /// general body: the location ended at the first unstable point, 1 % beyond the
    /// loss).
    pub fn point<P: Equilibrium>(
        &mut self,
        p: &P,
        t: f64,
        settings: &Settings,
    ) -> Option<(Vec<f64>, f64)> {
        self.reach(p, t, settings, 3)
    }

    fn reach<P: Equilibrium>(
        &mut self,
        p: &P,
        t: f64,
        settings: &Settings,
        depth: usize,
    ) -> Option<(Vec<f64>, f64)> {
        if let Some(found) = self.corrected_from_nearest(p, t, settings) {
            return Some(found);
        }
        if depth == 0 {
            return None;
        }
        let tk = self.nearest(t)?.0;
        self.reach(p, 0.5 * (tk + t), settings, depth - 1)?;
        self.reach(p, t, settings, depth - 1)
    }

    /// The known point nearest to t, with its t.
    fn nearest(&self, t: f64) -> Option<&(f64, PathPoint)> {
        self.known
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
    }

    /// The corrector at t from the known point nearest to it.
    fn corrected_from_nearest<P: Equilibrium>(
        &mut self,
        p: &P,
        t: f64,
        settings: &Settings,
    ) -> Option<(Vec<f64>, f64)> {
        let (tk, start) = self.nearest(t)?;
        if self.len.is_nan() || self.len <= 0.0 || t == *tk {
            return Some((start.u.clone(), start.lambda));
        }
        let ds = (t - tk) * self.len;
        let start = start.clone();
        let c = correct(
            p,
            &mut self.ws,
            &start,
            (&self.tu, self.tl),
            ds,
            settings,
            Patience::Location,
        )?;
        let point = PathPoint {
            u: c.u.clone(),
            lambda: c.lambda,
            ..start
        };
        self.known.push((t, point));
        Some((c.u, c.lambda))
    }
}
