//! The belt in the world frame: the fences' lines and the checks made at every step of a
//! pass (every hull vertex on the belt and on the part's side of every fence).

use crate::fences::belt::Side;
use crate::fences::design::FenceDesign;
use crate::fences::sim::failure::{SimFailure, Step};
use crate::math::{rotate, rotate_sc, Vec2};
use crate::tol::BELT_SIM_CROSSING_FACTOR;

pub(super) fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Fence geometry in the world: anchor, unit direction, inward normal, length.
#[derive(Debug, Clone, Copy)]
pub(super) struct Line {
    pub(super) anchor: Vec2,
    pub(super) t: Vec2,
    pub(super) n: Vec2,
    pub(super) len: f64,
}

impl Line {
    /// Distance along the fence from its anchor.
    pub(super) fn s(&self, q: Vec2) -> f64 {
        self.t.dot(&(q - self.anchor))
    }
    /// Height above the fence's line, on the part's side.
    pub(super) fn h(&self, q: Vec2) -> f64 {
        self.n.dot(&(q - self.anchor))
    }
}

/// Fence `i`'s line at its stated angle.
pub(super) fn line_of(design: &FenceDesign, i: usize) -> Line {
    line_at(design, i, 0.0)
}

/// Fence `i`'s line turned by the angle error `e` about its anchor: at angle `β + e` to the
/// belt's motion (the right rail mirrors the left).
pub(super) fn line_at(design: &FenceDesign, i: usize, e: f64) -> Line {
    let f = &design.fences[i];
    let b = f.angle_deg.to_radians() + e;
    let (sb, cb) = b.sin_cos();
    match f.side {
        Side::Left => Line {
            anchor: Vec2::new(0.0, f.position),
            t: Vec2::new(sb, cb),
            n: Vec2::new(cb, -sb),
            len: f.length,
        },
        Side::Right => Line {
            anchor: Vec2::new(design.belt_width, f.position),
            t: Vec2::new(-sb, cb),
            n: Vec2::new(-cb, -sb),
            len: f.length,
        },
    }
}

/// The belt's geometry for the checks made at every step.
pub(super) struct Belt<'a> {
    pub(super) hull: &'a [Vec2],
    pub(super) width: f64,
    pub(super) lines: Vec<Line>,
    /// The chords of the fences' tails, with their fence's index: the arcs bulge towards
    /// the part from their chords by at most their sagitta (about `10⁻⁵ R` at 128 arcs), so
    /// a part through a chord is through the tail.
    pub(super) tail_chords: Vec<(usize, Line)>,
    /// Length tolerance: 1e-9 of the part radius.
    pub(super) eps: f64,
    /// Every segment's box (the fences' lines, then the chords), and each fence's chords as
    /// a run of [`Belt::tail_chords`] with the box around them: the checks skip what lies
    /// wholly outside the part's box ([`Belt::new`]).
    boxes: Vec<Aabb>,
    tail_runs: Vec<TailRun>,
}

/// One fence's chords in [`Belt::tail_chords`]: their box, and whether their boxes rise
/// along the belt one after the other (a tail's tangents lie within a right angle of the
/// belt's motion, so they do; the check then looks only at those within the part's `y`).
struct TailRun {
    bounds: Aabb,
    chords: std::ops::Range<usize>,
    rising: bool,
}

/// An axis-aligned box: `(lo, hi)`.
type Aabb = (Vec2, Vec2);

fn segment_box(l: &Line) -> Aabb {
    let end = l.anchor + l.t * l.len;
    (l.anchor.inf(&end), l.anchor.sup(&end))
}

fn disjoint(a: &Aabb, b: &Aabb) -> bool {
    a.1.x < b.0.x || a.0.x > b.1.x || a.1.y < b.0.y || a.0.y > b.1.y
}

impl<'a> Belt<'a> {
    /// The belt of these fences' lines and tail chords (chords of one fence consecutive).
    pub(super) fn new(
        hull: &'a [Vec2],
        width: f64,
        lines: Vec<Line>,
        tail_chords: Vec<(usize, Line)>,
        eps: f64,
    ) -> Self {
        let boxes: Vec<Aabb> = lines
            .iter()
            .chain(tail_chords.iter().map(|(_, l)| l))
            .map(segment_box)
            .collect();
        let mut tail_runs: Vec<TailRun> = Vec::new();
        for (j, (k, _)) in tail_chords.iter().enumerate() {
            let b = boxes[lines.len() + j];
            match tail_runs.last_mut() {
                Some(run) if tail_chords[run.chords.start].0 == *k => {
                    let prev = boxes[lines.len() + j - 1];
                    run.rising &= b.0.y >= prev.0.y && b.1.y >= prev.1.y;
                    run.bounds = (run.bounds.0.inf(&b.0), run.bounds.1.sup(&b.1));
                    run.chords.end = j + 1;
                }
                _ => tail_runs.push(TailRun {
                    bounds: b,
                    chords: j..j + 1,
                    rising: true,
                }),
            }
        }
        Belt {
            hull,
            width,
            lines,
            tail_chords,
            eps,
            boxes,
            tail_runs,
        }
    }

    /// The belt of `design` with fence `i` turned by `errors[i]` about its anchor, its tail
    /// with it.
    pub(super) fn of(design: &FenceDesign, hull: &'a [Vec2], eps: f64, errors: &[f64]) -> Self {
        let n = design.fences.len();
        Belt::new(
            hull,
            design.belt_width,
            (0..n).map(|i| line_at(design, i, errors[i])).collect(),
            (0..n)
                .flat_map(|i| tail_chords_at(design, i, errors[i]))
                .collect(),
            eps,
        )
    }

    /// The hull's vertices in the world, the part's CM at `cm` turned by `th`.
    pub(super) fn world(&self, cm: Vec2, th: f64) -> Vec<Vec2> {
        let (sn, cs) = th.sin_cos();
        self.hull
            .iter()
            .map(|h| cm + rotate_sc(*h, sn, cs))
            .collect()
    }

    /// Every hull vertex on the belt (`0 ≤ x ≤ W`) and on the part's side of every fence
    /// it lies along (`0 ≤ s ≤ L`: not through the fence), at `step` of fence `fence`
    /// (0-based).
    pub(super) fn check(
        &self,
        cm: Vec2,
        th: f64,
        fence: usize,
        step: Step,
    ) -> Result<(), SimFailure> {
        let world = self.world(cm, th);
        for (j, q) in world.iter().enumerate() {
            if q.x < -self.eps {
                return Err(SimFailure::at(
                    fence,
                    SimFailure::LeftRail {
                        step,
                        vertex: j,
                        x: q.x,
                    },
                ));
            }
            if q.x > self.width + self.eps {
                return Err(SimFailure::at(
                    fence,
                    SimFailure::RightRail {
                        step,
                        vertex: j,
                        x: q.x,
                        width: self.width,
                    },
                ));
            }
        }
        // Through a fence only where the fence's segment passes through the part: some of
        // the segment lies inside the part's (convex) hull by more than the crossing
        // allowance from every hull edge (Cyrus-Beck clipping). A part flush on a fence, or
        // touching a tail where its edge is tangent, has the segment on its boundary, not
        // inside; a part wholly beyond a fence's line has passed its end.
        let deep = BELT_SIM_CROSSING_FACTOR * self.eps;
        let m = self.hull.len();
        // The hull's box: a segment wholly outside it cannot pass through the hull, and
        // most of the tails' chords are far from the part at any step (a whole tail is
        // skipped when its box is).
        let (mut lo, mut hi) = (world[0], world[0]);
        for q in &world {
            lo = lo.inf(q);
            hi = hi.sup(q);
        }
        let part_box = (lo, hi);
        let n_lines = self.lines.len();
        let chords = self
            .tail_runs
            .iter()
            .filter(|run| !disjoint(&run.bounds, &part_box))
            .flat_map(|run| {
                let r = run.chords.clone();
                if !run.rising {
                    return r;
                }
                // The chords whose boxes reach the part's lowest `y`, up to the first that
                // starts above its highest (the others are disjoint from it).
                let b = &self.boxes[n_lines + r.start..n_lines + r.end];
                let from = b.partition_point(|c| c.1.y < part_box.0.y);
                let to = b.partition_point(|c| c.0.y <= part_box.1.y);
                r.start + from..r.start + to.max(from)
            })
            .map(|j| (n_lines + j, self.tail_chords[j].0, &self.tail_chords[j].1));
        let segments = self
            .lines
            .iter()
            .enumerate()
            .map(|(k, l)| (k, k, l))
            .chain(chords);
        for (b, k, l) in segments {
            if disjoint(&self.boxes[b], &part_box) {
                continue;
            }
            let (mut t0, mut t1) = (0.0, l.len);
            for j in 0..m {
                let (u, v) = (world[j], world[(j + 1) % m]);
                let e = v - u;
                let len = e.norm();
                if len <= 0.0 {
                    continue;
                }
                // Inward normal of a counter-clockwise hull edge.
                let n_in = Vec2::new(-e.y, e.x) / len;
                let g0 = n_in.dot(&(l.anchor - u)) - deep;
                let slope = n_in.dot(&l.t);
                if slope.abs() <= f64::EPSILON {
                    if g0 < 0.0 {
                        t1 = f64::NEG_INFINITY;
                        break;
                    }
                    continue;
                }
                let t = -g0 / slope;
                if slope > 0.0 {
                    t0 = f64::max(t0, t);
                } else {
                    t1 = f64::min(t1, t);
                }
                if t1 <= t0 {
                    break;
                }
            }
            if t1 > t0 {
                let mid = l.anchor + l.t * (0.5 * (t0 + t1));
                let vertex = (0..m)
                    .min_by(|&x, &y| (world[x] - mid).norm().total_cmp(&(world[y] - mid).norm()))
                    .unwrap_or(0);
                return Err(SimFailure::at(
                    fence,
                    SimFailure::FenceCrossed {
                        step,
                        vertex,
                        fence: k + 1,
                        behind: -l.h(world[vertex]),
                        along: 0.5 * (t0 + t1),
                    },
                ));
            }
        }
        Ok(())
    }
}

/// The world's rotation (counter-clockwise, radians) that turns a fence on `side` by the
/// angle error `e`: increasing the angle to `+y` turns a left fence clockwise, a right one
/// counter-clockwise.
pub(super) fn world_turn(side: Side, e: f64) -> f64 {
    match side {
        Side::Left => -e,
        Side::Right => e,
    }
}

/// Fence `i`'s tail polyline (belt coordinates) turned by the angle error `e` about the
/// fence's anchor with the fence (empty for a straight fence).
pub(super) fn tail_points_at(design: &FenceDesign, i: usize, e: f64) -> Vec<Vec2> {
    let f = &design.fences[i];
    let Some(t) = &f.tail else {
        return Vec::new();
    };
    let points = t.polyline.iter().map(|&(x, y)| Vec2::new(x, y));
    if e == 0.0 {
        // Exactly the file's points.
        return points.collect();
    }
    let anchor = line_of(design, i).anchor;
    let turn = world_turn(f.side, e);
    points.map(|p| anchor + rotate(p - anchor, turn)).collect()
}

/// The chords of fence `i`'s tail as lines (none for a straight fence), turned by the angle
/// error `e` about the fence's anchor.
pub(super) fn tail_chords_at(design: &FenceDesign, i: usize, e: f64) -> Vec<(usize, Line)> {
    let f = &design.fences[i];
    tail_points_at(design, i, e)
        .windows(2)
        .filter_map(|w| {
            let (p, q) = (w[0], w[1]);
            let len = (q - p).norm();
            if len <= 0.0 {
                return None;
            }
            let t = (q - p) / len;
            // The part's side: to the right of the chord's direction on the left rail, to
            // the left on the right rail (as for the straight section).
            let n = match f.side {
                Side::Left => Vec2::new(t.y, -t.x),
                Side::Right => Vec2::new(-t.y, t.x),
            };
            Some((
                i,
                Line {
                    anchor: p,
                    t,
                    n,
                    len,
                },
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fences::sim::failure::SimFailure;
    use crate::fences::tail::TailShape;

    /// A 10 × 10 square about its centre against a left fence at 30° whose anchor is at
    /// the origin.
    fn setup() -> (Vec<Vec2>, Belt<'static>) {
        let hull: &'static [Vec2] = Box::leak(Box::new([
            Vec2::new(-5.0, -5.0),
            Vec2::new(5.0, -5.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(-5.0, 5.0),
        ]));
        let b = 30f64.to_radians();
        let (sb, cb) = b.sin_cos();
        let line = Line {
            anchor: Vec2::zeros(),
            t: Vec2::new(sb, cb),
            n: Vec2::new(cb, -sb),
            len: 100.0,
        };
        let belt = Belt::new(hull, 200.0, vec![line], Vec::new(), 1e-9);
        (hull.to_vec(), belt)
    }

    fn crossed(r: Result<(), SimFailure>) -> bool {
        matches!(
            r,
            Err(SimFailure::AtFence { ref failure, .. })
                if matches!(**failure, SimFailure::FenceCrossed { .. })
        )
    }

    #[test]
    fn a_part_through_a_fence_is_caught_and_one_flush_or_past_its_end_is_not() {
        let (_, belt) = setup();
        let l = belt.lines[0];
        // Flush: an edge on the fence's line, the square turned to match the fence.
        let th = -30f64.to_radians();
        let at = l.anchor + l.t * 50.0;
        let flush = at + l.n * 5.0;
        assert!(!crossed(belt.check(flush, th, 0, Step::Slide)));
        // Pushed 0.1 through it.
        let through = at + l.n * 4.9;
        assert!(crossed(belt.check(through, th, 0, Step::Slide)));
        // Wholly beyond the line, past the fence's end along it (downstream on the same
        // rail): not through the segment.
        let past = l.anchor + l.t * 130.0 - l.n * 20.0;
        assert!(!crossed(belt.check(past, th, 0, Step::Slide)));
        // Wholly beyond the line within its length is also not a crossing at this step
        // (it would have straddled the segment before).
        let beyond = at - l.n * 20.0;
        assert!(!crossed(belt.check(beyond, th, 0, Step::Slide)));
    }

    fn rectangle_design() -> FenceDesign {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("strategies")
            .join("rectangle.fences.ron");
        crate::fences::file::read(path).unwrap()
    }

    /// A fence set `e` off turns about its anchor, its tail with it: the tip where an
    /// explicit rotation of the stated tip about the anchor puts it (about `L cos β · e`
    /// across the belt: further into the belt on either rail at `e > 0`), the tail's turned
    /// polyline starting at that tip and ending where the shape with every tangent angle
    /// shifted by `e` ends from it (the arcs' formula, not the rotation).
    #[test]
    fn a_fence_set_off_its_angle_turns_about_its_anchor_with_its_tail() {
        let d = rectangle_design();
        let sides: Vec<Side> = d.fences.iter().map(|f| f.side).collect();
        assert!(sides.contains(&Side::Left) && sides.contains(&Side::Right));
        let e = d.angle_tolerance_deg.to_radians();
        assert!(e > 0.0);
        for (i, f) in d.fences.iter().enumerate() {
            let nominal = line_of(&d, i);
            let set = line_at(&d, i, e);
            assert_eq!(set.anchor, nominal.anchor);
            assert_eq!(set.len, nominal.len);
            let r = nominal.t * nominal.len;
            // Clockwise on the left rail, counter-clockwise on the right (written out).
            let (sn, cs) = e.sin_cos();
            let turned = match f.side {
                Side::Left => Vec2::new(r.x * cs + r.y * sn, -r.x * sn + r.y * cs),
                Side::Right => Vec2::new(r.x * cs - r.y * sn, r.x * sn + r.y * cs),
            };
            let tip = set.anchor + set.t * set.len;
            assert!(
                (tip - (nominal.anchor + turned)).norm() < 1e-9 * f.length,
                "fence {i}: tip {tip:?}"
            );
            // Into the belt by about L cos β · e, upstream by about L sin β · e.
            let b = f.angle_deg.to_radians();
            let into = match f.side {
                Side::Left => tip.x - (nominal.anchor + r).x,
                Side::Right => (nominal.anchor + r).x - tip.x,
            };
            assert!(
                (into / (f.length * b.cos() * e) - 1.0).abs() < 0.01,
                "fence {i}: {into} into the belt"
            );
            assert!((nominal.anchor + r).y - tip.y > 0.99 * f.length * b.sin() * e);
            // The part's side turns with the fence.
            assert!((set.n.dot(&set.t)).abs() < 1e-12);
            assert!((set.n - rotate(nominal.n, world_turn(f.side, e))).norm() < 1e-12);
            let Some(t) = &f.tail else { continue };
            let points = tail_points_at(&d, i, e);
            assert_eq!(points.len(), t.polyline.len());
            assert!(
                (points[0] - tip).norm() < 1e-6,
                "fence {i}: tail starts off the tip"
            );
            let shape = TailShape::from_tail(f.side, t).unwrap().rotated(e);
            assert!((shape.start_angle() - b - e).abs() < 1e-9);
            let arcs = shape.points(tip);
            for (k, (p, q)) in points.iter().zip(&arcs).enumerate() {
                assert!(
                    (p - q).norm() < 1e-6,
                    "fence {i}, point {k}: {p:?} vs {q:?}"
                );
            }
            let end = shape.point_at(tip, shape.end_angle());
            assert!((end - *points.last().unwrap()).norm() < 1e-6);
            // Nominal: exactly the file's points and lines.
            let file: Vec<Vec2> = t.polyline.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            assert_eq!(tail_points_at(&d, i, 0.0), file);
            let chords = tail_chords_at(&d, i, e);
            assert_eq!(chords.len(), file.len() - 1);
            assert!((chords[0].1.anchor - tip).norm() < 1e-6);
        }
        let belt = Belt::of(&d, &[], 1e-9, &[e, -e]);
        assert_eq!(belt.lines[0].t, line_at(&d, 0, e).t);
        assert_eq!(belt.lines[1].t, line_at(&d, 1, -e).t);
        assert_ne!(belt.lines[0].t, line_of(&d, 0).t);
    }

    /// The per-step check uses the fence as set: a square flush on a left fence near its
    /// tip is through the fence turned by `+e` (which swings into the part's side by
    /// `s · e` there) and clear of it turned by `−e`.
    #[test]
    fn the_checks_use_the_fence_as_set() {
        let (hull, mut belt) = setup();
        let nominal = belt.lines[0];
        let th = -30f64.to_radians();
        let flush = nominal.anchor + nominal.t * 90.0 + nominal.n * 5.0;
        assert!(!crossed(belt.check(flush, th, 0, Step::Slide)));
        let e = 0.5f64.to_radians();
        for (err, through) in [(e, true), (-e, false)] {
            let turn = world_turn(Side::Left, err);
            belt.lines[0] = Line {
                anchor: nominal.anchor,
                t: rotate(nominal.t, turn),
                n: rotate(nominal.n, turn),
                len: nominal.len,
            };
            assert_eq!(
                crossed(belt.check(flush, th, 0, Step::Slide)),
                through,
                "{err}"
            );
            // As deep as the turn puts the fence into the part at its nearest corner.
            let deep = hull
                .iter()
                .map(|q| belt.lines[0].h(flush + rotate(*q, th)))
                .fold(f64::INFINITY, f64::min);
            assert!(if through { deep < -0.5 } else { deep >= -1e-9 }, "{deep}");
        }
    }
}
