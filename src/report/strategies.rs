//! `pushplan strategies --json`: every strategy file and fence design of a catalog with
//! its state, and the orphans ([`StrategiesReport`]).

use std::path::Path;

use serde::Serialize;

use crate::catalog::{CatalogEntry, SyncReport};
use crate::job::sync::FileState;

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
    /// Every (part, kind) file: the plans' in catalog order, then the fence designs'
    /// ([`crate::catalog::plan_parts`]).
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
    /// The state of the file of `entry` (the `index`th entry) in the folder `out`, after
    /// the sync `report` (`check`: nothing was written).
    pub fn of_entry(
        (index, entry): (usize, &CatalogEntry),
        out: &Path,
        report: &SyncReport,
        check: bool,
    ) -> Self {
        let path = out.join(&entry.file_name);
        let changed = report.changed.iter().find(|f| f.entry == index);
        let (state, reason) = match (&entry.outcome, changed) {
            (Err(failure), changed) if failure.is_no_plan() => (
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
}

impl StrategiesReport {
    /// The report of a sync of the parts folder `parts` into `out` (`check`: nothing was
    /// written): the files of `entries` after `report`. The counts are the plan files'
    /// (fence designs are listed, not counted).
    pub fn new(
        (parts, out): (&Path, &Path),
        check: bool,
        entries: &[CatalogEntry],
        report: &SyncReport,
    ) -> Self {
        let files: Vec<FileReport> = entries
            .iter()
            .enumerate()
            .map(|e| FileReport::of_entry(e, out, report, check))
            .collect();
        let plans = report.tally(entries, |e| e.kind.plan_kind().is_some());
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
            up_to_date: plans.up_to_date,
            changed: plans.changed,
            failed: plans.failed,
            no_plan: plans.no_plan,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::kind::FileKind;
    use crate::catalog::FileSync;
    use crate::job::run::JobFailure;
    use std::path::PathBuf;

    fn entry(kind: FileKind, outcome: Result<(), JobFailure>) -> CatalogEntry {
        CatalogEntry {
            part_file: PathBuf::from("parts/a.ron"),
            kind,
            file_name: format!("a.{}.ron", kind.name()),
            outcome: outcome.map(|()| crate::job::run::PlannedFile {
                planned: crate::job::run::Planned::Design(Box::new(
                    crate::fences::file::read("strategies/square.fences.ron").unwrap(),
                )),
                text: String::new(),
            }),
        }
    }

    #[test]
    fn a_stale_design_is_stale_when_checked_and_written_otherwise() {
        let e = entry(FileKind::Fences, Ok(()));
        let report = SyncReport {
            states: vec![Some(FileState::Stale)],
            changed: vec![FileSync {
                path: PathBuf::from("strategies/a.fences.ron"),
                kind: FileKind::Fences,
                state: FileState::Stale,
                entry: 0,
            }],
            orphans: Vec::new(),
        };
        let out = Path::new("strategies");
        let checked = FileReport::of_entry((0, &e), out, &report, true);
        assert_eq!((checked.state, checked.was), ("stale", Some("stale")));
        let synced = FileReport::of_entry((0, &e), out, &report, false);
        assert_eq!((synced.state, synced.was), ("written", Some("stale")));
        let none = entry(
            FileKind::Fences,
            Err(JobFailure::NoDesign {
                message: "too narrow".into(),
            }),
        );
        let nothing = SyncReport {
            states: vec![None],
            ..SyncReport::default()
        };
        let none = FileReport::of_entry((0, &none), out, &nothing, true);
        assert_eq!((none.state, none.kind), ("no-plan", "fences"));
        assert_eq!(none.file.as_deref(), Some("a.fences.ron"));
        assert_eq!(none.reason.as_deref(), Some("too narrow"));
    }

    #[test]
    fn the_report_counts_the_plan_files_of_the_sync() {
        let entries = [
            entry(FileKind::Plan(crate::plan::PlanKind::Push), Ok(())),
            entry(FileKind::Fences, Ok(())),
        ];
        let report = SyncReport {
            states: vec![Some(FileState::UpToDate), Some(FileState::UpToDate)],
            changed: Vec::new(),
            orphans: vec![PathBuf::from("strategies/z.push.ron")],
        };
        let r = StrategiesReport::new(
            (Path::new("parts"), Path::new("strategies")),
            true,
            &entries,
            &report,
        );
        assert_eq!(r.up_to_date, 1);
        assert_eq!(r.orphans, ["strategies/z.push.ron"]);
        assert_eq!(r.files.len(), 2);
        let json = r.to_json().unwrap();
        assert!(json.starts_with("{\n  \"changed\": 0,"));
    }
}
