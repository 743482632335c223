//! `pushplan align`: the report of a part (or the paper's disk) aligning against a fence,
//! the guaranteed advance and the simulated advances ([`AlignReport`]).

use std::path::Path;

use serde::Serialize;

use crate::angle;
use crate::geometry::Part;
use crate::mechanics::align::{AdvanceBound, Alignment};
use crate::mechanics::align_stats::AdvanceStats;

use super::{finite, JsonReport};

/// What `pushplan align --json` prints: a part against a fence, or the paper's disk
/// (`mode` tells which). Keys sorted ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "mode", rename_all = "lowercase")]
pub enum AlignReport {
    /// A part file's part (`"mode": "part"`).
    Part(PartAlignment),
    /// The paper's disk geometry (`"mode": "disk"`).
    Disk(DiskAlignment),
}

impl JsonReport for AlignReport {
    const SORTED_KEYS: bool = true;
}

/// A part aligning against a straight frictionless fence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartAlignment {
    /// The part's name.
    pub part: String,
    /// The part file.
    pub file: String,
    /// The part's length unit.
    pub units: String,
    /// The part's circumscribed radius about its CM, in its units.
    pub radius: f64,
    /// The part's initial world orientation, degrees.
    pub orientation_deg: f64,
    /// The fence's world direction of motion, degrees.
    pub push_angle_deg: f64,
    /// The fence face's angle from its line of motion, degrees.
    pub fence_angle_deg: f64,
    /// The part-frame outward normal facing the fence at first contact, degrees.
    pub psi_start_deg: f64,
    /// The stable edge's normal the part ends on, degrees in `[0, 360)`.
    pub psi_final_deg: f64,
    /// The push function's value at the start, degrees (`null` at a breakpoint).
    pub push_function_psi_deg: Option<f64>,
    /// The sense of rotation (`"ccw"`, `"cw"` or `"none"`).
    pub sense: String,
    /// The signed rotation, degrees.
    pub rotation_deg: f64,
    /// The part's world orientation when aligned, degrees.
    pub final_orientation_deg: f64,
    /// The part vertex touching the fence first.
    pub first_contact_vertex: Option<usize>,
    /// The contact vertices in turn, with the normals over which each touches.
    pub contacts: Vec<AlignContact>,
    /// The hull edge the part ends flush on.
    pub stable_edge: StableEdge,
    /// The guaranteed fence advance.
    pub bound: BoundReport,
    /// The simulated advances.
    pub simulated: SimulatedAdvances,
}

/// One contact vertex of an alignment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AlignContact {
    /// The part vertex.
    pub vertex: usize,
    /// The same vertex's index on the hull.
    pub hull_vertex: usize,
    /// The normal facing the fence when it starts to touch, degrees (part frame).
    pub psi_from_deg: f64,
    /// The normal when it stops, degrees (part frame).
    pub psi_to_deg: f64,
}

/// The hull edge an alignment ends flush on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StableEdge {
    /// Its index on the hull.
    pub hull_edge: usize,
    /// Its end vertices, as part vertex indices.
    pub vertices: [usize; 2],
}

/// The guaranteed fence advance, in the part's units (`null` where not finite or not
/// applicable).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundReport {
    /// The exact bound (equation 3 with the disk's COR locus).
    pub exact: Option<f64>,
    /// A bound on its numerical error.
    pub error: Option<f64>,
    /// The paper's equation 45 (one contact vertex throughout).
    pub paper_eq45: Option<f64>,
    /// Equation 45 with the curvature correction of equation 48.
    pub paper_eq45_48: Option<f64>,
}

impl From<&AdvanceBound> for BoundReport {
    fn from(b: &AdvanceBound) -> Self {
        Self {
            exact: finite(b.exact),
            error: finite(b.error),
            paper_eq45: b.paper_eq45.and_then(finite),
            paper_eq45_48: b.paper_eq45_48.and_then(finite),
        }
    }
}

/// The statistics of the simulated advances with random supports, in the part's units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulatedAdvances {
    /// Simulations that succeeded.
    pub count: usize,
    /// Simulations that failed.
    pub failed: usize,
    /// The first failure's message.
    pub first_error: Option<String>,
    /// The largest advance.
    pub max: Option<f64>,
    /// The smallest advance.
    pub min: Option<f64>,
    /// The mean advance.
    pub mean: Option<f64>,
    /// The largest advance over the exact bound (dimensionless).
    pub max_over_bound: Option<f64>,
    /// Advances above the bound.
    pub exceeding_bound: usize,
    /// The seed of the supports.
    pub seed: u64,
    /// The largest simulation step, degrees.
    pub step_deg: f64,
}

impl From<&AdvanceStats> for SimulatedAdvances {
    fn from(s: &AdvanceStats) -> Self {
        Self {
            count: s.count,
            failed: s.failed,
            first_error: s.first_error.clone(),
            max: s.max.and_then(finite),
            min: s.min.and_then(finite),
            mean: s.mean.and_then(finite),
            max_over_bound: s.max_over_bound.and_then(finite),
            exceeding_bound: s.exceeding_bound,
            seed: s.seed,
            step_deg: s.step.to_degrees(),
        }
    }
}

/// The flags of a part alignment, in degrees as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignRequest {
    /// The part's initial world orientation.
    pub orientation_deg: f64,
    /// The fence's world direction of motion.
    pub push_angle_deg: f64,
    /// The fence face's angle from its line of motion.
    pub fence_angle_deg: f64,
}

impl PartAlignment {
    /// The report of `al`, the alignment of `part` (read from `file`) asked for by `req`:
    /// `final_theta` the world orientation reached (radians), `push_result` the push
    /// function at the start (radians), `stats` the simulated advances.
    pub fn new(
        part: &Part,
        file: &Path,
        req: &AlignRequest,
        al: &Alignment,
        final_theta: f64,
        push_result: Option<f64>,
        stats: &AdvanceStats,
    ) -> Self {
        let m = part.hull().len();
        let idx = part.hull_indices();
        Self {
            part: part.name().to_string(),
            file: file.display().to_string(),
            units: part.units().to_string(),
            radius: part.radius(),
            orientation_deg: req.orientation_deg,
            push_angle_deg: req.push_angle_deg,
            fence_angle_deg: req.fence_angle_deg,
            psi_start_deg: al.psi_start.to_degrees(),
            psi_final_deg: angle::normalize(al.psi_final).to_degrees(),
            push_function_psi_deg: push_result.map(f64::to_degrees).and_then(finite),
            sense: al.sense.as_str().to_string(),
            rotation_deg: al.rotation.to_degrees(),
            final_orientation_deg: final_theta.to_degrees(),
            first_contact_vertex: al.contacts.first().map(|c| c.vertex),
            contacts: al
                .contacts
                .iter()
                .map(|c| AlignContact {
                    vertex: c.vertex,
                    hull_vertex: c.hull_vertex,
                    psi_from_deg: c.psi_from.to_degrees(),
                    psi_to_deg: c.psi_to.to_degrees(),
                })
                .collect(),
            stable_edge: StableEdge {
                hull_edge: al.stable_edge,
                vertices: [idx[al.stable_edge], idx[(al.stable_edge + 1) % m]],
            },
            bound: BoundReport::from(&al.bound),
            simulated: SimulatedAdvances::from(stats),
        }
    }
}

/// The paper's disk (section 6) against a fence: a clockwise rotation of the contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiskAlignment {
    /// The disk's radius `a` about the CM.
    pub radius: f64,
    /// The contact corner's distance `c` from the CM.
    pub contact_distance: f64,
    /// The fence face's angle `α` from the line of motion, degrees.
    pub edge_angle_deg: f64,
    /// The start angle `β` of the CM seen from the contact, degrees.
    pub from_deg: f64,
    /// The end angle `β`, degrees.
    pub to_deg: f64,
    /// Always `"cw"`.
    pub sense: &'static str,
    /// The signed rotation, degrees: `-(to − from)`.
    pub rotation_deg: f64,
    /// Always `null`: a disk has no final orientation.
    pub final_orientation_deg: Option<f64>,
    /// The guaranteed fence advance.
    pub bound: BoundReport,
    /// The simulated advances.
    pub simulated: SimulatedAdvances,
}

impl DiskAlignment {
    /// The report of the disk of radius `a` touched at distance `c` by a fence face at
    /// `edge_angle_deg`, turning `β` from `from_deg` to `to_deg`, with its bound and
    /// simulated advances.
    pub fn new(
        a: f64,
        c: f64,
        edge_angle_deg: f64,
        (from_deg, to_deg): (f64, f64),
        bound: &AdvanceBound,
        stats: &AdvanceStats,
    ) -> Self {
        Self {
            radius: a,
            contact_distance: c,
            edge_angle_deg,
            from_deg,
            to_deg,
            sense: "cw",
            rotation_deg: -(to_deg - from_deg),
            final_orientation_deg: None,
            bound: BoundReport::from(bound),
            simulated: SimulatedAdvances::from(stats),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bound() -> AdvanceBound {
        AdvanceBound {
            exact: 2.0,
            error: 1e-12,
            paper_eq45: Some(f64::INFINITY),
            paper_eq45_48: None,
        }
    }

    #[test]
    fn a_disk_report_is_tagged_and_keeps_a_null_final_orientation() {
        let stats = AdvanceStats::from_simulations(Vec::new(), 2.0, 0.01, 7);
        let r = AlignReport::Disk(DiskAlignment::new(
            1.0,
            0.5,
            90.0,
            (10.0, 60.0),
            &bound(),
            &stats,
        ));
        let v: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        assert_eq!(v["mode"], "disk");
        assert_eq!(v["rotation_deg"], -50.0);
        assert!(v["final_orientation_deg"].is_null());
        assert!(v.as_object().unwrap().contains_key("final_orientation_deg"));
        assert_eq!(v["bound"]["exact"], 2.0);
        assert!(v["bound"]["paper_eq45"].is_null());
        assert_eq!(v["simulated"]["seed"], 7);
        assert!(v["simulated"]["max"].is_null());
    }
}
