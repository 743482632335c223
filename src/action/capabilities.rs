//! What a plan kind gives beyond its action model ([`super::model::ActionModel`]): its
//! names, its robustness to the part's tolerances (knife edges and the angle allowance),
//! the direct distance that verification recomputes, the distance of a step onto a knife
//! edge, and one step of the Monte-Carlo evidence. Each kind's file implements
//! `KindMechanics`; `PlanKind::mechanics` is the one list that names them.

use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::support::Support;
use crate::mechanics::StepFunction;
use crate::tol::Tolerances;

use super::error::StepSimulationError;
use super::robust::{KnifeEdge, PartTolerances};

/// How a knife-edge refusal names what sits at the edge's end (see
/// `KindMechanics::knife_words`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnifeWords {
    /// What lies near the edge's end: "the CM's foot", "the other jaw's contact".
    pub what: &'static str,
    /// Which tolerance would settle it: "CM", "vertex".
    pub tolerance: &'static str,
    /// That tolerance, per unit of the knife edge's [`KnifeEdge::room`].
    pub room_factor: f64,
}

/// A kind's names and the words that describe it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KindNames {
    /// The name in file names, the command line and messages (`push`, `squeeze`,
    /// `push-grasp`).
    pub name: &'static str,
    /// The key of a step's angle in strategy files (`push_angle_deg`).
    pub angle_key: &'static str,
    /// What the kind's actions are, in a few words (command-line help).
    pub summary: &'static str,
    /// What the kind's guaranteed distances measure, in words.
    pub distance_meaning: &'static str,
}

/// What one simulated step of the evidence sees (`KindMechanics::simulate_step`).
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    /// The part.
    pub part: &'a Part,
    /// The run's support distribution, for a kind that samples one
    /// (`KindMechanics::samples_supports`).
    pub support: Option<&'a Support>,
    /// The part-frame normal facing the action when it starts (radians).
    pub psi: f64,
    /// The kind's step function of the part.
    pub function: &'a StepFunction,
    /// The part's push function (for kinds that push first).
    pub push_function: &'a StepFunction,
    /// Whether to record the trace of the rotation against the travel.
    pub record: bool,
    /// The numeric tolerances.
    pub tol: &'a Tolerances,
}

/// One simulated step: the travel of the fence or jaws, and the turn of the normal.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedStep {
    /// The travel (part units).
    pub travel: f64,
    /// The rotation, in the simulator's sign: the normal facing the action goes from `ψ` to
    /// `ψ − rotation`.
    pub rotation: f64,
    /// `(|rotation|, travel)` samples of a quasi-static push, when the kind's step is one
    /// (a push may be stopped where it meets a knife edge); `None` for a step whose travel
    /// does not depend on the support (a squeeze).
    pub trace: Option<Vec<(f64, f64)>>,
}

/// A kind's direct step distance `(ψ_start, result) ↦ d` for one part and one tolerance
/// set ([`KindMechanics::direct_distances`]).
pub type DirectDistances<'p> = Box<dyn Fn(f64, f64) -> Result<f64, MechanicsError> + 'p>;

/// The capabilities of one plan kind (module docs). Implemented by a unit type in the
/// kind's own file.
pub trait KindMechanics: Sync {
    /// The kind's names and words ([`KindNames`]).
    fn names(&self) -> KindNames;

    /// The hull edges of `part` whose stability for this kind can flip within `tols`, or
    /// whose well is too shallow to count ([`crate::action::robust`]).
    fn knife_edges(&self, part: &Part, tols: &PartTolerances) -> Vec<KnifeEdge>;

    /// The largest angle (radians) by which a breakpoint or a stable normal of this
    /// kind's function of `part` can move within `tols` ([`crate::action::robust`]).
    fn angle_allowance(&self, part: &Part, tols: &PartTolerances) -> f64;

    /// How far (radians) the ends of a first step's covered starts (the start margin from
    /// the breakpoints of the part as made) move towards the nominal part's breakpoints:
    /// the breakpoints' movement, unless the kind's distance measures the start from the
    /// part's own breakpoint (a push: [`crate::mechanics::align::padded_advance`]).
    fn start_widening(&self, part: &Part, tols: &PartTolerances) -> f64 {
        self.angle_allowance(part, tols)
    }

    /// How a refusal names a knife edge of this kind.
    fn knife_words(&self) -> KnifeWords;

    /// The guaranteed distance of a step from `psi` to `result` computed directly from the
    /// part's geometry (no table), over the tolerance set `pad` (every part and action
    /// within it; [`Padding::NONE`]: the nominal part), which verification recomputes every
    /// stated distance with. The caller widens `psi` by the entering orientation's own
    /// uncertainty; `pad` covers the rest (see [`crate::mechanics::align::padded_advance`]).
    ///
    /// # Errors
    ///
    /// The kind's distance failed (a start at an unstable equilibrium).
    fn direct_distance(
        &self,
        part: &Part,
        psi: f64,
        result: f64,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError>;

    /// [`Self::direct_distance`] for many steps of one part and one tolerance set: what
    /// verification calls for every class at every step. The default calls it each time;
    /// a kind whose direct distance builds something of the part's first builds it once.
    fn direct_distances<'p>(
        &'p self,
        part: &'p Part,
        pad: Padding,
        tol: Tolerances,
    ) -> DirectDistances<'p> {
        Box::new(move |psi, result| self.direct_distance(part, psi, result, &pad, &tol))
    }

    /// Why this kind's step function cannot represent `part`, if it cannot (a push-grasp
    /// whose push and squeeze functions do not compose into a step function).
    fn unrepresentable(&self, _part: &Part, _tol: &Tolerances) -> Option<String> {
        None
    }

    /// `Some(why)` when plans of this kind cannot have set-valued outcomes
    /// ([`crate::action::branches`]).
    fn refuses_branches(&self) -> Option<&'static str> {
        None
    }

    /// The guaranteed distance of a step from `psi_start` that ends on the knife-edge
    /// branch `result`; `arc_end` is where the arc of that branch ends, when it is one.
    ///
    /// # Errors
    ///
    /// The kind's distance failed, or the kind has no branches.
    fn branch_step_distance(
        &self,
        part: &Part,
        psi_start: f64,
        result: f64,
        arc_end: Option<f64>,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError>;

    /// Whether a simulated step needs a support distribution (a push does; the width alone
    /// decides a squeeze).
    fn samples_supports(&self) -> bool;

    /// Simulates one step of the evidence ([`crate::evidence`]).
    ///
    /// # Errors
    ///
    /// [`StepSimulationError`]: why the simulation could not finish.
    fn simulate_step(&self, input: &StepInput<'_>) -> Result<SimulatedStep, StepSimulationError>;
}
