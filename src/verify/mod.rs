//! Exact replay of a plan over every initial orientation, and the check of a strategy
//! file against its part.
//!
//! Independent of the planners: it composes the kind's step function
//! ([`crate::action::kind::PlanKind::function`]) directly with
//! [`crate::mechanics::StepFunction::locate`], with none of the planners' state tables,
//! search or distance tables.
//!
//! - [`verify_plan`]: replays world action angles on a step function;
//! - [`verify_strategy`]: checks a strategy file against its part (the geometry hash, then
//!   the replay of its steps, then every field the file states against what the part
//!   gives: [`FieldMismatch`] names each one that differs);
//! - [`verify_branching`]: replays every branch of a plan for a part with knife edges
//!   (set-valued outcomes, [`crate::action::branches`]);
//! - [`default_part_path`]: where a strategy file's part is found by default.
//!
//! # Method
//!
//! The first action at world angle `φ₁` meets a part at orientation `θ` with part-frame
//! normal `ψ = φ₁ + π − θ`. Over all `θ ∈ [0, 2π)` this runs once around the circle, so
//! the initial orientations fall into one open class per step of the function (all steps
//! of a full turn, not only one period): `θ ∈ (φ₁ + π − to_i, φ₁ + π − from_i)`, and the
//! class boundaries `θ = φ₁ + π − from_i` are unstable equilibria (reported, not replayed).
//! Inside a class every orientation reaches the same normal `r_i`, so the rest of the plan
//! acts on one orientation per class: the composed map of the plan is constant on each
//! class and its only breakpoints are these. Each later action `φ_k` meets the part with
//! `ψ = φ_k + π − θ`, which must lie strictly inside a step (farther than the angle
//! tolerance from a breakpoint); the part then rests at `θ = φ_k + π − result`.
//!
//! The final orientations are reduced modulo the period and merged within the angle
//! tolerance. The plan verifies when no class met a breakpoint and one final orientation
//! remains.
//!
//! A strategy file's margins and guaranteed distances are recomputed from the same walk:
//! each step's margin is the smallest distance of a class's met normal `ψ` to a breakpoint,
//! and its distance the worst, over the classes, of the kind's *direct* step distance from
//! `ψ` turning by `r − ψ` (the push contact walk, the squeeze width over the hull; not the
//! planners' lookup tables). The first step meets every normal, so its distance is the
//! worst over every start at least the file's `start_margin_deg` from a breakpoint: the
//! distance grows from a step's result towards both of its breakpoints, so that is the
//! worse of the two covered ends of each step.
//!
//! Every recomputed distance is a bound over the tolerance set the file states
//! ([`ToleranceSet`]): the kind's distance over its padding, from the ends of the
//! orientations that may enter each step on a part within the tolerances with every action
//! off by up to the angle tolerance on its own. Margins are checked against twice the angle
//! tolerance plus the breakpoints' movement, for the same reason.

mod branches;
mod coverage;
mod covered;
pub mod error;
pub mod fences;
mod recompute;
mod replay;
mod strategy;

pub use branches::verify_branching;
pub use coverage::{
    choose_start_margin, first_step_bound, CoverageChoice, FirstStep, StartCoverage,
};
pub use covered::{margin_for_coverage, start_coverage};
pub(crate) use recompute::recompute_steps;
pub use recompute::{Recomputed, RecomputedStep, ToleranceSet};
pub use replay::{
    reached_orientations, verify_plan, verify_plan_modulo, ClassFailure, VerifyReport,
};
pub use strategy::{default_part_path, verify_strategy, FieldMismatch, FieldValue, StrategyCheck};
