//! A preload ramp: the equilibrium at t = 1 of a path in a load factor t (lambda = t) from
//! the start state, from which a path in another parameter starts. Followed with the
//! caller's step limit, stopped at its first fold (a snap on the way: no equilibrium on the
//! first branch), then landed on t = 1 by Newton at fixed t.

use super::{Equilibrium, Settings, Termination};

/// Why a preload ramp gives no equilibrium at t = 1.
#[derive(Clone, Debug, PartialEq)]
pub enum PreloadError {
    /// The ramp has a fold before t = 1, at this t.
    FoldAt(f64),
    /// The ramp stopped before t = 1, at this t, for this reason.
    StoppedAt(f64, String),
    /// The ramp has no point at or below t = 1.
    NoPoint,
    /// Newton at t = 1 from the last point before it did not converge.
    Landing,
}

/// The state at t = 1 of `ramp`, followed with at most `max_steps` steps.
pub fn preload<E: Equilibrium>(ramp: &E, max_steps: usize) -> Result<Vec<f64>, PreloadError> {
    let settings = Settings {
        lambda_max: 1.0,
        lambda_min: -1.0,
        max_steps,
        stop_at_first_fold: true,
        ..Settings::default()
    };
    let path = super::follow(ramp, &settings, &mut |_| {});
    if let Some(f) = path.first_fold() {
        return Err(PreloadError::FoldAt(f.lambda));
    }
    let before = path
        .points
        .iter()
        .rev()
        .find(|q| q.lambda <= 1.0)
        .ok_or(PreloadError::NoPoint)?;
    if let Some(q) = path.points.last().filter(|q| q.lambda < 1.0) {
        return Err(PreloadError::StoppedAt(
            q.lambda,
            match &path.termination {
                Termination::Failed(why) => why.clone(),
                other => format!("{other:?}"),
            },
        ));
    }
    super::solve_at(ramp, &before.u, 1.0, &settings).ok_or(PreloadError::Landing)
}
