//! Goldberg's interval algorithm (K. Y. Goldberg, *Orienting polygonal parts without
//! sensors*, Algorithmica 10, 1993), on a push or squeeze function.
//!
//! # What is implemented
//!
//! From the paper's description: let `Θ₁` be the widest step of the function (an interval
//! mapped to one normal). Then repeatedly let `Θ_{j+1}` be the widest interval whose image
//! is shorter than `|Θ_j|`, until an interval covers a whole period. With `L` intervals the
//! plan has `L` actions: the first action maps the whole circle onto the set `R` of stable
//! normals, which fits inside `Θ_{L−1}`; each later action shifts the current set into the
//! next smaller interval `Θ_{j}`, whose image fits in `Θ_{j−1}`, down to `Θ₁`, whose image is
//! one normal.
//!
//! Intervals are unions of consecutive steps `i..=l` (open at both ends, width
//! `b_{l+1} − b_i`), images are measured between their first and last results
//! (`r_l − r_i`). A finite set of extent `e` fits strictly inside an open interval of width
//! `W` when `e < W`; with the angle tolerance `τ` this reads `e < W − 2τ`, so every action
//! keeps a margin above `τ`. For each start `i` the longest admissible `l` is found by
//! binary search, so each interval costs `O(m log m)` for `m` steps per period.
//!
//! Inside the allowed window of shifts the algorithm picks the middle of the widest action
//! class (between critical values `b_j − s`), which keeps every orientation away from the
//! breakpoints inside the interval too (Goldberg's analysis treats the image of a whole
//! interval and does not need this; exact replay does).
//!
//! The widths also give the exact number of remaining actions for any set of extent `e`:
//! the smallest `j` with `e < W_j` (0 for a single normal). A set of extent `e ≥ W_j`
//! cannot be collapsed in `j` actions: by induction, every arc holding it has width at
//! least `W_j`, so its image has extent at least `W_{j−1}`. The search uses this bound
//! for pruning.

use super::{costs::StepCosts, options::PlanOptions, table::Move, table::StepTable};
use crate::action::{model::Action, model::ActionFrame, model::ActionModel};
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::plan::Plan;

/// One of Goldberg's intervals: the union of steps `first..=last` (unwrapped indices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// First step (index `< m`).
    pub first: usize,
    /// Last step (unwrapped, `first ≤ last < first + m`).
    pub last: usize,
    /// Width in radians (the period when the interval covers one).
    pub width: f64,
}

/// Goldberg's interval widths `Θ₁, Θ₂, …, Θ_L` of `f`; `Θ_L` covers a period and `L` is
/// the length of a shortest plan.
///
/// # Errors
///
/// [`PlanError::InvalidFunction`] for a malformed function, [`PlanError::Unorientable`]
/// when the widths stop growing before covering a period.
pub fn intervals(f: &StepFunction, opts: &PlanOptions) -> Result<Vec<Interval>, PlanError> {
    widths(&StepTable::new(f, &opts.tolerances)?.with_margin(opts.angle_tolerance))
}

pub(crate) fn widths(t: &StepTable) -> Result<Vec<Interval>, PlanError> {
    let m = t.per_period;
    let mut out: Vec<Interval> = Vec::new();
    let mut first = Interval {
        first: 0,
        last: 0,
        width: f64::NEG_INFINITY,
    };
    for i in 0..m {
        let w = if m == 1 {
            t.period
        } else {
            t.breakpoint(i + 1) - t.breakpoint(i)
        };
        if w > first.width {
            first = Interval {
                first: i,
                last: i,
                width: w,
            };
        }
    }
    out.push(first);
    while out.last().expect("non-empty").last - out.last().expect("non-empty").first + 1 < m {
        let prev = out.last().expect("non-empty").width;
        let limit = prev - 2.0 * t.min_margin;
        let mut best = Interval {
            first: 0,
            last: 0,
            width: f64::NEG_INFINITY,
        };
        for i in 0..m {
            // Largest l in [i, i + m − 1] with r_l − r_i < limit (monotone in l).
            let (mut lo, mut hi) = (i, i + m - 1);
            while lo < hi {
                let mid = (lo + hi).div_ceil(2);
                if t.result(mid) - t.result(i) < limit {
                    lo = mid;
                } else {
                    hi = mid - 1;
                }
            }
            let l = lo;
            let w = if l == i + m - 1 {
                t.period
            } else {
                t.breakpoint(l + 1) - t.breakpoint(i)
            };
            if w > best.width {
                best = Interval {
                    first: i,
                    last: l,
                    width: w,
                };
            }
        }
        if best.width <= prev + t.angle_tol {
            return Err(PlanError::Unorientable {
                reason: format!(
                    "the widest interval whose image is shorter than {:.6}° is no wider: the \
                     function's intervals stop shrinking (degenerate steps)",
                    prev.to_degrees()
                ),
            });
        }
        out.push(best);
    }
    Ok(out)
}

/// The exact number of actions still needed by a state of `len` normals and extent `e`.
pub(crate) fn remaining(ws: &[Interval], tol: f64, len: usize, e: f64) -> usize {
    if len <= 1 {
        return 0;
    }
    ws.iter()
        .position(|w| e < w.width - 2.0 * tol)
        .map_or(ws.len(), |j| j + 1)
}

/// Plans with Goldberg's greedy interval algorithm (see the module docs).
///
/// `opts.final_normal` is ignored (the algorithm does not choose the final normal) and
/// `opts.interval_pruning`/`max_states` do not apply; the rest is as in
/// [`super::dispatch::plan`].
///
/// # Errors
///
/// As [`super::dispatch::plan`].
pub fn plan_goldberg(model: &dyn ActionModel, opts: &PlanOptions) -> Result<Plan, PlanError> {
    plan_goldberg_with(model, &StepCosts::new(model), opts)
}

/// [`plan_goldberg`] with the model's costs given.
pub(crate) fn plan_goldberg_with(
    model: &dyn ActionModel,
    costs: &StepCosts,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    if let ActionFrame::Limited(_) = model.frame() {
        return Err(PlanError::Unorientable {
            reason: format!(
                "Goldberg's interval algorithm needs free action angles; the {} actions are \
                 limited to windows of world angles",
                model.kind().name()
            ),
        });
    }
    super::options::check_options(opts)?;
    let t = StepTable::new(model.function(), &opts.tolerances)?.with_margin(opts.angle_tolerance);
    super::table::check_symmetry(&t, opts)?;
    let ws = widths(&t)?;
    let mut moves = vec![Move {
        delta: 0.0,
        margin: None,
        cost: t.first_cost(&StepTable::FIRST, costs, opts.start_margin)?,
    }];
    let mut state: Vec<usize> = (0..t.per_period).collect();
    for theta in ws[..ws.len() - 1].iter().rev() {
        let (e, start) = t.extent(&state);
        let a = t.results[state[start]];
        let lo = t.breakpoint(theta.first) - a;
        let hi = t.breakpoint(theta.last + 1) - (a + e);
        // Critical values of the state inside the window (lo, hi).
        let mut c = vec![lo, hi];
        for &s in &state {
            for &bj in &t.breakpoints {
                let x = lo + (bj - t.results[s] - lo).rem_euclid(t.period);
                if x > lo && x < hi {
                    c.push(x);
                }
            }
        }
        c.sort_by(f64::total_cmp);
        let (gl, gh) = c
            .windows(2)
            .map(|w| (w[0], w[1]))
            .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)))
            .expect("at least two values");
        if gh - gl <= 2.0 * t.min_margin {
            return Err(PlanError::Unorientable {
                reason: "no room to place the state inside Goldberg's interval".into(),
            });
        }
        let delta = 0.5 * (gl + gh);
        let (img, cost) = t
            .apply(
                &state,
                &Action {
                    index: moves.len(),
                    angle: delta,
                    window: None,
                },
                costs,
            )?
            .ok_or_else(|| PlanError::Unorientable {
                reason: "an orientation met a breakpoint inside Goldberg's interval".into(),
            })?;
        moves.push(Move {
            delta,
            margin: Some(0.5 * (gh - gl)),
            cost,
        });
        state = img;
    }
    debug_assert_eq!(state.len(), 1, "Goldberg's plan collapses the state");
    if state.len() != 1 {
        return Err(PlanError::Unorientable {
            reason: format!("Goldberg's plan left {} orientations", state.len()),
        });
    }
    Ok(t.assemble(model.kind(), &moves, state[0], opts))
}
