//! Pseudo-arclength path following with fold detection and exact fold location, for any
//! model behind [`Equilibrium`].
//!
//! Why not load control: at a fold d kappa / ds = 0 and the tangent K = dR/du is singular,
//! so Newton at fixed kappa fails just where the answer is. Following the path by its
//! arclength s instead (Keller 1977) keeps the bordered system regular through the fold.
//!
//! With y = (u, lambda), the scaled inner product (the arclength metric)
//!
//! ```text
//! <a, b>_W = (1/n) sum_i a_i b_i / c_i^2 + a_lambda b_lambda / c_lambda^2       (1)
//! ```
//!
//! uses each unknown's characteristic size c_i (R for displacements, 1 for rotations) and
//! c_lambda (1/R for kappa), so steps are dimensionless and mesh independent. A step is
//!
//! ```text
//! predictor   y_p = y_k + ds t_k                                               (2)
//! corrector   R(u, lambda) = 0,   <t_k, y - y_p>_W = 0                          (3)
//! tangent     K t_u + R_lambda t_lambda = 0,  ||t||_W = 1,  <t, t_k>_W > 0       (4)
//! ```
//!
//! (3) is solved by Newton with block elimination on K; ds adapts to the Newton count.
//! A fold lies between two points where t_lambda changes sign (2 -> 4); it is confirmed when
//! the number of negative pivots of K changes by one there (the tangent passing through
//! singularity), and then located by the minimally augmented system ([`fold`]) so that the
//! fold value is exact to the discretisation, not to the step size. An inertia change
//! without a sign change of t_lambda is a bifurcation point, recorded as such.

mod corrector;
pub mod fold;
pub mod illinois;
pub mod kept;
pub mod landing;
pub mod preload;
#[cfg(test)]
mod samples;
pub mod scan;
mod workspace;

pub use corrector::{Chord, solve_at};
pub(crate) use corrector::{Patience, correct};
pub(crate) use workspace::Workspace;
pub use workspace::unit_force;

use crate::linalg::{LinalgError, SkylineLdlt, SymmetricSolver};

/// What a model gives the path follower: residual R(u, lambda), its symmetric tangent
/// K = dR/du as a stream over a fixed lower-triangle pattern, and R_lambda = dR/dlambda.
pub trait Equilibrium {
    /// Number of unknowns.
    fn dim(&self) -> usize;
    /// Lower-triangle positions (row >= col) of the tangent stream; duplicates summed.
    fn tangent_pattern(&self) -> &[(usize, usize)];
    /// Characteristic size of each unknown (c_i in (1)).
    fn unknown_scales(&self) -> &[f64];
    /// Characteristic size of the load parameter (c_lambda in (1)).
    fn lambda_scale(&self) -> f64;
    /// The least force scale the residual criterion measures against (see
    /// [`Settings::residual_tolerance`]): 0 by default, so the force of a unit scaled
    /// parameter. A preload ramp of tiny held loads takes the force scale of the path that
    /// follows it: its equilibrium need only be as exact as that path's, and against its
    /// own tiny force the round-off of the internal forces would never converge.
    fn force_scale_floor(&self) -> f64 {
        0.0
    }
    /// The equilibrium at lambda = 0 the path starts from.
    fn initial_state(&self) -> Vec<f64>;
    /// Residual, tangent stream and R_lambda at (u, lambda), each when asked.
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    );
    /// Whether the path may go on from this equilibrium.
    fn check(&self, u: &[f64], lambda: f64) -> Verdict;
    /// Whether a step's corrector keeps a factorisation over its iterations (modified
    /// Newton, [`correct`]): for a model whose factorisation costs far more than an
    /// assembly and a solve. By default: no (full Newton).
    fn reuses_factorisation(&self) -> bool {
        false
    }
    /// The factorisation of the tangent, its pattern fixed: by default the skyline in
    /// the pattern's own order (a model numbered along a strip, the shell).
    fn solver(&self) -> Result<Box<dyn SymmetricSolver>, LinalgError> {
        Ok(Box::new(SkylineLdlt::from_pattern(
            self.dim(),
            self.tangent_pattern(),
        )))
    }
}

/// A model's judgement of an equilibrium state.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Continue,
    /// The path has reached its end.
    Finished(String),
    /// A soft end the model defines (for a cap: everted past its mirrored shape): the end
    /// of the path, unless [`Settings::past_soft_end`] and no fold so far.
    SoftEnd(String),
    /// The state is unphysical (for the cap: self-contact); nothing from here is reported.
    Inadmissible(String),
}

/// Settings of the path follower (dimensionless arclength of (1)).
#[derive(Clone, Debug)]
pub struct Settings {
    pub ds_initial: f64,
    pub ds_min: f64,
    pub ds_max: f64,
    pub max_steps: usize,
    /// Newton converges when the scaled correction ||(du, dlambda)||_W of (1) falls below
    /// `step_tolerance` while the residual max_i |R_i c_i|, relative to the force of a unit
    /// scaled stimulus max_i |R_lambda,i c_i| c_lambda, is below `residual_tolerance`. The
    /// residual alone cannot be the criterion: membrane forces dwarf the stimulus' force in
    /// thin caps (by 12 R^2/h^2), so its round-off floor is 1e-9 to 1e-7 of that scale.
    pub step_tolerance: f64,
    pub residual_tolerance: f64,
    pub max_newton: usize,
    /// Newton iterations per step the step-size control aims at.
    pub target_newton: usize,
    /// The path stops when lambda leaves [lambda_min, lambda_max].
    pub lambda_min: f64,
    pub lambda_max: f64,
    /// Stop at the first fold once it is located (skips the inverted branch).
    pub stop_at_first_fold: bool,
    /// A path without a fold goes on past its soft end ([`Verdict::SoftEnd`]) to the end
    /// of its range (a model's auxiliary check may still see something further along); a
    /// limit point past the soft end then ends it ([`Termination::LimitPastSoftEnd`]).
    /// With a fold behind it, the soft end ends the path (but see
    /// [`Settings::regain_fold_parameter`]).
    pub past_soft_end: bool,
    /// A path with folds behind it goes on past its soft end until its parameter regains
    /// the largest value it had at a fold, so that the stable state it lands in at that
    /// value is on the path ([`landing`]); a limit point past the soft end still ends it.
    pub regain_fold_parameter: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            ds_initial: 0.05,
            ds_min: 1e-7,
            ds_max: 0.4,
            max_steps: 2000,
            step_tolerance: 1e-7,
            residual_tolerance: 1e-4,
            max_newton: 12,
            target_newton: 4,
            lambda_min: f64::NEG_INFINITY,
            lambda_max: f64::INFINITY,
            stop_at_first_fold: false,
            past_soft_end: false,
            regain_fold_parameter: false,
        }
    }
}

/// One converged point of the path.
#[derive(Clone, Debug)]
pub struct PathPoint {
    /// Arclength (1) from the start.
    pub s: f64,
    pub lambda: f64,
    pub u: Vec<f64>,
    /// lambda component of the unit tangent (4): d lambda / ds.
    pub dlambda_ds: f64,
    /// Negative pivots of K: 0 on a stable branch.
    pub negative_pivots: usize,
    pub newton_iterations: usize,
    /// This point is a located fold (d lambda / ds = 0 there).
    pub is_fold: bool,
}

/// A located fold.
#[derive(Clone, Debug)]
pub struct Fold {
    pub lambda: f64,
    pub u: Vec<f64>,
    /// Null vector of K at the fold (unit in (1)).
    pub null_vector: Vec<f64>,
    /// Index of the first path point at or after the fold.
    pub after: usize,
    /// Whether the augmented system converged; if not, lambda is the extremum of the
    /// cubic through the bracketing points, and `located` says so.
    pub located: bool,
    pub iterations: usize,
    /// Scaled residual at the located fold.
    pub residual: f64,
}

/// Why the path ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Termination {
    Finished(String),
    Inadmissible(String),
    LambdaRange,
    MaxSteps,
    StoppedAtFold,
    /// A limit point past the model's soft end ([`Settings::past_soft_end`]).
    LimitPastSoftEnd,
    /// The solve failed; the path holds what was computed before.
    Failed(String),
}

/// Timings of the path's parts (seconds).
#[derive(Clone, Debug, Default)]
pub struct Timings {
    pub assembly: f64,
    pub factorisation: f64,
    pub solves: f64,
    pub fold_location: f64,
    pub total: f64,
}

/// The computed path.
#[derive(Clone, Debug)]
pub struct Path {
    pub points: Vec<PathPoint>,
    pub folds: Vec<Fold>,
    /// Indices of points just after an inertia change that was not a fold.
    pub bifurcations: Vec<usize>,
    pub termination: Termination,
    pub timings: Timings,
    pub factorisations: usize,
    /// Steps rejected (no convergence, drift or turn too large, unconfirmed fold).
    pub rejected_steps: usize,
    /// A path followed past its soft end: the index of the first point past it, and the
    /// model's statement of it.
    pub soft_end: Option<(usize, String)>,
}

/// Largest turn of the unit tangent accepted in one step (rad).
pub const MAX_TURN: f64 = 0.35;

impl Path {
    /// The first fold, the snap-through point.
    pub fn first_fold(&self) -> Option<&Fold> {
        self.folds.first()
    }

    /// The arclength of the first fold (NaN without one): a located fold's place among the
    /// points ([`Path::points_with_folds`]), an anticipated fold's own point's, and for a
    /// fold left at its cubic estimate the midpoint of its two bracketing points. Every
    /// point before the fold has a smaller arclength, every point at or after it one at
    /// least as large.
    pub fn first_fold_arclength(&self) -> f64 {
        let Some(f) = self.first_fold() else {
            return f64::NAN;
        };
        if f.located
            && let Some(q) = self.points_with_folds().iter().find(|q| q.is_fold)
        {
            return q.s;
        }
        match (
            f.after.checked_sub(1).and_then(|i| self.points.get(i)),
            self.points.get(f.after),
        ) {
            (Some(a), Some(b)) => 0.5 * (a.s + b.s),
            (_, Some(b)) => b.s,
            (Some(a), None) => a.s,
            (None, None) => f64::NAN,
        }
    }

    /// The path's points with every located fold among them, in path order, so that
    /// `is_fold` marks each fold: a fold found by stepping across it lies between two
    /// corrected points and is inserted there, its arclength interpolated by its distance
    /// (in u and lambda) to the two; an anticipated fold already is a point. Folds whose
    /// augmented system did not converge (cubic estimates) are not inserted.
    pub fn points_with_folds(&self) -> Vec<PathPoint> {
        let dist = |u: &[f64], l: f64, q: &PathPoint| {
            let du: f64 = u.iter().zip(&q.u).map(|(a, b)| (a - b) * (a - b)).sum();
            (du + (l - q.lambda) * (l - q.lambda)).sqrt()
        };
        let mut out = Vec::with_capacity(self.points.len() + self.folds.len());
        let mut folds = self.folds.iter().peekable();
        for (i, q) in self.points.iter().enumerate() {
            while let Some(f) = folds.next_if(|f| f.after <= i) {
                let crossed = f.after == i && i > 0 && !q.is_fold && f.located;
                if crossed {
                    let prev = &self.points[i - 1];
                    let (a, b) = (dist(&f.u, f.lambda, prev), dist(&f.u, f.lambda, q));
                    let t = if a + b > 0.0 { a / (a + b) } else { 0.5 };
                    out.push(PathPoint {
                        s: prev.s + t * (q.s - prev.s),
                        lambda: f.lambda,
                        u: f.u.clone(),
                        dlambda_ds: 0.0,
                        negative_pivots: prev.negative_pivots,
                        newton_iterations: f.iterations,
                        is_fold: true,
                    });
                }
            }
            out.push(q.clone());
        }
        out
    }
}

/// Moves the path's last point, which stepped out of [lambda_min, lambda_max], back onto the
/// range's end it crossed: the equilibrium there by Newton's method at that parameter,
/// from the chord between the last two points, its arclength interpolated along the chord.
/// Left as it is when Newton does not converge there (a fold right at the end).
fn land_on_range_end<P: Equilibrium>(p: &P, path: &mut Path, settings: &Settings) {
    let n = path.points.len();
    if n < 2 {
        return;
    }
    let (a, b) = (&path.points[n - 2], &path.points[n - 1]);
    let end = if b.lambda > settings.lambda_max {
        settings.lambda_max
    } else {
        settings.lambda_min
    };
    if !end.is_finite() || b.lambda == a.lambda {
        return;
    }
    let t = (end - a.lambda) / (b.lambda - a.lambda);
    if !(0.0..=1.0).contains(&t) {
        return;
    }
    let guess: Vec<f64> = a.u.iter().zip(&b.u).map(|(x, y)| x + t * (y - x)).collect();
    if let Some(u) = solve_at(p, &guess, end, settings) {
        let s = a.s + t * (b.s - a.s);
        let last = &mut path.points[n - 1];
        last.u = u;
        last.lambda = end;
        last.s = s;
    }
}

/// Whether the path goes on past its soft end at parameter `lambda`: without a fold behind
/// it where [`Settings::past_soft_end`], and below the largest parameter of a fold behind
/// it where [`Settings::regain_fold_parameter`].
fn goes_past_soft_end(settings: &Settings, path: &Path, lambda: f64) -> bool {
    (settings.past_soft_end && path.folds.is_empty())
        || (settings.regain_fold_parameter && path.folds.iter().any(|f| lambda < f.lambda))
}

/// Follows the equilibrium path of `p` from (initial_state, 0); `progress` sees each point.
pub fn follow<P: Equilibrium>(
    p: &P,
    settings: &Settings,
    progress: &mut dyn FnMut(&PathPoint),
) -> Path {
    let start = std::time::Instant::now();
    let mut path = Path {
        points: Vec::new(),
        folds: Vec::new(),
        bifurcations: Vec::new(),
        termination: Termination::MaxSteps,
        timings: Timings::default(),
        factorisations: 0,
        rejected_steps: 0,
        soft_end: None,
    };
    let mut ws = match Workspace::new(p) {
        Ok(ws) => ws,
        Err(e) => {
            path.termination =
                Termination::Failed(format!("the linear solver could not be set up: {e}"));
            return path;
        }
    };
    let finish = |mut path: Path, ws: Workspace, t: Termination| {
        path.termination = t;
        path.timings = ws.timings.clone();
        path.timings.total = start.elapsed().as_secs_f64();
        path.factorisations = ws.factorisations;
        path
    };

    // The start: an equilibrium at lambda = 0, and the force scale of a unit stimulus.
    let u0 = p.initial_state();
    if let Err(e) = ws.linearise(p, &u0, 0.0) {
        return finish(
            path,
            ws,
            Termination::Failed(format!("singular tangent at the start: {e}")),
        );
    }
    ws.set_force_scale(p);
    if ws.force_scale.is_nan() || ws.force_scale <= 0.0 {
        return finish(
            path,
            ws,
            Termination::Failed("the load parameter does not load the model (R_lambda = 0)".into()),
        );
    }
    let r0 = ws.residual_norm(p);
    if !ws.residual_converged(p, &u0, 1e3 * settings.residual_tolerance) {
        return finish(
            path,
            ws,
            Termination::Failed(format!(
                "the initial state is not an equilibrium (scaled residual {r0:e})"
            )),
        );
    }
    let (mut tu, mut tl) = ws.tangent(None);
    path.points.push(PathPoint {
        s: 0.0,
        lambda: 0.0,
        u: u0,
        dlambda_ds: tl,
        negative_pivots: ws.ldlt.negative_pivots(),
        newton_iterations: 0,
        is_fold: false,
    });
    progress(&path.points[0]);
    let mut ds = settings.ds_initial;
    let mut retries_for_unconfirmed = 0;
    let mut anticipation_failed = false;

    for _step in 0..settings.max_steps {
        let prev = path.points.last().unwrap().clone();
        // Predictor (2) and corrector (3).
        let corrected = correct(p, &mut ws, &prev, (&tu, tl), ds, settings, Patience::Step);
        let converged = corrected.is_some();
        let (u, lambda, iterations, effort, up, lp) = match corrected {
            Some(c) => (
                c.u,
                c.lambda,
                c.iterations,
                c.effort,
                c.u_pred,
                c.lambda_pred,
            ),
            None => (Vec::new(), 0.0, 0, 0, Vec::new(), 0.0),
        };
        if !converged {
            log::debug!("path: ds {ds:.3e} no convergence");
            path.rejected_steps += 1;
            ds *= 0.5;
            if ds < settings.ds_min {
                let last = path.points.last().unwrap();
                let msg = format!(
                    "Newton failed to converge even with the smallest step (ds = {:.1e}) after lambda = {:.6e}",
                    settings.ds_min, last.lambda
                );
                return finish(path, ws, Termination::Failed(msg));
            }
            continue;
        }
        // Tangent (4) and inertia at the new point, from the last Newton factorisation: it
        // was taken a correction of less than `step_tolerance` away, so the tangent differs
        // by O(step_tolerance) and the inertia only within that distance of a singularity
        // (which the fold confirmation below then catches).
        let negative = ws.ldlt.negative_pivots();
        let (tu_new, tl_new) = ws.tangent(Some((&tu, tl)));
        // Guard against path jumping: the corrector must stay near the predictor and the
        // tangent must turn by less than MAX_TURN per step; otherwise the step may have
        // skipped a pair of folds (inertia 0 -> 1 -> 0 unseen) or landed on another branch.
        let drift = {
            let du: Vec<f64> = u.iter().zip(&up).map(|(a, b)| a - b).collect();
            ws.norm(&du, lambda - lp)
        };
        let turn = ws.dot_u(&tu_new, &tu) + tl_new * tl * ws.wl;
        log::debug!(
            "path: ds {ds:.3e} iterations {iterations} drift {drift:.3e} turn {:.3}",
            turn.min(1.0).acos()
        );
        // A large turn is expected across a confirmed fold (the tangent's lambda part
        // changes sign there), so it is accepted when exactly one eigenvalue crossed.
        let confirmed_fold = prev.dlambda_ds * tl_new < 0.0
            && (ws.ldlt.negative_pivots() as isize - prev.negative_pivots as isize).abs() == 1;
        let turned_too_far = turn < MAX_TURN.cos() && !(confirmed_fold && turn > 0.0);
        if (drift > 0.5 * ds || turned_too_far) && ds > settings.ds_min {
            path.rejected_steps += 1;
            ds *= 0.5;
            continue;
        }
        let fold_here = prev.dlambda_ds * tl_new < 0.0;
        let inertia_change = negative as isize - prev.negative_pivots as isize;
        if fold_here && inertia_change.unsigned_abs() != 1 && retries_for_unconfirmed < 4 {
            // A sign change of d lambda/ds without exactly one eigenvalue crossing: the step
            // may have jumped over more than one event; look again with a smaller step.
            retries_for_unconfirmed += 1;
            path.rejected_steps += 1;
            ds *= 0.25;
            continue;
        }
        if !fold_here && inertia_change != 0 && !prev.is_fold && retries_for_unconfirmed < 4 {
            // An eigenvalue crossing without a fold: a bifurcation point, or a step that
            // jumped across a fold onto another branch (seen on a deep thick clamped cap
            // under pressure, whose path has a near branch point beside its fold). Only a
            // crossing that persists as the step shrinks is a bifurcation.
            retries_for_unconfirmed += 1;
            path.rejected_steps += 1;
            ds *= 0.25;
            continue;
        }
        retries_for_unconfirmed = 0;
        match p.check(&u, lambda) {
            Verdict::Continue => {}
            Verdict::Finished(why) => {
                push_point(
                    &mut path, &prev, ds, lambda, u, tl_new, negative, iterations, progress,
                );
                return finish(path, ws, Termination::Finished(why));
            }
            Verdict::SoftEnd(why) if !goes_past_soft_end(settings, &path, lambda) => {
                push_point(
                    &mut path, &prev, ds, lambda, u, tl_new, negative, iterations, progress,
                );
                return finish(path, ws, Termination::Finished(why));
            }
            Verdict::SoftEnd(why) => {
                if path.soft_end.is_none() {
                    path.soft_end = Some((path.points.len(), why));
                }
            }
            Verdict::Inadmissible(why) => return finish(path, ws, Termination::Inadmissible(why)),
        }
        push_point(
            &mut path, &prev, ds, lambda, u, tl_new, negative, iterations, progress,
        );
        let idx = path.points.len() - 1;
        if fold_here && path.soft_end.is_some() {
            // A limit point past the soft end (for a cap: of the everted cap, past its
            // smooth eversion, not a snap-through: docs/MODEL.md §7.4); the path has shown
            // what it was followed on for, and ends here.
            return finish(path, ws, Termination::LimitPastSoftEnd);
        }
        if fold_here {
            let t0 = std::time::Instant::now();
            let f = fold::locate(
                p,
                &mut ws,
                &path.points[idx - 1],
                &path.points[idx],
                (&tu, tl),
                (&tu_new, tl_new),
                settings,
            );
            ws.timings.fold_location += t0.elapsed().as_secs_f64();
            path.folds.push(Fold { after: idx, ..f });
            if settings.stop_at_first_fold {
                return finish(path, ws, Termination::StoppedAtFold);
            }
        } else if inertia_change != 0 && !prev.is_fold {
            path.bifurcations.push(idx);
        }
        tu = tu_new;
        tl = tl_new;
        if !(lambda >= settings.lambda_min && lambda <= settings.lambda_max) {
            land_on_range_end(p, &mut path, settings);
            return finish(path, ws, Termination::LambdaRange);
        }
        let factor = (settings.target_newton as f64 / effort.max(1) as f64).clamp(0.5, 2.0);
        ds = (ds * factor).min(settings.ds_max);
        // Anticipate a fold: when d lambda/ds, extrapolated linearly in s, vanishes within
        // the next step, solve the augmented system from here rather than stepping through
        // the strongly curved stretch of path around the fold.
        // After an anticipation failed, the path steps across the fold instead (and the
        // bracket locates it): where (6) converges only very near the fold (the fine mixed
        // solid), retrying it at every point on the way costs more than stepping.
        if fold_here {
            anticipation_failed = false;
        }
        if !fold_here
            && !anticipation_failed
            && path.soft_end.is_none()
            && prev.dlambda_ds * tl > 0.0
            && tl.abs() < prev.dlambda_ds.abs()
        {
            let slope = (tl - prev.dlambda_ds) / (path.points[idx].s - prev.s);
            let ahead = -tl / slope;
            if ahead < 1.5 * ds {
                let t0 = std::time::Instant::now();
                let here = path.points[idx].clone();
                // Accepted only within 3 max(ahead, ds) of here (below), so the Newton
                // iteration is abandoned as soon as it leaves that distance.
                let radius = 3.0 * ahead.max(ds);
                let found =
                    fold::solve_augmented(p, &mut ws, &here.u, here.lambda, &tu, radius, settings)
                        .and_then(|f| {
                            let du: Vec<f64> =
                                f.u.iter().zip(&here.u).map(|(a, b)| a - b).collect();
                            let dist = ws.norm(&du, f.lambda - here.lambda);
                            let ahead_ok =
                                (f.lambda - here.lambda) * tl >= 0.0 && dist < 3.0 * ahead.max(ds);
                            (ahead_ok && fold::confirm(p, &mut ws, &f).is_some())
                                .then_some((f, dist))
                        });
                ws.timings.fold_location += t0.elapsed().as_secs_f64();
                anticipation_failed = found.is_none();
                if let Some((f, dist)) = found {
                    let mut v = f.null_vector.clone();
                    if ws.dot_u(&v, &tu) < 0.0 {
                        v.iter_mut().for_each(|x| *x = -*x);
                    }
                    path.points.push(PathPoint {
                        s: here.s + dist,
                        lambda: f.lambda,
                        u: f.u.clone(),
                        dlambda_ds: 0.0,
                        negative_pivots: here.negative_pivots,
                        newton_iterations: f.iterations,
                        is_fold: true,
                    });
                    progress(path.points.last().unwrap());
                    path.folds.push(Fold {
                        lambda: f.lambda,
                        u: f.u,
                        null_vector: v.clone(),
                        after: idx + 1,
                        located: true,
                        iterations: f.iterations,
                        residual: f.residual,
                    });
                    if settings.stop_at_first_fold {
                        return finish(path, ws, Termination::StoppedAtFold);
                    }
                    tu = v;
                    tl = 0.0;
                }
            }
        }
    }
    finish(path, ws, Termination::MaxSteps)
}

#[allow(clippy::too_many_arguments)]
fn push_point(
    path: &mut Path,
    prev: &PathPoint,
    ds: f64,
    lambda: f64,
    u: Vec<f64>,
    dlambda_ds: f64,
    negative_pivots: usize,
    newton_iterations: usize,
    progress: &mut dyn FnMut(&PathPoint),
) {
    path.points.push(PathPoint {
        s: prev.s + ds,
        lambda,
        u,
        dlambda_ds,
        negative_pivots,
        newton_iterations,
        is_fold: false,
    });
    progress(path.points.last().unwrap());
}
