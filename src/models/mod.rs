//! The cap models behind the contract of [`crate::model`]: each maps a case to its crate's
//! model (refusing what it cannot honour), follows nothing itself, and samples its paths
//! and fields into records. None imports the driver, the harness or output.
//!
//! | module | model |
//! |---|---|
//! | [`shell`] | the Koiter shell (crate shell1d) |
//! | [`solid`] | the axisymmetric solid (crate solid2d) on the cap's section |
//! | [`body`] | a general axisymmetric body in the solid: the user's mesh bound by the case |

pub mod body;
pub mod shell;
pub mod solid;
