//! Output written from records and runs, apart from the models: generic VTK writers
//! ([`vtk`]), each model's fields in ParaView ([`shell_vtk`], [`solid_vtk`]), CSV tables
//! ([`csv`]), the commands' text reports ([`text`]) and ParaView's pictures ([`render`]).

pub mod csv;
pub mod render;
pub mod shell_vtk;
pub mod solid_vtk;
pub mod text;
pub mod vtk;
