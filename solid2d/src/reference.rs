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

/// The 7-node triangle P2+ (gmsh's Tri6 plus a centroid bubble node) on the reference
/// triangle (0,0), (1,0), (0,1): with barycentrics L and the bubble B = 27 L1 L2 L3,
/// corners L_i (2 L_i - 1) + B/9, edge midpoints 4 L_i L_j - 4B/9, centre B. Paired with a
/// discontinuous P1 pressure it is the Crouzeix-Raviart element, inf-sup stable.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tri7;

impl ReferenceElement for Tri7 {
    fn nodes(&self) -> usize {
        7
    }
    fn basis(&self, xi: f64, eta: f64, n: &mut [f64], dn: &mut [[f64; 2]]) {
        let l = [1.0 - xi - eta, xi, eta];
        let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
        let b = 27.0 * l[0] * l[1] * l[2];
        let db = [
            27.0 * (dl[0][0] * l[1] * l[2] + l[0] * dl[1][0] * l[2] + l[0] * l[1] * dl[2][0]),
            27.0 * (dl[0][1] * l[1] * l[2] + l[0] * dl[1][1] * l[2] + l[0] * l[1] * dl[2][1]),
        ];
        for i in 0..3 {
            n[i] = l[i] * (2.0 * l[i] - 1.0) + b / 9.0;
            for k in 0..2 {
                dn[i][k] = dl[i][k] * (4.0 * l[i] - 1.0) + db[k] / 9.0;
            }
        }
        for (m, (i, j)) in [(0usize, 1usize), (1, 2), (2, 0)].into_iter().enumerate() {
            n[3 + m] = 4.0 * l[i] * l[j] - 4.0 * b / 9.0;
            for k in 0..2 {
                dn[3 + m][k] = 4.0 * (dl[i][k] * l[j] + l[i] * dl[j][k]) - 4.0 * db[k] / 9.0;
            }
        }
        n[6] = b;
        dn[6] = db;
    }
    /// The 7-point rule of degree 5 (Dunavant 1985).
    fn quadrature(&self) -> Vec<(f64, f64, f64)> {
        let (a, b) = (0.059_715_871_789_770, 0.470_142_064_105_115);
        let (c, d) = (0.797_426_985_353_087, 0.101_286_507_323_456);
        let (w0, w1, w2) = (0.1125, 0.066_197_076_394_253, 0.062_969_590_272_413_5);
        vec![
            (1.0 / 3.0, 1.0 / 3.0, w0),
            (b, b, w1),
            (a, b, w1),
            (b, a, w1),
            (d, d, w2),
            (c, d, w2),
            (d, c, w2),
        ]
    }
}

/// The reference coordinates of the Tri7 nodes.
pub fn tri7_node_coords() -> [(f64, f64); 7] {
    [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (0.5, 0.0),
        (0.5, 0.5),
        (0.0, 0.5),
        (1.0 / 3.0, 1.0 / 3.0),
    ]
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
    fn tri7_interpolates_and_integrates() {
        let e = Tri7;
        let mut n = [0.0; 7];
        let mut dn = [[0.0; 2]; 7];
        for (a, &(x, y)) in tri7_node_coords().iter().enumerate() {
            e.basis(x, y, &mut n, &mut dn);
            for (b, v) in n.iter().enumerate() {
                assert!(
                    (v - if a == b { 1.0 } else { 0.0 }).abs() < 1e-14,
                    "node {a} basis {b}: {v}"
                );
            }
        }
        // Gradients against central differences.
        let (x0, y0, h) = (0.21, 0.33, 1e-6);
        e.basis(x0, y0, &mut n, &mut dn);
        let (mut np, mut nm) = ([0.0; 7], [0.0; 7]);
        let mut scratch = [[0.0; 2]; 7];
        e.basis(x0 + h, y0, &mut np, &mut scratch);
        e.basis(x0 - h, y0, &mut nm, &mut scratch);
        for a in 0..7 {
            assert!(((np[a] - nm[a]) / (2.0 * h) - dn[a][0]).abs() < 1e-8);
        }
        // The rule integrates x^i y^j, i + j <= 5, exactly: Int = i! j! / (i + j + 2)!.
        let fact = |k: u32| (1..=k).map(|v| v as f64).product::<f64>();
        for i in 0..=5u32 {
            for j in 0..=(5 - i) {
                let q: f64 = e
                    .quadrature()
                    .iter()
                    .map(|&(x, y, w)| w * x.powi(i as i32) * y.powi(j as i32))
                    .sum();
                let exact = fact(i) * fact(j) / fact(i + j + 2);
                assert!((q - exact).abs() < 1e-14, "x^{i} y^{j}");
            }
        }
    }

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
