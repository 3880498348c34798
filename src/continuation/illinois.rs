//! The Illinois variant of regula falsi (Dowell & Jarratt 1972) on a bracket [lo, hi] of a
//! sign change of g: the next trial is the zero of the secant through the ends, and when
//! one end is kept twice in a row its value is halved, so that both ends move and the
//! convergence is superlinear instead of the one-sided crawl of plain regula falsi.
//!
//! Which end a trial replaces is the caller's decision (`moves_lo`): it may come from the
//! sign of g itself or from an exact indicator such as the inertia of a matrix, with g
//! used only for the rate.

/// The last end that moved.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Moved {
    None,
    Lo,
    Hi,
}

/// A bracket of a sign change: (t, g(t)) at both ends.
#[derive(Clone, Copy, Debug)]
pub struct Illinois {
    pub lo: (f64, f64),
    pub hi: (f64, f64),
    last: Moved,
}

impl Illinois {
    pub fn new(lo: (f64, f64), hi: (f64, f64)) -> Self {
        Illinois {
            lo,
            hi,
            last: Moved::None,
        }
    }

    /// The next trial: the secant's zero t = (t_lo g_hi - t_hi g_lo) / (g_hi - g_lo), or
    /// the midpoint where that is not strictly inside the bracket (equal or non-finite
    /// values).
    pub fn next(&self) -> f64 {
        let ((a, ga), (b, gb)) = (self.lo, self.hi);
        let t = (a * gb - b * ga) / (gb - ga);
        let (min, max) = (a.min(b), a.max(b));
        if t > min && t < max { t } else { 0.5 * (a + b) }
    }

    /// Records g(t) at a trial; `moves_lo` says that t is on lo's side of the root.
    pub fn update(&mut self, t: f64, g: f64, moves_lo: bool) {
        if moves_lo {
            self.lo = (t, g);
            if self.last == Moved::Lo {
                self.hi.1 *= 0.5;
            }
            self.last = Moved::Lo;
        } else {
            self.hi = (t, g);
            if self.last == Moved::Hi {
                self.lo.1 *= 0.5;
            }
            self.last = Moved::Hi;
        }
    }

    /// |t_hi - t_lo|.
    pub fn width(&self) -> f64 {
        (self.hi.0 - self.lo.0).abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A root of a strongly convex function, where plain regula falsi keeps one end for
    /// ever: Illinois brackets it to round-off in a few tens of evaluations.
    #[test]
    fn converges_superlinearly_where_regula_falsi_crawls() {
        let g = |t: f64| t.powi(8) - 0.5;
        let root = 0.5f64.powf(1.0 / 8.0);
        let mut b = Illinois::new((0.0, g(0.0)), (1.0, g(1.0)));
        let mut n = 0;
        while b.width() > 1e-14 && n < 100 {
            let t = b.next();
            let v = g(t);
            b.update(t, v, v < 0.0);
            n += 1;
        }
        assert!(n < 30, "{n} evaluations");
        assert!((b.lo.0 - root).abs() < 1e-13 && (b.hi.0 - root).abs() < 1e-13);
    }
}
