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

pub(super) fn line_of(design: &FenceDesign, i: usize) -> Line {
    let f = &design.fences[i];
    let b = f.angle_deg.to_radians();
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
}

impl Belt<'_> {
    pub(super) fn world(&self, cm: Vec2, th: f64) -> Vec<Vec2> {
        self.hull.iter().map(|h| cm + rotate(*h, th)).collect()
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
        let (sn, cs) = th.sin_cos();
        for (j, q) in self.hull.iter().enumerate() {
            let q = cm + rotate_sc(*q, sn, cs);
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
        let world: Vec<Vec2> = self
            .hull
            .iter()
            .map(|q| cm + rotate_sc(*q, sn, cs))
            .collect();
        let segments = self
            .lines
            .iter()
            .enumerate()
            .chain(self.tail_chords.iter().map(|(k, l)| (*k, l)));
        // The hull's box: a segment wholly outside it cannot pass through the hull, and
        // most of the tails' chords are far from the part at any step.
        let (mut lo, mut hi) = (world[0], world[0]);
        for q in &world {
            lo = lo.inf(q);
            hi = hi.sup(q);
        }
        for (k, l) in segments {
            let end = l.anchor + l.t * l.len;
            if l.anchor.x.max(end.x) < lo.x
                || l.anchor.x.min(end.x) > hi.x
                || l.anchor.y.max(end.y) < lo.y
                || l.anchor.y.min(end.y) > hi.y
            {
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

/// The chords of fence `i`'s tail as lines (none for a straight fence).
pub(super) fn tail_chords_of(design: &FenceDesign, i: usize) -> Vec<(usize, Line)> {
    let f = &design.fences[i];
    let Some(t) = &f.tail else {
        return Vec::new();
    };
    t.polyline
        .windows(2)
        .filter_map(|w| {
            let (p, q) = (Vec2::new(w[0].0, w[0].1), Vec2::new(w[1].0, w[1].1));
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
        let belt = Belt {
            hull,
            width: 200.0,
            lines: vec![line],
            tail_chords: Vec::new(),
            eps: 1e-9,
        };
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
}
