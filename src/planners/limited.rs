//! Planning with limited action angles: absolute windows of world angles, optionally
//! alternating between groups (see [`crate::action::model::ActionLimits`]).
//!
//! # Method
//!
//! With free angles only the differences between actions matter (see [`super`]); here the
//! world angle of every action must lie in a window, so the search also tracks where the
//! last action may be. A node is `(S, w, I)`: the state `S` (a set of stable normals, as in
//! [`super::search`]), the window `w` of the last action and the interval `I` of world
//! angles that action may take. The classes of `S` are the same open intervals `(lo, hi)`
//! of relative angles `δ` (modulo the period `p`); an action of class `(lo, hi)` into
//! window `W'` may take every angle of
//!
//! ```text
//! I' = (I + [lo + τ, hi − τ] + j·p) ∩ W'      for a whole j,
//! ```
//!
//! `τ` the smallest margin plus the angle tolerance (a Minkowski sum of intervals, so every angle of `I'` has a
//! predecessor in `I` whose difference keeps the margin above `τ`). The first action may
//! take any angle of any window. Layers are generated breadth-first; a node whose
//! interval lies inside one already met with the same state and window is dropped. The
//! first layer holding a goal (one normal, the requested one if any, and with a requested
//! final orientation, an angle of `I` that gives it) gives the plan's length: fewest
//! actions, exactly.
//!
//! The angles are then chosen backwards: the last one in the middle of its interval (or
//! at the angle that gives the requested orientation), each earlier one in its interval at
//! the point nearest the middle of its class, which keeps its margin as large as the later
//! choices allow. Distances are computed for those angles, with the window of each action
//! (a kind's distance may depend on both).
//!
//! # Limits
//!
//! Among the plans of fewest actions the first found is kept, not the one of least total
//! distance (the distances depend on the absolute angles, which are only chosen at the end).

use std::f64::consts::PI;

use rustc_hash::FxHashMap;

use super::{classes::Scratch, costs::StepCosts, options::PlanOptions, table::StepTable};
use crate::action::{kind::PlanKind, model::Action, model::ActionLimits};
use crate::angle;
use crate::plan::error::PlanError;
use crate::plan::{Plan, PlanStep};

/// Intervals of world angles `(from, to)`.
type Intervals = Vec<(f64, f64)>;

/// A node of the layered search.
#[derive(Debug, Clone)]
struct Node {
    /// The state: stable normals (step indices), sorted; empty before the first action.
    state: Vec<usize>,
    /// The window of the last action.
    window: usize,
    /// The interval of world angles the last action may take.
    lo: f64,
    hi: f64,
    /// The parent and the class `(lo, hi)` of relative angles of the move from it, with the
    /// period shift `j·p` that was added.
    parent: Option<(usize, f64, f64, f64)>,
}

/// Plans on table `t` with the windows of `limits` (see the module docs).
pub(crate) fn plan(
    t: &StepTable,
    kind: PlanKind,
    limits: &ActionLimits,
    costs: &StepCosts,
    opts: &PlanOptions,
    target: Option<usize>,
) -> Result<Plan, PlanError> {
    check_limits(limits)?;
    let tol = edge(t);
    let p = t.period;
    let mut nodes: Vec<Node> = Vec::new();
    // Intervals met so far for each (state, window).
    let mut met: FxHashMap<(Vec<usize>, usize), Intervals> = FxHashMap::default();
    let all: Vec<usize> = (0..t.per_period).collect();
    let mut frontier = Vec::new();
    for (w, win) in limits.windows.iter().enumerate() {
        nodes.push(Node {
            state: all.clone(),
            window: w,
            lo: win.from,
            hi: win.to,
            parent: None,
        });
        met.entry((all.clone(), w))
            .or_default()
            .push((win.from, win.to));
        frontier.push(nodes.len() - 1);
    }
    let mut scratch = Scratch::default();
    let mut depth = 1usize;
    // Free angles need at most about 2m actions (Goldberg); windows may need more.
    let max_depth = 4 * t.per_period + 8;
    loop {
        if let Some((n, last)) = frontier
            .iter()
            .find_map(|&n| goal_angle(t, &nodes[n], target, opts).map(|a| (n, a)))
        {
            return assemble(t, kind, costs, opts, &nodes, n, last);
        }
        if frontier.is_empty() || depth > max_depth {
            return Err(PlanError::Unorientable {
                reason: format!(
                    "no sequence of {} actions within the allowed windows ({}){} orients the \
                     part",
                    if frontier.is_empty() {
                        "any number of".to_string()
                    } else {
                        format!("up to {max_depth}")
                    },
                    describe(limits),
                    if limits.alternate {
                        ", alternating between groups"
                    } else {
                        ""
                    }
                ),
            });
        }
        let mut next = Vec::new();
        for &n in &frontier {
            let node = nodes[n].clone();
            let mut classes: Vec<(f64, f64, Vec<usize>)> = Vec::new();
            t.sweep_classes(&node.state, None, &mut scratch, |c| {
                classes.push((c.lo, c.hi, t.members(c.image)));
                Ok(())
            })?;
            for (lo, hi, image) in classes {
                let (dlo, dhi) = (lo + tol, hi - tol);
                for (w, win) in limits.windows.iter().enumerate() {
                    if limits.alternate && win.group == limits.windows[node.window].group {
                        continue;
                    }
                    let (reach_lo, reach_hi) = (node.lo + dlo, node.hi + dhi);
                    let jmin = ((win.from - reach_hi) / p).ceil() as i64;
                    let jmax = ((win.to - reach_lo) / p).floor() as i64;
                    for j in jmin..=jmax {
                        let shift = j as f64 * p;
                        let a = (reach_lo + shift).max(win.from);
                        let b = (reach_hi + shift).min(win.to);
                        if b < a {
                            continue;
                        }
                        let seen = met.entry((image.clone(), w)).or_default();
                        if seen.iter().any(|&(x, y)| x <= a && b <= y) {
                            continue;
                        }
                        seen.push((a, b));
                        if nodes.len() >= opts.max_states {
                            return Err(PlanError::SearchLimit {
                                states: nodes.len(),
                                limit: opts.max_states,
                            });
                        }
                        nodes.push(Node {
                            state: image.clone(),
                            window: w,
                            lo: a,
                            hi: b,
                            parent: Some((n, lo, hi, shift)),
                        });
                        next.push(nodes.len() - 1);
                    }
                }
            }
        }
        frontier = next;
        depth += 1;
    }
}

/// How far inside its class every chosen relative angle stays: the smallest margin plus
/// the angle tolerance, so that the margin the replay measures (which must exceed the
/// smallest margin) survives the round-off of adding and subtracting world angles.
fn edge(t: &StepTable) -> f64 {
    t.min_margin + t.angle_tol
}

/// Refuses windows that are empty, wider than a turn or not finite.
fn check_limits(limits: &ActionLimits) -> Result<(), PlanError> {
    let bad = |field: String, reason: &str| PlanError::InvalidPlan {
        field,
        reason: reason.into(),
    };
    if limits.windows.is_empty() {
        return Err(bad(
            "windows".into(),
            "a limited kind needs at least one window",
        ));
    }
    for (i, w) in limits.windows.iter().enumerate() {
        if !(w.from.is_finite() && w.to.is_finite() && w.from <= w.to) {
            return Err(bad(
                format!("windows[{i}]"),
                "must be finite with from <= to",
            ));
        }
        if w.to - w.from > std::f64::consts::TAU {
            return Err(bad(format!("windows[{i}]"), "must be at most a turn wide"));
        }
    }
    if limits.alternate {
        let g = limits.windows[0].group;
        if limits.windows.iter().all(|w| w.group == g) {
            return Err(bad(
                "alternate".into(),
                "alternating actions need windows of at least two groups",
            ));
        }
    }
    Ok(())
}

/// The windows in degrees, for messages.
fn describe(limits: &ActionLimits) -> String {
    limits
        .windows
        .iter()
        .map(|w| {
            format!(
                "[{:.3}°, {:.3}°] group {}",
                w.from.to_degrees(),
                w.to.to_degrees(),
                w.group
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The angle of the last action if `node` is a goal: one normal (the target, if any) and,
/// with a requested final orientation, an angle of the node's interval that gives it.
fn goal_angle(
    t: &StepTable,
    node: &Node,
    target: Option<usize>,
    opts: &PlanOptions,
) -> Option<f64> {
    if node.state.len() != 1 || target.is_some_and(|g| node.state[0] != g) {
        return None;
    }
    let r = t.results[node.state[0]];
    match opts.final_orientation {
        None => Some(0.5 * (node.lo + node.hi)),
        Some(want) => {
            // θ = φ + π − r ≡ want (mod p): φ ≡ want − π + r.
            let base = want - PI + r;
            let j = ((node.lo - base) / t.period).ceil();
            let phi = base + j * t.period;
            (phi <= node.hi).then_some(phi)
        }
    }
}

/// Chooses the angles backwards from the goal node `goal` with last angle `last`, costs
/// them and builds the plan.
#[allow(clippy::too_many_arguments)]
fn assemble(
    t: &StepTable,
    kind: PlanKind,
    costs: &StepCosts,
    opts: &PlanOptions,
    nodes: &[Node],
    goal: usize,
    last: f64,
) -> Result<Plan, PlanError> {
    // (node, angle, margin) from the goal back to the first action.
    let mut chain: Vec<(usize, f64, Option<f64>)> = Vec::new();
    let (mut n, mut phi) = (goal, last);
    loop {
        let node = &nodes[n];
        match node.parent {
            None => {
                chain.push((n, phi, None));
                break;
            }
            Some((parent, lo, hi, shift)) => {
                // The parent's angle: in its interval, as near as possible to the middle
                // of the class, with the margin kept above the tolerance.
                let pn = &nodes[parent];
                let tol = edge(t);
                let (a, b) = (
                    (phi - shift - (hi - tol)).max(pn.lo),
                    (phi - shift - (lo + tol)).min(pn.hi),
                );
                // The interval was built as a Minkowski sum, so a predecessor exists; round-off
                // may cross the two ends by an ulp or so, then the clamp takes `b`.
                debug_assert!(
                    a <= b + t.angle_tol,
                    "the interval of a node has a predecessor: {a} > {b}"
                );
                let before = (phi - shift - 0.5 * (lo + hi)).clamp(a.min(b), b);
                let delta = phi - before - shift;
                chain.push((n, phi, Some((delta - lo).min(hi - delta))));
                phi = before;
                n = parent;
            }
        }
    }
    chain.reverse();
    let mut steps = Vec::with_capacity(chain.len());
    for (k, &(n, phi, margin)) in chain.iter().enumerate() {
        let action = Action {
            index: k,
            angle: phi,
            window: Some(nodes[n].window),
        };
        let cost = if k == 0 {
            t.first_cost(&action, costs, opts.start_margin)?
        } else {
            // The previous state meets this action at δ = φ_k − φ_{k−1}.
            let prev = &nodes[chain[k - 1].0];
            t.cost_at(&prev.state, phi - chain[k - 1].1, &action, costs)?
        };
        steps.push(PlanStep {
            angle: angle::normalize(phi),
            margin,
            guaranteed_distance: cost,
        });
    }
    let (goal_node, phi_last, _) = chain[chain.len() - 1];
    let r = t.results[nodes[goal_node].state[0]];
    let base = (phi_last + PI - r).rem_euclid(t.period);
    Ok(Plan {
        kind,
        steps,
        final_orientations: (0..t.periods).map(|j| base + j as f64 * t.period).collect(),
        final_normal: r.rem_euclid(t.period),
        period: t.period,
        start_margin: opts.start_margin,
        start_coverage: t.start_coverage(opts.start_margin),
        angle_tolerance: t.min_margin,
        part_tolerances: None,
        knife_normals: Vec::new(),
        symmetry_slack: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::{model::ActionModel, model::ActionWindow, model::FunctionModel};
    use crate::geometry::polygon::Part;
    use crate::planners::dispatch::plan;
    use crate::tol::Tolerances;
    use crate::verify::verify_plan;
    use std::f64::consts::TAU;

    fn part(name: &str, v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part(name, v, &Tolerances::default())
    }

    fn parts() -> Vec<Part> {
        vec![
            part(
                "rect",
                &[(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)],
            ),
            part("tri", &[(0.0, 0.0), (40.0, 0.0), (0.0, 30.0)]),
            part(
                "l",
                &[
                    (0.0, 0.0),
                    (40.0, 0.0),
                    (40.0, 10.0),
                    (10.0, 10.0),
                    (10.0, 31.0),
                    (0.0, 31.0),
                ],
            ),
        ]
    }

    fn rotation(a: f64, b: f64) -> f64 {
        (b - a).abs()
    }

    fn model(p: &Part, limits: Option<ActionLimits>) -> FunctionModel<fn(f64, f64) -> f64> {
        let f = PlanKind::Push.function(p, &Tolerances::default());
        let m = FunctionModel::new(PlanKind::Push, f, rotation as fn(f64, f64) -> f64);
        match limits {
            Some(l) => m.with_limits(l),
            None => m,
        }
    }

    fn window(from_deg: f64, to_deg: f64, group: usize) -> ActionWindow {
        ActionWindow {
            from: from_deg.to_radians(),
            to: to_deg.to_radians(),
            group,
        }
    }

    /// The window of `angle` (modulo a turn) among `limits`, if any.
    fn window_of(limits: &ActionLimits, angle: f64) -> Option<usize> {
        limits.windows.iter().position(|w| {
            let x = w.from + (angle - w.from).rem_euclid(TAU);
            x <= w.to + 1e-12
        })
    }

    #[test]
    fn a_window_of_a_whole_turn_plans_as_short_as_free_angles() {
        for p in parts() {
            let free = plan(&model(&p, None), &PlanOptions::default()).unwrap();
            let limits = ActionLimits {
                windows: vec![window(0.0, 360.0, 0)],
                alternate: false,
            };
            let m = model(&p, Some(limits));
            let lim = plan(&m, &PlanOptions::default()).unwrap();
            assert_eq!(lim.steps.len(), free.steps.len(), "{}", p.name());
            let r = verify_plan(m.function(), &lim.angles(), &Tolerances::default()).unwrap();
            assert!(r.is_verified(), "{}: {r:?}", p.name());
        }
    }

    #[test]
    fn alternating_windows_are_kept_and_the_plan_verifies() {
        let limits = ActionLimits {
            windows: vec![window(60.0, 120.0, 0), window(240.0, 300.0, 1)],
            alternate: true,
        };
        for p in parts() {
            let m = model(&p, Some(limits.clone()));
            let pl = plan(&m, &PlanOptions::default()).unwrap();
            let groups: Vec<usize> = pl
                .steps
                .iter()
                .map(|s| {
                    let w = window_of(&limits, s.angle).expect("every angle in a window");
                    limits.windows[w].group
                })
                .collect();
            assert!(groups.windows(2).all(|g| g[0] != g[1]), "{groups:?}");
            let r = verify_plan(m.function(), &pl.angles(), &Tolerances::default()).unwrap();
            assert!(r.is_verified(), "{}: {r:?}", p.name());
            assert!(pl.steps.iter().skip(1).all(|s| s.margin.unwrap() > 1e-9));
            // The stated final orientation is the replay's.
            let got = r.final_orientations[0];
            let d = (pl.final_orientations[0] - got).rem_euclid(pl.period);
            assert!(
                d.min(pl.period - d) < 1e-9,
                "{} vs {got}",
                pl.final_orientations[0]
            );
        }
    }

    #[test]
    fn a_requested_final_orientation_is_met_inside_the_windows() {
        let limits = ActionLimits {
            windows: vec![window(60.0, 120.0, 0), window(240.0, 300.0, 1)],
            alternate: true,
        };
        let p = &parts()[2];
        let m = model(p, Some(limits));
        let want = 0.7;
        let opts = PlanOptions {
            final_orientation: Some(want),
            ..PlanOptions::default()
        };
        let pl = plan(&m, &opts).unwrap();
        let r = verify_plan(m.function(), &pl.angles(), &Tolerances::default()).unwrap();
        assert!(r.is_verified());
        let d = (r.final_orientations[0] - want).rem_euclid(pl.period);
        assert!(d.min(pl.period - d) < 1e-9, "{r:?}");
    }

    #[test]
    fn one_fixed_angle_cannot_orient_a_rectangle() {
        let limits = ActionLimits {
            windows: vec![window(30.0, 30.001, 0)],
            alternate: false,
        };
        let p = &parts()[0];
        let e = plan(&model(p, Some(limits)), &PlanOptions::default()).unwrap_err();
        assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
        assert!(e.to_string().contains("30.000°"), "{e}");
    }

    #[test]
    fn alternation_needs_two_groups() {
        let limits = ActionLimits {
            windows: vec![window(0.0, 90.0, 0)],
            alternate: true,
        };
        let e = plan(&model(&parts()[0], Some(limits)), &PlanOptions::default()).unwrap_err();
        assert!(e.to_string().contains("alternate"), "{e}");
    }
}
