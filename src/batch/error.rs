//! The errors that stop a batch before it plans.

use std::path::PathBuf;

use thiserror::Error as ThisError;

/// Errors that stop a batch before it plans (usage errors).
#[derive(Debug, ThisError)]
pub enum BatchError {
    /// An input path does not exist or cannot be read.
    #[error("{path}: {message}", path = path.display())]
    Input {
        /// The path.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No part file among the inputs.
    #[error("no part files (*.ron, *.dxf) in {paths}")]
    NoParts {
        /// The inputs, joined.
        paths: String,
    },
    /// The output folder could not be created or written.
    #[error("{path}: {message}", path = path.display())]
    Output {
        /// The path.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
