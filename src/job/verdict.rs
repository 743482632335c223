//! What `pushplan plan KIND` gives for a part with its default options, for every plan
//! kind: the verdicts `pushplan part` states ([`crate::analysis::PlanVerdict`]), from the
//! same job as `plan` ([`PlanJob::plan`]: the planner, the exact replay, the rounded file
//! and its simulated evidence), so that the two never disagree.

use crate::analysis::{PlanOutcome, PlanVerdict};
use crate::geometry::polygon::Part;
use crate::job::plans::PlanJob;
use crate::plan::error::PlanError;
use crate::plan::PlanKind;
use crate::planners::options::PlanOptions;

/// The job `pushplan plan KIND` runs with no flags: the default planner options (the
/// part's default tolerances, a 1° start margin, a 0.5° angle tolerance) and the default
/// number of simulated runs.
pub fn default_job(kind: PlanKind) -> PlanJob {
    PlanJob::new(kind, PlanOptions::default(), crate::evidence::DEFAULT_RUNS)
}

/// The verdict of `job` for `part`: planned (its steps, total distance, final orientations
/// and knife normals), no plan (the planner's reason, as `plan` prints it after "no plan
/// exists: "), or an error (its message).
pub fn verdict(job: &PlanJob, part: &Part) -> PlanVerdict {
    let mut v = PlanVerdict {
        kind: job.kind.name().to_string(),
        outcome: PlanOutcome::Planned,
        steps: None,
        total_guaranteed_distance: None,
        final_orientations_deg: Vec::new(),
        knife_normals_deg: Vec::new(),
        reason: None,
    };
    match job.plan(part) {
        Ok(planned) => {
            let f = planned.file;
            v.steps = Some(f.steps.len());
            v.total_guaranteed_distance = Some(f.total_guaranteed_distance);
            v.final_orientations_deg = f.final_orientations_deg;
            v.knife_normals_deg = f.knife_normals_deg;
        }
        Err(crate::job::plans::PlanStrategyError::Plan(PlanError::Unorientable { reason })) => {
            v.outcome = PlanOutcome::NoPlan;
            v.reason = Some(reason);
        }
        Err(e) => {
            v.outcome = PlanOutcome::Error;
            v.reason = Some(e.to_string());
        }
    }
    v
}

/// [`verdict`] of [`default_job`] for every plan kind ([`PlanKind::ALL`]), in order.
///
/// # Examples
///
/// ```
/// use pushplan::analysis::PlanOutcome;
/// use pushplan::job::verdict::plan_verdicts;
///
/// let part = pushplan::io::load_part("parts/l-bracket.ron").unwrap();
/// let v = plan_verdicts(&part);
/// // A knife edge: the push plan branches there, a push-grasp cannot.
/// assert_eq!((v[0].kind.as_str(), v[0].outcome), ("push", PlanOutcome::Planned));
/// assert_eq!(v[0].knife_normals_deg, [0.0]);
/// assert_eq!((v[2].kind.as_str(), v[2].outcome), ("push-grasp", PlanOutcome::NoPlan));
/// ```
pub fn plan_verdicts(part: &Part) -> Vec<PlanVerdict> {
    PlanKind::ALL
        .iter()
        .map(|&kind| verdict(&default_job(kind), part))
        .collect()
}
