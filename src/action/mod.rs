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
//!   [`crate::plan::error::PlanError::Distance`]).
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

pub mod branches;
pub mod distance;
pub(crate) mod kind;
pub(crate) mod model;
pub(crate) mod push;
pub mod push_grasp;
pub mod robust;
pub(crate) mod squeeze;
pub mod symmetric;

pub use kind::PlanKind;
pub use model::{
    Action, ActionFrame, ActionLimits, ActionModel, ActionWindow, FunctionModel, StepDistances,
};
pub use push::{push_model, PushModel};
pub use push_grasp::{push_grasp_model, PushGraspModel};
pub use squeeze::{squeeze_model, SqueezeModel};

use crate::geometry::polygon::Part;
use crate::mechanics::StepFunction;
use crate::tol::Tolerances;

/// The constructors of each kind: the one place that wires a [`PlanKind`] to its model.
impl PlanKind {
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
            PlanKind::Push => Box::new(push::push_model(part, tol)),
            PlanKind::Squeeze => Box::new(squeeze::squeeze_model(part, tol)),
            PlanKind::PushGrasp => Box::new(push_grasp::push_grasp_model(part, tol)),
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
