//! Errors of the action model: a simulated step of the evidence that could not finish.

use thiserror::Error as ThisError;

use crate::mechanics::error::MechanicsError;

/// Why one simulated step of the evidence
/// (`KindMechanics::simulate_step`) could not finish.
///
/// The messages include the mechanics error they wrap, so it is not also given as a
/// [`std::error::Error::source`] (a chain printer would say it twice).
#[derive(Debug, Clone, PartialEq, ThisError)]
pub(crate) enum StepSimulationError {
    /// The kind pushes, and the run has no support distribution to push with.
    #[error("a {kind} needs a support distribution")]
    NoSupport {
        /// The kind's name ([`super::kind::PlanKind::name`]).
        kind: &'static str,
    },
    /// The quasi-static simulation of a push failed.
    #[error("the simulation failed: {reason}")]
    Simulation {
        /// The simulator's error.
        reason: MechanicsError,
    },
    /// The quasi-static push that starts a push-grasp failed.
    #[error("the push failed: {reason}")]
    Push {
        /// The simulator's error.
        reason: MechanicsError,
    },
    /// The squeeze found no width at which the part is stable.
    #[error("the squeeze found no stable width")]
    NoStableWidth,
}

/// Why a kind's function with branches ([`super::branches::Branching::new`]) cannot be
/// built for a part: its knife edges cannot be told apart from each other or from the
/// breakpoints, or every edge the part may turn onto is a knife edge. Normals are
/// part-frame radians (the messages give them in degrees).
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum BranchingError {
    /// The kind plans no set-valued outcomes
    /// (`KindMechanics::refuses_branches`).
    #[error("{why}")]
    Refused {
        /// Why, in words.
        why: &'static str,
    },
    /// A knife normal lies in no step of the function (a malformed function).
    #[error("knife normal {:.6}° lies in no step", .normal.to_degrees())]
    OutsideSteps {
        /// The knife normal.
        normal: f64,
    },
    /// A knife normal lies on a breakpoint of the function.
    #[error(
        "the knife edge at normal {:.6}° lies on a breakpoint of the {kind} function",
        .normal.to_degrees()
    )]
    OnBreakpoint {
        /// The knife normal.
        normal: f64,
        /// The kind's name ([`super::kind::PlanKind::name`]).
        kind: &'static str,
    },
    /// Two knife edges lie in the capture interval of one step.
    #[error(
        "two knife edges, at normals {:.6}° and {:.6}°, share a capture interval",
        .first.to_degrees(),
        .second.to_degrees()
    )]
    SharedCapture {
        /// The normal of the knife edge already in the step (its result, in `[0, 2π)`).
        first: f64,
        /// The other knife normal.
        second: f64,
    },
    /// A knife normal lies too close to the stable normal of its step.
    #[error(
        "the knife edge at normal {:.6}° lies too close to a stable normal",
        .normal.to_degrees()
    )]
    NearStable {
        /// The knife normal.
        normal: f64,
    },
    /// Past a knife edge, every stable edge is a knife edge.
    #[error(
        "every stable edge of the {kind} function past the knife edge at normal {:.6}° is a \
         knife edge",
        .normal.to_degrees()
    )]
    OnlyKnives {
        /// The kind's name ([`super::kind::PlanKind::name`]).
        kind: &'static str,
        /// The knife normal walked from.
        normal: f64,
    },
    /// The function with branches breaks the invariants of a step function
    /// ([`crate::mechanics::StepFunction::check_invariants`]).
    #[error("the {kind} function with knife edges: {reason}")]
    Invariants {
        /// The kind's name ([`super::kind::PlanKind::name`]).
        kind: &'static str,
        /// The first violated invariant, in words.
        reason: String,
    },
}
