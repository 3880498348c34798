//! Cubic Hermite interpolation on a meridian element and its Gauss rule.
//!
//! On an element of reference length `le` with local coordinate xi in [0, 1],
//! a field f and its arc-length derivative f' = df/dS at the two ends (a, b) give
//!
//! ```text
//!     f(xi) = H0(xi) f_a + le H1(xi) f'_a + H2(xi) f_b + le H3(xi) f'_b,
//! ```
//!
//! which is C1 across elements: the natural discretisation of a Kirchhoff-Love meridian,
//! whose bending strain needs second derivatives.

/// Basis values and their first and second xi-derivatives, the derivative basis functions
/// already multiplied by `le`, in the order (f_a, f'_a, f_b, f'_b).
#[derive(Clone, Copy, Debug)]
pub struct HermiteBasis {
    pub n: [f64; 4],
    pub d1: [f64; 4],
    pub d2: [f64; 4],
}

/// The cubic Hermite basis at `xi` on an element of length `le` (mm).
pub fn hermite_basis(xi: f64, le: f64) -> HermiteBasis {
    let x = xi;
    let x2 = x * x;
    let x3 = x2 * x;
    HermiteBasis {
        n: [
            1.0 - 3.0 * x2 + 2.0 * x3,
            le * (x - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            le * (-x2 + x3),
        ],
        d1: [
            -6.0 * x + 6.0 * x2,
            le * (1.0 - 4.0 * x + 3.0 * x2),
            6.0 * x - 6.0 * x2,
            le * (-2.0 * x + 3.0 * x2),
        ],
        d2: [
            -6.0 + 12.0 * x,
            le * (-4.0 + 6.0 * x),
            6.0 - 12.0 * x,
            le * (-2.0 + 6.0 * x),
        ],
    }
}

/// Gauss-Legendre points and weights on [0, 1]; `n` in 1..=5. The default, 4 points, is
/// exact for polynomials of degree 7 and keeps the quadrature error (O(le^8)) far below
/// the discretisation error (O(le^4)); no point ever lies on the pole.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let on_m1_p1: &[(f64, f64)] = match n {
        1 => &[(0.0, 2.0)],
        2 => &[
            (-0.577_350_269_189_625_8, 1.0),
            (0.577_350_269_189_625_8, 1.0),
        ],
        3 => &[
            (-0.774_596_669_241_483_4, 5.0 / 9.0),
            (0.0, 8.0 / 9.0),
            (0.774_596_669_241_483_4, 5.0 / 9.0),
        ],
        4 => &[
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ],
        5 => &[
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ],
        _ => panic!("gauss_legendre: n = {n} not in 1..=5 (programmer error)"),
    };
    on_m1_p1
        .iter()
        .map(|&(x, w)| (0.5 * (x + 1.0), 0.5 * w))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_cubics_and_end_data() {
        // f(S) = 1 + 2S - S^2 + 0.5 S^3 on [Sa, Sa + le].
        let f = |s: f64| 1.0 + 2.0 * s - s * s + 0.5 * s * s * s;
        let fp = |s: f64| 2.0 - 2.0 * s + 1.5 * s * s;
        let fpp = |s: f64| -2.0 + 3.0 * s;
        let (sa, le) = (0.3, 0.7);
        let dofs = [f(sa), fp(sa), f(sa + le), fp(sa + le)];
        for &xi in &[0.0, 0.2, 0.5, 0.9, 1.0] {
            let b = hermite_basis(xi, le);
            let s = sa + xi * le;
            let dot = |c: &[f64; 4]| c.iter().zip(&dofs).map(|(c, d)| c * d).sum::<f64>();
            assert!((dot(&b.n) - f(s)).abs() < 1e-13);
            assert!((dot(&b.d1) / le - fp(s)).abs() < 1e-12);
            assert!((dot(&b.d2) / (le * le) - fpp(s)).abs() < 1e-11);
        }
    }

    #[test]
    fn gauss_rules_integrate_their_degree() {
        for n in 1..=5 {
            let rule = gauss_legendre(n);
            for p in 0..(2 * n) {
                let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(p as i32)).sum();
                assert!((q - 1.0 / (p as f64 + 1.0)).abs() < 1e-14, "n={n} p={p}");
            }
        }
    }
}
