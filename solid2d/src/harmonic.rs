//! The non-axisymmetric second variation of the solid about an axisymmetric equilibrium
//! (Fourier harmonics, as Abaqus' CAXA elements): K_n for harmonic n on the same 2D mesh
//! and elements.
//!
//! The perturbation of harmonic n, in the cylindrical frame of the reference angle Theta
//! (the axisymmetric state has no twist, so the current angle is Theta too):
//!
//! ```text
//! du = a(R, Z) cos(n Theta) e_r + b(R, Z) sin(n Theta) e_theta + c(R, Z) cos(n Theta) e_z,
//! dp = q(R, Z) cos(n Theta)
//! ```
//!
//! Its gradient, rows (r, theta, z), columns (R, Theta, Z), is exact for the linear field:
//!
//! ```text
//! dF = [ a_R cos   -(n a + b)/R sin   a_Z cos ]
//!      [ b_R sin    (n b + a)/R cos   b_Z sin ]
//!      [ c_R cos   -n c / R sin       c_Z cos ]
//! ```
//!
//! The second variation is Int (dF : w_FF : dF + 2 dp w_Fp : dF + w_pp dp^2) dV with the
//! 3D Hessian of the mixed density ([`crate::material::density_3d`]) at the axisymmetric
//! state. There w_FF does not couple the cos entries of dF with the sin entries (the state
//! is symmetric under Theta -> -Theta), so the azimuthal integral is exact: pi times the
//! amplitudes' form for n >= 1, 2 pi for n = 0 (whose b is a torsion, left out). With the
//! axisymmetric weights (which carry 2 pi R) K_n is that form times 1 (n = 0) or 1/2
//! (n >= 1): K_0 is the axisymmetric tangent, and x^T K_n x / 2 the energy's second-order
//! change.
//!
//! The axis conditions follow from a single-valued displacement on R = 0, where e_r and
//! e_theta turn with Theta: n = 0: a = 0 (b absent); n = 1: c = 0 and b = -a (a lateral
//! translation a e_x, the amplitude one unknown); n >= 2: a = b = c = 0. Elsewhere a held
//! r holds a and b (a ring held in its plane) and a held z holds c. Boundary loads (a
//! pressure's load stiffness, an edge couple) are not in K_n: a model with them is refused.

use crate::element::NP;
use crate::material::density_3d;
use crate::model::{SolidModel, sweep_order};

/// Why a harmonic operator cannot be built or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HarmonicError {
    #[error(
        "the solid's harmonic check covers bodies without boundary loads (a pressure's or an edge couple's second variation is not in K_n): this model has {0}"
    )]
    Loads(usize),
    #[error("the axisymmetric state inverts cell {0}: no K_n there")]
    Inverted(usize),
}

/// A local unknown's global index and factor (the axis tie of n = 1), None where held.
type Slot = Option<(usize, f64)>;

/// The operator K_n of one harmonic on a solid model: its unknowns (a, b, c per node,
/// the pressures per cell), and the sparsity pattern its stream fills.
pub struct HarmonicModel {
    pub n: usize,
    node_slots: Vec<[Slot; 3]>,
    pressure_dofs: Vec<usize>,
    ndof: usize,
    pattern: Vec<(usize, usize)>,
    n_pressure: usize,
}

impl HarmonicModel {
    /// The unknowns and pattern of K_n on `model` (its supports as the module says).
    pub fn new(model: &SolidModel, n: usize) -> Result<Self, HarmonicError> {
        if !model.loads.is_empty() {
            return Err(HarmonicError::Loads(model.loads.len()));
        }
        let mesh = &model.mesh;
        let (order, cells_after) = sweep_order(mesh);
        let mut node_slots = vec![[None; 3]; mesh.nodes.len()];
        let mut pressure_dofs = vec![0; mesh.cells.len()];
        let mut ndof = 0;
        let mut next = || {
            ndof += 1;
            ndof - 1
        };
        for (k, &node) in order.iter().enumerate() {
            let held = model.node_dofs[node].map(|d| d.is_none());
            let on_axis = mesh.nodes[node][0] == 0.0;
            node_slots[node] = match (n, on_axis) {
                (0, _) => [
                    (!held[0]).then(|| (next(), 1.0)),
                    None,
                    (!held[1]).then(|| (next(), 1.0)),
                ],
                (1, true) => {
                    let t = next();
                    [Some((t, 1.0)), Some((t, -1.0)), None]
                }
                (_, true) => [None, None, None],
                _ => {
                    let a = (!held[0]).then(|| (next(), 1.0));
                    let b = (!held[0]).then(|| (next(), 1.0));
                    [a, b, (!held[1]).then(|| (next(), 1.0))]
                }
            };
            for &ci in &cells_after[k] {
                let p0 = next();
                for _ in 1..NP {
                    next();
                }
                pressure_dofs[ci] = p0;
            }
        }
        let mut h = HarmonicModel {
            n,
            node_slots,
            pressure_dofs,
            ndof,
            pattern: Vec::new(),
            n_pressure: mesh.cells.len() * NP,
        };
        for ci in 0..mesh.cells.len() {
            let slots = h.cell_slots(model, ci);
            for si in slots.iter().flatten() {
                for sj in slots.iter().flatten() {
                    if si.0 >= sj.0 {
                        h.pattern.push((si.0, sj.0));
                    }
                }
            }
        }
        Ok(h)
    }

    /// Number of unknowns.
    pub fn ndof(&self) -> usize {
        self.ndof
    }

    /// Number of pressure unknowns: the negative pivots of K_n at a stable state.
    pub fn n_pressure(&self) -> usize {
        self.n_pressure
    }

    /// The (row >= col) pairs the stream of [`HarmonicModel::assemble`] fills, in order
    /// (duplicates are summed).
    pub fn pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }

    /// The global index and factor of node `node`'s amplitude `comp` (0 a, 1 b, 2 c).
    pub fn slot(&self, node: usize, comp: usize) -> Option<(usize, f64)> {
        self.node_slots[node][comp]
    }

    /// The first pressure amplitude of cell `ci`.
    pub fn pressure_dof(&self, ci: usize) -> usize {
        self.pressure_dofs[ci]
    }

    fn cell_slots(&self, model: &SolidModel, ci: usize) -> Vec<Slot> {
        let cell = &model.mesh.cells[ci];
        let mut s: Vec<Slot> = cell
            .nodes
            .iter()
            .flat_map(|&node| self.node_slots[node])
            .collect();
        s.extend((0..NP).map(|k| Some((self.pressure_dofs[ci] + k, 1.0))));
        s
    }

    /// The stream of K_n at the axisymmetric state (u, lambda) of `model`, in the order
    /// of [`HarmonicModel::pattern`].
    pub fn assemble(
        &self,
        model: &SolidModel,
        u: &[f64],
        lambda: f64,
    ) -> Result<Vec<f64>, HarmonicError> {
        let s = model.load_path.growth.at(lambda);
        let mut stream = Vec::with_capacity(self.pattern.len());
        for ci in 0..model.mesh.cells.len() {
            let k = self.cell_matrix(model, ci, u, s)?;
            let slots = self.cell_slots(model, ci);
            for (a, si) in slots.iter().enumerate() {
                let Some((gi, fi)) = si else { continue };
                for (b, sj) in slots.iter().enumerate() {
                    let Some((gj, fj)) = sj else { continue };
                    if gi >= gj {
                        stream.push(fi * fj * k[a][b]);
                    }
                }
            }
        }
        Ok(stream)
    }

    /// The element matrix of K_n of cell `ci`, over (a, b, c) of each node, then the NP
    /// pressure amplitudes.
    pub fn cell_matrix(
        &self,
        model: &SolidModel,
        ci: usize,
        u: &[f64],
        s: f64,
    ) -> Result<Vec<Vec<f64>>, HarmonicError> {
        let cell = &model.mesh.cells[ci];
        let el = model.element(ci);
        let nn = cell.nodes.len();
        let nu = 3 * nn;
        let n = self.n as f64;
        let factor = if self.n == 0 { 1.0 } else { 0.5 };
        let x: Vec<f64> = cell
            .nodes
            .iter()
            .flat_map(|&node| model.position(u, node))
            .collect();
        let p = model.cell_pressure(u, ci);
        let mut k = vec![vec![0.0; nu + NP]; nu + NP];
        for pt in &el.points {
            let b = &pt.axi.b;
            let q: Vec<f64> = (0..5)
                .map(|i| (0..2 * nn).map(|c| b[(i, c)] * x[c]).sum())
                .collect();
            let f = [q[0], 0.0, q[1], 0.0, q[4], 0.0, q[2], 0.0, q[3]];
            let pg: f64 = (0..NP).map(|j| pt.p_basis[j] * p[j]).sum();
            let g = 1.0 + s * pt.dg;
            let d = density_3d(&el.material, &f, pg, g).ok_or(HarmonicError::Inverted(ci))?;
            // dF amplitudes (9) per local unknown: rR 0, rT 1, rZ 2, tR 3, tT 4, tZ 5,
            // zR 6, zT 7, zZ 8.
            let mut bn = vec![[0.0; 9]; nu];
            for a in 0..nn {
                let (dr, dz, nr) = (b[(0, 2 * a)], b[(1, 2 * a)], b[(4, 2 * a)]);
                let ca = &mut bn[3 * a];
                ca[0] = dr;
                ca[2] = dz;
                ca[4] = nr;
                ca[1] = -n * nr;
                let cb = &mut bn[3 * a + 1];
                cb[3] = dr;
                cb[5] = dz;
                cb[1] = -nr;
                cb[4] = n * nr;
                let cc = &mut bn[3 * a + 2];
                cc[6] = dr;
                cc[8] = dz;
                cc[7] = -n * nr;
            }
            let w = factor * pt.axi.weight;
            // w_FF B (9 x nu), then B^T w_FF B.
            let mut ab = vec![[0.0; 9]; nu];
            for col in 0..nu {
                for r in 0..9 {
                    ab[col][r] = (0..9).map(|l| d.w_ff[r][l] * bn[col][l]).sum();
                }
            }
            for i in 0..nu {
                for j in 0..nu {
                    let v: f64 = (0..9).map(|r| bn[i][r] * ab[j][r]).sum();
                    k[i][j] += w * v;
                }
                let bp: f64 = (0..9).map(|r| bn[i][r] * d.w_fp[r]).sum();
                for l in 0..NP {
                    k[i][nu + l] += w * bp * pt.p_basis[l];
                    k[nu + l][i] += w * bp * pt.p_basis[l];
                }
            }
            for l in 0..NP {
                for m in 0..NP {
                    k[nu + l][nu + m] += w * d.w_pp * pt.p_basis[l] * pt.p_basis[m];
                }
            }
        }
        Ok(k)
    }
}
