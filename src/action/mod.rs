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
//!   fail with a [`MechanicsError`](crate::mechanics::error::MechanicsError) (the planners report it as
//!   [`crate::plan::error::PlanError::Distance`]).
//!
//! [`PlanKind`] is the one list of kinds: its variant is the tag in strategy files, and
//! `PlanKind::mechanics`, [`PlanKind::model`] and [`PlanKind::function`] (in this file)
//! wire it to the kind's own file. Everything else a kind does is a method of its
//! `KindMechanics` implementation, in that file: its names, its knife edges
//! and angle allowance within the part's tolerances, the direct distance that verification
//! recomputes, the distance of a step onto a knife edge, and its simulated step for the
//! evidence.
//!
//! # Why a trait, and an enum beside it
//!
//! The kinds carry different data (a belt's width and rails, a gripper's opening and
//! closure rate, precomputed distance tables), and the planners must not know them: a trait
//! object keeps the search, Goldberg's algorithm and the replay closed to new kinds. The
//! files, though, need a closed set of tags that deserializes without knowing any part, so
//! the tag is an exhaustive enum, matched in one place (the three methods above): a new
//! variant that is not wired fails to compile there instead of silently doing the wrong
//! thing somewhere else.
//!
//! # Adding a kind
//!
//! 1. Write `src/action/<kind>.rs` (as `src/action/push.rs`, `src/action/squeeze.rs` and
//!    `src/action/push_grasp.rs` are written) with
//!    - a type implementing [`ActionModel`]: its step function from the part (a monotone
//!      step function with a period; see [`StepFunction`]), its [`ActionFrame`], and its
//!      fallible [`ActionModel::step_distance`] with a `# Guarantee` section saying why the
//!      distance holds for every support distribution, and which simulation checks it. A
//!      kind with free angles whose distance depends only on `(ψ_start, result)` needs only
//!      a [`StepDistances`] table and a [`FunctionModel`] (as `push.rs` and `squeeze.rs`);
//!    - a unit type implementing `KindMechanics` (as `PushKind`,
//!      `SqueezeKind`, `PushGraspKind`).
//! 2. Add the variant to [`PlanKind`] and [`PlanKind::ALL`] in `src/action/kind.rs`, and its
//!    arms to the three `match`es of `src/action/mod.rs`. The compiler lists every arm that
//!    is missing.
//! 3. Nothing else: [`crate::planners::part::plan_part`] plans it, [`crate::verify`]
//!    replays it and recomputes its distances, [`crate::evidence`] simulates it,
//!    [`crate::plan::StrategyFile`] writes and reads it, and `pushplan strategies` and the
//!    command line list it through [`PlanKind::ALL`]. Add its strategies to `strategies/`
//!    (`pushplan strategies`) and tests that simulate its guarantees.
//!
//! [`FunctionModel`] is a model made of a step function and a distance closure, for
//! functions that do not come from a part (tests, benches, other programs).

pub mod branches;
pub(crate) mod capabilities;
pub mod distance;
pub mod error;
pub(crate) mod kind;
pub(crate) mod model;
pub(crate) mod push;
pub mod push_grasp;
pub mod robust;
pub(crate) mod squeeze;
pub mod symmetric;

pub use kind::{FileKind, PlanKind};
pub use model::{
    Action, ActionFrame, ActionLimits, ActionModel, ActionWindow, FunctionModel, StepDistances,
};
pub use push::{push_model, PushModel};
pub use push_grasp::{push_grasp_model, PushGraspModel};
pub use squeeze::{squeeze_model, SqueezeModel};

use crate::geometry::polygon::Part;
use crate::mechanics::StepFunction;
use crate::tol::Tolerances;
use capabilities::KindMechanics;
use robust::{KnifeEdge, PartTolerances};

/// The one place that wires a [`PlanKind`] to its file: its capabilities, its model and its
/// step function.
impl PlanKind {
    /// The kind's capabilities (names, robustness, direct and branch distances, simulated
    /// step), implemented in the kind's own file.
    pub(crate) fn mechanics(self) -> &'static dyn KindMechanics {
        match self {
            PlanKind::Push => &push::PushKind,
            PlanKind::Squeeze => &squeeze::SqueezeKind,
            PlanKind::PushGrasp => &push_grasp::PushGraspKind,
        }
    }

    /// The kind's name in file names, the command line and messages: `push`, `squeeze`,
    /// `push-grasp` (its tag in strategy files is `push_grasp`, a RON identifier).
    pub fn name(self) -> &'static str {
        self.mechanics().names().name
    }

    /// The key of a step's angle in strategy files: `push_angle_deg`, `squeeze_angle_deg`.
    pub fn angle_key(self) -> &'static str {
        self.mechanics().names().angle_key
    }

    /// What the kind's actions are, in a few words (command-line help).
    pub fn summary(self) -> &'static str {
        self.mechanics().names().summary
    }

    /// What the kind's guaranteed distances measure, in words.
    pub fn distance_meaning(self) -> &'static str {
        self.mechanics().names().distance_meaning
    }

    /// The hull edges of `part` whose stability for this kind can flip within `tols`
    /// (`KindMechanics::knife_edges`).
    pub fn knife_edges(self, part: &Part, tols: &PartTolerances) -> Vec<KnifeEdge> {
        self.mechanics().knife_edges(part, tols)
    }

    /// How far this kind's breakpoints and stable normals of `part` can move within
    /// `tols` (`KindMechanics::angle_allowance`).
    pub fn angle_allowance(self, part: &Part, tols: &PartTolerances) -> f64 {
        self.mechanics().angle_allowance(part, tols)
    }

    /// How far (radians) a first step's covered starts widen on the nominal part's
    /// function (`KindMechanics::start_widening`).
    pub fn start_widening(self, part: &Part, tols: &PartTolerances) -> f64 {
        self.mechanics().start_widening(part, tols)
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
