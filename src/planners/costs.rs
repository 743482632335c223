//! The guaranteed distances of a model's steps as the planners ask for them: fallible,
//! checked, and kept by their exact arguments.

use std::cell::RefCell;

use rustc_hash::FxHashMap;

use crate::action::{model::Action, model::ActionFrame, model::ActionModel};
use crate::plan::error::PlanError;

/// A model's [`ActionModel::step_distance`], checked (`≥ 0` or `+∞`) and memoized.
///
/// The planners ask for the same start many times (the states of a layer share
/// orientations and class boundaries, and Goldberg's algorithm repeats the search's steps),
/// so the answers are kept, keyed by the exact arguments: `(ψ_start, result)` for a kind
/// with [`ActionFrame::Free`] (whose distance depends on nothing else), with the action's
/// angle too for a limited one.
pub(crate) struct StepCosts<'m> {
    model: &'m dyn ActionModel,
    keyed_by_angle: bool,
    /// `None` when the model's distances are not worth keeping ([`ActionModel::memoize`]).
    known: Option<RefCell<Known>>,
}

/// Step distances by the bits of `(ψ_start, result, angle)`.
type Known = FxHashMap<(u64, u64, u64), f64>;

impl<'m> StepCosts<'m> {
    /// The costs of `model`.
    pub fn new(model: &'m dyn ActionModel) -> Self {
        Self {
            model,
            keyed_by_angle: !matches!(model.frame(), ActionFrame::Free),
            known: model.memoize().then(|| {
                RefCell::new(FxHashMap::with_capacity_and_hasher(
                    1024,
                    Default::default(),
                ))
            }),
        }
    }

    /// The guaranteed distance of `action` from `psi` to `result`.
    ///
    /// # Errors
    ///
    /// [`PlanError::Distance`] when the model fails, [`PlanError::InvalidDistance`] when it
    /// returns a negative value or NaN.
    #[inline]
    pub fn get(&self, action: &Action, psi: f64, result: f64) -> Result<f64, PlanError> {
        let angle = if self.keyed_by_angle {
            action.angle.to_bits()
        } else {
            0
        };
        let key = (psi.to_bits(), result.to_bits(), angle);
        if let Some(known) = &self.known {
            if let Some(&d) = known.borrow().get(&key) {
                return Ok(d);
            }
        }
        let d = self
            .model
            .step_distance(action, psi, result)
            .map_err(|source| PlanError::Distance { psi, source })?;
        // +∞ is a legitimate answer: no finite distance is guaranteed (a start whose walk
        // meets a zero-torque contact, where the part may translate without turning).
        if d >= 0.0 {
            if let Some(known) = &self.known {
                known.borrow_mut().insert(key, d);
            }
            Ok(d)
        } else {
            Err(PlanError::InvalidDistance { psi, value: d })
        }
    }
}
