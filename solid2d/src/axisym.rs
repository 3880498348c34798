//! Axisymmetric kinematics, in one place: the 2 pi R_ref weight, the hoop stretch
//! r / R_ref, and the axis (r = 0) never touched by a quadrature point.
//!
//! At a point of the reference section with basis values N_a and reference gradients
//! dN_a/dX (X = (R, Z)), the deformation gradient of the current positions x_a = (r_a, z_a)
//! is
//!
//! ```text
//! q = (F_rR, F_rZ, F_zR, F_zZ, F_tt) = (sum r_a dN_a/dR, sum r_a dN_a/dZ,
//!                                       sum z_a dN_a/dR, sum z_a dN_a/dZ, sum r_a N_a / R_ref)
//! ```
//!
//! linear in the nodal positions: q = B x with a constant B per point.

use nalgebra::DMatrix;

use crate::reference::ReferenceElement;

/// Precomputed data of one quadrature point.
#[derive(Clone, Debug)]
pub struct AxiPoint {
    /// q = B x, x = (r_0, z_0, r_1, z_1, ...): 5 x (2 n_nodes).
    pub b: DMatrix<f64>,
    /// Quadrature weight x 2 pi R_ref x det(dX/dxi) (mm^3).
    pub weight: f64,
    /// Reference position (R, Z) (mm).
    pub x_ref: [f64; 2],
    /// Basis values (for interpolating the current position).
    pub n: Vec<f64>,
}

/// Errors of the reference geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryError {
    NonPositiveJacobian { det: f64, at: [f64; 2] },
    OnAxis { at: [f64; 2] },
}

/// Builds the quadrature-point data of one element with reference nodes `xr`.
pub fn axi_points(
    elem: &dyn ReferenceElement,
    xr: &[[f64; 2]],
) -> Result<Vec<AxiPoint>, GeometryError> {
    let nn = elem.nodes();
    let mut n = vec![0.0; nn];
    let mut dn = vec![[0.0; 2]; nn];
    let mut out = Vec::new();
    for (xi, eta, w) in elem.quadrature() {
        elem.basis(xi, eta, &mut n, &mut dn);
        let mut j = [[0.0; 2]; 2]; // j[i][k] = dX_i / dxi_k
        let mut x = [0.0; 2];
        for a in 0..nn {
            for i in 0..2 {
                x[i] += n[a] * xr[a][i];
                for k in 0..2 {
                    j[i][k] += xr[a][i] * dn[a][k];
                }
            }
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det <= 0.0 || !det.is_finite() {
            return Err(GeometryError::NonPositiveJacobian { det, at: x });
        }
        if x[0] <= 0.0 {
            return Err(GeometryError::OnAxis { at: x });
        }
        // dN/dX = J^-T dN/dxi.
        let inv = [
            [j[1][1] / det, -j[0][1] / det],
            [-j[1][0] / det, j[0][0] / det],
        ];
        let mut b = DMatrix::zeros(5, 2 * nn);
        for a in 0..nn {
            let dx = dn[a][0] * inv[0][0] + dn[a][1] * inv[1][0];
            let dz = dn[a][0] * inv[0][1] + dn[a][1] * inv[1][1];
            b[(0, 2 * a)] = dx;
            b[(1, 2 * a)] = dz;
            b[(2, 2 * a + 1)] = dx;
            b[(3, 2 * a + 1)] = dz;
            b[(4, 2 * a)] = n[a] / x[0];
        }
        out.push(AxiPoint {
            b,
            weight: w * 2.0 * std::f64::consts::PI * x[0] * det,
            x_ref: x,
            n: n.clone(),
        });
    }
    Ok(out)
}
