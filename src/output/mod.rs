//! Output written from records and runs, apart from the models: generic VTK writers
//! ([`vtk`]), each model's fields in ParaView ([`shell_vtk`], [`solid_vtk`]), CSV tables
//! ([`csv`]) and the commands' text reports ([`text`]).

pub mod csv;
pub mod shell_vtk;
pub mod solid_vtk;
pub mod text;
pub mod vtk;
