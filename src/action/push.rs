//! Fence pushes: the push function and the exact COR-locus bound of
//! [`super::distance::PushStepDistances`] for a fence face perpendicular to its motion.

use super::distance::PushStepDistances;
use super::{Action, ActionModel, PlanKind};
use crate::error::MechanicsError;
use crate::geometry::Part;
use crate::mechanics::push::push_function;
use crate::mechanics::StepFunction;
use crate::Tolerances;

/// Pushes with a straight frictionless fence at any world angle.
///
/// # Guarantee
///
/// Each step's distance is the guaranteed fence advance of
/// [`crate::mechanics::align::guaranteed_advance`] (the slowest rotation over the COR
/// locus of the part's circumscribed disk, for every support distribution); the
/// quasi-static simulator checks it in the tests.
#[derive(Debug, Clone)]
pub struct PushModel<'p> {
    function: StepFunction,
    distances: PushStepDistances<'p>,
}

impl<'p> PushModel<'p> {
    /// The push model of `part`.
    pub fn new(part: &'p Part, tol: &Tolerances) -> Self {
        Self {
            function: push_function(part, tol),
            distances: PushStepDistances::new(part, tol),
        }
    }
}

impl ActionModel for PushModel<'_> {
    fn kind(&self) -> PlanKind {
        PlanKind::Push
    }

    fn function(&self) -> &StepFunction {
        &self.function
    }

    fn step_distance(
        &self,
        _action: &Action,
        psi_start: f64,
        result: f64,
    ) -> Result<f64, MechanicsError> {
        self.distances.get(psi_start, result)
    }
}
