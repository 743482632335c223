//! The job of the step-function plan kinds (push, squeeze, push-grasp): one [`PlanJob`]
//! parameterised by its [`PlanKind`]. It plans ([`PlanJob::plan`]: plan, exact replay,
//! rounding, simulated evidence), writes the file's text ([`PlanJob::render`]), says whether
//! a file is current ([`PlanJob::is_current`]) and checks a strategy file on its part
//! ([`check_plan_file`]).

use std::path::{Path, PathBuf};

use crate::action::kind::FileKind;
use crate::evidence::{Evidence, EvidenceCheck};
use crate::geometry::polygon::Part;
use crate::io::dxf::DxfOptions;
use crate::job::envelope::{same_envelope, states_fingerprint};
use crate::job::error::VerifyFileError;
use crate::job::part_path::find_part;
use crate::plan::error::PlanError;
use crate::plan::{PlanKind, StrategyFile};
use crate::planners::options::PlanOptions;
use crate::planners::part::{plan_part, PartPlan};
use crate::strategy::{round_for_file, to_ron, StrategyFileError};
use crate::tol::Tolerances;
use crate::verify::{verify_strategy, StrategyCheck};

/// The job of one plan kind: what to plan, and with which options.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanJob {
    /// The plan kind.
    pub kind: PlanKind,
    /// The planner's options.
    pub plan: PlanOptions,
    /// Simulated runs of the plan's evidence ([`crate::evidence`]); 0 for none.
    pub evidence_runs: usize,
}

/// A plan that replays exactly, and its strategy file: rounded for the file
/// ([`round_for_file`]) and carrying its simulated evidence when asked for.
#[derive(Debug, Clone)]
pub struct PlannedStrategy {
    /// The plan and what was checked about it.
    pub plan: PartPlan,
    /// The strategy file.
    pub file: StrategyFile,
}

/// Why [`PlanJob::plan`] gives no strategy file.
#[derive(Debug, thiserror::Error)]
pub enum PlanStrategyError {
    /// The planner found no plan ([`PlanError::Unorientable`] inside: no plan exists) or
    /// failed.
    #[error(transparent)]
    Plan(PlanError),
    /// The plan did not replay exactly (a bug).
    #[error(
        "internal error: the plan did not verify ({failures} failing classes, \
         {final_orientations} final orientations)"
    )]
    NotVerified {
        /// Classes of initial orientations that meet a breakpoint.
        failures: usize,
        /// Final orientations the replay found (one is expected).
        final_orientations: usize,
    },
    /// The rounded file does not state a valid plan.
    #[error(transparent)]
    StatedPlan(PlanError),
    /// The start margin leaves no start to plan for: every step of the kind's function is
    /// at most twice as wide (no start lies that far from both its ends).
    #[error(
        "a start margin of {}° leaves no start to plan for: the widest step of the {kind} \
         function is {:.3}° wide, so the margin must be below {:.3}°",
        start_margin.to_degrees(),
        widest.to_degrees(),
        0.5 * widest.to_degrees()
    )]
    StartMargin {
        /// The plan kind's name.
        kind: &'static str,
        /// The start margin asked for (radians).
        start_margin: f64,
        /// The widest step of the kind's function (radians).
        widest: f64,
    },
    /// The simulator's evidence contradicts the plan (a failed run or a simulated travel
    /// above the guaranteed one).
    #[error(
        "the simulated evidence fails ({} of {} runs; largest simulated/guaranteed {})",
        evidence.failures,
        evidence.runs,
        evidence.max_ratio
    )]
    Evidence {
        /// The evidence, with its first failure.
        evidence: Box<Evidence>,
    },
}

impl PlanStrategyError {
    /// Whether this is the normal outcome "no plan exists".
    pub fn is_no_plan(&self) -> bool {
        matches!(
            self,
            PlanStrategyError::Plan(PlanError::Unorientable { .. })
        )
    }
}

impl PlanJob {
    /// A job of `kind` with `plan`'s options and `evidence_runs` simulated runs.
    pub fn new(kind: PlanKind, plan: PlanOptions, evidence_runs: usize) -> Self {
        Self {
            kind,
            plan,
            evidence_runs,
        }
    }

    /// The tag of its files.
    pub fn file_kind(&self) -> FileKind {
        FileKind::Plan(self.kind)
    }

    /// Plans `part` ([`plan_part`]), requires the plan to replay exactly, rounds its
    /// strategy file, and with `evidence_runs > 0` simulates the plan as the file states it
    /// ([`crate::evidence::compute`], seed [`crate::evidence::default_seed`]) and stores the
    /// evidence in the file.
    ///
    /// # Errors
    ///
    /// [`PlanStrategyError::Plan`] from the planner (no plan exists is
    /// [`PlanError::Unorientable`] inside it), [`PlanStrategyError::NotVerified`],
    /// [`PlanStrategyError::StatedPlan`], [`PlanStrategyError::Evidence`] when the evidence
    /// fails.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::job::plans::PlanJob;
    /// use pushplan::plan::PlanKind;
    ///
    /// let part = pushplan::io::load_part_with("parts/square.ron", &Default::default())?;
    /// let job = PlanJob::new(PlanKind::Squeeze, Default::default(), 10);
    /// let planned = job.plan(&part).unwrap();
    /// assert!(planned.plan.report.is_verified());
    /// assert_eq!(planned.file.evidence.as_ref().map(|e| e.runs), Some(10));
    /// # Ok::<(), pushplan::io::PartFileError>(())
    /// ```
    pub fn plan(&self, part: &Part) -> Result<PlannedStrategy, PlanStrategyError> {
        let (kind, opts) = (self.kind, &self.plan);
        // Starts at least the margin from every breakpoint exist only in a step wider than
        // twice the margin. A nearly round part is refused as such by the planner first
        // (its steps are as narrow as its edges).
        let tols = opts
            .part_tolerances
            .unwrap_or_else(|| crate::action::robust::PartTolerances::default_for(part));
        if crate::planners::part::nearly_round_reason(part, kind, &tols).is_none() {
            let widest = kind
                .function(part, &opts.tolerances)
                .steps
                .iter()
                .map(|s| s.to - s.from)
                .fold(0.0, f64::max);
            if 2.0 * opts.start_margin >= widest {
                return Err(PlanStrategyError::StartMargin {
                    kind: kind.name(),
                    start_margin: opts.start_margin,
                    widest,
                });
            }
        }
        let plan = plan_part(part, kind, opts).map_err(PlanStrategyError::Plan)?;
        if !plan.report.is_verified() {
            return Err(PlanStrategyError::NotVerified {
                failures: plan.report.failures.len(),
                final_orientations: plan.report.final_orientations.len(),
            });
        }
        let mut file = round_for_file(plan.strategy_file(part));
        if self.evidence_runs > 0 {
            // From the plan as the file states it, which `pushplan verify` recomputes.
            let stated = file.to_plan().map_err(PlanStrategyError::StatedPlan)?;
            let seed = crate::evidence::default_seed(part, kind);
            let ev =
                crate::evidence::compute(part, &stated, self.evidence_runs, seed, &opts.tolerances);
            if !ev.holds() {
                return Err(PlanStrategyError::Evidence {
                    evidence: Box::new(ev),
                });
            }
            file.evidence = Some(ev);
        }
        Ok(PlannedStrategy { plan, file })
    }

    /// The file's text: `header` as `// ` comments, then the RON ([`to_ron`]).
    ///
    /// # Errors
    ///
    /// [`StrategyFileError`] if RON fails.
    pub fn render(
        &self,
        planned: &PlannedStrategy,
        header: &str,
    ) -> Result<String, StrategyFileError> {
        to_ron(&planned.file, header)
    }

    /// Whether the file text `text` is current for `part`: its header states
    /// `fingerprint`, and it is a strategy file of this kind for the part's name and
    /// geometry hash.
    pub fn is_current(&self, text: &str, fingerprint: &str, part: &Part) -> bool {
        if !states_fingerprint(text, fingerprint) {
            return false;
        }
        match ron::from_str::<StrategyFile>(text) {
            Ok(f) => same_envelope(
                (FileKind::Plan(f.kind), &f.part, &f.geometry_hash),
                self.file_kind(),
                part,
            ),
            Err(_) => false,
        }
    }
}

/// A strategy file replayed on its part: what `pushplan verify PLAN.ron` reports.
#[derive(Debug, Clone)]
pub struct PlanFileCheck {
    /// The strategy file, as read.
    pub file: StrategyFile,
    /// The part file it was replayed on.
    pub part_path: PathBuf,
    /// The replay and every stated field that differs.
    pub check: StrategyCheck,
    /// The file's simulated evidence against the one recomputed from its seed, when the
    /// file has evidence.
    pub evidence: Option<EvidenceCheck>,
}

impl PlanFileCheck {
    /// Whether the file verifies ([`verified`]).
    pub fn is_verified(&self) -> bool {
        verified(&self.check, self.evidence.as_ref())
    }
}

/// Whether a strategy file verifies: the replay orients the part, every stated field is
/// what the part gives, and its evidence, if any, matches the file and holds.
pub fn verified(check: &StrategyCheck, evidence: Option<&EvidenceCheck>) -> bool {
    check.is_verified() && evidence.is_none_or(|e| e.matches() && e.recomputed.holds())
}

/// Reads the strategy file `path`, loads its part (`part`, else
/// [`part_path`](crate::job::part_path::part_path) of the file's part name; DXF with `dxf`),
/// replays it and recomputes every stated field ([`verify_strategy`]) and its simulated
/// evidence ([`crate::evidence::check`]).
///
/// # Errors
///
/// [`VerifyFileError`]: the file unreadable or not a plan, no usable part name, the part
/// unreadable or of another geometry, a replay or evidence that cannot be computed.
///
/// # Examples
///
/// ```
/// use pushplan::job::plans::check_plan_file;
///
/// let path = std::path::Path::new("strategies/rectangle.squeeze.ron");
/// let c = check_plan_file(path, None, &Default::default(), &Default::default()).unwrap();
/// assert!(c.is_verified());
/// assert!(c.part_path.ends_with("parts/rectangle.ron"));
/// ```
pub fn check_plan_file(
    path: &Path,
    part: Option<&Path>,
    dxf: &DxfOptions,
    tol: &Tolerances,
) -> Result<PlanFileCheck, VerifyFileError> {
    let file = crate::strategy::read(path)?;
    let plan = file
        .to_plan()
        .map_err(|error| VerifyFileError::InvalidPlan {
            file: path.to_path_buf(),
            error,
        })?;
    let part_path = find_part(path, &file.part, part)?;
    let part = crate::io::load_part_opts(&part_path, tol, dxf)?;
    let check = match verify_strategy(&file, &part, tol) {
        Ok(c) => c,
        Err(PlanError::GeometryMismatch { planned, found }) => {
            return Err(VerifyFileError::GeometryMismatch {
                file: path.to_path_buf(),
                part: part_path,
                planned,
                found,
            })
        }
        Err(error) => {
            return Err(VerifyFileError::Replay {
                file: path.to_path_buf(),
                error,
            })
        }
    };
    // The simulated evidence, recomputed from the file's seed and runs.
    let evidence =
        match &file.evidence {
            Some(stated) => Some(crate::evidence::check(stated, &part, &plan, tol).map_err(
                |e| VerifyFileError::Evidence {
                    file: path.to_path_buf(),
                    message: e.to_string(),
                },
            )?),
            None => None,
        };
    Ok(PlanFileCheck {
        file,
        part_path,
        check,
        evidence,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::square;

    /// The square's push steps are 90° wide: a 46° margin leaves no start, a 44° one does,
    /// for `plan`, `part` (`job::verdict`) and `batch` alike, since all run this job.
    #[test]
    fn a_start_margin_leaving_no_start_is_refused_by_the_job() {
        let p = square();
        let job = |deg: f64| {
            let opts = PlanOptions {
                start_margin: deg.to_radians(),
                ..PlanOptions::default()
            };
            PlanJob::new(PlanKind::Push, opts, 0)
        };
        match job(46.0).plan(&p) {
            Err(PlanStrategyError::StartMargin { widest, .. }) => {
                assert!((widest.to_degrees() - 90.0).abs() < 1e-6, "{widest}");
            }
            other => panic!("expected a start margin refusal, got {other:?}"),
        }
        let v = crate::job::verdict::verdict(&job(46.0), &p);
        assert_eq!(v.outcome, crate::analysis::PlanOutcome::Error);
        assert!(v.reason.unwrap().contains("leaves no start"));
        assert!(job(44.0).plan(&p).is_ok());
    }

    #[test]
    fn a_square_gets_a_verified_rounded_file_with_its_evidence() {
        let p = square();
        let planned = PlanJob::new(PlanKind::Push, PlanOptions::default(), 5)
            .plan(&p)
            .unwrap();
        assert_eq!(planned.file.kind, PlanKind::Push);
        // Independent of how `plan` built it: the file replays and its distances are
        // recomputed by verification, its numbers are already rounded as files state
        // them, and its evidence is what `verify` recomputes from the stated seed.
        let tol = Tolerances::default();
        assert!(verify_strategy(&planned.file, &p, &tol)
            .unwrap()
            .is_verified());
        let mut unrounded = planned.file.clone();
        unrounded.evidence = None;
        let again = round_for_file(unrounded.clone());
        assert_eq!(again, unrounded, "rounding the file again changed it");
        let ev = planned.file.evidence.as_ref().unwrap();
        assert_eq!(ev.runs, 5);
        let stated = planned.file.to_plan().unwrap();
        assert!(crate::evidence::check(ev, &p, &stated, &tol)
            .unwrap()
            .matches());
        let none = PlanJob::new(PlanKind::Push, PlanOptions::default(), 0)
            .plan(&p)
            .unwrap();
        assert!(none.file.evidence.is_none());
    }

    #[test]
    fn no_plan_is_an_unorientable_plan_error() {
        let opts = PlanOptions {
            final_orientation: Some(0.3),
            unique_modulo_full_turn: true,
            ..PlanOptions::default()
        };
        let e = PlanJob::new(PlanKind::Push, opts, 0)
            .plan(&square())
            .unwrap_err();
        assert!(matches!(
            e,
            PlanStrategyError::Plan(PlanError::Unorientable { .. })
        ));
        assert!(e.is_no_plan());
    }

    #[test]
    fn a_file_is_current_only_with_its_fingerprint_kind_part_and_hash() {
        let p = square();
        let job = PlanJob::new(PlanKind::Squeeze, PlanOptions::default(), 0);
        let planned = job.plan(&p).unwrap();
        let text = job.render(&planned, "h\noptions abc").unwrap();
        assert!(job.is_current(&text, "abc", &p));
        assert!(!job.is_current(&text, "abd", &p));
        let push = PlanJob::new(PlanKind::Push, PlanOptions::default(), 0);
        assert!(!push.is_current(&text, "abc", &p));
        let other = text.replace(&p.geometry_hash(), "0000000000000000");
        assert!(!job.is_current(&other, "abc", &p));
        assert!(!job.is_current("// options abc\nnot ron", "abc", &p));
    }
}
