//! A strategy file checked against its part: the geometry hash, the exact replay of its
//! steps, and what the file states against what the replay gives.

use std::path::{Path, PathBuf};

use super::replay::{verify_plan, VerifyReport};
use crate::error::PlanError;
use crate::geometry::Part;
use crate::plan::StrategyFile;
use crate::tol::{Tolerances, STATED_ANGLE_TOLERANCE_DEG};

/// The outcome of [`verify_strategy`].
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyCheck {
    /// The exact replay of the file's steps on the part.
    pub report: VerifyReport,
    /// Where what the file states disagrees with the replay, a sentence each starting with
    /// the field's name.
    pub mismatches: Vec<String>,
}

impl StrategyCheck {
    /// The replay orients the part and the file states what it gives.
    pub fn is_verified(&self) -> bool {
        self.report.is_verified() && self.mismatches.is_empty()
    }
}

/// Checks strategy file `file` against `part`: its geometry hash, then the exact replay of
/// its steps on the part's step function of the file's kind, then the period and final
/// orientations it states.
///
/// # Errors
///
/// - [`PlanError::GeometryMismatch`] when the file was made for another geometry;
/// - [`PlanError::InvalidPlan`] naming the field when the file is malformed;
/// - [`PlanError::InvalidFunction`] when the part's step function is malformed.
///
/// # Examples
///
/// ```
/// use pushplan::{action::PlanKind, geometry::Part, planners::{part::plan_part, PlanOptions}};
/// use pushplan::verify::verify_strategy;
/// use pushplan::{Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let file = plan_part(&p, PlanKind::Squeeze, &PlanOptions::default()).unwrap().strategy_file(&p);
/// assert!(verify_strategy(&file, &p, &tol).unwrap().is_verified());
/// ```
pub fn verify_strategy(
    file: &StrategyFile,
    part: &Part,
    tol: &Tolerances,
) -> Result<StrategyCheck, PlanError> {
    let hash = part.geometry_hash();
    if hash != file.geometry_hash {
        return Err(PlanError::GeometryMismatch {
            planned: file.geometry_hash.clone(),
            found: hash,
        });
    }
    let plan = file.to_plan()?;
    let f = file.kind.function(part, tol);
    let report = verify_plan(&f, &plan.angles(), tol)?;
    let mismatches = stated_mismatches(file, &report);
    Ok(StrategyCheck { report, mismatches })
}

/// The default part file of a strategy file: `<parent of its folder>/parts/<name>.ron`
/// (the layout of `parts/` beside `strategies/`), from the current directory when `plan`
/// is relative.
pub fn default_part_path(plan: &Path, name: &str) -> PathBuf {
    let abs = if plan.is_absolute() {
        plan.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(plan))
            .unwrap_or_else(|_| plan.to_path_buf())
    };
    let root = abs
        .parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    root.join("parts").join(format!("{name}.ron"))
}

/// Distance of `a` to `b` modulo `p`.
fn dist_mod(a: f64, b: f64, p: f64) -> f64 {
    let d = (a - b).rem_euclid(p);
    d.min(p - d)
}

/// Where the file's stated period or final orientation disagrees with the replay.
fn stated_mismatches(file: &StrategyFile, report: &VerifyReport) -> Vec<String> {
    let mut m = Vec::new();
    let p = report.period.to_degrees();
    if (file.period_deg - p).abs() > STATED_ANGLE_TOLERANCE_DEG {
        m.push(format!(
            "period_deg: the file states {:.6}°, the part's function has {p:.6}°",
            file.period_deg
        ));
    }
    if report.is_verified() {
        let got = report.final_orientations[0].to_degrees();
        if file.final_orientations_deg.is_empty()
            || file
                .final_orientations_deg
                .iter()
                .any(|&t| dist_mod(t, got, p) > STATED_ANGLE_TOLERANCE_DEG)
        {
            m.push(format!(
                "final_orientations_deg: the file states {:?}, the replay ends at {got:.6}° \
                 modulo {p:.3}°",
                file.final_orientations_deg
            ));
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::PlanKind;
    use crate::planners::{part::plan_part, PlanOptions};

    fn rect() -> Part {
        let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
        crate::geometry::polygon::test_part("rect", &v, &Tolerances::default())
    }

    #[test]
    fn a_planned_file_verifies_and_a_tampered_one_does_not() {
        let tol = Tolerances::default();
        let p = rect();
        let pp = plan_part(&p, PlanKind::Push, &PlanOptions::default()).unwrap();
        let file = pp.strategy_file(&p);
        assert!(verify_strategy(&file, &p, &tol).unwrap().is_verified());
        let mut bad = file.clone();
        bad.final_orientations_deg[0] += 10.0;
        let c = verify_strategy(&bad, &p, &tol).unwrap();
        assert!(c.report.is_verified() && !c.is_verified());
        assert!(
            c.mismatches[0].starts_with("final_orientations_deg"),
            "{c:?}"
        );
        let mut bad = file.clone();
        bad.period_deg = 90.0;
        let c = verify_strategy(&bad, &p, &tol).unwrap();
        assert!(c.mismatches[0].starts_with("period_deg"), "{c:?}");
        let mut bad = file;
        bad.geometry_hash = "0".into();
        let e = verify_strategy(&bad, &p, &tol).unwrap_err();
        assert!(matches!(e, PlanError::GeometryMismatch { .. }), "{e}");
    }

    #[test]
    fn default_part_is_beside_the_strategies_folder() {
        let p = default_part_path(Path::new("/a/strategies/x.push.ron"), "x");
        assert_eq!(p, PathBuf::from("/a/parts/x.ron"));
    }
}
