//! The quasi-static alignment against a fence in the world frame, step by step.

use crate::angle;
use crate::fences::sim::failure::{SimFailure, Step};
use crate::fences::sim::world::{cross, Belt, Line};
use crate::geometry::hull::edge_normal;
use crate::math::{rotate, rotate_sc, Vec2};
use crate::mechanics::stepper::{self, Frame, StepFailure};
use crate::mechanics::support::Support;
use crate::tol::Tolerances;

/// The outcome of an alignment in the world.
pub(super) struct Aligned {
    pub(super) cm: Vec2,
    pub(super) theta: f64,
    pub(super) travel: f64,
    /// The contact's largest distance along the fence.
    pub(super) max_s: f64,
}

/// The belt frame of the stepper: fence `k` fixed, the belt carrying the part along `+y`
/// until it touches the fence again after every rotation step; every step checks that the
/// contact lies on the fence (`0 ≤ s ≤ L`) and the part on the belt ([`Belt::check`]).
struct BeltFrame<'a, 'b> {
    belt: &'a Belt<'b>,
    k: usize,
    line: Line,
    /// The fence's direction angle in the convention of `cor_from`.
    d_ang: f64,
    sin_b: f64,
    /// The contact's largest distance along the fence.
    max_s: f64,
}

impl BeltFrame<'_, '_> {
    fn on_fence(&mut self, i: usize, cm: Vec2, th: f64) -> Result<(), SimFailure> {
        let line = self.line;
        let s = line.s(cm + rotate(self.belt.hull[i], th));
        self.max_s = self.max_s.max(s);
        if !(s >= -self.belt.eps && s <= line.len + self.belt.eps) {
            return Err(SimFailure::at(
                self.k,
                SimFailure::ContactLeaves {
                    along: s,
                    len: line.len,
                },
            ));
        }
        Ok(())
    }
}

impl Frame for BeltFrame<'_, '_> {
    type Error = SimFailure;
    fn body(&self) -> &[Vec2] {
        self.belt.hull
    }
    fn face_angle(&self) -> f64 {
        self.d_ang
    }
    fn heights(&self, cm: Vec2, th: f64) -> Vec<f64> {
        self.belt
            .hull
            .iter()
            .map(|v| self.line.h(cm + rotate(*v, th)))
            .collect()
    }
    fn torque(&self, j: usize, th: f64) -> f64 {
        cross(rotate(self.belt.hull[j], th), self.line.n)
    }
    fn facing_normal(&self, th: f64) -> f64 {
        let n = self.line.n;
        angle::normalize((-n).y.atan2((-n).x) - th)
    }
    fn edge_normal(&self, e: usize) -> f64 {
        edge_normal(self.belt.hull, e)
    }
    fn catch_up(&mut self, cm: &mut Vec2, th: f64) -> f64 {
        // The belt carries the part until it touches the fence again.
        let (sn, cs) = th.sin_cos();
        let h = self
            .belt
            .hull
            .iter()
            .map(|v| self.line.h(*cm + rotate_sc(*v, sn, cs)))
            .fold(f64::INFINITY, f64::min);
        let dt = h / self.sin_b;
        cm.y += dt;
        dt
    }
    fn observe(&mut self, i: usize, cm: Vec2, th: f64, _: f64, _: f64) -> Result<(), SimFailure> {
        self.on_fence(i, cm, th)?;
        self.belt.check(cm, th, self.k, Step::Alignment)
    }
    fn switched(&mut self, i: usize, cm: Vec2, th: f64) -> Result<(), SimFailure> {
        self.on_fence(i, cm, th)
    }
    fn fail(&self, failure: StepFailure) -> SimFailure {
        SimFailure::at(
            self.k,
            match failure {
                StepFailure::ManyContacts => SimFailure::ManyContacts,
                StepFailure::UnstableEquilibrium => SimFailure::UnstableEquilibrium,
                StepFailure::Cor(e) => SimFailure::AlignmentCor(e),
                StepFailure::NoTorque { .. } => SimFailure::NoTorque,
                StepFailure::NoConvergence { .. } => SimFailure::NoStableEdge,
            },
        )
    }
}

/// The quasi-static alignment against fence `k` in the world frame (fence fixed, belt
/// carrying the part along `+y`), from the first contact (`cm`, `theta`): the stepper of
/// [`crate::mechanics::simulate::simulate`] ([`stepper::push`]) in the belt frame, each
/// step turning the part by at most `max_step` about the energy-minimizing COR of the
/// support for the contact's force, then moving it with the belt until it touches the
/// fence again. Every step checks that the contact lies on the fence (`0 ≤ s ≤ L`) and the
/// part on the belt ([`Belt::check`]).
pub(super) fn align(
    belt: &Belt,
    k: usize,
    support: &Support,
    cm: Vec2,
    th: f64,
    max_step: f64,
    tol: &Tolerances,
) -> Result<Aligned, SimFailure> {
    let line = belt.lines[k];
    let n = line.n;
    // The fence's direction in the convention of `cor_from` (force = direction turned −90°).
    let d = Vec2::new(-n.y, n.x);
    let mut frame = BeltFrame {
        belt,
        k,
        line,
        d_ang: d.y.atan2(d.x),
        sin_b: -n.y,
        max_s: f64::NEG_INFINITY,
    };
    let s = stepper::push(&mut frame, support, cm, th, f64::INFINITY, max_step, tol)?;
    Ok(Aligned {
        cm: s.p,
        theta: s.theta,
        travel: s.advance,
        max_s: frame.max_s,
    })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{PI, TAU};

    use rand::Rng;

    use super::*;
    use crate::fences::belt::Side;
    use crate::fences::sim::steps::ALIGN_STEP;
    use crate::mechanics::sample::chunk_rng;
    use crate::mechanics::simulate::{simulate_part, SimOptions};
    use crate::mechanics::support::SupportSampler;
    use crate::testing::rect;

    /// The one stepper in the belt frame against the same stepper in the paper frame
    /// ([`simulate_part`]) from the same start, both rails, random tripods: the same
    /// rotation and the same belt travel (to 1e-7 relative: the belt frame works in world
    /// coordinates hundreds of millimetres from the origin and catches up by moving the
    /// part, the paper frame by moving the fence).
    #[test]
    fn the_belt_frame_and_the_paper_frame_agree() {
        let p = rect();
        let tol = Tolerances::default();
        let poly: Vec<Vec2> = p.vertices_about_cm();
        let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
        let mut compared = 0;
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            for beta_deg in [20.0f64, 40.0] {
                let beta = beta_deg.to_radians();
                let (sb, cb) = beta.sin_cos();
                let w = 2000.0;
                let line = match side {
                    Side::Left => Line {
                        anchor: Vec2::new(0.0, 0.0),
                        t: Vec2::new(sb, cb),
                        n: Vec2::new(cb, -sb),
                        len: 1e4,
                    },
                    Side::Right => Line {
                        anchor: Vec2::new(w, 0.0),
                        t: Vec2::new(-sb, cb),
                        n: Vec2::new(-cb, -sb),
                        len: 1e4,
                    },
                };
                let belt = Belt::new(
                    p.hull(),
                    w,
                    vec![line],
                    Vec::new(),
                    crate::tol::BELT_SIM_LENGTH * p.radius(),
                );
                let phi = side.push_angle(beta);
                let alpha = side.alpha(beta);
                for i in 0..20 {
                    let mut rng = chunk_rng(3, 100 * k + i);
                    let s = sampler.tripod(&mut rng).unwrap();
                    let theta: f64 = rng.random_range(0.0..TAU);
                    // Touching the fence well inside it, far from both rails.
                    let mid = line.anchor + line.t * 600.0;
                    let mh = p
                        .hull()
                        .iter()
                        .map(|h| line.n.dot(&rotate(*h, theta)))
                        .fold(f64::INFINITY, f64::min);
                    let cm = mid - line.n * mh;
                    let psi = angle::normalize(phi + PI - theta);
                    let opts = SimOptions {
                        max_step: ALIGN_STEP,
                        record: false,
                    };
                    let Ok(want) = simulate_part(p.hull(), &s, psi, alpha, &opts, &tol) else {
                        continue;
                    };
                    let got = align(&belt, 0, &s, cm, theta, ALIGN_STEP, &tol).unwrap();
                    assert!(
                        (got.theta - theta - want.rotation).abs() < 1e-9,
                        "rotation {} vs {}",
                        got.theta - theta,
                        want.rotation
                    );
                    assert!(
                        (got.travel - want.advance).abs() <= 1e-7 * want.advance.max(1.0),
                        "travel {} vs {}",
                        got.travel,
                        want.advance
                    );
                    compared += 1;
                }
            }
        }
        assert!(compared >= 60, "{compared} compared");
    }
}
