//! Meshes of axisymmetric bodies (reference section in the (R, Z) half plane) and the
//! built-in structured mesher of the cap section.
//!
//! Naming convention (shared with the gmsh reader, `meshes/cap.geo`): cells are `active`
//! or `passive` (physical surfaces), and `layer_1`, `layer_2`, ... (from the inner face
//! outwards) for the active laminate's layers, `passive_layer_1`, ... for the passive
//! one's (`inner`/`outer` are read as `layer_1`/`layer_2` of a bilayer); node
//! sets `axis` (a physical curve: nodes on R = 0) and `apex` (a physical point: the point
//! whose z is held); edge sets (physical curves; 3-node edges: two ends, then the middle,
//! stored with the body on their left) `inner_surface`, `outer_surface` and `edge` carry
//! surface loads.

use std::collections::BTreeMap;

/// Where a cell of the cap lies (the naming convention's regions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Region {
    pub active: bool,
    /// The layer of a laminate region (0 = the innermost; 0 for a homogeneous region).
    pub layer: usize,
    /// A general body's region: the index of its binding (0 for the cap convention).
    pub group: usize,
}

/// The element types of the solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellKind {
    /// 9-node quadrilateral (gmsh Qua9, VTK 28); Qua8 meshes are upgraded to it.
    Quad9,
    /// 6-node triangle plus a centroid bubble node (P2+, gmsh Tri6 plus one node).
    Tri7,
}

/// A cell: its kind, nodes (gmsh / VTK order; the bubble node last) and region.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub kind: CellKind,
    pub nodes: Vec<usize>,
    pub region: Region,
}

/// A mesh of the reference section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Reference positions (R, Z) (mm).
    pub nodes: Vec<[f64; 2]>,
    pub cells: Vec<Cell>,
    pub node_sets: BTreeMap<String, Vec<usize>>,
    pub edge_sets: BTreeMap<String, Vec<[usize; 3]>>,
    /// Cells of each physical surface (gmsh meshes).
    pub cell_sets: BTreeMap<String, Vec<usize>>,
    /// The dimension of each physical group (0 point, 1 curve, 2 surface; gmsh meshes).
    pub group_dims: BTreeMap<String, usize>,
}

impl Mesh {
    /// Splits every Qua9 cell into two Tri7 cells along its diagonal 0-2 (the Qua9 centre
    /// becomes the diagonal's midpoint; bubble nodes are added at the P2 centroids).
    pub fn split_into_triangles(&self) -> Mesh {
        let mut m = Mesh {
            nodes: self.nodes.clone(),
            cells: Vec::new(),
            node_sets: self.node_sets.clone(),
            edge_sets: self.edge_sets.clone(),
            cell_sets: BTreeMap::new(),
            group_dims: self.group_dims.clone(),
        };
        // Each cell's new indices, for the cell sets.
        let mut new_index: Vec<Vec<usize>> = Vec::with_capacity(self.cells.len());
        for c in &self.cells {
            if c.kind != CellKind::Quad9 {
                new_index.push(vec![m.cells.len()]);
                m.cells.push(c.clone());
                continue;
            }
            new_index.push(vec![m.cells.len(), m.cells.len() + 1]);
            let n = &c.nodes;
            for tri in [
                [n[0], n[1], n[2], n[4], n[5], n[8]],
                [n[0], n[2], n[3], n[8], n[6], n[7]],
            ] {
                let x = |a: usize| m.nodes[tri[a]];
                let centre = |k: usize| {
                    -(x(0)[k] + x(1)[k] + x(2)[k]) / 9.0 + 4.0 * (x(3)[k] + x(4)[k] + x(5)[k]) / 9.0
                };
                let b = [centre(0), centre(1)];
                m.nodes.push(b);
                let mut nodes = tri.to_vec();
                nodes.push(m.nodes.len() - 1);
                m.cells.push(Cell {
                    kind: CellKind::Tri7,
                    nodes,
                    region: c.region,
                });
            }
        }
        for (name, cells) in &self.cell_sets {
            m.cell_sets.insert(
                name.clone(),
                cells.iter().flat_map(|&c| new_index[c].clone()).collect(),
            );
        }
        m
    }
}

/// The built-in structured mesh of the cap section R - h/2 <= rho <= R + h/2,
/// 0 <= psi <= theta.
#[derive(Clone, Debug, PartialEq)]
pub struct CapMeshSpec {
    pub radius: f64,
    pub h: f64,
    pub theta: f64,
    /// Colatitude of the active/passive interface (rad), put on an element boundary.
    pub interface_psi: Option<f64>,
    /// zeta of the layer interfaces (mm, ascending), put on element boundaries.
    pub layer_zetas: Vec<f64>,
    /// Elements through the thickness.
    pub n_thick: usize,
    /// Elements along the meridian.
    pub n_merid: usize,
    /// Grading towards the edge and the interface (0 = uniform).
    pub grading: f64,
}

/// Element boundaries in psi: graded towards the edge and the interface by the density
/// 1 + g [exp(-(theta - psi)/l) + exp(-|psi - psi_i|/l)], l = sqrt(h/R) (the bending
/// boundary layer in angle), with the interface exactly on a boundary.
fn meridian_breaks(spec: &CapMeshSpec) -> Vec<f64> {
    let l = (spec.h / spec.radius).sqrt();
    let g = spec.grading;
    let density = |psi: f64| {
        let mut v = 1.0 + g * (-(spec.theta - psi) / l).exp();
        if let Some(pi) = spec.interface_psi {
            v += g * (-(psi - pi).abs() / l).exp();
        }
        v
    };
    let segments: Vec<(f64, f64)> = match spec.interface_psi {
        Some(pi) if pi > 0.0 && pi < spec.theta => vec![(0.0, pi), (pi, spec.theta)],
        _ => vec![(0.0, spec.theta)],
    };
    const FINE: usize = 2000;
    let cumulative = |(a, b): (f64, f64)| {
        let xs: Vec<f64> = (0..=FINE)
            .map(|k| a + (b - a) * k as f64 / FINE as f64)
            .collect();
        let mut c = vec![0.0; FINE + 1];
        for k in 1..=FINE {
            c[k] = c[k - 1] + 0.5 * (density(xs[k]) + density(xs[k - 1])) * (xs[k] - xs[k - 1]);
        }
        (xs, c)
    };
    let cums: Vec<_> = segments.iter().map(|&s| cumulative(s)).collect();
    let total: f64 = cums.iter().map(|(_, c)| c[FINE]).sum();
    let mut counts: Vec<usize> = cums
        .iter()
        .map(|(_, c)| ((spec.n_merid as f64 * c[FINE] / total).round() as usize).max(1))
        .collect();
    let sum: usize = counts.iter().sum();
    if sum != spec.n_merid {
        let last = counts.len() - 1;
        counts[last] =
            (counts[last] as isize + spec.n_merid as isize - sum as isize).max(1) as usize;
    }
    let mut breaks = vec![0.0];
    for (((xs, c), &n), &(_, b)) in cums.iter().zip(&counts).zip(&segments) {
        let mut k = 0;
        for j in 1..n {
            let target = c[FINE] * j as f64 / n as f64;
            while c[k + 1] < target {
                k += 1;
            }
            let t = (target - c[k]) / (c[k + 1] - c[k]);
            breaks.push(xs[k] + t * (xs[k + 1] - xs[k]));
        }
        breaks.push(b);
    }
    breaks
}

/// Element boundaries in zeta: uniform, with the midsurface (zeta = 0) and the layer
/// interfaces on boundaries, each section at least one element.
fn thickness_breaks(spec: &CapMeshSpec) -> Vec<f64> {
    let (lo, hi) = (-0.5 * spec.h, 0.5 * spec.h);
    let mut cuts = vec![lo, hi];
    // A laminate needs the midsurface and its layer interfaces on element boundaries
    // whatever n_thick says: one element across two layers would give them one material
    // and one growth, another problem than the case's.
    if spec.n_thick >= 2 || !spec.layer_zetas.is_empty() {
        cuts.push(0.0);
    }
    cuts.extend(spec.layer_zetas.iter().filter(|&&s| s > lo && s < hi));
    cuts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    // Interfaces within round-off of each other or of the midsurface are one cut.
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * spec.h);
    let sections = cuts.len() - 1;
    let n = spec.n_thick.max(sections);
    // Share the elements in proportion to the section thicknesses, at least one each.
    let mut counts: Vec<usize> = cuts
        .windows(2)
        .map(|w| (((w[1] - w[0]) / spec.h * n as f64).round() as usize).max(1))
        .collect();
    while counts.iter().sum::<usize>() > n {
        let i = (0..sections).max_by_key(|&i| counts[i]).unwrap();
        counts[i] -= 1;
    }
    while counts.iter().sum::<usize>() < n {
        let i = (0..sections)
            .max_by(|&a, &b| {
                let ra = (cuts[a + 1] - cuts[a]) / counts[a] as f64;
                let rb = (cuts[b + 1] - cuts[b]) / counts[b] as f64;
                ra.partial_cmp(&rb).unwrap()
            })
            .unwrap();
        counts[i] += 1;
    }
    let mut v = vec![lo];
    for (w, &c) in cuts.windows(2).zip(&counts) {
        for k in 1..=c {
            v.push(if k == c {
                w[1]
            } else {
                w[0] + (w[1] - w[0]) * k as f64 / c as f64
            });
        }
    }
    v
}

impl CapMeshSpec {
    /// The meridian lengths R dpsi of the elements (mm, on the midsurface).
    pub fn meridian_element_lengths(&self) -> Vec<f64> {
        meridian_breaks(self)
            .windows(2)
            .map(|w| self.radius * (w[1] - w[0]))
            .collect()
    }

    /// Builds the Qua9 mesh of a homogeneous section; `is_active(psi)` sets the regions.
    pub fn build(&self, is_active: &dyn Fn(f64) -> bool) -> Mesh {
        self.build_layered(is_active, &|_, _| 0)
    }

    /// Builds the Qua9 mesh; `is_active(psi)` sets the regions and `layer_of(active,
    /// zeta)` the layer of a cell from its centre's zeta. Every node, midside and centre
    /// nodes included, lies on the exact arcs and rays.
    pub fn build_layered(
        &self,
        is_active: &dyn Fn(f64) -> bool,
        layer_of: &dyn Fn(bool, f64) -> usize,
    ) -> Mesh {
        let psis = meridian_breaks(self);
        let zetas = thickness_breaks(self);
        let (ne_t, ne_m) = (zetas.len() - 1, psis.len() - 1);
        // Node grid: (2 ne_m + 1) columns in psi, (2 ne_t + 1) rows in zeta.
        let refine = |v: &[f64]| {
            let mut out = Vec::with_capacity(2 * v.len() - 1);
            for w in v.windows(2) {
                out.push(w[0]);
                out.push(0.5 * (w[0] + w[1]));
            }
            out.push(*v.last().unwrap());
            out
        };
        let (cols, mut rows) = (refine(&psis), refine(&zetas));
        for z in rows.iter_mut() {
            if z.abs() < 1e-9 * self.h {
                *z = 0.0;
            }
        }
        let nr = rows.len();
        let id = |c: usize, r: usize| c * nr + r;
        let mut mesh = Mesh::default();
        for &psi in &cols {
            for &zeta in &rows {
                let rho = self.radius + zeta;
                let (s, c) = psi.sin_cos();
                // Exactly zero on the axis.
                mesh.nodes
                    .push([if psi == 0.0 { 0.0 } else { rho * s }, rho * c]);
            }
        }
        for em in 0..ne_m {
            for et in 0..ne_t {
                let (c0, r0) = (2 * em, 2 * et);
                // xi along psi, eta along rho: positive Jacobian in (R, Z).
                let nodes = [
                    id(c0, r0),
                    id(c0 + 2, r0),
                    id(c0 + 2, r0 + 2),
                    id(c0, r0 + 2),
                    id(c0 + 1, r0),
                    id(c0 + 2, r0 + 1),
                    id(c0 + 1, r0 + 2),
                    id(c0, r0 + 1),
                    id(c0 + 1, r0 + 1),
                ];
                let psi_mid = cols[c0 + 1];
                let zeta_mid = rows[r0 + 1];
                let active = is_active(psi_mid);
                mesh.cells.push(Cell {
                    kind: CellKind::Quad9,
                    nodes: nodes.to_vec(),
                    region: Region {
                        active,
                        layer: layer_of(active, zeta_mid),
                        group: 0,
                    },
                });
            }
        }
        mesh.node_sets
            .insert("axis".into(), (0..nr).map(|r| id(0, r)).collect());
        if (self.theta - std::f64::consts::PI).abs() < 1e-12 {
            // A full meridian (a sphere): the last column lies on the axis too.
            let last = cols.len() - 1;
            for r in 0..nr {
                mesh.nodes[id(last, r)][0] = 0.0;
                mesh.node_sets.get_mut("axis").unwrap().push(id(last, r));
            }
        }
        if let Some(mid) = rows.iter().position(|&z| z == 0.0) {
            mesh.node_sets.insert(
                "midsurface".into(),
                (0..cols.len()).map(|c| id(c, mid)).collect(),
            );
        }
        mesh.node_sets.insert("apex".into(), vec![id(0, ne_t)]);
        let last = cols.len() - 1;
        let inner: Vec<[usize; 3]> = (0..ne_m)
            .map(|em| [id(2 * em, 0), id(2 * em + 2, 0), id(2 * em + 1, 0)])
            .collect();
        // Stored with the body on their left: inner from the pole, outer towards it.
        let outer: Vec<[usize; 3]> = (0..ne_m)
            .map(|em| {
                [
                    id(2 * em + 2, nr - 1),
                    id(2 * em, nr - 1),
                    id(2 * em + 1, nr - 1),
                ]
            })
            .collect();
        let edge: Vec<[usize; 3]> = (0..ne_t)
            .map(|et| [id(last, 2 * et), id(last, 2 * et + 2), id(last, 2 * et + 1)])
            .collect();
        mesh.edge_sets.insert("inner_surface".into(), inner);
        mesh.edge_sets.insert("outer_surface".into(), outer);
        mesh.edge_sets.insert("edge".into(), edge);
        mesh
    }
}
