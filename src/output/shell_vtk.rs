//! ParaView output of the shell, lined up with the solid's: the meridian as a polyline in
//! the (x, z) plane (x = r, y = 0), and the revolved 3D surface, with point data thickness
//! (mm), kappa (1/mm), rotation phi - psi (rad), stretch, strains g_s, g_t (-), p_s, p_t
//! (1/mm), resultants N_s, N_t (N/mm), M_s, M_t (N mm/mm) and displacement (mm); .pvd series
//! of the path in path order (arclength as time).

use std::path::Path;

use shell1d::{FieldSample, ShellModel};
use vtkio::model::{
    Attribute, Attributes, CellType, Cells, DataArray, ElementType, IOBuffer,
    UnstructuredGridPiece, VertexNumbers,
};

pub use super::vtk::StateTag;
use super::vtk::{SeriesEntry, scalars, write_path_series, write_piece};
use crate::run::ShellRun;

/// Samples per element on the meridian, and segments around the axis.
const PER_ELEMENT: usize = 8;
const AZIMUTH: usize = 48;

fn point_data(
    f: &[FieldSample],
    reference: &[FieldSample],
    h: f64,
    copies: usize,
) -> Vec<Attribute> {
    let rep = |v: Vec<f64>| -> Vec<f64> { (0..copies).flat_map(|_| v.iter().copied()).collect() };
    let col = |g: &dyn Fn(&FieldSample) -> f64| rep(f.iter().map(g).collect());
    let mut disp = Vec::new();
    for j in 0..copies {
        let t = std::f64::consts::TAU * j as f64 / copies.max(1) as f64;
        for (s, r) in f.iter().zip(reference) {
            let (dr, dz) = (s.point.r - r.point.r, s.point.z - r.point.z);
            disp.extend([dr * t.cos(), dr * t.sin(), dz]);
        }
    }
    vec![
        Attribute::DataArray(DataArray {
            name: "displacement".into(),
            elem: ElementType::Vectors,
            data: IOBuffer::F64(disp),
        }),
        scalars("thickness", rep(vec![h; f.len()])),
        scalars("kappa", col(&|s| s.kappa)),
        scalars("rotation", col(&|s| s.rotation)),
        scalars("stretch", col(&|s| s.point.lambda)),
        scalars("g_s", col(&|s| s.strains[0])),
        scalars("g_t", col(&|s| s.strains[1])),
        scalars("p_s", col(&|s| s.strains[2])),
        scalars("p_t", col(&|s| s.strains[3])),
        scalars("N_s", col(&|s| s.resultants[0])),
        scalars("N_t", col(&|s| s.resultants[1])),
        scalars("M_s", col(&|s| s.resultants[2])),
        scalars("M_t", col(&|s| s.resultants[3])),
    ]
}

fn write(
    path: &Path,
    m: &ShellModel,
    piece: UnstructuredGridPiece,
    tag: StateTag,
) -> Result<(), String> {
    write_piece(path, piece, "snapcap shell", &tag.field(m.params.radius))
}

/// The quadrilaterals of a meridian of `n` samples revolved in [`AZIMUTH`] copies (the
/// points of copy j are j n .. (j + 1) n), closed around the axis.
fn revolved_quads(n: usize) -> Cells {
    let id = |i: usize, j: usize| ((j % AZIMUTH) * n + i) as u64;
    let mut conn = Vec::with_capacity(4 * AZIMUTH * n);
    for j in 0..AZIMUTH {
        for i in 0..n - 1 {
            conn.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let nc = AZIMUTH * (n - 1);
    Cells {
        cell_verts: VertexNumbers::XML {
            connectivity: conn,
            offsets: (1..=nc as u64).map(|k| 4 * k).collect(),
        },
        types: vec![CellType::Quad; nc],
    }
}

/// The meridian of state `u` (at `tag`) as a VTU polyline.
pub fn write_meridian(path: &Path, m: &ShellModel, u: &[f64], tag: StateTag) -> Result<(), String> {
    let kappa = tag.kappa;
    let f = m.field_samples(u, kappa, PER_ELEMENT);
    let reference = m.field_samples(&m.reference_state(), 0.0, PER_ELEMENT);
    let n = f.len();
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(f.iter().flat_map(|s| [s.point.r, 0.0, s.point.z]).collect()),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: vec![n as u64],
            },
            types: vec![CellType::PolyLine],
        },
        data: Attributes {
            point: point_data(&f, &reference, m.params.h, 1),
            cell: vec![],
        },
    };
    write(path, m, piece, tag)
}

/// The revolved surface of state `u` (at `tag`) as a VTU of quadrilaterals.
pub fn write_surface(path: &Path, m: &ShellModel, u: &[f64], tag: StateTag) -> Result<(), String> {
    let kappa = tag.kappa;
    let f = m.field_samples(u, kappa, PER_ELEMENT);
    let reference = m.field_samples(&m.reference_state(), 0.0, PER_ELEMENT);
    let n = f.len();
    let mut points = Vec::with_capacity(3 * n * AZIMUTH);
    for j in 0..AZIMUTH {
        let t = std::f64::consts::TAU * j as f64 / AZIMUTH as f64;
        for s in &f {
            points.extend([s.point.r * t.cos(), s.point.r * t.sin(), s.point.z]);
        }
    }
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(points),
        cells: revolved_quads(n),
        data: Attributes {
            point: point_data(&f, &reference, m.params.h, AZIMUTH),
            cell: vec![],
        },
    };
    write(path, m, piece, tag)
}

/// Writes the shell's files of a run into `dir`: `shell_meridian_NNNN.vtu` for every path
/// point, `shell_surface_NNNN.vtu` for at most 40 of them, the reference and fold states,
/// and the series `shell_meridian.pvd`, `shell_surface.pvd` (the path's arclength as
/// time, the whole path in order) with `*_to_fold.pvd` (the path parameter as time, up
/// to the first fold).
pub fn write_shell_vtk(run: &ShellRun, dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let m = &run.model.model;
    // The state at path parameter lambda, arclength s (kappa = 0 on a load path).
    let tag = |lambda: f64, s: f64| StateTag {
        kappa: run.model.loads_at(lambda).0,
        parameter: lambda,
        arclength: s,
    };
    let u0 = m.reference_state();
    let start = StateTag::START;
    write_meridian(&dir.join("shell_meridian_reference.vtu"), m, &u0, start)?;
    write_surface(&dir.join("shell_surface_reference.vtu"), m, &u0, start)?;
    if let Some(s) = &run.snap {
        let at = tag(s.value, super::vtk::fold_arclength(&run.path));
        write_meridian(&dir.join("shell_meridian_fold.vtu"), m, &s.u, at)?;
        write_surface(&dir.join("shell_surface_fold.vtu"), m, &s.u, at)?;
    }
    let pts = &run.path.points;
    let every = pts.len().div_ceil(40).max(1);
    let fold_after = run.path.first_fold().map(|f| f.after);
    let (mut mer, mut sur) = (Vec::new(), Vec::new());
    for (i, q) in pts.iter().enumerate() {
        let entry = |file: String| SeriesEntry {
            s: q.s,
            kappa: q.lambda,
            file,
            before_fold: fold_after.is_none_or(|a| i < a),
        };
        let name = format!("shell_meridian_{i:04}.vtu");
        write_meridian(&dir.join(&name), m, &q.u, tag(q.lambda, q.s))?;
        mer.push(entry(name));
        if i % every == 0 || i + 1 == pts.len() {
            let name = format!("shell_surface_{i:04}.vtu");
            write_surface(&dir.join(&name), m, &q.u, tag(q.lambda, q.s))?;
            sur.push(entry(name));
        }
    }
    write_path_series(dir, "shell_meridian", &mer).map_err(|e| e.to_string())?;
    write_path_series(dir, "shell_surface", &sur).map_err(|e| e.to_string())
}

/// The bifurcation mode of harmonic `n` on the revolved surface of the state `u`: point
/// data `mode` (the displacement a cos(nt) e_r + b sin(nt) e_t + c cos(nt) e_z, scaled to
/// a largest magnitude of 1) next to the state's own fields.
pub fn write_mode(
    path: &Path,
    m: &ShellModel,
    u: &[f64],
    tag: StateTag,
    n: usize,
    local: &[Vec<f64>],
) -> Result<(), String> {
    let kappa = tag.kappa;
    let f = m.field_samples(u, kappa, PER_ELEMENT);
    let reference = m.field_samples(&m.reference_state(), 0.0, PER_ELEMENT);
    let np = f.len();
    // The mode's (a, b, c) at the same samples as field_samples (8 per element).
    let mut abc = Vec::with_capacity(np);
    for (e, ve) in local.iter().enumerate() {
        let le = m.element_length(e);
        let start = if e == 0 { 0 } else { 1 };
        for k in start..=PER_ELEMENT {
            let b = shell1d::hermite::hermite_basis(k as f64 / PER_ELEMENT as f64, le);
            let fv = |field: usize| {
                b.n[0] * ve[2 * field]
                    + b.n[1] * ve[2 * field + 1]
                    + b.n[2] * ve[6 + 2 * field]
                    + b.n[3] * ve[6 + 2 * field + 1]
            };
            abc.push([fv(0), fv(1), fv(2)]);
        }
    }
    let mut points = Vec::with_capacity(3 * np * AZIMUTH);
    let mut mode = Vec::with_capacity(3 * np * AZIMUTH);
    for j in 0..AZIMUTH {
        let t = std::f64::consts::TAU * j as f64 / AZIMUTH as f64;
        let (c, s) = ((n as f64 * t).cos(), (n as f64 * t).sin());
        for (sp, v) in f.iter().zip(&abc) {
            points.extend([sp.point.r * t.cos(), sp.point.r * t.sin(), sp.point.z]);
            let (dr, dt, dz) = (v[0] * c, v[1] * s, v[2] * c);
            mode.extend([dr * t.cos() - dt * t.sin(), dr * t.sin() + dt * t.cos(), dz]);
        }
    }
    super::vtk::scale_to_unit_peak(&mut mode);
    let mut data = point_data(&f, &reference, m.params.h, AZIMUTH);
    data.push(Attribute::DataArray(DataArray {
        name: "mode".into(),
        elem: ElementType::Vectors,
        data: IOBuffer::F64(mode),
    }));
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(points),
        cells: revolved_quads(np),
        data: Attributes {
            point: data,
            cell: vec![],
        },
    };
    write(path, m, piece, tag)
}
