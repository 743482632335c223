//! Planning when steps have set-valued outcomes: a part with knife edges
//! ([`crate::action::branches`]).
//!
//! The state is a set of *outcomes*, one per step of the function with branches over a
//! period: the step's result (a point) or, for a knife edge, the arc of normals from the
//! edge to the next surely stable one. An action at relative angle `δ` takes an outcome
//! into the step that contains it, turned by `δ`: a point must lie strictly inside a step,
//! an arc wholly inside one (both ends, and no breakpoint between them), each at least the
//! margin from the step's breakpoints; the image is the set of those steps' outcomes. The
//! goal is a single point outcome. As in the graph search ([`super::search`]) the classes of
//! `δ` lie between the critical values `b_j − x`, now for every end `x` of every outcome, and
//! the action is the middle of its class.
//!
//! The search is breadth-first by layers (fewest actions), keeping the least total distance
//! into each state (then, among the goals of the first layer that holds one, the least). It
//! is exact; it is not pruned by Goldberg's bound, which assumes point outcomes, and stops
//! with [`PlanError::SearchLimit`] past [`super::options::PlanOptions::max_states`] states. Parts
//! with knife edges are few, and their states shrink within a few actions.

use std::collections::BTreeMap;

use super::{
    costs::StepCosts, options::PlanOptions, table::check_symmetry, table::Move, table::StepTable,
};
use crate::action::branches::Branching;
use crate::action::{model::Action, model::ActionFrame, model::ActionModel};
use crate::angle;
use crate::plan::error::PlanError;
use crate::plan::Plan;

/// The ends of one outcome, in table coordinates: `(lo, hi)`, equal for a point.
type Ends = (f64, f64);

/// Lexicographic cost: unbounded steps, then total finite distance.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost {
    unbounded: u32,
    distance: f64,
}

impl Cost {
    fn add(self, d: f64) -> Cost {
        if d.is_finite() {
            Cost {
                distance: self.distance + d,
                ..self
            }
        } else {
            Cost {
                unbounded: self.unbounded + 1,
                ..self
            }
        }
    }

    fn less(&self, o: &Cost) -> bool {
        (self.unbounded, self.distance) < (o.unbounded, o.distance)
    }
}

/// How a state was first reached at least cost.
#[derive(Debug, Clone)]
struct Reached {
    cost: Cost,
    /// The previous state and the move from it (`None` for the state after the first
    /// action).
    from: Option<(Vec<usize>, Move)>,
}

/// The outcomes of the table's steps and the class machinery of the module docs.
struct Outcomes<'a> {
    t: &'a StepTable,
    ends: Vec<Ends>,
    arc: Vec<bool>,
}

impl Outcomes<'_> {
    /// The image of state `s` under relative action `delta`, with the worst distance and
    /// the smallest margin; `None` when an outcome meets a breakpoint or straddles one.
    fn apply(
        &self,
        s: &[usize],
        action: &Action,
        costs: &StepCosts,
    ) -> Result<Option<(Vec<usize>, f64, f64)>, PlanError> {
        let t = self.t;
        let delta = action.angle;
        let mut img = Vec::with_capacity(s.len());
        let mut cost = 0.0f64;
        let mut margin = f64::INFINITY;
        for &i in s {
            let (lo, hi) = self.ends[i];
            let Some((j, rot_lo, m_lo)) = t.locate(lo + delta) else {
                return Ok(None);
            };
            let Some((j_hi, rot_hi, m_hi)) = t.locate(hi + delta) else {
                return Ok(None);
            };
            // Both ends in one step, and the arc between them inside it: the low end's
            // position in the step plus the arc's length stays below the step's end.
            let x_lo = t.result(j) - rot_lo;
            if j_hi != j || x_lo + (hi - lo) >= t.breakpoint(j + 1) {
                return Ok(None);
            }
            margin = margin.min(m_lo).min(m_hi);
            for (x, rot) in [(lo, rot_lo), (hi, rot_hi)] {
                let psi = angle::normalize(x + delta);
                cost = cost.max(costs.get(action, psi, psi + rot)?);
                if lo == hi {
                    break;
                }
            }
            img.push(j);
        }
        img.sort_unstable();
        img.dedup();
        Ok(Some((img, cost, margin)))
    }

    /// The middles and half-widths of the action classes of state `s` (see the module
    /// docs), wider than twice the table's smallest margin.
    fn classes(&self, s: &[usize]) -> Vec<(f64, f64)> {
        let mut xs = Vec::with_capacity(2 * s.len());
        for &i in s {
            let (lo, hi) = self.ends[i];
            xs.push(lo);
            if hi != lo {
                xs.push(hi);
            }
        }
        self.t
            .classes_of(&xs)
            .into_iter()
            .map(|(lo, hi)| (0.5 * (lo + hi), 0.5 * (hi - lo)))
            .collect()
    }
}

/// The shortest plan (then least total distance) for the function with branches
/// `branching`, costed by `model` (its [`crate::action::branches::BranchModel`]), that
/// takes every branch to one point outcome (see the module docs).
///
/// # Errors
///
/// - [`PlanError::Unorientable`] when no plan orients every branch (with the reason), or the
///   request cannot be met (see [`super::dispatch::plan`]);
/// - [`PlanError::SearchLimit`] past `opts.max_states` states;
/// - [`PlanError::InvalidOption`], [`PlanError::InvalidFunction`], and the distance errors
///   of [`super::dispatch::plan`].
pub(crate) fn plan_branching(
    branching: &Branching,
    model: &dyn ActionModel,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    super::options::check_options(opts)?;
    if !matches!(model.frame(), ActionFrame::Free) {
        return Err(PlanError::Unorientable {
            reason: "set-valued outcomes are planned for free action angles only".into(),
        });
    }
    let costs = StepCosts::new(model);
    let t =
        StepTable::new(&branching.function, &opts.tolerances)?.with_margin(opts.angle_tolerance);
    check_symmetry(&t, opts)?;
    let m = t.per_period;
    let mut ends = Vec::with_capacity(m);
    let mut arc = Vec::with_capacity(m);
    for l in 0..m {
        match branching.arcs[l] {
            Some(a) => {
                ends.push(a);
                arc.push(true);
            }
            None => {
                let r = t.result(l);
                ends.push((r, r));
                arc.push(false);
            }
        }
    }
    let target = match opts.final_normal {
        None => None,
        Some(n) => match t.normal_index(n) {
            Some(i) if !arc[i] => Some(i),
            _ => {
                return Err(PlanError::Unorientable {
                    reason: format!(
                        "normal {:.6}° is not a surely stable normal of the {} function",
                        n.to_degrees(),
                        model.kind().name()
                    ),
                })
            }
        },
    };
    let out = Outcomes { t: &t, ends, arc };
    let is_goal = |s: &[usize]| s.len() == 1 && !out.arc[s[0]] && target.is_none_or(|g| s[0] == g);
    let first = t.first_cost(&StepTable::FIRST, &costs, opts.start_margin)?;
    let all: Vec<usize> = (0..m).collect();
    let mut reached: BTreeMap<Vec<usize>, Reached> = BTreeMap::new();
    reached.insert(
        all.clone(),
        Reached {
            cost: Cost {
                unbounded: 0,
                distance: 0.0,
            }
            .add(first),
            from: None,
        },
    );
    let mut layer = vec![all];
    let mut depth = 1usize;
    let goal = loop {
        let goals: Vec<&Vec<usize>> = layer.iter().filter(|s| is_goal(s)).collect();
        if let Some(best) = goals.into_iter().min_by(|a, b| {
            let (ca, cb) = (reached[*a].cost, reached[*b].cost);
            (ca.unbounded, ca.distance)
                .partial_cmp(&(cb.unbounded, cb.distance))
                .expect("costs are not NaN")
        }) {
            break best.clone();
        }
        if layer.is_empty() {
            return Err(PlanError::Unorientable {
                reason: format!(
                    "no plan takes every branch of the {} function to one orientation: the \
                     states stop shrinking after {} action(s)",
                    model.kind().name(),
                    depth - 1
                ),
            });
        }
        let mut next: Vec<Vec<usize>> = Vec::new();
        for s in &layer {
            let base = reached[s].cost;
            for (delta, half) in out.classes(s) {
                let action = Action {
                    index: depth,
                    angle: delta,
                    window: None,
                };
                let Some((img, d, _)) = out.apply(s, &action, &costs)? else {
                    continue;
                };
                if &img == s {
                    continue;
                }
                let cost = base.add(d);
                let mv = Move {
                    delta,
                    margin: Some(half),
                    cost: d,
                };
                match reached.get_mut(&img) {
                    Some(r) => {
                        // Only a state of this layer can still get cheaper.
                        if next.contains(&img) && cost.less(&r.cost) {
                            *r = Reached {
                                cost,
                                from: Some((s.clone(), mv)),
                            };
                        }
                    }
                    None => {
                        if reached.len() >= opts.max_states {
                            return Err(PlanError::SearchLimit {
                                states: reached.len(),
                                limit: opts.max_states,
                            });
                        }
                        reached.insert(
                            img.clone(),
                            Reached {
                                cost,
                                from: Some((s.clone(), mv)),
                            },
                        );
                        next.push(img);
                    }
                }
            }
        }
        layer = next;
        depth += 1;
    };
    // The moves back from the goal.
    let mut moves = Vec::new();
    let mut at = goal.clone();
    while let Some((prev, mv)) = reached[&at].from.clone() {
        moves.push(mv);
        at = prev;
    }
    moves.push(Move {
        delta: 0.0,
        margin: None,
        cost: first,
    });
    moves.reverse();
    let mut plan = t.assemble(model.kind(), &moves, goal[0], opts);
    plan.knife_normals = branching.knife_normals.clone();
    Ok(plan)
}
