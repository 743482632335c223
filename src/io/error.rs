//! Errors of part files: every problem of a file, each with the field it concerns.

use std::fmt;
use std::path::{Path, PathBuf};

use thiserror::Error as ThisError;

use crate::geometry::error::GeometryError;

/// One problem of a part file, with the field it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct PartProblem {
    /// The field: `name`, `units`, `vertices`, `vertices[3]`, `center_of_mass`, or an
    /// unknown field's name.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// The geometry error, when the problem is one.
    pub geometry: Option<GeometryError>,
    /// Where in the file the field's value starts (1-based line and column), when known.
    pub position: Option<(usize, usize)>,
}

impl PartProblem {
    pub(crate) fn new(field: impl Into<String>, message: impl Into<String>) -> PartProblem {
        PartProblem {
            field: field.into(),
            message: message.into(),
            geometry: None,
            position: None,
        }
    }
}

impl fmt::Display for PartProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((line, column)) = self.position {
            write!(f, "{line}:{column}: ")?;
        }
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

/// The problems, one a line, each naming the file.
fn list(path: &Path, problems: &[PartProblem]) -> String {
    let path = path.display();
    problems
        .iter()
        .map(|p| match p.position {
            Some(_) => format!("\n  - {path}:{p}"),
            None => format!("\n  - {path}: {p}"),
        })
        .collect::<String>()
}

/// Errors of part files. Every variant names the file.
#[derive(Debug, ThisError)]
pub enum PartFileError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error("{path}:{line}:{column}: not UTF-8 text (byte {byte:#04x})")]
    Encoding {
        /// The file.
        path: PathBuf,
        /// 1-based line of the first invalid byte.
        line: usize,
        /// 1-based column (in characters) of the first invalid byte.
        column: usize,
        /// The first invalid byte.
        byte: u8,
    },
    /// The file is not well-formed RON, or not a `Part(...)`.
    #[error("{path}:{line}:{column}: malformed part file: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The file is well-formed but its content is invalid: every problem found.
    #[error("{path}: invalid part ({} problem{}):{}", problems.len(), if problems.len() == 1 { "" } else { "s" }, list(path, problems))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Every problem.
        problems: Vec<PartProblem>,
    },
}

impl PartFileError {
    /// The problems of an [`PartFileError::Invalid`] file (empty for the other variants).
    pub fn problems(&self) -> &[PartProblem] {
        match self {
            PartFileError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}
