//! One pass of the simulation: a random support, orientation and lane position through
//! the whole design.

use std::f64::consts::{PI, TAU};

use rand::Rng;

use crate::angle;
use crate::fences::belt::Side;
use crate::fences::design::FenceDesign;
use crate::fences::exit::simulate_exit_observed;
use crate::fences::part::edge_of_normal;
use crate::fences::sim::align::align;
use crate::fences::sim::failure::{SimFailure, Step};
use crate::fences::sim::steps::{FenceAngles, SimSteps, MAX_SLIDE_STEPS, SLIDE_STEP};
use crate::fences::sim::tail::simulate_tail_observed;
use crate::fences::sim::world::{tail_points_at, Belt};
use crate::fences::tail::TailShape;
use crate::geometry::hull::edge_normal;
use crate::geometry::polygon::Part;
use crate::math::{rotate, Vec2};
use crate::mechanics::families::{draw_belt, Family};
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::support::{Support, SupportSampler};
use crate::mechanics::StepOutcome;
use crate::tol::Tolerances;
use crate::tol::{
    BELT_SIM_CROSSING_FACTOR, BELT_SIM_LENGTH, EXIT_START_AFTER_TAIL_MIN, EXIT_START_FRACTION_MAX,
    EXIT_START_FRACTION_MIN, EXIT_START_GAP, EXIT_TURN_SENSE_SLACK, FENCE_NORMAL_MATCH,
};

pub(super) struct Pass {
    /// The failure's message (with the pass) and kind.
    pub(super) failure: Option<(String, &'static str)>,
    pub(super) adversarial: bool,
    pub(super) travel_ratio: f64,
    pub(super) length_ratio: f64,
    pub(super) exit_turn: f64,
    pub(super) exit_ratio: f64,
    /// The largest lever ratio `k / e` on a tail (below 1: the edge kept).
    pub(super) tail_lever_ratio: f64,
}

#[derive(Clone, Copy)]
pub(super) struct Ctx<'a> {
    pub(super) part: &'a Part,
    pub(super) design: &'a FenceDesign,
    pub(super) sampler: &'a SupportSampler,
    pub(super) tripods: bool,
    pub(super) adversarial: &'a [Support],
    pub(super) f: &'a crate::mechanics::StepFunction,
    pub(super) seed: u64,
    pub(super) tol: &'a Tolerances,
    pub(super) steps: &'a SimSteps,
    /// Length tolerance of the belt's checks ([`Belt::eps`]).
    pub(super) eps: f64,
}

/// The fences' angle errors of a pass (radians, positive: the fence's angle to the belt's
/// motion increased), `n` fences, the design's angle tolerance `eps`: drawn per fence independently
/// from the pass's `rng` (`−ε`, `+ε` or uniform in `[−ε, ε]`, each with probability 1/3),
/// or as `mode` fixes them without a draw.
pub(super) fn angle_errors<R: Rng>(mode: FenceAngles, n: usize, eps: f64, rng: &mut R) -> Vec<f64> {
    match mode {
        FenceAngles::Nominal => vec![0.0; n],
        FenceAngles::Fixed(e) => vec![e; n],
        FenceAngles::Drawn => (0..n)
            .map(|_| match rng.random_range(0..3u8) {
                0 => -eps,
                1 => eps,
                _ => rng.random_range(-eps..=eps),
            })
            .collect(),
    }
}

/// One pass ([`run_pass`]); where its travel reads above a fence's guarantee, the same pass
/// (the same draws) again at alignment steps [`TRAVEL_REFINE_DIVISOR`] times finer, up to
/// [`TRAVEL_REFINE_ROUNDS`] times, and the finest result kept. The stepper turns the part
/// at the rate of each step's start, which overstates the travel where the part starts
/// turning slowly (near an equilibrium): the 24-tooth gear's pass 2509, both fences set
/// `+ε`, read 1.037 of fence 2's guarantee at the default step and below 1 at a quarter of
/// it (the exact bound of its contact orientation and face angle is 85.26 mm). A pass that
/// stays above at the finest step is reported as it is.
pub(super) fn one_pass(ctx: &Ctx, pass: usize) -> Pass {
    let mut out = one_pass_at(ctx, pass);
    let mut steps = *ctx.steps;
    for _ in 0..TRAVEL_REFINE_ROUNDS {
        if out.failure.is_some() || out.travel_ratio <= 1.0 {
            break;
        }
        steps.align /= TRAVEL_REFINE_DIVISOR;
        let finer = Ctx {
            steps: &steps,
            ..*ctx
        };
        out = one_pass_at(&finer, pass);
    }
    out
}

/// How much finer each refinement of [`one_pass`] makes the alignment steps.
const TRAVEL_REFINE_DIVISOR: f64 = 4.0;
/// How many refinements [`one_pass`] makes at most (down to 1/16 of the step).
const TRAVEL_REFINE_ROUNDS: usize = 2;

fn one_pass_at(ctx: &Ctx, pass: usize) -> Pass {
    let mut out = Pass {
        failure: None,
        adversarial: false,
        travel_ratio: 0.0,
        length_ratio: 0.0,
        exit_turn: 0.0,
        exit_ratio: 0.0,
        tail_lever_ratio: 0.0,
    };
    match run_pass(ctx, pass, &mut out) {
        Ok(()) => {}
        Err(why) => out.failure = Some((format!("pass {pass}: {why}"), why.kind())),
    }
    out
}

fn run_pass(ctx: &Ctx, pass: usize, out: &mut Pass) -> Result<(), SimFailure> {
    let (part, design, tol, f) = (ctx.part, ctx.design, ctx.tol, ctx.f);
    let mut rng = chunk_rng(ctx.seed, pass);
    let hull = part.hull();
    let m = hull.len();
    let a = part.radius();
    // Supports: uniform tripods (half the passes), corner supports (a quarter), adversarial
    // supports near the rim (a quarter, each in turn).
    let (support, family) = draw_belt(ctx.sampler, ctx.tripods, ctx.adversarial, pass, &mut rng)
        .map_err(SimFailure::Sampler)?;
    out.adversarial = family == Family::Adversarial;
    // The fences as set on this pass: each turned about its anchor by its angle error, its
    // tail with it. Every geometric check ([`Belt::check`], the contact on the fence, the
    // foot, the slide, the tip, the hand-over) uses these lines and chords. `ε` is the
    // design's stated fence angle tolerance (not `tol.angle`, the numerical tolerance of
    // angle comparisons).
    let n = design.fences.len();
    let eps = design.angle_tolerance_deg.to_radians();
    let errors = angle_errors(ctx.steps.fence_angles, n, eps, &mut rng);
    let sm = design.start_margin_deg.to_radians();
    let first = &design.fences[0];
    let phi1 = first.push_angle_deg.to_radians() - first.side.exit_sense() * errors[0];
    // Draw θ₀ until the first contact is at least the start margin from a breakpoint of
    // the first fence as set (its push angle with its error): the first fence's distance
    // covers such starts at every angle within the tolerance (`fences::part::fence_advance`).
    let mut theta = 0.0;
    for _ in 0..1000 {
        theta = rng.random_range(0.0..TAU);
        let psi = phi1 + PI - theta;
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
        .map(|h| rotate(*h, theta).x)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = design.entry;
    let lo = x0 - minx;
    let hi = x1 - maxx;
    if hi < lo {
        return Err(SimFailure::Lane {
            theta_deg: theta.to_degrees(),
        });
    }
    let mut cm_x = if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    };
    let belt = &Belt::of(design, hull, ctx.eps, &errors);
    // The part's lowest y does not matter: it moves along +y until it touches.
    let mut cm_y_floor = f64::NEG_INFINITY;
    for (i, &e_i) in errors.iter().enumerate() {
        let fence = &design.fences[i];
        let line = belt.lines[i];
        // The physical fence's angle `β' = β + e` and push angle (`φ = 360° − β'` on the
        // left rail, `180° + β'` on the right: `φ' = φ ∓ e`), for the motion: the
        // alignment (through `line`), the edge it ends on, the slide, the tail and the exit.
        let beta = fence.angle_deg.to_radians() + e_i;
        let phi_nominal = fence.push_angle_deg.to_radians();
        let phi = phi_nominal - fence.side.exit_sense() * e_i;
        let at = |failure: SimFailure| SimFailure::at(i, failure);
        // First contact with the fence as set (`line`): slide the part along +y until
        // min n·(q − anchor) = 0; it must lie on the fence.
        let heights: Vec<f64> = hull
            .iter()
            .map(|h| line.n.dot(&rotate(*h, theta)))
            .collect();
        let (j, mh) = heights
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |(bj, bh), (j, &h)| if h < bh { (j, h) } else { (bj, bh) },
            );
        // n·(cm − anchor) = −mh with cm = (cm_x, y): n.x (cm_x − ax) + n.y (y − ay) = −mh.
        let y = line.anchor.y + (-mh - line.n.x * (cm_x - line.anchor.x)) / line.n.y;
        if y < cm_y_floor - belt.eps {
            return Err(at(SimFailure::Upstream {
                floor: cm_y_floor,
                y,
            }));
        }
        let cm = Vec2::new(cm_x, y);
        let s_first = line.s(cm + rotate(hull[j], theta));
        if !(s_first >= -belt.eps && s_first <= line.len + belt.eps) {
            return Err(at(SimFailure::MissesFence {
                along: s_first,
                len: line.len,
            }));
        }
        belt.check(cm, theta, i, Step::FirstContact)?;
        // Alignment. The edge expected is the push function's at the NOMINAL push angle:
        // the design claims it there, keeping every entering window more than the angle
        // tolerance from a breakpoint, so the fence set up to `ε` off gives the same edge.
        // The alignment itself runs against the fence as set (`belt.lines[i]`), and the
        // edge it ends on is read at the actual push angle `φ'` (the edge flush on the real
        // fence faces it): it must be the expected one.
        let psi = angle::normalize(phi_nominal + PI - theta);
        let expected = match f.locate(psi, tol.angle) {
            StepOutcome::Inside(k) => angle::normalize(f.steps[k].result),
            StepOutcome::Breakpoint(_) => return Err(at(SimFailure::Breakpoint)),
        };
        let al = align(belt, i, &support, cm, theta, ctx.steps.align, tol)?;
        let theta_end = al.theta;
        let psi_end = angle::normalize(phi + PI - theta_end);
        if angle::diff(psi_end, expected).abs() > FENCE_NORMAL_MATCH {
            return Err(at(SimFailure::WrongNormal {
                got_deg: psi_end.to_degrees(),
                want_deg: expected.to_degrees(),
            }));
        }
        // The travel against the guarantee the design states (at its nominal angle).
        if fence.guaranteed_distance > 0.0 {
            out.travel_ratio = out.travel_ratio.max(al.travel / fence.guaranteed_distance);
        } else if al.travel > BELT_SIM_LENGTH * a {
            return Err(at(SimFailure::TravelWithoutGuarantee { travel: al.travel }));
        }
        // Flush: the CM's foot F on the fence as set, between its anchor and its tip.
        let edge = edge_of_normal(part, expected, FENCE_NORMAL_MATCH)
            .ok_or_else(|| at(SimFailure::NoEdge { normal: expected }))?;
        let nu_v = angle::unit(edge_normal(hull, edge));
        let (p0, p1) = (hull[edge], hull[(edge + 1) % m]);
        let foot = nu_v * nu_v.dot(&p0);
        let a_pt = match fence.side {
            Side::Left => p1,
            Side::Right => p0,
        };
        let len_fa = (a_pt - foot).norm();
        let dir = (a_pt - foot) / len_fa;
        let mut cm = al.cm;
        let s_foot = line.s(cm + rotate(foot, theta_end));
        out.length_ratio = out
            .length_ratio
            .max(s_first.max(al.max_s).max(s_foot) / line.len);
        if s_foot > line.len + belt.eps {
            return Err(at(SimFailure::FootPastTip {
                along: s_foot,
                len: line.len,
            }));
        }
        if s_foot < -belt.eps {
            return Err(at(SimFailure::FootBehindAnchor { along: s_foot }));
        }
        // Slide: the part translates along the fence until the exit's start point (a
        // fraction `start` of the way from F to the trailing end A) is at the tip, or, on a
        // tailed fence, until F is at the tail's start.
        let start = if pass % 3 == 0 {
            EXIT_START_FRACTION_MIN
        } else {
            rng.random_range(EXIT_START_FRACTION_MIN..EXIT_START_FRACTION_MAX)
        };
        // The tail turned with its fence: every tangent angle `+ e_i`.
        let tail = match &fence.tail {
            Some(t) => Some(
                TailShape::from_tail(fence.side, t)
                    .map_err(|e| at(SimFailure::BadTail(e)))?
                    .rotated(e_i),
            ),
            None => None,
        };
        let c0 = if tail.is_some() {
            foot
        } else {
            foot + dir * (start * len_fa)
        };
        let dist = line.len - line.s(cm + rotate(c0, theta_end));
        if dist < -belt.eps {
            return Err(at(SimFailure::ExitPointPastTip));
        }
        // The slide is a translation along a straight line, so each vertex's `x` and its
        // place against every fence change linearly: checks at the steps' ends cover it,
        // and a few hundred steps do on a fence many radii long.
        let k_slide = ((dist.max(0.0) / (ctx.steps.slide * a)).ceil() as usize)
            .min((MAX_SLIDE_STEPS as f64 * ctx.steps.slide / SLIDE_STEP).ceil() as usize);
        for _ in 0..k_slide {
            cm += line.t * (dist / k_slide as f64);
            belt.check(cm, theta_end, i, Step::Slide)?;
        }
        // The tip of the fence as set.
        let junction = line.anchor + line.t * line.len;
        // The tail, the part's geometry checked at every step: then the exit starts at the
        // tail's end, flush at its end angle (`+ e_i`), the contact where the tail left it.
        // A straight fence's exit starts at its tip at `β'`.
        let (tip, exit_beta, exit_start, theta_exit) = match &tail {
            None => (junction, beta, start, theta_end),
            Some(shape) => {
                let mut tail_err: Option<SimFailure> = None;
                let mut first_step = true;
                let ts = simulate_tail_observed(
                    hull,
                    &support,
                    edge,
                    shape,
                    ctx.steps.exit,
                    tol,
                    &mut |turned, rel| {
                        if tail_err.is_some() {
                            return;
                        }
                        let c = junction + rel;
                        if std::mem::take(&mut first_step) && (c - cm).norm() > EXIT_START_GAP * a {
                            tail_err = Some(at(SimFailure::ExitStartGap {
                                gap: (c - cm).norm(),
                            }));
                            return;
                        }
                        if let Err(e) = belt.check(c, theta_end + turned, i, Step::Tail) {
                            tail_err = Some(e);
                        }
                    },
                )
                .map_err(|e| at(SimFailure::TailSimulator(e)))?;
                if let Some(e) = tail_err {
                    return Err(e);
                }
                if ts.lost {
                    return Err(at(SimFailure::TailLosesEdge));
                }
                out.tail_lever_ratio = out.tail_lever_ratio.max(ts.max_lever_ratio);
                let end = shape.point_at(junction, shape.end_angle());
                cm = end + ts.cm_from_end;
                (
                    end,
                    shape.end_angle(),
                    // The exit from where the tail left the contact; the exit simulator
                    // needs it strictly behind the foot.
                    ts.exit_start.max(EXIT_START_AFTER_TAIL_MIN),
                    theta_end + ts.turn * fence.side.exit_sense(),
                )
            }
        };
        // Exit, the part's geometry checked at every step.
        let mut exit_err: Option<SimFailure> = None;
        let mut first_step = true;
        let ex = simulate_exit_observed(
            hull,
            &support,
            edge,
            fence.side,
            exit_beta,
            exit_start,
            ctx.steps.exit,
            tol,
            &mut |turned, rel| {
                if exit_err.is_some() {
                    return;
                }
                let c = tip + rel;
                let th = theta_exit + turned;
                if std::mem::take(&mut first_step) && (c - cm).norm() > EXIT_START_GAP * a {
                    exit_err = Some(at(SimFailure::ExitStartGap {
                        gap: (c - cm).norm(),
                    }));
                    return;
                }
                if let Err(e) = belt.check(c, th, i, Step::Exit) {
                    exit_err = Some(e);
                }
            },
        )
        .map_err(|e| at(SimFailure::ExitSimulator(e)))?;
        if let Some(e) = exit_err {
            return Err(e);
        }
        // The exit turn against the bound the design states.
        let bound = fence.exit_turn_bound_deg.to_radians();
        if ex.turn < -EXIT_TURN_SENSE_SLACK {
            return Err(at(SimFailure::ExitAgainstSense {
                turn_deg: ex.turn.to_degrees(),
            }));
        }
        if ex.caught {
            return Err(at(SimFailure::TipCatches));
        }
        out.exit_turn = out.exit_turn.max(ex.turn);
        out.exit_ratio = out.exit_ratio.max(ex.turn / bound);
        if ex.turn >= bound {
            return Err(at(SimFailure::ExitBeyondBound {
                turn_deg: ex.turn.to_degrees(),
                bound_deg: bound.to_degrees(),
            }));
        }
        let theta_out = theta_exit + ex.turn * fence.side.exit_sense();
        // The final orientation the design states, from the part's actual one.
        if i + 1 == n {
            let per = design.period_deg.to_radians();
            let fin = design
                .final_orientations_deg
                .first()
                .map(|d| d.to_radians())
                .unwrap_or(0.0);
            // The part leaves within the final window about its middle; a near-symmetric
            // part's finals are one to within the stated slack.
            let within = 0.5 * design.final_window_deg.to_radians()
                + FENCE_NORMAL_MATCH
                + design.symmetry_slack_deg.to_radians();
            let d = (theta_out - fin).rem_euclid(per);
            if d.min(per - d) > within {
                return Err(SimFailure::FinalOrientation {
                    got_deg: angle::normalize(theta_out).to_degrees(),
                    want_deg: fin.to_degrees(),
                    period_deg: design.period_deg,
                });
            }
            break;
        }
        // Hand-over: the part as it leaves the tip, carried along +y to the next fence. It
        // must not meet this fence (as set, at `β'`) again on the way: no hull vertex
        // reaches the fence's segment, and the tip's path relative to the part (−y from the
        // tip) misses the part.
        theta = theta_out;
        let cm_free = tip + ex.cm_from_tip;
        let world = belt.world(cm_free, theta);
        let (sb, cb) = beta.sin_cos();
        for (j, q) in world.iter().enumerate() {
            let (s, h) = (line.s(*q), line.h(*q));
            let s_hit = s + h * cb / sb;
            if h >= -belt.eps
                && s_hit >= belt.eps
                && s_hit < line.len - BELT_SIM_CROSSING_FACTOR * belt.eps
            {
                return Err(at(SimFailure::MetAgain {
                    vertex: j,
                    along: s_hit,
                }));
            }
        }
        // On a tailed fence every point of the tail's polyline (turned with the fence) as
        // well as its end: the part must pass all of them.
        let mut ends = vec![tip];
        ends.extend(tail_points_at(design, i, e_i));
        for q in ends {
            for k in 0..m {
                let (u, v) = (world[k], world[(k + 1) % m]);
                if (u.x - q.x) * (v.x - q.x) < 0.0 {
                    let y = u.y + (q.x - u.x) / (v.x - u.x) * (v.y - u.y);
                    if y < q.y - BELT_SIM_CROSSING_FACTOR * belt.eps {
                        return Err(at(SimFailure::TipMeetsEdge { edge: k }));
                    }
                }
            }
        }
        cm_x = cm_free.x;
        cm_y_floor = cm_free.y;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drawn errors: within `[−ε, ε]`, about a third at each corner and the rest
    /// strictly inside, independent between fences, the same for the same pass; the
    /// nominal and fixed errors draw nothing.
    #[test]
    fn the_angle_errors_mix_corners_and_interior_and_the_nominal_draws_nothing() {
        let eps = 0.5f64.to_radians();
        let (mut lo, mut hi, mut inside, mut differ) = (0, 0, 0, 0);
        let passes = 3000;
        for pass in 0..passes {
            let e = angle_errors(FenceAngles::Drawn, 2, eps, &mut chunk_rng(7, pass));
            assert_eq!(
                e,
                angle_errors(FenceAngles::Drawn, 2, eps, &mut chunk_rng(7, pass))
            );
            for &x in &e {
                assert!(x.abs() <= eps, "{x}");
                if x == -eps {
                    lo += 1;
                } else if x == eps {
                    hi += 1;
                } else {
                    inside += 1;
                }
            }
            if e[0] != e[1] {
                differ += 1;
            }
        }
        for k in [lo, hi, inside] {
            assert!((1800..2200).contains(&k), "{lo} {hi} {inside}");
        }
        // Independent: equal (both at the same corner) in about 2/9 of the passes.
        assert!(
            (2100..2550).contains(&differ),
            "{differ} of {passes} differ"
        );
        for (mode, want) in [
            (FenceAngles::Nominal, 0.0),
            (FenceAngles::Fixed(-eps), -eps),
        ] {
            let mut rng = chunk_rng(7, 1);
            assert_eq!(angle_errors(mode, 3, eps, &mut rng), vec![want; 3]);
            let x: f64 = rng.random();
            assert_eq!(x, chunk_rng(7, 1).random::<f64>());
        }
    }
}
