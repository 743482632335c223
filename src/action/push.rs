//! Fence pushes: the push function and the exact COR-locus bound of
//! [`PushStepDistances`] for a fence face perpendicular to its motion.

use super::distance::PushStepDistances;
use super::{kind::PlanKind, model::FunctionModel, model::StepDistances};
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::push::push_function;
use crate::tol::Tolerances;

/// Pushes with a straight frictionless fence at any world angle.
pub type PushModel<'p> = FunctionModel<PushStepDistances<'p>>;

/// The push model of `part`.
///
/// # Guarantee
///
/// Each step's distance is the guaranteed fence advance of
/// [`crate::mechanics::align::guaranteed_advance`] (the slowest rotation over the COR
/// locus of the part's circumscribed disk, for every support distribution); the
/// quasi-static simulator checks it in the tests (`tests/it/align_sim.rs`,
/// `tests/it/plan_distances.rs`).
pub fn push_model<'p>(part: &'p Part, tol: &Tolerances) -> PushModel<'p> {
    FunctionModel::new(
        PlanKind::Push,
        push_function(part, tol),
        PushStepDistances::new(part, tol),
    )
}

impl StepDistances for PushStepDistances<'_> {
    fn step_distance(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError> {
        self.get(psi_start, result)
    }
}
