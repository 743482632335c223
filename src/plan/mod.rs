//! Plan types: push and squeeze plans (radians, in memory) and the strategy files written
//! to disk (degrees, RON or JSON).
//!
//! # Conventions
//!
//! World orientation `θ` is the CCW rotation of the part frame. An action at world angle
//! `φ` moves a fence along world direction `φ` (push) or closes parallel jaws along `φ`
//! (squeeze). The part-frame direction of the outward normal facing the fence (or one jaw)
//! is `ψ = φ + π − θ`; a step function maps `ψ` to the stable normal `r`, and the part ends
//! at `θ' = φ + π − r`. Orientations are identified modulo the period of the function.
//!
//! A [`Plan`] holds world action angles. Only differences between consecutive angles
//! matter to the mechanics; the first angle fixes the world frame of the final orientation.

use serde::{Deserialize, Serialize};

use crate::plan::error::PlanError;

pub mod error;
pub mod evidence;

pub use crate::action::kind::PlanKind;

/// One action of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanStep {
    /// World action angle `φ` in radians, in `[0, 2π)`.
    pub angle: f64,
    /// Smallest distance (radians) from any orientation entering this step to a breakpoint
    /// of the function: the angle (or the part's geometry) may err by less than this and the
    /// step still acts the same. `None` for the first step, which acts alike at every angle.
    pub margin: Option<f64>,
    /// Guaranteed push (or squeeze) distance of this step, for the worst orientation that
    /// enters it, in the part's length units (from the distance callback).
    pub guaranteed_distance: f64,
}

/// A sensorless plan: after its steps a part in any initial orientation ends in one
/// orientation, modulo `period`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Push or squeeze.
    pub kind: PlanKind,
    /// The actions, in order.
    pub steps: Vec<PlanStep>,
    /// The final world orientation(s) `θ` in `[0, 2π)`, sorted: one per period in a turn,
    /// each one the part rests in (for a plan modulo a smaller period than its own
    /// function's, [`Plan::symmetry_slack`], one per copy of that function: they agree
    /// modulo `period` only to within the slack).
    pub final_orientations: Vec<f64>,
    /// The part-frame outward normal facing the last fence (or jaw) at the end, in
    /// `[0, period)`.
    pub final_normal: f64,
    /// The period of the function (radians): orientations are known modulo this.
    pub period: f64,
    /// The first step's guaranteed distance covers the initial orientations at least this
    /// far (radians) from an unstable equilibrium (see
    /// [`crate::planners::options::PlanOptions::start_margin`]).
    pub start_margin: f64,
    /// The fraction of start orientations (over a full turn) the first step's distance
    /// covers, those at least [`Plan::start_margin`] from every unstable equilibrium: a
    /// lower bound over the part tolerances ([`crate::verify::start_coverage`]).
    pub start_coverage: f64,
    /// Every action after the first keeps every orientation entering it farther than this
    /// (radians) from a breakpoint (see [`crate::planners::options::PlanOptions::angle_tolerance`]).
    pub angle_tolerance: f64,
    /// The part tolerances the plan holds for (set by
    /// [`crate::planners::part::plan_part`]; `None` for a bare step function).
    pub part_tolerances: Option<crate::action::robust::PartTolerances>,
    /// The part-frame normals (radians, `[0, 2π)`) of the knife edges the plan branches at:
    /// a step that turns the part onto one may leave it there or past it, and every branch
    /// is planned (see [`crate::action::branches`]). Empty for a plan without branches.
    pub knife_normals: Vec<f64>,
    /// For a part symmetric only to within its tolerances: the largest difference (radians)
    /// between the copies of its function that the plan ignores, orienting the part modulo
    /// [`Plan::period`], a fraction of its own function's period (see
    /// [`crate::action::symmetric`]). `None` otherwise.
    pub symmetry_slack: Option<f64>,
}

impl Plan {
    /// The world action angles `φ` of the steps.
    pub fn angles(&self) -> Vec<f64> {
        self.steps.iter().map(|s| s.angle).collect()
    }

    /// The sum of the steps' guaranteed distances.
    pub fn total_distance(&self) -> f64 {
        self.steps.iter().map(|s| s.guaranteed_distance).sum()
    }

    /// The smallest margin of the steps after the first (`None` for a one-step plan).
    pub fn min_margin(&self) -> Option<f64> {
        self.steps
            .iter()
            .filter_map(|s| s.margin)
            .min_by(|a, b| a.total_cmp(b))
    }
}

/// Evidence that a plan was replayed over every initial orientation class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationEvidence {
    /// Whether every class reached the same orientation modulo the period.
    pub verified: bool,
    /// Initial orientation classes replayed (open intervals between breakpoints).
    pub classes_checked: usize,
    /// Initial orientations at breakpoints (unstable equilibria), reported and not replayed.
    pub unstable_equilibria: usize,
    /// Smallest distance (degrees) of any replayed orientation to a breakpoint, after the
    /// first step; absent for one-step plans.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(serialize_with = "ser_some", deserialize_with = "de_some")]
    pub min_margin_deg: Option<f64>,
    /// The distinct final orientations modulo the period, in degrees (one when verified).
    pub final_orientations_deg: Vec<f64>,
}

/// One step of a strategy file. Its angle is written under the key of its kind
/// (`push_angle_deg`, `squeeze_angle_deg`: [`PlanKind::angle_key`]), which must be the
/// file's kind.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyStep {
    /// The kind whose angle key the step carries.
    pub kind: PlanKind,
    /// World action angle in degrees.
    pub angle_deg: f64,
    /// Margin to the nearest breakpoint in degrees; absent for the first step.
    pub margin_deg: Option<f64>,
    /// Guaranteed distance of the step, in the part's units; `inf` in RON (`null` in JSON)
    /// when no finite distance is guaranteed (see [`crate::action::distance`]).
    pub guaranteed_distance: f64,
}

impl Serialize for StrategyStep {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let n = 2 + usize::from(self.margin_deg.is_some());
        let mut st = s.serialize_struct("StrategyStep", n)?;
        st.serialize_field(self.kind.angle_key(), &self.angle_deg)?;
        if let Some(m) = self.margin_deg {
            st.serialize_field("margin_deg", &m)?;
        }
        st.serialize_field("guaranteed_distance", &self.guaranteed_distance)?;
        st.end()
    }
}

impl<'de> Deserialize<'de> for StrategyStep {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct StepVisitor;
        impl<'de> serde::de::Visitor<'de> for StepVisitor {
            type Value = StrategyStep;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a strategy step (an angle key, margin_deg, guaranteed_distance)")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<StrategyStep, A::Error> {
                use serde::de::Error;
                let mut angle: Option<(PlanKind, f64)> = None;
                let mut margin: Option<f64> = None;
                let mut distance: Option<f64> = None;
                while let Some(key) = map.next_key::<String>()? {
                    if let Some(kind) = PlanKind::from_angle_key(&key) {
                        if let Some((other, _)) = angle {
                            return Err(A::Error::custom(format!(
                                "two angle keys: `{}` and `{key}`",
                                other.angle_key()
                            )));
                        }
                        angle = Some((kind, map.next_value()?));
                    } else if key == "margin_deg" {
                        if margin.is_some() {
                            return Err(A::Error::duplicate_field("margin_deg"));
                        }
                        margin = Some(map.next_value()?);
                    } else if key == "guaranteed_distance" {
                        if distance.is_some() {
                            return Err(A::Error::duplicate_field("guaranteed_distance"));
                        }
                        distance = Some(map.next_value()?);
                    } else {
                        return Err(A::Error::custom(format!(
                            "unknown field `{key}`, expected an angle key ({}) or one of {}",
                            angle_keys(),
                            STEP_FIELDS.join(", ")
                        )));
                    }
                }
                let Some((kind, angle_deg)) = angle else {
                    return Err(A::Error::custom(format!(
                        "missing the angle key (one of {})",
                        angle_keys()
                    )));
                };
                let guaranteed_distance =
                    distance.ok_or_else(|| A::Error::missing_field("guaranteed_distance"))?;
                Ok(StrategyStep {
                    kind,
                    angle_deg,
                    margin_deg: margin,
                    guaranteed_distance,
                })
            }
        }
        d.deserialize_struct("StrategyStep", STEP_FIELDS, StepVisitor)
    }
}

/// The keys of a strategy step besides its kind's angle key.
const STEP_FIELDS: &[&str] = &["margin_deg", "guaranteed_distance"];

/// Every kind's angle key, for messages.
fn angle_keys() -> String {
    PlanKind::ALL.map(PlanKind::angle_key).join(", ")
}

/// A strategy file (RON under `strategies/`, or JSON with `--json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategyFile {
    /// The part's name.
    pub part: String,
    /// A hash of the part's geometry, filled by the caller; verification refuses a plan
    /// whose hash differs from the part's.
    pub geometry_hash: String,
    /// Push or squeeze.
    pub kind: PlanKind,
    /// The steps, in order.
    pub steps: Vec<StrategyStep>,
    /// The final world orientations in degrees, one per period in a turn.
    pub final_orientations_deg: Vec<f64>,
    /// The part-frame normal facing the last fence or jaw, in degrees.
    pub final_normal_deg: f64,
    /// The period of the function in degrees.
    pub period_deg: f64,
    /// The sum of the steps' guaranteed distances.
    pub total_guaranteed_distance: f64,
    /// The first step's guaranteed distance covers every initial orientation at least this
    /// many degrees from an unstable equilibrium (a part balanced there may take arbitrarily
    /// long to leave it).
    pub start_margin_deg: f64,
    /// The fraction of start orientations (over a full turn) at least `start_margin_deg`
    /// from every unstable equilibrium, the starts the first step's distance covers: a lower
    /// bound over every part within `cm_tolerance` and `vertex_tolerance`
    /// ([`crate::verify::start_coverage`]), in `[0, 1]`.
    pub start_coverage: f64,
    /// Every step after the first keeps every orientation entering it farther than this many
    /// degrees from a breakpoint: the fence or jaw angle may err by this much.
    pub angle_tolerance_deg: f64,
    /// The plan holds for every part whose CM lies within this distance of the file's (in
    /// the part's units); absent for a plan of a bare step function.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(serialize_with = "ser_some", deserialize_with = "de_some")]
    pub cm_tolerance: Option<f64>,
    /// The plan holds for every part whose vertices lie within this distance of the file's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(serialize_with = "ser_some", deserialize_with = "de_some")]
    pub vertex_tolerance: Option<f64>,
    /// The part-frame normals (degrees) of the knife edges the plan branches at: a step
    /// that turns the part onto one may leave it there or past it, and the plan orients
    /// every branch ([`crate::action::branches`]). Absent when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knife_normals_deg: Vec<f64>,
    /// For a part symmetric only to within the tolerances: the largest difference (degrees)
    /// between the copies of its function that the plan ignores; the part is oriented modulo
    /// `period_deg`, a fraction of its own function's period. Absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(serialize_with = "ser_some", deserialize_with = "de_some")]
    pub symmetry_slack_deg: Option<f64>,
    /// Verification evidence.
    pub verification: VerificationEvidence,
    /// Monte-Carlo evidence from the quasi-static simulator ([`crate::evidence`]). Always
    /// in the file: `evidence: None` in a file written without it (`--evidence 0`), so
    /// that a file whose evidence was cut out is refused, not read as one without.
    #[serde(serialize_with = "ser_inner", deserialize_with = "de_evidence")]
    pub evidence: Option<evidence::Evidence>,
}

impl StrategyFile {
    /// Builds the file content of `plan` for part `part` with geometry hash `geometry_hash`.
    pub fn from_plan(
        part: impl Into<String>,
        geometry_hash: impl Into<String>,
        plan: &Plan,
        verification: VerificationEvidence,
    ) -> Self {
        let steps = plan
            .steps
            .iter()
            .map(|s| StrategyStep {
                kind: plan.kind,
                angle_deg: s.angle.to_degrees(),
                margin_deg: s.margin.map(f64::to_degrees),
                guaranteed_distance: s.guaranteed_distance,
            })
            .collect();
        StrategyFile {
            part: part.into(),
            geometry_hash: geometry_hash.into(),
            kind: plan.kind,
            steps,
            final_orientations_deg: plan
                .final_orientations
                .iter()
                .map(|t| t.to_degrees())
                .collect(),
            final_normal_deg: plan.final_normal.to_degrees(),
            period_deg: plan.period.to_degrees(),
            total_guaranteed_distance: plan.total_distance(),
            start_margin_deg: plan.start_margin.to_degrees(),
            start_coverage: plan.start_coverage,
            angle_tolerance_deg: plan.angle_tolerance.to_degrees(),
            cm_tolerance: plan.part_tolerances.map(|t| t.cm),
            vertex_tolerance: plan.part_tolerances.map(|t| t.vertex),
            knife_normals_deg: plan.knife_normals.iter().map(|n| n.to_degrees()).collect(),
            symmetry_slack_deg: plan.symmetry_slack.map(f64::to_degrees),
            verification,
            evidence: None,
        }
    }

    /// Converts back to a [`Plan`] in radians, checking the fields.
    ///
    /// # Errors
    ///
    /// [`PlanError::InvalidPlan`] naming the field when a step lacks the angle key of the
    /// file's kind or has the other kind's key, when a number is not finite, a distance or
    /// margin is negative, the period does not divide 360° or there are no steps.
    pub fn to_plan(&self) -> Result<Plan, PlanError> {
        let bad = |field: String, reason: &str| PlanError::InvalidPlan {
            field,
            reason: reason.to_string(),
        };
        if self.steps.is_empty() {
            return Err(bad("steps".into(), "a plan needs at least one step"));
        }
        let k = 360.0 / self.period_deg;
        if !self.period_deg.is_finite() || self.period_deg <= 0.0 || (k - k.round()).abs() > 1e-6 {
            return Err(bad("period_deg".into(), "must divide 360"));
        }
        let mut steps = Vec::with_capacity(self.steps.len());
        for (i, s) in self.steps.iter().enumerate() {
            let key = self.kind.angle_key();
            let field = |name: &str| format!("steps[{i}].{name}");
            if s.kind != self.kind {
                return Err(bad(
                    field(key),
                    &format!(
                        "missing: the step has `{}`, the angle key of another plan kind",
                        s.kind.angle_key()
                    ),
                ));
            }
            let angle = s.angle_deg;
            if !angle.is_finite() {
                return Err(bad(field(key), "must be finite"));
            }
            // `inf`: no finite distance is guaranteed for this step.
            if s.guaranteed_distance.is_nan() || s.guaranteed_distance < 0.0 {
                return Err(bad(field("guaranteed_distance"), "must be >= 0 (or inf)"));
            }
            if let Some(m) = s.margin_deg {
                if !(m.is_finite() && m >= 0.0) {
                    return Err(bad(field("margin_deg"), "must be finite and >= 0"));
                }
            }
            steps.push(PlanStep {
                angle: crate::angle::normalize(angle.to_radians()),
                margin: s.margin_deg.map(f64::to_radians),
                guaranteed_distance: s.guaranteed_distance,
            });
        }
        if self.final_orientations_deg.iter().any(|t| !t.is_finite()) {
            return Err(bad("final_orientations_deg".into(), "must be finite"));
        }
        if !self.final_normal_deg.is_finite() {
            return Err(bad("final_normal_deg".into(), "must be finite"));
        }
        if !(self.angle_tolerance_deg.is_finite() && self.angle_tolerance_deg >= 0.0) {
            return Err(bad(
                "angle_tolerance_deg".into(),
                "must be finite and not negative",
            ));
        }
        for (field, v) in [
            ("cm_tolerance", self.cm_tolerance),
            ("vertex_tolerance", self.vertex_tolerance),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(field.into(), "must be finite and not negative"));
                }
            }
        }
        if !(self.start_margin_deg.is_finite() && self.start_margin_deg >= 0.0) {
            return Err(bad(
                "start_margin_deg".into(),
                "must be finite and not negative",
            ));
        }
        if !(0.0..=1.0).contains(&self.start_coverage) {
            return Err(bad(
                "start_coverage".into(),
                "must be a fraction between 0 and 1",
            ));
        }
        Ok(Plan {
            kind: self.kind,
            steps,
            final_orientations: self
                .final_orientations_deg
                .iter()
                .map(|t| crate::angle::normalize(t.to_radians()))
                .collect(),
            final_normal: self.final_normal_deg.to_radians(),
            period: self.period_deg.to_radians(),
            start_margin: self.start_margin_deg.to_radians(),
            start_coverage: self.start_coverage,
            angle_tolerance: self.angle_tolerance_deg.to_radians(),
            part_tolerances: match (self.cm_tolerance, self.vertex_tolerance) {
                (Some(cm), Some(vertex)) => {
                    Some(crate::action::robust::PartTolerances { cm, vertex })
                }
                _ => None,
            },
            knife_normals: self
                .knife_normals_deg
                .iter()
                .map(|n| crate::angle::normalize(n.to_radians()))
                .collect(),
            symmetry_slack: self.symmetry_slack_deg.map(f64::to_radians),
        })
    }
}

fn ser_some<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => s.serialize_f64(*x),
        None => s.serialize_none(),
    }
}

fn ser_inner<T: Serialize, S: serde::Serializer>(v: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => x.serialize(s),
        None => s.serialize_none(),
    }
}

/// The evidence field: `None`, or the evidence's own struct (no `Some(…)` around it).
fn de_evidence<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<evidence::Evidence>, D::Error> {
    struct V;
    impl<'de> serde::de::Visitor<'de> for V {
        type Value = Option<evidence::Evidence>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("the evidence `(runs: …, …)`, or `None` for a plan without evidence")
        }
        fn visit_none<E: serde::de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        // JSON's `null`.
        fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            evidence::Evidence::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                .map(Some)
        }
    }
    d.deserialize_any(V)
}

fn de_some<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64::deserialize(d).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sample() -> StrategyFile {
        let plan = Plan {
            kind: PlanKind::Squeeze,
            steps: vec![
                PlanStep {
                    angle: 0.0,
                    margin: None,
                    guaranteed_distance: 1.5,
                },
                PlanStep {
                    angle: PI / 4.0,
                    margin: Some(0.1),
                    guaranteed_distance: 0.5,
                },
            ],
            final_orientations: vec![0.5, 0.5 + PI],
            final_normal: 0.25,
            period: PI,
            start_margin: 0.0,
            start_coverage: 1.0,
            angle_tolerance: 0.01,
            part_tolerances: None,
            knife_normals: Vec::new(),
            symmetry_slack: None,
        };
        let ev = VerificationEvidence {
            verified: true,
            classes_checked: 4,
            unstable_equilibria: 4,
            min_margin_deg: Some(5.0),
            final_orientations_deg: vec![28.6],
        };
        StrategyFile::from_plan("rect", "abc", &plan, ev)
    }

    #[test]
    fn strategy_round_trips_through_ron_and_json_with_kind_specific_keys() {
        let f = sample();
        let text = ron::ser::to_string_pretty(&f, ron::ser::PrettyConfig::default()).unwrap();
        assert!(text.contains("squeeze_angle_deg: 45.0"), "{text}");
        assert!(!text.contains("push_angle_deg"));
        assert!(!text.contains("Some("), "{text}");
        let back: StrategyFile = ron::from_str(&text).unwrap();
        assert_eq!(back, f);
        let json = serde_json::to_value(&f).unwrap();
        assert_eq!(json["kind"], "squeeze");
        assert_eq!(json["steps"][1]["squeeze_angle_deg"], 45.0);
        assert_eq!(json["steps"][0]["guaranteed_distance"], 1.5);
        assert_eq!(json["period_deg"], 180.0);
        let back: StrategyFile = serde_json::from_value(json).unwrap();
        assert_eq!(back, f);
        let plan = back.to_plan().unwrap();
        assert!((plan.steps[1].angle - PI / 4.0).abs() < 1e-12);
        assert_eq!(plan.steps[0].margin, None);
    }

    #[test]
    fn to_plan_names_the_bad_field() {
        let mut f = sample();
        f.steps[1].kind = PlanKind::Push;
        let e = f.to_plan().unwrap_err();
        assert!(e.to_string().contains("steps[1].squeeze_angle_deg"), "{e}");
        let mut f = sample();
        f.steps[0].guaranteed_distance = f64::NAN;
        let e = f.to_plan().unwrap_err();
        assert!(
            e.to_string().contains("steps[0].guaranteed_distance"),
            "{e}"
        );
        let mut f = sample();
        f.period_deg = 70.0;
        assert!(f.to_plan().unwrap_err().to_string().contains("period_deg"));
    }
}
