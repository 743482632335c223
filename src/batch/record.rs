//! The report's record of each part and of each of its plan kinds.

use serde::{Deserialize, Serialize};

use crate::batch::fences::stats::FenceStats;
use crate::job::run::JobFailure;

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

/// The reason word of a catalog failure that is not "no plan exists".
pub(crate) fn reason_of(f: &JobFailure) -> FailureReason {
    match f {
        JobFailure::BadPart { .. } => FailureReason::BadPart,
        JobFailure::NameMismatch { .. } => FailureReason::BadName,
        JobFailure::Plan { .. } | JobFailure::NoDesign { .. } => FailureReason::Planner,
        JobFailure::Design { .. } => FailureReason::Planner,
        JobFailure::NotVerified { .. } => FailureReason::NotVerified,
        JobFailure::Evidence { .. } => FailureReason::Evidence,
        JobFailure::Render { .. } => FailureReason::Write,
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
    pub design: Option<FenceStats>,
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
