//! Planners on the step function of a kind's action model ([`crate::action`]).
//!
//! # Model
//!
//! A plan is a sequence of actions at world angles `φ₁, φ₂, …` (see [`crate::plan`] for the
//! conventions). For a kind with free angles ([`crate::action::model::ActionFrame::Free`]: push,
//! squeeze) only the differences `δ = φ_{k+1} − φ_k` matter: if the part rests with
//! part-frame normal `r` facing the last action, the next action meets it at
//! `ψ = r + δ` and leaves it at `f(ψ)`, where `f` is the push or squeeze function.
//!
//! The **state** is the set of part-frame normals the part may rest on. Before the first
//! action it is the whole circle; the first action (at any angle) maps the circle onto the
//! set `R` of all stable normals, one per step of `f` in a period. Every later state is a
//! subset of `R` modulo the period `p`, held exactly as a sorted list of step indices (no
//! tolerance is involved in telling states apart). The goal is a single normal.
//!
//! For a state `S`, the relative angle `δ` acts alike between the *critical values*
//! `b_j − s` (`b_j` a breakpoint, `s ∈ S`), taken modulo `p`: at most `|S|·m` classes, for
//! `m` steps per period. The planner uses the middle of each class, so the chosen angle has
//! the largest margin `(hi − lo)/2` to a breakpoint for every orientation entering the step,
//! and the plan reports that margin.
//!
//! # Planners
//!
//! - [`plan`]: graph search ([`search`]) over states with petgraph's A*: fewest actions
//!   first, then least total guaranteed distance. Each step's distance is the worst over
//!   the orientations entering it, `max_{s∈S} d(s + δ, f(s + δ))`, from the model's
//!   [`crate::action::model::ActionModel::step_distance`] `d(ψ_start, result)`, kept by its
//!   arguments so that no step is costed twice (for the first step, the worst over every start at least
//!   [`PlanOptions::start_margin`] from a breakpoint, at the covered ends of each step;
//!   `+∞` counts as an unbounded step, which the search avoids first). By default the search is
//!   pruned with the exact remaining-length bound of Goldberg's interval widths
//!   ([`goldberg`]); [`PlanOptions::interval_pruning`] `= false` runs plain breadth-first
//!   layers instead (independent of Goldberg, for tests).
//! - [`goldberg::plan_goldberg`]: Goldberg's greedy interval algorithm (1993), which yields
//!   a plan of the same (optimal) length.
//! - For a kind whose angles are limited to windows
//!   ([`crate::action::model::ActionFrame::Limited`]: pushers fixed within angle ranges), [`plan`]
//!   runs a layered search that also tracks where the last action may be (module `limited`:
//!   fewest actions, every angle inside its window, alternation kept); Goldberg's
//!   algorithm does not apply. Conveyor fences, whose steps hand on orientation windows
//!   rather than points, have a search of their own ([`crate::fences::search`]).
//! - [`part::plan_part`]: a real part end to end (its kind's model, search cross-checked
//!   with Goldberg, exact replay).
//!
//! # Properties
//!
//! - every plan verifies ([`crate::verify`]) to one orientation modulo the period;
//! - Goldberg's algorithm and the search give the same length;
//! - plans of an `n`-gon have at most `2n − 1` steps (Chen & Ierardi 1995);
//! - the length does not change when the function is shifted (the part rotated).

pub(crate) mod classes;
pub(crate) mod costs;
pub(crate) mod dispatch;
pub(crate) mod options;
pub(crate) mod table;

pub mod branching;
pub mod goldberg;
mod limited;
pub mod part;
pub mod search;
#[cfg(test)]
mod tests;

pub use dispatch::plan;
pub use goldberg::plan_goldberg;
pub use options::{
    PlanOptions, DEFAULT_ANGLE_TOLERANCE, DEFAULT_BEAM_WIDTH, DEFAULT_MAX_STATES,
    DEFAULT_START_MARGIN,
};
