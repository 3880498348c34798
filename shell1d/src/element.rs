//! The meridian element kernel: energy, residual, tangent and d residual / d kappa of one
//! element, from its eight Hermite dofs. Pure function of element data; assembly is
//! elsewhere ([`crate::assembly`]).
//!
//! Local dofs, in order: `(r_a, r'_a, z_a, z'_a, r_b, r'_b, z_b, z'_b)`, with ' = d/dS.
//! At each Gauss point `q = B a`, and with the energy density per xi,
//! `w(q) = 2 pi r0 J0 [w_m + w_b]`,
//!
//! ```text
//!     E_e = sum_g w_g w(q_g),   R_e = sum_g w_g B^T dw/dq,   K_e = sum_g w_g B^T d2w/dq2 B.
//! ```

use nalgebra::{SMatrix, SVector};

use crate::grown::GrownSection;
use crate::hermite::{gauss_legendre, hermite_basis};
use crate::jet::NQ;
use crate::strains::{RefPoint, Section, energy_density, strain_derivatives, strains};

pub type Vec8 = SVector<f64, 8>;
pub type Mat8 = SMatrix<f64, 8, 8>;
pub type BMat = SMatrix<f64, NQ, 8>;

/// Precomputed data of one Gauss point.
#[derive(Clone, Debug)]
pub struct GaussPoint {
    /// `q = B a`, q = (r, r_xi, r_xixi, z_xi, z_xixi).
    pub b: BMat,
    /// Quadrature weight times 2 pi r0 J0 (mm^2 per unit xi).
    pub weight: f64,
    pub reference: RefPoint,
    /// Reference colatitude psi = S / R of the point (rad).
    pub psi: f64,
    /// Stimulus shape at this point: kappa_local = kappa * factor (0 in the passive region).
    pub kappa_factor: f64,
    /// The section here (it varies along the meridian with a thickness profile).
    pub section: Section,
    /// A laminate's section at finite mismatch ([`crate::grown`]), when the model grows
    /// it: then the section at stimulus s is this one's, not `section`.
    pub grown: Option<GrownSection>,
}

impl GaussPoint {
    /// The section under the local stimulus `s` (kappa times the shape factor).
    pub fn section_at(&self, s: f64) -> std::borrow::Cow<'_, Section> {
        match &self.grown {
            Some(g) => std::borrow::Cow::Owned(g.at(s)),
            None => std::borrow::Cow::Borrowed(&self.section),
        }
    }
}

/// The map B from the eight Hermite dofs to q = (r, r_xi, r_xixi, z_xi, z_xixi) at `xi`
/// on an element of length `le` (mm).
pub fn b_map(xi: f64, le: f64) -> BMat {
    let hb = hermite_basis(xi, le);
    let mut b = BMat::zeros();
    for k in 0..2 {
        for l in 0..2 {
            let (col_r, col_z, fun) = (4 * k + l, 4 * k + 2 + l, 2 * k + l);
            b[(0, col_r)] = hb.n[fun];
            b[(1, col_r)] = hb.d1[fun];
            b[(2, col_r)] = hb.d2[fun];
            b[(3, col_z)] = hb.d1[fun];
            b[(4, col_z)] = hb.d2[fun];
        }
    }
    b
}

/// Element data: its Gauss points (with their sections).
#[derive(Clone, Debug)]
pub struct ElementData {
    pub s_a: f64,
    pub le: f64,
    pub active: bool,
    pub points: Vec<GaussPoint>,
}

impl ElementData {
    /// Builds the Gauss-point data of the element `span` = [s_a, s_a + le] of the sphere
    /// of radius `radius`, from the reference Hermite dofs `a_ref`; `active` says whether
    /// it is active, `section(psi)` gives its section and `factor(psi)` the stimulus shape
    /// at colatitude psi.
    pub fn new(
        span: (f64, f64),
        radius: f64,
        a_ref: &Vec8,
        active: bool,
        region: (&dyn Fn(f64) -> Section, &dyn Fn(f64) -> f64),
        n_gauss: usize,
    ) -> Self {
        let ((s_a, le), (section, factor)) = (span, region);
        let points = gauss_legendre(n_gauss)
            .into_iter()
            .map(|(xi, w)| {
                let b = b_map(xi, le);
                let q0 = b * a_ref;
                let reference = RefPoint::from_reference([q0[0], q0[1], q0[2], q0[3], q0[4]]);
                let psi = (s_a + xi * le) / radius;
                GaussPoint {
                    b,
                    weight: w * 2.0 * std::f64::consts::PI * reference.r0 * reference.j0,
                    reference,
                    psi,
                    kappa_factor: if active { factor(psi) } else { 0.0 },
                    section: section(psi),
                    grown: None,
                }
            })
            .collect();
        ElementData {
            s_a,
            le,
            active,
            points,
        }
    }
}

/// What the kernel computes beyond the energies.
#[derive(Clone, Copy, Debug, Default)]
pub struct Want {
    pub residual: bool,
    pub tangent: bool,
    pub residual_kappa: bool,
}

/// The kernel's output for one element (N mm, N, N/mm and N for R_kappa per unit 1/mm).
#[derive(Clone, Debug, Default)]
pub struct ElementOutput {
    pub membrane: f64,
    pub bending: f64,
    pub residual: Vec8,
    pub tangent: Mat8,
    pub residual_kappa: Vec8,
}

/// The B columns of the r dofs `(r_a, r'_a, r_b, r'_b)`, which feed q's rows 0..3
/// (r, r_xi, r_xixi), and of the z dofs, which feed rows 3..5 (z_xi, z_xixi): B is block
/// sparse, and the kernel's products use only its blocks.
const R_COLS: [usize; 4] = [0, 1, 4, 5];
const Z_COLS: [usize; 4] = [2, 3, 6, 7];

/// The rows of q that local dof `c` feeds.
#[cfg(test)]
fn rows_of(c: usize) -> std::ops::Range<usize> {
    if R_COLS.contains(&c) { 0..3 } else { 3..NQ }
}

/// q = B a (q = (r, r_xi, r_xixi, z_xi, z_xixi)) from B's two blocks.
fn q_of(b: &BMat, a: &Vec8) -> [f64; NQ] {
    let r = |i: usize| R_COLS.iter().map(|&c| b[(i, c)] * a[c]).sum();
    let z = |i: usize| Z_COLS.iter().map(|&c| b[(i, c)] * a[c]).sum();
    [r(0), r(1), r(2), z(3), z(4)]
}

/// out += w B^T g.
fn add_bt_g(b: &BMat, g: &[f64; NQ], w: f64, out: &mut Vec8) {
    for c in R_COLS {
        out[c] += w * (b[(0, c)] * g[0] + b[(1, c)] * g[1] + b[(2, c)] * g[2]);
    }
    for c in Z_COLS {
        out[c] += w * (b[(3, c)] * g[3] + b[(4, c)] * g[4]);
    }
}

/// out += w B^T h B, by blocks: hb = h B from each column's own rows of B, then B^T hb.
fn add_bt_h_b(b: &BMat, h: &[[f64; NQ]; NQ], w: f64, out: &mut Mat8) {
    let mut hb = [[0.0; 8]; NQ];
    for (i, hb_i) in hb.iter_mut().enumerate() {
        for c in R_COLS {
            hb_i[c] = w * (h[i][0] * b[(0, c)] + h[i][1] * b[(1, c)] + h[i][2] * b[(2, c)]);
        }
        for c in Z_COLS {
            hb_i[c] = w * (h[i][3] * b[(3, c)] + h[i][4] * b[(4, c)]);
        }
    }
    for d in 0..8 {
        for c in R_COLS {
            out[(c, d)] += b[(0, c)] * hb[0][d] + b[(1, c)] * hb[1][d] + b[(2, c)] * hb[2][d];
        }
        for c in Z_COLS {
            out[(c, d)] += b[(3, c)] * hb[3][d] + b[(4, c)] * hb[4][d];
        }
    }
}

/// Energy (and derivatives, as asked) of one element at dofs `a` under stimulus `kappa`.
pub fn element_kernel(el: &ElementData, a: &Vec8, kappa: f64, want: Want, out: &mut ElementOutput) {
    out.membrane = 0.0;
    out.bending = 0.0;
    out.residual.fill(0.0);
    out.tangent.fill(0.0);
    out.residual_kappa.fill(0.0);
    let derivatives = want.residual || want.tangent || want.residual_kappa;
    for gp in &el.points {
        let q = q_of(&gp.b, a);
        let k_loc = kappa * gp.kappa_factor;
        let sec = gp.section_at(k_loc);
        let sec = sec.as_ref();
        if !derivatives {
            let e = strains(&q, &gp.reference);
            let (wm, wb) = energy_density(&e, k_loc, sec);
            out.membrane += gp.weight * wm;
            out.bending += gp.weight * wb;
            continue;
        }
        let d = strain_derivatives(&q, &gp.reference);
        let (wm, wb) = energy_density(&d.e, k_loc, sec);
        out.membrane += gp.weight * wm;
        out.bending += gp.weight * wb;
        // w = 1/2 e^T S e - s F . e (+ const): dw/dq = sum_i sigma_i de_i/dq with
        // sigma = S e - s F, and d2w/dq2 = sum_ij S_ij de_i/dq de_j/dq^T + sum_i sigma_i d2e_i/dq2.
        let stiff = sec.stiffness_1d();
        let sigma = sec.stresses_1d(&d.e, k_loc);
        let g: [f64; NQ] = std::array::from_fn(|i| (0..4).map(|k| sigma[k] * d.g[k][i]).sum());
        if want.residual {
            add_bt_g(&gp.b, &g, gp.weight, &mut out.residual);
        }
        if want.tangent {
            // S G first (4 x NQ), then h = G^T (S G) + sum_k sigma_k H_k, upper triangle.
            let sg: [[f64; NQ]; 4] = std::array::from_fn(|a| {
                std::array::from_fn(|j| (0..4).map(|b| stiff[a][b] * d.g[b][j]).sum())
            });
            let mut h = [[0.0; NQ]; NQ];
            for i in 0..NQ {
                for j in i..NQ {
                    let v = (0..4)
                        .map(|k| d.g[k][i] * sg[k][j] + sigma[k] * d.h[k][i][j])
                        .sum();
                    h[i][j] = v;
                    h[j][i] = v;
                }
            }
            add_bt_h_b(&gp.b, &h, gp.weight, &mut out.tangent);
        }
        if want.residual_kappa && gp.kappa_factor != 0.0 {
            // d sigma / d s = -F, so dR/ds = -sum_i F_i de_i/dq (times the shape factor); a
            // grown section adds its own rate, d sigma / d s = S' e - F - s F'.
            let f = sec.eigen_1d();
            let dsigma: [f64; 4] = match &gp.grown {
                None => f.map(|x| -x),
                Some(g) => {
                    let r = g.rate(k_loc);
                    let (ds, df) = (r.stiffness_1d(), r.eigen_1d());
                    std::array::from_fn(|k| {
                        (0..4).map(|j| ds[k][j] * d.e[j]).sum::<f64>() - f[k] - k_loc * df[k]
                    })
                }
            };
            let gk: [f64; NQ] =
                std::array::from_fn(|i| (0..4).map(|k| dsigma[k] * d.g[k][i]).sum());
            add_bt_g(
                &gp.b,
                &gk,
                gp.weight * gp.kappa_factor,
                &mut out.residual_kappa,
            );
        }
    }
}

#[cfg(test)]
mod block_tests {
    use super::*;

    /// B's block structure is what the kernel's products assume: every entry outside the
    /// two blocks is zero, and the block products equal the dense ones.
    #[test]
    fn block_products_equal_the_dense_ones() {
        let b = b_map(0.3, 1.7);
        for c in 0..8 {
            for i in 0..NQ {
                if !rows_of(c).contains(&i) {
                    assert_eq!(b[(i, c)], 0.0, "B[{i}][{c}]");
                }
            }
        }
        let a = Vec8::from_fn(|i, _| (i as f64 * 0.37).sin() + 0.2);
        let qd = b * a;
        let qb = q_of(&b, &a);
        let g = [0.3, -1.1, 0.7, 2.0, -0.4];
        let mut h = [[0.0; NQ]; NQ];
        for i in 0..NQ {
            for j in 0..NQ {
                h[i][j] = ((i + 2 * j) as f64).cos() + ((j + 2 * i) as f64).cos();
            }
        }
        let (mut r, mut k) = (Vec8::zeros(), Mat8::zeros());
        add_bt_g(&b, &g, 0.7, &mut r);
        add_bt_h_b(&b, &h, 0.7, &mut k);
        let gv = SVector::<f64, NQ>::from_row_slice(&g);
        let hm = SMatrix::<f64, NQ, NQ>::from_fn(|i, j| h[i][j]);
        let (rd, kd) = (b.transpose() * gv * 0.7, b.transpose() * hm * b * 0.7);
        for i in 0..NQ {
            assert!((qd[i] - qb[i]).abs() < 1e-15);
        }
        assert!((r - rd).amax() < 1e-14 && (k - kd).amax() < 1e-13);
    }
}
