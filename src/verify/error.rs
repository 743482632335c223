//! Errors of verification: a stated distance that cannot be recomputed.

use thiserror::Error as ThisError;

use crate::mechanics::error::MechanicsError;

/// Why the direct distance of a step could not be recomputed
/// ([`super::RecomputedStep::guaranteed_distance`]): the kind's distance failed at the
/// normal `psi` facing the action.
///
/// The message includes the mechanics error, so it is not also given as a
/// [`std::error::Error::source`] (a chain printer would say it twice).
#[derive(Debug, Clone, PartialEq, ThisError)]
#[error("at ψ = {:.6}°: {reason}", .psi.to_degrees())]
pub struct DistanceError {
    /// The part-frame normal facing the action where the distance failed (radians).
    pub psi: f64,
    /// The kind's error.
    pub reason: MechanicsError,
}
