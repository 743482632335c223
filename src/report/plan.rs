//! `pushplan plan push|squeeze|push-grasp`: the pipeline from a part to a verified,
//! rounded strategy file with its simulated evidence ([`plan_strategy`]), and the report
//! `--json` prints ([`PlanReport`]).

use serde::Serialize;

use crate::evidence::Evidence;
use crate::geometry::polygon::Part;
use crate::grasp::PlanLimits;
use crate::plan::error::PlanError;
use crate::plan::{PlanKind, StrategyFile};
use crate::planners::options::PlanOptions;
use crate::planners::part::{plan_part, PartPlan};
use crate::strategy::round_for_file;

use super::{finite, JsonReport};

/// A plan that replays exactly, and its strategy file: rounded for the file
/// ([`round_for_file`]) and carrying its simulated evidence when asked for.
#[derive(Debug, Clone)]
pub struct PlannedStrategy {
    /// The plan and what was checked about it.
    pub plan: PartPlan,
    /// The strategy file.
    pub file: StrategyFile,
}

/// Why [`plan_strategy`] gives no strategy file.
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

/// Plans `part` for `kind` ([`plan_part`]), requires the plan to replay exactly, rounds its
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
/// use pushplan::plan::PlanKind;
/// use pushplan::planners::PlanOptions;
/// use pushplan::report::plan::plan_strategy;
///
/// let part = pushplan::io::load_part_with("parts/square.ron", &Default::default())?;
/// let planned = plan_strategy(&part, PlanKind::Squeeze, &PlanOptions::default(), 10).unwrap();
/// assert!(planned.plan.report.is_verified());
/// assert_eq!(planned.file.evidence.as_ref().map(|e| e.runs), Some(10));
/// # Ok::<(), pushplan::io::PartFileError>(())
/// ```
pub fn plan_strategy(
    part: &Part,
    kind: PlanKind,
    opts: &PlanOptions,
    evidence_runs: usize,
) -> Result<PlannedStrategy, PlanStrategyError> {
    let plan = plan_part(part, kind, opts).map_err(PlanStrategyError::Plan)?;
    if !plan.report.is_verified() {
        return Err(PlanStrategyError::NotVerified {
            failures: plan.report.failures.len(),
            final_orientations: plan.report.final_orientations.len(),
        });
    }
    let mut file = round_for_file(plan.strategy_file(part));
    if evidence_runs > 0 {
        // From the plan as the file states it, which `pushplan verify` recomputes.
        let stated = file.to_plan().map_err(PlanStrategyError::StatedPlan)?;
        let seed = crate::evidence::default_seed(part, kind);
        let ev = crate::evidence::compute(part, &stated, evidence_runs, seed, &opts.tolerances);
        if !ev.holds() {
            return Err(PlanStrategyError::Evidence {
                evidence: Box::new(ev),
            });
        }
        file.evidence = Some(ev);
    }
    Ok(PlannedStrategy { plan, file })
}

/// What `pushplan plan KIND --json` prints: the strategy file's fields, and the closure
/// limits of a push-grasp plan when `--opening` is given. Keys sorted
/// ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// The strategy file, as written (every field of it, at the top level).
    #[serde(flatten)]
    pub file: StrategyFile,
    /// The push-grasp plan's closure limits for the opening asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closure_limits: Option<ClosureLimits>,
}

impl JsonReport for PlanReport {
    const SORTED_KEYS: bool = true;
}

/// The fastest closure of a push-grasp plan's jaws that keeps every orientation entering a
/// step flush before the other jaw touches ([`crate::grasp::plan_closure_limits`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosureLimits {
    /// The jaws' opening at first contact, in the part's units.
    pub opening: f64,
    /// The plan's closure ratio limit (dimensionless; `null`: unbounded).
    pub critical_closure: Option<f64>,
    /// The hinge grasp's largest convergence angle for it, degrees (`null`: none).
    pub critical_convergence_deg: Option<f64>,
    /// Each step's limit.
    pub steps: Vec<StepClosureLimit>,
}

/// One step's closure limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepClosureLimit {
    /// The step's number, from 1.
    pub step: usize,
    /// Its closure ratio limit (dimensionless; `null`: unbounded, every entering
    /// orientation is flush).
    pub critical_closure: Option<f64>,
    /// The guaranteed normal push of the worst entering orientation, in the part's units
    /// (`null`: none, or unbounded).
    pub worst_guaranteed_distance: Option<f64>,
    /// The widest pose the worst entering orientation passes through, in the part's
    /// units.
    pub worst_swept_width: Option<f64>,
}

impl From<&PlanLimits> for ClosureLimits {
    fn from(l: &PlanLimits) -> Self {
        Self {
            opening: l.opening,
            critical_closure: finite(l.critical_closure),
            critical_convergence_deg: l.critical_convergence.map(f64::to_degrees),
            steps: l
                .steps
                .iter()
                .map(|s| StepClosureLimit {
                    step: s.index + 1,
                    critical_closure: finite(s.critical_closure),
                    worst_guaranteed_distance: s.worst.and_then(|v| finite(v.guaranteed_distance)),
                    worst_swept_width: s.worst.map(|v| v.swept_width),
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tol::Tolerances;

    fn square() -> Part {
        let v = [(0.0, 0.0), (30.0, 0.0), (30.0, 30.0), (0.0, 30.0)];
        crate::geometry::polygon::test_part("square", &v, &Tolerances::default())
    }

    #[test]
    fn a_square_gets_a_verified_rounded_file_with_its_evidence() {
        let p = square();
        let planned = plan_strategy(&p, PlanKind::Push, &PlanOptions::default(), 5).unwrap();
        assert_eq!(planned.file.kind, PlanKind::Push);
        assert_eq!(planned.file, {
            let mut f = round_for_file(planned.plan.strategy_file(&p));
            f.evidence = planned.file.evidence.clone();
            f
        });
        let ev = planned.file.evidence.as_ref().unwrap();
        assert_eq!(ev.runs, 5);
        assert!(ev.holds());
        let none = plan_strategy(&p, PlanKind::Push, &PlanOptions::default(), 0).unwrap();
        assert!(none.file.evidence.is_none());
    }

    #[test]
    fn no_plan_is_an_unorientable_plan_error() {
        let opts = PlanOptions {
            final_orientation: Some(0.3),
            unique_modulo_full_turn: true,
            ..PlanOptions::default()
        };
        let e = plan_strategy(&square(), PlanKind::Push, &opts, 0).unwrap_err();
        assert!(matches!(
            e,
            PlanStrategyError::Plan(PlanError::Unorientable { .. })
        ));
    }

    #[test]
    fn the_report_adds_the_closure_limits_to_the_file() {
        let p = square();
        let planned = plan_strategy(&p, PlanKind::PushGrasp, &PlanOptions::default(), 0).unwrap();
        let limits =
            crate::grasp::plan_closure_limits(&p, &planned.plan.plan, 50.0, &Tolerances::default())
                .unwrap();
        let report = PlanReport {
            file: planned.file.clone(),
            closure_limits: Some(ClosureLimits::from(&limits)),
        };
        let v: serde_json::Value = serde_json::from_str(&report.to_json().unwrap()).unwrap();
        assert_eq!(v["kind"], "push_grasp");
        assert_eq!(v["closure_limits"]["opening"], 50.0);
        assert_eq!(
            v["closure_limits"]["steps"].as_array().unwrap().len(),
            planned.file.steps.len()
        );
        let without = PlanReport {
            file: planned.file,
            closure_limits: None,
        };
        assert!(!without.to_json().unwrap().contains("closure_limits"));
    }
}
