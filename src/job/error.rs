//! Why a file could not be checked by its job ([`VerifyFileError`]).

use std::path::PathBuf;

use crate::fences::file::DesignFileError;
use crate::io::error::PartFileError;
use crate::plan::error::PlanError;
use crate::strategy::StrategyFileError;

/// Why a file could not be checked. (What a check finds — a plan that does not orient the
/// part, a stated field that differs — is its outcome, not an error.)
#[derive(Debug, thiserror::Error)]
pub enum VerifyFileError {
    /// The strategy file could not be read or is not one.
    #[error(transparent)]
    ReadPlan(#[from] StrategyFileError),
    /// The design file could not be read or is not one.
    #[error(transparent)]
    ReadDesign(#[from] DesignFileError),
    /// The strategy file does not state a valid plan.
    #[error("{}: {error}", file.display())]
    InvalidPlan {
        /// The strategy file.
        file: PathBuf,
        /// What is wrong with it.
        error: PlanError,
    },
    /// No part file was given and the file's field `part` is not a part name
    /// ([`crate::job::part_path::is_part_name`]).
    #[error("{}: field `part`: {name:?} is not a part name", file.display())]
    NotAPartName {
        /// The strategy or design file.
        file: PathBuf,
        /// Its field `part`.
        name: String,
    },
    /// The part file could not be loaded.
    #[error(transparent)]
    Part(#[from] PartFileError),
    /// The part's geometry is not the one the file was made for.
    #[error(
        "{}: geometry hash differs: the file was made for geometry {planned} but {} has \
         {found}",
        file.display(),
        part.display()
    )]
    GeometryMismatch {
        /// The strategy or design file.
        file: PathBuf,
        /// The part file.
        part: PathBuf,
        /// The hash the file states.
        planned: String,
        /// The part's hash.
        found: String,
    },
    /// The replay failed.
    #[error("{}: {error}", file.display())]
    Replay {
        /// The strategy file.
        file: PathBuf,
        /// Why.
        error: PlanError,
    },
    /// The file's simulated evidence cannot be recomputed (it asks for too many runs).
    #[error("{}: {message}", file.display())]
    Evidence {
        /// The strategy file.
        file: PathBuf,
        /// Why, naming the field.
        message: String,
    },
}
