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
//! membrane and bending strains with the reference metric, docs/MODEL.md §3 extended by
//! the shear / twist terms 2 (1 - nu) E_12^2 and 2 (1 - nu) K_12^2.
//!
//! Perturbation dofs per node: (a, a', b, b', c, c'), Hermite in S. Pole conditions (smooth
//! fields at the axis): n = 0: a = 0, b absent, c' = 0, c held when the edge is free;
//! n = 1: b = -a, c = 0; n = 2: a = b = c = c' = 0, b' = -a'; n >= 3: all zero. Edge:
//! hinged a = b = c = 0; clamped also a' sin Phi0 + c' cos Phi0 = 0 (no normal
//! slope; b' free), Phi0 the edge's reference tangent angle (theta on the sphere). At the
//! active/passive interface (split stretch) the position and the rotation are common to
//! both sides and the stretch and the in-plane shear b' may jump ([`InterfaceFactors`]).

use nalgebra::SMatrix;

use crate::hermite::hermite_basis;
use crate::jet::Jet;
use crate::model::{Loads, ShellModel};
use crate::params::Support;

pub use crate::density2d::{density_2d, density_2d_hessian, volume_density};

/// Local perturbation dofs of an element: (a, a', b, b', c, c') at both ends.
pub(crate) const NL: usize = 12;

/// One term of a local dof's global image: unknown, constant coefficient, and the index
/// of a state-dependent factor in [`InterfaceFactors`] (0: the factor 1).
#[derive(Clone, Copy, Debug)]
struct Link {
    dof: usize,
    coeff: f64,
    factor: usize,
}

/// A local dof's global image: up to two terms (two at the interface's a', c').
type Image = [Option<Link>; 2];

const NONE: Image = [None, None];

fn one(dof: usize, coeff: f64) -> Image {
    [
        Some(Link {
            dof,
            coeff,
            factor: 0,
        }),
        None,
    ]
}

/// The state-dependent coefficients of the interface's images, at the axisymmetric state's
/// tangent angle phi and stretches lambda-/+ there: [1, cos phi, -sin phi,
/// -lambda- sin phi, -lambda- cos phi, -lambda+ sin phi, -lambda+ cos phi]. With
/// (r', z') = lambda (cos phi, -sin phi) on each side, the perturbation of the meridian's
/// derivative is (a', c') = t (cos phi, -sin phi) + lambda omega (-sin phi, -cos phi):
/// the rotation omega is common to both sides, the stretch t (and the shear b') may jump,
/// as the split stretch of docs/MODEL.md §3.
#[derive(Clone, Copy, Debug)]
pub struct InterfaceFactors(pub [f64; 7]);

impl Default for InterfaceFactors {
    fn default() -> Self {
        InterfaceFactors([1.0; 7])
    }
}

/// (local p, local q, stream index, coefficient, factor of p, factor of q).
type ScatterEntry = (usize, usize, usize, f64, usize, usize);

/// The inputs of [`ShellModel::harmonic`]: the harmonic, the number of nodes, the edge
/// support, the split-stretch interface node and the edge's reference tangent angle (its
/// bits: theta on the sphere).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct HarmonicKey {
    pub n: usize,
    pub nodes: usize,
    pub support: crate::params::Support,
    pub split: Option<usize>,
    pub edge_angle_bits: u64,
}

/// The operator K_n of one harmonic on the model's mesh.
#[derive(Clone, Debug)]
pub struct Harmonic {
    pub n: usize,
    pub ndof: usize,
    /// Lower-triangle positions of the stream, as for the axisymmetric tangent.
    pub pattern: Vec<(usize, usize)>,
    /// Per element: the 12 local dofs' images and the element's stream offset.
    maps: Vec<([Image; NL], usize)>,
    /// Per element: (local p, local q, stream index, coefficient, factor of p, factor of
    /// q) of every term pair that lands in the lower triangle, computed once with the
    /// pattern.
    scatter: Vec<Vec<ScatterEntry>>,
    /// Stream positions of the interface constraint's terms, when there is a split
    /// interface.
    interface: Option<InterfaceSlots>,
}

/// Where [`InterfaceTerm`] adds into a harmonic's stream: (t-, omega), (t+, omega), and
/// for n >= 1 (b'-, a|b|c) and (b'+, a|b|c).
#[derive(Clone, Debug)]
struct InterfaceSlots {
    tm_omega: usize,
    tp_omega: usize,
    shear: Option<[[usize; 3]; 2]>,
}

/// Per-node perturbation unknowns (a, a', b, b', c, c') images for harmonic n, one term
/// each (every node but the interface).
fn single_images(
    n: usize,
    kind: NodeKind,
    theta: f64,
    next: &mut dyn FnMut() -> usize,
) -> [Option<(usize, f64)>; 6] {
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
        NodeKind::Inner | NodeKind::Interface => {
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
                    // The normal does not rotate: a' sin(Phi0) + c' cos(Phi0) = 0 (the
                    // meridional slope). b', the in-plane shear of the edge, stays free: a
                    // Kirchhoff-Love clamp prescribes the displacement and the normal slope
                    // only (holding b' too over-constrains the edge, and the bifurcation
                    // pressure then converges at order ~1.5 instead of 4).
                    let (ap, bp) = (f(), if bfree { f() } else { None });
                    let (s, c) = theta.sin_cos();
                    [None, ap, None, bp, None, ap.map(|(i, _)| (i, -s / c))]
                }
            }
        }
    }
}

/// The images of a node's (a, a', b, b', c, c') on its two sides (minus: the element
/// before it, plus: the element after it).
fn node_images(
    n: usize,
    kind: NodeKind,
    theta: f64,
    next: &mut dyn FnMut() -> usize,
) -> ([Image; 6], [Image; 6]) {
    if let NodeKind::Interface = kind {
        // Unknowns: n = 0: a, c, omega, t-, t+ (the axisymmetric r, z, phi, lambda-/+);
        // n >= 1: a, b, c, omega, t-, t+, b'-, b'+.
        let a = next();
        let b = (n != 0).then(&mut *next);
        let c = next();
        let omega = next();
        let (tm, tp) = (next(), next());
        let bp = (n != 0).then(|| (next(), next()));
        let link = |dof, factor| {
            Some(Link {
                dof,
                coeff: 1.0,
                factor,
            })
        };
        let side = |t: usize, bprime: Option<usize>, fr: usize, fz: usize| -> [Image; 6] {
            [
                one(a, 1.0),
                [link(t, 1), link(omega, fr)],
                b.map_or(NONE, |i| one(i, 1.0)),
                bprime.map_or(NONE, |i| one(i, 1.0)),
                one(c, 1.0),
                [link(t, 2), link(omega, fz)],
            ]
        };
        return (
            side(tm, bp.map(|x| x.0), 3, 4),
            side(tp, bp.map(|x| x.1), 5, 6),
        );
    }
    let single = single_images(n, kind, theta, next).map(|x| x.map_or(NONE, |(i, c)| one(i, c)));
    (single, single)
}

#[derive(Clone, Copy, Debug)]
enum NodeKind {
    Pole {
        c_held: bool,
    },
    Inner,
    /// The active/passive interface with a split stretch.
    Interface,
    Edge(Support),
}

impl Harmonic {
    /// Harmonic `n`'s dof map from harmonic `self.n`'s, both at least 3: the images of a
    /// node's perturbation unknowns depend on n only through n = 0, 1, 2 (the pole's
    /// conditions, the free b of n >= 1), so every harmonic n >= 3 has the same unknowns,
    /// pattern and scatter, and only n itself differs. None when either is below 3.
    pub fn renamed(&self, n: usize) -> Option<Harmonic> {
        (self.n >= 3 && n >= 3).then(|| Harmonic { n, ..self.clone() })
    }

    /// The stream index of the unknowns' pair (gi, gj) (any order) in element e's block.
    fn stream_index(&self, e: usize, gi: usize, gj: usize) -> usize {
        let (img, off) = &self.maps[e];
        let mut g: Vec<usize> = img.iter().flatten().flatten().map(|l| l.dof).collect();
        g.sort_unstable();
        g.dedup();
        let (hi, lo) = (gi.max(gj), gi.min(gj));
        let ix = g.binary_search(&hi).expect("an unknown of the element");
        let iy = g.binary_search(&lo).expect("an unknown of the element");
        off + ix * (ix + 1) / 2 + iy
    }

    /// The stream positions of the interface terms at node `i` (from the images of its
    /// two elements: minus-side B end a' = (t-, omega), plus-side A end a' = (t+, omega)).
    fn interface_slots(&self, i: usize) -> InterfaceSlots {
        let em = i - 1;
        let dof =
            |e: usize, l: usize, k: usize| self.maps[e].0[l][k].expect("an interface unknown").dof;
        let (tm, omega, tp) = (dof(em, 7, 0), dof(em, 7, 1), dof(i, 1, 0));
        let shear = (self.n != 0).then(|| {
            let abc = [dof(em, 6, 0), dof(em, 8, 0), dof(em, 10, 0)];
            let (bpm, bpp) = (dof(em, 9, 0), dof(i, 3, 0));
            [
                abc.map(|g| self.stream_index(em, bpm, g)),
                abc.map(|g| self.stream_index(i, bpp, g)),
            ]
        });
        InterfaceSlots {
            tm_omega: self.stream_index(em, tm, omega),
            tp_omega: self.stream_index(i, tp, omega),
            shear,
        }
    }

    /// The transpose of [`Harmonic::local_values`]: per-element vectors over the local
    /// dofs (a, a', b, b', c, c' at both ends; the derivatives of an energy with respect
    /// to them) summed into this harmonic's unknowns through their images.
    pub fn assemble_local(&self, local: &[[f64; NL]], factors: &InterfaceFactors) -> Vec<f64> {
        let mut x = vec![0.0; self.ndof];
        for ((img, _), le) in self.maps.iter().zip(local) {
            for (terms, &v) in img.iter().zip(le) {
                for l in terms.iter().flatten() {
                    x[l.dof] += l.coeff * factors.0[l.factor] * v;
                }
            }
        }
        x
    }

    /// Element `e`'s 12 local dofs as combinations (unknown, coefficient) of this
    /// harmonic's unknowns, the rows in `skip` left empty (the split interface's slopes,
    /// which the coupled shell parametrises itself; every other image is affine).
    pub(crate) fn element_images_except(&self, e: usize, skip: &[usize]) -> Vec<Vec<(usize, f64)>> {
        self.maps[e]
            .0
            .iter()
            .enumerate()
            .map(|(l, terms)| {
                if skip.contains(&l) {
                    return Vec::new();
                }
                terms
                    .iter()
                    .flatten()
                    .map(|t| {
                        assert_eq!(t.factor, 0, "an affine image off the interface's slopes");
                        (t.dof, t.coeff)
                    })
                    .collect()
            })
            .collect()
    }

    /// The split-stretch interface's unknowns at node `i` (n >= 1): (a, b, c, omega, t-,
    /// t+, b'-, b'+), read from the images of its two elements ([`node_images`]).
    pub(crate) fn split_unknowns(&self, i: usize) -> [usize; 8] {
        let dof = |e: usize, l: usize, k: usize| {
            self.maps[e].0[l][k]
                .expect("an unknown of the split interface")
                .dof
        };
        let em = i - 1;
        [
            dof(em, 6, 0),
            dof(em, 8, 0),
            dof(em, 10, 0),
            dof(em, 7, 1),
            dof(em, 7, 0),
            dof(i, 1, 0),
            dof(em, 9, 0),
            dof(i, 3, 0),
        ]
    }

    /// The local element dofs (a, a', b, b', c, c' at both ends) of a vector of this
    /// harmonic's unknowns, per element, with the interface factors of the state.
    pub fn local_values(&self, x: &[f64], factors: &InterfaceFactors) -> Vec<Vec<f64>> {
        self.maps
            .iter()
            .map(|(img, _)| {
                img.iter()
                    .map(|terms| {
                        terms
                            .iter()
                            .flatten()
                            .map(|l| l.coeff * factors.0[l.factor] * x[l.dof])
                            .sum()
                    })
                    .collect()
            })
            .collect()
    }
}

impl ShellModel {
    /// The interface factors of the state `u` (all 1 without a split-stretch interface).
    pub fn interface_factors(&self, u: &[f64]) -> InterfaceFactors {
        let dofs = self.interface_node.map(|i| self.node_dofs[i]);
        let Some(crate::model::NodeDofs::Interface {
            phi,
            lam_minus,
            lam_plus,
            ..
        }) = dofs
        else {
            return InterfaceFactors([1.0; 7]);
        };
        let (s, c) = u[phi].sin_cos();
        let (lm, lp) = (u[lam_minus], u[lam_plus]);
        InterfaceFactors([1.0, c, -s, -lm * s, -lm * c, -lp * s, -lp * c])
    }

    /// Everything [`ShellModel::harmonic`]`(n)` depends on: models with equal keys have
    /// equal harmonics, whatever their node positions, material or loads (so a sweep can
    /// build each once).
    pub fn harmonic_key(&self, n: usize) -> HarmonicKey {
        HarmonicKey {
            n,
            nodes: self.nodes_s.len(),
            support: self.params.support,
            split: self
                .interface_node
                .filter(|_| !self.params.continuous_stretch),
            edge_angle_bits: self.edge_tangent_angle().to_bits(),
        }
    }

    /// The dof map and tangent pattern of harmonic `n` (a function of
    /// [`ShellModel::harmonic_key`] only).
    pub fn harmonic(&self, n: usize) -> Harmonic {
        let nn = self.nodes_s.len();
        let mut count = 0;
        let mut next = || {
            count += 1;
            count - 1
        };
        let support = self.params.support;
        let split = self
            .interface_node
            .filter(|_| !self.params.continuous_stretch);
        let edge_angle = self.edge_tangent_angle();
        let nodes: Vec<([Image; 6], [Image; 6])> = (0..nn)
            .map(|i| {
                let kind = if i == 0 {
                    NodeKind::Pole {
                        c_held: support == Support::Free,
                    }
                } else if i == nn - 1 {
                    NodeKind::Edge(support)
                } else if Some(i) == split {
                    NodeKind::Interface
                } else {
                    NodeKind::Inner
                };
                node_images(n, kind, edge_angle, &mut next)
            })
            .collect();
        let mut pattern = Vec::new();
        let mut maps = Vec::new();
        let mut scatter = Vec::new();
        for e in 0..nn - 1 {
            let mut img = [NONE; NL];
            img[..6].copy_from_slice(&nodes[e].1);
            img[6..].copy_from_slice(&nodes[e + 1].0);
            let off = pattern.len();
            let globals: Vec<usize> = {
                let mut g: Vec<usize> = img.iter().flatten().flatten().map(|l| l.dof).collect();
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
            // Row-major lower triangle of the element block, as pushed above.
            let pos = |gi: usize, gj: usize| -> usize {
                let ix = globals
                    .binary_search(&gi)
                    .expect("an unknown of the element");
                let iy = globals
                    .binary_search(&gj)
                    .expect("an unknown of the element");
                ix * (ix + 1) / 2 + iy
            };
            for (lp, ip) in img.iter().enumerate() {
                for li in ip.iter().flatten() {
                    for (lq, iq) in img.iter().enumerate() {
                        for lj in iq.iter().flatten() {
                            if li.dof >= lj.dof {
                                table.push((
                                    lp,
                                    lq,
                                    off + pos(li.dof, lj.dof),
                                    li.coeff * lj.coeff,
                                    li.factor,
                                    lj.factor,
                                ));
                            }
                        }
                    }
                }
            }
            scatter.push(table);
            maps.push((img, off));
        }
        let mut h = Harmonic {
            n,
            ndof: count,
            pattern,
            maps,
            scatter,
            interface: None,
        };
        h.interface = split.map(|i| h.interface_slots(i));
        h
    }

    /// The stream values of K_n at the axisymmetric state `u` under the stimulus `kappa`
    /// and the model's held loads.
    pub fn harmonic_tangent(&self, h: &Harmonic, u: &[f64], kappa: f64) -> Vec<f64> {
        self.harmonic_tangents(std::slice::from_ref(h), u, kappa)
            .pop()
            .unwrap()
    }

    /// K_n for several harmonics at once under the model's held loads: the 15 x 15
    /// Hessian of the 2D density at each Gauss point does not depend on n and is computed
    /// once.
    pub fn harmonic_tangents(&self, hs: &[Harmonic], u: &[f64], kappa: f64) -> Vec<Vec<f64>> {
        self.harmonic_tangents_with(hs, u, kappa, &self.loads)
    }

    /// As [`ShellModel::harmonic_tangents`] under the loads `loads`, whose load stiffness
    /// is included: a follower pressure's p d2V (a dead pressure, linear in the
    /// displacement, has none; on a free edge V closes the cap with a horizontal base, as
    /// the axisymmetric model's sealed cap), and the edge moment's (below).
    ///
    /// The perturbation enters g through the field values phi = (a, a', a'', b, ..., c'')
    /// as dg = T_c(n) phi cos(nt) + T_s(n) phi sin(nt), T polynomial in n of degree 2, so
    /// K_n's element matrix is a polynomial of degree 4 in n whose coefficients
    /// ([`ElementMoments`]) are integrated once per state for every harmonic.
    ///
    /// The edge moment M is the conservative moment of the axisymmetric model, with
    /// potential Int_0^2pi r0(L) M phi(t) dt, phi(t) the angle of the edge tangent's
    /// projection on the meridian plane at azimuth t, atan2(-z_S, r_S): its second
    /// variation under (a', c') cos(nt) is (2 pi or pi) r0 M (a', c') phi'' (a', c')^T
    /// (n = 0 / n >= 1); b' (the in-plane shear) does not rotate it.
    pub fn harmonic_tangents_with<H: std::borrow::Borrow<Harmonic>>(
        &self,
        hs: &[H],
        u: &[f64],
        kappa: f64,
        loads: &Loads,
    ) -> Vec<Vec<f64>> {
        let mut all: Vec<Vec<f64>> = hs
            .iter()
            .map(|h| vec![0.0; h.borrow().pattern.len()])
            .collect();
        self.harmonic_tangents_into(hs, u, kappa, loads, &mut all);
        all
    }

    /// As [`ShellModel::harmonic_tangents_with`], into existing streams (one per
    /// harmonic, of its pattern's length; overwritten).
    pub fn harmonic_tangents_into<H: std::borrow::Borrow<Harmonic>>(
        &self,
        hs: &[H],
        u: &[f64],
        kappa: f64,
        loads: &Loads,
        out: &mut [Vec<f64>],
    ) {
        assert_eq!(hs.len(), out.len(), "one stream per harmonic");
        let state = self.state_moments(u, kappa, loads, hs);
        for (h, vals) in hs.iter().zip(out.iter_mut()) {
            self.harmonic_tangent_from(h.borrow(), &state, vals);
        }
    }

    /// What K_n needs from the axisymmetric state `u` under `kappa` and `loads`, for the
    /// harmonics `hs`: each element's polynomial-in-n coefficients (and, as harmonics
    /// n >= 3 share one dof map, their five coefficient streams), the interface factors
    /// and constraint multiplier, the edge moment's stiffness.
    pub fn state_moments<H: std::borrow::Borrow<Harmonic>>(
        &self,
        u: &[f64],
        kappa: f64,
        loads: &Loads,
        hs: &[H],
    ) -> StateMoments {
        let mut state = StateMoments::default();
        self.state_moments_into(u, kappa, loads, hs, &mut state);
        state
    }

    /// As [`ShellModel::state_moments`], reusing `state`'s storage.
    pub fn state_moments_into<H: std::borrow::Borrow<Harmonic>>(
        &self,
        u: &[f64],
        kappa: f64,
        loads: &Loads,
        hs: &[H],
        state: &mut StateMoments,
    ) {
        let with_n0 = hs.iter().any(|h| h.borrow().n == 0);
        let pressure = if loads.pressure_kind == crate::params::PressureKind::Follower {
            loads.pressure
        } else {
            0.0
        };
        state
            .elements
            .resize_with(self.n_elements(), ElementMoments::default);
        for (e, mom) in state.elements.iter_mut().enumerate() {
            mom.with_q = with_n0;
            self.element_moments(e, u, kappa, pressure, mom);
        }
        let edge_moment = (loads.edge_moment != 0.0).then(|| {
            let a = self.element_dofs(self.n_elements() - 1, u);
            // The edge's (r_S, z_S) and the Hessian of phi = atan2(-z_S, r_S) in them.
            let (x, y) = (a[5], a[7]);
            let rho4 = (x * x + y * y).powi(2);
            EdgeMomentTerm {
                coef: 2.0 * std::f64::consts::PI * self.edge_reference()[0] * loads.edge_moment,
                hxx: -2.0 * x * y / rho4,
                hyy: 2.0 * x * y / rho4,
                hxy: (x * x - y * y) / rho4,
            }
        });
        state.factors = self.interface_factors(u);
        state.interface = self.interface_term(u, kappa, loads);
        state.edge_moment = edge_moment;
        // The n >= 3 family's coefficient streams: sum over elements of c f f P_m.
        state.powers.clear();
        if let Some(h) = hs.iter().map(|h| h.borrow()).find(|h| h.n >= 3) {
            state.powers.resize(h.pattern.len(), [0.0; 5]);
            let f = &state.factors.0;
            for (e, mom) in state.elements.iter().enumerate() {
                for &(p, q, at, c, fp, fq) in &h.scatter[e] {
                    let x = &mom.packed[p * NL + q];
                    let w = c * f[fp] * f[fq];
                    for m in 0..5 {
                        state.powers[at][m] += w * x[m];
                    }
                }
            }
        }
    }

    /// K_n's stream for harmonic `h` from the state's moments (overwrites `vals`).
    pub fn harmonic_tangent_from(&self, h: &Harmonic, state: &StateMoments, vals: &mut Vec<f64>) {
        vals.clear();
        if h.n >= 3 && state.powers.len() == h.pattern.len() {
            let pi = std::f64::consts::PI;
            let nf = h.n as f64;
            let pw = [pi, pi * nf, pi * nf * nf, pi * nf.powi(3), pi * nf.powi(4)];
            vals.extend(
                state.powers.iter().map(|x| {
                    pw[0] * x[0] + pw[1] * x[1] + pw[2] * x[2] + pw[3] * x[3] + pw[4] * x[4]
                }),
            );
        } else {
            vals.resize(h.pattern.len(), 0.0);
            for (e, mom) in state.elements.iter().enumerate() {
                mom.scatter(h, e, &state.factors, vals);
            }
        }
        if let Some(it) = &state.interface {
            it.add(h, vals);
        }
        if let Some(em) = &state.edge_moment {
            let e = self.n_elements() - 1;
            // Local dofs of the edge end: a' = 7, c' = 11.
            let (ia, ic) = (7, 11);
            let f = if h.n == 0 { em.coef } else { 0.5 * em.coef };
            for &(p, q, at, c, _, _) in &h.scatter[e] {
                let k = match (p, q) {
                    (p, q) if p == ia && q == ia => em.hxx,
                    (p, q) if p == ic && q == ic => em.hyy,
                    (p, q) if (p == ia && q == ic) || (p == ic && q == ia) => em.hxy,
                    _ => continue,
                };
                vals[at] += c * f * k;
            }
        }
    }

    /// The interface constraint's data at the state `u` ([`InterfaceTerm`]); None
    /// without a split-stretch interface.
    fn interface_term(&self, u: &[f64], kappa: f64, loads: &Loads) -> Option<InterfaceTerm> {
        let ifc = self.split_interface(u)?;
        let force = self.element_force(ifc.node - 1, u, kappa, loads);
        let (sp, cp) = ifc.phi.sin_cos();
        Some(InterfaceTerm {
            m: (force[5] * -sp + force[7] * -cp) / ifc.lp,
            lm: ifc.lm,
            lp: ifc.lp,
            r: ifc.r,
            sp,
            cp,
        })
    }

    /// Element `e`'s axisymmetric internal force on its eight dofs (r, r', z, z' at both
    /// ends; N or N mm per unit of the dof) at the state `u` under `kappa` and a pressure
    /// of `loads` (the edge moment and the apex force act on nodes, not elements).
    pub(crate) fn element_force(
        &self,
        e: usize,
        u: &[f64],
        kappa: f64,
        loads: &Loads,
    ) -> crate::element::Vec8 {
        let a = self.element_dofs(e, u);
        let el = &self.elements[e];
        let mut ko = crate::element::ElementOutput::default();
        let want = crate::element::Want {
            residual: true,
            tangent: false,
            residual_kappa: false,
        };
        crate::element::element_kernel(&el.data, &a, kappa, want, &mut ko);
        let mut force = ko.residual;
        if loads.pressure != 0.0 {
            let a_ref = self.reference_dofs(e);
            crate::loads::add_pressure(
                el.data.le,
                &a,
                &a_ref,
                loads.pressure,
                loads.pressure_kind,
                &mut force,
                None,
            );
        }
        force
    }

    /// Element `e`'s K_m over its 12 local dofs (a, a', b, b', c, c' at both ends): the
    /// Hessian of the element's 2D energy (with a follower pressure's volume) in the
    /// amplitudes of harmonic m, at the axisymmetric state `u` under `kappa`.
    pub(crate) fn element_harmonic_matrix(
        &self,
        e: usize,
        u: &[f64],
        kappa: f64,
        loads: &Loads,
        m: usize,
    ) -> SMatrix<f64, NL, NL> {
        let pressure = if loads.pressure_kind == crate::params::PressureKind::Follower {
            loads.pressure
        } else {
            0.0
        };
        let mut mom = ElementMoments {
            with_q: m == 0,
            ..Default::default()
        };
        self.element_moments(e, u, kappa, pressure, &mut mom);
        let pi = std::f64::consts::PI;
        if m == 0 {
            return mom.q * (2.0 * pi);
        }
        let mf = m as f64;
        (0..5).fold(SMatrix::zeros(), |acc, p| {
            acc + mom.p[p] * (pi * mf.powi(p as i32))
        })
    }

    /// The polynomial-in-n coefficients of element `e`'s K_n at the state `u`, into `mom`.
    fn element_moments(
        &self,
        e: usize,
        u: &[f64],
        kappa: f64,
        pressure: f64,
        mom: &mut ElementMoments,
    ) {
        // The element's own Gauss-point data (B map, reference point, stimulus shape,
        // section) are those of the axisymmetric kernel.
        let el = &self.elements[e].data;
        let a = self.element_dofs(e, u);
        mom.clear();
        for gp in &el.points {
            let [r, rx, rxx, zx, zxx]: [f64; 5] = (gp.b * a).into();
            // The axisymmetric state's g: g_t = r e_t, g_xit = r_xi e_t, g_tt = -r e_r.
            let g0 = [
                rx, 0.0, zx, 0.0, r, 0.0, rxx, 0.0, zxx, 0.0, rx, 0.0, -r, 0.0, 0.0,
            ];
            let s_loc = kappa * gp.kappa_factor;
            let hess = density_2d_hessian(&g0, &gp.reference, s_loc, &gp.section_at(s_loc));
            // gp.weight carries 2 pi r0 J0; the azimuth's pi or 2 pi comes with n.
            let weight = gp.weight / (2.0 * std::f64::consts::PI);
            mom.add(&basis_of(&gp.b), &hess, &G_COS, &G_SIN, weight);
        }
        // The pressure's volume term, with the 5-point rule that integrates it exactly
        // (as the axisymmetric model does): Hessian in (y1, y2, g_xi, g_t).
        if pressure != 0.0 {
            for (xi, w) in crate::hermite::gauss_legendre(5) {
                let b = hermite_basis(xi, el.le);
                let basis = [b.n, b.d1, b.d2];
                let field = |d: usize, off: usize| {
                    (0..4)
                        .map(|f| basis[d][f] * a[4 * (f / 2) + off + f % 2])
                        .sum::<f64>()
                };
                let (r, rx, zx) = (field(0, 0), field(1, 0), field(1, 2));
                let v0 = [r, 0.0, rx, 0.0, zx, 0.0, r, 0.0];
                let j: [Jet<8>; 8] = std::array::from_fn(|i| Jet::<8>::variable(v0[i], i));
                let vj = volume_density(j[0], j[1], [j[2], j[3], j[4]], [j[5], j[6], j[7]]);
                mom.add(&basis, &vj.h, &V_COS, &V_SIN, pressure * w);
            }
        }
        mom.pack();
    }
}

/// Everything K_n needs from one axisymmetric state ([`ShellModel::state_moments`]).
#[derive(Default)]
pub struct StateMoments {
    elements: Vec<ElementMoments>,
    factors: InterfaceFactors,
    interface: Option<InterfaceTerm>,
    edge_moment: Option<EdgeMomentTerm>,
    /// The streams of P_0..P_4 in the dof map shared by the harmonics n >= 3.
    powers: Vec<[f64; 5]>,
}

/// The edge moment's stiffness: coefficient 2 pi r0 M and the Hessian of the edge angle
/// in the edge's (r', z').
struct EdgeMomentTerm {
    coef: f64,
    hxx: f64,
    hyy: f64,
    hxy: f64,
}

/// The curvature of the interface's constraint (the tangents of both sides and g_t
/// coplanar, c = (g_xi- x g_xi+) . g_t = 0) times its multiplier: at an equilibrium the
/// force of the minus side on its g_xi is mu lambda+ r nu, so with
/// M = R- . nu / lambda+ = 2 pi mu r (R- the minus element's axisymmetric force on its
/// end's (r', z')), the second variation gains
/// s M (t- lambda+ - t+ lambda-) omega + M/r (lambda+ b'- - lambda- b'+)
/// ((n a + b) sin phi + n c cos phi), s = 2 for n = 0 and 1 otherwise. For n = 0 this is
/// the axisymmetric tangent's own term from (r', z') = lambda (cos phi, -sin phi).
struct InterfaceTerm {
    m: f64,
    lm: f64,
    lp: f64,
    r: f64,
    sp: f64,
    cp: f64,
}

impl InterfaceTerm {
    fn add(&self, h: &Harmonic, vals: &mut [f64]) {
        let slots = h
            .interface
            .as_ref()
            .expect("a harmonic of the model with the interface");
        let (m, lm, lp) = (self.m, self.lm, self.lp);
        let s = if h.n == 0 { 2.0 } else { 1.0 };
        // K entries are half the quadratic form's cross coefficients.
        vals[slots.tm_omega] += 0.5 * s * m * lp;
        vals[slots.tp_omega] -= 0.5 * s * m * lm;
        if let Some(shear) = &slots.shear {
            let nf = h.n as f64;
            let ca = [nf * self.sp, self.sp, nf * self.cp];
            for (side, cb) in shear.iter().zip([lp, -lm]) {
                for (&at, c) in side.iter().zip(ca) {
                    vals[at] += 0.5 * m / self.r * cb * c;
                }
            }
        }
    }
}

/// Number of field values phi = (a, a', a'', b, b', b'', c, c', c'') at a point.
pub(crate) const NF: usize = 9;
const A0: usize = 0;
const A1: usize = 1;
const A2: usize = 2;
const B0: usize = 3;
const B1: usize = 4;
const B2: usize = 5;
const C0: usize = 6;
const C1: usize = 7;
const C2: usize = 8;

/// One entry of T(n): component `row` of dg gets `coeff n^power` times field value `col`.
pub(crate) struct Term {
    pub(crate) row: usize,
    pub(crate) col: usize,
    pub(crate) power: usize,
    pub(crate) coeff: f64,
}

const fn t(row: usize, col: usize, power: usize, coeff: f64) -> Term {
    Term {
        row,
        col,
        power,
        coeff,
    }
}

/// T_c(n): the cos(nt) part of dg (rows of g: g_xi 0..3, g_t 3..6, g_xixi 6..9,
/// g_xit 9..12, g_tt 12..15; see the module documentation for dg_t etc.).
pub(crate) const G_COS: [Term; 12] = [
    t(0, A1, 0, 1.0),   // dg_xi,r = a_xi
    t(2, C1, 0, 1.0),   // dg_xi,z = c_xi
    t(4, A0, 0, 1.0),   // dg_t,t = n b + a
    t(4, B0, 1, 1.0),   //
    t(6, A2, 0, 1.0),   // dg_xixi,r = a_xixi
    t(8, C2, 0, 1.0),   // dg_xixi,z = c_xixi
    t(10, A1, 0, 1.0),  // dg_xit,t = n b_xi + a_xi
    t(10, B1, 1, 1.0),  //
    t(12, A0, 0, -1.0), // dg_tt,r = -(n^2 + 1) a - 2 n b
    t(12, A0, 2, -1.0), //
    t(12, B0, 1, -2.0), //
    t(14, C0, 2, -1.0), // dg_tt,z = -n^2 c
];

/// T_s(n): the sin(nt) part of dg.
pub(crate) const G_SIN: [Term; 11] = [
    t(1, B1, 0, 1.0),   // dg_xi,t = b_xi
    t(3, A0, 1, -1.0),  // dg_t,r = -n a - b
    t(3, B0, 0, -1.0),  //
    t(5, C0, 1, -1.0),  // dg_t,z = -n c
    t(7, B2, 0, 1.0),   // dg_xixi,t = b_xixi
    t(9, A1, 1, -1.0),  // dg_xit,r = -n a_xi - b_xi
    t(9, B1, 0, -1.0),  //
    t(11, C1, 1, -1.0), // dg_xit,z = -n c_xi
    t(13, B0, 0, -1.0), // dg_tt,t = -(n^2 + 1) b - 2 n a
    t(13, B0, 2, -1.0), //
    t(13, A0, 1, -2.0), //
];

/// The cos part of the volume density's arguments (y1, y2, g_xi, g_t): y1 = a C and the
/// g_xi, g_t rows of T_c.
pub(crate) const V_COS: [Term; 5] = [
    t(0, A0, 0, 1.0),
    t(2, A1, 0, 1.0),
    t(4, C1, 0, 1.0),
    t(6, A0, 0, 1.0),
    t(6, B0, 1, 1.0),
];

/// The sin part: y2 = b S and the g_xi, g_t rows of T_s.
pub(crate) const V_SIN: [Term; 5] = [
    t(1, B0, 0, 1.0),
    t(3, B1, 0, 1.0),
    t(5, A0, 1, -1.0),
    t(5, B0, 0, -1.0),
    t(7, C0, 1, -1.0),
];

/// An element's K_n as a polynomial in n: K_n = pi sum_m n^m P_m (n >= 1) and
/// K_0 = 2 pi Q (the cos part alone at n = 0), over the 12 local dofs.
#[derive(Default)]
struct ElementMoments {
    p: [SMatrix<f64, NL, NL>; 5],
    /// P_0..P_4 entry by entry (local p * NL + q), for the scatter.
    packed: Vec<[f64; 5]>,
    q: SMatrix<f64, NL, NL>,
    /// Whether Q is needed (n = 0 among the harmonics).
    with_q: bool,
}

impl ElementMoments {
    /// Adds weight * B^T (T^T H T) B at one point, H the Hessian of a density in the
    /// components that `cos` / `sin` address and B the Hermite map from the local dofs to
    /// phi.
    fn add<const D: usize>(
        &mut self,
        basis: &[[f64; 4]; 3],
        hess: &[[f64; D]; D],
        cos: &[Term],
        sin: &[Term],
        weight: f64,
    ) {
        // T^T H T per power of n, in the field values phi.
        let mut mp = [[[0.0; NF]; NF]; 5];
        let mut mq = [[0.0; NF]; NF];
        for (is_cos, part) in [(true, cos), (false, sin)] {
            for x in part {
                for y in part {
                    let v = x.coeff * y.coeff * hess[x.row][y.row];
                    mp[x.power + y.power][x.col][y.col] += v;
                    if is_cos && x.power + y.power == 0 {
                        mq[x.col][y.col] += v;
                    }
                }
            }
        }
        for (m, out) in mp.iter().zip(self.p.iter_mut()) {
            add_transformed(m, basis, weight, out);
        }
        if self.with_q {
            add_transformed(&mq, basis, weight, &mut self.q);
        }
    }

    /// Packs P_0..P_4 entry by entry.
    fn pack(&mut self) {
        self.packed.resize(NL * NL, [0.0; 5]);
        for p in 0..NL {
            for q in 0..NL {
                self.packed[p * NL + q] = std::array::from_fn(|m| self.p[m][(p, q)]);
            }
        }
    }

    fn clear(&mut self) {
        self.p.iter_mut().for_each(|m| m.fill(0.0));
        self.q.fill(0.0);
    }

    /// Adds the element matrix of harmonic `h.n` into its stream through its dof images
    /// (entry by entry: K_n(p, q) = pi sum_m n^m P_m(p, q)).
    fn scatter(&self, h: &Harmonic, e: usize, fac: &InterfaceFactors, vals: &mut [f64]) {
        let pi = std::f64::consts::PI;
        let f = &fac.0;
        if h.n == 0 {
            for &(p, q, at, c, fp, fq) in &h.scatter[e] {
                vals[at] += c * f[fp] * f[fq] * 2.0 * pi * self.q[(p, q)];
            }
            return;
        }
        let nf = h.n as f64;
        let pw = [pi, pi * nf, pi * nf * nf, pi * nf.powi(3), pi * nf.powi(4)];
        for &(p, q, at, c, fp, fq) in &h.scatter[e] {
            let x = &self.packed[p * NL + q];
            let k = pw[0] * x[0] + pw[1] * x[1] + pw[2] * x[2] + pw[3] * x[3] + pw[4] * x[4];
            vals[at] += c * f[fp] * f[fq] * k;
        }
    }
}

/// The Hermite basis values [N, N_xi, N_xixi] of the four functions (A, A', B, B') from
/// a Gauss point's B map, whose r rows hold them at the r columns (4 end + derivative).
pub(crate) fn basis_of(b: &crate::element::BMat) -> [[f64; 4]; 3] {
    std::array::from_fn(|d| std::array::from_fn(|f| b[(d, 4 * (f / 2) + f % 2)]))
}

/// out += weight * B^T m B, with phi_(v, d) = sum_f basis[d][f] dof(v, f) and the local
/// dof of variable v (a, b, c) and Hermite function f at 6 (f / 2) + 2 v + f % 2. `m` is
/// symmetric (T^T H T with H symmetric), so the blocks w >= v are computed and mirrored.
fn add_transformed(
    m: &[[f64; NF]; NF],
    basis: &[[f64; 4]; 3],
    weight: f64,
    out: &mut SMatrix<f64, NL, NL>,
) {
    let local = |v: usize, f: usize| 6 * (f / 2) + 2 * v + f % 2;
    for v in 0..3 {
        for w in v..3 {
            // The higher powers of n reach few field values (n^4 only a and c): blocks
            // of m that are zero add nothing.
            if (0..3).all(|d| (0..3).all(|e| m[3 * v + d][3 * w + e] == 0.0)) {
                continue;
            }
            // tmp[d][g] = sum_e m[(v, d), (w, e)] basis[e][g]
            let mut tmp = [[0.0; 4]; 3];
            for d in 0..3 {
                for g in 0..4 {
                    tmp[d][g] = (0..3).map(|e| m[3 * v + d][3 * w + e] * basis[e][g]).sum();
                }
            }
            for f in 0..4 {
                for g in 0..4 {
                    let x: f64 = weight * (0..3).map(|d| basis[d][f] * tmp[d][g]).sum::<f64>();
                    out[(local(v, f), local(w, g))] += x;
                    if w != v {
                        out[(local(w, g), local(v, f))] += x;
                    }
                }
            }
        }
    }
}
