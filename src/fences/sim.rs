//! The belt simulation of a fence design: random supports inside the part (seeded), random
//! entry orientations and lane positions, through the whole design with its geometry.
//!
//! Each pass draws an orientation `θ₀`, a lane position (every point of the part inside the
//! entry lane) and a support: a uniform tripod inside the part, or (every other pass) a
//! tripod on the part's corners, the adversarial supports near the rim, which also put
//! weight near the tip at the exit. Then, fence by fence:
//!
//! 1. *first contact*: the part, carried along `+y`, touches the fence line; the contact
//!    must lie on the fence (`0 ≤ s ≤ L`);
//! 2. *alignment*: the quasi-static simulator ([`crate::mechanics::simulate::simulate_part`])
//!    in the belt frame, face angle `α`; the edge reached must be the push function's, the
//!    simulated belt travel is compared with the fence's guaranteed distance, and the
//!    contact at the end must still be on the fence (CM moved by the simulated displacement
//!    plus the belt's travel);
//! 3. *exit*: [`super::exit::simulate_exit`] from the CM's foot at the tip; the turn is
//!    compared with its bound, must be in the rail's sense, and the tip must not catch the
//!    next edge;
//! 4. *hand-over*: the part, as it leaves the tip, must lie upstream of the next fence's line
//!    and meet it on the fence.
//!
//! After the last fence the orientation (before the last exit turn) must be the design's
//! final orientation modulo the period. Counted: failures (must be 0), the largest ratio of
//! simulated travel to guaranteed (must be ≤ 1), the largest exit turn and its ratio to the
//! bound (must be ≤ 1). Passes whose first contact is within the start margin of an unstable
//! equilibrium are drawn again (the first fence's distance does not cover them).
//!
//! # Numbers
//!
//! `pushplan plan fences PART --belt-width W --sim-passes 10000` (seed 1) on the designs of
//! `strategies/`: the rectangle (780 mm belt, 2 fences) 0 failures, travel at most 0.908 of
//! the guarantee, exit turn at most 33.419° for a 33.440° fence (0.9994 of the bound); the
//! square (1 fence) 0 failures, 0.921, 0.9988; the equilateral triangle (1 fence) 0 failures,
//! 0.553, 0.9993. The exit bound is tight: corner supports turn the edge almost all the way
//! to the belt's direction.
//!
//! # Step sizes
//!
//! The alignment runs at 1/100 rad per step and the exit at 1/200 rad with at most 0.005 a
//! of CM motion per step; the hand-over checks allow 0.01 a for the exit's last step, which
//! may carry the part past the moment it left the tip.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::MechanicsError;
use crate::fences::exit::{exit_turn_bound, simulate_exit};
use crate::fences::{edge_of_normal, FenceDesign, Side};
use crate::geometry::Part;
use crate::mechanics::push::push_function;
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::simulate::{simulate_part, SimOptions};
use crate::mechanics::support::SupportSampler;
use crate::mechanics::StepOutcome;
use crate::{angle, Tolerances, Vec2};
use rand::Rng;

/// Passes of the simulation written in design files.
pub const DEFAULT_PASSES: usize = 400;

/// The evidence of a belt simulation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimEvidence {
    /// The seed of the random draws.
    pub seed: u64,
    /// Simulated passes through the whole design.
    pub passes: usize,
    /// Passes that did not end in the design's orientation or broke its geometry.
    pub failures: usize,
    /// Largest simulated belt travel of an alignment over its guaranteed distance.
    pub max_travel_ratio: f64,
    /// Largest simulated exit turn, degrees.
    pub max_exit_turn_deg: f64,
    /// Largest simulated exit turn over its bound.
    pub max_exit_turn_ratio: f64,
    /// The first failure, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
}

fn rot(v: Vec2, th: f64) -> Vec2 {
    let (s, c) = th.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

struct Pass {
    failure: Option<String>,
    travel_ratio: f64,
    exit_turn: f64,
    exit_ratio: f64,
}

/// Fence geometry in the world: anchor, unit direction, inward normal, length.
struct Line {
    anchor: Vec2,
    t: Vec2,
    n: Vec2,
    len: f64,
}

fn line_of(design: &FenceDesign, i: usize) -> Line {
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

/// Simulates `passes` passes of `design` for `part` (module docs), seeded by `seed`.
///
/// # Errors
///
/// [`MechanicsError`] when the part cannot be sampled (a support region without the CM).
pub fn simulate_design(
    part: &Part,
    design: &FenceDesign,
    seed: u64,
    passes: usize,
    tol: &Tolerances,
) -> Result<SimEvidence, MechanicsError> {
    let cm = part.center_of_mass();
    let poly: Vec<Vec2> = part.vertices().iter().map(|v| v - cm).collect();
    let sampler = SupportSampler::polygon(&poly, tol)?;
    let f = push_function(part, tol);
    // Whether corner tripods exist (a square's have the CM on an edge: none does), tried
    // once rather than by every pass's rejection sampler.
    let tripods = sampler
        .corner_tripod(&mut chunk_rng(seed, usize::MAX))
        .is_ok();
    let results: Vec<Pass> = (0..passes)
        .into_par_iter()
        .map(|i| one_pass(part, design, &sampler, tripods, &f, seed, i, tol))
        .collect();
    let mut ev = SimEvidence {
        seed,
        passes,
        ..SimEvidence::default()
    };
    for r in results {
        if let Some(why) = r.failure {
            ev.failures += 1;
            if ev.first_failure.is_none() {
                ev.first_failure = Some(why);
            }
        }
        ev.max_travel_ratio = ev.max_travel_ratio.max(r.travel_ratio);
        ev.max_exit_turn_deg = ev.max_exit_turn_deg.max(r.exit_turn.to_degrees());
        ev.max_exit_turn_ratio = ev.max_exit_turn_ratio.max(r.exit_ratio);
    }
    Ok(ev)
}

#[allow(clippy::too_many_arguments)]
fn one_pass(
    part: &Part,
    design: &FenceDesign,
    sampler: &SupportSampler,
    tripods: bool,
    f: &crate::mechanics::StepFunction,
    seed: u64,
    pass: usize,
    tol: &Tolerances,
) -> Pass {
    let mut out = Pass {
        failure: None,
        travel_ratio: 0.0,
        exit_turn: 0.0,
        exit_ratio: 0.0,
    };
    match run_pass(part, design, sampler, tripods, f, seed, pass, tol, &mut out) {
        Ok(()) => {}
        Err(why) => out.failure = Some(format!("pass {pass}: {why}")),
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn run_pass(
    part: &Part,
    design: &FenceDesign,
    sampler: &SupportSampler,
    tripods: bool,
    f: &crate::mechanics::StepFunction,
    seed: u64,
    pass: usize,
    tol: &Tolerances,
    out: &mut Pass,
) -> Result<(), String> {
    let mut rng = chunk_rng(seed, pass);
    let hull = part.hull();
    // Corner supports: a tripod of corners holding the CM strictly inside, or (a part
    // whose corner triangles all have the CM on an edge, a square) four corners.
    let support = if pass % 2 == 0 {
        sampler.tripod(&mut rng)
    } else if tripods {
        sampler.corner_tripod(&mut rng)
    } else {
        sampler
            .corner_k_point(&mut rng, 4)
            .or_else(|_| sampler.k_point(&mut rng, 6))
    }
    .map_err(|e| e.to_string())?;
    let sm = design.start_margin_deg.to_radians();
    let first = &design.fences[0];
    let phi1 = first.push_angle_deg.to_radians();
    // Draw θ₀ until the first contact is at least the start margin from a breakpoint.
    let mut theta = 0.0;
    for _ in 0..1000 {
        theta = rng.random_range(0.0..std::f64::consts::TAU);
        let psi = phi1 + std::f64::consts::PI - theta;
        let near = f
            .breakpoints()
            .any(|b| angle::diff(psi, b).abs() < sm.max(tol.angle));
        if !near {
            break;
        }
    }
    // Lane position: every point of the part inside the lane.
    let (minx, maxx) = hull
        .iter()
        .map(|h| rot(*h, theta).x)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = design.entry;
    let lo = x0 - minx;
    let hi = x1 - maxx;
    if hi < lo {
        return Err(format!(
            "the part does not fit the lane at θ = {:.3}°",
            theta.to_degrees()
        ));
    }
    let mut cm_x = if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    };
    // The part's lowest y does not matter: it moves along +y until it touches.
    let mut cm_y_floor = f64::NEG_INFINITY;
    let n = design.fences.len();
    // 1/100 rad per step: the simulated travel converges to about 1e-3 relative (the
    // alignment tests of `mechanics::simulate` use 1/400); the ratios checked are far below
    // 1 - 1e-3 or fail outright.
    let sopts = SimOptions {
        max_step: 1.0 / 100.0,
        record: false,
    };
    for i in 0..n {
        let fence = &design.fences[i];
        let line = line_of(design, i);
        let beta = fence.angle_deg.to_radians();
        let phi = fence.push_angle_deg.to_radians();
        let alpha = fence.side.alpha(beta);
        // First contact: slide the part along +y until min n·(q − anchor) = 0.
        let heights: Vec<f64> = hull.iter().map(|h| line.n.dot(&rot(*h, theta))).collect();
        let (j, mh) = heights
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |(bj, bh), (j, &h)| if h < bh { (j, h) } else { (bj, bh) },
            );
        // n·(cm − anchor) = −mh with cm = (cm_x, y): n.x (cm_x − ax) + n.y (y − ay) = −mh.
        let y = line.anchor.y + (-mh - line.n.x * (cm_x - line.anchor.x)) / line.n.y;
        if y < cm_y_floor - 1e-2 * design.part_radius {
            return Err(format!(
                "fence {}: the part would have to move upstream to touch it (it is not \
                 upstream of the fence when it leaves the previous one: CM at y = {:.6}, \
                 touching at y = {:.6})",
                i + 1,
                cm_y_floor,
                y
            ));
        }
        let cm = Vec2::new(cm_x, y);
        let contact = cm + rot(hull[j], theta);
        let s_first = line.t.dot(&(contact - line.anchor));
        // After an exit, the exit simulator's last step may carry the part up to 0.005 a
        // (its step's displacement bound) past the moment it left the tip.
        let slack = if i == 0 { 1e-9 } else { 1e-2 } * design.part_radius;
        if !(s_first >= -slack && s_first <= line.len + slack) {
            return Err(format!(
                "fence {}: first contact {:.6} along it, outside 0..{:.6}",
                i + 1,
                s_first,
                line.len
            ));
        }
        // Alignment.
        let psi = angle::normalize(phi + std::f64::consts::PI - theta);
        let expected = match f.locate(psi, tol.angle) {
            StepOutcome::Inside(k) => angle::normalize(f.steps[k].result),
            StepOutcome::Breakpoint(_) => {
                return Err(format!("fence {}: met at a breakpoint", i + 1));
            }
        };
        let sim = simulate_part(hull, &support, psi, alpha, &sopts, tol)
            .map_err(|e| format!("fence {}: alignment simulator: {e}", i + 1))?;
        let theta_end = theta + sim.rotation;
        let psi_end = angle::normalize(phi + std::f64::consts::PI - theta_end);
        if angle::diff(psi_end, expected).abs() > 1e-6 {
            return Err(format!(
                "fence {}: ended on normal {:.4}°, the push function says {:.4}°",
                i + 1,
                psi_end.to_degrees(),
                expected.to_degrees()
            ));
        }
        if fence.guaranteed_distance > 0.0 {
            out.travel_ratio = out
                .travel_ratio
                .max(sim.advance / fence.guaranteed_distance);
        } else if sim.advance > 1e-9 * design.part_radius {
            return Err(format!(
                "fence {}: travel {} with a zero guarantee",
                i + 1,
                sim.advance
            ));
        }
        // Paper frame (fence along +x) to belt frame (fence along −y): rotate by 270°.
        let disp = rot(sim.final_position, 1.5 * std::f64::consts::PI);
        let cm_end = cm + disp + Vec2::new(0.0, sim.advance);
        let hull_end: Vec<Vec2> = hull.iter().map(|h| cm_end + rot(*h, theta_end)).collect();
        let end_contact = hull_end
            .iter()
            .fold(f64::INFINITY, |m, q| m.min(line.n.dot(&(q - line.anchor))));
        let on_fence = hull_end
            .iter()
            .filter(|q| line.n.dot(&(*q - line.anchor)) <= end_contact + 1e-7 * design.part_radius)
            .map(|q| line.t.dot(&(q - line.anchor)))
            .fold(f64::INFINITY, f64::min);
        if on_fence > line.len + 1e-9 * design.part_radius {
            return Err(format!(
                "fence {}: aligned at {:.6} along it, past its tip at {:.6}",
                i + 1,
                on_fence,
                line.len
            ));
        }
        // Exit.
        let edge = edge_of_normal(part, expected, 1e-6)
            .ok_or_else(|| format!("fence {}: no hull edge with normal {expected}", i + 1))?;
        let start = if pass % 3 == 0 {
            1e-4
        } else {
            rng.random_range(1e-4..1e-2)
        };
        let ex = simulate_exit(
            hull,
            &support,
            edge,
            fence.side,
            beta,
            start,
            1.0 / 800.0,
            tol,
        )
        .map_err(|e| format!("fence {}: exit simulator: {e}", i + 1))?;
        let bound = exit_turn_bound(beta);
        if ex.turn < -1e-9 {
            return Err(format!(
                "fence {}: exit turn {:.4}° against the rail's sense",
                i + 1,
                ex.turn.to_degrees()
            ));
        }
        if ex.caught {
            return Err(format!("fence {}: the tip catches the next edge", i + 1));
        }
        out.exit_turn = out.exit_turn.max(ex.turn);
        out.exit_ratio = out.exit_ratio.max(ex.turn / bound);
        if i + 1 == n {
            let per = design.period_deg.to_radians();
            let fin = design
                .final_orientations_deg
                .first()
                .map(|d| d.to_radians())
                .unwrap_or(0.0);
            let d = (theta_end - fin).rem_euclid(per);
            if d.min(per - d) > 1e-6 {
                return Err(format!(
                    "ended at {:.4}°, the design says {:.4}° modulo {:.4}°",
                    angle::normalize(theta_end).to_degrees(),
                    fin.to_degrees(),
                    design.period_deg
                ));
            }
            break;
        }
        // Hand-over: the tip in the world, the part as it leaves.
        let tip = line.anchor + line.t * line.len;
        let cm_free = tip + ex.cm_from_tip;
        theta = ex.orientation;
        cm_x = cm_free.x;
        // The part must be upstream of the next fence's line: its touching y is not below
        // where it is now.
        cm_y_floor = cm_free.y;
    }
    Ok(())
}
