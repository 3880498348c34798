//! How a command ends: 0 success (a cap without a fold too), 2 bad input,
//! 3 a solve that failed. One type carries the reason to `main`, which prints it and
//! exits with its code.

use std::process::ExitCode;

use thiserror::Error;

/// Why a command did not succeed.
#[derive(Debug, Error)]
pub enum Failure {
    /// The input (case, flags, mesh, sweep or results file, an output path the user named)
    /// cannot be used: exit 2.
    #[error("{0}")]
    BadInput(String),
    /// The input was valid but the solve failed (no convergence at the start, a sweep
    /// case missing from a merge): exit 3. What was computed is still written.
    #[error("{0}")]
    Solve(String),
}

impl Failure {
    pub fn bad(e: impl std::fmt::Display) -> Self {
        Failure::BadInput(e.to_string())
    }

    pub fn solve(e: impl std::fmt::Display) -> Self {
        Failure::Solve(e.to_string())
    }

    /// A file the user asked for could not be written: bad input (the destination).
    pub fn write(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        Failure::BadInput(format!("writing {}: {e}", path.display()))
    }

    pub fn code(&self) -> u8 {
        match self {
            Failure::BadInput(_) => 2,
            Failure::Solve(_) => 3,
        }
    }

    /// Prints the reason on stderr and gives the exit code.
    pub fn exit(&self) -> ExitCode {
        eprintln!("error: {self}");
        ExitCode::from(self.code())
    }
}

/// The exit code of a command's result.
pub fn exit_code(r: Result<(), Failure>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.exit(),
    }
}
