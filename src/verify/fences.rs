//! Exact replay of a fence design, windows included, and the check of a design file.
//!
//! Uses no planner code ([`crate::fences::search`]): the push function ([`crate::mechanics::push::push_function`]),
//! [`crate::mechanics::StepFunction::locate`], the exact bound
//! ([`crate::mechanics::align::guaranteed_advance`]), the belt geometry
//! ([`crate::fences::layout`]) and the belt simulation ([`crate::fences::sim`]).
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

use crate::angle;
use crate::fences::{layout, FenceDesign, PlannedFence, Side};
use crate::geometry::Part;
use crate::mechanics::align::guaranteed_advance;
use crate::mechanics::push::push_function;
use crate::mechanics::StepOutcome;
use crate::Tolerances;

/// What the replay finds for one fence.
#[derive(Debug, Clone, PartialEq)]
pub struct FenceReplay {
    /// The exit windows (world orientations, degrees, `from ≤ to`), sorted.
    pub exit_windows_deg: Vec<(f64, f64)>,
    /// The smallest margin of an entering window, degrees; `None` for the first fence.
    pub margin_deg: Option<f64>,
    /// The worst guaranteed distance over what enters the fence.
    pub distance: f64,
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
    let pt = crate::action::robust::PartTolerances {
        cm: design.cm_tolerance,
        vertex: design.vertex_tolerance,
    };
    let allowance = crate::action::PlanKind::Push.angle_allowance(part, &pt);
    let margin_needed = (eps + allowance).max(tol.angle);
    let sm = design.start_margin_deg.to_radians();
    let mut fences = Vec::new();
    // Current orientations (one per class).
    let mut thetas: Vec<f64> = Vec::new();
    let mut prev: Option<(Side, f64)> = None;
    for (i, fence) in design.fences.iter().enumerate() {
        let phi = fence.push_angle_deg.to_radians();
        let beta = fence.angle_deg.to_radians();
        let alpha = fence.side.alpha(beta);
        let mut distance: f64 = 0.0;
        let mut margin: Option<f64> = None;
        let mut next = Vec::new();
        if i == 0 {
            for s in &f.steps {
                for psi in [s.from + sm, s.to - sm] {
                    match guaranteed_advance(part, angle::normalize(psi), alpha, tol) {
                        Ok(b) => distance = distance.max(b.exact),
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
                for psi in [psi_lo, psi_hi] {
                    match guaranteed_advance(part, angle::normalize(psi), alpha, tol) {
                        Ok(b) => distance = distance.max(b.exact),
                        Err(e) => problems.push(format!("fence {}: distance: {e}", i + 1)),
                    }
                }
                next.push(angle::normalize(phi + PI - s.result));
            }
        }
        // Distinct orientations (within the angle tolerance).
        next.sort_by(f64::total_cmp);
        next.dedup_by(|a, b| angle::diff(*a, *b).abs() <= 1e-9);
        if next.len() > 1 && angle::diff(next[0], *next.last().expect("nonempty")).abs() <= 1e-9 {
            next.pop();
        }
        let sense = fence.side.exit_sense();
        let mut windows: Vec<(f64, f64)> = next
            .iter()
            .map(|&t| {
                let (a, b) = if sense > 0.0 {
                    (t - eps, t + beta)
                } else {
                    (t - beta, t + eps)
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
            match crate::fences::edge_of_normal(part, normal, 1e-6) {
                Some(e)
                    if crate::fences::releases_cleanly(
                        part,
                        e,
                        fence.side,
                        beta + eps,
                        tol.angle + allowance,
                    ) => {}
                Some(_) => problems.push(format!(
                    "fence {}: the tip would catch the part on the edge after the one with                      normal {:.4}° (its corner is wider than 180° minus the fence angle)",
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
        fences.push(FenceReplay {
            exit_windows_deg: windows,
            margin_deg: margin.map(f64::to_degrees),
            distance,
        });
        thetas = next;
        prev = Some((fence.side, beta));
    }
    // A part symmetric only to within its tolerances counts as symmetric: its finals are
    // one modulo the larger period when they spread over no more than the near symmetry's
    // own tolerance; the spread is stated (`symmetry_slack_deg`).
    let near = f
        .near_symmetry(eps + allowance)
        .filter(|(_, off)| *off > tol.angle);
    let p = near.as_ref().map_or(f.period, |(g, _)| g.period);
    let mut finals: Vec<f64> = thetas.iter().map(|t| t.rem_euclid(p)).collect();
    finals.sort_by(f64::total_cmp);
    finals.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
    if finals.len() > 1 && (p - finals.last().expect("nonempty") + finals[0]).abs() <= 1e-9 {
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
        period_deg: p.to_degrees(),
        symmetry_slack_deg: slack.to_degrees(),
        min_margin_deg,
    }
}

/// One field of a design file that differs from what the part gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignMismatch {
    /// The field, e.g. `fences[1].length`.
    pub field: String,
    /// What the file states.
    pub stated: String,
    /// What was recomputed.
    pub recomputed: String,
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-6 * scale.max(a.abs()).max(b.abs()) + 1e-9 * scale
}

/// Checks a design file against its part: the geometry hash, the belt fields, the rails'
/// alternation and angle limits, the exact replay, then every stated field recomputed
/// (distances, lengths, positions, belt length, exit windows, margins, final orientations,
/// period, the evidence, the simulation rerun with its seed). Returns every mismatch.
pub fn verify_design(part: &Part, design: &FenceDesign, tol: &Tolerances) -> Vec<DesignMismatch> {
    let mut out = Vec::new();
    let mut push = |field: String, stated: String, recomputed: String| {
        out.push(DesignMismatch {
            field,
            stated,
            recomputed,
        })
    };
    if design.kind != "fences" {
        push("kind".into(), design.kind.clone(), "fences".into());
    }
    if design.part_hash != part.geometry_hash() {
        push(
            "part_hash".into(),
            design.part_hash.clone(),
            part.geometry_hash(),
        );
        return out;
    }
    if design.part != part.name() {
        push("part".into(), design.part.clone(), part.name().into());
    }
    let a = part.radius();
    let d = crate::fences::diameter(part);
    if !close(design.part_radius, a, a) {
        push(
            "part_radius".into(),
            design.part_radius.to_string(),
            a.to_string(),
        );
    }
    if !close(design.part_diameter, d, a) {
        push(
            "part_diameter".into(),
            design.part_diameter.to_string(),
            d.to_string(),
        );
    }
    let belt = crate::fences::Belt {
        width: design.belt_width,
        min_angle: design.min_angle_deg.to_radians(),
        max_angle: design.max_angle_deg.to_radians(),
        entry: Some(design.entry),
    };
    if let Err(e) = belt.validate() {
        push("belt".into(), format!("{:?}", design.entry), e.to_string());
        return out;
    }
    if design.fences.is_empty() {
        push("fences".into(), "[]".into(), "at least one fence".into());
        return out;
    }
    for (field, v) in [
        ("cm_tolerance", design.cm_tolerance),
        ("vertex_tolerance", design.vertex_tolerance),
        ("angle_tolerance_deg", design.angle_tolerance_deg),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            push(field.into(), v.to_string(), "finite and at least 0".into());
            return out;
        }
    }
    let allowance = crate::action::PlanKind::Push
        .angle_allowance(
            part,
            &crate::action::robust::PartTolerances {
                cm: design.cm_tolerance,
                vertex: design.vertex_tolerance,
            },
        )
        .to_degrees();
    if !close(design.angle_allowance_deg, allowance, 1.0) {
        push(
            "angle_allowance_deg".into(),
            design.angle_allowance_deg.to_string(),
            allowance.to_string(),
        );
    }
    for (i, f) in design.fences.iter().enumerate() {
        let slack = 1e-9;
        if f.angle_deg < design.min_angle_deg - slack || f.angle_deg > design.max_angle_deg + slack
        {
            push(
                format!("fences[{i}].angle_deg"),
                f.angle_deg.to_string(),
                format!("within {}..{}", design.min_angle_deg, design.max_angle_deg),
            );
        }
        let phi = f.side.push_angle(f.angle_deg.to_radians()).to_degrees();
        if angle::diff(phi.to_radians(), f.push_angle_deg.to_radians()).abs() > 1e-8 {
            push(
                format!("fences[{i}].push_angle_deg"),
                f.push_angle_deg.to_string(),
                phi.to_string(),
            );
        }
        if i > 0 && design.fences[i - 1].side == f.side {
            push(
                format!("fences[{i}].side"),
                f.side.name().into(),
                format!("{} (rails alternate)", f.side.other().name()),
            );
        }
        let bound = crate::fences::exit_turn_bound(f.angle_deg.to_radians()).to_degrees();
        if !close(f.exit_turn_bound_deg, bound, 1.0) {
            push(
                format!("fences[{i}].exit_turn_bound_deg"),
                f.exit_turn_bound_deg.to_string(),
                bound.to_string(),
            );
        }
    }
    let r = replay(part, design, tol);
    if !r.verified {
        push(
            "verification.replay_verified".into(),
            "true".into(),
            r.problems.join("; "),
        );
        return out;
    }
    let planned: Vec<PlannedFence> = design
        .fences
        .iter()
        .zip(&r.fences)
        .map(|(f, rf)| PlannedFence {
            side: f.side,
            beta: f.angle_deg.to_radians(),
            distance: rf.distance,
        })
        .collect();
    match layout(&planned, design.belt_width, design.entry, a, d) {
        Err(reason) => push("fences".into(), "a layout that fits".into(), reason),
        Ok((geom, belt_length)) => {
            for (i, ((f, rf), &(y, len))) in
                design.fences.iter().zip(&r.fences).zip(&geom).enumerate()
            {
                if !close(f.guaranteed_distance, rf.distance, a) {
                    push(
                        format!("fences[{i}].guaranteed_distance"),
                        f.guaranteed_distance.to_string(),
                        rf.distance.to_string(),
                    );
                }
                if !close(f.length, len, a) {
                    push(
                        format!("fences[{i}].length"),
                        f.length.to_string(),
                        len.to_string(),
                    );
                }
                if !close(f.position, y, a) {
                    push(
                        format!("fences[{i}].position"),
                        f.position.to_string(),
                        y.to_string(),
                    );
                }
                let same_windows = f.exit_window_deg.len() == rf.exit_windows_deg.len()
                    && f.exit_window_deg
                        .iter()
                        .zip(&rf.exit_windows_deg)
                        .all(|(x, y)| close(x.0, y.0, 1.0) && close(x.1, y.1, 1.0));
                if !same_windows {
                    push(
                        format!("fences[{i}].exit_window_deg"),
                        format!("{:?}", f.exit_window_deg),
                        format!("{:?}", rf.exit_windows_deg),
                    );
                }
                let same_margin = match (f.margin_deg, rf.margin_deg) {
                    (None, None) => true,
                    (Some(x), Some(y)) => close(x, y, 1.0),
                    _ => false,
                };
                if !same_margin {
                    push(
                        format!("fences[{i}].margin_deg"),
                        format!("{:?}", f.margin_deg),
                        format!("{:?}", rf.margin_deg),
                    );
                }
            }
            if !close(design.belt_length, belt_length, a) {
                push(
                    "belt_length".into(),
                    design.belt_length.to_string(),
                    belt_length.to_string(),
                );
            }
        }
    }
    let same_finals = design.final_orientations_deg.len() == r.final_orientations_deg.len()
        && design
            .final_orientations_deg
            .iter()
            .zip(&r.final_orientations_deg)
            .all(|(x, y)| close(*x, *y, 1.0));
    if !same_finals {
        push(
            "final_orientations_deg".into(),
            format!("{:?}", design.final_orientations_deg),
            format!("{:?}", r.final_orientations_deg),
        );
    }
    if !close(design.symmetry_slack_deg, r.symmetry_slack_deg, 1.0) {
        push(
            "symmetry_slack_deg".into(),
            design.symmetry_slack_deg.to_string(),
            r.symmetry_slack_deg.to_string(),
        );
    }
    if !close(design.period_deg, r.period_deg, 1.0) {
        push(
            "period_deg".into(),
            design.period_deg.to_string(),
            r.period_deg.to_string(),
        );
    }
    let v = &design.verification;
    if v.classes_checked != r.classes_checked {
        push(
            "verification.classes_checked".into(),
            v.classes_checked.to_string(),
            r.classes_checked.to_string(),
        );
    }
    let same_min = match (v.min_margin_deg, r.min_margin_deg) {
        (None, None) => true,
        (Some(x), Some(y)) => close(x, y, 1.0),
        _ => false,
    };
    if !same_min {
        push(
            "verification.min_margin_deg".into(),
            format!("{:?}", v.min_margin_deg),
            format!("{:?}", r.min_margin_deg),
        );
    }
    let s = &v.simulation;
    match crate::fences::sim::simulate_design(part, design, s.seed, s.passes, tol) {
        Err(e) => push(
            "verification.simulation".into(),
            "a simulation".into(),
            e.to_string(),
        ),
        Ok(sim) => {
            if sim.failures > 0 || sim.max_travel_ratio > 1.0 || sim.max_exit_turn_ratio > 1.0 {
                push(
                    "verification.simulation".into(),
                    "no failures, ratios at most 1".into(),
                    format!(
                        "{} failures, travel ratio {}, exit ratio {}{}",
                        sim.failures,
                        sim.max_travel_ratio,
                        sim.max_exit_turn_ratio,
                        sim.first_failure
                            .as_deref()
                            .map(|s| format!(" ({s})"))
                            .unwrap_or_default()
                    ),
                );
            }
            for (name, x, y) in [
                ("max_travel_ratio", s.max_travel_ratio, sim.max_travel_ratio),
                (
                    "max_exit_turn_deg",
                    s.max_exit_turn_deg,
                    sim.max_exit_turn_deg,
                ),
                (
                    "max_exit_turn_ratio",
                    s.max_exit_turn_ratio,
                    sim.max_exit_turn_ratio,
                ),
            ] {
                if !close(x, y, 1.0) {
                    push(
                        format!("verification.simulation.{name}"),
                        x.to_string(),
                        y.to_string(),
                    );
                }
            }
            if s.failures != sim.failures {
                push(
                    "verification.simulation.failures".into(),
                    s.failures.to_string(),
                    sim.failures.to_string(),
                );
            }
        }
    }
    out
}
