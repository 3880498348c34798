//! Neo-Hookean material with multiplicative isotropic growth, in mixed (displacement /
//! pressure) form (docs/MODEL.md §4).
//!
//! With F = Fe Fg, Fg = g I, the stored energy per reference volume is J_g W(Fe),
//! J_g = g^3, W = mu/2 (I1 - 3 - 2 ln J) + lambda_L/2 (ln J)^2. The volumetric part is
//! replaced by its mixed (perturbed Lagrangian) form with an independent pressure-like
//! field p,
//!
//! ```text
//! Pi(F, p; g) = g^3 [ mu/2 (I1e - 3) - mu ln Je + p ln Je - p^2 / (2 lambda_L) ]     (1)
//! ```
//!
//! whose stationarity in p gives ln Je = p / lambda_L, recovering the compressible model,
//! while 1/lambda_L = 0 (nu = 1/2) enforces Je = 1 exactly: no locking, no special case.
//! Axisymmetric kinematics: q = (F_rR, F_rZ, F_zR, F_zZ, F_tt) with F_tt = r / R_ref, so
//! I1e = |q|^2 / g^2 and ln Je = ln(F_rR F_zZ - F_rZ F_zR) + ln F_tt - 3 ln g.
//! p is the Kirchhoff pressure of the elastic part (MPa): the Cauchy pressure is p / Je.
//!
//! Where lambda_L <= 0 (nu <= 0) the perturbed Lagrangian is singular (nu = 0) or no longer
//! a saddle point (nu < 0), and nothing locks: there the volumetric term stays in the
//! displacement and p is decoupled (its equation gives p = 0),
//!
//! ```text
//! Pi(F, p; g) = g^3 [ mu/2 (I1e - 3) - mu ln Je + lambda_L/2 (ln Je)^2 + p^2 / (2 mu) ]   (2)
//! ```
//!
//! so the unknowns, the pattern and the ordering are those of (1), and the tangent's
//! inertia along a path still changes only where the displacement block's does.

/// Lame parameters of one region (MPa); `inv_lambda` = 1/lambda_L (0 when incompressible),
/// `lambda` = lambda_L (infinite when incompressible).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NeoHookean {
    pub mu: f64,
    pub inv_lambda: f64,
    pub lambda: f64,
}

impl NeoHookean {
    /// From Young's modulus E (MPa) and Poisson's ratio nu in (-1, 1/2].
    pub fn from_young(e: f64, nu: f64) -> Self {
        let mu = e / (2.0 * (1.0 + nu));
        // lambda_L = E nu / ((1 + nu)(1 - 2 nu)), so 1/lambda_L = (1 + nu)(1 - 2 nu)/(E nu).
        let inv_lambda = if nu == 0.0 {
            f64::INFINITY
        } else {
            (1.0 + nu) * (1.0 - 2.0 * nu) / (e * nu)
        };
        let lambda = if nu == 0.5 {
            f64::INFINITY
        } else {
            e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
        };
        NeoHookean {
            mu,
            inv_lambda,
            lambda,
        }
    }

    /// Whether the mixed form (1) applies (lambda_L > 0); else (2).
    pub fn is_mixed(&self) -> bool {
        self.lambda > 0.0
    }
}

/// Value and derivatives of (1) with respect to q (5), p and g.
#[derive(Clone, Copy, Debug, Default)]
pub struct MixedDensity {
    pub w: f64,
    pub w_q: [f64; 5],
    pub w_p: f64,
    pub w_qq: [[f64; 5]; 5],
    pub w_qp: [f64; 5],
    pub w_pp: f64,
    /// d/dg of w_q and w_p (for d residual / d stimulus).
    pub w_qg: [f64; 5],
    pub w_pg: f64,
}

/// Evaluates (1) and its derivatives at kinematics q, pressure p and growth g > 0.
/// Returns None where the deformation is not orientation preserving (det <= 0).
pub fn mixed_density(m: &NeoHookean, q: &[f64; 5], p: f64, g: f64) -> Option<MixedDensity> {
    let [a, b, c, d, t] = *q;
    let det2 = a * d - b * c;
    if det2 <= 0.0 || t <= 0.0 {
        return None;
    }
    // L = ln det2 + ln t; its gradient and Hessian in q.
    let l = det2.ln() + t.ln();
    let cof = [d, -c, -b, a];
    let mut l_q = [0.0; 5];
    for i in 0..4 {
        l_q[i] = cof[i] / det2;
    }
    l_q[4] = 1.0 / t;
    let mut l_qq = [[0.0; 5]; 5];
    for i in 0..4 {
        for j in 0..4 {
            l_qq[i][j] = -cof[i] * cof[j] / (det2 * det2);
        }
    }
    // Second derivatives of det2: d2/(dF_rR dF_zZ) = 1, d2/(dF_rZ dF_zR) = -1.
    l_qq[0][3] += 1.0 / det2;
    l_qq[3][0] += 1.0 / det2;
    l_qq[1][2] -= 1.0 / det2;
    l_qq[2][1] -= 1.0 / det2;
    l_qq[4][4] = -1.0 / (t * t);
    let s: f64 = q.iter().map(|v| v * v).sum();
    let (g2, g3) = (g * g, g * g * g);
    let ln_je = l - 3.0 * g.ln();
    let mu = m.mu;
    if !m.is_mixed() {
        // (2): the volumetric part in the displacement, p decoupled.
        let lam = m.lambda;
        let c = lam * ln_je - mu;
        let mut out = MixedDensity {
            w: 0.5 * mu * (g * s - 3.0 * g3)
                + g3 * (-mu * ln_je + 0.5 * lam * ln_je * ln_je)
                + 0.5 * g3 * p * p / mu,
            w_p: g3 * p / mu,
            w_pp: g3 / mu,
            w_pg: 3.0 * g2 * p / mu,
            ..Default::default()
        };
        for i in 0..5 {
            out.w_q[i] = mu * g * q[i] + c * g3 * l_q[i];
            // d ln Je / dg = -3/g.
            out.w_qg[i] = mu * q[i] + 3.0 * g2 * (c - lam) * l_q[i];
            for j in 0..5 {
                out.w_qq[i][j] = c * g3 * l_qq[i][j]
                    + lam * g3 * l_q[i] * l_q[j]
                    + if i == j { mu * g } else { 0.0 };
            }
        }
        return Some(out);
    }
    let il = m.inv_lambda;
    let pm = p - mu;
    let mut out = MixedDensity {
        w: 0.5 * mu * (g * s - 3.0 * g3) + pm * g3 * ln_je - 0.5 * g3 * p * p * il,
        w_p: g3 * ln_je - g3 * p * il,
        w_pp: -g3 * il,
        w_pg: 3.0 * g2 * ln_je - 3.0 * g2 - 3.0 * g2 * p * il,
        ..Default::default()
    };
    for i in 0..5 {
        out.w_q[i] = mu * g * q[i] + pm * g3 * l_q[i];
        out.w_qp[i] = g3 * l_q[i];
        out.w_qg[i] = mu * q[i] + 3.0 * pm * g2 * l_q[i];
        for j in 0..5 {
            out.w_qq[i][j] = pm * g3 * l_qq[i][j] + if i == j { mu * g } else { 0.0 };
        }
    }
    Some(out)
}

/// The 3D density (1) or (2) at a full deformation gradient and its second derivatives,
/// for the non-axisymmetric second variation ([`crate::harmonic`]). F is stored row-major
/// in a cylindrical frame, k = 3 i + A with i the current (r, theta, z) and A the
/// reference (R, Theta, Z) component; the density only depends on |F|^2 and det F, so
/// the frame does not matter.
#[derive(Clone, Copy, Debug)]
pub struct Density3d {
    pub w: f64,
    /// d^2 w / dF_k dF_l.
    pub w_ff: [[f64; 9]; 9],
    /// d^2 w / dF_k dp.
    pub w_fp: [f64; 9],
    pub w_pp: f64,
}

/// The inverse of a 3 x 3 matrix (row-major) and its determinant.
fn inverse3(f: &[f64; 9]) -> ([f64; 9], f64) {
    let m = |i: usize, j: usize| f[3 * i + j];
    let det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    let mut inv = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            // inv[i][j] = cofactor[j][i] / det
            let (a0, a1) = ((j + 1) % 3, (j + 2) % 3);
            let (b0, b1) = ((i + 1) % 3, (i + 2) % 3);
            inv[3 * i + j] = (m(a0, b0) * m(a1, b1) - m(a0, b1) * m(a1, b0)) / det;
        }
    }
    (inv, det)
}

/// Evaluates (1) (or (2) where lambda_L <= 0) at the 3D deformation gradient `f`,
/// pressure p and growth g, with its Hessian in (F, p):
///
/// ```text
/// w    = mu/2 g |F|^2 - 3/2 mu g^3 + g^3 (p - mu) L - g^3 p^2 / (2 lambda_L),  L = ln det F - 3 ln g
/// w_FF = mu g d_ij d_AB - g^3 (p - mu) F^-1_Aj F^-1_Bi,   w_Fp = g^3 F^-T,   w_pp = -g^3 / lambda_L
/// ```
///
/// and for (2), with c = lambda_L L - mu: w_FF = mu g d d - g^3 c F^-1_Aj F^-1_Bi
/// + g^3 lambda_L F^-1_Ai F^-1_Bj, w_Fp = 0, w_pp = g^3 / mu. None where det F <= 0.
pub fn density_3d(m: &NeoHookean, f: &[f64; 9], p: f64, g: f64) -> Option<Density3d> {
    let (inv, det) = inverse3(f);
    if det <= 0.0 || !det.is_finite() {
        return None;
    }
    let (mu, g3) = (m.mu, g * g * g);
    let l = det.ln() - 3.0 * g.ln();
    let s: f64 = f.iter().map(|v| v * v).sum();
    // F^-1_Aj for k = 3 i + A, l = 3 j + B.
    let fi = |a: usize, i: usize| inv[3 * a + i];
    let (w, c, lam_term, w_pp, w_fp_factor) = if m.is_mixed() {
        (
            0.5 * mu * g * s - 1.5 * mu * g3 + g3 * (p - mu) * l - 0.5 * g3 * p * p * m.inv_lambda,
            p - mu,
            0.0,
            -g3 * m.inv_lambda,
            g3,
        )
    } else {
        let lam = m.lambda;
        (
            0.5 * mu * g * s - 1.5 * mu * g3
                + g3 * (-mu * l + 0.5 * lam * l * l)
                + 0.5 * g3 * p * p / mu,
            lam * l - mu,
            lam,
            g3 / mu,
            0.0,
        )
    };
    let mut out = Density3d {
        w,
        w_ff: [[0.0; 9]; 9],
        w_fp: [0.0; 9],
        w_pp,
    };
    for i in 0..3 {
        for a in 0..3 {
            let k = 3 * i + a;
            out.w_fp[k] = w_fp_factor * fi(a, i);
            for j in 0..3 {
                for b in 0..3 {
                    let kl = 3 * j + b;
                    let mut v = -g3 * c * fi(a, j) * fi(b, i) + g3 * lam_term * fi(a, i) * fi(b, j);
                    if i == j && a == b {
                        v += mu * g;
                    }
                    out.w_ff[k][kl] = v;
                }
            }
        }
    }
    Some(out)
}

/// Cauchy stress (MPa) in (rr, zz, rz, tt) of the compressible or mixed state: with
/// Fe = F/g, sigma = (mu (Fe Fe^T - I) + p I) / Je, the Kirchhoff stress over Je.
pub fn cauchy_stress(m: &NeoHookean, q: &[f64; 5], p: f64, g: f64) -> [f64; 4] {
    let [a, b, c, d, t] = q.map(|v| v / g);
    let je = (a * d - b * c) * t;
    // In (2) the Kirchhoff pressure is lambda_L ln Je, not the decoupled p.
    let p = if m.is_mixed() { p } else { m.lambda * je.ln() };
    let brr = a * a + b * b;
    let bzz = c * c + d * d;
    let brz = a * c + b * d;
    let btt = t * t;
    [
        (m.mu * (brr - 1.0) + p) / je,
        (m.mu * (bzz - 1.0) + p) / je,
        m.mu * brz / je,
        (m.mu * (btt - 1.0) + p) / je,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(m: &NeoHookean, q: &[f64; 5], p: f64, g: f64) -> f64 {
        mixed_density(m, q, p, g).unwrap().w
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for nu in [0.3, 0.5, 0.0, -0.3] {
            let m = NeoHookean::from_young(1.7, nu);
            let q = [1.1, 0.2, -0.15, 0.93, 1.05];
            let (p, g) = (0.37, 1.08);
            let d = mixed_density(&m, &q, p, g).unwrap();
            let e = 1e-6;
            for i in 0..5 {
                let mut qp = q;
                let mut qm = q;
                qp[i] += e;
                qm[i] -= e;
                let fd = (w(&m, &qp, p, g) - w(&m, &qm, p, g)) / (2.0 * e);
                assert!((fd - d.w_q[i]).abs() < 1e-8, "w_q[{i}]");
                let dp = mixed_density(&m, &qp, p, g).unwrap();
                let dm = mixed_density(&m, &qm, p, g).unwrap();
                for j in 0..5 {
                    let fd = (dp.w_q[j] - dm.w_q[j]) / (2.0 * e);
                    assert!((fd - d.w_qq[j][i]).abs() < 1e-7, "w_qq[{j}][{i}]");
                }
                assert!(((dp.w_p - dm.w_p) / (2.0 * e) - d.w_qp[i]).abs() < 1e-7);
            }
            let fd = (w(&m, &q, p + e, g) - w(&m, &q, p - e, g)) / (2.0 * e);
            assert!((fd - d.w_p).abs() < 1e-8);
            let (a, b) = (
                mixed_density(&m, &q, p + e, g).unwrap(),
                mixed_density(&m, &q, p - e, g).unwrap(),
            );
            assert!(((a.w_p - b.w_p) / (2.0 * e) - d.w_pp).abs() < 1e-7);
            let (a, b) = (
                mixed_density(&m, &q, p, g + e).unwrap(),
                mixed_density(&m, &q, p, g - e).unwrap(),
            );
            assert!(((a.w_p - b.w_p) / (2.0 * e) - d.w_pg).abs() < 1e-7);
            for i in 0..5 {
                assert!(((a.w_q[i] - b.w_q[i]) / (2.0 * e) - d.w_qg[i]).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn the_3d_density_is_the_axisymmetric_one_and_its_hessian_matches_differences() {
        for nu in [0.3, 0.5, 0.0, -0.3] {
            let m = NeoHookean::from_young(1.7, nu);
            let q = [1.1, 0.2, -0.15, 0.93, 1.05];
            let (p, g) = (0.37, 1.08);
            // The axisymmetric F in the cylindrical frame: rows (r, theta, z), columns
            // (R, Theta, Z).
            let f = [q[0], 0.0, q[1], 0.0, q[4], 0.0, q[2], 0.0, q[3]];
            let d3 = density_3d(&m, &f, p, g).unwrap();
            let d2 = mixed_density(&m, &q, p, g).unwrap();
            assert!((d3.w - d2.w).abs() < 1e-13, "nu {nu}");
            // The q-block of the 3D Hessian is the axisymmetric Hessian.
            let idx = [0, 2, 6, 8, 4];
            for i in 0..5 {
                assert!((d3.w_fp[idx[i]] - d2.w_qp[i]).abs() < 1e-13);
                for j in 0..5 {
                    assert!((d3.w_ff[idx[i]][idx[j]] - d2.w_qq[i][j]).abs() < 1e-12);
                }
            }
            // The full Hessian against second differences of w at a general F.
            let f = [1.1, 0.07, 0.2, -0.05, 1.04, 0.03, -0.15, 0.02, 0.93];
            let d = density_3d(&m, &f, p, g).unwrap();
            let w = |f: &[f64; 9], p: f64| density_3d(&m, f, p, g).unwrap().w;
            let e = 1e-4;
            for k in 0..9 {
                for l in 0..9 {
                    let at = |sk: f64, sl: f64| {
                        let mut x = f;
                        x[k] += sk * e;
                        x[l] += sl * e;
                        w(&x, p)
                    };
                    let fd = (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0))
                        / (4.0 * e * e);
                    assert!((fd - d.w_ff[k][l]).abs() < 1e-6, "nu {nu} w_ff[{k}][{l}]");
                }
                let mut xp = f;
                let mut xm = f;
                xp[k] += e;
                xm[k] -= e;
                let fd =
                    (w(&xp, p + e) - w(&xp, p - e) - w(&xm, p + e) + w(&xm, p - e)) / (4.0 * e * e);
                assert!((fd - d.w_fp[k]).abs() < 1e-6, "nu {nu} w_fp[{k}]");
            }
            let fd = (w(&f, p + e) - 2.0 * w(&f, p) + w(&f, p - e)) / (e * e);
            assert!((fd - d.w_pp).abs() < 1e-5, "nu {nu} w_pp");
        }
    }

    #[test]
    fn uniform_growth_is_stress_free_and_matches_the_compressible_energy() {
        let m = NeoHookean::from_young(2.0, 0.3);
        let g = 1.2;
        let q = [g, 0.0, 0.0, g, g];
        let d = mixed_density(&m, &q, 0.0, g).unwrap();
        assert!(d.w.abs() < 1e-14);
        assert!(d.w_q.iter().all(|v| v.abs() < 1e-14) && d.w_p.abs() < 1e-14);
        assert!(
            cauchy_stress(&m, &q, 0.0, g)
                .iter()
                .all(|v| v.abs() < 1e-14)
        );
        // At the stationary p = lambda ln Je the mixed density is the compressible one.
        let q = [1.1, 0.1, 0.0, 0.95, 1.02];
        let je = (q[0] * q[3] - q[1] * q[2]) * q[4];
        let lam = 1.0 / m.inv_lambda;
        let d = mixed_density(&m, &q, lam * je.ln(), 1.0).unwrap();
        let i1: f64 = q.iter().map(|v| v * v).sum();
        let w_c = 0.5 * m.mu * (i1 - 3.0 - 2.0 * je.ln()) + 0.5 * lam * je.ln().powi(2);
        assert!((d.w - w_c).abs() < 1e-13 && d.w_p.abs() < 1e-13);
        // nu <= 0, form (2): at p = 0 it is the compressible energy itself, with the
        // compressible stress (the Kirchhoff pressure lambda ln Je).
        for nu in [0.0, -0.3] {
            let m = NeoHookean::from_young(2.0, nu);
            assert!(!m.is_mixed());
            let d = mixed_density(&m, &q, 0.0, 1.0).unwrap();
            let w_c = 0.5 * m.mu * (i1 - 3.0 - 2.0 * je.ln()) + 0.5 * m.lambda * je.ln().powi(2);
            assert!(
                (d.w - w_c).abs() < 1e-13 && d.w_p.abs() < 1e-13,
                "nu = {nu}"
            );
            let sr = cauchy_stress(&m, &q, 0.0, 1.0);
            let brr = q[0] * q[0] + q[1] * q[1];
            let expect = (m.mu * (brr - 1.0) + m.lambda * je.ln()) / je;
            assert!((sr[0] - expect).abs() < 1e-13, "nu = {nu}");
        }
    }
}
