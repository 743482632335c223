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
    /// The planner failed for another reason.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The mechanics failed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
}
