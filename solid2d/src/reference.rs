//! Reference elements: nodes, basis functions and their gradients on the reference cell,
//! and quadrature rules as data.
//!
//! Node order is gmsh's (and VTK's): corners counter-clockwise, then edge midpoints
//! starting with edge 0-1, then the centre (Qua9).

/// A reference element: fills caller-owned buffers with basis values and gradients.
pub trait ReferenceElement {
    /// Number of nodes.
    fn nodes(&self) -> usize;
    /// Basis values at (xi, eta) into `n`, gradients d/dxi, d/deta into `dn`.
    fn basis(&self, xi: f64, eta: f64, n: &mut [f64], dn: &mut [[f64; 2]]);
    /// Quadrature points (xi, eta) and weights exact for the element's mass matrix.
    fn quadrature(&self) -> Vec<(f64, f64, f64)>;
}

/// The 9-node biquadratic quadrilateral on [-1, 1]^2.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quad9;

/// 1D quadratic Lagrange basis on nodes (-1, 0, 1), as (values, derivatives).
fn lagrange2(t: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)],
        [t - 0.5, -2.0 * t, t + 0.5],
    )
}

/// (i, j) positions in the 1D node sets (0: -1, 1: 0, 2: +1) of the Qua9 nodes.
const QUAD9_IJ: [(usize, usize); 9] = [
    (0, 0),
    (2, 0),
    (2, 2),
    (0, 2),
    (1, 0),
    (2, 1),
    (1, 2),
    (0, 1),
    (1, 1),
];

impl ReferenceElement for Quad9 {
    fn nodes(&self) -> usize {
        9
    }
    fn basis(&self, xi: f64, eta: f64, n: &mut [f64], dn: &mut [[f64; 2]]) {
        let (lx, dx) = lagrange2(xi);
        let (ly, dy) = lagrange2(eta);
        for (a, &(i, j)) in QUAD9_IJ.iter().enumerate() {
            n[a] = lx[i] * ly[j];
            dn[a] = [dx[i] * ly[j], lx[i] * dy[j]];
        }
    }
    fn quadrature(&self) -> Vec<(f64, f64, f64)> {
        gauss_square(3)
    }
}

/// The reference coordinates of the Qua9 nodes.
pub fn quad9_node_coords() -> [(f64, f64); 9] {
    QUAD9_IJ.map(|(i, j)| (i as f64 - 1.0, j as f64 - 1.0))
}

/// Tensor Gauss-Legendre rule with n points per direction on [-1, 1]^2.
pub fn gauss_square(n: usize) -> Vec<(f64, f64, f64)> {
    let g = gauss_1d(n);
    let mut out = Vec::with_capacity(n * n);
    for &(x, wx) in &g {
        for &(y, wy) in &g {
            out.push((x, y, wx * wy));
        }
    }
    out
}

/// Gauss-Legendre points on [-1, 1], n in 1..=4.
pub fn gauss_1d(n: usize) -> Vec<(f64, f64)> {
    match n {
        1 => vec![(0.0, 2.0)],
        2 => {
            let a = 1.0 / 3f64.sqrt();
            vec![(-a, 1.0), (a, 1.0)]
        }
        3 => {
            let a = (0.6f64).sqrt();
            vec![(-a, 5.0 / 9.0), (0.0, 8.0 / 9.0), (a, 5.0 / 9.0)]
        }
        4 => vec![
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ],
        _ => panic!("gauss_1d: n = {n} not in 1..=4 (programmer error)"),
    }
}

/// Quadratic basis on the 3-node edge (-1, 1, 0 in gmsh's Lin3 order: ends, then middle).
pub fn edge3_basis(t: f64) -> ([f64; 3], [f64; 3]) {
    let (l, d) = lagrange2(t);
    ([l[0], l[2], l[1]], [d[0], d[2], d[1]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad9_is_a_partition_of_unity_and_interpolates() {
        let e = Quad9;
        let mut n = [0.0; 9];
        let mut dn = [[0.0; 2]; 9];
        for (a, &(x, y)) in quad9_node_coords().iter().enumerate() {
            e.basis(x, y, &mut n, &mut dn);
            for (b, v) in n.iter().enumerate() {
                assert!((v - if a == b { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        e.basis(0.3, -0.7, &mut n, &mut dn);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let sx: f64 = dn.iter().map(|g| g[0]).sum();
        assert!(sx.abs() < 1e-14);
        // Reproduces f = xi^2 eta + 2 eta^2 and its gradient.
        let f = |x: f64, y: f64| x * x * y + 2.0 * y * y;
        let c = quad9_node_coords();
        let v: f64 = (0..9).map(|a| n[a] * f(c[a].0, c[a].1)).sum();
        let gx: f64 = (0..9).map(|a| dn[a][0] * f(c[a].0, c[a].1)).sum();
        assert!((v - f(0.3, -0.7)).abs() < 1e-14 && (gx - 2.0 * 0.3 * -0.7).abs() < 1e-14);
    }
}
