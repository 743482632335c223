//! The action model's types: one action, the frames that limit its angles, the trait every
//! plan kind implements, and [`FunctionModel`] for functions that come from no part.

use super::kind::PlanKind;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::StepFunction;

/// One action of a plan, as the distance of a step sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// The action's position in the plan (0 for the first).
    pub index: usize,
    /// Its world angle `φ` in radians. For a kind with [`ActionFrame::Free`] the plan is
    /// rotated after the search, so this is relative to the first action, and such a kind's
    /// distance must not depend on it.
    pub angle: f64,
    /// For [`ActionFrame::Limited`], the index of the window the angle lies in.
    pub window: Option<usize>,
}

/// A window of allowed world angles for an action of a [`ActionFrame::Limited`] kind.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionWindow {
    /// Smallest world angle (radians).
    pub from: f64,
    /// Largest world angle (radians), `from < to ≤ from + 2π`.
    pub to: f64,
    /// The group of the window (a rail of a belt): with [`ActionLimits::alternate`],
    /// consecutive actions lie in windows of different groups.
    pub group: usize,
}

/// The actions a [`ActionFrame::Limited`] kind allows.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionLimits {
    /// The windows: every action's world angle lies in one of them.
    pub windows: Vec<ActionWindow>,
    /// Consecutive actions lie in windows of different groups.
    pub alternate: bool,
}

/// Which world angles the actions of a kind may take.
#[derive(Debug, Clone, PartialEq)]
pub enum ActionFrame {
    /// Any world angle; only the differences between consecutive actions matter, and the
    /// distances do not depend on the angle.
    Free,
    /// Absolute windows of world angles (see [`ActionLimits`]).
    Limited(ActionLimits),
}

/// A plan kind: its step function, its actions and their guaranteed distances (see the
/// module docs).
pub trait ActionModel: Sync {
    /// The kind's tag.
    fn kind(&self) -> PlanKind;

    /// The step function: part-frame normal facing the action → stable normal reached.
    fn function(&self) -> &StepFunction;

    /// Which world angles the actions may take.
    fn frame(&self) -> ActionFrame {
        ActionFrame::Free
    }

    /// The guaranteed travel of `action` for a part that meets it with part-frame normal
    /// `psi_start` (radians, in `[0, 2π)`) and turns to the stable normal `result`
    /// (unwrapped: `result − psi_start` is the signed rotation). `+∞` when no finite travel
    /// is guaranteed.
    ///
    /// # Errors
    ///
    /// A [`MechanicsError`] when the distance cannot be computed (a start at an unstable
    /// equilibrium, a solver that did not converge).
    fn step_distance(
        &self,
        action: &Action,
        psi_start: f64,
        result: f64,
    ) -> Result<f64, MechanicsError>;

    /// Whether the planners keep the step distances they ask for, keyed by their exact
    /// arguments (they ask for the same ones many times). Default `true`; a kind whose
    /// distance is cheaper than a hash lookup says `false`.
    fn memoize(&self) -> bool {
        true
    }
}

/// The guaranteed distance of one step, for a kind whose distance depends only on where
/// the part meets the action and where it ends: `d(ψ_start, result)` (see
/// [`ActionModel::step_distance`]). Implemented by the push and squeeze distance tables
/// and by every closure `Fn(f64, f64) -> f64`.
pub trait StepDistances: Sync {
    /// The guaranteed travel from `psi_start` to `result`.
    ///
    /// # Errors
    ///
    /// As [`ActionModel::step_distance`].
    fn step_distance(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError>;

    /// Whether the planners should keep the answers (see [`ActionModel::memoize`]).
    fn memoize(&self) -> bool {
        true
    }
}

/// A closure is taken to be cheap: its answers are not kept.
impl<F: Fn(f64, f64) -> f64 + Sync> StepDistances for F {
    fn step_distance(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError> {
        Ok(self(psi_start, result))
    }

    fn memoize(&self) -> bool {
        false
    }
}

/// A model made of a step function and its step distances ([`StepDistances`], a closure
/// `d(ψ_start, result)` or a distance table), with free action angles unless limited by
/// [`FunctionModel::with_limits`]: the push and squeeze models of a part
/// ([`push_model`](crate::action::push_model), [`squeeze_model`](crate::action::squeeze_model)), and step functions that do not come from a part
/// (tests, benches, other programs).
///
/// # Examples
///
/// ```
/// use pushplan::action::{FunctionModel, PlanKind};
/// use pushplan::mechanics::{Step, StepFunction};
/// use pushplan::planners::{plan, PlanOptions};
/// use std::f64::consts::PI;
/// // A square-like function: one step per quarter turn, so one action orients it.
/// let steps = (0..4)
///     .map(|j| {
///         let o = 0.25 * PI + j as f64 * 0.5 * PI;
///         Step { from: o, to: o + 0.5 * PI, result: o + 0.25 * PI }
///     })
///     .collect();
/// let f = StepFunction { steps, period: 0.5 * PI };
/// let m = FunctionModel::new(PlanKind::Push, f, |a: f64, b: f64| (b - a).abs());
/// assert_eq!(plan(&m, &PlanOptions::default()).unwrap().steps.len(), 1);
/// ```
#[derive(Debug, Clone)]
pub struct FunctionModel<D> {
    kind: PlanKind,
    function: StepFunction,
    distances: D,
    frame: ActionFrame,
}

impl<D: StepDistances> FunctionModel<D> {
    /// The model of `function` under the name of `kind`, costed by `distances`.
    pub fn new(kind: PlanKind, function: StepFunction, distances: D) -> Self {
        Self {
            kind,
            function,
            distances,
            frame: ActionFrame::Free,
        }
    }

    /// The same model with its actions limited to `limits`.
    pub fn with_limits(self, limits: ActionLimits) -> Self {
        Self {
            frame: ActionFrame::Limited(limits),
            ..self
        }
    }
}

impl<D: StepDistances> ActionModel for FunctionModel<D> {
    fn kind(&self) -> PlanKind {
        self.kind
    }

    fn function(&self) -> &StepFunction {
        &self.function
    }

    fn frame(&self) -> ActionFrame {
        self.frame.clone()
    }

    fn step_distance(
        &self,
        _action: &Action,
        psi_start: f64,
        result: f64,
    ) -> Result<f64, MechanicsError> {
        self.distances.step_distance(psi_start, result)
    }

    fn memoize(&self) -> bool {
        self.distances.memoize()
    }
}
