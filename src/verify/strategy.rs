//! A strategy file checked against its part: the geometry hash, the exact replay of its
//! steps, and every field it states against what the part gives.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::branches::verify_branching;
use super::error::DistanceError;
use super::recompute::{recompute_steps, Recomputed, ToleranceSet};
use super::replay::{reached_orientations, verify_plan, verify_plan_modulo, VerifyReport};
use crate::action::branches::Branching;
use crate::action::robust::PartTolerances;
use crate::geometry::polygon::Part;
use crate::plan::error::PlanError;
use crate::plan::StrategyFile;
use crate::tol::{
    Tolerances, STATED_ANGLE_TOLERANCE_DEG, STATED_DISTANCE_FLOOR, STATED_DISTANCE_RELATIVE,
    STATED_FRACTION_TOLERANCE,
};

/// A value a strategy file states, or the one verification recomputes for it.
///
/// In JSON: a number, a list of numbers, a count, a flag or a string; `null` for an
/// unbounded distance (`inf`, as in the files' JSON) and for an absent field.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FieldValue {
    /// A number (a distance, or an angle in degrees); `+∞` for an unbounded distance.
    Number(f64),
    /// A list of angles in degrees.
    Angles(Vec<f64>),
    /// A count.
    Count(usize),
    /// A flag.
    Flag(bool),
    /// A name, or why a value could not be recomputed.
    Text(String),
    /// The field is absent.
    Absent,
}

impl std::fmt::Display for FieldValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FieldValue::Number(x) => write!(f, "{x}"),
            FieldValue::Angles(v) => {
                let items: Vec<String> = v.iter().map(f64::to_string).collect();
                write!(f, "[{}]", items.join(", "))
            }
            FieldValue::Count(n) => write!(f, "{n}"),
            FieldValue::Flag(b) => write!(f, "{b}"),
            FieldValue::Text(t) => write!(f, "{t:?}"),
            FieldValue::Absent => f.write_str("absent"),
        }
    }
}

impl From<Option<f64>> for FieldValue {
    fn from(v: Option<f64>) -> Self {
        v.map_or(FieldValue::Absent, FieldValue::Number)
    }
}

/// One field of a strategy file whose stated value is not what verification recomputes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldMismatch {
    /// The field's path as written in the file: `part`, `steps[1].guaranteed_distance`,
    /// `verification.min_margin_deg`, …
    pub field: String,
    /// What the file states.
    pub stated: FieldValue,
    /// What verification recomputes from the part.
    pub recomputed: FieldValue,
}

impl std::fmt::Display for FieldMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: the file states {}, recomputed {}",
            self.field, self.stated, self.recomputed
        )
    }
}

/// The outcome of [`verify_strategy`].
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyCheck {
    /// The exact replay of the file's steps on the part.
    pub report: VerifyReport,
    /// The steps' margins and distances recomputed from the part.
    pub recomputed: Recomputed,
    /// Every field whose stated value disagrees with the recomputed one, in the file's order.
    pub mismatches: Vec<FieldMismatch>,
}

impl StrategyCheck {
    /// The replay orients the part and every field the file states is what the part gives.
    pub fn is_verified(&self) -> bool {
        self.report.is_verified() && self.mismatches.is_empty()
    }
}

/// Checks strategy file `file` against `part`: its geometry hash, then the exact replay of
/// its steps on the part's step function of the file's kind, then every field it states,
/// recomputed from the part without the planners.
///
/// # Checks
///
/// - `part`: the part's name;
/// - `steps[i].margin_deg`: absent for the first step; for a later one, the smallest
///   distance of the normal any class meets it with to a breakpoint;
/// - `steps[i].guaranteed_distance`: the worst direct distance over the orientations
///   entering the step (for the first, over every start at least `start_margin_deg` from a
///   breakpoint), `inf` only when that is unbounded;
/// - `total_guaranteed_distance`: the sum of the recomputed distances;
/// - `start_coverage`: the fraction of starts at least `start_margin_deg` from every
///   breakpoint within the tolerances ([`super::start_coverage`]), within
///   [`STATED_FRACTION_TOLERANCE`];
/// - `final_orientations_deg` (the orientations the replay leaves the part in, one per
///   period of its own function in a turn), `final_normal_deg` (modulo the
///   period) and `period_deg`;
/// - `verification.*`: the replay's evidence ([`VerifyReport::evidence`]).
///
/// # Tolerances
///
/// Angles within [`STATED_ANGLE_TOLERANCE_DEG`]; distances within
/// [`STATED_DISTANCE_RELATIVE`] of the larger one plus [`STATED_DISTANCE_FLOOR`] times the
/// part's circumscribed radius; counts and flags exactly.
///
/// # Errors
///
/// - [`PlanError::GeometryMismatch`] when the file was made for another geometry;
/// - [`PlanError::InvalidPlan`] naming the field when the file is malformed;
/// - [`PlanError::InvalidFunction`] when the part's step function is malformed.
///
/// A distance that cannot be recomputed is a mismatch (its reason as the recomputed
/// value), not an error.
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
/// let mut file = plan_part(&p, PlanKind::Squeeze, &PlanOptions::default()).unwrap().strategy_file(&p);
/// assert!(verify_strategy(&file, &p, &tol).unwrap().is_verified());
/// file.steps[0].guaranteed_distance /= 2.0;
/// let check = verify_strategy(&file, &p, &tol).unwrap();
/// assert_eq!(check.mismatches[0].field, "steps[0].guaranteed_distance");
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
    let angles = plan.angles();
    // Within the stated tolerances, a part with knife edges has set-valued outcomes: every
    // branch is replayed.
    let stated_tols = match (file.cm_tolerance, file.vertex_tolerance) {
        (Some(cm), Some(vertex)) => Some(PartTolerances { cm, vertex }),
        _ => None,
    };
    let branching = match stated_tols {
        Some(t) => {
            Branching::new(part, file.kind, &t, tol).map_err(|e| PlanError::Unorientable {
                reason: e.to_string(),
            })?
        }
        None => None,
    };
    // Every distance is recomputed as a bound over the whole tolerance set the file states;
    // its allowance is how far the breakpoints and normals move within it.
    let set = ToleranceSet::of(file.kind, part, plan.angle_tolerance, stated_tols);
    let allowance = set.allowance;
    let (report, recomputed, symmetry_slack, finals) = match &branching {
        Some(b) => {
            let (report, recomputed) =
                verify_branching(b, part, &angles, plan.start_margin, &set, tol)?;
            // Every branch ends at the replay's orientation modulo the period.
            let p = report.period;
            let finals = report.final_orientations.first().map(|&base| {
                let turns = (std::f64::consts::TAU / p).round() as usize;
                (0..turns).map(|j| base + j as f64 * p).collect()
            });
            (report, recomputed, None, finals)
        }
        None => {
            let f = file.kind.function(part, tol);
            // A part symmetric to within the tolerances is oriented modulo the smaller
            // period, up to the difference between its function's copies.
            let within = match file.symmetry_slack_deg {
                Some(_) => f
                    .near_symmetry(allowance + plan.angle_tolerance)
                    .filter(|(g, _)| (g.period - plan.period).abs() <= tol.angle)
                    .map(|(_, off)| off),
                None => None,
            };
            let report = match within {
                Some(off) => verify_plan_modulo(&f, &angles, tol, plan.period, off)?,
                None => verify_plan(&f, &angles, tol)?,
            };
            let recomputed =
                recompute_steps(file.kind, part, &f, &angles, plan.start_margin, &set, tol);
            // Where the part itself rests: for a plan modulo a smaller period, one
            // orientation per copy of its own function, not the first copy's shifted.
            let finals = Some(reached_orientations(&f, &angles, tol)?);
            (report, recomputed, within, finals)
        }
    };
    let knife_normals: Vec<f64> = branching
        .as_ref()
        .map(|b| b.knife_normals.iter().map(|n| n.to_degrees()).collect())
        .unwrap_or_default();
    let mismatches = Comparison {
        file,
        part,
        report: &report,
        recomputed: &recomputed,
        knife_normals: &knife_normals,
        allowance,
        symmetry_slack: symmetry_slack.map(f64::to_degrees),
        finals: finals.unwrap_or_default(),
        out: Vec::new(),
    }
    .run();
    Ok(StrategyCheck {
        report,
        recomputed,
        mismatches,
    })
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
/// Whether two lists of angles (degrees) hold the same angles modulo `p`, in any order.
fn same_angles(a: &[f64], b: &[f64], p: f64) -> bool {
    let near = |x: f64, v: &[f64]| {
        v.iter()
            .any(|&y| crate::angle::dist_mod(x, y, p) <= STATED_ANGLE_TOLERANCE_DEG)
    };
    a.len() == b.len() && a.iter().all(|&x| near(x, b)) && b.iter().all(|&y| near(y, a))
}

/// A file's stated fields against the replay and the recomputed steps.
struct Comparison<'a> {
    file: &'a StrategyFile,
    part: &'a Part,
    report: &'a VerifyReport,
    recomputed: &'a Recomputed,
    /// The knife edges' normals within the stated tolerances (degrees).
    knife_normals: &'a [f64],
    /// How far the breakpoints and normals move within the stated part tolerances
    /// (radians; `0` when the file states none).
    allowance: f64,
    /// The difference between the copies of the part's function that a plan modulo a
    /// smaller period ignores (degrees), recomputed.
    symmetry_slack: Option<f64>,
    /// The world orientations (radians) the replay leaves the part in over a full turn.
    finals: Vec<f64>,
    out: Vec<FieldMismatch>,
}

impl Comparison<'_> {
    fn push(&mut self, field: impl Into<String>, stated: FieldValue, recomputed: FieldValue) {
        self.out.push(FieldMismatch {
            field: field.into(),
            stated,
            recomputed,
        });
    }

    /// Compares optional angles in degrees (both absent, or within the angle tolerance,
    /// modulo `p` when given).
    fn angle(&mut self, field: String, stated: Option<f64>, got: Option<f64>, p: Option<f64>) {
        let same = match (stated, got) {
            (None, None) => true,
            (Some(a), Some(b)) => match p {
                Some(p) => crate::angle::dist_mod(a, b, p) <= STATED_ANGLE_TOLERANCE_DEG,
                None => (a - b).abs() <= STATED_ANGLE_TOLERANCE_DEG,
            },
            _ => false,
        };
        if !same {
            self.push(field, stated.into(), got.into());
        }
    }

    /// Compares a stated distance with a recomputed one (see [`verify_strategy`]'s
    /// tolerances; `inf` matches only `inf`).
    fn distance(&mut self, field: String, stated: f64, got: &Result<f64, DistanceError>) {
        let floor = STATED_DISTANCE_FLOOR * self.part.radius();
        match got {
            Ok(d) if d.is_infinite() || stated.is_infinite() => {
                if *d != stated {
                    self.push(field, FieldValue::Number(stated), FieldValue::Number(*d));
                }
            }
            Ok(d) => {
                let tol = STATED_DISTANCE_RELATIVE * stated.abs().max(d.abs()) + floor;
                if (stated - d).abs() > tol {
                    self.push(field, FieldValue::Number(stated), FieldValue::Number(*d));
                }
            }
            Err(why) => self.push(
                field,
                FieldValue::Number(stated),
                FieldValue::Text(format!("not computable: {why}")),
            ),
        }
    }

    fn count(&mut self, field: &str, stated: usize, got: usize) {
        if stated != got {
            self.push(field, FieldValue::Count(stated), FieldValue::Count(got));
        }
    }

    fn angles(&mut self, field: &str, stated: &[f64], got: Vec<f64>, p: f64) {
        if !same_angles(stated, &got, p) {
            self.push(
                field,
                FieldValue::Angles(stated.to_vec()),
                FieldValue::Angles(got),
            );
        }
    }

    /// The tolerances the file claims the plan holds for: no hull edge of the part may
    /// change its stability within the CM and vertex tolerances (a knife edge), and every
    /// step after the first must keep the angle tolerance plus the breakpoints' movement
    /// within them ([`crate::action::robust`]).
    fn tolerances(&mut self) {
        let file = self.file;
        let allowance = self.allowance;
        // The knife edges within the tolerances are the plan's branches.
        let knives = self.knife_normals.to_vec();
        self.angles(
            "knife_normals_deg",
            &file.knife_normals_deg.clone(),
            knives,
            360.0,
        );
        // Each action may be off by the angle tolerance on its own: the normal entering a
        // step may be off by twice it, plus the breakpoints' and normals' movement.
        let need = 2.0 * file.angle_tolerance_deg + allowance.to_degrees();
        if let Some(m) = self.report.min_margin.map(f64::to_degrees) {
            if m <= need {
                self.push(
                    "angle_tolerance_deg",
                    FieldValue::Number(file.angle_tolerance_deg),
                    FieldValue::Text(format!(
                        "the smallest margin is {m:.6}°, not above twice the tolerance (two \
                         actions' independent errors) plus the breakpoints' movement within \
                         the part tolerances ({need:.6}°)"
                    )),
                );
            }
        }
    }

    /// Every mismatch, in the order of the file's fields.
    fn run(mut self) -> Vec<FieldMismatch> {
        let (file, report, re) = (self.file, self.report, self.recomputed);
        if file.part != self.part.name() {
            self.push(
                "part",
                FieldValue::Text(file.part.clone()),
                FieldValue::Text(self.part.name().to_string()),
            );
        }
        for (i, (s, r)) in file.steps.iter().zip(&re.steps).enumerate() {
            let margin = r.margin.map(f64::to_degrees);
            self.angle(format!("steps[{i}].margin_deg"), s.margin_deg, margin, None);
            let field = format!("steps[{i}].guaranteed_distance");
            self.distance(field, s.guaranteed_distance, &r.guaranteed_distance);
        }
        let p = report.period.to_degrees();
        if report.is_verified() {
            let finals = self.finals.iter().map(|t| t.to_degrees()).collect();
            self.angles(
                "final_orientations_deg",
                &file.final_orientations_deg,
                finals,
                360.0,
            );
            let normal = re.final_normal.map(f64::to_degrees);
            self.angle(
                "final_normal_deg".into(),
                Some(file.final_normal_deg),
                normal,
                Some(p),
            );
        }
        self.angle("period_deg".into(), Some(file.period_deg), Some(p), None);
        self.angle(
            "symmetry_slack_deg".into(),
            file.symmetry_slack_deg,
            self.symmetry_slack,
            None,
        );
        self.tolerances();
        let total = file.total_guaranteed_distance;
        self.distance(
            "total_guaranteed_distance".into(),
            total,
            &re.total_distance(),
        );
        if (file.start_coverage - re.start_coverage).abs() > STATED_FRACTION_TOLERANCE {
            self.push(
                "start_coverage",
                FieldValue::Number(file.start_coverage),
                FieldValue::Number(re.start_coverage),
            );
        }
        let (stated, got) = (&file.verification, report.evidence());
        if stated.verified != got.verified {
            self.push(
                "verification.verified",
                FieldValue::Flag(stated.verified),
                FieldValue::Flag(got.verified),
            );
        }
        self.count(
            "verification.classes_checked",
            stated.classes_checked,
            got.classes_checked,
        );
        self.count(
            "verification.unstable_equilibria",
            stated.unstable_equilibria,
            got.unstable_equilibria,
        );
        self.angle(
            "verification.min_margin_deg".into(),
            stated.min_margin_deg,
            got.min_margin_deg,
            None,
        );
        self.angles(
            "verification.final_orientations_deg",
            &stated.final_orientations_deg,
            got.final_orientations_deg,
            p,
        );
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::kind::PlanKind;
    use crate::planners::{options::PlanOptions, part::plan_part};
    use crate::testing::rect;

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
        assert_eq!(c.mismatches[0].field, "final_orientations_deg", "{c:?}");
        let mut bad = file.clone();
        bad.period_deg = 90.0;
        let c = verify_strategy(&bad, &p, &tol).unwrap();
        assert_eq!(c.mismatches[0].field, "period_deg", "{c:?}");
        let mut bad = file;
        bad.geometry_hash = "0".into();
        let e = verify_strategy(&bad, &p, &tol).unwrap_err();
        assert!(matches!(e, PlanError::GeometryMismatch { .. }), "{e}");
    }

    /// A distance within the stated tolerance of the recomputed one passes, one just beyond
    /// it does not, and `inf` matches only `inf`.
    #[test]
    fn distances_compare_within_the_stated_relative_tolerance() {
        let tol = Tolerances::default();
        let p = rect();
        let file = plan_part(&p, PlanKind::Squeeze, &PlanOptions::default())
            .unwrap()
            .strategy_file(&p);
        let d = file.steps[0].guaranteed_distance;
        let slack = STATED_DISTANCE_RELATIVE * d;
        let fields = |scale: f64| {
            let mut f = file.clone();
            f.steps[0].guaranteed_distance = d + scale * slack;
            f.total_guaranteed_distance += scale * slack;
            let c = verify_strategy(&f, &p, &tol).unwrap();
            c.mismatches
                .into_iter()
                .map(|m| m.field)
                .collect::<Vec<_>>()
        };
        assert!(fields(0.5).is_empty());
        assert_eq!(
            fields(3.0),
            ["steps[0].guaranteed_distance", "total_guaranteed_distance"]
        );
        let mut f = file.clone();
        f.steps[0].guaranteed_distance = f64::INFINITY;
        let c = verify_strategy(&f, &p, &tol).unwrap();
        let m = &c.mismatches[0];
        assert_eq!(m.field, "steps[0].guaranteed_distance");
        assert_eq!(m.stated, FieldValue::Number(f64::INFINITY));
        assert_eq!(m.recomputed, FieldValue::Number(d));
    }

    #[test]
    fn default_part_is_beside_the_strategies_folder() {
        let p = default_part_path(Path::new("/a/strategies/x.push.ron"), "x");
        assert_eq!(p, PathBuf::from("/a/parts/x.ron"));
    }
}
