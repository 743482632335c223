//! `pushplan report OUTDIR --json`: the merged batch reports of an output folder
//! ([`MergedReportJson`]); `pushplan batch --json`: one run's outcome ([`BatchRunJson`]).

use std::path::Path;

use serde::Serialize;

use crate::batch::{BatchOptions, BatchOutcome, BatchSummary, MergedReport, PartRecord, Shard};

use super::JsonReport;

/// What `pushplan report --json` prints: the merged summary of every shard's report and
/// everything that is not as it must be. Keys sorted ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct MergedReportJson {
    /// The output folder.
    pub dir: String,
    /// The report files read, sorted.
    pub reports: Vec<String>,
    /// The shard count (1 for an unsharded run).
    pub shards: usize,
    /// Part files in the catalog, as the reports state it.
    pub catalog_files: usize,
    /// The merged summary.
    pub summary: BatchSummary,
    /// Missing or repeated shards, mixed catalogs or options, parts missing or planned
    /// twice.
    pub problems: Vec<String>,
    /// The failed parts' records.
    pub failures: Vec<PartRecord>,
    /// Parts with no fence design that fits the belt, with the reason (the first ones).
    pub fence_refusals: Vec<FenceRefusal>,
    /// Whether every part was planned exactly once and none failed.
    pub ok: bool,
}

impl JsonReport for MergedReportJson {
    const SORTED_KEYS: bool = true;
}

/// A part for which no fence design fits the belt.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct FenceRefusal {
    /// The part file.
    pub source: String,
    /// The designer's reason.
    pub reason: String,
}

impl MergedReportJson {
    /// The report of `m`, the merged reports of the folder `dir`.
    pub fn new(dir: &Path, m: &MergedReport) -> Self {
        Self {
            dir: dir.display().to_string(),
            reports: m.files.iter().map(|f| f.display().to_string()).collect(),
            shards: m.shards,
            catalog_files: m.catalog_files,
            summary: m.summary.clone(),
            problems: m.problems.clone(),
            failures: m.failures.clone(),
            fence_refusals: m
                .fence_refusals
                .iter()
                .map(|(source, reason)| FenceRefusal {
                    source: source.clone(),
                    reason: reason.clone(),
                })
                .collect(),
            ok: m.ok(),
        }
    }
}

/// What `pushplan batch --json` prints: the run's own outcome (its report, with every
/// part's record, is the file `report`). Keys sorted ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct BatchRunJson {
    /// The output folder.
    pub dir: String,
    /// The run's shard.
    pub shard: Shard,
    /// The report file written (`report.json`, `report.I-of-N.json` for a shard), when
    /// one was.
    pub report: Option<String>,
    /// The run's summary.
    pub summary: BatchSummary,
    /// The failed parts' records.
    pub failures: Vec<PartRecord>,
    /// The temporary files that runs which died had left in the folder, removed before the
    /// run started.
    pub removed_leftovers: Vec<String>,
    /// Those that could not be removed, with the error.
    pub leftovers_not_removed: Vec<(String, String)>,
    /// Whether every part was planned ([`BatchSummary::ok`]).
    pub ok: bool,
}

impl JsonReport for BatchRunJson {
    const SORTED_KEYS: bool = true;
}

impl BatchRunJson {
    /// The report of a run with `opts` that ended with `outcome`.
    pub fn new(opts: &BatchOptions, outcome: &BatchOutcome) -> Self {
        let shown = |p: &Path| p.display().to_string();
        Self {
            dir: shown(&opts.out_dir),
            shard: opts.shard,
            report: outcome.report_path.as_deref().map(shown),
            summary: outcome.summary.clone(),
            failures: outcome.failures.clone(),
            removed_leftovers: outcome.leftovers.removed.iter().map(|p| shown(p)).collect(),
            leftovers_not_removed: outcome
                .leftovers
                .failed
                .iter()
                .map(|(p, e)| (shown(p), e.clone()))
                .collect(),
            ok: outcome.summary.ok(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_merge_is_ok_and_lists_its_refusals() {
        let m = MergedReport {
            shards: 1,
            fence_refusals: vec![("a.ron".into(), "too narrow".into())],
            ..MergedReport::default()
        };
        let r = MergedReportJson::new(Path::new("out"), &m);
        assert!(r.ok);
        let v: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        assert_eq!(v["fence_refusals"][0]["reason"], "too narrow");
        assert_eq!(v["dir"], "out");
    }
}
