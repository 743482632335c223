//! `pushplan grasp`: the report of a closing gripper on a part — the guaranteed ranges,
//! and the verdicts for one orientation and for a range of them ([`GraspReport`]).

use serde::Serialize;

use crate::action::robust::PartTolerances;
use crate::geometry::polygon::Part;
use crate::grasp::{
    measure, Doubt, GuaranteedRange, RangeEnd, Requirement, Verdict, JAW_DIRECTION,
};

use super::{finite, JsonReport};

/// What `pushplan grasp --json` prints: angles in degrees, lengths in the part's units,
/// `null` for an unbounded critical closure or available push. Keys in field order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspReport {
    /// The part's name.
    pub part: String,
    /// The part's length unit.
    pub units: String,
    /// The jaws' opening at first contact.
    pub opening: f64,
    /// How the jaws close.
    pub closure: ClosureReport,
    /// The angle between the pushing jaw's motion and its face, degrees.
    pub slant_deg: f64,
    /// The jaw angle error the ranges hold for, degrees.
    pub angle_tolerance_deg: f64,
    /// The CM tolerance they hold for.
    pub cm_tolerance: f64,
    /// The vertex tolerance they hold for.
    pub vertex_tolerance: f64,
    /// The world direction the pushing jaw advances along, degrees.
    pub jaw_direction_deg: f64,
    /// The guaranteed ranges `[from, to]` of initial world orientations, degrees.
    pub guaranteed_ranges_deg: Vec<[f64; 2]>,
    /// The same ranges, with what each aligns to and what ends it.
    pub ranges: Vec<RangeReport>,
    /// The ranges' total measure, degrees.
    pub guaranteed_measure_deg: f64,
    /// The hinge grasp's largest convergence angle for the orientation or range asked for,
    /// degrees (`null`: none, or nothing asked).
    pub critical_convergence_deg: Option<f64>,
    /// The verdict for `--orientation`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verdict: Option<VerdictReport>,
    /// The requirement of `--range`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<RequirementReport>,
}

impl JsonReport for GraspReport {
    const SORTED_KEYS: bool = false;
}

/// How the jaws close: the model asked for and its closure ratio.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosureReport {
    /// `"convergence_deg"`, `"speed_ratio"` or `"closure"`: the flag given.
    pub model: &'static str,
    /// Its value (degrees for a convergence, else dimensionless).
    pub value: f64,
    /// The closure ratio `κ` (dimensionless).
    pub kappa: f64,
}

/// One guaranteed range of initial world orientations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RangeReport {
    /// Its smallest orientation, degrees.
    pub from_deg: f64,
    /// Its largest, degrees (above 360 when it wraps).
    pub to_deg: f64,
    /// The world orientation the part ends in, degrees.
    pub aligned_deg: f64,
    /// The stable edge's part-frame outward normal, degrees.
    pub stable_normal_deg: f64,
    /// What ends the range at `from`.
    pub from_end: RangeEnd,
    /// What ends it at `to`.
    pub to_end: RangeEnd,
}

impl From<&GuaranteedRange> for RangeReport {
    fn from(r: &GuaranteedRange) -> Self {
        Self {
            from_deg: r.from.to_degrees(),
            to_deg: r.to.to_degrees(),
            aligned_deg: r.aligned.to_degrees(),
            stable_normal_deg: r.stable_normal.to_degrees(),
            from_end: r.from_end,
            to_end: r.to_end,
        }
    }
}

/// What happens to one initial orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerdictReport {
    /// The initial world orientation, degrees.
    pub orientation_deg: f64,
    /// Whether the part is guaranteed aligned before the other jaw touches.
    pub guaranteed: bool,
    /// The guaranteed normal push of the pushing jaw (`null`: unbounded).
    pub guaranteed_distance: Option<f64>,
    /// The same along the jaw's motion: the normal push over sin(slant).
    pub advance_along_motion: Option<f64>,
    /// How far the pushing jaw may advance before the other can touch (`null`: unbounded).
    pub available_push: Option<f64>,
    /// The fastest closure ratio that still guarantees it (`null`: unbounded).
    pub critical_closure: Option<f64>,
    /// The hinge grasp's convergence angle for it, degrees (`null`: none).
    pub critical_convergence_deg: Option<f64>,
    /// The width at first contact.
    pub start_width: f64,
    /// The largest width over the poses the part passes through.
    pub swept_width: f64,
    /// The world orientation after the push, degrees (`null` at an unstable equilibrium).
    pub final_orientation_deg: Option<f64>,
    /// Why it is not guaranteed, when the reason is not the closure.
    pub doubt: Option<Doubt>,
}

impl VerdictReport {
    /// The report of `v` for a jaw moving at `slant` (radians) to its face.
    pub fn new(v: &Verdict, slant: f64) -> Self {
        Self {
            orientation_deg: v.theta.to_degrees(),
            guaranteed: v.guaranteed,
            guaranteed_distance: finite(v.guaranteed_distance),
            advance_along_motion: finite(v.guaranteed_distance / slant.sin()),
            available_push: finite(v.available_push),
            critical_closure: finite(v.critical_closure),
            critical_convergence_deg: v.critical_convergence.map(f64::to_degrees),
            start_width: v.start_width,
            swept_width: v.swept_width,
            final_orientation_deg: v.theta_final.map(f64::to_degrees),
            doubt: v.doubt,
        }
    }
}

/// The fastest closure and smallest opening that guarantee a range of orientations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementReport {
    /// The range's start, degrees, as asked.
    pub from_deg: f64,
    /// Its end, degrees, as asked.
    pub to_deg: f64,
    /// Whether the range is guaranteed with the opening and closure given.
    pub guaranteed: bool,
    /// The fastest closure ratio for the opening (`null`: unbounded).
    pub critical_closure: Option<f64>,
    /// The hinge grasp's largest convergence angle for it, degrees.
    pub critical_convergence_deg: Option<f64>,
    /// The smallest opening for the closure (`null`: none).
    pub min_opening: Option<f64>,
    /// Why no closure guarantees it, when none does.
    pub reason: Option<String>,
    /// The verdicts at the (widened) range's two ends.
    pub ends: [VerdictReport; 2],
}

impl RequirementReport {
    /// The report of `r`, the requirement of the range `(from_deg, to_deg)` asked for, for
    /// a jaw moving at `slant` (radians) to its face.
    pub fn new(r: &Requirement, (from_deg, to_deg): (f64, f64), slant: f64) -> Self {
        Self {
            from_deg,
            to_deg,
            guaranteed: r.guaranteed,
            critical_closure: finite(r.critical_closure),
            critical_convergence_deg: r.critical_convergence.map(f64::to_degrees),
            min_opening: finite(r.min_opening),
            reason: r.reason.clone(),
            ends: [
                VerdictReport::new(&r.ends[0], slant),
                VerdictReport::new(&r.ends[1], slant),
            ],
        }
    }
}

/// The request a grasp report answers, as given on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspRequest {
    /// The jaws' opening at first contact, in the part's units.
    pub opening: f64,
    /// The closure model and its ratio.
    pub closure: (&'static str, f64, f64),
    /// The slant, degrees.
    pub slant_deg: f64,
    /// The jaw angle tolerance, degrees.
    pub angle_tolerance_deg: f64,
    /// The part tolerances.
    pub part_tolerances: PartTolerances,
    /// `--range FROM,TO`, degrees.
    pub range_deg: Option<(f64, f64)>,
}

impl GraspReport {
    /// The report of the (eroded) guaranteed `ranges`, the `verdict` and the `requirement`
    /// asked for by `req`, for `part`.
    pub fn new(
        part: &Part,
        req: &GraspRequest,
        ranges: &[GuaranteedRange],
        verdict: Option<&Verdict>,
        requirement: Option<&Requirement>,
    ) -> Self {
        let slant = req.slant_deg.to_radians();
        let (model, value, kappa) = req.closure;
        let critical_convergence = verdict
            .map(|v| v.critical_convergence)
            .or_else(|| requirement.map(|r| r.critical_convergence))
            .flatten();
        Self {
            part: part.name().to_string(),
            units: part.units().to_string(),
            opening: req.opening,
            closure: ClosureReport {
                model,
                value,
                kappa,
            },
            slant_deg: req.slant_deg,
            angle_tolerance_deg: req.angle_tolerance_deg,
            cm_tolerance: req.part_tolerances.cm,
            vertex_tolerance: req.part_tolerances.vertex,
            jaw_direction_deg: JAW_DIRECTION.to_degrees(),
            guaranteed_ranges_deg: ranges
                .iter()
                .map(|r| [r.from.to_degrees(), r.to.to_degrees()])
                .collect(),
            ranges: ranges.iter().map(RangeReport::from).collect(),
            guaranteed_measure_deg: measure(ranges).to_degrees(),
            critical_convergence_deg: critical_convergence.map(f64::to_degrees),
            verdict: verdict.map(|v| VerdictReport::new(v, slant)),
            range: requirement
                .zip(req.range_deg)
                .map(|(r, range)| RequirementReport::new(r, range, slant)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::GraspModel;
    use crate::tol::Tolerances;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_report_lists_every_range_and_leaves_out_what_was_not_asked() {
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
        let p = crate::geometry::polygon::test_part("r", &v, &tol);
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let ranges = m.ranges(80.0, 1.0);
        let req = GraspRequest {
            opening: 80.0,
            closure: ("closure", 1.0, 1.0),
            slant_deg: 90.0,
            angle_tolerance_deg: 0.0,
            part_tolerances: PartTolerances {
                cm: 0.0,
                vertex: 0.0,
            },
            range_deg: None,
        };
        let r = GraspReport::new(&p, &req, &ranges, None, None);
        assert_eq!(r.ranges.len(), ranges.len());
        assert_eq!(r.jaw_direction_deg, 90.0);
        let json = r.to_json().unwrap();
        assert!(json.starts_with("{\n  \"part\": \"r\",\n  \"units\""));
        assert!(!json.contains("\"verdict\"") && !json.contains("\"range\""));
        let verdict = m.verdict(0.0, 80.0, 1.0);
        let with = GraspReport::new(&p, &req, &ranges, Some(&verdict), None);
        assert_eq!(with.verdict.map(|v| v.guaranteed), Some(verdict.guaranteed));
    }
}
