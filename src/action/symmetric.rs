//! A part symmetric to within its tolerances: planned on its symmetrized step function
//! ([`crate::mechanics::StepFunction::near_symmetry`]), its steps costed on the part itself.
//!
//! A part drawn a micron off a symmetry (a rectangle with one vertex moved by 1 µm) has a
//! step function of period 2π whose two halves differ by a few thousandths of a degree:
//! telling them apart needs every step's margin above that difference plus the angle
//! tolerance plus the breakpoints' movement within the part tolerances, which no fence
//! keeps. When the difference is smaller than the tolerances blur anyway, the part is
//! planned on the function averaged over its copies, with the smaller period, and oriented
//! modulo it: the plan states the period and the difference it ignored, every step keeps
//! the difference on top of its margin, and the replay is on the part's own function,
//! its final orientations taken modulo the smaller period.

use super::push_grasp::unwrapped_result;
use super::{kind::PlanKind, model::Action, model::ActionFrame, model::ActionModel};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::StepFunction;

/// The action model of a kind on the symmetrized function: steps are located on
/// `symmetrized`, and costed by `inner` from the part's own result (see the module docs).
pub struct SymmetrizedModel<'a> {
    inner: &'a dyn ActionModel,
    symmetrized: StepFunction,
    angle_tol: f64,
}

impl<'a> SymmetrizedModel<'a> {
    /// `inner` planned on `symmetrized` (which must have the same steps up to a difference
    /// smaller than every action's margin); `angle_tol` as [`crate::tol::Tolerances::angle`].
    pub fn new(inner: &'a dyn ActionModel, symmetrized: StepFunction, angle_tol: f64) -> Self {
        Self {
            inner,
            symmetrized,
            angle_tol,
        }
    }
}

impl ActionModel for SymmetrizedModel<'_> {
    fn kind(&self) -> PlanKind {
        self.inner.kind()
    }

    fn function(&self) -> &StepFunction {
        &self.symmetrized
    }

    fn frame(&self) -> ActionFrame {
        self.inner.frame()
    }

    fn step_distance(
        &self,
        action: &Action,
        psi_start: f64,
        _result: f64,
    ) -> Result<f64, MechanicsError> {
        match unwrapped_result(self.inner.function(), psi_start, self.angle_tol) {
            Some(result) => self.inner.step_distance(action, psi_start, result),
            None => Err(MechanicsError::InvalidParameter {
                name: "orientation",
                requirement: "away from an unstable equilibrium of the part's own function",
                value: psi_start,
            }),
        }
    }

    fn memoize(&self) -> bool {
        self.inner.memoize()
    }
}
