//! The merge of the reports of a catalog's shards.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use thiserror::Error as ThisError;

use crate::batch::fences::job::KIND;
use crate::batch::record::{FailureReason, PartRecord, PlanState};
use crate::batch::report::{BatchReport, BatchSummary};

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
    #[error("{path}: no batch report (report.json or report.I-of-N.json; which `pushplan batch` writes)", path = path.display())]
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
        let text = crate::fsutil::read_input(f).map_err(|e| ReportError::Read {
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
                if x.kind == KIND && x.state == PlanState::NoPlan {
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
