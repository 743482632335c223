//! The JSON report of a run and its summary.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::batch::fences::job::KIND;
use crate::batch::fences::totals::FenceTotals;
use crate::batch::record::{PartRecord, PlanState};
use crate::batch::shard::Shard;

/// The version of the report format ([`BatchReport::format`]).
pub const REPORT_FORMAT: u32 = 1;

/// Counts of one plan kind.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct KindCounts {
    /// Plans written this run.
    pub written: usize,
    /// Plans already current.
    pub current: usize,
    /// Parts with no plan of this kind.
    pub no_plan: usize,
    /// Failures.
    pub failed: usize,
}

/// The summary of a batch (or of merged shards).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BatchSummary {
    /// Parts (input files) in the run.
    pub parts: usize,
    /// Parts with at least one failure.
    pub failed_parts: usize,
    /// Counts per plan kind, by kind name.
    pub kinds: BTreeMap<String, KindCounts>,
    /// Failures (part, kind) by reason word.
    pub failures: BTreeMap<String, usize>,
    /// Folders that could not be listed.
    pub unreadable_folders: usize,
    /// Wall-clock seconds (summed over shards when merged).
    pub seconds: f64,
    /// The fence designs added up, when the run designs fences.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fences: Option<FenceTotals>,
}

impl BatchSummary {
    pub(crate) fn add(&mut self, r: &PartRecord) {
        self.parts += 1;
        if r.failed() {
            self.failed_parts += 1;
        }
        for p in &r.plans {
            let k = self.kinds.entry(p.kind.clone()).or_default();
            match p.state {
                PlanState::Written => k.written += 1,
                PlanState::Current => k.current += 1,
                PlanState::NoPlan => k.no_plan += 1,
                PlanState::Failed => k.failed += 1,
            }
            if let Some(reason) = p.reason {
                *self.failures.entry(reason.as_str().into()).or_default() += 1;
            }
            if p.kind == KIND {
                self.fences.get_or_insert_default().add(&r.name, p);
            }
        }
    }

    pub(crate) fn merge(&mut self, o: &BatchSummary) {
        self.parts += o.parts;
        self.failed_parts += o.failed_parts;
        for (k, c) in &o.kinds {
            let m = self.kinds.entry(k.clone()).or_default();
            m.written += c.written;
            m.current += c.current;
            m.no_plan += c.no_plan;
            m.failed += c.failed;
        }
        for (r, n) in &o.failures {
            *self.failures.entry(r.clone()).or_default() += n;
        }
        self.unreadable_folders += o.unreadable_folders;
        self.seconds += o.seconds;
        if let Some(f) = &o.fences {
            self.fences.get_or_insert_default().merge(f);
        }
    }

    /// Whether nothing failed.
    pub fn ok(&self) -> bool {
        self.failed_parts == 0 && self.unreadable_folders == 0
    }
}

/// The JSON report of one run (one shard).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchReport {
    /// [`REPORT_FORMAT`].
    pub format: u32,
    /// The pushplan version that wrote it.
    pub version: String,
    /// The shard.
    pub shard: Shard,
    /// Part files in the whole catalog.
    pub catalog_files: usize,
    /// [`CatalogScan::digest`](crate::batch::CatalogScan::digest), in hex.
    pub catalog_digest: String,
    /// The options' fingerprint ([`BatchOptions::fingerprint`](crate::batch::BatchOptions::fingerprint)).
    pub options: String,
    /// The plan kinds asked for, then `fences` when the run designs fences.
    pub kinds: Vec<String>,
    /// The summary.
    pub summary: BatchSummary,
    /// Folders that could not be listed, with the error.
    pub unreadable: Vec<(String, String)>,
    /// Every part of the shard, in the order they finished.
    pub parts: Vec<PartRecord>,
}
