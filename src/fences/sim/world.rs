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
            for (k, l) in self.lines.iter().enumerate() {
                let s = l.s(q);
                if s >= self.eps
                    && s <= l.len - self.eps
                    && l.h(q) < -BELT_SIM_CROSSING_FACTOR * self.eps
                {
                    // Through the fence only when the part's edge through `q` also crossed
                    // it: a vertex beyond the fence's line with the part on the other side.
                    return Err(SimFailure::at(
                        fence,
                        SimFailure::FenceCrossed {
                            step,
                            vertex: j,
                            fence: k + 1,
                            behind: -l.h(q),
                            along: s,
                        },
                    ));
                }
            }
        }
        Ok(())
    }
}
