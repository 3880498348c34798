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
