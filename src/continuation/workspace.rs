//! The linear algebra of one path: the tangent's factorisation in a fixed pattern, the
//! weights of the scaled inner product (1), and the block elimination of the bordered
//! systems (3) and (4).

use super::{Equilibrium, Timings};
use crate::linalg::{LinalgError, SymmetricSolver};

/// The residual's round-off, measured against its single-rounding estimate
/// [`Workspace::residual_floor`]: 0.2 to 0.6 of it on the thin caps where it matters; each
/// element force carries a few roundings, hence the margin.
pub(crate) const ROUNDOFF_FACTOR: f64 = 4.0;

/// Scratch space and the factorisation, sized once per model.
pub(crate) struct Workspace {
    pub ldlt: Box<dyn SymmetricSolver>,
    pub k: Vec<f64>,
    pub r: Vec<f64>,
    pub rl: Vec<f64>,
    pub w: Vec<f64>,
    pub wl: f64,
    pub force_scale: f64,
    pub timings: Timings,
    pub factorisations: usize,
    /// The corrected point whose step may start from the factorisation (taken there, or
    /// one final Newton correction away: [`Workspace::keep_point`]); cleared by every
    /// linearisation.
    kept_at: Option<(Vec<f64>, f64)>,
}

impl Workspace {
    pub fn new<P: Equilibrium>(p: &P) -> Result<Self, LinalgError> {
        let n = p.dim();
        let w = p
            .unknown_scales()
            .iter()
            .map(|c| 1.0 / (n as f64 * c * c))
            .collect();
        let cl = p.lambda_scale();
        Ok(Workspace {
            ldlt: p.solver()?,
            k: vec![0.0; p.tangent_pattern().len()],
            r: vec![0.0; n],
            rl: vec![0.0; n],
            w,
            wl: 1.0 / (cl * cl),
            force_scale: 1.0,
            timings: Timings::default(),
            factorisations: 0,
            kept_at: None,
        })
    }

    /// Residual, R_lambda and factorised tangent at (u, lambda).
    pub fn linearise<P: Equilibrium>(
        &mut self,
        p: &P,
        u: &[f64],
        lambda: f64,
    ) -> Result<(), LinalgError> {
        let t0 = std::time::Instant::now();
        p.evaluate(
            u,
            lambda,
            Some(&mut self.r),
            Some(&mut self.k),
            Some(&mut self.rl),
        );
        let t1 = std::time::Instant::now();
        self.kept_at = None;
        self.ldlt.load(&self.k);
        let res = self.ldlt.factor();
        self.factorisations += 1;
        self.timings.assembly += (t1 - t0).as_secs_f64();
        self.timings.factorisation += t1.elapsed().as_secs_f64();
        res
    }

    /// Residual and R_lambda at (u, lambda), the factorisation left as it is.
    pub fn evaluate<P: Equilibrium>(&mut self, p: &P, u: &[f64], lambda: f64) {
        let t0 = std::time::Instant::now();
        p.evaluate(u, lambda, Some(&mut self.r), None, Some(&mut self.rl));
        self.timings.assembly += t0.elapsed().as_secs_f64();
    }

    /// Records that the factorisation (just taken) is at (u, lambda).
    pub fn keep_point(&mut self, u: &[f64], lambda: f64) {
        self.kept_at = Some((u.to_vec(), lambda));
    }

    /// Whether the factorisation is at (u, lambda), as recorded by
    /// [`Workspace::keep_point`] and not linearised since.
    pub fn factorised_at(&self, u: &[f64], lambda: f64) -> bool {
        self.kept_at
            .as_ref()
            .is_some_and(|(v, l)| *l == lambda && v.as_slice() == u)
    }

    /// The force of a unit scaled parameter at the point last linearised,
    /// max_i |R_lambda,i c_i| c_lambda: the scale of the residual criterion.
    pub fn set_force_scale<P: Equilibrium>(&mut self, p: &P) {
        let own = scaled_max(&self.rl, p.unknown_scales()) * p.lambda_scale();
        // A model whose parameter does not load it (own = 0) stays unloaded: the floor
        // only lifts a force that exists.
        self.force_scale = if own > 0.0 {
            own.max(p.force_scale_floor())
        } else {
            own
        };
    }

    /// The residual's round-off floor at `u`, scaled as [`Workspace::residual_norm`]:
    /// max_i c_i eps sum_j |K_ij| |u_j| / force_scale, with |K_ij| each element's own
    /// contribution (the stream's entries before they are summed). The internal forces are
    /// sums of terms of that size that cancel (membrane forces against positions of order
    /// R: the strain (|x'|^2 / |X'|^2 - 1) / 2 keeps only eps of each), so no residual
    /// below it can be told from zero.
    pub fn residual_floor<P: Equilibrium>(&self, p: &P, u: &[f64]) -> f64 {
        let mut terms = vec![0.0; u.len()];
        for (&(i, j), k) in p.tangent_pattern().iter().zip(&self.k) {
            terms[i] += k.abs() * u[j].abs();
            if i != j {
                terms[j] += k.abs() * u[i].abs();
            }
        }
        terms
            .iter()
            .zip(p.unknown_scales())
            .map(|(t, c)| t * c)
            .fold(0.0, f64::max)
            * f64::EPSILON
            / self.force_scale
    }

    /// Whether the residual at `u` (last linearised) meets `tolerance`, or lies within
    /// [`ROUNDOFF_FACTOR`] times its round-off floor ([`Workspace::residual_floor`]):
    /// on fine meshes of thin caps the floor exceeds the tolerance (R/h = 1000 at 320
    /// elements: 0.25 of the force scale, the residuals 0.04 to 0.1 with corrections of
    /// 1e-12), and no Newton iteration can reach below it.
    pub fn residual_converged<P: Equilibrium>(&self, p: &P, u: &[f64], tolerance: f64) -> bool {
        let res = self.residual_norm(p);
        res < tolerance || res < ROUNDOFF_FACTOR * self.residual_floor(p, u)
    }

    /// Scaled residual norm max_i |R_i c_i| / force_scale; NaN when any component is
    /// (an inverted element: `f64::max` alone would drop the NaN and report 0).
    pub fn residual_norm<P: Equilibrium>(&self, p: &P) -> f64 {
        self.r
            .iter()
            .zip(p.unknown_scales())
            .map(|(r, c)| (r * c).abs())
            .fold(0.0, |m: f64, x: f64| {
                if x.is_nan() || m.is_nan() {
                    f64::NAN
                } else {
                    m.max(x)
                }
            })
            / self.force_scale
    }

    pub fn solve(&mut self, b: &mut [f64]) {
        let t0 = std::time::Instant::now();
        self.ldlt.solve_in_place(b);
        self.timings.solves += t0.elapsed().as_secs_f64();
    }

    /// <a, b>_W of (1) on the u parts.
    pub fn dot_u(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.w)
            .map(|((x, y), w)| x * y * w)
            .sum()
    }

    pub fn norm(&self, du: &[f64], dl: f64) -> f64 {
        (self.dot_u(du, du) + dl * dl * self.wl).sqrt()
    }

    /// Unit tangent (4) at the point last linearised, oriented along `previous`.
    pub fn tangent(&mut self, previous: Option<(&[f64], f64)>) -> (Vec<f64>, f64) {
        let mut b = self.rl.clone();
        self.solve(&mut b);
        let mut tu: Vec<f64> = b.iter().map(|v| -v).collect();
        let mut tl = 1.0;
        let nrm = self.norm(&tu, tl);
        tu.iter_mut().for_each(|v| *v /= nrm);
        tl /= nrm;
        let sign = match previous {
            Some((pu, pl)) => self.dot_u(&tu, pu) + tl * pl * self.wl,
            None => tl,
        };
        if sign < 0.0 {
            tu.iter_mut().for_each(|v| *v = -*v);
            tl = -tl;
        }
        (tu, tl)
    }
}

/// max_i |v_i c_i|.
fn scaled_max(v: &[f64], scales: &[f64]) -> f64 {
    v.iter()
        .zip(scales)
        .map(|(r, c)| (r * c).abs())
        .fold(0.0, f64::max)
}

/// The force of a unit scaled parameter of `p` at its initial state, max_i |R_lambda,i c_i|
/// c_lambda (the force scale of the residual criterion), without setting up a solver.
pub fn unit_force<P: Equilibrium>(p: &P) -> f64 {
    let u0 = p.initial_state();
    let mut rl = vec![0.0; p.dim()];
    p.evaluate(&u0, 0.0, None, None, Some(&mut rl));
    scaled_max(&rl, p.unknown_scales()) * p.lambda_scale()
}
