//! Batch planning of a catalog: files and folders of part files (`*.ron`, `*.dxf`), every
//! plan kind asked for, streamed through the library's catalog runner
//! ([`crate::catalog::plan_parts`]) in parallel, each plan verified and written atomically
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

use std::collections::{BTreeMap, HashMap, HashSet};
use std::ffi::OsStr;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error as ThisError;

use crate::catalog::{plan_parts, CatalogFailure, CatalogOptions};
use crate::plan::PlanKind;

pub mod fences;

/// The extensions of part files, lowercase.
pub const PART_EXTENSIONS: [&str; 2] = ["ron", "dxf"];

/// The version of the report format ([`BatchReport::format`]).
pub const REPORT_FORMAT: u32 = 1;

/// 64-bit FNV-1a: a hash that is the same on every machine and in every build, for shards
/// and fingerprints (not for security).
pub fn stable_hash(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn os_bytes(s: &OsStr) -> &[u8] {
    s.as_encoded_bytes()
}

/// The stem of an input file (its output NAME), as bytes.
fn stem_bytes(path: &Path) -> &[u8] {
    path.file_stem().map(os_bytes).unwrap_or_default()
}

/// One shard `index` of `count` (0-based): the inputs whose stem hashes to `index` modulo
/// `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// The number of shards, `≥ 1`.
    pub count: usize,
}

/// Errors of a `--shard` value or of the Slurm variables.
#[derive(Debug, Clone, PartialEq, Eq, ThisError)]
#[error("{source_name}: {message}")]
pub struct ShardError {
    /// Where the value came from: `--shard`, or the environment variables.
    pub source_name: String,
    /// What is wrong.
    pub message: String,
}

impl Shard {
    /// The whole catalog.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (`0 ≤ I < N`).
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming `--shard` when the text is not two integers `I/N` with
    /// `0 ≤ I < N`.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("4/4").is_err());
    /// assert!(Shard::parse("1").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let err = |message: String| ShardError {
            source_name: "--shard".into(),
            message,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| err(format!("{text:?} is not I/N (e.g. 0/4)")))?;
        let parse = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| err(format!("{what} {s:?} is not a whole number")))
        };
        Shard::new(parse(i, "I")?, parse(n, "N")?).map_err(|m| err(m.message))
    }

    /// The shard `index` of `count`.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] unless `0 ≤ index < count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index >= count {
            return Err(ShardError {
                source_name: "shard".into(),
                message: format!("{index}/{count}: need 0 <= I < N"),
            });
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm array task, from `SLURM_ARRAY_TASK_ID` and
    /// `SLURM_ARRAY_TASK_COUNT` as given by `var` (`std::env::var` in the command line);
    /// `None` outside an array job (neither set). The index is the task id less
    /// `SLURM_ARRAY_TASK_MIN` (0 when unset): submit the array as `--array=0-(N-1)` or
    /// `--array=1-N`, with step 1 and no gaps.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming the variables when only one is set, either is not a number,
    /// or the id is not below the count.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// let env = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("3".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::from_slurm(env).unwrap(), Some(Shard { index: 3, count: 4 }));
    /// assert_eq!(Shard::from_slurm(|_| None).unwrap(), None);
    /// ```
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, ShardError> {
        let name = "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT";
        let err = |message: String| ShardError {
            source_name: name.into(),
            message,
        };
        let (id, count) = match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
            (None, None) => return Ok(None),
            (Some(id), Some(count)) => (id, count),
            _ => return Err(err("only one of the two is set".into())),
        };
        let num = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| err(format!("{s:?} is not a whole number")))
        };
        let (id, count) = (num(&id)?, num(&count)?);
        // An array submitted as --array=1-N counts from its minimum.
        let min = match var("SLURM_ARRAY_TASK_MIN") {
            Some(m) => num(&m)?,
            None => 0,
        };
        let index = id
            .checked_sub(min)
            .ok_or_else(|| err(format!("task id {id} is below SLURM_ARRAY_TASK_MIN {min}")))?;
        Shard::new(index, count)
            .map(Some)
            .map_err(|e| err(e.message))
    }

    /// Whether the input `path` belongs to this shard (by the hash of its stem).
    pub fn contains(&self, path: &Path) -> bool {
        self.count <= 1 || stable_hash(stem_bytes(path)) % self.count as u64 == self.index as u64
    }

    /// The report's file name: `report.json`, or `report.I-of-N.json`.
    pub fn report_name(&self) -> String {
        if self.count <= 1 {
            "report.json".into()
        } else {
            format!("report.{}-of-{}.json", self.index, self.count)
        }
    }
}

/// Errors that stop a batch before it plans (usage errors).
#[derive(Debug, ThisError)]
pub enum BatchError {
    /// An input path does not exist or cannot be read.
    #[error("{path}: {message}", path = path.display())]
    Input {
        /// The path.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No part file among the inputs.
    #[error("no part files (*.ron, *.dxf) in {paths}")]
    NoParts {
        /// The inputs, joined.
        paths: String,
    },
    /// The output folder could not be created or written.
    #[error("{path}: {message}", path = path.display())]
    Output {
        /// The path.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// An item of [`Walker`]: a part file, or a folder that could not be listed.
#[derive(Debug)]
pub enum WalkItem {
    /// A part file (`*.ron` or `*.dxf`, any case).
    Part(PathBuf),
    /// A folder (under an input) that could not be listed; the walk goes on.
    Unreadable {
        /// The folder.
        path: PathBuf,
        /// The I/O error, in words.
        message: String,
    },
}

/// The part files under some inputs, in a stable order, streamed: an input file is taken
/// as is; an input folder is walked depth first, each folder's entries sorted by name,
/// keeping `*.ron` and `*.dxf` files (any case) and not following symbolic links to
/// folders. Only one folder's listing is held at a time per level.
#[derive(Debug)]
pub struct Walker {
    /// Pending entries, last first.
    stack: Vec<PathBuf>,
}

fn is_part_file(path: &Path) -> bool {
    path.extension()
        .and_then(OsStr::to_str)
        .is_some_and(|x| PART_EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e)))
}

impl Walker {
    /// Checks the inputs and starts the walk.
    ///
    /// # Errors
    ///
    /// [`BatchError::Input`] if an input does not exist, or is a file that is not a part
    /// file.
    pub fn new(inputs: &[PathBuf]) -> Result<Walker, BatchError> {
        for p in inputs {
            let meta = std::fs::metadata(p).map_err(|e| BatchError::Input {
                path: p.clone(),
                message: format!("cannot read: {e}"),
            })?;
            if meta.is_file() && !is_part_file(p) {
                return Err(BatchError::Input {
                    path: p.clone(),
                    message: "not a part file (*.ron or *.dxf)".into(),
                });
            }
        }
        let mut stack = inputs.to_vec();
        stack.reverse();
        Ok(Walker { stack })
    }
}

impl Iterator for Walker {
    type Item = WalkItem;

    fn next(&mut self) -> Option<WalkItem> {
        while let Some(path) = self.stack.pop() {
            let Ok(link) = std::fs::symlink_metadata(&path) else {
                continue; // vanished since listed
            };
            let is_dir = if link.file_type().is_symlink() {
                // A link to a file counts as the file; a link to a folder is not followed.
                match std::fs::metadata(&path) {
                    Ok(m) if m.is_file() => false,
                    _ => continue,
                }
            } else {
                link.is_dir()
            };
            if !is_dir {
                if is_part_file(&path) {
                    return Some(WalkItem::Part(path));
                }
                continue;
            }
            match std::fs::read_dir(&path) {
                Ok(rd) => {
                    let mut names: Vec<PathBuf> =
                        rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
                    names.sort();
                    names.reverse();
                    self.stack.extend(names);
                }
                Err(e) => {
                    return Some(WalkItem::Unreadable {
                        path,
                        message: e.to_string(),
                    })
                }
            }
        }
        None
    }
}

/// What the first pass over a catalog found ([`scan`]).
#[derive(Debug, Clone, Default)]
pub struct CatalogScan {
    /// Part files in the whole catalog (all shards).
    pub files: usize,
    /// Part files in this shard.
    pub shard_files: usize,
    /// An order-independent digest of the input paths (the wrapping sum of their
    /// [`stable_hash`]es), the same in every shard of one catalog.
    pub digest: u64,
    /// Stem hashes shared by more than one input, with the walk index of the first one.
    pub clashes: HashMap<u64, usize>,
}

/// The first pass over the inputs: counts, digest and name clashes.
pub fn scan(walker: Walker, shard: Shard) -> CatalogScan {
    let mut first: HashMap<u64, usize> = HashMap::new();
    let mut out = CatalogScan::default();
    for item in walker {
        let WalkItem::Part(path) = item else { continue };
        let i = out.files;
        out.files += 1;
        out.digest = out
            .digest
            .wrapping_add(stable_hash(os_bytes(path.as_os_str())));
        if shard.contains(&path) {
            out.shard_files += 1;
        }
        let h = stable_hash(stem_bytes(&path));
        match first.entry(h) {
            std::collections::hash_map::Entry::Occupied(e) => {
                out.clashes.insert(h, *e.get());
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(i);
            }
        }
    }
    out
}

/// What to plan and how ([`run_batch`]).
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// The kinds, the planner's options and the files' header (the header gets the
    /// fingerprint line appended by [`run_batch`]).
    pub catalog: CatalogOptions,
    /// The output folder.
    pub out_dir: PathBuf,
    /// This run's shard.
    pub shard: Shard,
    /// Whether to write the JSON report.
    pub write_report: bool,
    /// Conveyor fence designs for every part too (`NAME.fences.ron`), on this job's belt;
    /// `None` for none ([`fences`]).
    pub fences: Option<fences::FenceJob>,
}

impl BatchOptions {
    /// A fingerprint of everything that shapes a plan file besides the part: the crate
    /// version and the planner's options (which include the evidence runs and seed). A file
    /// whose header states another fingerprint is planned again.
    pub fn fingerprint(&self) -> String {
        let text = format!(
            "pushplan {} {:?} evidence {} {:?}",
            env!("CARGO_PKG_VERSION"),
            self.catalog.plan,
            self.catalog.evidence_runs,
            self.catalog.dxf
        );
        format!("{:016x}", stable_hash(text.as_bytes()))
    }

    fn header(&self) -> String {
        format!(
            "{}\noptions {}",
            self.catalog.header.trim_end(),
            self.fingerprint()
        )
    }

    /// The fingerprint of the fence design files ([`fences::FenceJob::fingerprint`], with
    /// the options the part files are read with), `None` without fences. Apart from
    /// [`BatchOptions::fingerprint`], so that adding fences to a run, or changing the belt,
    /// does not redo the plan files.
    pub fn fences_fingerprint(&self) -> Option<String> {
        self.fences.as_ref().map(|job| {
            job.fingerprint(&format!(
                "{:?} {:?}",
                self.catalog.plan.tolerances, self.catalog.dxf
            ))
        })
    }

    /// The fingerprint of the whole run, in the report ([`BatchReport::options`]): the plan
    /// files' fingerprint, and the fence files' when the run designs fences.
    pub fn run_fingerprint(&self) -> String {
        match self.fences_fingerprint() {
            None => self.fingerprint(),
            Some(f) => format!("{}+fences-{f}", self.fingerprint()),
        }
    }

    fn fences_header(&self) -> Option<(String, String)> {
        self.fences_fingerprint().map(|f| {
            (
                format!("{}\noptions {f}", self.catalog.header.trim_end()),
                f,
            )
        })
    }

    /// The job names of the run, as in the report: the plan kinds, then `fences`.
    pub fn kind_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.catalog.kinds.iter().map(|k| k.name().into()).collect();
        if self.fences.is_some() {
            v.push(fences::KIND.into());
        }
        v
    }
}

/// What happened to one plan kind of a part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlanState {
    /// Planned, verified and written.
    Written,
    /// The file was current (same part hash and options): not planned again.
    Current,
    /// No plan exists for this part and kind (a normal outcome); a file that claimed one
    /// was removed.
    NoPlan,
    /// It failed; see the reason.
    Failed,
}

/// Why a part or plan failed, as one word (the summary counts failures by it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureReason {
    /// The part file could not be read or is invalid.
    BadPart,
    /// The part's name differs from its file's stem, or is not a safe file name.
    BadName,
    /// Another input has the same stem (the same output names).
    NameClash,
    /// The planner failed (other than "no plan exists").
    Planner,
    /// A plan did not verify (a bug).
    NotVerified,
    /// The simulated evidence contradicts the plan.
    Evidence,
    /// The strategy file could not be rendered or written.
    Write,
}

impl FailureReason {
    /// The reason's word in the report.
    pub fn as_str(self) -> &'static str {
        match self {
            FailureReason::BadPart => "bad-part",
            FailureReason::BadName => "bad-name",
            FailureReason::NameClash => "name-clash",
            FailureReason::Planner => "planner",
            FailureReason::NotVerified => "not-verified",
            FailureReason::Evidence => "evidence",
            FailureReason::Write => "write",
        }
    }
}

/// One plan kind of a part in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// The plan kind's name.
    pub kind: String,
    /// The output file's name, `NAME.KIND.ron`.
    pub file: String,
    /// What happened.
    pub state: PlanState,
    /// Why it failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<FailureReason>,
    /// The message (a failure, or why no plan exists).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// The plan's number of steps (written plans; for fences, the number of fences).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// A fence design (written or current): fences, belt length, smallest margin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<fences::FenceStats>,
}

/// One input of the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartRecord {
    /// The input file, as given (joined to its input folder).
    pub source: String,
    /// The output NAME (the file's stem).
    pub name: String,
    /// The part's geometry hash, when it loaded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry_hash: Option<String>,
    /// One record per kind asked for.
    pub plans: Vec<PlanRecord>,
}

impl PlanRecord {
    /// A record of `kind` for `file` in `state`, with no reason, message, steps or design.
    pub fn new(kind: impl Into<String>, file: impl Into<String>, state: PlanState) -> Self {
        PlanRecord {
            kind: kind.into(),
            file: file.into(),
            state,
            reason: None,
            message: None,
            steps: None,
            design: None,
        }
    }
}

impl PartRecord {
    /// Whether any of its plans failed.
    pub fn failed(&self) -> bool {
        self.plans.iter().any(|p| p.state == PlanState::Failed)
    }
}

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
    pub fences: Option<fences::FenceTotals>,
}

impl BatchSummary {
    fn add(&mut self, r: &PartRecord) {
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
            if p.kind == fences::KIND {
                self.fences.get_or_insert_default().add(&r.name, p);
            }
        }
    }

    fn merge(&mut self, o: &BatchSummary) {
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
    /// [`CatalogScan::digest`], in hex.
    pub catalog_digest: String,
    /// The options' fingerprint ([`BatchOptions::fingerprint`]).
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

/// Progress of [`run_batch`], once per part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchProgress {
    /// Parts done so far.
    pub done: usize,
    /// Parts in the shard.
    pub total: usize,
}

/// The outcome of [`run_batch`].
#[derive(Debug, Clone)]
pub struct BatchOutcome {
    /// The summary.
    pub summary: BatchSummary,
    /// The report's path, when written.
    pub report_path: Option<PathBuf>,
    /// The failed parts' records (for messages), in the order they finished.
    pub failures: Vec<PartRecord>,
}

/// Checks that a part name is one file-name component that stays inside the output folder:
/// not empty, no `/`, `\` or NUL, not starting with `.`, at most 200 bytes.
fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("the name is empty".into());
    }
    if name.contains(['/', '\\', '\0']) {
        return Err(format!("{name:?} contains a path separator or NUL"));
    }
    if name.starts_with('.') {
        return Err(format!("{name:?} starts with `.`"));
    }
    if name.len() > 200 {
        return Err(format!(
            "the name is {} bytes long (at most 200)",
            name.len()
        ));
    }
    Ok(())
}

/// Whether a generated file's `text` states `fingerprint` in its header: a line
/// `// options FINGERPRINT`.
pub(crate) fn states_fingerprint(text: &str, fingerprint: &str) -> bool {
    let want = format!("// options {fingerprint}");
    text.lines().any(|l| l.trim_end() == want)
}

/// Whether `path` holds a current plan: its header states `fingerprint`, and it is a
/// strategy file of `kind` for part `name` with geometry hash `hash`.
fn is_current(path: &Path, fingerprint: &str, name: &str, hash: &str, kind: PlanKind) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    if !states_fingerprint(&text, fingerprint) {
        return false;
    }
    match ron::from_str::<crate::plan::StrategyFile>(&text) {
        Ok(f) => f.part == name && f.geometry_hash == hash && f.kind == kind,
        Err(_) => false,
    }
}

fn record_for(
    source: &Path,
    name: &str,
    opts: &BatchOptions,
    reason: FailureReason,
    message: String,
) -> PartRecord {
    let mut plans: Vec<PlanRecord> = opts
        .catalog
        .kinds
        .iter()
        .map(|k| PlanRecord {
            reason: Some(reason),
            message: Some(message.clone()),
            ..PlanRecord::new(
                k.name(),
                format!("{name}.{}.ron", k.name()),
                PlanState::Failed,
            )
        })
        .collect();
    if opts.fences.is_some() {
        let mut rec = fences::record(name, PlanState::Failed);
        rec.reason = Some(reason);
        rec.message = Some(message);
        plans.push(rec);
    }
    PartRecord {
        source: source.display().to_string(),
        name: name.to_string(),
        geometry_hash: None,
        plans,
    }
}

/// Plans one input: loads it, skips current plans, plans the rest with
/// [`plan_parts`] and writes them.
fn plan_input(
    path: &Path,
    clash_with: Option<&Path>,
    opts: &BatchOptions,
    header: &str,
    fingerprint: &str,
    fences_header: Option<&(String, String)>,
) -> PartRecord {
    let kinds = &opts.catalog.kinds;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(first) = clash_with {
        let msg = format!(
            "{}: the name {name:?} is also the name of {} (an earlier input): its plans \
             would overwrite that one's; rename one of them",
            path.display(),
            first.display()
        );
        return record_for(path, &name, opts, FailureReason::NameClash, msg);
    }
    if let Err(m) = check_name(&name) {
        let msg = format!("{}: not usable as an output name: {m}", path.display());
        return record_for(path, &name, opts, FailureReason::BadName, msg);
    }
    let part =
        match crate::io::load_part_opts(path, &opts.catalog.plan.tolerances, &opts.catalog.dxf) {
            Ok(p) => p,
            Err(e) => {
                return record_for(path, &name, opts, FailureReason::BadPart, format!("{e:#}"));
            }
        };
    if part.name() != name {
        let msg = format!(
            "{}: field `name`: the part's name {:?} differs from the file name {name:?}",
            path.display(),
            part.name()
        );
        return record_for(path, &name, opts, FailureReason::BadName, msg);
    }
    let hash = part.geometry_hash();
    let mut plans: Vec<Option<PlanRecord>> = vec![None; kinds.len()];
    let mut todo = Vec::new();
    for (i, &k) in kinds.iter().enumerate() {
        let file = format!("{name}.{}.ron", k.name());
        if is_current(&opts.out_dir.join(&file), fingerprint, &name, &hash, k) {
            plans[i] = Some(PlanRecord::new(k.name(), file, PlanState::Current));
        } else {
            todo.push(k);
        }
    }
    if !todo.is_empty() {
        let mut copts = opts.catalog.clone();
        copts.kinds = todo;
        copts.header = header.to_string();
        for entry in plan_parts(&[path.to_path_buf()], &copts, &|_| {}) {
            let i = kinds.iter().position(|&k| k == entry.kind).unwrap_or(0);
            let out = opts.out_dir.join(&entry.file_name);
            let mut rec = PlanRecord::new(
                entry.kind.name(),
                entry.file_name.clone(),
                PlanState::Failed,
            );
            match entry.outcome {
                Ok(planned) => match crate::fsutil::write_atomically(&out, planned.text.as_bytes())
                {
                    Ok(()) => {
                        rec.state = PlanState::Written;
                        rec.steps = Some(planned.file.steps.len());
                    }
                    Err(e) => {
                        rec.reason = Some(FailureReason::Write);
                        rec.message = Some(format!("writing {}: {e}", out.display()));
                    }
                },
                Err(
                    f @ CatalogFailure::Plan {
                        unorientable: true, ..
                    },
                ) => {
                    rec.state = PlanState::NoPlan;
                    rec.message = Some(f.to_string());
                    // No file may claim a plan that does not exist.
                    if out.is_file() {
                        if let Err(e) = std::fs::remove_file(&out) {
                            rec.state = PlanState::Failed;
                            rec.reason = Some(FailureReason::Write);
                            rec.message =
                                Some(format!("{f}; removing the stale {}: {e}", out.display()));
                        }
                    }
                }
                Err(f) => {
                    rec.reason = Some(match f {
                        CatalogFailure::BadPart { .. } => FailureReason::BadPart,
                        CatalogFailure::NameMismatch { .. } => FailureReason::BadName,
                        CatalogFailure::Plan { .. } => FailureReason::Planner,
                        CatalogFailure::NotVerified { .. } => FailureReason::NotVerified,
                        CatalogFailure::Evidence { .. } => FailureReason::Evidence,
                        CatalogFailure::Render { .. } => FailureReason::Write,
                    });
                    rec.message = Some(f.to_string());
                }
            }
            plans[i] = Some(rec);
        }
    }
    let mut plans: Vec<PlanRecord> = plans.into_iter().flatten().collect();
    if let (Some(job), Some((fheader, ffingerprint))) = (&opts.fences, fences_header) {
        plans.push(fences::design_part(
            &part,
            &name,
            &hash,
            job,
            &opts.out_dir,
            fheader,
            ffingerprint,
        ));
    }
    PartRecord {
        source: path.display().to_string(),
        name,
        geometry_hash: Some(hash),
        plans,
    }
}

/// Plans the shard `opts.shard` of the catalog under `inputs`: a first pass ([`scan`]),
/// then every part of the shard in parallel, streamed (each part's record goes to a
/// temporary file as it finishes; memory does not grow with the catalog beyond the clash
/// check). `progress` is called once per part, from the planning threads.
///
/// # Errors
///
/// [`BatchError`] for a missing input, a catalog without part files, an output folder that
/// cannot be created, or a report that cannot be written. A part's own failure is in its
/// record.
pub fn run_batch(
    inputs: &[PathBuf],
    opts: &BatchOptions,
    progress: &(dyn Fn(BatchProgress) + Sync),
) -> Result<BatchOutcome, BatchError> {
    let start = Instant::now();
    let catalog = scan(Walker::new(inputs)?, opts.shard);
    if catalog.files == 0 {
        return Err(BatchError::NoParts {
            paths: inputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let out_err = |path: &Path, e: std::io::Error| BatchError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| out_err(&opts.out_dir, e))?;
    if !opts.out_dir.is_dir() {
        return Err(BatchError::Output {
            path: opts.out_dir.clone(),
            message: "not a folder".into(),
        });
    }
    let header = opts.header();
    let fingerprint = opts.fingerprint();
    let fences_header = opts.fences_header();
    // Records stream to a temporary file in the output folder (removed if the run stops).
    let records = tempfile::Builder::new()
        .prefix(".pushplan-records")
        .tempfile_in(&opts.out_dir)
        .map_err(|e| out_err(&opts.out_dir, e))?;
    let sink = Mutex::new((
        std::io::BufWriter::new(
            records
                .as_file()
                .try_clone()
                .map_err(|e| out_err(&opts.out_dir, e))?,
        ),
        BatchSummary::default(),
        Vec::<PartRecord>::new(),
        None::<std::io::Error>,
    ));
    let unreadable = Mutex::new(Vec::<(String, String)>::new());
    let done = AtomicUsize::new(0);
    let mut first_of_clash: HashMap<u64, PathBuf> = HashMap::new();
    let walker = Walker::new(inputs)?;
    walker
        .enumerate()
        .filter_map(|(i, item)| match item {
            WalkItem::Part(path) => {
                let h = stable_hash(stem_bytes(&path));
                let clash = match catalog.clashes.get(&h) {
                    Some(&first) if first == i => {
                        first_of_clash.insert(h, path.clone());
                        None
                    }
                    Some(_) => first_of_clash.get(&h).cloned(),
                    None => None,
                };
                opts.shard.contains(&path).then_some((path, clash))
            }
            WalkItem::Unreadable { path, message } => {
                unreadable
                    .lock()
                    .expect("not poisoned")
                    .push((path.display().to_string(), message));
                None
            }
        })
        .par_bridge()
        .for_each(|(path, clash)| {
            let rec = plan_input(
                &path,
                clash.as_deref(),
                opts,
                &header,
                &fingerprint,
                fences_header.as_ref(),
            );
            let line = serde_json::to_string(&rec).expect("a record serializes");
            {
                let mut s = sink.lock().expect("not poisoned");
                s.1.add(&rec);
                if s.3.is_none() {
                    if let Err(e) = writeln!(s.0, "{line}") {
                        s.3 = Some(e);
                    }
                }
                if rec.failed() {
                    s.2.push(rec);
                }
            }
            progress(BatchProgress {
                done: done.fetch_add(1, Ordering::Relaxed) + 1,
                total: catalog.shard_files,
            });
        });
    let (mut writer, mut summary, failures, err) = sink.into_inner().expect("not poisoned");
    let unreadable = unreadable.into_inner().expect("not poisoned");
    if let Some(e) = err {
        return Err(out_err(records.path(), e));
    }
    writer.flush().map_err(|e| out_err(records.path(), e))?;
    drop(writer);
    summary.unreadable_folders = unreadable.len();
    summary.seconds = start.elapsed().as_secs_f64();
    let mut report_path = None;
    if opts.write_report {
        let path = opts.out_dir.join(opts.shard.report_name());
        let head = BatchReport {
            format: REPORT_FORMAT,
            version: env!("CARGO_PKG_VERSION").into(),
            shard: opts.shard,
            catalog_files: catalog.files,
            catalog_digest: format!("{:016x}", catalog.digest),
            options: opts.run_fingerprint(),
            kinds: opts.kind_names(),
            summary: summary.clone(),
            unreadable,
            parts: Vec::new(),
        };
        write_report(&path, &head, records.path()).map_err(|e| out_err(&path, e))?;
        report_path = Some(path);
    }
    Ok(BatchOutcome {
        summary,
        report_path,
        failures,
    })
}

/// Writes `head` with its `parts` taken from the JSON lines of `records`, streamed, to
/// `path` atomically.
fn write_report(path: &Path, head: &BatchReport, records: &Path) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut tmp = tempfile::Builder::new()
        .prefix(".pushplan")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        let text = serde_json::to_string_pretty(head).map_err(std::io::Error::from)?;
        // `"parts": []` is the last field: open it and stream the records in.
        let cut = text
            .rfind("\"parts\": []")
            .ok_or_else(|| std::io::Error::other("report layout"))?;
        w.write_all(&text.as_bytes()[..cut])?;
        w.write_all(b"\"parts\": [")?;
        let r = std::io::BufReader::new(std::fs::File::open(records)?);
        let mut first = true;
        for line in r.lines() {
            let line = line?;
            if line.is_empty() {
                continue;
            }
            w.write_all(if first { b"\n    " } else { b",\n    " })?;
            w.write_all(line.as_bytes())?;
            first = false;
        }
        w.write_all(b"\n  ]\n}\n")?;
        w.flush()?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Errors of [`merge_reports`].
#[derive(Debug, ThisError)]
pub enum ReportError {
    /// The folder could not be listed.
    #[error("{path}: cannot read: {message}", path = path.display())]
    Read {
        /// The folder or file.
        path: PathBuf,
        /// The error, in words.
        message: String,
    },
    /// No report in the folder.
    #[error("{path}: no batch report (report.json or report.I-of-N.json; run `pushplan batch` with --json)", path = path.display())]
    None {
        /// The folder.
        path: PathBuf,
    },
    /// A report is not a batch report.
    #[error("{path}: not a batch report: {message}", path = path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
}

/// The merged reports of one output folder.
#[derive(Debug, Clone, Default)]
pub struct MergedReport {
    /// The report files read, sorted.
    pub files: Vec<PathBuf>,
    /// The shard count (`1` for an unsharded run).
    pub shards: usize,
    /// The merged summary.
    pub summary: BatchSummary,
    /// Part files in the catalog, as the reports state it.
    pub catalog_files: usize,
    /// Everything that is not as it must be: missing or repeated shards, reports of
    /// different catalogs or options, parts missing or planned twice. Empty when every
    /// part was planned exactly once.
    pub problems: Vec<String>,
    /// The failed parts' records.
    pub failures: Vec<PartRecord>,
    /// The parts for which no fence design fits the belt, with the designer's reason: the
    /// first [`FENCE_REFUSALS_KEPT`] by input (the summary's `fences.refused` counts them
    /// all), when the run designs fences.
    pub fence_refusals: Vec<(String, String)>,
}

impl MergedReport {
    /// Whether every part was planned exactly once and nothing failed.
    pub fn ok(&self) -> bool {
        self.problems.is_empty() && self.summary.ok()
    }
}

/// How many refused fence designs [`merge_reports`] keeps with their reasons (the first by
/// input), so that a catalog of refused parts does not fill the memory with reasons.
pub const FENCE_REFUSALS_KEPT: usize = 1000;

/// Whether `name` is `report.json` or `report.I-of-N.json`.
fn is_report_name(name: &str) -> bool {
    if name == "report.json" {
        return true;
    }
    let Some(mid) = name
        .strip_prefix("report.")
        .and_then(|n| n.strip_suffix(".json"))
    else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    mid.split_once("-of-")
        .is_some_and(|(i, n)| digits(i) && digits(n))
}

/// Reads every batch report of `dir` (`report.json`, `report.I-of-N.json`) and merges
/// them, checking that they are the shards of one catalog with one set of options, that
/// every shard `0..N` is there once, and that every part was planned exactly once (the
/// parts add up to the catalog's count and no input appears twice).
///
/// # Errors
///
/// [`ReportError`] if the folder cannot be read, holds no report, or a report does not
/// parse.
pub fn merge_reports(dir: &Path) -> Result<MergedReport, ReportError> {
    let rd = std::fs::read_dir(dir).map_err(|e| ReportError::Read {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(OsStr::to_str)
                .is_some_and(is_report_name)
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(ReportError::None {
            path: dir.to_path_buf(),
        });
    }
    let mut m = MergedReport {
        files: files.clone(),
        ..MergedReport::default()
    };
    let mut seen_shards: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut sources: HashSet<String> = HashSet::new();
    let mut names: HashMap<String, String> = HashMap::new();
    let mut identity: Option<(usize, usize, String, String, PathBuf)> = None;
    for f in &files {
        let text = std::fs::read(f).map_err(|e| ReportError::Read {
            path: f.clone(),
            message: e.to_string(),
        })?;
        let r: BatchReport = serde_json::from_slice(&text).map_err(|e| ReportError::Parse {
            path: f.clone(),
            message: e.to_string(),
        })?;
        let id = (
            r.shard.count,
            r.catalog_files,
            r.catalog_digest.clone(),
            r.options.clone(),
        );
        match &identity {
            None => identity = Some((id.0, id.1, id.2, id.3, f.clone())),
            Some((n, files_, digest, options, first)) => {
                if (*n, *files_, digest, options) != (id.0, id.1, &id.2, &id.3) {
                    m.problems.push(format!(
                        "{} and {} are not shards of one run: shard counts {} and {}, \
                         catalogs of {} and {} files (digests {} and {}), options {} and {}",
                        first.display(),
                        f.display(),
                        n,
                        id.0,
                        files_,
                        id.1,
                        digest,
                        id.2,
                        options,
                        id.3
                    ));
                }
            }
        }
        if let Some(prev) = seen_shards.insert(r.shard.index, f.clone()) {
            m.problems.push(format!(
                "shard {}/{} appears twice: {} and {}",
                r.shard.index,
                r.shard.count,
                prev.display(),
                f.display()
            ));
        }
        for p in &r.parts {
            if !sources.insert(p.source.clone()) {
                m.problems.push(format!(
                    "{}: planned more than once (in {})",
                    p.source,
                    f.display()
                ));
            }
            if let Some(other) = names.insert(p.name.clone(), p.source.clone()) {
                if other != p.source
                    && !p
                        .plans
                        .iter()
                        .any(|x| x.reason == Some(FailureReason::NameClash))
                {
                    m.problems.push(format!(
                        "{}: the output name {:?} is also that of {other} (another shard)",
                        p.source, p.name
                    ));
                }
            }
            if p.failed() {
                m.failures.push(p.clone());
            }
            for x in &p.plans {
                if x.kind == fences::KIND && x.state == PlanState::NoPlan {
                    let why = x.message.clone().unwrap_or_default();
                    m.fence_refusals.push((p.source.clone(), why));
                }
            }
        }
        m.fence_refusals.sort();
        m.fence_refusals.truncate(FENCE_REFUSALS_KEPT);
        if r.parts.len() != r.summary.parts {
            m.problems.push(format!(
                "{}: lists {} parts but its summary counts {}",
                f.display(),
                r.parts.len(),
                r.summary.parts
            ));
        }
        m.summary.merge(&r.summary);
        m.catalog_files = r.catalog_files;
        m.shards = r.shard.count;
    }
    let missing: Vec<String> = (0..m.shards)
        .filter(|i| !seen_shards.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        m.problems.push(format!(
            "missing shard report(s) {} of {}",
            missing.join(", "),
            m.shards
        ));
    }
    if sources.len() != m.catalog_files {
        m.problems.push(format!(
            "the reports list {} distinct parts; the catalog has {}",
            sources.len(),
            m.catalog_files
        ));
    }
    Ok(m)
}

/// A synthetic part for benchmarks, tests and demonstrations: a star-shaped polygon of
/// `vertices` vertices (at least 3) about the origin, at evenly spaced angles jittered by up
/// to 0.3 of their spacing, at random radii from 20 to 40 mm, drawn from `seed`. Always a
/// simple polygon (star-shaped about the origin, angles strictly increasing).
///
/// # Examples
///
/// ```
/// let f = pushplan::batch::synthetic_part("p0", 7, 12);
/// assert_eq!(f.vertices.len(), 12);
/// let text = f.to_ron_string();
/// assert!(pushplan::io::parse_part(&text, "p0.ron").is_ok());
/// ```
pub fn synthetic_part(name: &str, seed: u64, vertices: usize) -> crate::io::PartFile {
    use rand::{Rng, SeedableRng};
    let n = vertices.max(3);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let gap = std::f64::consts::TAU / n as f64;
    let vertices = (0..n)
        .map(|i| {
            let t = gap * (i as f64 + rng.random_range(-0.3..0.3));
            let r = rng.random_range(20.0..40.0);
            let round = |x: f64| (x * 1e6).round() / 1e6;
            (round(r * t.cos()), round(r * t.sin()))
        })
        .collect();
    crate::io::PartFile {
        name: name.to_string(),
        units: "mm".into(),
        vertices,
        center_of_mass: None,
    }
}

/// Writes `count` synthetic parts ([`synthetic_part`]) `part-00000.ron`, ... into `dir`
/// (created if missing), part `i` with seed `seed + i` and a vertex count from `vertices`
/// (drawn from the same stream). Returns the paths.
///
/// # Errors
///
/// The I/O error of creating the folder or writing a file.
pub fn write_synthetic_catalog(
    dir: &Path,
    count: usize,
    seed: u64,
    vertices: std::ops::RangeInclusive<usize>,
) -> std::io::Result<Vec<PathBuf>> {
    use rand::{Rng, SeedableRng};
    std::fs::create_dir_all(dir)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let width = count.saturating_sub(1).to_string().len().max(5);
    (0..count)
        .map(|i| {
            let name = format!("part-{i:0width$}");
            let n = rng.random_range(vertices.clone());
            let f = synthetic_part(&name, seed.wrapping_add(i as u64), n);
            let path = dir.join(format!("{name}.ron"));
            crate::fsutil::write_atomically(&path, f.to_ron_string().as_bytes())?;
            Ok(path)
        })
        .collect()
}
