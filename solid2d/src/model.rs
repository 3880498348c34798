//! The discrete solid: dofs (current positions and element pressures), constraints,
//! assembly into a fixed lower-triangle pattern, surface pressure, observables.
//!
//! Unknowns: the current position (r, z) of every node, less r on the axis (u_r = 0) and z
//! at the apex point (u_z = 0), and NP pressure dofs per cell. Dofs are numbered sweeping
//! the nodes by reference colatitude psi = atan2(R, Z) (then by distance from the
//! origin), and each cell's pressures come right after the last of its nodes: the tangent
//! is a narrow band, and no pressure is eliminated before the displacements it couples to,
//! so LDL^T without pivoting meets no zero pivot even at nu = 1/2 (DEPENDENCIES.md).

use thiserror::Error;

use crate::axisym::{GeometryError, axi_points};
use crate::element::{MixedElement, MixedOutput, MixedPoint, NP, mixed_kernel};
use crate::material::NeoHookean;
use crate::mesh::{CellKind, Mesh, Region};
use crate::reference::{Quad9, ReferenceElement, Tri7, edge3_basis, gauss_1d};

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolidError {
    #[error("cell {cell}: non-positive Jacobian {det:e} at (R, Z) = ({:.4}, {:.4}) mm: a folded or inside-out element", at[0], at[1])]
    BadCell { cell: usize, det: f64, at: [f64; 2] },
    #[error("cell {cell}: a quadrature point at R = {:.3e} mm is on or left of the axis (R must be > 0 inside the body)", at[0])]
    LeftOfAxis { cell: usize, at: [f64; 2] },
    #[error("node {node} at R = {r} mm lies left of the axis (R >= 0 required)")]
    NodeLeftOfAxis { node: usize, r: f64 },
    #[error("the mesh has no node set `{0}` (the naming convention needs `axis` and `apex`)")]
    MissingSet(String),
    #[error(
        "the mesh has fewer than 3 nodes on the midsurface rho = R = {radius} mm: the cap's rotations are measured there (put the midsurface on element edges)"
    )]
    NoMidsurface { radius: f64 },
    #[error("the mesh has no edge set `{0}` to carry the pressure")]
    MissingEdges(String),
}

/// What one chunk of cells contributes: energy, residual, d residual / d lambda.
type ChunkSums = (f64, Vec<f64>, Vec<f64>);

/// Cells from which the assembly runs in parallel (below, threads cost more than they save).
pub const PARALLEL_MIN_CELLS: usize = 400;

/// What the path parameter lambda multiplies.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadParameter {
    /// The growth stimulus: g = 1 + lambda dg at every quadrature point.
    Growth,
    /// A follower pressure (MPa) on the named edge set, pushing into the body (edges are
    /// stored with the body on their left).
    Pressure(String),
}

/// Per-cell material and growth pattern, chosen by region.
pub struct BodySpec<'a> {
    pub material: &'a dyn Fn(Region) -> NeoHookean,
    /// dg at reference point (R, Z) of a cell in `region`: g = 1 + s dg.
    pub growth: &'a dyn Fn(Region, [f64; 2]) -> f64,
}

/// The discrete axisymmetric body.
pub struct SolidModel {
    pub mesh: Mesh,
    elements: Vec<MixedElement>,
    /// Global index of each node's (r, z), None where held.
    node_dofs: Vec<[Option<usize>; 2]>,
    /// First pressure dof of each cell.
    pressure_dofs: Vec<usize>,
    ndof: usize,
    pattern: Vec<(usize, usize)>,
    cell_offsets: Vec<usize>,
    load_edges: Vec<([usize; 3], usize)>,
    scales: Vec<f64>,
    pub parameter: LoadParameter,
    n_pressure: usize,
    /// Assemble in parallel from this many cells on (default [`PARALLEL_MIN_CELLS`]).
    pub parallel_min_cells: usize,
}

impl SolidModel {
    /// Builds the model of `mesh`; `length` and `modulus` set the unknowns' scales.
    pub fn new(
        mesh: Mesh,
        body: &BodySpec<'_>,
        parameter: LoadParameter,
        length: f64,
        modulus: f64,
    ) -> Result<Self, SolidError> {
        let axis = mesh
            .node_sets
            .get("axis")
            .ok_or_else(|| SolidError::MissingSet("axis".into()))?
            .clone();
        let apex = mesh
            .node_sets
            .get("apex")
            .ok_or_else(|| SolidError::MissingSet("apex".into()))?
            .clone();
        if let Some((node, x)) = mesh.nodes.iter().enumerate().find(|(_, x)| x[0] < 0.0) {
            return Err(SolidError::NodeLeftOfAxis { node, r: x[0] });
        }
        let mut elements = Vec::with_capacity(mesh.cells.len());
        for (ci, cell) in mesh.cells.iter().enumerate() {
            let xr: Vec<[f64; 2]> = cell.nodes.iter().map(|&n| mesh.nodes[n]).collect();
            let reference: &dyn ReferenceElement = match cell.kind {
                CellKind::Quad9 => &Quad9,
                CellKind::Tri7 => &Tri7,
            };
            let pts = axi_points(reference, &xr).map_err(|e| match e {
                GeometryError::NonPositiveJacobian { det, at } => {
                    SolidError::BadCell { cell: ci, det, at }
                }
                GeometryError::OnAxis { at } => SolidError::LeftOfAxis { cell: ci, at },
            })?;
            // The pressure basis is centred on the cell's centre node, scaled by its size.
            let c = *xr.last().unwrap();
            let le = ((xr[0][0] - xr[2][0]).powi(2) + (xr[0][1] - xr[2][1]).powi(2)).sqrt();
            let points = pts
                .into_iter()
                .map(|axi| {
                    let x = axi.x_ref;
                    MixedPoint {
                        p_basis: [1.0, (x[0] - c[0]) / le, (x[1] - c[1]) / le],
                        dg: (body.growth)(cell.region, x),
                        axi,
                    }
                })
                .collect();
            elements.push(MixedElement {
                points,
                material: (body.material)(cell.region),
            });
        }
        // Sweep order of the nodes.
        let nn = mesh.nodes.len();
        let mut order: Vec<usize> = (0..nn).collect();
        let key = |x: [f64; 2]| (x[0].atan2(x[1]), (x[0] * x[0] + x[1] * x[1]).sqrt());
        order.sort_by(|&a, &b| key(mesh.nodes[a]).partial_cmp(&key(mesh.nodes[b])).unwrap());
        let mut rank = vec![0; nn];
        for (k, &n) in order.iter().enumerate() {
            rank[n] = k;
        }
        let mut cells_after: Vec<Vec<usize>> = vec![Vec::new(); nn];
        for (ci, cell) in mesh.cells.iter().enumerate() {
            let last = cell.nodes.iter().copied().max_by_key(|&n| rank[n]).unwrap();
            cells_after[rank[last]].push(ci);
        }
        let mut held = vec![[false; 2]; nn];
        for &n in &axis {
            held[n][0] = true;
        }
        for &n in &apex {
            held[n][1] = true;
        }
        let mut node_dofs = vec![[None; 2]; nn];
        let mut pressure_dofs = vec![0; mesh.cells.len()];
        let mut ndof = 0;
        let mut scales = Vec::new();
        for (k, &n) in order.iter().enumerate() {
            for c in 0..2 {
                if !held[n][c] {
                    node_dofs[n][c] = Some(ndof);
                    ndof += 1;
                    scales.push(length);
                }
            }
            for &ci in &cells_after[k] {
                pressure_dofs[ci] = ndof;
                ndof += NP;
                scales.extend([modulus; NP]);
            }
        }
        let mut model = SolidModel {
            mesh,
            elements,
            node_dofs,
            pressure_dofs,
            ndof,
            pattern: Vec::new(),
            cell_offsets: Vec::new(),
            load_edges: Vec::new(),
            scales,
            parameter: parameter.clone(),
            n_pressure: 0,
            parallel_min_cells: PARALLEL_MIN_CELLS,
        };
        model.n_pressure = model.mesh.cells.len() * NP;
        for ci in 0..model.mesh.cells.len() {
            model.cell_offsets.push(model.pattern.len());
            let slots = model.cell_slots(ci);
            push_block(&mut model.pattern, &slots);
        }
        if let LoadParameter::Pressure(name) = &parameter {
            let edges = model
                .mesh
                .edge_sets
                .get(name)
                .ok_or_else(|| SolidError::MissingEdges(name.clone()))?
                .clone();
            for e in edges {
                let off = model.pattern.len();
                let slots = model.edge_slots(&e);
                push_block(&mut model.pattern, &slots);
                model.load_edges.push((e, off));
            }
        }
        Ok(model)
    }

    pub fn ndof(&self) -> usize {
        self.ndof
    }

    /// Number of pressure unknowns: the negative pivots of a stable state's tangent.
    pub fn n_pressure(&self) -> usize {
        self.n_pressure
    }

    pub fn tangent_pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }

    /// Which unknowns are pressures (the saddle point's constrained block).
    pub fn pressure_flags(&self) -> Vec<bool> {
        let mut flags = vec![false; self.ndof];
        for &p0 in &self.pressure_dofs {
            for k in 0..NP {
                flags[p0 + k] = true;
            }
        }
        flags
    }

    pub fn unknown_scales(&self) -> &[f64] {
        &self.scales
    }

    /// Global index (or None) of each local dof of cell `ci`: 18 positions, then NP pressures.
    fn cell_slots(&self, ci: usize) -> Vec<Option<usize>> {
        let mut s: Vec<Option<usize>> =
            Vec::with_capacity(2 * self.mesh.cells[ci].nodes.len() + NP);
        for &n in &self.mesh.cells[ci].nodes {
            s.push(self.node_dofs[n][0]);
            s.push(self.node_dofs[n][1]);
        }
        s.extend((0..NP).map(|k| Some(self.pressure_dofs[ci] + k)));
        s
    }

    fn edge_slots(&self, e: &[usize; 3]) -> Vec<Option<usize>> {
        e.iter()
            .flat_map(|&n| [self.node_dofs[n][0], self.node_dofs[n][1]])
            .collect()
    }

    /// The reference state: nodes at their reference positions, zero pressures.
    pub fn reference_state(&self) -> Vec<f64> {
        let mut u = vec![0.0; self.ndof];
        for (n, d) in self.node_dofs.iter().enumerate() {
            for c in 0..2 {
                if let Some(i) = d[c] {
                    u[i] = self.mesh.nodes[n][c];
                }
            }
        }
        u
    }

    /// Current position of node `n` in state `u`.
    pub fn position(&self, u: &[f64], n: usize) -> [f64; 2] {
        let d = self.node_dofs[n];
        let x = self.mesh.nodes[n];
        [d[0].map_or(x[0], |i| u[i]), d[1].map_or(x[1], |i| u[i])]
    }

    /// Sets the free components of node `n`'s position in state `u` to `x`.
    pub fn set_position(&self, u: &mut [f64], n: usize, x: [f64; 2]) {
        for c in 0..2 {
            if let Some(i) = self.node_dofs[n][c] {
                u[i] = x[c];
            }
        }
    }

    /// Sets the pressure dofs of cell `ci`.
    pub fn set_cell_pressure(&self, u: &mut [f64], ci: usize, p: [f64; NP]) {
        for k in 0..NP {
            u[self.pressure_dofs[ci] + k] = p[k];
        }
    }

    /// Pressure dofs of cell `ci`.
    pub fn cell_pressure(&self, u: &[f64], ci: usize) -> [f64; NP] {
        std::array::from_fn(|k| u[self.pressure_dofs[ci] + k])
    }

    /// Residual, tangent stream and dR/dlambda at (u, lambda); returns the energy, or None
    /// if an element is inverted (the residual is then filled with NaN).
    pub fn assemble(
        &self,
        u: &[f64],
        lambda: f64,
        mut residual: Option<&mut [f64]>,
        mut tangent: Option<&mut [f64]>,
        mut residual_lambda: Option<&mut [f64]>,
    ) -> Option<f64> {
        for r in [residual.as_deref_mut(), residual_lambda.as_deref_mut()]
            .into_iter()
            .flatten()
        {
            r.fill(0.0);
        }
        let s = if self.parameter == LoadParameter::Growth {
            lambda
        } else {
            0.0
        };
        let want_tangent = tangent.is_some();
        let want_residual = residual.is_some();
        let want_rl = residual_lambda.is_some() && self.parameter == LoadParameter::Growth;
        // Cells are processed in contiguous chunks, in parallel when there are enough of
        // them to pay: each chunk owns its slice of the tangent stream (cell blocks are laid
        // out in cell order) and accumulates its own residuals, summed afterwards.
        let nc = self.elements.len();
        let chunks = if nc >= self.parallel_min_cells {
            4 * rayon::current_num_threads().max(1)
        } else {
            1
        };
        let bounds: Vec<usize> = (0..=chunks).map(|c| c * nc / chunks).collect();
        let stream_end = self.load_edges.first().map_or(self.pattern.len(), |e| e.1);
        let mut slices: Vec<Option<&mut [f64]>> = Vec::with_capacity(chunks);
        match tangent.as_deref_mut() {
            Some(k) => {
                let mut rest = &mut k[..stream_end];
                let mut base = 0;
                for c in 0..chunks {
                    let end = if bounds[c + 1] < nc {
                        self.cell_offsets[bounds[c + 1]]
                    } else {
                        stream_end
                    };
                    let (head, tail) = rest.split_at_mut(end - base);
                    slices.push(Some(head));
                    rest = tail;
                    base = end;
                }
            }
            None => slices.extend((0..chunks).map(|_| None)),
        }
        let n = self.ndof;
        let work = |(c, kslice): (usize, Option<&mut [f64]>)| -> Option<ChunkSums> {
            let mut out = MixedOutput::new(18 + NP);
            let mut out_tri = MixedOutput::new(14 + NP);
            let mut r = if want_residual {
                vec![0.0; n]
            } else {
                Vec::new()
            };
            let mut rl = if want_rl { vec![0.0; n] } else { Vec::new() };
            let mut energy = 0.0;
            let mut kslice = kslice;
            let base = self.cell_offsets.get(bounds[c]).copied().unwrap_or(0);
            for ci in bounds[c]..bounds[c + 1] {
                let el = &self.elements[ci];
                let x: Vec<f64> = self.mesh.cells[ci]
                    .nodes
                    .iter()
                    .flat_map(|&k| self.position(u, k))
                    .collect();
                let p = self.cell_pressure(u, ci);
                let out = if x.len() == 18 {
                    &mut out
                } else {
                    &mut out_tri
                };
                mixed_kernel(el, &x, &p, s, want_tangent, out).ok()?;
                energy += out.energy;
                let slots = self.cell_slots(ci);
                for (a, sa) in slots.iter().enumerate() {
                    if let Some(i) = *sa {
                        if want_residual {
                            r[i] += out.residual[a];
                        }
                        if want_rl {
                            rl[i] += out.residual_s[a];
                        }
                    }
                }
                if let Some(k) = kslice.as_deref_mut() {
                    scatter_block(k, self.cell_offsets[ci] - base, &slots, |a, b| {
                        out.tangent[(a, b)]
                    });
                }
            }
            Some((energy, r, rl))
        };
        let parts: Vec<Option<ChunkSums>> = if chunks > 1 {
            use rayon::prelude::*;
            slices.into_par_iter().enumerate().map(work).collect()
        } else {
            slices.into_iter().enumerate().map(work).collect()
        };
        let mut energy = 0.0;
        for part in parts {
            let Some((e, r, rl)) = part else {
                if let Some(r) = residual.as_deref_mut() {
                    r.fill(f64::NAN);
                }
                return None;
            };
            energy += e;
            if let Some(res) = residual.as_deref_mut() {
                res.iter_mut().zip(&r).for_each(|(a, b)| *a += b);
            }
            if want_rl && let Some(res) = residual_lambda.as_deref_mut() {
                res.iter_mut().zip(&rl).for_each(|(a, b)| *a += b);
            }
        }
        if let LoadParameter::Pressure(_) = self.parameter {
            for (e, off) in &self.load_edges {
                let x: Vec<[f64; 2]> = e.iter().map(|&n| self.position(u, n)).collect();
                let (v, gv, hv) = enclosed_volume(&x);
                // Potential -P V: residual -P dV/dx, tangent -P d2V/dx2, dR/dP = -dV/dx.
                energy -= lambda * v;
                let slots = self.edge_slots(e);
                for (a, sa) in slots.iter().enumerate() {
                    if let Some(i) = *sa {
                        if let Some(r) = residual.as_deref_mut() {
                            r[i] -= lambda * gv[a];
                        }
                        if let Some(r) = residual_lambda.as_deref_mut() {
                            r[i] -= gv[a];
                        }
                    }
                }
                if let Some(k) = tangent.as_deref_mut() {
                    scatter_block(k, *off, &slots, |a, b| -lambda * hv[a][b]);
                }
            }
        }
        Some(energy)
    }

    /// Total potential energy (N mm).
    pub fn energy(&self, u: &[f64], lambda: f64) -> f64 {
        self.assemble(u, lambda, None, None, None)
            .unwrap_or(f64::NAN)
    }

    /// The growth factor dg pattern and materials are fixed; this is the number of cells.
    pub fn n_cells(&self) -> usize {
        self.elements.len()
    }

    /// Element data of cell `ci` (for post-processing).
    pub fn element(&self, ci: usize) -> &MixedElement {
        &self.elements[ci]
    }
}

/// Lower-triangle pairs of a block of global slots (held dofs skipped).
fn push_block(pattern: &mut Vec<(usize, usize)>, slots: &[Option<usize>]) {
    for si in slots.iter().flatten() {
        for sj in slots.iter().flatten() {
            if si >= sj {
                pattern.push((*si, *sj));
            }
        }
    }
}

/// Writes a block into the stream at `offset`, in the order of [`push_block`].
fn scatter_block(
    k: &mut [f64],
    offset: usize,
    slots: &[Option<usize>],
    value: impl Fn(usize, usize) -> f64,
) {
    let mut pos = offset;
    for (a, si) in slots.iter().enumerate() {
        let Some(si) = si else { continue };
        for (b, sj) in slots.iter().enumerate() {
            let Some(sj) = sj else { continue };
            if si >= sj {
                k[pos] = value(a, b);
                pos += 1;
            }
        }
    }
}

/// V = -Int pi r^2 dz along a 3-node edge (the volume swept towards its right side, the
/// side away from the body), with its gradient and Hessian in (r0, z0, r1, z1, r2, z2).
/// The integrand is a polynomial of degree 5: 3 Gauss points are exact.
pub fn enclosed_volume(x: &[[f64; 2]]) -> (f64, [f64; 6], [[f64; 6]; 6]) {
    let pi = std::f64::consts::PI;
    let mut v = 0.0;
    let mut g = [0.0; 6];
    let mut h = [[0.0; 6]; 6];
    for (t, w) in gauss_1d(3) {
        let (n, dn) = edge3_basis(t);
        let r: f64 = (0..3).map(|a| n[a] * x[a][0]).sum();
        let zt: f64 = (0..3).map(|a| dn[a] * x[a][1]).sum();
        v -= w * pi * r * r * zt;
        for a in 0..3 {
            g[2 * a] -= w * 2.0 * pi * r * n[a] * zt;
            g[2 * a + 1] -= w * pi * r * r * dn[a];
            for b in 0..3 {
                h[2 * a][2 * b] -= w * 2.0 * pi * n[a] * n[b] * zt;
                h[2 * a][2 * b + 1] -= w * 2.0 * pi * r * n[a] * dn[b];
                h[2 * b + 1][2 * a] -= w * 2.0 * pi * r * n[a] * dn[b];
            }
        }
    }
    (v, g, h)
}
