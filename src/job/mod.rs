//! Jobs: one pipeline per output-file kind.
//!
//! A *job* makes one kind of output file for one part, and is the only place that knows
//! how. It owns:
//!
//! - the plan: planning, the exact replay, rounding and the simulated evidence
//!   ([`plans::PlanJob::plan`]), or the fence designer, which verifies its designs by
//!   exact replay and a belt simulation ([`fences::FenceJob::plan`]);
//! - the file envelope ([`envelope`]): the name `<stem>.<kind>.ron`, the header comment and
//!   its options fingerprint line, the `kind` tag ([`crate::action::FileKind`]: `push`,
//!   `squeeze`, `push_grasp`, `fences`), the part name and the geometry hash
//!   (`geometry_hash` in every kind), and the check that a part is named like its file;
//! - "is this file current" ([`plans::PlanJob::is_current`], [`fences::FenceJob::current`]):
//!   from the file's text, read once, with the fingerprint the caller states;
//! - "retract the file when no plan exists now" and the writing of a file that changed
//!   ([`sync::sync_file`]), the same for every kind;
//! - verify-a-file ([`plans::check_plan_file`], [`fences::check_design_file`]), which
//!   `pushplan verify FILE` reaches by the file's own kind tag ([`verify::check_file`]);
//! - the verdict of each plan kind that `pushplan part` states ([`verdict::plan_verdicts`]:
//!   the plan job with `plan`'s defaults).
//!
//! `pushplan plan`, `strategies` ([`crate::catalog`]), `batch` and `report`
//! ([`crate::batch`]) and `verify` go through the jobs and nothing else.
//!
//! # Why two job types and no trait
//!
//! The kinds plan different things (a [`crate::plan::StrategyFile`] and a
//! [`crate::fences::FenceDesign`]) from different requests (planner options; a belt), fail
//! differently and check differently, while their envelope and their sync are one code for
//! both. A trait would need associated types for the plan, the request and the error, and
//! every caller would still match on the kind to report it; the step-function plan kinds,
//! which do share all of that, are one job type parameterised by [`crate::plan::PlanKind`]
//! ([`plans::PlanJob`]). The catalog lists its jobs as a closed enum
//! ([`run::Job`]), matched in one place per step, so a kind that is not wired
//! fails to compile there.
//!
//! # Adding a request kind
//!
//! Adding a request kind like fences touches its job, its core, its flags and its picture:
//!
//! 1. its core, the library that plans and checks it (fences: `src/fences/` with the
//!    designer `src/fences/planner.rs`, the design type `src/fences/design.rs` and its file
//!    `src/fences/file.rs`, the check `src/verify/fences.rs`);
//! 2. its job, `src/job/<kind>.rs` (fences: `src/job/fences.rs`): plan, render, current,
//!    check; a variant of [`crate::action::FileKind`] in `src/action/kind.rs` for its tag;
//!    and its arms in the job enum of `src/job/run.rs` and in [`verify::check_file`];
//! 3. its flags, in the binary (fences: `src/bin/pushplan/fences.rs` for `pushplan plan
//!    fences`, the belt flags of `src/bin/pushplan/flags.rs`, `--kinds fences` in
//!    `src/bin/pushplan/batch.rs`);
//! 4. its picture, `src/render/<kind>.rs` (fences: `src/render/fences.rs`).
//!
//! A new step-function plan kind needs none of this: it is a [`crate::plan::PlanKind`]
//! variant (the module docs of [`crate::action`] say how), planned by [`plans::PlanJob`].

pub mod envelope;
pub mod error;
pub mod fences;
pub mod part_path;
pub mod plans;
pub mod run;
pub mod sync;
pub mod verdict;
pub mod verify;
