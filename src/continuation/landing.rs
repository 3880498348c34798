//! Where a system lands when it jumps at a fold (docs/MODEL.md §7.7): at a limit point of
//! the parameter the equilibrium it was on ends, and under a quasi-static rise of the
//! parameter it jumps, at the fold's parameter, to a stable equilibrium elsewhere. The
//! followed path finds that state itself: it runs on through the unstable branch and
//! regains stability; the landing is the first state past the fold, on a stable stretch
//! of the path, at the fold's parameter, interpolated between the two path points that
//! bracket the parameter and corrected by Newton's method at that parameter.

use super::corrector::solve_at;
use super::{Equilibrium, Fold, Path, Settings};

/// The landing of a fold: the state `u` at the fold's parameter `lambda`, on the stable
/// stretch that starts at path point `stretch_start`, bracketed by path points
/// `bracket - 1` and `bracket`.
#[derive(Clone, Debug)]
pub struct Landing {
    pub u: Vec<f64>,
    pub lambda: f64,
    pub stretch_start: usize,
    pub bracket: usize,
}

/// Whether path point `i` is stable: no more negative pivots than at the path's start
/// (the start is a stable equilibrium; a mixed formulation's constraint unknowns add a
/// fixed count of their own).
pub fn is_stable(path: &Path, i: usize) -> bool {
    let start = path.points.first().map_or(0, |q| q.negative_pivots);
    path.points[i].negative_pivots <= start
}

/// The landing of `fold` on `path` (followed for `p` with `settings`): the first stable
/// stretch past the fold whose parameter range reaches the fold's, the state there
/// corrected at the fold's parameter. None when no later stable stretch reaches it (the
/// path ended first) or the correction does not converge.
pub fn landing<P: Equilibrium>(
    p: &P,
    path: &Path,
    fold: &Fold,
    settings: &Settings,
) -> Option<Landing> {
    let pts = &path.points;
    let lf = fold.lambda;
    // Past the fold the path is unstable (a fold the follower anticipated is itself a
    // path point, still counted stable): the landing is searched from there on.
    let unstable = (fold.after..pts.len()).find(|&i| !is_stable(path, i))?;
    let mut stretch_start = None;
    for i in unstable..pts.len() {
        if !is_stable(path, i) {
            stretch_start = None;
            continue;
        }
        let start = *stretch_start.get_or_insert(i);
        // A bracket inside the stretch: [i - 1, i] with the fold's parameter between.
        if i > start && (pts[i - 1].lambda - lf) * (pts[i].lambda - lf) <= 0.0 {
            let (a, b) = (&pts[i - 1], &pts[i]);
            let t = (lf - a.lambda) / (b.lambda - a.lambda);
            let guess: Vec<f64> = a.u.iter().zip(&b.u).map(|(x, y)| x + t * (y - x)).collect();
            let u = solve_at(p, &guess, lf, settings)?;
            return Some(Landing {
                u,
                lambda: lf,
                stretch_start: start,
                bracket: i,
            });
        }
        // A stretch's first point lands only when it is at the fold's parameter itself.
        if i == start && pts[i].lambda == lf {
            return Some(Landing {
                u: pts[i].u.clone(),
                lambda: lf,
                stretch_start: start,
                bracket: i,
            });
        }
    }
    None
}
