//! The exact replay of a fence design, windows included: what the designer checks its
//! design by and what the check of a design file ([`crate::verify::fences`]) starts from.
//!
//! Uses no planner code ([`crate::fences::search`]): the push function
//! ([`crate::mechanics::push::push_function`]), [`crate::mechanics::StepFunction::locate`]
//! and the exact bound ([`crate::mechanics::align::guaranteed_advance`]).
//!
//! # Method
//!
//! The first fence (push angle `φ₁`) meets every orientation: one class per step of the
//! push function over a full turn, each ending at its result `r`, flush at
//! `θ = φ₁ + π − r`. Leaving the tip the part may turn by up to the fence's exit bound `β`
//! in the rail's sense, so fence `k + 1` meets the window `[θ, θ + β]` (left rail) or
//! `[θ − β, θ]` (right), i.e. `ψ` over `φ + π − window`, widened at its flush end by the
//! angle tolerance `ε` (a fence set `e` off its angle is flush `e` off `θ`, while the other
//! end, where the edge is parallel to the belt, does not move). The whole window must lie
//! inside one step, farther than `ε` plus the part tolerances' angle allowance from both its
//! ends (its margin; the next fence's own error and the part as made move the breakpoints);
//! the part then rests at `φ + π − r`, and must leave the tip without the tip catching the
//! next edge ([`crate::fences::releases_cleanly`]). The design verifies when no window meets a breakpoint and
//! one final orientation (modulo the period) remains.
//!
//! Each fence's guaranteed distance is the worst exact bound over what enters it: the
//! first fence, every start at least the start margin from a breakpoint (the bound grows
//! from a step's result towards both breakpoints, so the covered ends of each step); later
//! fences, both ends of every window.

use std::f64::consts::PI;

use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::fences::design::FenceDesign;
use crate::fences::part::{edge_of_normal, fence_advance, releases_cleanly};
use crate::fences::tail::{design_tail, TailShape, TailSpec, TAIL_PIECES};
use crate::geometry::polygon::Part;
use crate::mechanics::push::push_function;
use crate::mechanics::StepOutcome;
use crate::tol::Tolerances;
use crate::tol::{FENCE_NORMAL_MATCH, FENCE_ORIENTATION_DEDUP, TAIL_END_MATCH_RELATIVE};

/// What the replay finds for one fence.
#[derive(Debug, Clone, PartialEq)]
pub struct FenceReplay {
    /// The exit windows (world orientations, degrees, `from ≤ to`), sorted.
    pub exit_windows_deg: Vec<(f64, f64)>,
    /// The smallest margin of an entering window, degrees; `None` for the first fence.
    pub margin_deg: Option<f64>,
    /// The worst guaranteed distance over what enters the fence.
    pub distance: f64,
    /// The bound on the turn after the part leaves the fence (radians): the fence's angle,
    /// or its tail's end angle, plus the angle tolerance (the fence may be set that far off).
    pub exit_turn_bound: f64,
    /// The fence's tail recomputed for the edges it holds, when the design gives it one.
    pub tail: Option<TailShape>,
}

/// The result of [`replay`].
#[derive(Debug, Clone, PartialEq)]
pub struct FenceReplayReport {
    /// Every window inside one capture interval, one final orientation.
    pub verified: bool,
    /// What went wrong, in words.
    pub problems: Vec<String>,
    /// Per fence.
    pub fences: Vec<FenceReplay>,
    /// Initial classes replayed.
    pub classes_checked: usize,
    /// Final orientations modulo the period, degrees.
    pub final_orientations_deg: Vec<f64>,
    /// The width of the window (degrees) the part leaves the design in, about each final
    /// orientation.
    pub final_window_deg: f64,
    /// The push function's period, degrees (the larger period of a near-symmetric part).
    pub period_deg: f64,
    /// How far the copies of a near-symmetric part differ, degrees (`0` otherwise).
    pub symmetry_slack_deg: f64,
    /// The smallest margin over the fences after the first.
    pub min_margin_deg: Option<f64>,
}

/// Replays the fences of `design` (sides, angles, push angles, angle tolerance and start
/// margin as stated) on `part` (module docs).
pub fn replay(part: &Part, design: &FenceDesign, tol: &Tolerances) -> FenceReplayReport {
    let f = push_function(part, tol);
    let mut problems = Vec::new();
    let eps = design.angle_tolerance_deg.to_radians();
    let pt = PartTolerances {
        cm: design.cm_tolerance,
        vertex: design.vertex_tolerance,
    };
    let allowance = crate::action::kind::PlanKind::Push.angle_allowance(part, &pt);
    let margin_needed = (eps + allowance).max(tol.angle);
    let sm = design.start_margin_deg.to_radians();
    let mut fences = Vec::new();
    // Current orientations (one per class).
    let mut thetas: Vec<f64> = Vec::new();
    let mut prev: Option<(Side, f64)> = None;
    for (i, fence) in design.fences.iter().enumerate() {
        let phi = fence.push_angle_deg.to_radians();
        let beta = fence.angle_deg.to_radians();
        // The part leaves a tailed fence at the tail's end angle, a straight one at its tip.
        let gamma = fence
            .tail
            .as_ref()
            .map_or(beta, |t| t.end_angle_deg.to_radians());
        let mut distance: f64 = 0.0;
        let mut margin: Option<f64> = None;
        let mut next = Vec::new();
        if i == 0 {
            for s in &f.steps {
                // The start margin is against the fence as set: the contact orientation of
                // a start that far from the fence's breakpoints, at every angle it may have.
                for psi in [s.from + sm, s.to - sm] {
                    match fence_advance(part, psi, fence.side, (beta, eps), &pt, tol) {
                        Ok(d) => distance = distance.max(d),
                        Err(e) => problems.push(format!("fence 1: distance at {psi}: {e}")),
                    }
                }
                next.push(angle::normalize(phi + PI - s.result));
            }
        } else {
            let (pside, pbeta) = prev.expect("a previous fence");
            for &th in &thetas {
                // The previous fence was flush at `th`; the part turned by at most its angle
                // towards the belt's direction, and an error of that fence's angle moves the
                // flush end by up to `eps` (the other end, the edge parallel to the belt,
                // stays).
                let (w0, w1) = match pside {
                    Side::Left => (th - eps, th + pbeta),
                    Side::Right => (th - pbeta, th + eps),
                };
                // ψ decreases as θ increases.
                let (psi_lo, psi_hi) = (phi + PI - w1, phi + PI - w0);
                let mid = 0.5 * (psi_lo + psi_hi);
                let k = match f.locate(mid, tol.angle) {
                    StepOutcome::Inside(k) => k,
                    StepOutcome::Breakpoint(_) => {
                        problems.push(format!("fence {}: a window meets a breakpoint", i + 1));
                        continue;
                    }
                };
                let s = f.steps[k];
                let width = s.to - s.from;
                let d_lo = angle::normalize(psi_lo - s.from);
                let d_hi = d_lo + (psi_hi - psi_lo);
                let m = d_lo.min(width - d_hi);
                if !(d_hi < width && m > margin_needed) {
                    problems.push(format!(
                        "fence {}: the window {:.4}°..{:.4}° is {:.4}° from a breakpoint (needs \
                         more than {:.4}°)",
                        i + 1,
                        angle::normalize(w0).to_degrees(),
                        angle::normalize(w0).to_degrees() + (w1 - w0).to_degrees(),
                        m.to_degrees(),
                        margin_needed.to_degrees()
                    ));
                }
                margin = Some(margin.map_or(m, |x: f64| x.min(m)));
                // The fence set `e` off meets the window at contact orientations `e` further
                // on: the window's ends widened by `eps` (still inside the capture interval:
                // the margin exceeds it), each end's walk covering every start inside.
                for psi in [psi_lo - eps, psi_hi + eps] {
                    match fence_advance(part, psi, fence.side, (beta, eps), &pt, tol) {
                        Ok(d) => distance = distance.max(d),
                        Err(e) => problems.push(format!("fence {}: distance: {e}", i + 1)),
                    }
                }
                next.push(angle::normalize(phi + PI - s.result));
            }
        }
        // Distinct orientations (within the angle tolerance).
        next.sort_by(f64::total_cmp);
        next.dedup_by(|a, b| angle::diff(*a, *b).abs() <= FENCE_ORIENTATION_DEDUP);
        if next.len() > 1
            && angle::diff(next[0], *next.last().expect("nonempty")).abs()
                <= FENCE_ORIENTATION_DEDUP
        {
            next.pop();
        }
        let sense = fence.side.exit_sense();
        // A tail turns the part from flush at the fence's angle to flush at the tail's end
        // angle before it leaves: the window starts there.
        let flush_at_exit: Vec<f64> = next.iter().map(|&t| t + sense * (beta - gamma)).collect();
        let mut windows: Vec<(f64, f64)> = flush_at_exit
            .iter()
            .map(|&t| {
                let (a, b) = if sense > 0.0 {
                    (t - eps, t + gamma)
                } else {
                    (t - gamma, t + eps)
                };
                let a0 = angle::normalize(a);
                (a0.to_degrees(), (a0 + (b - a)).to_degrees())
            })
            .collect();
        windows.sort_by(|x, y| x.0.total_cmp(&y.0));
        // The part must leave the tip from every edge it rests on, at the fence's angle as
        // set (up to `eps` more), without the tip catching the next edge.
        for &t in &next {
            let normal = angle::normalize(phi + PI - t);
            match edge_of_normal(part, normal, FENCE_NORMAL_MATCH) {
                Some(e)
                    if releases_cleanly(
                        part,
                        e,
                        fence.side,
                        gamma + eps,
                        tol.angle + allowance,
                    ) => {}
                Some(_) => problems.push(format!(
                    "fence {}: the tip would catch the part on the edge after the one with \
                     normal {:.4}° (its corner is wider than 180° minus the fence angle)",
                    i + 1,
                    normal.to_degrees()
                )),
                None => problems.push(format!(
                    "fence {}: no hull edge has the resting normal {:.4}°",
                    i + 1,
                    normal.to_degrees()
                )),
            }
        }
        let tail = match &fence.tail {
            None => None,
            Some(_) => match replay_tail(part, design, i, &next, &pt, tol) {
                Ok(t) => Some(t),
                Err(e) => {
                    problems.push(format!("fence {}: {e}", i + 1));
                    None
                }
            },
        };
        fences.push(FenceReplay {
            exit_windows_deg: windows,
            margin_deg: margin.map(f64::to_degrees),
            distance,
            // The real fence (up to `ε` off) ends at up to `γ + ε` from the belt's motion.
            exit_turn_bound: gamma + eps,
            tail,
        });
        thetas = flush_at_exit;
        prev = Some((fence.side, gamma));
    }
    // A part symmetric only to within its tolerances counts as symmetric: its finals are
    // one modulo the larger period when they spread over no more than the near symmetry's
    // own tolerance; the spread is stated (`symmetry_slack_deg`).
    let near = f
        .near_symmetry(eps + allowance)
        .filter(|(_, off)| *off > tol.angle);
    let p = near.as_ref().map_or(f.period, |(g, _)| g.period);
    // The part leaves the last fence within its exit window: flush, widened by `eps` at the
    // flush end, turning by less than `γ` of the last fence; the finals are the windows'
    // middles.
    let (last_side, last_gamma) = prev.unwrap_or((Side::Left, 0.0));
    let shift = last_side.exit_sense() * 0.5 * (last_gamma - eps);
    let final_window = last_gamma + eps;
    let mut finals: Vec<f64> = thetas.iter().map(|t| (t + shift).rem_euclid(p)).collect();
    finals.sort_by(f64::total_cmp);
    finals.dedup_by(|a, b| (*a - *b).abs() <= FENCE_ORIENTATION_DEDUP);
    if finals.len() > 1
        && (p - finals.last().expect("nonempty") + finals[0]).abs() <= FENCE_ORIENTATION_DEDUP
    {
        finals.pop();
    }
    let mut slack = 0.0;
    if near.is_some() && finals.len() > 1 {
        // The circular spread: the full period less the largest gap between finals.
        let mut gap: f64 = p - finals.last().expect("nonempty") + finals[0];
        for w in finals.windows(2) {
            gap = gap.max(w[1] - w[0]);
        }
        let spread = p - gap;
        if spread <= eps + allowance {
            slack = spread;
            let first = finals[0];
            finals = vec![first];
        }
    }
    if finals.len() != 1 {
        problems.push(format!(
            "{} final orientations modulo {:.4}°",
            finals.len(),
            p.to_degrees()
        ));
    }
    let kpp = (std::f64::consts::TAU / p).round().max(1.0) as usize;
    let final_orientations_deg: Vec<f64> = match finals.first() {
        Some(&t) => (0..kpp).map(|j| (t + j as f64 * p).to_degrees()).collect(),
        None => Vec::new(),
    };
    let min_margin_deg = fences
        .iter()
        .filter_map(|r| r.margin_deg)
        .min_by(f64::total_cmp);
    FenceReplayReport {
        verified: problems.is_empty(),
        problems,
        classes_checked: f.steps.len(),
        fences,
        final_orientations_deg,
        final_window_deg: final_window.to_degrees(),
        period_deg: p.to_degrees(),
        symmetry_slack_deg: slack.to_degrees(),
        min_margin_deg,
    }
}

/// The tail of fence `i` of `design` recomputed for the flush orientations `flush` (world,
/// radians) it leaves the part in: designed for the design's steepest angle and its tail
/// end over every hull edge those orientations rest on, and cut at the fence's angle (as
/// the designer builds it, [`crate::fences::search`]).
///
/// # Errors
///
/// Why no tail can be recomputed: the design states no tail end, an orientation rests on
/// no hull edge, or [`design_tail`] fails.
pub fn replay_tail(
    part: &Part,
    design: &FenceDesign,
    i: usize,
    flush: &[f64],
    pt: &PartTolerances,
    tol: &Tolerances,
) -> Result<TailShape, String> {
    let fence = &design.fences[i];
    let end = design
        .tail_end_deg
        .ok_or("the design gives a tail but no tail_end_deg")?;
    let phi = fence.push_angle_deg.to_radians();
    let mut edges = Vec::new();
    for &t in flush {
        let normal = angle::normalize(phi + PI - t);
        let e = edge_of_normal(part, normal, FENCE_NORMAL_MATCH).ok_or_else(|| {
            format!(
                "no hull edge has the resting normal {:.4}°",
                normal.to_degrees()
            )
        })?;
        edges.push(e);
    }
    edges.sort_unstable();
    edges.dedup();
    let spec = TailSpec {
        beta: design.max_angle_deg.to_radians(),
        end: end.to_radians(),
        angle_tolerance: design.angle_tolerance_deg.to_radians(),
        part_tolerances: *pt,
        pieces: TAIL_PIECES,
    };
    let master = design_tail(part, &edges, fence.side, &spec, tol).map_err(|e| e.to_string())?;
    let cut = master
        .cut(fence.angle_deg.to_radians())
        .ok_or_else(|| "the fence's angle is outside the design's angle range".to_string())?;
    // A tail that ends early (before the last fence) is the first part of the full one.
    let own = fence.tail.as_ref().map_or(end, |t| t.end_angle_deg);
    if own > end * (1.0 + TAIL_END_MATCH_RELATIVE) {
        return cut.truncate(own.to_radians()).ok_or_else(|| {
            format!(
                "the tail's end angle {own}° is not between the design's tail end {end}° and \
                 the fence's angle {}°",
                fence.angle_deg
            )
        });
    }
    Ok(cut)
}
