//! Parallel-jaw squeezes: the squeeze function and the jaw closure of
//! [`SqueezeStepDistances`].

use super::capabilities::{KindMechanics, KindNames, KnifeWords, SimulatedStep, StepInput};
use super::distance::{padded_squeeze_step_distance, SqueezeStepDistances};
use super::error::StepSimulationError;
use super::robust::{
    breakpoint_allowance, edge_knives, Breakpoints, EdgeContact, KnifeEdge, PartTolerances,
};
use super::{kind::PlanKind, model::FunctionModel, model::StepDistances};
use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::squeeze::squeeze_function;
use crate::mechanics::squeeze_sim::simulate_squeeze;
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

/// The capabilities of parallel-jaw squeezes (`KindMechanics`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SqueezeKind;

impl KindMechanics for SqueezeKind {
    fn names(&self) -> KindNames {
        KindNames {
            name: "squeeze",
            angle_key: "squeeze_angle_deg",
            summary: "Frictionless parallel-jaw squeezes",
            distance_meaning: "jaw closure once both jaws touch (exact for frictionless jaws)",
        }
    }

    fn knife_edges(&self, part: &Part, tols: &PartTolerances) -> Vec<KnifeEdge> {
        edge_knives(part, EdgeContact::OtherJaw, tols)
    }

    fn angle_allowance(&self, part: &Part, tols: &PartTolerances) -> f64 {
        breakpoint_allowance(part, Breakpoints::BetweenVertices, tols)
    }

    fn knife_words(&self) -> KnifeWords {
        KnifeWords {
            what: "the other jaw's contact",
            tolerance: "vertex",
            room_factor: 0.5,
        }
    }

    fn direct_distance(
        &self,
        part: &Part,
        psi: f64,
        result: f64,
        pad: &Padding,
        _tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        Ok(padded_squeeze_step_distance(part, psi, result, pad))
    }

    fn branch_step_distance(
        &self,
        part: &Part,
        psi_start: f64,
        result: f64,
        arc_end: Option<f64>,
        pad: &Padding,
        _tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        let end = arc_end.unwrap_or(result);
        Ok(padded_squeeze_step_distance(part, psi_start, end, pad))
    }

    fn samples_supports(&self) -> bool {
        false
    }

    fn simulate_step(&self, input: &StepInput<'_>) -> Result<SimulatedStep, StepSimulationError> {
        match simulate_squeeze(input.part.hull(), input.psi) {
            Some((closure, dpsi)) => Ok(SimulatedStep {
                travel: closure,
                rotation: -dpsi,
                trace: None,
            }),
            None => Err(StepSimulationError::NoStableWidth),
        }
    }
}
