//! `pushplan align`: the report of a part (or the paper's disk) aligning against a fence,
//! the guaranteed advance and the simulated advances ([`AlignReport`]), and its picture
//! ([`part_picture`], [`disk_picture`]).

use std::path::Path;

use serde::Serialize;

use std::f64::consts::FRAC_PI_2;

use crate::angle;
use crate::geometry::polygon::Part;
use crate::math::{rotate, Vec2};
use crate::mechanics::align::{disk_bound_trace, AdvanceBound, Alignment};
use crate::mechanics::align_stats::AdvanceStats;
use crate::mechanics::distance::DiskFence;
use crate::mechanics::locus::PushGeometry;
use crate::render::align::AlignPicture;
use crate::tol::Tolerances;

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

/// The paper's disk geometry as asked for, angles in degrees as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskRequest {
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
}

impl DiskAlignment {
    /// The report of the disk `req` with its bound and simulated advances.
    pub fn new(req: &DiskRequest, bound: &AdvanceBound, stats: &AdvanceStats) -> Self {
        Self {
            radius: req.radius,
            contact_distance: req.contact_distance,
            edge_angle_deg: req.edge_angle_deg,
            from_deg: req.from_deg,
            to_deg: req.to_deg,
            sense: "cw",
            rotation_deg: -(req.to_deg - req.from_deg),
            final_orientation_deg: None,
            bound: BoundReport::from(bound),
            simulated: SimulatedAdvances::from(stats),
        }
    }
}

/// The COR loci (boundaries of 128 points) of a disk of radius `a` pushed at each of
/// `contacts` by a face at `alpha`, leaving out the contacts where the disk translates.
fn loci(a: f64, contacts: &[Vec2], alpha: f64, tol: &Tolerances) -> Vec<Vec<Vec2>> {
    contacts
        .iter()
        .filter_map(|c| {
            let g = PushGeometry::new(a, *c, alpha).ok()?;
            g.lever(tol)?;
            Some(g.boundary(128, tol).ok()?.points().to_vec())
        })
        .collect()
}

/// The picture of `al`, the alignment of `part` met with normal `psi` by a face at `alpha`
/// (radians): the part at first contact and aligned (in the paper's frame, the fence moving
/// along +x), the loci of the contacts at seven points of the rotation, the exact bound's
/// trace and the simulated `curves`.
pub fn part_picture(
    part: &Part,
    al: &Alignment,
    psi: f64,
    alpha: f64,
    curves: Vec<Vec<(f64, f64)>>,
) -> AlignPicture {
    let tol = Tolerances::default();
    let th0 = alpha + FRAC_PI_2 - psi;
    let hull = part.hull();
    let outline = |t: f64| hull.iter().map(|v| rotate(*v, t)).collect::<Vec<_>>();
    // Contacts (paper frame, about the CM) at a few points of the rotation.
    let mut cs = Vec::new();
    let total = al.rotation;
    for j in 0..=6 {
        let r = total * j as f64 / 6.0;
        let mut done = 0.0;
        let mut v = al.contacts.first().map(|c| c.hull_vertex);
        for c in &al.contacts {
            let len = (c.psi_to - c.psi_from).abs();
            v = Some(c.hull_vertex);
            if done + len >= r.abs() {
                break;
            }
            done += len;
        }
        if let Some(v) = v {
            cs.push(rotate(hull[v], th0 + r));
        }
    }
    AlignPicture {
        title: format!(
            "{}: fence alignment, face at {:.1}° to the motion (+x), rotation {:.2}°, exact bound {:.4} {}",
            part.name(),
            alpha.to_degrees(),
            al.rotation.to_degrees(),
            al.bound.exact,
            part.units()
        ),
        start_outline: outline(th0),
        end_outline: outline(th0 + al.rotation),
        start_contact: cs.first().copied().unwrap_or_else(Vec2::zeros),
        alpha,
        loci: loci(part.radius(), &cs, alpha, &tol),
        bound: al.bound_trace(part, 200),
        simulated: curves,
    }
}

/// The picture of the disk `req` (geometry `g`) with its bound `b`: the disk, the contact
/// at the start and the end of the rotation, the loci of the contact at seven points of it,
/// the exact bound's trace and the simulated `curves`.
pub fn disk_picture(
    req: &DiskRequest,
    g: &DiskFence,
    b: &AdvanceBound,
    curves: Vec<Vec<(f64, f64)>>,
) -> AlignPicture {
    let tol = Tolerances::default();
    let (a, c, alpha_deg) = (req.radius, req.contact_distance, req.edge_angle_deg);
    let (b0d, b1d) = (req.from_deg, req.to_deg);
    let alpha = alpha_deg.to_radians();
    let (b0, b1) = (b0d.to_radians(), b1d.to_radians());
    let rot = b1 - b0;
    let c0 = c * Vec2::new(-b0.cos(), b0.sin());
    let circle: Vec<Vec2> = (0..96)
        .map(|i| a * angle::unit(i as f64 * std::f64::consts::TAU / 96.0))
        .collect();
    let cs: Vec<Vec2> = (0..=6).map(|j| rotate(c0, -rot * j as f64 / 6.0)).collect();
    AlignPicture {
        title: format!(
            "disk a = {a}, c = {c}, α = {alpha_deg}°, β {b0d}° to {b1d}°: exact bound {:.4}, eq. 45 {:.4}",
            b.exact,
            b.paper_eq45.unwrap_or(f64::NAN)
        ),
        start_outline: circle,
        end_outline: vec![Vec2::zeros(), rotate(c0, -rot)],
        start_contact: c0,
        alpha,
        loci: loci(a, &cs, alpha, &tol),
        bound: disk_bound_trace(g, b0, b1, 200),
        simulated: curves,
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
        let req = DiskRequest {
            radius: 1.0,
            contact_distance: 0.5,
            edge_angle_deg: 90.0,
            from_deg: 10.0,
            to_deg: 60.0,
        };
        let r = AlignReport::Disk(DiskAlignment::new(&req, &bound(), &stats));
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

    #[test]
    fn the_disk_picture_turns_the_contact_clockwise_by_the_rotation() {
        let req = DiskRequest {
            radius: 1.0,
            contact_distance: 0.5,
            edge_angle_deg: 90.0,
            from_deg: 10.0,
            to_deg: 60.0,
        };
        let g = DiskFence::new(1.0, 0.5, FRAC_PI_2).unwrap();
        let p = disk_picture(&req, &g, &bound(), Vec::new());
        assert_eq!(p.start_outline.len(), 96);
        let (start, end) = (p.start_contact, p.end_outline[1]);
        approx::assert_relative_eq!(start.norm(), 0.5, epsilon = 1e-12);
        approx::assert_relative_eq!(end.norm(), 0.5, epsilon = 1e-12);
        let turned = end.y.atan2(end.x) - start.y.atan2(start.x);
        approx::assert_relative_eq!(turned, -50f64.to_radians(), epsilon = 1e-12);
        assert!(p.title.starts_with("disk a = 1, c = 0.5, α = 90°"));
    }
}
