//! Parallel-jaw squeezes: the squeeze function and the jaw closure of
//! [`SqueezeStepDistances`].

use super::distance::SqueezeStepDistances;
use super::{kind::PlanKind, model::FunctionModel, model::StepDistances};
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::squeeze::squeeze_function;
use crate::tol::Tolerances;

/// Squeezes with frictionless parallel jaws at any world angle.
pub type SqueezeModel<'p> = FunctionModel<SqueezeStepDistances<'p>>;

/// The squeeze model of `part`.
///
/// # Guarantee
///
/// Each step's distance is the jaw closure `w(ψ_start) − w(result)` once both jaws touch,
/// exact for frictionless jaws whatever the support distribution (see
/// [`super::distance`]); the phase before the second jaw touches is not included.
pub fn squeeze_model<'p>(part: &'p Part, tol: &Tolerances) -> SqueezeModel<'p> {
    FunctionModel::new(
        PlanKind::Squeeze,
        squeeze_function(part, tol),
        SqueezeStepDistances::new(part),
    )
}

impl StepDistances for SqueezeStepDistances<'_> {
    fn step_distance(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError> {
        Ok(self.get(psi_start, result))
    }
}
