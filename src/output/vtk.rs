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
