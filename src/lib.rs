//! # snapcap: when does a spherical cap snap under a localized curvature stimulus?
//!
//! One way through the code: a case ([`case`]) is solved by a model ([`model::CapModel`],
//! implemented by [`shell`] and [`solid`]) that the driver ([`run`]) follows with the
//! path follower ([`continuation`]), recorded as [`record`]s by the [`harness`]; the CLI,
//! [`sweep`]s, [`figures`] and [`output`] only read and write records.
//!
//! | module | owns |
//! |---|---|
//! | [`case`] | the typed case file, its validation and dotted-key overrides |
//! | [`model`] | what a cap model gives the driver (the [`model::CapModel`] trait) |
//! | [`shell`] | the shell model behind the driver: case mapping, load parameters, extras |
//! | [`solid`] | the solid model behind the driver: case mapping, meshes, refusals |
//! | [`run`] | the driver: settings, stop rules, snap point, kappa_c, error, twin, record |
//! | [`record`] | the result records (JSON contract), serialised and read back |
//! | [`harness`] | a case solved by its models into records; compare |
//! | [`continuation`] | pseudo-arclength path following, fold detection and location |
//! | [`linalg`] | the solver interface: skyline and faer sparse LDL^T with inertia, inverse iteration |
//! | [`stability`] | the shell's symmetry check (harmonics K_n along a path) |
//! | [`sweep`] | sweep grids, resumable sharded runs, merge, results files |
//! | [`figures`] | the source paper's figures and tables from records |
//! | [`optimize`] | the active-edge search for theta_a* |
//! | [`classical`] | published clamped-cap tables and their driver |
//! | [`output`] | VTU/PVD, CSV and text writers, ParaView's pictures |
//! | `python` | the Python module `snapcap._snapcap` (feature `python`) |
//! | [`exit`] | exit statuses |

// Index loops mirror the index notation of the algorithms they implement.
#![allow(clippy::needless_range_loop)]

pub mod body;
pub mod calibration;
pub mod case;
pub mod classical;
pub mod continuation;
pub mod exit;
pub mod figures;
pub mod harness;
pub mod laminate;
pub mod linalg;
pub mod model;
pub mod optimize;
pub mod output;
#[cfg(feature = "python")]
pub mod python;
pub mod record;
pub mod run;
pub mod shell;
pub mod solid;
pub mod stability;
pub mod sweep;
