//! # pushplan
//!
//! Sensorless orienting plans for flat parts sliding on a table or a conveyor, with a
//! guaranteed push distance for every step.
//!
//! The mechanics come from Peshkin & Sanderson, *The Motion of a Pushed, Sliding Object,
//! Part 1: Sliding Friction* (CMU-RI-TR-85-18, 1985): the locus of centers of rotation (COR)
//! of a pushed disk over every support distribution bounds how slowly the part can rotate,
//! and so how far a fence or jaw must push before the part is aligned. Push and squeeze
//! functions follow Mason, Mani & Wilson and Goldberg (*Orienting polygonal parts without
//! sensors*, 1993).
//!
//! | concept | module |
//! | --- | --- |
//! | tolerances, the only home of epsilons | [`tol`] |
//! | angle helpers (radians inside, degrees at the edges) | [`angle`] |
//! | errors | [`error`] |
//! | part geometry: polygon, hull, radius and diameter functions, stable edges | [`geometry`] |
//! | mechanics: COR locus of a disk, support distributions, push and squeeze functions | [`mechanics`] |
//! | the action model: what a plan kind's actions do and cost, the list of kinds | [`action`] |
//! | plan and strategy-file types | [`plan`] |
//! | strategy files on disk: rounding, RON text, read, atomic write | [`strategy`], [`fsutil`] |
//! | temporary files a later run tells live from dead (writer's name, lock), and their removal | [`temporary`] |
//! | push and squeeze planners: graph search, Goldberg's interval algorithm | [`planners`] |
//! | exact replay of a plan over every initial orientation | [`verify`] |
//! | fence alignment: contacts, stable edge, guaranteed advance; quasi-static simulator | [`mechanics::align`], [`mechanics::simulate`] |
//! | simulated fence advances against the guaranteed bound: supports, statistics | [`mechanics::align_stats`] |
//! | gripper close-rate feasibility: guaranteed ranges, critical closure, hinge grasp | [`grasp`] |
//! | SVG pictures | [`render`] |
//! | conveyor fence design: belt, fences, exit windows, belt simulation | [`fences`] |
//! | one pipeline per output-file kind: plan, envelope, "is current", retract, verify | [`job`] |
//! | a catalog: plan every part of a folder, keep its strategy files in sync | [`catalog`] |
//! | part files (RON): load, validate, every problem at once | [`io`] |
//! | a part's derived mechanics in one place, and its JSON summary | [`analysis`] |
//!
//! # Where to start
//!
//! The crate root re-exports what a user starts from; everything else is reached through
//! its module.
//!
//! | item | what it is | home |
//! | --- | --- | --- |
//! | [`Part`] | a validated flat part: outline, hull, centre of mass | [`geometry::polygon`] |
//! | [`load_part`] | reads and validates a part file (RON or DXF) | [`io`] |
//! | [`Tolerances`] | the numeric tolerances, passed explicitly | [`tol`] |
//! | [`Vec2`] | a point or vector of the plane | [`math`] |
//! | [`PlanKind`] | the kinds of plan: push, squeeze, push-grasp | [`action`] |
//! | [`PlanOptions`] | what a planner may do: margins, state limits, tolerances | [`planners`] |
//! | [`plan_part`] | plans a part for a kind and replays the plan | [`planners::part`] |
//! | [`StrategyFile`] | a plan as written to `strategies/` | [`plan`] |
//! | [`verify_strategy`] | checks a strategy file against its part, every stated field | [`verify`] |
//! | [`FenceDesign`] | a conveyor fence design as written to `strategies/` | [`fences`] |
//! | [`Error`], [`Result`], [`PlanError`] | the umbrella error, and the planners' own | [`error`], [`plan::error`] |
//!
//! ```
//! use pushplan::{load_part, plan_part, verify_strategy, PlanKind, PlanOptions, Tolerances};
//! let part = load_part("parts/rectangle.ron")?;
//! let planned = plan_part(&part, PlanKind::Squeeze, &PlanOptions::default())?;
//! let file = planned.strategy_file(&part);
//! assert!(verify_strategy(&file, &part, &Tolerances::default())?.is_verified());
//! # Ok::<(), pushplan::Error>(())
//! ```
//!
//! # Features
//!
//! - `cli` (default): the `pushplan` binary and the crates only it uses (clap, anyhow,
//!   indicatif); a library user builds with `default-features = false`.
//! - `testing`: the fuzz targets' bodies (`fuzzing`), for `fuzz/` and the integration
//!   tests; not part of the API.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod action;
pub mod analysis;
pub mod angle;
pub mod batch;
pub mod catalog;
pub mod error;
pub mod evidence;
pub mod fences;
pub mod fsutil;
#[cfg(feature = "testing")]
pub mod fuzzing;
pub mod geometry;
pub mod grasp;
pub(crate) mod hash;
pub mod io;
pub mod job;
pub mod math;
pub mod mechanics;
pub mod plan;
pub mod planners;
pub mod render;
pub mod report;
pub mod strategy;
pub mod temporary;
#[cfg(test)]
mod testing;
pub mod tol;
pub mod verify;

pub use action::PlanKind;
pub use error::{Error, Result};
pub use fences::FenceDesign;
pub use geometry::polygon::Part;
pub use io::load_part;
pub use math::Vec2;
pub use plan::error::PlanError;
pub use plan::StrategyFile;
pub use planners::part::plan_part;
pub use planners::PlanOptions;
pub use tol::Tolerances;
pub use verify::verify_strategy;
