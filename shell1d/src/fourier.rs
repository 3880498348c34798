//! Non-axisymmetric stability: the second variation of the two-dimensional Koiter energy
//! at an axisymmetric state, for the Fourier perturbation
//!
//! ```text
//! dx = a(S) cos(n t) e_r + b(S) sin(n t) e_t + c(S) cos(n t) e_z,
//! ```
//!
//! integrated exactly over the azimuth t: one symmetric operator K_n per harmonic.
//!
//! In the frame rotating with t, the surface is y(S, t) = (r + a C, b S_n, z + c C)
//! (C = cos nt, S_n = sin nt) and its derivative vectors are
//! g_S = y_S, g_t = y_t + J y, g_SS = y_SS, g_St = y_St + J y_S, g_tt = y_tt + 2 J y_t + J^2 y
//! with J the rotation generator (J e_r = e_t). The energy density is a function w(g) of
//! these 15 components, and the perturbation enters g linearly: dg = G_c C + G_s S_n. So
//! the second variation is exactly
//!
//! ```text
//! d2U = Int [ (pi or 2 pi) G_c^T w_gg G_c + pi G_s^T w_gg G_s ] r0 dS      (n >= 1 / n = 0)
//! ```
//!
//! with w_gg the Hessian at the axisymmetric state (independent of t): no azimuthal
//! quadrature is involved. The 2D density uses the mixed (physical) components of the
//! membrane and bending strains with the reference metric, MODEL.md section 3 extended by
//! the shear / twist terms 2 (1 - nu) E_12^2 and 2 (1 - nu) K_12^2.
//!
//! Perturbation dofs per node: (a, a', b, b', c, c'), Hermite in S. Pole conditions (smooth
//! fields at the axis): n = 0: a = 0, b absent, c' = 0, c held when the edge is free;
//! n = 1: b = -a, c = 0; n = 2: a = b = c = c' = 0, b' = -a'; n >= 3: all zero. Edge:
//! hinged a = b = c = 0; clamped also b' = 0 and a' sin theta + c' cos theta = 0. At the
//! active/passive interface the perturbation is C1 (its stretch cannot jump there: a
//! first-order consistency error for edge and bulk caps, exact for the full cap).

use nalgebra::SMatrix;

use crate::hermite::hermite_basis;
use crate::jet::{Jet, Real};
use crate::model::ShellModel;
use crate::params::Support;
use crate::strains::{RefPoint, Section};

/// Local perturbation dofs of an element: (a, a', b, b', c, c') at both ends.
const NL: usize = 12;

/// The 2D Koiter energy density (N/mm) from the rotating-frame derivative vectors
/// g = (g_xi, g_t, g_xixi, g_xit, g_tt) in the element coordinate xi.
pub fn density_2d<T: Real>(g: &[T; 15], p: &RefPoint, kappa: f64, sec: &Section) -> T {
    let v = |k: usize| [g[3 * k], g[3 * k + 1], g[3 * k + 2]];
    let dot = |x: [T; 3], y: [T; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (gx, gt, gxx, gxt, gtt) = (v(0), v(1), v(2), v(3), v(4));
    let (j2, r02) = (p.j0 * p.j0, p.r0 * p.r0);
    let e11 = (dot(gx, gx) - j2) * (0.5 / j2);
    let e22 = (dot(gt, gt) - r02) * (0.5 / r02);
    let e12 = dot(gx, gt) * (0.5 / (p.j0 * p.r0));
    // Inward unit normal n = -(g_xi x g_t) / |g_xi x g_t|.
    let m = [
        gx[1] * gt[2] - gx[2] * gt[1],
        gx[2] * gt[0] - gx[0] * gt[2],
        gx[0] * gt[1] - gx[1] * gt[0],
    ];
    let inv = dot(m, m).sqrt().recip() * -1.0;
    let n = [m[0] * inv, m[1] * inv, m[2] * inv];
    let k11 = dot(gxx, n) * (1.0 / j2) - p.bs0 + kappa;
    let k22 = dot(gtt, n) * (1.0 / r02) - p.bt0 + kappa;
    let k12 = dot(gxt, n) * (1.0 / (p.j0 * p.r0));
    let nu = sec.nu;
    let wm = (e11 * e11 + e22 * e22 + e11 * e22 * (2.0 * nu) + e12 * e12 * (2.0 * (1.0 - nu)))
        * (0.5 * sec.c);
    let wb = (k11 * k11 + k22 * k22 + k11 * k22 * (2.0 * nu) + k12 * k12 * (2.0 * (1.0 - nu)))
        * (0.5 * sec.d);
    wm + wb
}

/// The volume density of a follower pressure's potential p V, per dxi dt, in the rotating
/// frame: V = Int Int F . (x_xi x x_t) with F = (x, y, 0)/2 (divergence 1, and no flux
/// through a horizontal base plane), so v = (y1 m1 + y2 m2)/2 with m = g_xi x g_t.
/// Axisymmetric, Int v dt = -pi r^2 z_xi: the 1D potential of [`crate::loads`].
pub fn volume_density<T: Real>(y1: T, y2: T, gx: [T; 3], gt: [T; 3]) -> T {
    let m1 = gx[1] * gt[2] - gx[2] * gt[1];
    let m2 = gx[2] * gt[0] - gx[0] * gt[2];
    (y1 * m1 + y2 * m2) * 0.5
}

/// One local dof's global image: unknown index and coefficient.
type Image = Option<(usize, f64)>;

/// The operator K_n of one harmonic on the model's mesh.
#[derive(Clone, Debug)]
pub struct Harmonic {
    pub n: usize,
    pub ndof: usize,
    /// Lower-triangle positions of the stream, as for the axisymmetric tangent.
    pub pattern: Vec<(usize, usize)>,
    /// Per element: the 12 local dofs' images and the element's stream offset.
    maps: Vec<([Image; NL], usize)>,
    /// Per element: (local p, local q, stream index, coefficient) of every local pair that
    /// lands in the lower triangle, computed once with the pattern.
    scatter: Vec<Vec<(usize, usize, usize, f64)>>,
}

/// Per-node perturbation unknowns (a, a', b, b', c, c') images for harmonic n.
fn node_images(
    n: usize,
    kind: NodeKind,
    theta: f64,
    next: &mut dyn FnMut() -> usize,
) -> [Image; 6] {
    let mut f = || Some((next(), 1.0));
    match kind {
        NodeKind::Pole { c_held } => match n {
            0 => {
                let ap = f();
                let c = if c_held { None } else { f() };
                [None, ap, None, None, c, None]
            }
            1 => {
                let a = f();
                let (ap, bp, cp) = (f(), f(), f());
                [a, ap, a.map(|(i, _)| (i, -1.0)), bp, None, cp]
            }
            2 => {
                let ap = f();
                [None, ap, None, ap.map(|(i, _)| (i, -1.0)), None, None]
            }
            _ => [None; 6],
        },
        NodeKind::Inner => {
            if n == 0 {
                let (a, ap, c, cp) = (f(), f(), f(), f());
                [a, ap, None, None, c, cp]
            } else {
                std::array::from_fn(|_| f())
            }
        }
        NodeKind::Edge(support) => {
            let bfree = n != 0;
            match support {
                Support::Free => {
                    if bfree {
                        std::array::from_fn(|_| f())
                    } else {
                        let (a, ap, c, cp) = (f(), f(), f(), f());
                        [a, ap, None, None, c, cp]
                    }
                }
                Support::Hinged => {
                    let (ap, bp, cp) = (f(), if bfree { f() } else { None }, f());
                    [None, ap, None, bp, None, cp]
                }
                Support::Clamped => {
                    // No rotation of the tangent: a' sin(theta) + c' cos(theta) = 0, b' = 0.
                    let ap = f();
                    let (s, c) = theta.sin_cos();
                    [None, ap, None, None, None, ap.map(|(i, _)| (i, -s / c))]
                }
            }
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum NodeKind {
    Pole { c_held: bool },
    Inner,
    Edge(Support),
}

impl Harmonic {
    /// The local element dofs (a, a', b, b', c, c' at both ends) of a vector of this
    /// harmonic's unknowns, per element.
    pub fn local_values(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.maps
            .iter()
            .map(|(img, _)| {
                img.iter()
                    .map(|i| i.map_or(0.0, |(g, c)| c * x[g]))
                    .collect()
            })
            .collect()
    }
}

impl ShellModel {
    /// The dof map and tangent pattern of harmonic `n`.
    pub fn harmonic(&self, n: usize) -> Harmonic {
        let nn = self.nodes_s.len();
        let mut count = 0;
        let mut next = || {
            count += 1;
            count - 1
        };
        let support = self.params.support;
        let nodes: Vec<[Image; 6]> = (0..nn)
            .map(|i| {
                let kind = if i == 0 {
                    NodeKind::Pole {
                        c_held: support == Support::Free,
                    }
                } else if i == nn - 1 {
                    NodeKind::Edge(support)
                } else {
                    NodeKind::Inner
                };
                node_images(n, kind, self.params.theta, &mut next)
            })
            .collect();
        let mut pattern = Vec::new();
        let mut maps = Vec::new();
        let mut scatter = Vec::new();
        for e in 0..nn - 1 {
            let mut img = [None; NL];
            img[..6].copy_from_slice(&nodes[e]);
            img[6..].copy_from_slice(&nodes[e + 1]);
            let off = pattern.len();
            let globals: Vec<usize> = {
                let mut g: Vec<usize> = img.iter().flatten().map(|x| x.0).collect();
                g.sort_unstable();
                g.dedup();
                g
            };
            for &i in &globals {
                for &j in &globals {
                    if i >= j {
                        pattern.push((i, j));
                    }
                }
            }
            let mut table = Vec::new();
            let pos = |gi: usize, gj: usize| -> usize {
                // Row-major lower triangle of the element block, as pushed above.
                let mut p = 0;
                for &x in &globals {
                    for &y in &globals {
                        if x >= y {
                            if x == gi && y == gj {
                                return p;
                            }
                            p += 1;
                        }
                    }
                }
                unreachable!("a pair of the element's own unknowns")
            };
            for (lp, ip) in img.iter().enumerate() {
                let Some((gi, ci)) = ip else { continue };
                for (lq, iq) in img.iter().enumerate() {
                    let Some((gj, cj)) = iq else { continue };
                    if gi >= gj {
                        table.push((lp, lq, off + pos(*gi, *gj), ci * cj));
                    }
                }
            }
            scatter.push(table);
            maps.push((img, off));
        }
        Harmonic {
            n,
            ndof: count,
            pattern,
            maps,
            scatter,
        }
    }

    /// The stream values of K_n at the axisymmetric state `u` under the stimulus `kappa`:
    /// the second variation of the strain energy (a pressure's load stiffness is not
    /// included yet).
    pub fn harmonic_tangent(&self, h: &Harmonic, u: &[f64], kappa: f64) -> Vec<f64> {
        self.harmonic_tangents(std::slice::from_ref(h), u, kappa)
            .pop()
            .unwrap()
    }

    /// K_n for several harmonics at once: the 15 x 15 Hessian of the 2D density at each
    /// Gauss point does not depend on n and is computed once.
    pub fn harmonic_tangents(&self, hs: &[Harmonic], u: &[f64], kappa: f64) -> Vec<Vec<f64>> {
        let p = if self.loads.pressure_kind == crate::params::PressureKind::Follower {
            self.loads.pressure
        } else {
            0.0
        };
        self.harmonic_tangents_with(hs, u, kappa, p)
    }

    /// As [`ShellModel::harmonic_tangents`] with a follower pressure `pressure` (MPa,
    /// positive inward): its load stiffness p d2V is included (a dead pressure, linear in
    /// the displacement, has none). On a free edge V closes the cap with a horizontal base,
    /// as the axisymmetric model's sealed cap.
    pub fn harmonic_tangents_with(
        &self,
        hs: &[Harmonic],
        u: &[f64],
        kappa: f64,
        pressure: f64,
    ) -> Vec<Vec<f64>> {
        let mut all: Vec<Vec<f64>> = hs.iter().map(|h| vec![0.0; h.pattern.len()]).collect();
        let sec_a = Section::new(self.params.e_active, self.params.h, self.params.nu);
        let sec_p = Section::new(self.params.e_passive, self.params.h, self.params.nu);
        for e in 0..self.n_elements() {
            let a = self.element_dofs(e, u);
            let le = self.element_length(e);
            let s_a = self.nodes_s[e];
            let a_ref = crate::model::reference_element_dofs(self.params.radius, s_a, s_a + le);
            let active = self.element_active(e);
            let sec = if active { sec_a } else { sec_p };
            let mut ks = vec![SMatrix::<f64, NL, NL>::zeros(); hs.len()];
            for (xi, w) in crate::hermite::gauss_legendre(self.params.gauss_points) {
                let b = hermite_basis(xi, le);
                let q = |v: &[f64], d: &[f64; 4], off: usize| {
                    d[0] * v[off] + d[1] * v[off + 1] + d[2] * v[off + 4] + d[3] * v[off + 5]
                };
                let av: Vec<f64> = a.iter().copied().collect();
                let ar: Vec<f64> = a_ref.iter().copied().collect();
                let (r, rx, rxx, zx, zxx) = (
                    q(&av, &b.n, 0),
                    q(&av, &b.d1, 0),
                    q(&av, &b.d2, 0),
                    q(&av, &b.d1, 2),
                    q(&av, &b.d2, 2),
                );
                let refp = RefPoint::from_reference([
                    q(&ar, &b.n, 0),
                    q(&ar, &b.d1, 0),
                    q(&ar, &b.d2, 0),
                    q(&ar, &b.d1, 2),
                    q(&ar, &b.d2, 2),
                ]);
                let psi = (s_a + xi * le) / self.params.radius;
                let kl = if active {
                    kappa * self.params.profile_factor(psi)
                } else {
                    0.0
                };
                let g0 = [
                    rx, 0.0, zx, 0.0, r, 0.0, rxx, 0.0, zxx, 0.0, rx, 0.0, -r, 0.0, 0.0,
                ];
                let gj: [Jet<15>; 15] = std::array::from_fn(|i| Jet::<15>::variable(g0[i], i));
                let wj = density_2d(&gj, &refp, kl, &sec);
                let hmat = SMatrix::<f64, 15, 15>::from_fn(|i, j| wj.h[i][j]);
                let r0j0 = refp.r0 * refp.j0 * w;
                for (hk, kk) in hs.iter().zip(ks.iter_mut()) {
                    let (gc, gs) = perturbation_maps(hk.n as f64, &b);
                    let pi = std::f64::consts::PI;
                    let azimuth = if hk.n == 0 { 2.0 * pi } else { pi };
                    *kk += gc.transpose() * hmat * gc * (azimuth * r0j0);
                    if hk.n != 0 {
                        *kk += gs.transpose() * hmat * gs * (pi * r0j0);
                    }
                }
            }
            // The pressure's volume term, with the 5-point rule that integrates it exactly
            // (as the axisymmetric model does): Hessian in (y1, y2, g_xi, g_t).
            if pressure != 0.0 {
                for (xi, w) in crate::hermite::gauss_legendre(5) {
                    let b = hermite_basis(xi, le);
                    let q = |v: &[f64], d: &[f64; 4], off: usize| {
                        d[0] * v[off] + d[1] * v[off + 1] + d[2] * v[off + 4] + d[3] * v[off + 5]
                    };
                    let av: Vec<f64> = a.iter().copied().collect();
                    let (r, rx, zx) = (q(&av, &b.n, 0), q(&av, &b.d1, 0), q(&av, &b.d1, 2));
                    let v0 = [r, 0.0, rx, 0.0, zx, 0.0, r, 0.0];
                    let j: [Jet<8>; 8] = std::array::from_fn(|i| Jet::<8>::variable(v0[i], i));
                    let vj = volume_density(j[0], j[1], [j[2], j[3], j[4]], [j[5], j[6], j[7]]);
                    let hv = SMatrix::<f64, 8, 8>::from_fn(|i, k| vj.h[i][k]) * (pressure * w);
                    for (hk, kk) in hs.iter().zip(ks.iter_mut()) {
                        let (gc, gs) = perturbation_maps(hk.n as f64, &b);
                        let (yc, ys) = volume_maps(&gc, &gs, &b);
                        let pi = std::f64::consts::PI;
                        if hk.n == 0 {
                            *kk += yc.transpose() * hv * yc * (2.0 * pi);
                        } else {
                            *kk += (yc.transpose() * hv * yc + ys.transpose() * hv * ys) * pi;
                        }
                    }
                }
            }
            for ((h, k), vals) in hs.iter().zip(&ks).zip(all.iter_mut()) {
                scatter(h, e, k, vals);
            }
        }
        all
    }
}

/// G_c, G_s (15 x 12): the perturbation's contribution to the derivative vectors, over the
/// local dofs (a, a', b, b', c, c') at both ends, for harmonic n at one point.
fn perturbation_maps(
    nf: f64,
    b: &crate::hermite::HermiteBasis,
) -> (SMatrix<f64, 15, NL>, SMatrix<f64, 15, NL>) {
    let mut gc = SMatrix::<f64, 15, NL>::zeros();
    let mut gs = SMatrix::<f64, 15, NL>::zeros();
    for end in 0..2 {
        for d in 0..2 {
            let fun = 2 * end + d;
            let (nv, n1, n2) = (b.n[fun], b.d1[fun], b.d2[fun]);
            let (ia, ib, ic) = (6 * end + d, 6 * end + 2 + d, 6 * end + 4 + d);
            // dg_xi = (a_xi C, b_xi S, c_xi C)
            gc[(0, ia)] += n1;
            gs[(1, ib)] += n1;
            gc[(2, ic)] += n1;
            // dg_t = ((-n a - b) S, (n b + a) C, -n c S)
            gs[(3, ia)] += -nf * nv;
            gs[(3, ib)] += -nv;
            gc[(4, ib)] += nf * nv;
            gc[(4, ia)] += nv;
            gs[(5, ic)] += -nf * nv;
            // dg_xixi = (a_xixi C, b_xixi S, c_xixi C)
            gc[(6, ia)] += n2;
            gs[(7, ib)] += n2;
            gc[(8, ic)] += n2;
            // dg_xit = ((-n a_xi - b_xi) S, (n b_xi + a_xi) C, -n c_xi S)
            gs[(9, ia)] += -nf * n1;
            gs[(9, ib)] += -n1;
            gc[(10, ib)] += nf * n1;
            gc[(10, ia)] += n1;
            gs[(11, ic)] += -nf * n1;
            // dg_tt = ((-n^2 a - 2n b - a) C, (-n^2 b - 2n a - b) S, -n^2 c C)
            gc[(12, ia)] += -(nf * nf + 1.0) * nv;
            gc[(12, ib)] += -2.0 * nf * nv;
            gs[(13, ib)] += -(nf * nf + 1.0) * nv;
            gs[(13, ia)] += -2.0 * nf * nv;
            gc[(14, ic)] += -nf * nf * nv;
        }
    }
    (gc, gs)
}

/// The perturbation of (y1, y2, g_xi, g_t) (8 x 12, C and S parts) from that of g.
fn volume_maps(
    gc: &SMatrix<f64, 15, NL>,
    gs: &SMatrix<f64, 15, NL>,
    b: &crate::hermite::HermiteBasis,
) -> (SMatrix<f64, 8, NL>, SMatrix<f64, 8, NL>) {
    let mut yc = SMatrix::<f64, 8, NL>::zeros();
    let mut ys = SMatrix::<f64, 8, NL>::zeros();
    for end in 0..2 {
        for d in 0..2 {
            let fun = 2 * end + d;
            yc[(0, 6 * end + d)] += b.n[fun]; // y1 = a C
            ys[(1, 6 * end + 2 + d)] += b.n[fun]; // y2 = b S
        }
    }
    for row in 0..6 {
        for col in 0..NL {
            yc[(2 + row, col)] = gc[(row, col)];
            ys[(2 + row, col)] = gs[(row, col)];
        }
    }
    (yc, ys)
}

/// Adds element `e`'s local K into the harmonic's stream through its dof images.
fn scatter(h: &Harmonic, e: usize, k: &SMatrix<f64, NL, NL>, vals: &mut [f64]) {
    for &(p, q, at, c) in &h.scatter[e] {
        vals[at] += c * k[(p, q)];
    }
}
