//! `pushplan strategies --json`: every strategy file and fence design of a catalog with
//! its state, and the orphans ([`StrategiesReport`], [`fence_orphans`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::catalog::{
    CatalogEntry, CatalogFailure, FenceFile, FenceFileState, FileState, SyncReport,
};

use super::JsonReport;

/// What `pushplan strategies --json` prints. Keys sorted ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrategiesReport {
    /// The parts folder.
    pub parts: String,
    /// The strategies folder.
    pub out: String,
    /// Whether nothing was written (`--check`).
    pub check: bool,
    /// Every (part, kind) file: the plans' in catalog order, then the fence designs'.
    pub files: Vec<FileReport>,
    /// The files of the strategies folder that belong to no part, sorted.
    pub orphans: Vec<String>,
    /// Plan files already up to date.
    pub up_to_date: usize,
    /// Plan files written (or, with `--check`, that would be).
    pub changed: usize,
    /// Plan files that could not be made.
    pub failed: usize,
    /// (part, kind) pairs with no plan.
    pub no_plan: usize,
}

impl JsonReport for StrategiesReport {
    const SORTED_KEYS: bool = true;
}

/// One file of a catalog and its state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileReport {
    /// The part file.
    pub part_file: String,
    /// The kind: a plan kind's name, or `"fences"`.
    pub kind: &'static str,
    /// The file's name.
    pub file: Option<String>,
    /// The file's path.
    pub path: String,
    /// `"missing"`, `"stale"`, `"up-to-date"`, `"written"`, `"failed"`; for a part and
    /// kind with no plan `"no-plan"`, or `"retracted"` (with `--check`) / `"removed"` when
    /// a file claimed one.
    pub state: &'static str,
    /// The state before the sync, when the file changed.
    pub was: Option<&'static str>,
    /// Why there is no plan, or why it failed.
    pub reason: Option<String>,
}

/// A file state as one word.
pub fn state_name(state: FileState) -> &'static str {
    match state {
        FileState::Missing => "missing",
        FileState::Stale => "stale",
        FileState::UpToDate => "up-to-date",
        FileState::Retracted => "retracted",
    }
}

impl FileReport {
    /// The state of the plan file of `entry` in the folder `out`, after the sync `report`
    /// (`check`: nothing was written).
    pub fn of_entry(entry: &CatalogEntry, out: &Path, report: &SyncReport, check: bool) -> Self {
        let path = out.join(&entry.file_name);
        let changed = report.changed.iter().find(|f| f.path == path);
        let (state, reason) = match (&entry.outcome, changed) {
            (
                Err(
                    failure @ CatalogFailure::Plan {
                        unorientable: true, ..
                    },
                ),
                changed,
            ) => (
                match changed {
                    None => "no-plan",
                    Some(_) if check => "retracted",
                    Some(_) => "removed",
                },
                Some(failure.to_string()),
            ),
            (Err(failure), _) => ("failed", Some(failure.to_string())),
            (Ok(_), None) => ("up-to-date", None),
            (Ok(_), Some(_)) if !check => ("written", None),
            (Ok(_), Some(f)) => (state_name(f.state), None),
        };
        Self {
            part_file: entry.part_file.display().to_string(),
            kind: entry.kind.name(),
            file: Some(entry.file_name.clone()),
            path: path.display().to_string(),
            state,
            was: changed.map(|f| state_name(f.state)),
            reason,
        }
    }

    /// The state of a fence design file, in the words of the plan files' states (the state
    /// before the sync with `check`, what was done without).
    pub fn of_fence_file(f: &FenceFile, check: bool) -> Self {
        use FenceFileState as S;
        let (state, was) = match f.state {
            S::UpToDate => ("up-to-date", None),
            S::Missing | S::Stale => {
                let was = if f.state == S::Missing {
                    "missing"
                } else {
                    "stale"
                };
                (if check { was } else { "written" }, Some(was))
            }
            S::Retracted if check => ("retracted", Some("retracted")),
            S::Retracted => ("removed", Some("retracted")),
            S::NoDesign => ("no-plan", None),
            S::Failed => ("failed", None),
        };
        Self {
            part_file: f.part_file.display().to_string(),
            kind: crate::batch::fences::KIND,
            file: f.path.file_name().map(|n| n.to_string_lossy().into_owned()),
            path: f.path.display().to_string(),
            state,
            was,
            reason: f.reason.clone(),
        }
    }
}

impl StrategiesReport {
    /// The report of a sync of the parts folder `parts` into `out` (`check`: nothing was
    /// written): the plan files of `entries` after `report`, then the `fence_files`.
    pub fn new(
        (parts, out): (&Path, &Path),
        check: bool,
        entries: &[CatalogEntry],
        report: &SyncReport,
        fence_files: &[FenceFile],
    ) -> Self {
        let mut files: Vec<FileReport> = entries
            .iter()
            .map(|e| FileReport::of_entry(e, out, report, check))
            .collect();
        files.extend(
            fence_files
                .iter()
                .map(|f| FileReport::of_fence_file(f, check)),
        );
        Self {
            parts: parts.display().to_string(),
            out: out.display().to_string(),
            check,
            files,
            orphans: report
                .orphans
                .iter()
                .map(|o| o.display().to_string())
                .collect(),
            up_to_date: report.up_to_date,
            changed: report.changed.len(),
            failed: report.failed,
            no_plan: report.no_plan.len(),
        }
    }
}

/// The fence design files (`*.fences.ron`) of the folder `out` that belong to none of
/// `fence_files` (the designs of the catalog's parts), sorted; none when `out` cannot be
/// read.
pub fn fence_orphans(out: &Path, fence_files: &[FenceFile]) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(out) else {
        return Vec::new();
    };
    let expected: std::collections::HashSet<PathBuf> = fence_files
        .iter()
        .filter_map(|f| f.path.file_name().map(PathBuf::from))
        .collect();
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok())
        .map(|e| PathBuf::from(e.file_name()))
        .filter(|n| n.to_string_lossy().ends_with(".fences.ron") && !expected.contains(n))
        .map(|n| out.join(n))
        .collect();
    v.sort();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fence(state: FenceFileState) -> FenceFile {
        FenceFile {
            part_file: PathBuf::from("parts/a.ron"),
            path: PathBuf::from("strategies/a.fences.ron"),
            state,
            reason: None,
        }
    }

    #[test]
    fn a_stale_design_is_stale_when_checked_and_written_otherwise() {
        let checked = FileReport::of_fence_file(&fence(FenceFileState::Stale), true);
        assert_eq!((checked.state, checked.was), ("stale", Some("stale")));
        let synced = FileReport::of_fence_file(&fence(FenceFileState::Stale), false);
        assert_eq!((synced.state, synced.was), ("written", Some("stale")));
        let none = FileReport::of_fence_file(&fence(FenceFileState::NoDesign), true);
        assert_eq!((none.state, none.kind), ("no-plan", "fences"));
        assert_eq!(none.file.as_deref(), Some("a.fences.ron"));
    }

    #[test]
    fn a_design_of_no_part_is_an_orphan() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["a.fences.ron", "b.fences.ron", "a.push.ron"] {
            std::fs::write(dir.path().join(name), "").unwrap();
        }
        let a = FenceFile {
            path: dir.path().join("a.fences.ron"),
            ..fence(FenceFileState::UpToDate)
        };
        assert_eq!(
            fence_orphans(dir.path(), &[a]),
            [dir.path().join("b.fences.ron")]
        );
        assert!(fence_orphans(&dir.path().join("missing"), &[]).is_empty());
    }

    #[test]
    fn the_report_counts_the_sync() {
        let report = SyncReport {
            up_to_date: 3,
            orphans: vec![PathBuf::from("strategies/z.push.ron")],
            ..SyncReport::default()
        };
        let r = StrategiesReport::new(
            (Path::new("parts"), Path::new("strategies")),
            true,
            &[],
            &report,
            &[fence(FenceFileState::UpToDate)],
        );
        assert_eq!(r.up_to_date, 3);
        assert_eq!(r.orphans, ["strategies/z.push.ron"]);
        assert_eq!(r.files.len(), 1);
        let json = r.to_json().unwrap();
        assert!(json.starts_with("{\n  \"changed\": 0,"));
    }
}
