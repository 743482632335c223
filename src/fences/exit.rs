//! Leaving a fence's tip: the bound on the exit turn and a quasi-static simulation of it.
//!
//! The derivation is in the [parent module's docs](super) (*Leaving the tip*): once the
//! CM's foot `F` on the flush edge has passed the tip, the tip alone pushes the edge and the
//! part turns, monotonically, towards the belt's direction of motion; its rate
//! `sin α' / (α⃗'·(c − r))` vanishes when the edge is parallel to the motion, so the turn is
//! less than the fence angle `β`.
//!
//! [`simulate_exit`] checks it without that argument: the tip is a point pusher moving along
//! `−y` in the belt frame; each step turns the part by a small angle about the
//! energy-minimizing COR of the support ([`crate::mechanics::cor::cor_from`], the same
//! solver as the alignment simulator), in the sense of the contact force's torque about the
//! CM, then advances the tip until it touches the edge again (geometry only, no lever-arm
//! formula). It stops when the tip passes the edge's trailing end `A` and reports the turn,
//! and whether the tip's motion then points into the part's corner at `A` (the tip would
//! catch the next edge).

use crate::angle;
use crate::fences::belt::Side;
use crate::geometry::hull::edge_normal;
use crate::math::{rotate, Vec2};
use crate::mechanics::cor::cor_from;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::support::Support;
use crate::tol::Tolerances;
use crate::tol::{
    DIVISION_FLOOR, EXIT_BISECTION_RELATIVE, EXIT_FOOT_NUDGE, EXIT_MEET_DENOMINATOR, EXIT_MIN_STEP,
    EXIT_PARALLEL_EDGE, EXIT_TORQUE_FACTOR,
};

/// The bound on the exit turn of a fence at angle `beta` (radians): `β` (module docs).
pub fn exit_turn_bound(beta: f64) -> f64 {
    beta
}

/// The outcome of a simulated exit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExitSim {
    /// The turn, radians, positive in the rail's exit sense.
    pub turn: f64,
    /// The world orientation when the tip leaves the edge.
    pub orientation: f64,
    /// The CM relative to the tip when it leaves (belt frame).
    pub cm_from_tip: Vec2,
    /// Belt travel during the exit.
    pub travel: f64,
    /// The tip's motion points into the corner at `A`: it would push the next edge.
    pub caught: bool,
    /// Steps taken.
    pub steps: usize,
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Simulates the exit of a part (hull about the CM, counter-clockwise, part frame) flush on
/// hull edge `edge` against a fence on rail `side` at angle `beta`, supported by `support`,
/// from the moment the tip is at `start` (a fraction in `(0, 1)`) of the way from the CM's
/// foot `F` to the trailing end `A` of the edge. `max_step` is the largest turn per step
/// (radians).
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] for an edge whose foot is not inside it (not a
/// stable edge) or a bad step; the COR solver's errors.
#[allow(clippy::too_many_arguments)]
pub fn simulate_exit(
    hull: &[Vec2],
    support: &Support,
    edge: usize,
    side: Side,
    beta: f64,
    start: f64,
    max_step: f64,
    tol: &Tolerances,
) -> Result<ExitSim, MechanicsError> {
    simulate_exit_observed(
        hull,
        support,
        edge,
        side,
        beta,
        start,
        max_step,
        tol,
        &mut |_, _| {},
    )
}

/// [`simulate_exit`], calling `observe(rotation, cm_from_tip)` at the start and after every
/// step: the part's rotation since the start (radians, counter-clockwise positive, world)
/// and the CM relative to the tip (belt frame, which differs from the world by a
/// translation only). The belt simulation ([`super::sim`]) checks the part's geometry
/// against the rails and the fence with it.
///
/// # Errors
///
/// As [`simulate_exit`].
#[allow(clippy::too_many_arguments)]
pub fn simulate_exit_observed(
    hull: &[Vec2],
    support: &Support,
    edge: usize,
    side: Side,
    beta: f64,
    start: f64,
    max_step: f64,
    tol: &Tolerances,
    observe: &mut dyn FnMut(f64, Vec2),
) -> Result<ExitSim, MechanicsError> {
    let m = hull.len();
    let (p0, p1) = (hull[edge], hull[(edge + 1) % m]);
    let nu = edge_normal(hull, edge);
    let nu_v = angle::unit(nu);
    let h = nu_v.dot(&p0);
    let foot = nu_v * h;
    let (a_pt, a_idx) = match side {
        Side::Left => (p1, (edge + 1) % m),
        Side::Right => (p0, edge),
    };
    let fa = a_pt - foot;
    let len_fa = fa.norm();
    let dir = fa / len_fa;
    if !(len_fa > 0.0 && (p1 - p0).dot(&(foot - p0)) > 0.0 && (p0 - p1).dot(&(foot - p1)) > 0.0) {
        return Err(MechanicsError::InvalidParameter {
            name: "edge",
            requirement: "a stable edge (the CM's foot strictly inside it)",
            value: edge as f64,
        });
    }
    if !(max_step.is_finite() && max_step > 0.0 && start > 0.0 && start < 1.0) {
        return Err(MechanicsError::InvalidParameter {
            name: "step",
            requirement: "finite and positive, start in (0, 1)",
            value: max_step,
        });
    }
    let edge_angle_body = {
        let e = p1 - p0;
        e.y.atan2(e.x)
    };
    // Flush: the outward normal in the world opposes the fence's normal into the part.
    let out_world = match side {
        Side::Left => std::f64::consts::PI - beta,
        Side::Right => beta,
    };
    let theta0 = out_world - nu;
    let mut th = theta0;
    let mut tip = Vec2::zeros();
    let c0 = foot + dir * (start * len_fa);
    let mut p = tip - rotate(c0, th);
    let mut travel = 0.0;
    let mut start_cor: Option<Vec2> = None;
    let mut steps = 0;
    let down = Vec2::new(0.0, -1.0);
    let budget = 400_000;
    let scale = hull.iter().map(|v| v.norm()).fold(0.0, f64::max);
    observe(0.0, p - tip);
    // Where the tip meets the edge's line after turning by `dth` about `r_w` from (p, th):
    // the tip's advance and the contact's distance from the foot along `dir`.
    let meet =
        |p: Vec2, th: f64, tip: Vec2, r_w: Vec2, dth: f64| -> Option<(Vec2, f64, f64, f64)> {
            let p1 = r_w + rotate(p - r_w, dth);
            let th1 = th + dth;
            let n_w = rotate(nu_v, th1);
            let q = p1 + rotate(p0, th1);
            let denom = n_w.dot(&down);
            if denom.abs() <= EXIT_MEET_DENOMINATOR {
                return None;
            }
            let x = -n_w.dot(&(tip - q)) / denom;
            let tip1 = tip + down * x;
            let along1 = (rotate(tip1 - p1, -th1) - foot).dot(&dir);
            Some((p1, th1, x, along1))
        };
    let mut left_at_a = false;
    loop {
        if left_at_a {
            break;
        }
        if steps >= budget {
            return Err(MechanicsError::NoConvergence {
                solver: "exit simulator",
                reason: format!("the tip did not leave the edge after {steps} steps"),
            });
        }
        steps += 1;
        let c_b = rotate(tip - p, -th);
        let along = (c_b - foot).dot(&dir);
        if along >= len_fa {
            // The tip met the edge's line beyond `A`: it left the part when it passed `A`
            // (the part does not move without the tip's push).
            let a_world = p + rotate(a_pt, th);
            travel -= a_world.y - tip.y;
            tip.y = a_world.y;
            break;
        }
        let n_in_world = rotate(-nu_v, th);
        // Edge parallel to the motion: the tip slides to A without pushing.
        if n_in_world.y.abs() < EXIT_PARALLEL_EDGE {
            let a_world = p + rotate(a_pt, th);
            travel += tip.y - a_world.y;
            tip.y = a_world.y;
            observe(th - theta0, p - tip);
            break;
        }
        let torque = cross(tip - p, n_in_world);
        if torque.abs() <= tol.length * scale * EXIT_TORQUE_FACTOR {
            // At the foot: nudge the contact towards A by sliding.
            let slide = EXIT_FOOT_NUDGE * scale;
            let shift = rotate(dir, th) * slide;
            p -= shift;
            continue;
        }
        let sense = torque.signum();
        let sol = cor_from(support, c_b, edge_angle_body, start_cor, tol)?;
        let Some(r_b) = sol.cor else {
            return Err(MechanicsError::InvalidParameter {
                name: "contact",
                requirement: "a force with a torque about the CM",
                value: along,
            });
        };
        start_cor = Some(r_b);
        let r_w = p + rotate(r_b, th);
        // Turn by a step, then advance the tip along −y until it meets the edge line again;
        // a step that would need the tip to move back overshoots the turn the push drives
        // (the edge is close to parallel to the motion): halve it.
        // Far CORs (k small: r_tip = a²/k) move the part a lot per radian: keep every step's
        // displacement of the CM below 4 max_step (1/200 at the default 1/800) of the
        // part's size as well.
        let mut step = max_step.min(4.0 * max_step * scale / r_b.norm().max(DIVISION_FLOOR));
        let mut moved = false;
        while step >= EXIT_MIN_STEP {
            let dth = sense * step;
            if let Some((p1, th1, x, along1)) = meet(p, th, tip, r_w, dth) {
                if along1 < 0.0 {
                    // The turn would carry the contact back past the foot: there the torque
                    // vanishes and the part translates (the COR at infinity, k → 0). Move it
                    // along the force by the tip's normal advance; the tip slides on the
                    // edge towards `A`.
                    let n_in = rotate(-nu_v, th);
                    let dx = step * scale;
                    let v = n_in * (down.dot(&n_in) * dx);
                    p += v;
                    tip += down * dx;
                    travel += dx;
                    moved = true;
                    break;
                }
                if x >= 0.0 && along1 >= len_fa {
                    // The contact would pass `A` within this step: the tip leaves the part
                    // at `A`. Bisect the step for the turn at which the contact is at `A`
                    // (the part does not move once the tip has left it).
                    let (mut lo, mut hi) = (0.0, step);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        match meet(p, th, tip, r_w, sense * mid) {
                            Some((_, _, _, a1)) if a1 < len_fa => lo = mid,
                            _ => hi = mid,
                        }
                        if hi - lo <= EXIT_BISECTION_RELATIVE * step.max(DIVISION_FLOOR) {
                            break;
                        }
                    }
                    if let Some((p2, th2, x2, _)) = meet(p, th, tip, r_w, sense * hi) {
                        p = p2;
                        th = th2;
                        tip += down * x2.max(0.0);
                        travel += x2.max(0.0);
                    } else {
                        p = p1;
                        th = th1;
                        tip += down * x;
                        travel += x;
                    }
                    moved = true;
                    left_at_a = true;
                    break;
                }
                if x >= 0.0 {
                    p = p1;
                    th = th1;
                    tip += down * x;
                    travel += x;
                    moved = true;
                    break;
                }
            }
            step *= 0.5;
        }
        if !moved {
            // Stalled with the edge along the motion: the tip slides to `A` without turning
            // the part further.
            let a_world = p + rotate(a_pt, th);
            travel += tip.y - a_world.y;
            tip.y = a_world.y;
            observe(th - theta0, p - tip);
            break;
        }
        observe(th - theta0, p - tip);
    }
    let turn = (th - theta0) * side.exit_sense();
    // Released at A? The tip's motion relative to the part, −y in the body frame.
    let w = rotate(down, -th);
    let prev = hull[(a_idx + m - 1) % m] - hull[a_idx];
    let next = hull[(a_idx + 1) % m] - hull[a_idx];
    let caught = cross(next, w) > 0.0 && cross(w, prev) > 0.0;
    Ok(ExitSim {
        turn,
        orientation: th,
        cm_from_tip: p - tip,
        travel,
        caught,
        steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::sample::chunk_rng;
    use crate::mechanics::support::SupportSampler;
    use crate::testing::rect;

    /// The exit turn of every edge of a rectangle, both rails, uniform and corner supports,
    /// starts near the foot: in the rail's sense, never beyond `β`, never caught.
    #[test]
    fn exit_turn_stays_within_the_fence_angle() {
        let p = rect();
        let tol = Tolerances::default();
        let poly: Vec<Vec2> = p.vertices_about_cm();
        let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
        let mut worst: f64 = 0.0;
        for (j, beta) in [20f64, 35.0].into_iter().enumerate() {
            let beta = beta.to_radians();
            for k in 0..6 {
                let mut rng = chunk_rng(7, 10 * j + k);
                let s = if k % 2 == 0 {
                    sampler.tripod(&mut rng).unwrap()
                } else {
                    sampler.corner_k_point(&mut rng, 4).unwrap()
                };
                for side in [Side::Left, Side::Right] {
                    for e in 0..4 {
                        let r = simulate_exit(p.hull(), &s, e, side, beta, 1e-3, 1.0 / 800.0, &tol)
                            .unwrap();
                        assert!(r.turn >= -1e-12, "turn {} against the sense", r.turn);
                        assert!(r.turn < exit_turn_bound(beta), "turn {} ≥ β {beta}", r.turn);
                        assert!(!r.caught);
                        // Released within the part's size of the tip.
                        // (to the step: the last one may carry the contact a little past `A`)
                        assert!(
                            r.cm_from_tip.norm() <= p.radius() * 1.02,
                            "{}",
                            r.cm_from_tip.norm()
                        );
                        worst = worst.max(r.turn / beta);
                    }
                }
            }
        }
        // The bound is not loose: some support turns the long edge most of the way.
        assert!(worst > 0.5, "worst ratio {worst}");
    }

    #[test]
    fn a_stable_edge_is_required() {
        let p = crate::geometry::polygon::test_part(
            "t",
            &[(0.0, 0.0), (10.0, 0.0), (30.0, 5.0)],
            &Tolerances::default(),
        );
        let tol = Tolerances::default();
        let s = Support::new(vec![Vec2::zeros()], vec![1.0], &tol).unwrap();
        // Some edge of this obtuse triangle has the CM's foot outside it.
        let bad = (0..3)
            .any(|e| simulate_exit(p.hull(), &s, e, Side::Left, 0.3, 1e-3, 1e-3, &tol).is_err());
        assert!(bad);
    }
}
