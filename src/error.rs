//! Crate error types: one enum per area, wrapped by [`Error`].

use thiserror::Error as ThisError;

/// Any error of the crate.
#[derive(Debug, ThisError)]
pub enum Error {
    /// Invalid geometry or arguments of the mechanics.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// Invalid part geometry.
    #[error(transparent)]
    Geometry(#[from] crate::geometry::GeometryError),
    /// A bad part file.
    #[error(transparent)]
    PartFile(#[from] crate::io::PartFileError),
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Errors of the mechanics (COR locus, supports, push distances).
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum MechanicsError {
    /// A parameter is out of its domain.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// What it was.
        value: f64,
    },
    /// An iterative solver did not converge.
    #[error("{solver} did not converge: {reason}")]
    NoConvergence {
        /// Which solver.
        solver: &'static str,
        /// Why.
        reason: String,
    },
}
