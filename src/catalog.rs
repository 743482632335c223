//! Planning a catalog: every part file of a folder, every plan kind, and the strategy files
//! that result, kept in sync with an output folder.
//!
//! This is what `pushplan strategies` does, as a library: [`plan_catalog`] plans every
//! `*.ron` part of a folder for each of [`CatalogOptions::kinds`] (parts in parallel, the
//! entries in a deterministic order: part files sorted by path, then kinds as given),
//! requires each plan to replay exactly, and renders its strategy file; a bad part, or a
//! part with no plan, becomes a [`CatalogFailure`] and does not stop the rest.
//! [`sync_catalog`] then writes (atomically, and only what changed) or checks the output
//! folder and finds the files that belong to no part.
//!
//! Output files are named `<stem>.<kind>.ron`, where `<stem>` is the part file's stem; it
//! must equal the part's name so that `pushplan verify` finds the part.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use thiserror::Error as ThisError;

use crate::geometry::polygon::Part;
use crate::plan::error::PlanError;
use crate::plan::{PlanKind, StrategyFile};
use crate::planners::options::PlanOptions;
use crate::planners::part::{plan_part, PartPlan};
use crate::strategy::{round_for_file, to_ron};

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
    /// refused ([`CatalogFailure::Evidence`]).
    pub evidence_runs: usize,
    /// The DXF loader's options, for `*.dxf` part files.
    pub dxf: crate::io::dxf::DxfOptions,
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
        }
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

/// Why a catalog entry has no strategy file.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum CatalogFailure {
    /// The part file could not be read or is invalid.
    #[error("{message}")]
    BadPart {
        /// The part-file error, in words.
        message: String,
    },
    /// The part's name differs from its file's stem.
    #[error("{path}: the part's name {name:?} differs from the file name {stem:?}", path = path.display())]
    NameMismatch {
        /// The part file.
        path: PathBuf,
        /// The part's name.
        name: String,
        /// The file's stem.
        stem: String,
    },
    /// The planner found no plan (`unorientable`: no plan exists) or failed.
    #[error("{path}: {kind} plan: {message}", path = path.display(), kind = kind.name())]
    Plan {
        /// The part file.
        path: PathBuf,
        /// The plan kind.
        kind: PlanKind,
        /// The planner's error, in words.
        message: String,
        /// Whether this is the normal outcome "no plan exists".
        unorientable: bool,
    },
    /// The plan did not replay exactly (a bug).
    #[error("{path}: internal error: the {kind} plan did not verify", path = path.display(), kind = kind.name())]
    NotVerified {
        /// The part file.
        path: PathBuf,
        /// The plan kind.
        kind: PlanKind,
    },
    /// The simulator's evidence contradicts the plan (a failed run or a simulated travel
    /// above the guaranteed one): a bug, or a knife edge the bounds missed.
    #[error("{path}: the {kind} plan's simulated evidence fails: {message}", path = path.display(), kind = kind.name())]
    Evidence {
        /// The part file.
        path: PathBuf,
        /// The plan kind.
        kind: PlanKind,
        /// The first failure, in words.
        message: String,
    },
    /// The strategy file could not be rendered.
    #[error("{message}")]
    Render {
        /// The serializer's error, in words.
        message: String,
    },
}

/// A verified plan of a catalog entry and its file.
#[derive(Debug, Clone)]
pub struct PlannedFile {
    /// The plan and what was checked about it.
    pub plan: PartPlan,
    /// The strategy file, rounded for the file.
    pub file: StrategyFile,
    /// The file's text.
    pub text: String,
}

impl PlannedFile {
    /// Whether the search and Goldberg's algorithm gave plans of different lengths (both
    /// should be optimal, so this deserves a warning).
    pub fn planners_disagree(&self) -> bool {
        self.plan
            .goldberg_steps
            .is_some_and(|g| g != self.plan.plan.steps.len())
    }
}

/// One (part file, kind) of a catalog: the output file's name and its content, or why there
/// is none.
#[derive(Debug, Clone)]
pub struct CatalogEntry {
    /// The part file.
    pub part_file: PathBuf,
    /// The plan kind.
    pub kind: PlanKind,
    /// The output file's name, `<stem>.<kind>.ron`.
    pub file_name: String,
    /// The planned file, or why there is none.
    pub outcome: Result<PlannedFile, CatalogFailure>,
}

/// Errors of planning or syncing a catalog as a whole (a single part's failure is a
/// [`CatalogFailure`] in its entry instead).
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

/// Plans each part file for each of `opts.kinds`, in parallel over the parts: one entry
/// per (part file, kind), in the order of `parts` and then of `opts.kinds`. Each plan must
/// replay exactly ([`crate::verify::VerifyReport::is_verified`]); its file is rounded
/// ([`round_for_file`]) and rendered with `opts.header`. `progress` is called once per part
/// file.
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
    parts
        .par_iter()
        .flat_map_iter(|p| {
            let entries = plan_one(p, opts);
            progress(CatalogProgress {
                done: done.fetch_add(1, Ordering::Relaxed) + 1,
                total: parts.len(),
                part_file: p.clone(),
            });
            entries
        })
        .collect()
}

fn plan_one(path: &Path, opts: &CatalogOptions) -> Vec<CatalogEntry> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let entry = |kind: PlanKind, outcome| CatalogEntry {
        part_file: path.to_path_buf(),
        kind,
        file_name: format!("{stem}.{}.ron", kind.name()),
        outcome,
    };
    let part = match crate::io::load_part_opts(path, &opts.plan.tolerances, &opts.dxf) {
        Ok(p) => p,
        Err(e) => {
            let failure = CatalogFailure::BadPart {
                message: format!("{e:#}"),
            };
            return opts
                .kinds
                .iter()
                .map(|&k| entry(k, Err(failure.clone())))
                .collect();
        }
    };
    opts.kinds
        .iter()
        .map(|&k| entry(k, plan_file(path, &stem, &part, k, opts)))
        .collect()
}

fn plan_file(
    path: &Path,
    stem: &str,
    part: &Part,
    kind: PlanKind,
    opts: &CatalogOptions,
) -> Result<PlannedFile, CatalogFailure> {
    if part.name() != stem {
        return Err(CatalogFailure::NameMismatch {
            path: path.to_path_buf(),
            name: part.name().to_string(),
            stem: stem.to_string(),
        });
    }
    let plan = plan_part(part, kind, &opts.plan).map_err(|e| CatalogFailure::Plan {
        path: path.to_path_buf(),
        kind,
        message: e.to_string(),
        unorientable: matches!(e, PlanError::Unorientable { .. }),
    })?;
    if !plan.report.is_verified() {
        return Err(CatalogFailure::NotVerified {
            path: path.to_path_buf(),
            kind,
        });
    }
    let mut file = round_for_file(plan.strategy_file(part));
    if opts.evidence_runs > 0 {
        // From the plan as the file states it, which `pushplan verify` recomputes.
        let stated = file.to_plan().map_err(|e| CatalogFailure::Render {
            message: format!("{}: {e}", path.display()),
        })?;
        let seed = crate::evidence::default_seed(part, kind);
        let ev = crate::evidence::compute(
            part,
            &stated,
            opts.evidence_runs,
            seed,
            &opts.plan.tolerances,
        );
        if !ev.holds() {
            return Err(CatalogFailure::Evidence {
                path: path.to_path_buf(),
                kind,
                message: ev.first_failure.clone().unwrap_or_else(|| {
                    format!("largest simulated/guaranteed ratio {}", ev.max_ratio)
                }),
            });
        }
        file.evidence = Some(ev);
    }
    let text = to_ron(&file, &opts.header).map_err(|e| CatalogFailure::Render {
        message: format!("{e:#}"),
    })?;
    Ok(PlannedFile { plan, file, text })
}

/// Whether [`sync_catalog`] writes the files or only compares them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyncMode {
    /// Write the files that differ (creating the folder).
    Write,
    /// Write nothing; report what would change.
    Check,
}

/// The state of an output file before [`sync_catalog`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileState {
    /// There was no file.
    Missing,
    /// The file's text differed.
    Stale,
    /// The file's text was the planned text.
    UpToDate,
    /// The file claims a plan for a part and kind that has none now ("no plan exists"):
    /// removed with [`SyncMode::Write`], so that no file states a plan that is not true.
    Retracted,
}

impl FileState {
    /// `missing`, `stale` or `up to date`.
    pub fn as_str(self) -> &'static str {
        match self {
            FileState::Missing => "missing",
            FileState::Stale => "stale",
            FileState::UpToDate => "up to date",
            FileState::Retracted => "stale: no plan exists now",
        }
    }
}

/// An output file and its state before [`sync_catalog`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileSync {
    /// The file (in the output folder).
    pub path: PathBuf,
    /// Its state before.
    pub state: FileState,
}

/// What [`sync_catalog`] found and did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SyncReport {
    /// The files that were missing or stale, in entry order: written with
    /// [`SyncMode::Write`], only listed with [`SyncMode::Check`].
    pub changed: Vec<FileSync>,
    /// The number of files already up to date.
    pub up_to_date: usize,
    /// The number of entries without a file (failed), not counting `no_plan`.
    pub failed: usize,
    /// The entries for which no plan exists (a normal outcome: the part cannot be oriented
    /// under the request), in entry order.
    pub no_plan: Vec<usize>,
    /// Files of the output folder named like a strategy file of one of the entries' kinds
    /// (`*.<kind>.ron`) that no entry has, sorted.
    pub orphans: Vec<PathBuf>,
}

/// Brings `out_dir` in line with `entries`: each planned file that is missing or differs
/// is written atomically ([`SyncMode::Write`]; `on_write` is called after each write) or
/// only listed ([`SyncMode::Check`]). An entry for which no plan exists removes the file
/// that claimed one ([`FileState::Retracted`]); other failed entries are counted and leave
/// their file alone; orphans are listed, never removed.
///
/// # Errors
///
/// [`CatalogError::CreateOut`] if `out_dir` cannot be created, [`CatalogError::Write`] if a
/// file cannot be written (files before it in entry order are written).
///
/// # Examples
///
/// ```
/// use pushplan::catalog::{plan_parts, sync_catalog, CatalogOptions, FileState, SyncMode};
///
/// let out = tempfile::tempdir().unwrap();
/// let entries = plan_parts(&["parts/square.ron".into()], &CatalogOptions::new("h"), &|_| {});
/// let check = sync_catalog(&entries, out.path(), SyncMode::Check, &mut |_| {})?;
/// assert_eq!(check.changed.len(), 3);
/// assert_eq!(check.changed[0].state, FileState::Missing);
/// sync_catalog(&entries, out.path(), SyncMode::Write, &mut |_| {})?;
/// let again = sync_catalog(&entries, out.path(), SyncMode::Check, &mut |_| {})?;
/// assert!(again.changed.is_empty());
/// assert_eq!(again.up_to_date, 3);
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
    let mut suffixes = BTreeSet::new();
    for (i, e) in entries.iter().enumerate() {
        expected.insert(e.file_name.as_str());
        suffixes.insert(format!(".{}.ron", e.kind.name()));
        let planned = match &e.outcome {
            Ok(planned) => planned,
            Err(CatalogFailure::Plan {
                unorientable: true, ..
            }) => {
                report.no_plan.push(i);
                let path = out_dir.join(&e.file_name);
                if path.is_file() {
                    let sync = FileSync {
                        path,
                        state: FileState::Retracted,
                    };
                    if mode == SyncMode::Write {
                        std::fs::remove_file(&sync.path).map_err(|source| CatalogError::Write {
                            path: sync.path.clone(),
                            source,
                        })?;
                        on_write(&sync);
                    }
                    report.changed.push(sync);
                }
                continue;
            }
            Err(_) => {
                report.failed += 1;
                continue;
            }
        };
        let path = out_dir.join(&e.file_name);
        let state = match std::fs::read_to_string(&path) {
            Err(_) => FileState::Missing,
            Ok(c) if c != planned.text => FileState::Stale,
            Ok(_) => FileState::UpToDate,
        };
        if state == FileState::UpToDate {
            report.up_to_date += 1;
            continue;
        }
        let sync = FileSync { path, state };
        if mode == SyncMode::Write {
            crate::fsutil::write_atomically(&sync.path, planned.text.as_bytes()).map_err(
                |source| CatalogError::Write {
                    path: sync.path.clone(),
                    source,
                },
            )?;
            on_write(&sync);
        }
        report.changed.push(sync);
    }
    if let Ok(rd) = std::fs::read_dir(out_dir) {
        let mut orphans: Vec<String> = rd
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| {
                suffixes.iter().any(|s| n.ends_with(s.as_str())) && !expected.contains(n.as_str())
            })
            .collect();
        orphans.sort();
        report.orphans = orphans.into_iter().map(|n| out_dir.join(n)).collect();
    }
    Ok(report)
}

/// Fence designs (`NAME.fences.ron`) for a catalog's parts: see [`crate::fences::catalog`].
pub use crate::fences::catalog::{sync_fence_designs, FenceFile, FenceFileState};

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
            Err(CatalogFailure::NameMismatch { .. })
        ));
        assert!(entries[3].outcome.is_ok() && entries[4].outcome.is_ok());
        assert!(matches!(
            entries[6].outcome,
            Err(CatalogFailure::BadPart { .. })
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
        assert_eq!((r.changed.len(), r.up_to_date, r.failed), (0, 3, 0));
    }
}
