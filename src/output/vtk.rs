//! Generic VTK XML output: unstructured-grid pieces as zlib-compressed VTU files, and .pvd
//! collections that play a path as a time series (ParaView sorts by time, so the time of a
//! path series must increase along the path).

use std::io::Write;
use std::path::Path;

use vtkio::model::{
    Attribute, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, UnstructuredGridPiece,
    Version, Vtk,
};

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

/// Where a written state lies on its path, for its field data: `kappa` (1/mm),
/// `kappa_R`, `parameter` (the path parameter: kappa, eps, p in MPa or M in N mm/mm) and
/// `arclength` (the path's s; NaN, and so left out, for a state between path points).
#[derive(Clone, Copy, Debug)]
pub struct StateTag {
    pub kappa: f64,
    pub parameter: f64,
    pub arclength: f64,
}

impl StateTag {
    /// The stress-free start.
    pub const START: StateTag = StateTag {
        kappa: 0.0,
        parameter: 0.0,
        arclength: 0.0,
    };

    /// The field data of a cap of midsurface radius `radius` (mm).
    pub fn field(&self, radius: f64) -> [(&'static str, f64); 4] {
        [
            ("kappa", self.kappa),
            ("kappa_R", self.kappa * radius),
            ("parameter", self.parameter),
            ("arclength", self.arclength),
        ]
    }
}

/// Scales a field of 3-vectors (x, y, z, x, y, z, ...) to a largest magnitude of 1 (a
/// mode's amplitude is arbitrary; left as is when it is zero).
pub fn scale_to_unit_peak(vectors: &mut [f64]) {
    let peak = vectors
        .chunks(3)
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .fold(0.0, f64::max)
        .max(1e-300);
    vectors.iter_mut().for_each(|v| *v /= peak);
}

/// Writes one unstructured-grid piece as a zlib-compressed VTU file, with `field` as the
/// grid's field data (one value per name: the state's kappa, path parameter, arclength;
/// values that are not finite are left out).
pub fn write_piece(
    path: &Path,
    piece: UnstructuredGridPiece,
    title: &str,
    field: &[(&str, f64)],
) -> Result<(), String> {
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
    let text = with_field_data(&xml.to_string(), field);
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The VTU text with a `<FieldData>` block of one-tuple Float64 arrays at the start of the
/// grid (vtkio writes no field data; an ASCII array needs no compression header, and the
/// pieces' arrays are inline, so no offset moves).
fn with_field_data(xml: &str, field: &[(&str, f64)]) -> String {
    const GRID: &str = "<UnstructuredGrid>";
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

/// The path's arclength at its first fold (NaN without one).
pub fn fold_arclength(path: &crate::continuation::Path) -> f64 {
    path.points_with_folds()
        .iter()
        .find(|q| q.is_fold)
        .map_or(f64::NAN, |q| q.s)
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

/// One state of a path series: its arclength s, kappa (1/mm, or the load parameter), the
/// file name, and whether it lies up to the first fold.
pub struct SeriesEntry {
    pub s: f64,
    pub kappa: f64,
    pub file: String,
    pub before_fold: bool,
}

/// Writes a path as `NAME.pvd`, time = the path's arclength (strictly increasing in file
/// order: ParaView sorts times, and kappa rises to the fold and falls after it), and
/// `NAME_to_fold.pvd`, time = kappa for the states up to the first fold, where kappa
/// increases (for reading the stimulus off ParaView's time axis).
pub fn write_path_series(dir: &Path, name: &str, entries: &[SeriesEntry]) -> std::io::Result<()> {
    let by_s: Vec<(f64, String)> = entries.iter().map(|e| (e.s, e.file.clone())).collect();
    write_pvd(&dir.join(format!("{name}.pvd")), &by_s)?;
    let mut by_kappa: Vec<(f64, String)> = Vec::new();
    for e in entries.iter().take_while(|e| e.before_fold) {
        if by_kappa.last().is_none_or(|(k, _)| e.kappa > *k) {
            by_kappa.push((e.kappa, e.file.clone()));
        }
    }
    write_pvd(&dir.join(format!("{name}_to_fold.pvd")), &by_kappa)
}
