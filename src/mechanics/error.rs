//! Errors of the mechanics: invalid parameters, solvers that do not converge.

use thiserror::Error as ThisError;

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
