//! Everything the `part` command shows about a part, computed once: stable edges, squeeze
//! minima, push and squeeze functions, symmetry, knife edges; and its JSON summary
//! (degrees), with what `pushplan plan KIND` gives for each plan kind ([`PlanVerdict`],
//! computed by [`crate::job::verdict`] through the same job as `plan`).
//!
//! This is the "analysis of a part" that the `part` bench times.

use serde::Serialize;

use crate::action::kind::PlanKind;
use crate::action::robust::{KnifeEdge, PartTolerances};
use crate::geometry::stable::{push_critical_points, squeeze_critical_points};
use crate::geometry::stable::{push_stable_edges_from, squeeze_stable_from};
use crate::geometry::{polygon::Part, radius, stable::SqueezeStable, stable::StableEdge};
use crate::mechanics::push::steps_from_critical;
use crate::mechanics::StepFunction;
use crate::tol::Tolerances;
use crate::verify::{first_step_bound, StartCoverage};

/// The derived mechanics of one part (radians, part frame).
#[derive(Debug, Clone, PartialEq)]
pub struct PartAnalysis {
    /// Rotational symmetry order of hull + CM.
    pub symmetry_order: usize,
    /// Push-stable edges.
    pub stable_edges: Vec<StableEdge>,
    /// Squeeze-stable orientations over the whole circle.
    pub squeeze_stable: Vec<SqueezeStable>,
    /// The push function.
    pub push: StepFunction,
    /// The squeeze function.
    pub squeeze: StepFunction,
    /// The part tolerances the knife edges are found with (the defaults for the part).
    pub tolerances: PartTolerances,
    /// Hull edges whose push stability flips within them, or whose well is too shallow
    /// to count (see [`crate::action::robust`]): a plan branches at them or is refused
    /// (the verdicts of [`PartSummary::plans`] say which).
    pub push_knife_edges: Vec<KnifeEdge>,
    /// The same for the squeeze.
    pub squeeze_knife_edges: Vec<KnifeEdge>,
}

impl PartAnalysis {
    /// Analyses a validated part.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::{analysis::PartAnalysis, io::parse_part, Tolerances};
    /// let p = parse_part(r#"Part(name: "sq", units: "mm", vertices: [(0, 0), (30, 0), (30, 30), (0, 30)])"#, "sq").unwrap();
    /// let a = PartAnalysis::new(&p, &Tolerances::default());
    /// assert_eq!(a.symmetry_order, 4);
    /// assert_eq!(a.stable_edges.len(), 4);
    /// ```
    pub fn new(part: &Part, tol: &Tolerances) -> PartAnalysis {
        // The same results as push_stable_edges, squeeze_stable_orientations, push_function
        // and squeeze_function, with ρ, w and their extrema computed once.
        let rho = part.radius_function();
        let w = radius::diameter_function(&rho, tol);
        let crit_rho = push_critical_points(part, &rho, tol);
        let crit_w = squeeze_critical_points(part, &w, tol);
        let tolerances = PartTolerances::default_for(part);
        PartAnalysis {
            push_knife_edges: PlanKind::Push.knife_edges(part, &tolerances),
            squeeze_knife_edges: PlanKind::Squeeze.knife_edges(part, &tolerances),
            tolerances,
            symmetry_order: part.symmetry_order(tol),
            stable_edges: push_stable_edges_from(part, &rho, &crit_rho),
            squeeze_stable: squeeze_stable_from(&crit_w),
            push: steps_from_critical(&crit_rho, tol),
            squeeze: steps_from_critical(&crit_w, tol),
        }
    }

    /// The JSON summary (degrees, part frame), with `plans`, the verdict of each plan kind
    /// ([`crate::job::verdict::plan_verdicts`]).
    pub fn summary(&self, part: &Part, plans: Vec<PlanVerdict>) -> PartSummary {
        let c = part.center_of_mass();
        let g = part.centroid();
        PartSummary {
            name: part.name().to_string(),
            units: part.units().to_string(),
            geometry_hash: part.geometry_hash(),
            vertex_count: part.vertices().len(),
            hull_vertex_count: part.hull().len(),
            area: part.area(),
            center_of_mass: [c.x, c.y],
            center_of_mass_given: part.center_of_mass_given(),
            centroid: [g.x, g.y],
            radius: part.radius(),
            symmetry_order: self.symmetry_order,
            push_period_deg: self.push.period.to_degrees(),
            squeeze_period_deg: self.squeeze.period.to_degrees(),
            stable_edges: self
                .stable_edges
                .iter()
                .map(|e| StableEdgeSummary {
                    hull_edge: e.hull_edge,
                    vertices: [e.vertices.0, e.vertices.1],
                    normal_angle_deg: e.normal.to_degrees(),
                    height: e.height,
                    margin: e.margin,
                    angular_margin_deg: e.angular_margin.to_degrees(),
                    capture_range_deg: [e.capture.0.to_degrees(), e.capture.1.to_degrees()],
                })
                .collect(),
            squeeze_stable: self
                .squeeze_stable
                .iter()
                .map(|s| SqueezeStableSummary {
                    normal_angle_deg: s.normal.to_degrees(),
                    width: s.width,
                    capture_range_deg: [s.capture.0.to_degrees(), s.capture.1.to_degrees()],
                })
                .collect(),
            push_function: steps_deg(&self.push),
            squeeze_function: steps_deg(&self.squeeze),
            cm_tolerance: self.tolerances.cm,
            push_knife_edges: knives(&self.push_knife_edges),
            squeeze_knife_edges: knives(&self.squeeze_knife_edges),
            plans,
            push_coverage: coverage_curve(part, PlanKind::Push, &self.tolerances),
            squeeze_coverage: coverage_curve(part, PlanKind::Squeeze, &self.tolerances),
        }
    }
}

/// What `pushplan plan KIND PART` does with its default options: plans (exit 0), finds no
/// plan (exit 1, with the planner's reason) or fails (exit 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanOutcome {
    /// A plan, replayed and with its simulated evidence.
    Planned,
    /// No plan exists (the reason says why).
    NoPlan,
    /// Planning failed otherwise (the reason says how).
    Error,
}

/// The verdict of one plan kind for a part (`pushplan part`, `plans`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanVerdict {
    /// The plan kind, as named on the command line (`push`, `squeeze`, `push-grasp`).
    pub kind: String,
    /// Planned, no plan, or an error.
    pub outcome: PlanOutcome,
    /// The plan's steps (planned only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// The plan's total guaranteed distance, in the part's units (planned only; `null`
    /// when unbounded).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_guaranteed_distance: Option<f64>,
    /// The world orientations the part rests in (planned only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub final_orientations_deg: Vec<f64>,
    /// The part-frame normals of the knife edges the plan branches at (planned only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub knife_normals_deg: Vec<f64>,
    /// Why there is no plan, or the error (the message `plan` prints).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The start margins (degrees) of the distance-versus-coverage curve.
pub const CURVE_MARGINS_DEG: [f64; 6] = [5.0, 2.0, 1.0, 0.5, 0.25, 0.1];

/// The coverages of the distance-versus-coverage curve (beside [`CURVE_MARGINS_DEG`]).
pub const CURVE_COVERAGES: [f64; 3] = [0.9, 0.99, 0.999];

/// The first step of `kind`'s plans for `part` within `tols` and the default angle
/// tolerance, at the margins of [`CURVE_MARGINS_DEG`] and at the largest margins covering
/// [`CURVE_COVERAGES`] (where some margin does), widest margin first
/// ([`crate::verify::first_step_bound`]).
pub fn coverage_curve(part: &Part, kind: PlanKind, tols: &PartTolerances) -> CoverageCurve {
    let tol = Tolerances::default();
    let angle = crate::tol::DEFAULT_ANGLE_TOLERANCE;
    // A nearly round part has no plan (its edges are knife edges, its steps as narrow as
    // they are): say so, without building the function with every knife edge a branch.
    if let Some(why) = crate::planners::part::nearly_round_reason(part, kind, tols) {
        return CoverageCurve {
            rows: Vec::new(),
            refused: Some(why),
        };
    }
    let sc = match StartCoverage::new(part, kind, Some(*tols), &tol) {
        Ok(sc) => sc,
        Err(e) => {
            return CoverageCurve {
                rows: Vec::new(),
                refused: Some(e.to_string()),
            }
        }
    };
    let widest = sc.widest_step();
    let mut margins: Vec<f64> = CURVE_MARGINS_DEG.iter().map(|m| m.to_radians()).collect();
    margins.extend(
        CURVE_COVERAGES
            .iter()
            .filter_map(|&p| sc.margin_for(p))
            .filter(|&m| m >= crate::tol::MIN_START_MARGIN),
    );
    margins.retain(|&m| 2.0 * m < widest);
    margins.sort_by(|a, b| b.total_cmp(a));
    margins.dedup_by(|a, b| (*a - *b).abs() <= tol.angle);
    let mut rows = Vec::with_capacity(margins.len());
    for m in margins {
        match first_step_bound(part, kind, Some(*tols), angle, m, &tol) {
            Ok(f) => rows.push(CoverageRow {
                start_margin_deg: m.to_degrees(),
                start_coverage: f.coverage,
                guaranteed_distance: f.guaranteed_distance.ok().filter(|d| d.is_finite()),
            }),
            Err(e) => {
                return CoverageCurve {
                    rows,
                    refused: Some(e.to_string()),
                }
            }
        }
    }
    CoverageCurve {
        rows,
        refused: None,
    }
}

/// A kind's distance-versus-coverage curve in a [`PartSummary`] ([`coverage_curve`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageCurve {
    /// The rows, widest margin first.
    pub rows: Vec<CoverageRow>,
    /// Why no (further) row could be computed (the knife edges cannot be branched at).
    pub refused: Option<String>,
}

/// One row of a [`CoverageCurve`]: what a plan's first step states at one start margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageRow {
    /// The start margin, degrees.
    pub start_margin_deg: f64,
    /// The fraction of starts at least that far from every unstable equilibrium, a lower
    /// bound within the part tolerances.
    pub start_coverage: f64,
    /// The first step's guaranteed distance over those starts and the tolerance set
    /// (`null`: unbounded, or not computable).
    pub guaranteed_distance: Option<f64>,
}

fn knives(k: &[KnifeEdge]) -> Vec<KnifeEdgeSummary> {
    k.iter()
        .map(|k| KnifeEdgeSummary {
            hull_edge: k.hull_edge,
            normal_angle_deg: k.normal.to_degrees(),
            offset: k.offset,
        })
        .collect()
}

/// A knife edge in a [`PartSummary`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnifeEdgeSummary {
    /// Hull edge index.
    pub hull_edge: usize,
    /// Its outward normal, degrees.
    pub normal_angle_deg: f64,
    /// See [`KnifeEdge::offset`].
    pub offset: f64,
}

fn steps_deg(f: &StepFunction) -> Vec<StepSummary> {
    f.steps
        .iter()
        .map(|s| StepSummary {
            from_deg: s.from.to_degrees(),
            to_deg: s.to.to_degrees(),
            result_deg: s.result.to_degrees(),
        })
        .collect()
}

/// The JSON form of a part's analysis (`pushplan part --json`). Angles in degrees, part
/// frame, unwrapped as in [`StepFunction`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartSummary {
    /// Part name.
    pub name: String,
    /// Length unit.
    pub units: String,
    /// [`Part::geometry_hash`].
    pub geometry_hash: String,
    /// Vertices as given.
    pub vertex_count: usize,
    /// Hull vertices (collinear ones dropped).
    pub hull_vertex_count: usize,
    /// Area (units²).
    pub area: f64,
    /// CM in file coordinates.
    pub center_of_mass: [f64; 2],
    /// Whether the file gave the CM.
    pub center_of_mass_given: bool,
    /// Area centroid.
    pub centroid: [f64; 2],
    /// Circumscribed radius `a` about the CM.
    pub radius: f64,
    /// Rotational symmetry order of hull + CM.
    pub symmetry_order: usize,
    /// Period of the push function.
    pub push_period_deg: f64,
    /// Period of the squeeze function.
    pub squeeze_period_deg: f64,
    /// Push-stable edges.
    pub stable_edges: Vec<StableEdgeSummary>,
    /// Squeeze-stable orientations.
    pub squeeze_stable: Vec<SqueezeStableSummary>,
    /// Push function steps.
    pub push_function: Vec<StepSummary>,
    /// Squeeze function steps.
    pub squeeze_function: Vec<StepSummary>,
    /// The CM tolerance the knife edges are found with (the default for the part).
    pub cm_tolerance: f64,
    /// Hull edges whose push stability flips within the default tolerances, or whose well
    /// is too shallow to count: a push plan branches at them or is refused (see `plans`).
    pub push_knife_edges: Vec<KnifeEdgeSummary>,
    /// The same for the squeeze.
    pub squeeze_knife_edges: Vec<KnifeEdgeSummary>,
    /// What `pushplan plan KIND` does for the part with its defaults, for each plan kind.
    pub plans: Vec<PlanVerdict>,
    /// The push plans' first step against its start coverage ([`coverage_curve`]).
    pub push_coverage: CoverageCurve,
    /// The squeeze plans' first step against its start coverage.
    pub squeeze_coverage: CoverageCurve,
}

/// A stable edge in the JSON summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StableEdgeSummary {
    /// Hull edge index.
    pub hull_edge: usize,
    /// End vertices (indices into the file's list).
    pub vertices: [usize; 2],
    /// Outward normal, part frame.
    pub normal_angle_deg: f64,
    /// Distance from the CM.
    pub height: f64,
    /// Distance of the CM's foot from the nearer end.
    pub margin: f64,
    /// The margin as an angle seen from the CM.
    pub angular_margin_deg: f64,
    /// `[from, to]`: the push directions that settle on this edge.
    pub capture_range_deg: [f64; 2],
}

/// A squeeze-stable orientation in the JSON summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SqueezeStableSummary {
    /// Direction `ψ` facing a jaw, part frame.
    pub normal_angle_deg: f64,
    /// Width between the jaws.
    pub width: f64,
    /// `[from, to]`: the squeeze directions that settle here.
    pub capture_range_deg: [f64; 2],
}

/// One step in the JSON summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepSummary {
    /// Start.
    pub from_deg: f64,
    /// End.
    pub to_deg: f64,
    /// Stable direction reached.
    pub result_deg: f64,
}
