//! Parallel-jaw squeezes: the squeeze function and the jaw closure of
//! [`super::distance::SqueezeStepDistances`].

use super::distance::SqueezeStepDistances;
use super::{Action, ActionModel, PlanKind};
use crate::error::MechanicsError;
use crate::geometry::Part;
use crate::mechanics::squeeze::squeeze_function;
use crate::mechanics::StepFunction;
use crate::Tolerances;

/// Squeezes with frictionless parallel jaws at any world angle.
///
/// # Guarantee
///
/// Each step's distance is the jaw closure `w(ψ_start) − w(result)` once both jaws touch,
/// exact for frictionless jaws whatever the support distribution (see
/// [`super::distance`]); the phase before the second jaw touches is not included.
#[derive(Debug, Clone)]
pub struct SqueezeModel<'p> {
    function: StepFunction,
    distances: SqueezeStepDistances<'p>,
}

impl<'p> SqueezeModel<'p> {
    /// The squeeze model of `part`.
    pub fn new(part: &'p Part, tol: &Tolerances) -> Self {
        Self {
            function: squeeze_function(part, tol),
            distances: SqueezeStepDistances::new(part),
        }
    }
}

impl ActionModel for SqueezeModel<'_> {
    fn kind(&self) -> PlanKind {
        PlanKind::Squeeze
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
        Ok(self.distances.get(psi_start, result))
    }
}
