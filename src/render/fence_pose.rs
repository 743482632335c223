//! The geometry [`design_svg`](super::fences::design_svg) draws, in belt coordinates (`x`
//! from the left rail across, `y` along the belt): a fence's outline (its straight section
//! and its tail's arcs, sampled), the part's poses against it (flush at the end of the
//! straight section, flush at the tail's end, turned by the exit bound as it leaves) and
//! the exit window's wedge.
//!
//! A fence line on either rail at angle `g` to the belt's motion runs downstream along
//! [`tangent`]; the part comes from upstream, on the side of [`part_normal`]. A part flush on
//! a hull edge of outward normal `r` (part frame) has that normal at the fence's equivalent
//! push angle plus `π` in the world ([`Side::push_angle`]), its CM at the edge's support
//! height from the line.

use crate::fences::tail::TailShape;
use crate::fences::{straight_end, Fence, Side};
use crate::geometry::hull::support_height;
use crate::geometry::polygon::Part;
use crate::math::{rotate, Vec2};

/// Points sampled on each arc of a tail, its start included (the next arc's start is its
/// end): the arcs turn by a few degrees at most, so a quarter of that per chord looks smooth
/// at any scale the picture has. Sampling keeps the drawing in belt coordinates; SVG arc
/// commands would need the page map's reflection folded into their sweep flags.
const SAMPLES_PER_ARC: usize = 4;

/// Chords of an exit window's wedge per degree of its width (at least [`WEDGE_MIN_CHORDS`]).
const WEDGE_CHORDS_PER_DEG: f64 = 1.0;

/// The fewest chords of a wedge's arc.
const WEDGE_MIN_CHORDS: usize = 4;

/// The part's position and orientation: a hull vertex `h` (part frame, about the CM) is at
/// `cm + rotate(h, theta)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The CM, belt coordinates.
    pub cm: Vec2,
    /// The orientation, radians.
    pub theta: f64,
}

impl Pose {
    /// The hull's vertices in belt coordinates.
    pub fn hull(&self, part: &Part) -> Vec<Vec2> {
        part.hull()
            .iter()
            .map(|h| self.cm + rotate(*h, self.theta))
            .collect()
    }

    /// The pose turned by `turn` about `pivot`.
    pub fn turned(&self, pivot: Vec2, turn: f64) -> Pose {
        Pose {
            cm: pivot + rotate(self.cm - pivot, turn),
            theta: self.theta + turn,
        }
    }
}

/// The unit tangent (downstream) of a fence line on `side` at angle `g` to the motion.
pub fn tangent(side: Side, g: f64) -> Vec2 {
    let (s, c) = g.sin_cos();
    match side {
        Side::Left => Vec2::new(s, c),
        Side::Right => Vec2::new(-s, c),
    }
}

/// The unit normal of that line towards the side the part comes from (upstream).
pub fn part_normal(side: Side, g: f64) -> Vec2 {
    let (s, c) = g.sin_cos();
    match side {
        Side::Left => Vec2::new(c, -s),
        Side::Right => Vec2::new(-c, -s),
    }
}

/// The part flush on its hull edge of outward normal `r` (part frame) against the fence
/// line on `side` at angle `g` through `contact`, the CM's foot at `contact`.
pub fn flush_pose(part: &Part, side: Side, g: f64, r: f64, contact: Vec2) -> Pose {
    let theta = crate::angle::normalize(side.push_angle(g) + std::f64::consts::PI - r);
    Pose {
        cm: contact + part_normal(side, g) * support_height(part.hull(), r),
        theta,
    }
}

/// A fence as drawn: its anchor on the rail, the end of its straight section, its tail
/// sampled, and where and at what angle the part leaves it.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// Where the fence meets its rail.
    pub anchor: Vec2,
    /// The end of the straight section (the tip of a straight fence, the start of a tail).
    pub tip: Vec2,
    /// The tail's points from `tip` to its end, empty for a straight fence.
    pub tail: Vec<Vec2>,
    /// Where the part leaves the fence: its tip or its tail's end.
    pub end: Vec2,
    /// The fence's angle to the motion at `end`, radians (`β` or the tail's end angle).
    pub end_angle: f64,
}

impl Outline {
    /// The outline of `fence` on a belt `width` wide.
    pub fn of(fence: &Fence, width: f64) -> Outline {
        let beta = fence.angle_deg.to_radians();
        let tip = straight_end(fence, width);
        let anchor = tip - tangent(fence.side, beta) * fence.length;
        let Some(t) = fence.tail.as_ref().filter(|t| !t.polyline.is_empty()) else {
            return Outline {
                anchor,
                tip,
                tail: Vec::new(),
                end: tip,
                end_angle: beta,
            };
        };
        let points: Vec<Vec2> = t.polyline.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let start = points[0];
        let end = *points.last().expect("nonempty");
        let tail = match TailShape::from_tail(fence.side, t) {
            Ok(shape) => {
                let mut out = Vec::with_capacity(shape.radii.len() * SAMPLES_PER_ARC + 1);
                for w in shape.nodes.windows(2) {
                    for k in 0..SAMPLES_PER_ARC {
                        let g = w[0] + (w[1] - w[0]) * k as f64 / SAMPLES_PER_ARC as f64;
                        out.push(shape.point_at(start, g));
                    }
                }
                out.push(end);
                out
            }
            // A file's tail that is not a chain of arcs: its points as they are.
            Err(_) => points,
        };
        Outline {
            anchor,
            tip,
            tail,
            end,
            end_angle: t.end_angle_deg.to_radians(),
        }
    }

    /// Whether the fence has a tail.
    pub fn tailed(&self) -> bool {
        !self.tail.is_empty()
    }
}

/// The part's poses on one fence, holding the hull edge of outward normal `r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FencePoses {
    /// Flush, the CM's foot at the end of the straight section.
    pub flush: Pose,
    /// Flush at the tail's end, the edge tangent to the tail there and the CM's foot on its
    /// end point (`None` for a straight fence).
    pub flush_at_end: Option<Pose>,
    /// Leaving: the last flush pose turned about the fence's end by the exit turn bound.
    pub leaving: Pose,
}

impl FencePoses {
    /// The poses of `part` on `fence` (drawn as `outline`) holding the edge of normal `r`.
    pub fn new(part: &Part, fence: &Fence, outline: &Outline, r: f64) -> FencePoses {
        let side = fence.side;
        let flush = flush_pose(part, side, fence.angle_deg.to_radians(), r, outline.tip);
        let flush_at_end = outline
            .tailed()
            .then(|| flush_pose(part, side, outline.end_angle, r, outline.end));
        let turn = fence.exit_turn_bound_deg.to_radians() * side.exit_sense();
        let leaving = flush_at_end.unwrap_or(flush).turned(outline.end, turn);
        FencePoses {
            flush,
            flush_at_end,
            leaving,
        }
    }

    /// The orientation the part leaves the fence flush in.
    pub fn exit_theta(&self) -> f64 {
        self.flush_at_end.unwrap_or(self.flush).theta
    }
}

/// The wedge of an exit window `width` radians wide (whose flush end is widened by
/// `tolerance`) at the end of a fence on `side` leaving at angle `end_angle`: the apex at
/// `apex`, the arc `radius` from it, over the directions the held edge may point in as the
/// part leaves (from the fence's direction at its end, plus the tolerance, towards the
/// belt's). The polygon's points, the apex first.
pub fn wedge(
    side: Side,
    apex: Vec2,
    end_angle: f64,
    tolerance: f64,
    width: f64,
    radius: f64,
) -> Vec<Vec2> {
    let hi = end_angle + tolerance;
    let lo = hi - width;
    let n = ((width.to_degrees() * WEDGE_CHORDS_PER_DEG).ceil() as usize).max(WEDGE_MIN_CHORDS);
    let mut out = Vec::with_capacity(n + 2);
    out.push(apex);
    for k in 0..=n {
        let g = lo + (hi - lo) * k as f64 / n as f64;
        out.push(apex + tangent(side, g) * radius);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::robust::PartTolerances;
    use crate::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
    use crate::geometry::hull::edge_normal;
    use crate::geometry::polygon::test_part;
    use crate::testing::rect;
    use crate::tol::Tolerances;

    /// The hull vertices' signed distances from the line through `c` with unit normal `n`.
    fn heights(part: &Part, pose: &Pose, c: Vec2, n: Vec2) -> Vec<f64> {
        pose.hull(part).iter().map(|v| n.dot(&(v - c))).collect()
    }

    /// `pose` holds hull edge `edge` flush on the line through `c` with unit tangent `t`,
    /// the rest of the part on the side of `n`, the CM's foot at `c`.
    fn assert_flush(part: &Part, pose: &Pose, edge: usize, c: Vec2, t: Vec2, n: Vec2) {
        let scale = part.radius() + c.norm();
        let tol = 1e-9 * scale;
        assert!(t.dot(&n).abs() < 1e-12 && (t.norm() - 1.0).abs() < 1e-12);
        let h = heights(part, pose, c, n);
        let m = h.len();
        for (k, d) in h.iter().enumerate() {
            if k == edge || k == (edge + 1) % m {
                assert!(d.abs() <= tol, "edge vertex {k} is {d} off the line");
            } else {
                assert!(
                    *d > tol,
                    "vertex {k} is {d} from the line, not on the part's side"
                );
            }
        }
        assert!(
            t.dot(&(pose.cm - c)).abs() <= tol,
            "the CM's foot is not at the contact"
        );
        assert!(n.dot(&(pose.cm - c)) > 0.0);
    }

    /// The resting edges of `part`: those holding their CM's foot.
    fn resting_edges(part: &Part) -> Vec<usize> {
        let edges: Vec<usize> = (0..part.hull().len())
            .filter(|&e| crate::fences::tail::edge_lever(part, e, Side::Left).is_ok())
            .collect();
        assert!(!edges.is_empty());
        edges
    }

    fn parts() -> Vec<Part> {
        let tol = Tolerances::default();
        vec![
            rect(),
            test_part(
                "trapezoid",
                &[(0.0, 0.0), (50.0, 0.0), (38.0, 20.0), (9.0, 20.0)],
                &tol,
            ),
        ]
    }

    #[test]
    fn a_flush_part_lies_on_the_fence_line_on_its_side() {
        for part in parts() {
            for edge in resting_edges(&part) {
                let r = edge_normal(part.hull(), edge);
                for side in [Side::Left, Side::Right] {
                    for g_deg in [1.0, 17.0, 32.5, 60.0, 80.0] {
                        let g = f64::to_radians(g_deg);
                        let c = Vec2::new(123.0, 456.0);
                        let pose = flush_pose(&part, side, g, r, c);
                        assert_flush(
                            &part,
                            &pose,
                            edge,
                            c,
                            tangent(side, g),
                            part_normal(side, g),
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn turning_by_the_fence_angle_sets_the_edge_along_the_belt() {
        let part = rect();
        for edge in resting_edges(&part) {
            let r = edge_normal(part.hull(), edge);
            for side in [Side::Left, Side::Right] {
                let g = 30f64.to_radians();
                let c = Vec2::new(10.0, 20.0);
                let pose = flush_pose(&part, side, g, r, c).turned(c, g * side.exit_sense());
                assert_flush(
                    &part,
                    &pose,
                    edge,
                    c,
                    tangent(side, 0.0),
                    part_normal(side, 0.0),
                );
            }
        }
    }

    /// A fence on `side` at `beta_deg` with the tail [`design_tail`] gives for `edges`.
    fn tailed_fence(part: &Part, side: Side, beta_deg: f64, edges: &[usize]) -> Fence {
        let beta = beta_deg.to_radians();
        let spec = TailSpec {
            beta,
            end: 1f64.to_radians(),
            angle_tolerance: 0.5f64.to_radians(),
            part_tolerances: PartTolerances::default_for(part),
            pieces: TAIL_PIECES,
        };
        let shape = design_tail(part, edges, side, &spec, &Tolerances::default()).unwrap();
        let mut fence = Fence {
            side,
            angle_deg: beta_deg,
            push_angle_deg: side.push_angle(beta).to_degrees(),
            position: 40.0,
            length: 300.0,
            guaranteed_distance: 100.0,
            exit_turn_bound_deg: 1.0,
            exit_window_deg: Vec::new(),
            margin_deg: None,
            tail: None,
        };
        fence.tail = Some(shape.to_tail(straight_end(&fence, 800.0)));
        fence
    }

    #[test]
    fn on_a_tail_the_part_is_flush_at_both_ends_and_leaves_its_end() {
        for part in parts() {
            let edges = resting_edges(&part);
            for side in [Side::Left, Side::Right] {
                let fence = tailed_fence(&part, side, 40.0, &edges);
                let tail = fence.tail.as_ref().unwrap();
                let shape = TailShape::from_tail(side, tail).unwrap();
                let o = Outline::of(&fence, 800.0);
                assert!(o.tailed());
                let first = tail.polyline[0];
                assert!((o.tip - Vec2::new(first.0, first.1)).norm() < 1e-9);
                assert_eq!(*o.tail.first().unwrap(), o.tip);
                assert_eq!(*o.tail.last().unwrap(), o.end);
                assert_eq!(o.tail.len(), TAIL_PIECES * SAMPLES_PER_ARC + 1);
                // The tail leaves the straight section along it.
                let beta = fence.angle_deg.to_radians();
                let t_start = shape.tangent(shape.start_angle());
                assert!((t_start - tangent(side, beta)).norm() < 1e-12);
                let t_end = shape.tangent(shape.end_angle());
                assert!((t_end - tangent(side, o.end_angle)).norm() < 1e-12);
                for edge in &edges {
                    let r = edge_normal(part.hull(), *edge);
                    let p = FencePoses::new(&part, &fence, &o, r);
                    assert_flush(
                        &part,
                        &p.flush,
                        *edge,
                        o.tip,
                        tangent(side, beta),
                        part_normal(side, beta),
                    );
                    let at_end = p.flush_at_end.unwrap();
                    assert_flush(
                        &part,
                        &at_end,
                        *edge,
                        o.end,
                        t_end,
                        part_normal(side, o.end_angle),
                    );
                    // The tail turned the part with it, by β − γ_end.
                    let turned = crate::angle::diff(at_end.theta, p.flush.theta);
                    let want = side.exit_sense() * (beta - o.end_angle);
                    assert!((turned - want).abs() < 1e-12, "{turned} vs {want}");
                    // Turned by the exit bound (γ_end) about the end: the edge along the belt.
                    assert_flush(
                        &part,
                        &p.leaving,
                        *edge,
                        o.end,
                        tangent(side, 0.0),
                        part_normal(side, 0.0),
                    );
                    assert_eq!(p.exit_theta(), at_end.theta);
                }
            }
        }
    }

    #[test]
    fn tail_samples_follow_the_arcs() {
        let part = rect();
        let fence = tailed_fence(&part, Side::Right, 55.0, &resting_edges(&part));
        let tail = fence.tail.as_ref().unwrap();
        let o = Outline::of(&fence, 800.0);
        // Every polyline point is a sample (the piece's start), in order.
        for (i, &(x, y)) in tail.polyline.iter().enumerate() {
            let q = o.tail[i * SAMPLES_PER_ARC];
            assert!(
                (q - Vec2::new(x, y)).norm() < 1e-9 * (1.0 + q.norm()),
                "{i}"
            );
        }
        // Samples move downstream and into the belt (away from the right rail).
        for w in o.tail.windows(2) {
            assert!(w[1].y > w[0].y && w[1].x <= w[0].x);
        }
    }

    #[test]
    fn a_straight_fence_is_left_at_its_tip_turned_by_its_angle() {
        let part = rect();
        let mut fence = tailed_fence(&part, Side::Left, 35.0, &resting_edges(&part));
        fence.tail = None;
        fence.exit_turn_bound_deg = 35.0;
        let o = Outline::of(&fence, 800.0);
        assert!(!o.tailed() && o.end == o.tip);
        assert!((o.tip - o.anchor - tangent(Side::Left, 35f64.to_radians()) * 300.0).norm() < 1e-9);
        assert!((o.anchor - Vec2::new(0.0, 40.0)).norm() < 1e-9);
        let r = edge_normal(part.hull(), 0);
        let p = FencePoses::new(&part, &fence, &o, r);
        assert!(p.flush_at_end.is_none());
        assert_flush(
            &part,
            &p.leaving,
            0,
            o.tip,
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 0.0),
        );
    }

    #[test]
    fn the_wedge_spans_the_window_from_the_fence_towards_the_belt() {
        let (g, eps) = (1f64.to_radians(), 0.5f64.to_radians());
        for side in [Side::Left, Side::Right] {
            let apex = Vec2::new(5.0, 7.0);
            let w = wedge(side, apex, g, eps, g + eps, 10.0);
            assert_eq!(w[0], apex);
            let first = w[1] - apex;
            let last = *w.last().unwrap() - apex;
            // From the belt's direction to the fence's plus the tolerance.
            assert!((first - Vec2::new(0.0, 10.0)).norm() < 1e-12);
            assert!((last - tangent(side, g + eps) * 10.0).norm() < 1e-12);
            assert!(w[1..]
                .iter()
                .all(|p| ((p - apex).norm() - 10.0).abs() < 1e-12));
        }
    }
}
