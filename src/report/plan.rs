//! `pushplan plan push|squeeze|push-grasp --json`: the report it prints ([`PlanReport`]).
//! The pipeline from a part to a verified, rounded strategy file with its simulated
//! evidence is the plan kinds' job ([`crate::job::plans::PlanJob::plan`]).

use serde::Serialize;

use crate::grasp::PlanLimits;
use crate::plan::StrategyFile;
use crate::verify::{CoverageChoice, FirstStep};

use super::{finite, JsonReport};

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
    /// With `--coverage`: the margin it picked and what that costs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coverage_request: Option<CoverageRequest>,
}

/// The start margin `--coverage P` picked ([`crate::verify::choose_start_margin`]), and the
/// first step there and at the default margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageRequest {
    /// The fraction of starts asked for.
    pub wanted: f64,
    /// The first step at the margin picked (the plan's `start_margin_deg`).
    pub chosen: FirstStepReport,
    /// The first step at the default start margin.
    pub default: FirstStepReport,
}

/// One first step: its start margin, the fraction of starts it covers and its guaranteed
/// distance ([`crate::verify::FirstStep`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstStepReport {
    /// The start margin, degrees.
    pub start_margin_deg: f64,
    /// The fraction of starts covered (a lower bound over the tolerances).
    pub start_coverage: f64,
    /// The first step's guaranteed distance over those starts, in the part's units
    /// (`null`: unbounded, or not computable).
    pub guaranteed_distance: Option<f64>,
}

impl From<&FirstStep> for FirstStepReport {
    fn from(f: &FirstStep) -> Self {
        FirstStepReport {
            start_margin_deg: f.start_margin.to_degrees(),
            start_coverage: f.coverage,
            guaranteed_distance: f.guaranteed_distance.clone().ok().and_then(finite),
        }
    }
}

impl From<&CoverageChoice> for CoverageRequest {
    fn from(c: &CoverageChoice) -> Self {
        CoverageRequest {
            wanted: c.wanted,
            chosen: (&c.chosen).into(),
            default: (&c.default).into(),
        }
    }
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
    use crate::job::plans::PlanJob;
    use crate::plan::PlanKind;
    use crate::testing::square;
    use crate::tol::Tolerances;

    #[test]
    fn the_report_adds_the_closure_limits_to_the_file() {
        let p = square();
        let planned = PlanJob::new(PlanKind::PushGrasp, Default::default(), 0)
            .plan(&p)
            .unwrap();
        let limits =
            crate::grasp::plan_closure_limits(&p, &planned.plan.plan, 50.0, &Tolerances::default())
                .unwrap();
        let report = PlanReport {
            file: planned.file.clone(),
            closure_limits: Some(ClosureLimits::from(&limits)),
            coverage_request: None,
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
            coverage_request: None,
        };
        let json = without.to_json().unwrap();
        assert!(!json.contains("closure_limits") && !json.contains("coverage_request"));
    }
}
