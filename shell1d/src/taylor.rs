//! Higher-order forward-mode arithmetic for the post-buckling expansion: truncated Taylor
//! series in one variable ([`Taylor`]) and first-order duals in N variables ([`Dual`]),
//! both [`Real`], so the energy densities written once over [`Real`] give their third and
//! fourth directional derivatives exactly (to round-off).
//!
//! For a density w and a direction X, `w(g0 + eps X)` on `Taylor<f64, 5>` carries
//! c_k = D^k w(g0)[X^k] / k!; on `Taylor<Dual<D>, 3>` about the dual point g0 + delta its
//! coefficient c_2 carries D^2 w[X, X] / 2 and, in its gradient, D^3 w[X, X, .] / 2.

use std::ops::{Add, Mul, Sub};

use crate::jet::Real;

/// A truncated power series sum_k c_k eps^k, k < N, with coefficients in T.
#[derive(Clone, Copy, Debug)]
pub struct Taylor<T, const N: usize> {
    pub c: [T; N],
}

impl<T: Real, const N: usize> Taylor<T, N> {
    /// x0 + eps dx.
    pub fn line(x0: T, dx: f64) -> Self {
        let zero = x0 * 0.0;
        let mut c = [zero; N];
        c[0] = x0;
        if N > 1 {
            c[1] = zero + dx;
        }
        Taylor { c }
    }
}

impl<T: Real, const N: usize> Add for Taylor<T, N> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        for k in 0..N {
            self.c[k] = self.c[k] + o.c[k];
        }
        self
    }
}

impl<T: Real, const N: usize> Sub for Taylor<T, N> {
    type Output = Self;
    fn sub(mut self, o: Self) -> Self {
        for k in 0..N {
            self.c[k] = self.c[k] - o.c[k];
        }
        self
    }
}

impl<T: Real, const N: usize> Mul for Taylor<T, N> {
    type Output = Self;
    /// The Cauchy product, truncated: c_k = sum_{i <= k} a_i b_(k - i).
    fn mul(self, o: Self) -> Self {
        let mut c = [self.c[0] * 0.0; N];
        for (k, ck) in c.iter_mut().enumerate() {
            let mut s = self.c[0] * o.c[k];
            for i in 1..=k {
                s = s + self.c[i] * o.c[k - i];
            }
            *ck = s;
        }
        Taylor { c }
    }
}

impl<T: Real, const N: usize> Mul<f64> for Taylor<T, N> {
    type Output = Self;
    fn mul(mut self, s: f64) -> Self {
        for k in 0..N {
            self.c[k] = self.c[k] * s;
        }
        self
    }
}

impl<T: Real, const N: usize> Add<f64> for Taylor<T, N> {
    type Output = Self;
    fn add(mut self, s: f64) -> Self {
        self.c[0] = self.c[0] + s;
        self
    }
}

impl<T: Real, const N: usize> Sub<f64> for Taylor<T, N> {
    type Output = Self;
    fn sub(mut self, s: f64) -> Self {
        self.c[0] = self.c[0] - s;
        self
    }
}

impl<T: Real, const N: usize> Real for Taylor<T, N> {
    /// s = sqrt(a): s_0 = sqrt(a_0), s_k = (a_k - sum_{0 < j < k} s_j s_(k - j)) / (2 s_0).
    fn sqrt(self) -> Self {
        let mut s = [self.c[0] * 0.0; N];
        s[0] = self.c[0].sqrt();
        let inv = (s[0] * 2.0).recip();
        for k in 1..N {
            let mut x = self.c[k];
            for j in 1..k {
                x = x - s[j] * s[k - j];
            }
            s[k] = x * inv;
        }
        Taylor { c: s }
    }
    /// r = 1/a: r_0 = 1/a_0, r_k = -r_0 sum_{0 < j <= k} a_j r_(k - j).
    fn recip(self) -> Self {
        let mut r = [self.c[0] * 0.0; N];
        r[0] = self.c[0].recip();
        for k in 1..N {
            let mut x = self.c[1] * r[k - 1];
            for j in 2..=k {
                x = x + self.c[j] * r[k - j];
            }
            r[k] = x * r[0] * -1.0;
        }
        Taylor { c: r }
    }
}

/// A value and its gradient with respect to N variables.
#[derive(Clone, Copy, Debug)]
pub struct Dual<const N: usize> {
    pub v: f64,
    pub g: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The independent variable i with value v.
    pub fn variable(v: f64, i: usize) -> Self {
        let mut g = [0.0; N];
        g[i] = 1.0;
        Dual { v, g }
    }

    fn chain(self, f0: f64, f1: f64) -> Self {
        Dual {
            v: f0,
            g: self.g.map(|x| f1 * x),
        }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for i in 0..N {
            self.g[i] += o.g[i];
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for i in 0..N {
            self.g[i] -= o.g[i];
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    /// The product rule.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, o: Self) -> Self {
        Dual {
            v: self.v * o.v,
            g: std::array::from_fn(|i| self.v * o.g[i] + o.v * self.g[i]),
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        self.chain(self.v * s, s)
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    fn add(mut self, s: f64) -> Self {
        self.v += s;
        self
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    fn sub(mut self, s: f64) -> Self {
        self.v -= s;
        self
    }
}

impl<const N: usize> Real for Dual<N> {
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x) = sqrt(1 + x^2) / (2 + x) about x0: the series' coefficients against the
    /// derivatives in closed form (f = u v with u = sqrt(1 + x^2), v = 1/(2 + x)).
    #[test]
    fn taylor_series_match_closed_form_derivatives() {
        let x0 = 0.6;
        let x = Taylor::<f64, 5>::line(x0, 1.0);
        let f = (x * x + 1.0).sqrt() * (x + 2.0).recip();
        // Derivatives of u and v at x0 (u' = x/u, u'' = 1/u^3, u''' = -3x/u^5,
        // u'''' = (12 x^2 - 3)/u^7; v^(k) = (-1)^k k!/(2 + x)^(k + 1)).
        let u = (1.0 + x0 * x0).sqrt();
        let du = [
            u,
            x0 / u,
            1.0 / u.powi(3),
            -3.0 * x0 / u.powi(5),
            (12.0 * x0 * x0 - 3.0) / u.powi(7),
        ];
        let fact = [1.0, 1.0, 2.0, 6.0, 24.0];
        let dv: Vec<f64> = (0..5)
            .map(|k| (-1f64).powi(k as i32) * fact[k] / (2.0 + x0).powi(k as i32 + 1))
            .collect();
        let binom = |n: usize, k: usize| fact[n] / (fact[k] * fact[n - k]);
        for k in 0..5 {
            let d: f64 = (0..=k).map(|i| binom(k, i) * du[i] * dv[k - i]).sum();
            assert!(
                (f.c[k] * fact[k] - d).abs() < 1e-13 * d.abs().max(1.0),
                "order {k}: {} vs {d}",
                f.c[k] * fact[k]
            );
        }
    }

    /// The dual gradient of a Taylor coefficient is the mixed derivative: for
    /// f(x, y) = x^2 y / sqrt(x y + 3), d/dy of (d^2 f / dx^2 / 2) against central
    /// differences of the f64 series.
    #[test]
    fn dual_coefficients_are_mixed_derivatives() {
        let (x0, y0) = (0.8, 1.7);
        let eval = |y: Dual<2>| {
            let x = Taylor::<Dual<2>, 3>::line(Dual::variable(x0, 0), 1.0);
            let yt = Taylor::<Dual<2>, 3>::line(y, 0.0);
            let f = x * x * yt * (x * yt + 3.0).sqrt().recip();
            f.c[2]
        };
        let c2 = eval(Dual::variable(y0, 1));
        let series = |y: f64| {
            let x = Taylor::<f64, 3>::line(x0, 1.0);
            let yt = Taylor::<f64, 3>::line(y, 0.0);
            (x * x * yt * (x * yt + 3.0).sqrt().recip()).c[2]
        };
        let e = 1e-5;
        let fd = (series(y0 + e) - series(y0 - e)) / (2.0 * e);
        assert!((c2.v - series(y0)).abs() < 1e-15);
        assert!((c2.g[1] - fd).abs() < 1e-9, "{} vs {fd}", c2.g[1]);
    }
}
