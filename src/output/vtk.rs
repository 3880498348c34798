//! VTK XML output of field records: a [`FieldFrame`] as a zlib-compressed VTU file (and
//! read back from one), a [`PathFields`] series as VTU files with .pvd collections that
//! play the path as a time series (ParaView sorts by time, so the time of a path series
//! must increase along the path), and the revolution of a meridian-plane frame around the
//! axis. Nothing here knows a model: it draws records.

use std::io::Write;
use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

use crate::record::fields::{
    CellShape, FieldArray, FieldFrame, MODE_AMPLITUDES, PathFields, StateTag,
};

fn vtk_type(shape: CellShape) -> CellType {
    match shape {
        CellShape::PolyLine => CellType::PolyLine,
        CellShape::Quad9 => CellType::BiquadraticQuad,
        CellShape::Tri6 => CellType::QuadraticTriangle,
        CellShape::Quad4 => CellType::Quad,
        CellShape::Hexahedron => CellType::Hexahedron,
        CellShape::Wedge => CellType::Wedge,
    }
}

fn shape_of(t: CellType) -> Option<CellShape> {
    Some(match t {
        CellType::PolyLine => CellShape::PolyLine,
        CellType::BiquadraticQuad => CellShape::Quad9,
        CellType::QuadraticTriangle => CellShape::Tri6,
        CellType::Quad => CellShape::Quad4,
        CellType::Hexahedron => CellShape::Hexahedron,
        CellType::Wedge => CellShape::Wedge,
        _ => return None,
    })
}

fn attribute(a: &FieldArray) -> Attribute {
    Attribute::DataArray(DataArray {
        name: a.name.clone(),
        elem: if a.components == 3 {
            ElementType::Vectors
        } else {
            ElementType::Scalars {
                num_comp: a.components as u32,
                lookup_table: None,
            }
        },
        data: IOBuffer::F64(a.values.clone()),
    })
}

/// The frame as a VTK unstructured-grid piece.
fn piece(f: &FieldFrame) -> UnstructuredGridPiece {
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(f.cells.len());
    for (_, nodes) in &f.cells {
        connectivity.extend(nodes.iter().map(|&k| k as u64));
        offsets.push(connectivity.len() as u64);
    }
    UnstructuredGridPiece {
        points: IOBuffer::F64(f.points.iter().flatten().copied().collect()),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity,
                offsets,
            },
            types: f.cells.iter().map(|(s, _)| vtk_type(*s)).collect(),
        },
        data: Attributes {
            point: f.point_data.iter().map(attribute).collect(),
            cell: f.cell_data.iter().map(attribute).collect(),
        },
    }
}

/// Writes a frame as a zlib-compressed VTU file, with [`FieldFrame::field`] as the grid's
/// field data (values that are not finite are left out) and, for a mode frame, the
/// harmonic `n`.
pub fn write_frame(path: &Path, frame: &FieldFrame) -> Result<(), String> {
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: "snapcap".into(),
        file_path: None,
        data: DataSet::inline(piece(frame)),
    };
    let xml = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, 6)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut field: Vec<(&str, f64)> = frame.field().to_vec();
    if let Some(n) = frame.harmonic {
        field.push(("n", n as f64));
    }
    let text = with_field_data(&xml.to_string(), &field);
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

const GRID: &str = "<UnstructuredGrid>";

/// The VTU text with a `<FieldData>` block of one-tuple Float64 arrays at the start of the
/// grid (vtkio writes no field data; an ASCII array needs no compression header, and the
/// pieces' arrays are inline, so no offset moves).
fn with_field_data(xml: &str, field: &[(&str, f64)]) -> String {
    let Some(at) = xml.find(GRID) else {
        return xml.to_string();
    };
    if field.is_empty() {
        return xml.to_string();
    }
    let mut block = String::from("<FieldData>");
    // VTK parses ASCII arrays with C++ streams, which do not read nan or inf: a value
    // that is not finite is left out rather than written unreadably.
    for (name, v) in field.iter().filter(|(_, v)| v.is_finite()) {
        block.push_str(&format!(
            "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfTuples=\"1\" \
             format=\"ascii\">{v:e}</DataArray>"
        ));
    }
    block.push_str("</FieldData>");
    let cut = at + GRID.len();
    format!("{}{}{}", &xml[..cut], block, &xml[cut..])
}

/// The `<FieldData>` block of a VTU text (as [`with_field_data`] writes it) as (name,
/// value) pairs, and the text without it.
fn split_field_data(text: &str) -> Result<(Vec<(String, f64)>, String), String> {
    let (Some(a), Some(b)) = (text.find("<FieldData>"), text.find("</FieldData>")) else {
        return Ok((Vec::new(), text.to_string()));
    };
    let block = &text[a + "<FieldData>".len()..b];
    let mut field = Vec::new();
    for array in block.split("</DataArray>").filter(|s| !s.trim().is_empty()) {
        let name = array
            .split("Name=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .ok_or("a field data array without a name")?;
        let value = array
            .rsplit('>')
            .next()
            .and_then(|v| v.trim().parse::<f64>().ok())
            .ok_or_else(|| format!("field data `{name}` is not a number"))?;
        field.push((name.to_string(), value));
    }
    Ok((
        field,
        format!("{}{}", &text[..a], &text[b + "</FieldData>".len()..]),
    ))
}

/// Reads a VTU file written by [`write_frame`] back into its frame.
pub fn read_frame(path: &Path) -> Result<FieldFrame, String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(e.to_string()))?;
    let (field, xml) = split_field_data(&text).map_err(at)?;
    let vtk = Vtk::parse_xml(xml.as_bytes()).map_err(|e| at(e.to_string()))?;
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(at("not an unstructured grid".into()));
    };
    let piece = pieces
        .first()
        .ok_or_else(|| at("no piece".into()))?
        .load_piece_data(None)
        .map_err(|e| at(e.to_string()))?;
    let floats = |b: IOBuffer| -> Result<Vec<f64>, String> {
        b.cast_into::<f64>()
            .ok_or_else(|| at("an array that is not numeric".into()))
    };
    let points = floats(piece.points)?
        .chunks(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let (connectivity, offsets) = piece.cells.cell_verts.into_xml();
    let mut cells = Vec::with_capacity(offsets.len());
    let mut start = 0usize;
    for (t, end) in piece.cells.types.iter().zip(&offsets) {
        let shape = shape_of(*t).ok_or_else(|| at(format!("cell type {t:?}")))?;
        let end = *end as usize;
        cells.push((
            shape,
            connectivity[start..end]
                .iter()
                .map(|&k| k as usize)
                .collect(),
        ));
        start = end;
    }
    let arrays = |list: Vec<Attribute>| -> Result<Vec<FieldArray>, String> {
        list.into_iter()
            .map(|a| match a {
                Attribute::DataArray(d) => Ok(FieldArray {
                    name: d.name,
                    components: d.elem.num_comp() as usize,
                    values: floats(d.data)?,
                }),
                Attribute::Field { name, .. } => Err(at(format!("field attribute {name}"))),
            })
            .collect()
    };
    let get = |name: &str| {
        field
            .iter()
            .find(|(n, _)| n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    };
    Ok(FieldFrame {
        tag: StateTag {
            kappa: get("kappa"),
            parameter: get("parameter"),
            arclength: get("arclength"),
        },
        radius: get("radius"),
        points,
        cells,
        point_data: arrays(piece.data.point)?,
        cell_data: arrays(piece.data.cell)?,
        harmonic: field
            .iter()
            .find(|(n, _)| n == "n")
            .map(|(_, v)| *v as usize),
    })
}

/// Scales a field of 3-vectors to a largest magnitude of 1 (a mode's amplitude is
/// arbitrary; left as is when it is zero).
fn scale_to_unit_peak(vectors: &mut [f64]) {
    let peak = vectors
        .chunks(3)
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .fold(0.0, f64::max)
        .max(1e-300);
    vectors.iter_mut().for_each(|v| *v /= peak);
}

/// Linear sub-cells through all the nodes of a cell of the meridian plane: a polyline's
/// segments, a Quad9 as four quadrilaterals, a Tri6 as four triangles.
fn linear_pieces(shape: CellShape, c: &[usize]) -> Vec<Vec<usize>> {
    match shape {
        CellShape::PolyLine => c.windows(2).map(|w| w.to_vec()).collect(),
        CellShape::Quad9 => vec![
            vec![c[0], c[4], c[8], c[7]],
            vec![c[4], c[1], c[5], c[8]],
            vec![c[8], c[5], c[2], c[6]],
            vec![c[7], c[8], c[6], c[3]],
        ],
        CellShape::Tri6 => vec![
            vec![c[0], c[3], c[5]],
            vec![c[3], c[1], c[4]],
            vec![c[5], c[4], c[2]],
            vec![c[3], c[4], c[5]],
        ],
        _ => vec![c.to_vec()],
    }
}

/// The frame of the meridian plane revolved around the z axis in `copies` segments (the
/// points of copy j are j N .. (j + 1) N at azimuth t_j = 2 pi j / copies): a segment
/// sweeps a quadrilateral, a quadrilateral a hexahedron, a triangle a wedge (degenerate at
/// the axis). With `warp`, the points are first moved by the frame's `displacement`
/// (a section drawn in its deformed place). Vectors (v_r, 0, v_z) turn with the azimuth;
/// a mode frame's amplitudes (a, b, c) become the 3D mode
/// a cos(n t) e_r + b sin(n t) e_t + c cos(n t) e_z, scaled to a largest magnitude of 1;
/// scalars repeat; the cell data of a revolved cell is its meridian cell's.
pub fn revolve(frame: &FieldFrame, copies: usize, warp: bool) -> FieldFrame {
    let np = frame.points.len();
    let moved: Vec<[f64; 3]> = match (warp, frame.point_array("displacement")) {
        (true, Some(d)) => frame
            .points
            .iter()
            .zip(d.values.chunks(3))
            .map(|(p, d)| [p[0] + d[0], p[1] + d[1], p[2] + d[2]])
            .collect(),
        _ => frame.points.clone(),
    };
    let azimuth = |j: usize| std::f64::consts::TAU * j as f64 / copies.max(1) as f64;
    let mut points = Vec::with_capacity(np * copies);
    for j in 0..copies {
        let (c, s) = (azimuth(j).cos(), azimuth(j).sin());
        points.extend(moved.iter().map(|p| [p[0] * c, p[0] * s, p[2]]));
    }
    let id = |k: usize, j: usize| (j % copies) * np + k;
    let mut cells = Vec::new();
    let mut cell_data: Vec<FieldArray> = frame
        .cell_data
        .iter()
        .map(|a| FieldArray {
            values: Vec::new(),
            ..a.clone()
        })
        .collect();
    for (ci, (shape, nodes)) in frame.cells.iter().enumerate() {
        for sub in linear_pieces(*shape, nodes) {
            let swept = match sub.len() {
                2 => CellShape::Quad4,
                3 => CellShape::Wedge,
                _ => CellShape::Hexahedron,
            };
            for j in 0..copies {
                let conn = if sub.len() == 2 {
                    vec![
                        id(sub[0], j),
                        id(sub[1], j),
                        id(sub[1], j + 1),
                        id(sub[0], j + 1),
                    ]
                } else {
                    sub.iter()
                        .map(|&k| id(k, j))
                        .chain(sub.iter().map(|&k| id(k, j + 1)))
                        .collect()
                };
                cells.push((swept, conn));
                for (out, a) in cell_data.iter_mut().zip(&frame.cell_data) {
                    let m = a.components;
                    out.values
                        .extend_from_slice(&a.values[ci * m..(ci + 1) * m]);
                }
            }
        }
    }
    let point_data = frame
        .point_data
        .iter()
        .map(|a| {
            let mut values = Vec::with_capacity(a.values.len() * copies);
            for j in 0..copies {
                let t = azimuth(j);
                let (c, s) = (t.cos(), t.sin());
                match (a.components, frame.harmonic) {
                    (3, Some(n)) if a.name == MODE_AMPLITUDES => {
                        let (cn, sn) = ((n as f64 * t).cos(), (n as f64 * t).sin());
                        for v in a.values.chunks(3) {
                            let (dr, dt, dz) = (v[0] * cn, v[1] * sn, v[2] * cn);
                            values.extend([dr * c - dt * s, dr * s + dt * c, dz]);
                        }
                    }
                    (3, _) => {
                        for v in a.values.chunks(3) {
                            values.extend([v[0] * c - v[1] * s, v[0] * s + v[1] * c, v[2]]);
                        }
                    }
                    _ => values.extend_from_slice(&a.values),
                }
            }
            if a.name == MODE_AMPLITUDES && frame.harmonic.is_some() {
                scale_to_unit_peak(&mut values);
            }
            FieldArray {
                values,
                ..a.clone()
            }
        })
        .collect();
    FieldFrame {
        points,
        cells,
        point_data,
        cell_data,
        ..frame.clone()
    }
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

/// The files of one drawing of a path series: `{stem}_reference.vtu` (or the name given),
/// `{stem}_fold.vtu`, `{stem}_NNNN.vtu` and the series `{stem}.pvd`, `{stem}_to_fold.pvd`.
pub struct SeriesFiles<'a> {
    pub stem: &'a str,
    /// The reference and fold files' names, when not `{stem}_reference.vtu`, `{stem}_fold.vtu`.
    pub reference: Option<&'a str>,
    pub fold: Option<&'a str>,
}

impl SeriesFiles<'_> {
    /// The file of path point `i`.
    pub fn point(&self, i: usize) -> String {
        format!("{}_{i:04}.vtu", self.stem)
    }
}

/// Writes a drawing of a path's frames into `dir`: `draw` of the reference, the fold and
/// each path point `i` for which `keep(i)` holds (and always the last; the frames as they
/// are without `draw`), and the series
/// `{stem}.pvd` (time = the path's arclength, strictly increasing in file order: ParaView
/// sorts times, and kappa rises to the fold and falls after it) and `{stem}_to_fold.pvd`
/// (time = kappa on a stimulus path, else the parameter, for the states before the first
/// fold where it increases: the stimulus read off ParaView's time axis).
pub fn write_series(
    dir: &Path,
    fields: &PathFields,
    files: &SeriesFiles,
    keep: &dyn Fn(usize) -> bool,
    draw: Option<&dyn Fn(&FieldFrame) -> FieldFrame>,
) -> Result<(), String> {
    let write = |path: &Path, f: &FieldFrame| match draw {
        Some(d) => write_frame(path, &d(f)),
        None => write_frame(path, f),
    };
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let reference = files
        .reference
        .map_or_else(|| format!("{}_reference.vtu", files.stem), str::to_string);
    write(&dir.join(reference), &fields.reference)?;
    if let Some(f) = &fields.fold {
        let fold = files
            .fold
            .map_or_else(|| format!("{}_fold.vtu", files.stem), str::to_string);
        write(&dir.join(fold), f)?;
    }
    let last = fields.points.len().saturating_sub(1);
    let time_is_kappa = fields.points.iter().any(|f| f.tag.kappa != 0.0);
    let fold_s = fields.fold.as_ref().map_or(f64::NAN, |f| f.tag.arclength);
    let (mut by_s, mut to_fold) = (Vec::new(), Vec::<(f64, String)>::new());
    let mut before_fold = true;
    for (i, frame) in fields.points.iter().enumerate() {
        // A point lies before the first fold while its arclength is below the fold's
        // (`continuation::Path::first_fold_arclength`).
        before_fold &= frame.tag.arclength.partial_cmp(&fold_s) == Some(std::cmp::Ordering::Less)
            || fold_s.is_nan();
        if !(keep(i) || i == last) {
            continue;
        }
        let name = files.point(i);
        write(&dir.join(&name), frame)?;
        let t = &frame.tag;
        let time = if time_is_kappa { t.kappa } else { t.parameter };
        if before_fold && to_fold.last().is_none_or(|(k, _)| time > *k) {
            to_fold.push((time, name.clone()));
        }
        by_s.push((t.arclength, name));
    }
    let pvd = |suffix: &str, entries: &[(f64, String)]| {
        let p = dir.join(format!("{}{suffix}.pvd", files.stem));
        write_pvd(&p, entries).map_err(|e| format!("{}: {e}", p.display()))
    };
    pvd("", &by_s)?;
    pvd("_to_fold", &to_fold)
}

/// Reads back a path series written by [`write_series`] without a drawing: the
/// frames of `{stem}.pvd`'s files, the reference and the fold (when written). Point `i`
/// of the result is the i-th file of the series.
pub fn read_series(dir: &Path, files: &SeriesFiles) -> Result<PathFields, String> {
    let pvd = dir.join(format!("{}.pvd", files.stem));
    let text = std::fs::read_to_string(&pvd).map_err(|e| format!("{}: {e}", pvd.display()))?;
    let points = text
        .split("file=\"")
        .skip(1)
        .map(|s| {
            let name = s.split('"').next().unwrap_or_default();
            read_frame(&dir.join(name))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let reference = files
        .reference
        .map_or_else(|| format!("{}_reference.vtu", files.stem), str::to_string);
    let fold = files
        .fold
        .map_or_else(|| format!("{}_fold.vtu", files.stem), str::to_string);
    let fold = dir.join(fold);
    Ok(PathFields {
        reference: read_frame(&dir.join(reference))?,
        fold: fold.exists().then(|| read_frame(&fold)).transpose()?,
        points,
    })
}
