//! Errors of the action model: a simulated step of the evidence that could not finish.

use thiserror::Error as ThisError;

use crate::mechanics::error::MechanicsError;

/// Why one simulated step of the evidence
/// ([`super::capabilities::KindMechanics::simulate_step`]) could not finish.
///
/// The messages include the mechanics error they wrap, so it is not also given as a
/// [`std::error::Error::source`] (a chain printer would say it twice).
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum StepSimulationError {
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
