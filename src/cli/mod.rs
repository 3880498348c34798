//! The command line's flags (`args`, clap); `main.rs` runs the commands, the demo is the
//! library's [`snapcap::demo`].

pub(crate) mod args;
