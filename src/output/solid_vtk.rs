//! ParaView output of the solid: VTU files with the meridian section in the (x, z) plane
//! (x = r, y = 0) and .pvd series of a path.
//!
//! Point data: `displacement` (u_r, 0, u_z) (mm), `pressure` (Cauchy, MPa), `growth` g,
//! `stress_rr`, `stress_zz`, `stress_rz`, `stress_tt`, `von_mises` (Cauchy, MPa), recovered
//! by [`solid2d::fields::nodal_fields`]; cell data `region` (1 active, 0 passive, + 2 in the
//! outer layer).

use std::path::Path;

use solid2d::fields::nodal_fields;
use solid2d::mesh::CellKind;
use solid2d::model::SolidModel;
use vtkio::model::{
    Attribute, Attributes, CellType, Cells, DataArray, ElementType, IOBuffer,
    UnstructuredGridPiece, VertexNumbers,
};

use super::vtk::{SeriesEntry, StateTag, fold_arclength, scalars, write_path_series, write_piece};
use crate::run::SolidRun;

/// Writes state `u` of `m` (a cap of midsurface radius `radius`, mm) at `tag` (growth
/// parameter = `tag.parameter`, natural curvature `tag.kappa` in 1/mm) as a VTU file, with
/// the tag as field data ([`StateTag::field`]).
pub fn write_vtu(
    path: &Path,
    m: &SolidModel,
    u: &[f64],
    tag: StateTag,
    radius: f64,
) -> Result<(), String> {
    let (s, kappa) = (tag.parameter, tag.kappa);
    let f = nodal_fields(m, u, s);
    let points: Vec<f64> = m
        .mesh
        .nodes
        .iter()
        .flat_map(|x| [x[0], 0.0, x[1]])
        .collect();
    let nc = m.mesh.cells.len();
    // Tri7 cells are written as VTK quadratic triangles (their bubble node is left out).
    let vtk_nodes = |c: &solid2d::mesh::Cell| -> Vec<usize> {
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
        .map(|c| (c.region.active as u8 as f64) + 2.0 * c.region.layer as f64)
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
            cell: vec![
                scalars("region", region),
                scalars("kappa_path", vec![kappa; nc]),
            ],
        },
    };
    write_piece(path, piece, "snapcap solid", &tag.field(radius))
}

/// Writes `reference.vtu`, `fold.vtu` (if any), `path_NNNN.vtu` for every path point, and
/// the series `path.pvd` (the path's arclength as time: the whole path in order) and
/// `path_to_fold.pvd` (kappa as time, up to the first fold). Each piece carries its kappa
/// as cell data `kappa_path`.
pub fn write_vtk(run: &SolidRun, dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let m = &run.model.cap.model;
    let k = run.model.cap.params.kappa_per_parameter();
    let radius = run.model.cap.params.radius;
    let tag = |lambda: f64, s: f64| StateTag {
        kappa: lambda * k,
        parameter: lambda,
        arclength: s,
    };
    let start = StateTag::START;
    write_vtu(
        &dir.join("reference.vtu"),
        m,
        &m.reference_state(),
        start,
        radius,
    )?;
    let fold_after = run.path.first_fold().map(|f| f.after);
    if let Some(f) = run.path.first_fold() {
        let at = tag(f.lambda, fold_arclength(&run.path));
        write_vtu(&dir.join("fold.vtu"), m, &f.u, at, radius)?;
    }
    let mut series = Vec::new();
    for (i, q) in run.path.points.iter().enumerate() {
        let name = format!("path_{i:04}.vtu");
        write_vtu(&dir.join(&name), m, &q.u, tag(q.lambda, q.s), radius)?;
        series.push(SeriesEntry {
            s: q.s,
            kappa: q.lambda * k,
            file: name,
            before_fold: fold_after.is_none_or(|a| i < a),
        });
    }
    write_path_series(dir, "path", &series).map_err(|e| e.to_string())
}

/// Copies of the section around the axis in the solid's mode file.
const AZIMUTH: usize = 48;

/// The solid's bifurcation mode of harmonic `n` on the revolved body of the state `u`:
/// the section's cells split into linear sub-cells through all their nodes (a Qua9 into 4
/// quadrilaterals, a Tri7 into 4 triangles through its corner and midside nodes), each
/// revolved over [`AZIMUTH`] segments into hexahedra or wedges (those at the axis are
/// degenerate); point data `mode` (a cos(nt) e_r + b sin(nt) e_t + c cos(nt) e_z from the
/// nodal amplitudes `abc`, scaled to a largest magnitude of 1) and `displacement` (the
/// axisymmetric state's), with the tag as field data.
pub fn write_mode(
    path: &Path,
    m: &SolidModel,
    u: &[f64],
    radius: f64,
    tag: StateTag,
    n: usize,
    abc: &[[f64; 3]],
) -> Result<(), String> {
    let nn = m.mesh.nodes.len();
    let mut points = Vec::with_capacity(3 * nn * AZIMUTH);
    let mut mode = Vec::with_capacity(3 * nn * AZIMUTH);
    let mut displacement = Vec::with_capacity(3 * nn * AZIMUTH);
    for j in 0..AZIMUTH {
        let t = std::f64::consts::TAU * j as f64 / AZIMUTH as f64;
        let (cn, sn) = ((n as f64 * t).cos(), (n as f64 * t).sin());
        for (k, v) in abc.iter().enumerate() {
            let x = m.position(u, k);
            let x0 = m.mesh.nodes[k];
            points.extend([x[0] * t.cos(), x[0] * t.sin(), x[1]]);
            let (dr, dt, dz) = (v[0] * cn, v[1] * sn, v[2] * cn);
            mode.extend([dr * t.cos() - dt * t.sin(), dr * t.sin() + dt * t.cos(), dz]);
            let ur = x[0] - x0[0];
            displacement.extend([ur * t.cos(), ur * t.sin(), x[1] - x0[1]]);
        }
    }
    super::vtk::scale_to_unit_peak(&mut mode);
    let id = |node: usize, j: usize| ((j % AZIMUTH) * nn + node) as u64;
    let (mut connectivity, mut offsets, mut types) = (Vec::new(), Vec::new(), Vec::new());
    for cell in &m.mesh.cells {
        let c = &cell.nodes;
        let subs: Vec<Vec<usize>> = match cell.kind {
            CellKind::Quad9 => vec![
                vec![c[0], c[4], c[8], c[7]],
                vec![c[4], c[1], c[5], c[8]],
                vec![c[8], c[5], c[2], c[6]],
                vec![c[7], c[8], c[6], c[3]],
            ],
            CellKind::Tri7 => vec![
                vec![c[0], c[3], c[5]],
                vec![c[3], c[1], c[4]],
                vec![c[5], c[4], c[2]],
                vec![c[3], c[4], c[5]],
            ],
        };
        for sub in subs {
            for j in 0..AZIMUTH {
                connectivity.extend(sub.iter().map(|&k| id(k, j)));
                connectivity.extend(sub.iter().map(|&k| id(k, j + 1)));
                offsets.push(connectivity.len() as u64);
                types.push(if sub.len() == 4 {
                    CellType::Hexahedron
                } else {
                    CellType::Wedge
                });
            }
        }
    }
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
                    name: "mode".into(),
                    elem: ElementType::Vectors,
                    data: IOBuffer::F64(mode),
                }),
                Attribute::DataArray(DataArray {
                    name: "displacement".into(),
                    elem: ElementType::Vectors,
                    data: IOBuffer::F64(displacement),
                }),
            ],
            cell: vec![],
        },
    };
    write_piece(
        path,
        piece,
        &format!("snapcap solid bifurcation mode n = {n}"),
        &tag.field(radius),
    )
}
