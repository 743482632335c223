//! The check of a design file against its part: every stated field recomputed, starting
//! from the exact replay ([`crate::fences::replay`]).
//!
//! Uses no planner code ([`crate::fences::search`]): the replay, the exact bound
//! ([`crate::mechanics::align::guaranteed_advance`]), the belt geometry
//! ([`crate::fences::layout`]) and the belt simulation ([`crate::fences::sim`]).

use crate::angle;
use crate::fences::replay::replay;
use crate::fences::{layout, FenceDesign, PlannedFence};
use crate::geometry::polygon::Part;
use crate::tol::Tolerances;
use crate::tol::{
    DESIGN_FIELD_FLOOR, DESIGN_FIELD_RELATIVE, DESIGN_PUSH_ANGLE_MATCH, FENCE_ANGLE_LIMIT_SLACK_DEG,
};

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
    (a - b).abs()
        <= DESIGN_FIELD_RELATIVE * scale.max(a.abs()).max(b.abs()) + DESIGN_FIELD_FLOOR * scale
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
    if design.kind != crate::action::kind::FileKind::Fences {
        push("kind".into(), design.kind.tag().into(), "fences".into());
    }
    if design.geometry_hash != part.geometry_hash() {
        push(
            "geometry_hash".into(),
            design.geometry_hash.clone(),
            part.geometry_hash(),
        );
        return out;
    }
    if design.part != part.name() {
        push("part".into(), design.part.clone(), part.name().into());
    }
    if design.units != part.units() {
        push("units".into(), design.units.clone(), part.units().into());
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
    let allowance = crate::action::kind::PlanKind::Push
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
        let slack = FENCE_ANGLE_LIMIT_SLACK_DEG;
        if f.angle_deg < design.min_angle_deg - slack || f.angle_deg > design.max_angle_deg + slack
        {
            push(
                format!("fences[{i}].angle_deg"),
                f.angle_deg.to_string(),
                format!("within {}..{}", design.min_angle_deg, design.max_angle_deg),
            );
        }
        let phi = f.side.push_angle(f.angle_deg.to_radians()).to_degrees();
        if angle::diff(phi.to_radians(), f.push_angle_deg.to_radians()).abs()
            > DESIGN_PUSH_ANGLE_MATCH
        {
            push(
                format!("fences[{i}].push_angle_deg"),
                f.push_angle_deg.to_string(),
                phi.to_string(),
            );
        }
        // The end's angle, plus the angle tolerance: the real fence may be set that far off.
        let bound = match &f.tail {
            Some(t) => t.end_angle_deg,
            None => crate::fences::exit_turn_bound(f.angle_deg.to_radians()).to_degrees(),
        } + design.angle_tolerance_deg;
        if let (Some(t), Some(end)) = (&f.tail, design.tail_end_deg) {
            // The last fence's tail ends at the design's tail end; one before it may end
            // early, at an angle between that and the fence's.
            let last = i + 1 == design.fences.len();
            let early = t.end_angle_deg > end && t.end_angle_deg < f.angle_deg;
            if !close(t.end_angle_deg, end, 1.0) && (last || !early) {
                push(
                    format!("fences[{i}].tail.end_angle_deg"),
                    t.end_angle_deg.to_string(),
                    if last {
                        end.to_string()
                    } else {
                        format!("{end} to below the fence's angle {}", f.angle_deg)
                    },
                );
            }
        }
        if f.tail.is_some() && design.tail_end_deg.is_none() {
            push(
                format!("fences[{i}].tail"),
                "a tail".into(),
                "none: the design states no tail_end_deg".into(),
            );
        }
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
        .map(|(f, rf)| {
            PlannedFence::new(
                f.side,
                f.angle_deg.to_radians(),
                rf.distance,
                rf.tail.clone(),
            )
        })
        .collect();
    let reach = crate::fences::Reach::of(
        part,
        &crate::action::robust::PartTolerances {
            cm: design.cm_tolerance,
            vertex: design.vertex_tolerance,
        },
        design.angle_tolerance_deg.to_radians(),
    );
    match layout(&planned, design.belt_width, design.entry, &reach) {
        Err(reason) => push(
            "fences".into(),
            "a layout that fits".into(),
            reason.to_string(),
        ),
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
                if let (Some(t), Some(shape)) = (&f.tail, &rf.tail) {
                    let placed = crate::fences::Fence {
                        position: y,
                        length: len,
                        ..f.clone()
                    };
                    let want =
                        shape.to_tail(crate::fences::straight_end(&placed, design.belt_width));
                    check_tail(i, t, &want, a, &mut push);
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
    if !close(design.final_window_deg, r.final_window_deg, 1.0) {
        push(
            "final_window_deg".into(),
            design.final_window_deg.to_string(),
            r.final_window_deg.to_string(),
        );
    }
    if design.tail_end_deg.is_some() && design.fences.last().is_some_and(|f| f.tail.is_none()) {
        push(
            format!("fences[{}].tail", design.fences.len() - 1),
            "none".into(),
            "a tail (the last fence of a design with tails has one)".into(),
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
    if !v.replay_verified {
        // The replay above verified the design; a file that says otherwise is not this one.
        push(
            "verification.replay_verified".into(),
            "false".into(),
            "true".into(),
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
                (
                    "max_exit_turn_ratio_adversarial",
                    s.max_exit_turn_ratio_adversarial,
                    sim.max_exit_turn_ratio_adversarial,
                ),
                ("max_length_ratio", s.max_length_ratio, sim.max_length_ratio),
                (
                    "max_tail_lever_ratio",
                    s.max_tail_lever_ratio,
                    sim.max_tail_lever_ratio,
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
            for (name, x, y) in [
                ("failures", s.failures, sim.failures),
                (
                    "adversarial_passes",
                    s.adversarial_passes,
                    sim.adversarial_passes,
                ),
            ] {
                if x != y {
                    push(
                        format!("verification.simulation.{name}"),
                        x.to_string(),
                        y.to_string(),
                    );
                }
            }
            if s.first_failure != sim.first_failure {
                push(
                    "verification.simulation.first_failure".into(),
                    format!("{:?}", s.first_failure),
                    format!("{:?}", sim.first_failure),
                );
            }
            if s.failure_kinds != sim.failure_kinds {
                push(
                    "verification.simulation.failure_kinds".into(),
                    format!("{:?}", s.failure_kinds),
                    format!("{:?}", sim.failure_kinds),
                );
            }
        }
    }
    out
}

/// Compares a stated tail with the recomputed one, field by field.
fn check_tail(
    i: usize,
    got: &crate::fences::Tail,
    want: &crate::fences::Tail,
    a: f64,
    push: &mut impl FnMut(String, String, String),
) {
    for (name, x, y, scale) in [
        ("length", got.length, want.length, a),
        ("across", got.across, want.across, a),
        ("along", got.along, want.along, a),
    ] {
        if !close(x, y, scale) {
            push(
                format!("fences[{i}].tail.{name}"),
                x.to_string(),
                y.to_string(),
            );
        }
    }
    let same_points = got.polyline.len() == want.polyline.len()
        && got
            .polyline
            .iter()
            .zip(&want.polyline)
            .all(|(p, q)| close(p.0, q.0, a) && close(p.1, q.1, a));
    if !same_points {
        push(
            format!("fences[{i}].tail.polyline"),
            format!("{} points", got.polyline.len()),
            format!("{} points, recomputed", want.polyline.len()),
        );
    }
    let same_tangents = got.tangent_deg.len() == want.tangent_deg.len()
        && got
            .tangent_deg
            .iter()
            .zip(&want.tangent_deg)
            .all(|(x, y)| close(*x, *y, 1.0));
    if !same_tangents {
        push(
            format!("fences[{i}].tail.tangent_deg"),
            format!("{:?}", got.tangent_deg),
            format!("{:?}", want.tangent_deg),
        );
    }
}
