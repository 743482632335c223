//! Fence pushes: the push function and the exact COR-locus bound of
//! [`PushStepDistances`] for a fence face perpendicular to its motion.

use std::f64::consts::PI;

use super::capabilities::{KindMechanics, KindNames, KnifeWords, SimulatedStep, StepInput};
use super::distance::{padded_push_step_distance, PushStepDistances};
use super::error::StepSimulationError;
use super::robust::{
    breakpoint_allowance, edge_knives, Breakpoints, EdgeContact, KnifeEdge, PartTolerances,
};
use super::{kind::PlanKind, model::FunctionModel, model::StepDistances};
use crate::geometry::polygon::Part;
use crate::mechanics::align::{padded_advance_until, Padding};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::push::push_function;
use crate::mechanics::simulate::{push_step_options, simulate_part};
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

/// The capabilities of fence pushes (`KindMechanics`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PushKind;

impl KindMechanics for PushKind {
    fn names(&self) -> KindNames {
        KindNames {
            name: "push",
            angle_key: "push_angle_deg",
            summary: "Fence pushes",
            distance_meaning: "fence advance, exact COR-locus bound for any support distribution",
        }
    }

    fn knife_edges(&self, part: &Part, tols: &PartTolerances) -> Vec<KnifeEdge> {
        edge_knives(part, EdgeContact::CenterOfMass, tols)
    }

    fn angle_allowance(&self, part: &Part, tols: &PartTolerances) -> f64 {
        breakpoint_allowance(part, Breakpoints::FromCenterOfMass, tols)
    }

    fn start_widening(&self, _part: &Part, _tols: &PartTolerances) -> f64 {
        // The push bound takes its first contact's angle from the part's own breakpoint
        // (its lever arm is at least `(R − δ) sin t` there); a push-grasp's closure does
        // not depend on the start.
        0.0
    }

    fn knife_words(&self) -> KnifeWords {
        KnifeWords {
            what: "the CM's foot",
            tolerance: "CM",
            room_factor: 1.0,
        }
    }

    fn direct_distance(
        &self,
        part: &Part,
        psi: f64,
        result: f64,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        padded_push_step_distance(part, psi, result, pad, tol)
    }

    fn branch_step_distance(
        &self,
        part: &Part,
        psi_start: f64,
        result: f64,
        _arc_end: Option<f64>,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        let until = padded_advance_until(part, psi_start, result, pad, tol)?;
        Ok(until.unwrap_or(f64::INFINITY))
    }

    fn samples_supports(&self) -> bool {
        true
    }

    fn simulate_step(&self, input: &StepInput<'_>) -> Result<SimulatedStep, StepSimulationError> {
        let support = input
            .support
            .ok_or(StepSimulationError::NoSupport { kind: "push" })?;
        let mut sim = push_step_options(input.function, input.psi);
        sim.record = input.record;
        let s = simulate_part(
            input.part.hull(),
            support,
            input.psi,
            PI / 2.0,
            &sim,
            input.tol,
        )
        .map_err(|reason| StepSimulationError::Simulation { reason })?;
        Ok(SimulatedStep {
            travel: s.advance,
            rotation: s.rotation,
            trace: Some(s.trace),
        })
    }
}
