//! One job run on one loaded part ([`plan_job`]): the file kind's job plans it and renders
//! its file, or says why there is none ([`JobFailure`]). The catalog and the batch run
//! every file through it.

use std::path::{Path, PathBuf};

use thiserror::Error as ThisError;

use crate::action::kind::FileKind;
use crate::fences::FenceDesign;
use crate::geometry::polygon::Part;
use crate::job::envelope::check_part_name;
use crate::job::fences::FenceJob;
use crate::job::plans::{PlanJob, PlanStrategyError, PlannedStrategy};
use crate::plan::PlanKind;

/// A job of a catalog: one output file of a part ([`crate::job`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// A strategy file of a plan kind.
    Plan(PlanJob),
    /// A fence design.
    Fences(FenceJob),
}

impl Job {
    /// The kind of its files.
    pub fn kind(&self) -> FileKind {
        match self {
            Job::Plan(j) => j.file_kind(),
            Job::Fences(j) => j.file_kind(),
        }
    }
}

/// Why a catalog entry has no strategy file.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum JobFailure {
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
    /// No fence design fits the part's belt (a normal outcome, like no plan).
    #[error("{message}")]
    NoDesign {
        /// The designer's reason, in words.
        message: String,
    },
    /// The fence designer failed (other than "no design fits").
    #[error("{message}")]
    Design {
        /// The designer's error, in words.
        message: String,
    },
    /// The file could not be rendered.
    #[error("{message}")]
    Render {
        /// The serializer's error, in words.
        message: String,
    },
}

impl JobFailure {
    /// Whether this is the normal outcome "no plan (or design) exists": its file is
    /// retracted.
    pub fn is_no_plan(&self) -> bool {
        matches!(
            self,
            JobFailure::Plan {
                unorientable: true,
                ..
            } | JobFailure::NoDesign { .. }
        )
    }
}

/// What a job planned for a catalog entry.
#[derive(Debug, Clone)]
pub enum Planned {
    /// A verified plan and its strategy file.
    Strategy(Box<PlannedStrategy>),
    /// A verified fence design.
    Design(Box<FenceDesign>),
}

/// A verified plan (or design) of a catalog entry and its file.
#[derive(Debug, Clone)]
pub struct PlannedFile {
    /// What was planned.
    pub planned: Planned,
    /// The file's text.
    pub text: String,
}

impl PlannedFile {
    /// Whether the search and Goldberg's algorithm gave plans of different lengths (both
    /// should be optimal, so this deserves a warning).
    pub fn planners_disagree(&self) -> bool {
        match &self.planned {
            Planned::Strategy(s) => s
                .plan
                .goldberg_steps
                .is_some_and(|g| g != s.plan.plan.steps.len()),
            Planned::Design(_) => false,
        }
    }

    /// The plan's number of steps (a design's number of fences).
    pub fn steps(&self) -> usize {
        match &self.planned {
            Planned::Strategy(s) => s.file.steps.len(),
            Planned::Design(d) => d.fences.len(),
        }
    }
}

/// Plans the part `part`, read from `path`, with `job`, and renders its file headed by
/// `header`: the one pipeline of every catalog entry (and of each file of a batch).
///
/// # Errors
///
/// [`JobFailure`]: the part named unlike its file, no plan (or design), a plan that
/// does not verify or whose evidence fails, a designer error, a file that cannot be
/// rendered.
pub fn plan_job(
    path: &Path,
    part: &Part,
    job: &Job,
    header: &str,
) -> Result<PlannedFile, JobFailure> {
    check_part_name(path, part).map_err(|e| JobFailure::NameMismatch {
        path: e.path,
        name: e.name,
        stem: e.stem,
    })?;
    let render = |e: &dyn std::fmt::Display| JobFailure::Render {
        message: format!("{e:#}"),
    };
    match job {
        Job::Plan(j) => {
            let kind = j.kind;
            let planned = j.plan(part).map_err(|e| plan_failure(path, kind, e))?;
            let text = j.render(&planned, header).map_err(|e| render(&e))?;
            Ok(PlannedFile {
                planned: Planned::Strategy(Box::new(planned)),
                text,
            })
        }
        Job::Fences(j) => {
            let design = j.plan(part).map_err(|e| {
                let message = e.to_string();
                if e.is_no_design() {
                    JobFailure::NoDesign { message }
                } else {
                    JobFailure::Design { message }
                }
            })?;
            let text = j.render(&design, header).map_err(|e| render(&e))?;
            Ok(PlannedFile {
                planned: Planned::Design(Box::new(design)),
                text,
            })
        }
    }
}

fn plan_failure(path: &Path, kind: PlanKind, e: PlanStrategyError) -> JobFailure {
    let path = path.to_path_buf();
    let unorientable = e.is_no_plan();
    match e {
        PlanStrategyError::Plan(e) => JobFailure::Plan {
            path,
            kind,
            message: e.to_string(),
            unorientable,
        },
        e @ PlanStrategyError::StartMargin { .. } => JobFailure::Plan {
            path,
            kind,
            message: e.to_string(),
            unorientable: false,
        },
        PlanStrategyError::NotVerified { .. } => JobFailure::NotVerified { path, kind },
        PlanStrategyError::StatedPlan(e) => JobFailure::Render {
            message: format!("{}: {e}", path.display()),
        },
        PlanStrategyError::Evidence { evidence: ev } => JobFailure::Evidence {
            path,
            kind,
            message: ev
                .first_failure
                .clone()
                .unwrap_or_else(|| format!("largest simulated/guaranteed ratio {}", ev.max_ratio)),
        },
    }
}
