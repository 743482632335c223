//! Errors of the planners and of plan verification.

use thiserror::Error as ThisError;

use crate::mechanics::error::MechanicsError;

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
        /// The option's name, as in [`crate::planners::options::PlanOptions`].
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
