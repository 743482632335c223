//! The errors of fence design: [`FenceError`].

use crate::mechanics::error::MechanicsError;
use crate::plan::error::PlanError;

/// Errors of fence design.
#[derive(Debug, thiserror::Error)]
pub enum FenceError {
    /// A belt field is out of range.
    #[error("{field} {reason}")]
    InvalidBelt {
        /// The field (flag) name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// No design exists for this belt; the reason says what would make one fit.
    #[error("no fence design: {reason}")]
    Infeasible {
        /// Why, and what would fit.
        reason: String,
    },
    /// The exact bound of a fence failed (a bug, not a refusal).
    #[error("no plan exists: the exact bound failed: {0}")]
    Bound(MechanicsError),
    /// The planned fences did not replay exactly (a bug, not a refusal).
    #[error("no plan exists: the planned fences do not replay: {problems}")]
    NotReplayed {
        /// The replay's problems, joined.
        problems: String,
    },
    /// The replayed distances did not fit the planned layout (a bug, not a refusal).
    #[error("no plan exists: the replayed distances do not fit the planned layout: {reason}")]
    LayoutMismatch {
        /// Why: the layout error in words (`fences::layout` depends on this module through
        /// the belt, so it is not wrapped).
        reason: String,
    },
    /// The belt simulation of a planned design failed (a bug, not a refusal).
    #[error("no plan exists: the belt simulation failed: {summary}")]
    SimulationFailed {
        /// Failures and ratios, and the first failure.
        summary: String,
    },
    /// The planner failed for another reason.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The mechanics failed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
}
