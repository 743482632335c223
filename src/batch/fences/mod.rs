//! Conveyor fence designs in a batch: the `fences` job of [`crate::batch::run_batch`],
//! beside the plan kinds ([`crate::plan::PlanKind`]).
//!
//! Fences are not a plan kind: a fence design needs a belt (width, fence angle limits,
//! entry lane; the module docs of [`crate::fences`] say why), so a batch asks for them with
//! a [`FenceJob`] in [`crate::batch::BatchOptions::fences`]. For every part of the shard the
//! job runs [`crate::fences::design`] (which verifies each design by exact replay and a belt
//! simulation before returning it) and writes `OUTDIR/NAME.fences.ron` atomically, the
//! format of `strategies/` ([`crate::fences::file`]), headed by the batch header and the
//! line `options FINGERPRINT` ([`FenceJob::fingerprint`]).
//!
//! - *Current files.* A design file is not redone when it parses as a design, states the
//!   part's name and geometry hash, the same belt (width, angle limits, lane) and its header
//!   states the job's fingerprint (crate version, belt, designer options, part loading
//!   options). A changed belt width, angle limit, lane or simulation count redoes it.
//! - *Refused parts.* A part for which no design fits the belt ([`FenceError::Infeasible`](crate::fences::FenceError::Infeasible):
//!   belt too narrow, angles too limited, part wider than the lane, knife edges) is a normal
//!   outcome, like a part with no plan ([`crate::batch::PlanState::NoPlan`]): its record
//!   carries the designer's reason (which says what would fit), and a file that claimed a
//!   design for it is removed. Any other designer error (the replay or the simulation
//!   refusing a design) is a failure ([`crate::batch::FailureReason::Planner`]).
//! - *The report.* Each part's `fences` record carries, for a design (written or current),
//!   [`FenceStats`]: the number of fences, the belt length and the smallest window margin;
//!   the summary adds them up over the catalog ([`FenceTotals`], merged over shards).

pub(super) mod job;
pub(super) mod stats;
pub(super) mod totals;

pub use crate::job::fences::FenceJob;
pub use job::{design_part, file_name, record, KIND};
pub use stats::FenceStats;
pub use totals::{FenceTotals, PartValue};
