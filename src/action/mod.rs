//! The action model: what one action of a plan does to a part, what it costs, and which
//! actions a kind allows. Every plan kind implements [`ActionModel`]; the planners
//! ([`crate::planners`]), verification ([`crate::verify`]) and strategy files
//! ([`crate::plan::StrategyFile`]) are written once against it.
//!
//! # The model
//!
//! An action at world angle `φ` meets a part at orientation `θ` with the part-frame normal
//! `ψ = φ + π − θ` facing it (see [`crate::plan`] for the conventions). The kind's
//! [`StepFunction`] maps `ψ` to the stable normal `r` the part settles on, and the part then
//! rests at `θ' = φ + π − r`. An [`ActionModel`] gives:
//!
//! - [`ActionModel::function`]: that step function (push function, squeeze function, …);
//! - [`ActionModel::frame`]: which world angles an action may take. [`ActionFrame::Free`]:
//!   any, and only the differences between consecutive actions matter (a fence or a
//!   gripper that can be set at any angle: the plan is rotated at the end to put the part
//!   where the caller wants it). [`ActionFrame::Limited`]: absolute windows of world angles,
//!   optionally alternating between groups (pushers fixed to two sides, each within an
//!   angle range; conveyor fences, whose exit turn hands on windows rather than points,
//!   are planned by [`crate::fences::search`]);
//! - [`ActionModel::step_distance`]: the guaranteed travel of one action, for a part that
//!   meets it with normal `ψ` and turns to `r`; it sees the action (its index and world
//!   angle), so a slanted fence or a closing gripper can cost its own geometry, and it may
//!   fail with a [`MechanicsError`] (the planners report it as
//!   [`crate::PlanError::Distance`]).
//!
//! [`PlanKind`] is the one list of kinds: its variant is the tag in strategy files, and
//! [`PlanKind::model`] builds the model of a part. Every `match` on it lives in this file.
//!
//! # Why a trait, and an enum beside it
//!
//! The kinds carry different data (a belt's width and rails, a gripper's opening and
//! closure rate, precomputed distance tables), and the planners must not know them: a trait
//! object keeps the search, Goldberg's algorithm and the replay closed to new kinds. The
//! files, though, need a closed set of tags that deserializes without knowing any part, so
//! the tag is an exhaustive enum, matched in one place ([`PlanKind::model`],
//! [`PlanKind::name`], [`PlanKind::angle_key`]): a new variant that is not wired fails to
//! compile there instead of silently doing the wrong thing somewhere else.
//!
//! # Adding a kind
//!
//! 1. Write `src/action/<kind>.rs` with a type implementing [`ActionModel`]: build its step
//!    function from the part (a monotone step function with a period; see
//!    [`StepFunction`]), say its [`ActionFrame`], and give its fallible
//!    [`ActionModel::step_distance`] with a `# Guarantee` section saying why the distance
//!    holds for every support distribution, and which simulation checks it. A kind with
//!    free angles whose distance depends only on `(ψ_start, result)` needs only a
//!    [`StepDistances`] table and a [`FunctionModel`] (as `push.rs` and `squeeze.rs`).
//! 2. Add the variant to [`PlanKind`], to [`PlanKind::ALL`], and its arms to the `match`es
//!    of this file: the name, the angle key of its steps in strategy files
//!    (`<name>_angle_deg`), the one-line summary (command-line help), the words that say
//!    what its distances measure, and the constructors in [`PlanKind::model`] and
//!    [`PlanKind::function`]. The compiler lists every arm that is missing.
//! 3. Nothing else: [`crate::planners::part::plan_part`] plans it, [`crate::verify`]
//!    replays it, [`crate::plan::StrategyFile`] writes and reads it, and `pushplan
//!    strategies` and the command line list it through [`PlanKind::ALL`]. Add its
//!    strategies to `strategies/` (`pushplan strategies`) and tests that simulate its
//!    guarantees.
//!
//! [`FunctionModel`] is a model made of a step function and a distance closure, for
//! functions that do not come from a part (tests, benches, other programs).

use serde::{Deserialize, Serialize};

use crate::error::MechanicsError;
use crate::geometry::Part;
use crate::mechanics::StepFunction;
use crate::Tolerances;

pub mod branches;
pub mod distance;
mod push;
pub mod push_grasp;
pub mod robust;
mod squeeze;
pub mod symmetric;

pub use push::{push_model, PushModel};
pub use push_grasp::{push_grasp_model, PushGraspModel};
pub use squeeze::{squeeze_model, SqueezeModel};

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

/// The kinds of plans: the tag of a strategy file, and the one list of kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlanKind {
    /// Fence pushes (push function, Mani & Wilson).
    Push,
    /// Parallel-jaw squeezes (squeeze function, Goldberg 1993).
    Squeeze,
    /// Push-grasps: one jaw pushes the part flush, then the jaws squeeze it (Goldberg 1993).
    #[serde(rename = "push_grasp")]
    PushGrasp,
}

impl PlanKind {
    /// Every kind, in the order of strategy files and listings.
    pub const ALL: [PlanKind; 3] = [PlanKind::Push, PlanKind::Squeeze, PlanKind::PushGrasp];

    /// The kind's name in file names, the command line and messages: `push`, `squeeze`,
    /// `push-grasp` (its tag in strategy files is `push_grasp`, a RON identifier).
    pub fn name(self) -> &'static str {
        match self {
            PlanKind::Push => "push",
            PlanKind::Squeeze => "squeeze",
            PlanKind::PushGrasp => "push-grasp",
        }
    }

    /// The key of a step's angle in strategy files: `push_angle_deg`, `squeeze_angle_deg`.
    pub fn angle_key(self) -> &'static str {
        match self {
            PlanKind::Push => "push_angle_deg",
            PlanKind::Squeeze => "squeeze_angle_deg",
            PlanKind::PushGrasp => "push_grasp_angle_deg",
        }
    }

    /// What the kind's actions are, in a few words (command-line help).
    pub fn summary(self) -> &'static str {
        match self {
            PlanKind::Push => "Fence pushes",
            PlanKind::Squeeze => "Frictionless parallel-jaw squeezes",
            PlanKind::PushGrasp => {
                "Push-grasps: one jaw pushes the part flush, then the jaws squeeze"
            }
        }
    }

    /// What the kind's guaranteed distances measure, in words.
    pub fn distance_meaning(self) -> &'static str {
        match self {
            PlanKind::Push => "fence advance, exact COR-locus bound for any support distribution",
            PlanKind::Squeeze => "jaw closure once both jaws touch (exact for frictionless jaws)",
            PlanKind::PushGrasp => {
                "pushing jaw's normal push until flush (exact COR-locus bound) plus the jaw \
                 closure once both jaws touch"
            }
        }
    }

    /// The kind whose angle key is `key`, if any.
    pub fn from_angle_key(key: &str) -> Option<PlanKind> {
        PlanKind::ALL.into_iter().find(|k| k.angle_key() == key)
    }

    /// The action model of `part` for this kind.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::action::PlanKind;
    /// use pushplan::{geometry::Part, Tolerances, Vec2};
    /// let tol = Tolerances::default();
    /// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
    /// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
    /// let m = PlanKind::Squeeze.model(&p, &tol);
    /// // A rectangle's squeeze function has two steps per half turn.
    /// assert_eq!(m.function().steps.len(), 4);
    /// ```
    pub fn model<'p>(self, part: &'p Part, tol: &Tolerances) -> Box<dyn ActionModel + 'p> {
        match self {
            PlanKind::Push => Box::new(push_model(part, tol)),
            PlanKind::Squeeze => Box::new(squeeze_model(part, tol)),
            PlanKind::PushGrasp => Box::new(push_grasp_model(part, tol)),
        }
    }

    /// The step function of `part` for this kind, without the rest of the model (what
    /// verification needs).
    pub fn function(self, part: &Part, tol: &Tolerances) -> StepFunction {
        match self {
            PlanKind::Push => crate::mechanics::push::push_function(part, tol),
            PlanKind::Squeeze => crate::mechanics::squeeze::squeeze_function(part, tol),
            PlanKind::PushGrasp => push_grasp::push_grasp_function(part, tol),
        }
    }
}

impl std::fmt::Display for PlanKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
/// ([`push_model`], [`squeeze_model`]), and step functions that do not come from a part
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_keys_name_their_kind_and_round_trip() {
        for k in PlanKind::ALL {
            let tag = k.name().replace('-', "_");
            assert_eq!(k.angle_key(), format!("{tag}_angle_deg"));
            assert_eq!(PlanKind::from_angle_key(k.angle_key()), Some(k));
            let json = serde_json::to_value(k).unwrap();
            assert_eq!(json, tag.as_str());
        }
        assert_eq!(PlanKind::from_angle_key("fence_angle"), None);
    }
}
