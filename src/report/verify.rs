//! `pushplan verify FILE --json`: the reports of a strategy file's check
//! ([`PlanVerification`]) and of a fence design's ([`DesignVerification`]). The checks are
//! the jobs' ([`crate::job::verify::check_file`]).

use std::path::Path;

use serde::Serialize;

use crate::action::kind::FileKind;
use crate::evidence::{Evidence, EvidenceCheck};
use crate::fences::FenceDesign;
use crate::job::fences::DesignFileCheck;
use crate::job::plans::{verified, PlanFileCheck};
use crate::plan::{PlanKind, StrategyFile};
use crate::verify::fences::DesignMismatch;
use crate::verify::{FieldMismatch, StrategyCheck};

use super::JsonReport;

impl PlanFileCheck {
    /// The `--json` report, for the strategy file `plan` as it was given.
    pub fn report(&self, plan: &Path) -> PlanVerification {
        PlanVerification::new(
            plan,
            &self.part_path,
            &self.file,
            &self.check,
            self.evidence.as_ref(),
        )
    }
}

impl DesignFileCheck {
    /// The `--json` report, for the design file `file` as it was given.
    pub fn report(&self, file: &Path) -> DesignVerification {
        DesignVerification::new(
            file,
            &self.part_path,
            self.design.clone(),
            self.mismatches.clone(),
        )
    }
}

/// What `pushplan verify PLAN.ron --json` prints: the exact replay of a strategy file,
/// every stated field that differs, and its simulated evidence recomputed. Keys sorted
/// ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct PlanVerification {
    /// The strategy file, as given.
    pub plan: String,
    /// The part file it was replayed on.
    pub part: String,
    /// The part's name, as the file states it.
    pub part_name: String,
    /// The plan kind.
    pub kind: PlanKind,
    /// The number of steps.
    pub steps: usize,
    /// Whether the plan orients the part, every stated field is what the part gives and
    /// the evidence (if any) matches and holds.
    pub verified: bool,
    /// Initial orientation classes replayed.
    pub classes_checked: usize,
    /// Initial world orientations at unstable equilibria, degrees.
    pub unstable_equilibria_deg: Vec<f64>,
    /// Distinct final orientations modulo the period, degrees.
    pub final_orientations_deg: Vec<f64>,
    /// The period of the function, degrees.
    pub period_deg: f64,
    /// The smallest distance to a breakpoint after the first step, degrees (`null` for a
    /// one-step plan).
    pub min_margin_deg: Option<f64>,
    /// The classes of initial orientations that meet a breakpoint.
    pub failures: Vec<FailedClass>,
    /// Every stated field that differs from what the part gives.
    pub mismatches: Vec<FieldMismatch>,
    /// The file's simulated evidence against the one recomputed from its seed (`null`:
    /// the file has none).
    pub evidence: Option<EvidenceComparison>,
}

impl JsonReport for PlanVerification {
    const SORTED_KEYS: bool = true;
}

/// A class of initial orientations that meets a breakpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FailedClass {
    /// Its initial world orientations `[from, to]`, degrees.
    pub initial_deg: [f64; 2],
    /// The step (from 0) whose action meets the breakpoint.
    pub step: usize,
}

/// A file's simulated evidence against the one recomputed from its seed and runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvidenceComparison {
    /// What the file states.
    pub stated: Evidence,
    /// What the simulator gives now.
    pub recomputed: Evidence,
    /// Whether the two are the same ([`EvidenceCheck::matches`]).
    pub matches: bool,
    /// Whether the recomputed evidence holds ([`Evidence::holds`]).
    pub holds: bool,
}

impl From<&EvidenceCheck> for EvidenceComparison {
    fn from(e: &EvidenceCheck) -> Self {
        Self {
            stated: e.stated.clone(),
            recomputed: e.recomputed.clone(),
            matches: e.matches(),
            holds: e.recomputed.holds(),
        }
    }
}

impl PlanVerification {
    /// The report of `check` (the replay of `file` on the part of `part_path`) for the
    /// strategy file `plan_path`, with the evidence comparison when the file has evidence.
    pub fn new(
        plan_path: &Path,
        part_path: &Path,
        file: &StrategyFile,
        check: &StrategyCheck,
        evidence: Option<&EvidenceCheck>,
    ) -> Self {
        let deg = |v: &[f64]| v.iter().map(|t| t.to_degrees()).collect::<Vec<_>>();
        let report = &check.report;
        Self {
            plan: plan_path.display().to_string(),
            part: part_path.display().to_string(),
            part_name: file.part.clone(),
            kind: file.kind,
            steps: file.steps.len(),
            verified: verified(check, evidence),
            classes_checked: report.classes_checked,
            unstable_equilibria_deg: deg(&report.unstable_equilibria),
            final_orientations_deg: deg(&report.final_orientations),
            period_deg: report.period.to_degrees(),
            min_margin_deg: report.min_margin.map(f64::to_degrees),
            failures: report
                .failures
                .iter()
                .map(|c| FailedClass {
                    initial_deg: [c.initial.0.to_degrees(), c.initial.1.to_degrees()],
                    step: c.step,
                })
                .collect(),
            mismatches: check.mismatches.clone(),
            evidence: evidence.map(EvidenceComparison::from),
        }
    }
}

/// What `pushplan verify DESIGN.ron --json` prints for a fence design: every stated field
/// that differs from what the part gives (the simulation rerun with its seed). Keys sorted
/// ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct DesignVerification {
    /// The design file, as given.
    pub file: String,
    /// The part file it was checked on.
    pub part: String,
    /// Always `"fences"`.
    pub kind: FileKind,
    /// Whether every stated field is what the part gives.
    pub verified: bool,
    /// The fields that differ.
    pub mismatches: Vec<DesignMismatch>,
    /// The design, as the file states it.
    pub design: FenceDesign,
}

impl JsonReport for DesignVerification {
    const SORTED_KEYS: bool = true;
}

impl DesignVerification {
    /// The report of the design `design` of the file `file`, checked on the part of
    /// `part` with `mismatches` ([`crate::verify::fences::verify_design`]).
    pub fn new(
        file: &Path,
        part: &Path,
        design: FenceDesign,
        mismatches: Vec<DesignMismatch>,
    ) -> Self {
        Self {
            file: file.display().to_string(),
            part: part.display().to_string(),
            kind: FileKind::Fences,
            verified: mismatches.is_empty(),
            mismatches,
            design,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_design_verifies_when_nothing_differs() {
        let design =
            crate::fences::file::read("strategies/square.fences.ron").expect("a design file");
        let r = DesignVerification::new(
            Path::new("d.ron"),
            Path::new("parts/square.ron"),
            design.clone(),
            Vec::new(),
        );
        assert!(r.verified);
        // One differing field and the report says so, listing it.
        let differs = DesignVerification::new(
            Path::new("d.ron"),
            Path::new("parts/square.ron"),
            design,
            vec![crate::verify::fences::DesignMismatch {
                field: "belt_length".into(),
                stated: "1".into(),
                recomputed: "2".into(),
            }],
        );
        assert!(!differs.verified);
        let w: serde_json::Value = serde_json::from_str(&differs.to_json().unwrap()).unwrap();
        assert_eq!(w["verified"], false);
        let v: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        assert_eq!(v["kind"], "fences");
        assert_eq!(v["design"]["part"], "square");
        assert_eq!(v["design"]["kind"], "fences");
        assert!(v["design"]["geometry_hash"].is_string());
    }
}
