//! ParaView output of the solid: VTU files (VTK XML unstructured grids, zlib-compressed)
//! with the meridian section in the (x, z) plane (x = r, y = 0), and .pvd collections that
//! play a path as a time series with kappa as time.
//!
//! Point data: `displacement` (u_r, 0, u_z) (mm), `pressure` (Cauchy, MPa), `growth` g,
//! `stress_rr`, `stress_zz`, `stress_rz`, `stress_tt`, `von_mises` (Cauchy, MPa); cell data
//! `region` (1 active, 0 passive, + 2 in the outer layer). Quadrature-point values are
//! extrapolated to each cell's nodes through the inverse of the Qua9 basis at the 3 x 3
//! Gauss points, then averaged over the cells sharing a node.

use std::io::Write;
use std::path::Path;

use nalgebra::DMatrix;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

use crate::material::cauchy_stress;
use crate::mesh::CellKind;
use crate::model::SolidModel;
use crate::reference::{Quad9, ReferenceElement, Tri7};

/// Nodal fields of one state.
pub struct NodalFields {
    pub displacement: Vec<[f64; 2]>,
    pub pressure: Vec<f64>,
    pub growth: Vec<f64>,
    /// (rr, zz, rz, tt, von Mises).
    pub stress: Vec<[f64; 5]>,
}

/// Computes the nodal fields of state `u` under stimulus `s`.
pub fn nodal_fields(m: &SolidModel, u: &[f64], s: f64) -> NodalFields {
    let nn = m.mesh.nodes.len();
    // Gauss point -> node extrapolation of each element type: the (pseudo-)inverse of its
    // basis evaluated at its quadrature points.
    let extrapolation = |e: &dyn ReferenceElement| {
        let gps = e.quadrature();
        let k = e.nodes();
        let mut nmat = DMatrix::zeros(gps.len(), k);
        let mut n = vec![0.0; k];
        let mut dn = vec![[0.0; 2]; k];
        for (g, &(xi, eta, _)) in gps.iter().enumerate() {
            e.basis(xi, eta, &mut n, &mut dn);
            for a in 0..k {
                nmat[(g, a)] = n[a];
            }
        }
        nmat.pseudo_inverse(1e-12)
            .expect("a full-rank basis at the quadrature points")
    };
    let (ext_q9, ext_t7) = (extrapolation(&Quad9), extrapolation(&Tri7));
    let mut sums = vec![[0.0f64; 7]; nn];
    let mut counts = vec![0usize; nn];
    for ci in 0..m.n_cells() {
        let el = m.element(ci);
        let cell = &m.mesh.cells[ci];
        let x: Vec<f64> = cell.nodes.iter().flat_map(|&k| m.position(u, k)).collect();
        let xv = nalgebra::DVector::from_column_slice(&x);
        let p = m.cell_pressure(u, ci);
        let extrapolate = match cell.kind {
            CellKind::Quad9 => &ext_q9,
            CellKind::Tri7 => &ext_t7,
        };
        let mut gp_vals = DMatrix::zeros(el.points.len(), 7);
        for (g, pt) in el.points.iter().enumerate() {
            let qv = &pt.axi.b * &xv;
            let q = [qv[0], qv[1], qv[2], qv[3], qv[4]];
            let pk: f64 = (0..3).map(|k| pt.p_basis[k] * p[k]).sum();
            let gr = 1.0 + s * pt.dg;
            let sig = cauchy_stress(&el.material, &q, pk, gr);
            let je = (q[0] * q[3] - q[1] * q[2]) * q[4] / gr.powi(3);
            let vm = (0.5
                * ((sig[0] - sig[1]).powi(2)
                    + (sig[1] - sig[3]).powi(2)
                    + (sig[3] - sig[0]).powi(2))
                + 3.0 * sig[2] * sig[2])
                .sqrt();
            let vals = [pk / je, gr, sig[0], sig[1], sig[2], sig[3], vm];
            for (c, v) in vals.iter().enumerate() {
                gp_vals[(g, c)] = *v;
            }
        }
        let nodal = extrapolate * gp_vals;
        for (a, &k) in cell.nodes.iter().enumerate() {
            for c in 0..7 {
                sums[k][c] += nodal[(a, c)];
            }
            counts[k] += 1;
        }
    }
    let mut f = NodalFields {
        displacement: Vec::with_capacity(nn),
        pressure: Vec::with_capacity(nn),
        growth: Vec::with_capacity(nn),
        stress: Vec::with_capacity(nn),
    };
    for k in 0..nn {
        let x = m.position(u, k);
        let x0 = m.mesh.nodes[k];
        f.displacement.push([x[0] - x0[0], x[1] - x0[1]]);
        let c = counts[k].max(1) as f64;
        let a = sums[k].map(|v| v / c);
        f.pressure.push(a[0]);
        f.growth.push(a[1]);
        f.stress.push([a[2], a[3], a[4], a[5], a[6]]);
    }
    f
}

/// A one-component point or cell array.
pub fn scalars(name: &str, data: Vec<f64>) -> Attribute {
    Attribute::DataArray(DataArray {
        name: name.into(),
        elem: ElementType::Scalars {
            num_comp: 1,
            lookup_table: None,
        },
        data: IOBuffer::F64(data),
    })
}

/// Writes state `u` (stimulus `s`) of `m` as a VTU file.
pub fn write_vtu(path: &Path, m: &SolidModel, u: &[f64], s: f64) -> Result<(), String> {
    let f = nodal_fields(m, u, s);
    let points: Vec<f64> = m
        .mesh
        .nodes
        .iter()
        .flat_map(|x| [x[0], 0.0, x[1]])
        .collect();
    let nc = m.mesh.cells.len();
    // Tri7 cells are written as VTK quadratic triangles (their bubble node is left out).
    let vtk_nodes = |c: &crate::mesh::Cell| -> Vec<usize> {
        match c.kind {
            CellKind::Quad9 => c.nodes[..9].to_vec(),
            CellKind::Tri7 => c.nodes[..6].to_vec(),
        }
    };
    let connectivity: Vec<u64> = m
        .mesh
        .cells
        .iter()
        .flat_map(|c| vtk_nodes(c).into_iter().map(|k| k as u64))
        .collect();
    let mut offsets = Vec::with_capacity(nc);
    let mut end = 0u64;
    for c in &m.mesh.cells {
        end += vtk_nodes(c).len() as u64;
        offsets.push(end);
    }
    let types: Vec<CellType> = m
        .mesh
        .cells
        .iter()
        .map(|c| match c.kind {
            CellKind::Quad9 => CellType::BiquadraticQuad,
            CellKind::Tri7 => CellType::QuadraticTriangle,
        })
        .collect();
    let region: Vec<f64> = m
        .mesh
        .cells
        .iter()
        .map(|c| (c.region.active as u8 as f64) + if c.region.outer { 2.0 } else { 0.0 })
        .collect();
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(points),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity,
                offsets,
            },
            types,
        },
        data: Attributes {
            point: vec![
                Attribute::DataArray(DataArray {
                    name: "displacement".into(),
                    elem: ElementType::Vectors,
                    data: IOBuffer::F64(
                        f.displacement
                            .iter()
                            .flat_map(|d| [d[0], 0.0, d[1]])
                            .collect(),
                    ),
                }),
                scalars("pressure", f.pressure),
                scalars("growth", f.growth),
                scalars("stress_rr", f.stress.iter().map(|v| v[0]).collect()),
                scalars("stress_zz", f.stress.iter().map(|v| v[1]).collect()),
                scalars("stress_rz", f.stress.iter().map(|v| v[2]).collect()),
                scalars("stress_tt", f.stress.iter().map(|v| v[3]).collect()),
                scalars("von_mises", f.stress.iter().map(|v| v[4]).collect()),
            ],
            cell: vec![scalars("region", region)],
        },
    };
    write_piece(path, piece, "snapcap solid")
}

/// Writes one unstructured-grid piece as a zlib-compressed VTU file.
pub fn write_piece(path: &Path, piece: UnstructuredGridPiece, title: &str) -> Result<(), String> {
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: title.into(),
        file_path: None,
        data: DataSet::inline(piece),
    };
    let xml = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, 6)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(path, xml.to_string()).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes a .pvd collection of (time, file name relative to the .pvd) entries.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "<?xml version=\"1.0\"?>")?;
    writeln!(
        f,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(f, "  <Collection>")?;
    for (t, file) in entries {
        writeln!(
            f,
            "    <DataSet timestep=\"{t:.12e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        )?;
    }
    writeln!(f, "  </Collection>")?;
    writeln!(f, "</VTKFile>")?;
    f.flush()
}
