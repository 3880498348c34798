//! The case layer's error: which key is wrong and what is allowed. A command turns it
//! into bad input (exit 2).

use thiserror::Error;

#[derive(Debug, Error)]
pub enum CaseError {
    #[error("cannot read case file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("case file {path} is not valid: {message}")]
    Parse { path: String, message: String },
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

pub fn invalid(field: &str, message: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

impl From<CaseError> for crate::exit::Failure {
    fn from(e: CaseError) -> Self {
        crate::exit::Failure::BadInput(e.to_string())
    }
}
