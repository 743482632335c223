//! Batch planning of a catalog: files and folders of part files (`*.ron`, `*.dxf`), every
//! plan kind asked for, streamed through the library's catalog runner
//! ([`crate::catalog::plan_job`], each file through its job) in parallel, each plan verified and written atomically
//! as `OUTDIR/NAME.KIND.ron` (the strategy-file format of `strategies/`), with a report of
//! every part.
//!
//! This is what `pushplan batch` does, as a library:
//!
//! - [`Walker`] lists the inputs in a stable order (each folder's entries sorted by name,
//!   recursively; symbolic links to folders are not followed) without holding the catalog
//!   in memory; [`scan`] makes a first pass that counts the files, computes the catalog's
//!   [`CatalogScan::digest`] and finds name clashes (two inputs with one stem, which would
//!   write the same `NAME.KIND.ron`). Memory is flat in the catalog size except for that
//!   clash check, which keeps one 64-bit hash and one index per input (about 24 bytes a
//!   part with the hash table's overhead).
//! - [`Shard`] selects a stable subset by a hash of the input's stem, so that the shards
//!   of a catalog are disjoint, together cover it, and clashing inputs fall in one shard.
//! - [`run_batch`] plans the shard's parts in parallel (rayon). One bad part never stops the
//!   rest: its failure goes in its [`PartRecord`]. A plan whose file is *current* (it
//!   parses, states the part's geometry hash, and its header names the same options
//!   [`BatchOptions::fingerprint`]) is not planned again, so a rerun after an interruption
//!   does only what is left. Every file is written with [`crate::fsutil::write_atomically`]
//!   (temporary file, sync, rename): a kill at any moment leaves either the old file or the
//!   new one, never a partial one under a plan's name.
//! - [`merge_reports`] merges the reports of the shards of one catalog and checks that
//!   every part was planned exactly once.
//!
//! The report ([`BatchReport`]) is JSON: `report.json`, or `report.I-of-N.json` for shard
//! `I` of `N`, written atomically at the end of the run.

mod error;
pub mod fences;
pub(crate) mod hash;
mod merge;
mod options;
mod record;
mod report;
mod run;
mod shard;
mod walk;

pub use crate::hash::stable_hash;
pub use error::BatchError;
pub use merge::{merge_reports, MergedReport, ReportError, FENCE_REFUSALS_KEPT};
pub use options::BatchOptions;
pub use record::{FailureReason, PartRecord, PlanRecord, PlanState};
pub use report::{BatchReport, BatchSummary, KindCounts, REPORT_FORMAT};
pub use run::{run_batch, BatchOutcome, BatchProgress};
pub use shard::{Shard, ShardError};
pub use walk::{scan, CatalogScan, WalkItem, Walker, PART_EXTENSIONS};
