//! The command line's parts: the flags (`args`) and the demo (`demo`); `main.rs` runs the
//! commands.

pub(crate) mod args;
pub(crate) mod demo;
