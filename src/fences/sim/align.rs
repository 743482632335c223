//! The quasi-static alignment against a fence in the world frame, step by step.

use std::f64::consts::TAU;

use crate::angle;
use crate::fences::sim::failure::{SimFailure, Step};
use crate::fences::sim::world::{cross, rot, rot_sc, Belt};
use crate::geometry::hull::edge_normal;
use crate::math::Vec2;
use crate::mechanics::cor::cor_from;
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

/// The quasi-static alignment against fence `k` in the world frame (fence fixed, belt
/// carrying the part along `+y`), from the first contact (`cm`, `theta`): each step turns
/// the part by at most `max_step` about the energy-minimizing COR of the support for the
/// contact's force (the same solver and predictor as
/// [`crate::mechanics::simulate::simulate`]), then moves it with the belt until it
/// touches the fence again. Every step checks that the contact lies on the fence
/// (`0 ≤ s ≤ L`) and the part on the belt ([`Belt::check`]).
pub(super) fn align(
    belt: &Belt,
    k: usize,
    support: &Support,
    mut cm: Vec2,
    mut th: f64,
    max_step: f64,
    tol: &Tolerances,
) -> Result<Aligned, SimFailure> {
    let line = belt.lines[k];
    let hull = belt.hull;
    let m = hull.len();
    let n = line.n;
    // The fence's direction in the convention of `cor_from` (force = direction turned −90°).
    let d = Vec2::new(-n.y, n.x);
    let d_ang = d.y.atan2(d.x);
    let sin_b = -n.y;
    let scale = hull.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let eps = tol.length * scale;
    let at = |failure: SimFailure| SimFailure::at(k, failure);
    let heights =
        |cm: Vec2, th: f64| -> Vec<f64> { hull.iter().map(|v| line.h(cm + rot(*v, th))).collect() };
    let sense_of = |j: usize, th: f64| -> f64 {
        let t = cross(rot(hull[j], th), n);
        if t > 0.0 {
            1.0
        } else if t < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let hs = heights(cm, th);
    let dmin = hs.iter().copied().fold(f64::INFINITY, f64::min);
    let close: Vec<usize> = (0..m).filter(|&j| hs[j] <= dmin + eps).collect();
    let mut i;
    let sense;
    match close[..] {
        [j] => {
            i = j;
            sense = sense_of(j, th);
        }
        [j, l] => {
            let (e, f) = if (j + 1) % m == l { (j, l) } else { (l, j) };
            let (se, sf) = (sense_of(e, th), sense_of(f, th));
            if se * sf < 0.0 {
                // Already flush on a stable edge.
                return Ok(Aligned {
                    cm,
                    theta: th,
                    travel: 0.0,
                    max_s: f64::NEG_INFINITY,
                });
            }
            if sf < 0.0 || (se < 0.0 && sf <= 0.0) {
                i = f;
                sense = -1.0;
            } else {
                i = e;
                sense = 1.0;
            }
        }
        _ => return Err(at(SimFailure::ManyContacts)),
    }
    if sense == 0.0 {
        return Err(at(SimFailure::UnstableEquilibrium));
    }
    let psi_of = |th: f64| angle::normalize((-n).y.atan2((-n).x) - th);
    let to_flush = |i: usize, sense: f64, th: f64| -> f64 {
        let e = if sense < 0.0 { i } else { (i + m - 1) % m };
        let nu = edge_normal(hull, e);
        let psi = psi_of(th);
        if sense < 0.0 {
            angle::normalize(nu - psi)
        } else {
            angle::normalize(psi - nu)
        }
    };
    let mut max_s = f64::NEG_INFINITY;
    let mut on_fence = |i: usize, cm: Vec2, th: f64| -> Result<(), SimFailure> {
        let s = line.s(cm + rot(hull[i], th));
        max_s = max_s.max(s);
        if !(s >= -belt.eps && s <= line.len + belt.eps) {
            return Err(at(SimFailure::ContactLeaves {
                along: s,
                len: line.len,
            }));
        }
        Ok(())
    };
    let mut left_flush = to_flush(i, sense, th);
    let mut travel = 0.0;
    let mut prev: Option<(Vec2, f64)> = None;
    let mut start: Option<Vec2> = None;
    let budget = ((2.0 * TAU / max_step).ceil() as usize).saturating_mul(2) + 4 * m + 16;
    for _ in 0..budget {
        let dth = max_step.min(left_flush.max(0.0));
        let reached = dth >= left_flush;
        if dth > 0.0 {
            let sol = cor_from(support, hull[i], d_ang - th, start, tol)
                .map_err(|e| at(SimFailure::AlignmentCor(e)))?;
            let Some(r) = sol.cor else {
                return Err(at(SimFailure::NoTorque));
            };
            start = Some(r);
            let r_use = match prev {
                Some((rp, hp)) => r + (r - rp) * (0.5 * dth / hp),
                None => r,
            };
            prev = Some((r, dth));
            let pc = cm + rot(r_use, th);
            cm = pc + rot(cm - pc, sense * dth);
            th += sense * dth;
            // The belt carries the part until it touches the fence again.
            let (sn, cs) = th.sin_cos();
            let h = hull
                .iter()
                .map(|v| line.h(cm + rot_sc(*v, sn, cs)))
                .fold(f64::INFINITY, f64::min);
            let dt = h / sin_b;
            cm.y += dt;
            travel += dt;
            on_fence(i, cm, th)?;
            belt.check(cm, th, k, Step::Alignment)?;
        }
        if reached {
            let next = if sense < 0.0 {
                (i + 1) % m
            } else {
                (i + m - 1) % m
            };
            if sense_of(next, th) * sense > 0.0 {
                i = next;
                on_fence(i, cm, th)?;
                left_flush = to_flush(i, sense, th);
                prev = None;
                start = None;
                continue;
            }
            return Ok(Aligned {
                cm,
                theta: th,
                travel,
                max_s,
            });
        }
        left_flush -= dth;
    }
    Err(at(SimFailure::NoStableEdge))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use rand::Rng;

    use super::*;
    use crate::fences::belt::Side;
    use crate::fences::sim::steps::ALIGN_STEP;
    use crate::fences::sim::world::Line;
    use crate::geometry::polygon::Part;
    use crate::mechanics::sample::chunk_rng;
    use crate::mechanics::simulate::{simulate_part, SimOptions};
    use crate::mechanics::support::SupportSampler;

    fn rect() -> Part {
        let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
        crate::geometry::polygon::test_part("rect", &v, &Tolerances::default())
    }

    /// The belt-frame alignment stepper against the library's quasi-static simulator
    /// ([`simulate_part`], paper frame) from the same start, both rails, random tripods:
    /// the same rotation and the same belt travel (to 1e-7 relative: the stepper works in
    /// world coordinates hundreds of millimetres from the origin).
    #[test]
    fn the_belt_stepper_is_the_quasi_static_simulator() {
        let p = rect();
        let tol = Tolerances::default();
        let poly: Vec<Vec2> = p
            .vertices()
            .iter()
            .map(|v| v - p.center_of_mass())
            .collect();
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
                let belt = Belt {
                    hull: p.hull(),
                    width: w,
                    lines: vec![line],
                    eps: crate::tol::BELT_SIM_LENGTH * p.radius(),
                };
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
                        .map(|h| line.n.dot(&rot(*h, theta)))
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
