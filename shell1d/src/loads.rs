//! Mechanical loads on the meridian elements: surface pressure as a potential.
//!
//! Follower pressure p (positive inward) on the outer surface: potential p V, with V the
//! volume enclosed by the deformed cap and the plane of its edge,
//!
//! ```text
//! V = -Int_0^L pi r^2 z' dS = -sum_e Int_0^1 pi r^2 z_xi dxi,
//! ```
//!
//! conservative once the edge position is held (hinged, clamped). On a free edge this is
//! the potential of a sealed cap, whose base disc through the edge takes the pressure too;
//! that is how a free edge under pressure is treated. The integrand is a polynomial of
//! degree 8 in xi: the 5-point Gauss rule integrates it exactly.
//! Dead pressure q (vertical, per unit projected reference area): potential
//! q Int z dA_proj = q Int z 2 pi R0 R0' dS, linear in z.

use crate::element::{Mat8, Vec8};
use crate::hermite::{gauss_legendre, hermite_basis};
use crate::params::PressureKind;

/// Adds the pressure potential of one element of length `le` to `residual` and, if asked,
/// `tangent` (local Hermite dofs `a`, reference dofs `a_ref`); returns the potential (N mm).
pub fn add_pressure(
    le: f64,
    a: &Vec8,
    a_ref: &Vec8,
    p: f64,
    kind: PressureKind,
    residual: &mut Vec8,
    tangent: Option<&mut Mat8>,
) -> f64 {
    let pi = std::f64::consts::PI;
    let mut energy = 0.0;
    let mut tan = tangent;
    for (xi, w) in gauss_legendre(5) {
        let b = hermite_basis(xi, le);
        // Local dofs: r at (0, 1, 4, 5), z at (2, 3, 6, 7), in basis order.
        let r_cols = [0, 1, 4, 5];
        let z_cols = [2, 3, 6, 7];
        let val =
            |v: &Vec8, c: &[usize; 4], f: &[f64; 4]| (0..4).map(|k| f[k] * v[c[k]]).sum::<f64>();
        match kind {
            PressureKind::Follower => {
                let r = val(a, &r_cols, &b.n);
                let zx = val(a, &z_cols, &b.d1);
                energy += -p * pi * w * r * r * zx;
                for k in 0..4 {
                    residual[r_cols[k]] += -p * pi * w * 2.0 * r * zx * b.n[k];
                    residual[z_cols[k]] += -p * pi * w * r * r * b.d1[k];
                }
                if let Some(t) = tan.as_deref_mut() {
                    for k in 0..4 {
                        for l in 0..4 {
                            t[(r_cols[k], r_cols[l])] += -p * 2.0 * pi * w * zx * b.n[k] * b.n[l];
                            let rz = -p * 2.0 * pi * w * r * b.n[k] * b.d1[l];
                            t[(r_cols[k], z_cols[l])] += rz;
                            t[(z_cols[l], r_cols[k])] += rz;
                        }
                    }
                }
            }
            PressureKind::Dead => {
                let r0 = val(a_ref, &r_cols, &b.n);
                let r0x = val(a_ref, &r_cols, &b.d1);
                let z = val(a, &z_cols, &b.n);
                let z0 = val(a_ref, &z_cols, &b.n);
                let c = p * w * 2.0 * pi * r0 * r0x;
                energy += c * (z - z0);
                for k in 0..4 {
                    residual[z_cols[k]] += c * b.n[k];
                }
            }
        }
    }
    energy
}
