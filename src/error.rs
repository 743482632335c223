//! Crate error types: one enum per area, wrapped by [`Error`].

use thiserror::Error as ThisError;

/// Any error of the crate.
#[derive(Debug, ThisError)]
pub enum Error {
    /// Invalid geometry or arguments of the mechanics.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// Simulating a fence alignment failed.
    #[error(transparent)]
    AlignSim(#[from] crate::mechanics::align_stats::AlignSimError),
    /// Invalid part geometry.
    #[error(transparent)]
    Geometry(#[from] crate::geometry::GeometryError),
    /// A bad part file.
    #[error(transparent)]
    PartFile(#[from] crate::io::PartFileError),
    /// Planning or verification failed, or no plan exists.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A strategy file could not be read, parsed, serialized or written.
    #[error(transparent)]
    StrategyFile(#[from] crate::strategy::StrategyFileError),
    /// A catalog's folders could not be read or written.
    #[error(transparent)]
    Catalog(#[from] crate::catalog::CatalogError),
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

/// Errors of the planners and of plan verification.
///
/// [`PlanError::Unorientable`] is a normal outcome ("no plan exists"), not a bug.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum PlanError {
    /// No plan can meet the request; `reason` says why.
    #[error("no plan exists: {reason}")]
    Unorientable {
        /// Why no plan exists.
        reason: String,
    },
    /// The step function given to a planner or verifier is malformed.
    #[error("invalid step function: {reason}")]
    InvalidFunction {
        /// The violated invariant.
        reason: String,
    },
    /// The distance callback returned a negative or non-finite value.
    #[error("guaranteed distance for psi = {psi} rad must be >= 0 (or +inf), got {value}")]
    InvalidDistance {
        /// The start direction at which it was evaluated.
        psi: f64,
        /// The value returned.
        value: f64,
    },
    /// A kind's step distance failed.
    #[error("guaranteed distance for psi = {psi} rad: {source}")]
    Distance {
        /// The start direction at which it was evaluated.
        psi: f64,
        /// Why it failed.
        source: MechanicsError,
    },
    /// The search met more states than allowed.
    #[error("search stopped after {states} states (limit {limit})")]
    SearchLimit {
        /// States generated.
        states: usize,
        /// The limit.
        limit: usize,
    },
    /// A strategy file was made for another geometry than the part's.
    #[error(
        "geometry hash differs: the plan was made for geometry {planned}, the part has {found}"
    )]
    GeometryMismatch {
        /// The hash the file states.
        planned: String,
        /// The part's hash.
        found: String,
    },
    /// A planning option is out of its range.
    #[error("option `{option}`: {reason}")]
    InvalidOption {
        /// The option's name, as in [`crate::planners::PlanOptions`].
        option: &'static str,
        /// What it must be.
        reason: String,
    },
    /// A plan or strategy file is malformed.
    #[error("invalid plan: field `{field}`: {reason}")]
    InvalidPlan {
        /// The offending field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
}
