//! Planning a catalog: every part file of a folder, every job (the plan kinds, and fence
//! designs when asked for), and the files that result, kept in sync with an output folder.
//!
//! This is what `pushplan strategies` does, as a library: [`plan_catalog`] plans every
//! `*.ron` part of a folder with each of [`CatalogOptions::jobs`] (parts in parallel; the
//! entries in a deterministic order: every plan kind's, part files sorted by path and then
//! kinds as given, then the fence designs', by part), each through its job
//! ([`crate::job`]: plan, exact replay, evidence, envelope); a bad part, or a part with no
//! plan, becomes a [`JobFailure`] and does not stop the rest. [`sync_catalog`] then
//! writes (atomically, and only what changed), retracts or checks each file with
//! [`crate::job::sync::sync_file`] and finds the files that belong to no part.
//!
//! Output files are named `<stem>.<kind>.ron` ([`crate::job::envelope::file_name`]), where
//! `<stem>` is the part file's stem; it must equal the part's name so that `pushplan
//! verify` finds the part.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use thiserror::Error as ThisError;

use crate::action::kind::FileKind;
use crate::job::envelope::{file_name, stem};
use crate::job::fences::FenceJob;
use crate::job::plans::PlanJob;
use crate::job::sync::{orphans, sync_file, FileState, SyncMode, Wanted};
use crate::plan::PlanKind;
use crate::planners::options::PlanOptions;

/// A job of a catalog, the planned file of an entry, and why an entry has none: see
/// [`crate::job::run`].
pub use crate::job::run::{plan_job, Job, JobFailure, Planned, PlannedFile};

/// What to plan for each part of a catalog, and the header of the files.
#[derive(Debug, Clone, PartialEq)]
pub struct CatalogOptions {
    /// The plan kinds, in the order their entries come for each part.
    pub kinds: Vec<PlanKind>,
    /// The planner's options; its tolerances also validate the part files.
    pub plan: PlanOptions,
    /// The header comment of every file ([`crate::strategy::to_ron`]).
    pub header: String,
    /// Simulated runs of each plan's Monte-Carlo evidence ([`crate::evidence`]; seed
    /// [`crate::evidence::default_seed`]); 0 for none. A plan whose evidence fails is
    /// refused ([`JobFailure::Evidence`]).
    pub evidence_runs: usize,
    /// The DXF loader's options, for `*.dxf` part files.
    pub dxf: crate::io::dxf::DxfOptions,
    /// Fence designs for every part too (`<stem>.fences.ron`), after the plan kinds;
    /// `None` for none.
    pub fences: Option<FenceJob>,
}

impl CatalogOptions {
    /// Every plan kind ([`PlanKind::ALL`]) with the default planner options, files headed
    /// by `header`.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::catalog::CatalogOptions;
    /// use pushplan::plan::PlanKind;
    ///
    /// let opts = CatalogOptions::new("generated");
    /// assert_eq!(opts.kinds, [PlanKind::Push, PlanKind::Squeeze, PlanKind::PushGrasp]);
    /// ```
    pub fn new(header: impl Into<String>) -> Self {
        Self {
            kinds: PlanKind::ALL.to_vec(),
            plan: PlanOptions::default(),
            header: header.into(),
            evidence_runs: crate::evidence::DEFAULT_RUNS,
            dxf: crate::io::dxf::DxfOptions::default(),
            fences: None,
        }
    }

    /// The jobs of each part: one per plan kind of [`CatalogOptions::kinds`], then fences.
    pub fn jobs(&self) -> Vec<Job> {
        let plans = self
            .kinds
            .iter()
            .map(|&k| Job::Plan(PlanJob::new(k, self.plan.clone(), self.evidence_runs)));
        plans.chain(self.fences.clone().map(Job::Fences)).collect()
    }
}

/// Progress of [`plan_catalog`]: reported once per part file, when all its kinds are
/// planned (from the planning threads, in no particular order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CatalogProgress {
    /// Part files planned so far, this one included.
    pub done: usize,
    /// Part files in all.
    pub total: usize,
    /// The part file just planned.
    pub part_file: PathBuf,
}

/// One (part file, kind) of a catalog: the output file's name and its content, or why there
/// is none.
#[derive(Debug, Clone)]
pub struct CatalogEntry {
    /// The part file.
    pub part_file: PathBuf,
    /// The file kind.
    pub kind: FileKind,
    /// The output file's name, `<stem>.<kind>.ron`.
    pub file_name: String,
    /// The planned file, or why there is none.
    pub outcome: Result<PlannedFile, JobFailure>,
}

/// Errors of planning or syncing a catalog as a whole (a single part's failure is a
/// [`JobFailure`] in its entry instead).
#[derive(Debug, ThisError)]
pub enum CatalogError {
    /// The parts folder could not be listed.
    #[error("{path}: cannot read the parts folder", path = path.display())]
    ReadParts {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The parts folder holds no `*.ron` file.
    #[error("{path}: no part files (*.ron)", path = path.display())]
    NoParts {
        /// The folder.
        path: PathBuf,
    },
    /// The output folder could not be created.
    #[error("creating {path}", path = path.display())]
    CreateOut {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A strategy file could not be written.
    #[error("writing {path}", path = path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// The part files (`*.ron`) of a folder, sorted by path.
///
/// # Errors
///
/// [`CatalogError::ReadParts`] if the folder cannot be listed, [`CatalogError::NoParts`]
/// if it holds no part file.
///
/// # Examples
///
/// ```
/// let parts = pushplan::catalog::part_files("parts")?;
/// assert!(parts.iter().any(|p| p.ends_with("square.ron")));
/// assert!(parts.windows(2).all(|w| w[0] < w[1]));
/// # Ok::<(), pushplan::catalog::CatalogError>(())
/// ```
pub fn part_files(dir: impl AsRef<Path>) -> Result<Vec<PathBuf>, CatalogError> {
    let dir = dir.as_ref();
    let mut parts: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|source| CatalogError::ReadParts {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    parts.sort();
    if parts.is_empty() {
        return Err(CatalogError::NoParts {
            path: dir.to_path_buf(),
        });
    }
    Ok(parts)
}

/// Plans every part file of `parts_dir` ([`part_files`]) with [`plan_parts`].
///
/// # Errors
///
/// As [`part_files`]; a part's own failure is in its entries.
///
/// # Examples
///
/// ```
/// use pushplan::catalog::{plan_catalog, CatalogOptions};
///
/// let parts = tempfile::tempdir().unwrap();
/// std::fs::copy("parts/square.ron", parts.path().join("square.ron")).unwrap();
/// let entries = plan_catalog(parts.path(), &CatalogOptions::new("generated"), &|p| {
///     eprintln!("{}/{} {}", p.done, p.total, p.part_file.display())
/// })?;
/// let names: Vec<_> = entries.iter().map(|e| e.file_name.as_str()).collect();
/// assert_eq!(names, ["square.push.ron", "square.squeeze.ron", "square.push-grasp.ron"]);
/// assert!(entries.iter().all(|e| e.outcome.is_ok()));
/// # Ok::<(), pushplan::catalog::CatalogError>(())
/// ```
pub fn plan_catalog(
    parts_dir: impl AsRef<Path>,
    opts: &CatalogOptions,
    progress: &(dyn Fn(CatalogProgress) + Sync),
) -> Result<Vec<CatalogEntry>, CatalogError> {
    let parts = part_files(parts_dir)?;
    Ok(plan_parts(&parts, opts, progress))
}

/// Plans each part file with each of `opts.jobs()`, in parallel over the parts: one entry
/// per (part file, job), every plan kind's first (in the order of `parts` and then of
/// `opts.kinds`), then the fence designs' (in the order of `parts`). Each plan must replay
/// exactly ([`crate::job::plans::PlanJob::plan`]); its file is rendered with
/// `opts.header`. `progress` is called once per part file.
///
/// # Examples
///
/// ```
/// use pushplan::catalog::{plan_parts, CatalogOptions};
/// use pushplan::plan::PlanKind;
///
/// let mut opts = CatalogOptions::new("generated");
/// opts.kinds = vec![PlanKind::Squeeze];
/// let entries = plan_parts(&["parts/square.ron".into()], &opts, &|_| {});
/// assert_eq!(entries.len(), 1);
/// assert_eq!(entries[0].file_name, "square.squeeze.ron");
/// let planned = entries[0].outcome.as_ref().unwrap();
/// assert!(planned.text.starts_with("// generated\n"));
/// ```
pub fn plan_parts(
    parts: &[PathBuf],
    opts: &CatalogOptions,
    progress: &(dyn Fn(CatalogProgress) + Sync),
) -> Vec<CatalogEntry> {
    let done = AtomicUsize::new(0);
    let jobs = opts.jobs();
    let mut entries: Vec<CatalogEntry> = parts
        .par_iter()
        .flat_map_iter(|p| {
            let entries = plan_one(p, &jobs, opts);
            progress(CatalogProgress {
                done: done.fetch_add(1, Ordering::Relaxed) + 1,
                total: parts.len(),
                part_file: p.clone(),
            });
            entries
        })
        .collect();
    // Stable: the plan kinds' entries keep their order, the designs' follow theirs.
    entries.sort_by_key(|e| e.kind == FileKind::Fences);
    entries
}

fn plan_one(path: &Path, jobs: &[Job], opts: &CatalogOptions) -> Vec<CatalogEntry> {
    let entry = |kind: FileKind, outcome| CatalogEntry {
        part_file: path.to_path_buf(),
        kind,
        file_name: file_name(&stem(path), kind),
        outcome,
    };
    let part = match crate::io::load_part_opts(path, &opts.plan.tolerances, &opts.dxf) {
        Ok(p) => p,
        Err(e) => {
            let failure = JobFailure::BadPart {
                message: format!("{e:#}"),
            };
            return jobs
                .iter()
                .map(|j| entry(j.kind(), Err(failure.clone())))
                .collect();
        }
    };
    jobs.iter()
        .map(|j| entry(j.kind(), plan_job(path, &part, j, &opts.header)))
        .collect()
}

/// An output file that [`sync_catalog`] wrote, removed or would.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileSync {
    /// The file (in the output folder).
    pub path: PathBuf,
    /// Its kind.
    pub kind: FileKind,
    /// Its state before.
    pub state: FileState,
    /// Its entry's index.
    pub entry: usize,
}

/// What [`sync_catalog`] found and did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SyncReport {
    /// Each entry's file state before the sync, in entry order: `None` for a failed entry,
    /// or for one with no plan and no file.
    pub states: Vec<Option<FileState>>,
    /// The files that were missing or stale, or retracted, in entry order: written (or
    /// removed) with [`SyncMode::Write`], only listed with [`SyncMode::Check`].
    pub changed: Vec<FileSync>,
    /// Files of the output folder named like an output file of one of the entries' kinds
    /// (`*.<kind>.ron`) that no entry has, sorted.
    pub orphans: Vec<PathBuf>,
}

/// Counts of a [`SyncReport`] over some of its entries ([`SyncReport::tally`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SyncTally {
    /// Files already up to date.
    pub up_to_date: usize,
    /// Files written or removed (or, with [`SyncMode::Check`], that would be).
    pub changed: usize,
    /// Entries without a file (failed), not counting `no_plan`.
    pub failed: usize,
    /// Entries for which no plan exists (a normal outcome).
    pub no_plan: usize,
}

impl SyncReport {
    /// The counts over the entries for which `which` holds.
    pub fn tally(
        &self,
        entries: &[CatalogEntry],
        which: impl Fn(&CatalogEntry) -> bool,
    ) -> SyncTally {
        let mut t = SyncTally::default();
        for (e, state) in entries.iter().zip(&self.states) {
            if !which(e) {
                continue;
            }
            match (&e.outcome, state) {
                (Err(f), _) if f.is_no_plan() => t.no_plan += 1,
                (Err(_), _) => t.failed += 1,
                (Ok(_), Some(FileState::UpToDate)) => t.up_to_date += 1,
                (Ok(_), _) => {}
            }
            if matches!(state, Some(s) if *s != FileState::UpToDate) {
                t.changed += 1;
            }
        }
        t
    }
}

/// Brings `out_dir` in line with `entries`, each file with
/// [`crate::job::sync::sync_file`]: a planned file that is missing or differs is written
/// atomically ([`SyncMode::Write`]; `on_write` is called after each write or removal) or
/// only listed ([`SyncMode::Check`]); an entry for which no plan exists removes the file
/// that claimed one ([`FileState::Retracted`]); other failed entries leave their file
/// alone; orphans are listed, never removed.
///
/// # Errors
///
/// [`CatalogError::CreateOut`] if `out_dir` cannot be created, [`CatalogError::Write`] if a
/// file cannot be written or removed (files before it in entry order are written).
///
/// # Examples
///
/// ```
/// use pushplan::catalog::{plan_parts, sync_catalog, CatalogOptions};
/// use pushplan::job::sync::{FileState, SyncMode};
///
/// let out = tempfile::tempdir().unwrap();
/// let entries = plan_parts(&["parts/square.ron".into()], &CatalogOptions::new("h"), &|_| {});
/// let check = sync_catalog(&entries, out.path(), SyncMode::Check, &mut |_| {})?;
/// assert_eq!(check.changed.len(), 3);
/// assert_eq!(check.changed[0].state, FileState::Missing);
/// sync_catalog(&entries, out.path(), SyncMode::Write, &mut |_| {})?;
/// let again = sync_catalog(&entries, out.path(), SyncMode::Check, &mut |_| {})?;
/// assert!(again.changed.is_empty());
/// assert_eq!(again.tally(&entries, |_| true).up_to_date, 3);
/// # Ok::<(), pushplan::catalog::CatalogError>(())
/// ```
pub fn sync_catalog(
    entries: &[CatalogEntry],
    out_dir: impl AsRef<Path>,
    mode: SyncMode,
    on_write: &mut dyn FnMut(&FileSync),
) -> Result<SyncReport, CatalogError> {
    let out_dir = out_dir.as_ref();
    if mode == SyncMode::Write {
        std::fs::create_dir_all(out_dir).map_err(|source| CatalogError::CreateOut {
            path: out_dir.to_path_buf(),
            source,
        })?;
    }
    let mut report = SyncReport::default();
    let mut expected = BTreeSet::new();
    let mut kinds = BTreeSet::new();
    for (i, e) in entries.iter().enumerate() {
        expected.insert(e.file_name.as_str());
        kinds.insert(e.kind);
        let wanted = match &e.outcome {
            Ok(planned) => Wanted::Text(&planned.text),
            Err(f) if f.is_no_plan() => Wanted::NoPlan,
            Err(_) => Wanted::Failed,
        };
        let path = out_dir.join(&e.file_name);
        let state = sync_file(&path, wanted, mode).map_err(|source| CatalogError::Write {
            path: path.clone(),
            source,
        })?;
        report.states.push(state);
        if let Some(state) = state.filter(|s| *s != FileState::UpToDate) {
            let sync = FileSync {
                path,
                kind: e.kind,
                state,
                entry: i,
            };
            if mode == SyncMode::Write {
                on_write(&sync);
            }
            report.changed.push(sync);
        }
    }
    report.orphans = orphans(out_dir, &kinds, &expected);
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_part(dir: &Path, file: &str, name: &str) -> PathBuf {
        let text = std::fs::read_to_string("parts/square.ron").unwrap();
        let text = text.replacen("\"square\"", &format!("{name:?}"), 1);
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn entries_come_in_part_then_kind_order_with_failures_in_place() {
        let dir = tempfile::tempdir().unwrap();
        write_part(dir.path(), "b.ron", "b");
        write_part(dir.path(), "a.ron", "not-a");
        std::fs::write(dir.path().join("c.ron"), "Part(").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "").unwrap();
        let calls = AtomicUsize::new(0);
        let entries = plan_catalog(dir.path(), &CatalogOptions::new("h"), &|p| {
            assert_eq!(p.total, 3);
            calls.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(calls.into_inner(), 3);
        let names: Vec<_> = entries.iter().map(|e| e.file_name.as_str()).collect();
        assert_eq!(
            names,
            [
                "a.push.ron",
                "a.squeeze.ron",
                "a.push-grasp.ron",
                "b.push.ron",
                "b.squeeze.ron",
                "b.push-grasp.ron",
                "c.push.ron",
                "c.squeeze.ron",
                "c.push-grasp.ron"
            ]
        );
        assert!(matches!(
            entries[0].outcome,
            Err(JobFailure::NameMismatch { .. })
        ));
        assert!(entries[3].outcome.is_ok() && entries[4].outcome.is_ok());
        assert!(matches!(
            entries[6].outcome,
            Err(JobFailure::BadPart { .. })
        ));
    }

    #[test]
    fn a_folder_without_parts_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = part_files(dir.path()).unwrap_err();
        assert!(matches!(e, CatalogError::NoParts { .. }));
        assert!(e.to_string().ends_with(": no part files (*.ron)"));
    }

    #[test]
    fn sync_writes_only_what_changed_and_lists_orphans() {
        let parts = tempfile::tempdir().unwrap();
        let out = tempfile::tempdir().unwrap();
        let part = write_part(parts.path(), "sq.ron", "sq");
        let entries = plan_parts(&[part], &CatalogOptions::new("h"), &|_| {});
        std::fs::write(out.path().join("sq.push.ron"), "old").unwrap();
        std::fs::write(out.path().join("gone.squeeze.ron"), "").unwrap();
        std::fs::write(out.path().join("other.ron"), "").unwrap();
        let mut written = Vec::new();
        let r = sync_catalog(&entries, out.path(), SyncMode::Write, &mut |f| {
            written.push(f.clone())
        })
        .unwrap();
        assert_eq!(r.changed, written);
        let states: Vec<_> = r.changed.iter().map(|f| f.state).collect();
        assert_eq!(
            states,
            [FileState::Stale, FileState::Missing, FileState::Missing]
        );
        assert_eq!(r.orphans, [out.path().join("gone.squeeze.ron")]);
        let text = std::fs::read_to_string(out.path().join("sq.push.ron")).unwrap();
        assert_eq!(&text, &entries[0].outcome.as_ref().unwrap().text);
        let r = sync_catalog(&entries, out.path(), SyncMode::Check, &mut |_| {
            panic!("check mode writes nothing")
        })
        .unwrap();
        let t = r.tally(&entries, |_| true);
        assert_eq!((r.changed.len(), t.up_to_date, t.failed), (0, 3, 0));
    }
}
