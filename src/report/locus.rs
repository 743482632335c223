//! `pushplan locus`: the report of the COR locus of a pushed disk, its closed forms, its
//! boundary and the sampled CORs ([`LocusReport`]).

use serde::Serialize;

use crate::math::Vec2;
use crate::mechanics::locus::{LocusBoundary, LocusShape, PushGeometry, SlowestRotation};
use crate::mechanics::sample::SampleStats;
use crate::tol::Tolerances;

use super::{finite, JsonReport};

/// What `pushplan locus --json` prints. Lengths are in the disk's units, in the CM frame
/// with the pusher moving along +x. Keys sorted ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocusReport {
    /// The disk's radius `a`.
    pub radius: f64,
    /// The contact point `[x, y]`.
    pub contact: [f64; 2],
    /// The pushed edge's angle from the line of pushing, degrees.
    pub edge_angle_deg: f64,
    /// The sense of rotation (`"cw"`, `"ccw"` or `"none"` for a translation).
    pub rotation: String,
    /// `α⃗·c`, the contact's offset along the edge.
    pub alpha_dot_c: f64,
    /// The locus's shape (`"tip_branch"`, `"tip_branch_and_rim"`, `"rim_only"`; `null`
    /// for a translation).
    pub shape: Option<&'static str>,
    /// `r_min` (equation 31); `null`: at infinity.
    pub r_min: Option<f64>,
    /// `r_tip = a²/(α⃗·c)`.
    pub r_tip: Option<f64>,
    /// The tip's polar angle, degrees.
    pub tip_angle_deg: Option<f64>,
    /// The radius of curvature at the tip.
    pub tip_radius_of_curvature: Option<f64>,
    /// The same by the paper's equation 42.
    pub tip_radius_of_curvature_eq42: Option<f64>,
    /// The radius of curvature at `r_min` (equation 34).
    pub min_radius_of_curvature: Option<f64>,
    /// Where the locus crosses the disk's rim, polar angles in degrees (equation 32).
    pub disk_crossing_angles_deg: Option<[f64; 2]>,
    /// The farthest boundary point's distance from the CM.
    pub boundary_max_distance: Option<f64>,
    /// The slowest rotation over the locus.
    pub slowest_rotation: Option<SlowestRotationReport>,
    /// The boundary's points `[x, y]` (`null` for a translation).
    pub boundary: Option<Vec<[f64; 2]>>,
    /// The sampled CORs of random support tripods, with `--samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<LocusSamples>,
}

impl JsonReport for LocusReport {
    const SORTED_KEYS: bool = true;
}

/// The slowest rotation of a locus.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlowestRotationReport {
    /// The COR `[x, y]` with the largest lever arm.
    pub cor: [f64; 2],
    /// Its lever arm.
    pub lever_arm: f64,
    /// The rotation per unit push there, radians per length.
    pub rate_rad_per_unit_push: f64,
}

/// The CORs of random support tripods, checked against the boundary.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum LocusSamples {
    /// The part rotates: the sampled CORs.
    Tripods(TripodSamples),
    /// The part translates: no COR to sample.
    Translation(TranslationSamples),
}

/// Sampled CORs of a rotating part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TripodSamples {
    /// Always `"tripod"`.
    pub kind: &'static str,
    /// The seed of the supports.
    pub seed: u64,
    /// CORs computed.
    pub count: usize,
    /// CORs outside the boundary beyond the tolerance.
    pub outside: usize,
    /// That tolerance, a length.
    pub outside_tolerance: f64,
    /// The largest radial excess over the boundary (negative when all are inside).
    pub max_radial_excess: Option<f64>,
    /// The farthest sampled COR's distance from the CM.
    pub max_distance: f64,
    /// The farthest sampled COR `[x, y]`.
    pub farthest: [f64; 2],
    /// The largest lever arm over the samples.
    pub max_lever_arm: Option<f64>,
    /// CORs that fell exactly on a support point.
    pub at_support_point: usize,
}

/// The samples of a translating part: none computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TranslationSamples {
    /// Always `"tripod"`.
    pub kind: &'static str,
    /// The seed of the supports.
    pub seed: u64,
    /// Always 0.
    pub count: usize,
    /// The supports asked for, each a translation.
    pub translations: usize,
    /// Always 0.
    pub outside: usize,
    /// Always `null`.
    pub max_distance: Option<f64>,
}

impl LocusSamples {
    /// The samples of `stats`, drawn with `seed`.
    pub fn tripods(seed: u64, st: &SampleStats) -> Self {
        Self::Tripods(TripodSamples {
            kind: "tripod",
            seed,
            count: st.count,
            outside: st.outside,
            outside_tolerance: st.tolerance,
            max_radial_excess: finite(st.max_excess),
            max_distance: st.max_distance,
            farthest: pt(st.farthest),
            max_lever_arm: finite(st.max_lever_arm),
            at_support_point: st.at_support_point,
        })
    }

    /// The `samples` supports asked for of a translating part, with `seed`.
    pub fn translation(seed: u64, samples: usize) -> Self {
        Self::Translation(TranslationSamples {
            kind: "tripod",
            seed,
            count: 0,
            translations: samples,
            outside: 0,
            max_distance: None,
        })
    }
}

fn pt(p: Vec2) -> [f64; 2] {
    [p.x, p.y]
}

impl LocusReport {
    /// The report of the locus of `g` (a disk of `radius` pushed at `contact` by an edge at
    /// `edge_angle_deg`), with its `boundary` and `slowest` rotation when it rotates; no
    /// samples (set [`Self::samples`]).
    pub fn new(
        g: &PushGeometry,
        (radius, contact, edge_angle_deg): (f64, Vec2, f64),
        boundary: Option<&LocusBoundary>,
        slowest: Option<&SlowestRotation>,
        tol: &Tolerances,
    ) -> Self {
        let deg = |x: Option<f64>| x.map(f64::to_degrees);
        Self {
            radius,
            contact: pt(contact),
            edge_angle_deg,
            rotation: g.rotation(tol).as_str().to_string(),
            alpha_dot_c: g.alpha_dot_c(),
            shape: g.shape(tol).map(|s| match s {
                LocusShape::TipBranch => "tip_branch",
                LocusShape::TipBranchAndRim => "tip_branch_and_rim",
                LocusShape::RimOnly => "rim_only",
            }),
            r_min: g.r_min(tol).and_then(finite),
            r_tip: g.r_tip(tol).and_then(finite),
            tip_angle_deg: deg(g.tip_angle(tol)).and_then(finite),
            tip_radius_of_curvature: g.tip_radius_of_curvature(tol).and_then(finite),
            tip_radius_of_curvature_eq42: g.tip_radius_of_curvature_eq42(tol).and_then(finite),
            min_radius_of_curvature: g.min_radius_of_curvature(tol).and_then(finite),
            disk_crossing_angles_deg: g
                .disk_crossing_angles(tol)
                .map(|[p, q]| [p.to_degrees(), q.to_degrees()]),
            boundary_max_distance: boundary.map(|b| b.max_distance()).and_then(finite),
            slowest_rotation: slowest.map(|s| SlowestRotationReport {
                cor: pt(s.cor),
                lever_arm: s.lever_arm,
                rate_rad_per_unit_push: s.rate,
            }),
            boundary: boundary.map(|b| b.points().iter().map(|p| pt(*p)).collect()),
            samples: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_centred_contact_translates_with_no_locus() {
        let tol = Tolerances::default();
        let c = Vec2::new(0.0, 0.0);
        let g = PushGeometry::new(1.0, c, std::f64::consts::FRAC_PI_2).unwrap();
        let mut r = LocusReport::new(&g, (1.0, c, 90.0), None, None, &tol);
        r.samples = Some(LocusSamples::translation(3, 20));
        let v: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        assert!(v["boundary"].is_null());
        assert!(v["r_min"].is_null());
        assert_eq!(v["samples"]["translations"], 20);
        assert!(v["samples"]["max_distance"].is_null());
    }

    #[test]
    fn an_offset_contact_rotates_and_has_a_boundary() {
        let tol = Tolerances::default();
        let c = Vec2::new(0.0, -0.5);
        let g = PushGeometry::new(1.0, c, std::f64::consts::FRAC_PI_2).unwrap();
        let b = g.boundary(16, &tol).unwrap();
        let s = b.slowest_rotation().unwrap();
        let r = LocusReport::new(&g, (1.0, c, 90.0), Some(&b), Some(&s), &tol);
        assert_eq!(r.boundary.as_ref().map(Vec::len), Some(b.points().len()));
        assert!(r.r_min.is_some());
        assert!(!r.to_json().unwrap().contains("\"samples\""));
    }
}
