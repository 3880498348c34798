//! Koiter strains of the axisymmetric meridian and the energy density (MODEL.md section 3).
//!
//! The meridian is parametrised by the element coordinate xi. At a Gauss point the
//! deformed state enters through `q = (r, r_xi, r_xixi, z_xi, z_xixi)`; z itself never
//! appears, so a rigid translation along z costs no energy. The reference state enters
//! through [`RefPoint`], computed from the *interpolated* reference meridian (an
//! isoparametric reference), so the discrete stress-free cap is exactly stress-free.
//!
//! With `a = |x_xi|`, `J0 = |X_xi| = dS/dxi` and `N = r_xixi z_xi - z_xixi r_xi`:
//!
//! ```text
//!     g_s = (a^2 / J0^2 - 1) / 2                 (lambda = a / J0)
//!     g_t = (r^2 / r0^2 - 1) / 2
//!     p_s = N / (a J0^2) - bs0                   (= lambda phi' - 1/R)
//!     p_t = -r z_xi / (a r0^2) - bt0             (= r sin(phi) / r0^2 - 1/R)
//! ```
//!
//! where `bs0`, `bt0` are the same expressions on the reference meridian (1/R for the
//! exact sphere).

use crate::jet::Real;

/// Reference-meridian data at one Gauss point.
#[derive(Clone, Copy, Debug)]
pub struct RefPoint {
    /// Reference radius r0 (mm).
    pub r0: f64,
    /// Reference metric J0 = dS/dxi (mm).
    pub j0: f64,
    /// Reference meridional curvature term (1/mm).
    pub bs0: f64,
    /// Reference hoop curvature term sin(Phi)/r0 (1/mm).
    pub bt0: f64,
}

impl RefPoint {
    /// The reference data of a meridian with `(R0, R0_xi, R0_xixi, Z0_xi, Z0_xixi)`.
    pub fn from_reference(q0: [f64; 5]) -> Self {
        let [r0, rx, rxx, zx, zxx] = q0;
        let j0 = (rx * rx + zx * zx).sqrt();
        RefPoint {
            r0,
            j0,
            bs0: (rxx * zx - zxx * rx) / (j0 * j0 * j0),
            bt0: -zx / (j0 * r0),
        }
    }
}

/// Mixed Koiter strains `(g_s, g_t, p_s, p_t)`: membrane (dimensionless) and bending (1/mm).
pub fn strains<T: Real>(q: &[T; 5], p: &RefPoint) -> [T; 4] {
    let [r, rx, rxx, zx, zxx] = *q;
    let inv_j2 = 1.0 / (p.j0 * p.j0);
    let inv_r02 = 1.0 / (p.r0 * p.r0);
    let a2 = rx * rx + zx * zx;
    let inv_a = a2.sqrt().recip();
    let g_s = (a2 * inv_j2 - 1.0) * 0.5;
    let g_t = (r * r * inv_r02 - 1.0) * 0.5;
    let n = rxx * zx - zxx * rx;
    let p_s = n * inv_a * inv_j2 - p.bs0;
    let p_t = r * zx * inv_a * (-inv_r02) - p.bt0;
    [g_s, g_t, p_s, p_t]
}

/// Section stiffnesses of one region: `C = E h / (1 - nu^2)` (N/mm) and
/// `D = E h^3 / (12 (1 - nu^2))` (N mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    pub c: f64,
    pub d: f64,
    pub nu: f64,
}

impl Section {
    pub fn new(e: f64, h: f64, nu: f64) -> Self {
        Section {
            c: e * h / (1.0 - nu * nu),
            d: e * h.powi(3) / (12.0 * (1.0 - nu * nu)),
            nu,
        }
    }
}

/// Membrane and bending energy per reference area (N/mm), for the local stimulus `kappa`:
///
/// ```text
///     w_m = C/2 (g_s^2 + g_t^2 + 2 nu g_s g_t)
///     w_b = D/2 ((p_s+kappa)^2 + (p_t+kappa)^2 + 2 nu (p_s+kappa)(p_t+kappa))
/// ```
pub fn energy_density<T: Real>(e: &[T; 4], kappa: f64, sec: &Section) -> (T, T) {
    let [g_s, g_t, p_s, p_t] = *e;
    let w_m = (g_s * g_s + g_t * g_t + g_s * g_t * (2.0 * sec.nu)) * (0.5 * sec.c);
    let b_s = p_s + kappa;
    let b_t = p_t + kappa;
    let w_b = (b_s * b_s + b_t * b_t + b_s * b_t * (2.0 * sec.nu)) * (0.5 * sec.d);
    (w_m, w_b)
}

/// d w / d kappa_local = D (1 + nu) (p_s + p_t + 2 kappa) (N), the density of the stimulus'
/// generalised force; it is linear in kappa, so its q-derivatives are those of the strains.
pub fn energy_density_kappa<T: Real>(e: &[T; 4], kappa: f64, sec: &Section) -> T {
    (e[2] + e[3] + 2.0 * kappa) * (sec.d * (1.0 + sec.nu))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the exact sphere all four strains vanish, and under a uniform scaling of the
    /// meridian (r, z) -> s (r, z) they take their closed-form values.
    #[test]
    fn strains_of_sphere_and_scaled_sphere() {
        let (rad, psi, le) = (25.0, 0.4_f64, 0.7);
        let q0 = [
            rad * psi.sin(),
            le * psi.cos(),
            -le * le * psi.sin() / rad,
            -le * psi.sin(),
            -le * le * psi.cos() / rad,
        ];
        let p = RefPoint::from_reference(q0);
        assert!((p.bs0 - 1.0 / rad).abs() < 1e-15 && (p.bt0 - 1.0 / rad).abs() < 1e-15);
        let e = strains(&q0, &p);
        for v in e {
            assert!(v.abs() < 1e-15);
        }
        let s = 1.1;
        let qs = q0.map(|v| s * v);
        let e = strains(&qs, &p);
        let g = (s * s - 1.0) / 2.0;
        assert!((e[0] - g).abs() < 1e-14 && (e[1] - g).abs() < 1e-14);
        // A sphere of radius s R: lambda = s and phi' = dphi/dS = 1/R, so
        // p_s = lambda phi' - 1/R = (s - 1)/R.
        assert!((e[2] - (s - 1.0) / rad).abs() < 1e-15);
        // p_t = r sin(phi)/r0^2 - 1/R = s r0 sin(psi)/r0^2 - 1/R = (s - 1)/R.
        assert!((e[3] - (s - 1.0) / rad).abs() < 1e-15);
    }
}
