//! Helpers the shell1d tests share: dense matrices from a lower-triangle stream, and an
//! equilibrium by dense Newton.

// Index loops mirror the elimination.
#![allow(clippy::needless_range_loop)]

use shell1d::{Assembly, ShellModel};

/// The symmetric dense matrix of a lower-triangle stream on `pattern`.
pub fn dense(n: usize, pattern: &[(usize, usize)], vals: &[f64]) -> Vec<Vec<f64>> {
    let mut k = vec![vec![0.0; n]; n];
    for (&(i, j), v) in pattern.iter().zip(vals) {
        k[i][j] += v;
        if i != j {
            k[j][i] += v;
        }
    }
    k
}

/// The axisymmetric tangent at (u, kappa) under the model's loads, dense.
#[allow(dead_code)]
pub fn dense_tangent(m: &ShellModel, u: &[f64], kappa: f64) -> Vec<Vec<f64>> {
    let mut vals = vec![0.0; m.tangent_pattern().len()];
    m.assemble(
        u,
        kappa,
        Assembly {
            residual: None,
            tangent: Some(&mut vals),
            residual_kappa: None,
        },
    );
    dense(m.ndof(), m.tangent_pattern(), &vals)
}

/// An equilibrium under `kappa` by Newton from the reference state (dense solves).
#[allow(dead_code)]
pub fn equilibrium(m: &ShellModel, kappa: f64) -> Vec<f64> {
    let n = m.ndof();
    let mut u = m.reference_state();
    for _ in 0..30 {
        let mut r = vec![0.0; n];
        let mut vals = vec![0.0; m.tangent_pattern().len()];
        m.assemble(
            &u,
            kappa,
            Assembly {
                residual: Some(&mut r),
                tangent: Some(&mut vals),
                residual_kappa: None,
            },
        );
        let k = dense(n, m.tangent_pattern(), &vals);
        let x = solve_dense(k, r.iter().map(|v| -v).collect());
        let step = x
            .iter()
            .zip(m.unknown_scales())
            .map(|(d, s)| (d / s).abs())
            .fold(0.0, f64::max);
        u.iter_mut().zip(&x).for_each(|(a, d)| *a += d);
        if step < 1e-13 {
            return u;
        }
    }
    panic!("Newton did not converge")
}

/// x with K x = b, by Gaussian elimination with partial pivoting.
#[allow(dead_code)]
pub fn solve_dense(mut k: Vec<Vec<f64>>, mut x: Vec<f64>) -> Vec<f64> {
    let n = x.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&a, &b| k[a][col].abs().total_cmp(&k[b][col].abs()))
            .unwrap();
        k.swap(col, piv);
        x.swap(col, piv);
        for row in col + 1..n {
            let f = k[row][col] / k[col][col];
            for j in col..n {
                k[row][j] -= f * k[col][j];
            }
            x[row] -= f * x[col];
        }
    }
    for col in (0..n).rev() {
        let v = (col + 1..n).map(|j| k[col][j] * x[j]).sum::<f64>();
        x[col] = (x[col] - v) / k[col][col];
    }
    x
}
