//! Planners on the step function of a kind's action model ([`crate::action`]).
//!
//! # Model
//!
//! A plan is a sequence of actions at world angles `φ₁, φ₂, …` (see [`crate::plan`] for the
//! conventions). For a kind with free angles ([`crate::action::model::ActionFrame::Free`]: push,
//! squeeze) only the differences `δ = φ_{k+1} − φ_k` matter: if the part rests with
//! part-frame normal `r` facing the last action, the next action meets it at
//! `ψ = r + δ` and leaves it at `f(ψ)`, where `f` is the push or squeeze function.
//!
//! The **state** is the set of part-frame normals the part may rest on. Before the first
//! action it is the whole circle; the first action (at any angle) maps the circle onto the
//! set `R` of all stable normals, one per step of `f` in a period. Every later state is a
//! subset of `R` modulo the period `p`, held exactly as a sorted list of step indices (no
//! tolerance is involved in telling states apart). The goal is a single normal.
//!
//! For a state `S`, the relative angle `δ` acts alike between the *critical values*
//! `b_j − s` (`b_j` a breakpoint, `s ∈ S`), taken modulo `p`: at most `|S|·m` classes, for
//! `m` steps per period. The planner uses the middle of each class, so the chosen angle has
//! the largest margin `(hi − lo)/2` to a breakpoint for every orientation entering the step,
//! and the plan reports that margin.
//!
//! # Planners
//!
//! - [`plan`]: graph search ([`search`]) over states with petgraph's A*: fewest actions
//!   first, then least total guaranteed distance. Each step's distance is the worst over
//!   the orientations entering it, `max_{s∈S} d(s + δ, f(s + δ))`, from the model's
//!   [`crate::action::model::ActionModel::step_distance`] `d(ψ_start, result)`, kept by its
//!   arguments so that no step is costed twice (for the first step, the worst over every start at least
//!   [`PlanOptions::start_margin`] from a breakpoint, at the covered ends of each step;
//!   `+∞` counts as an unbounded step, which the search avoids first). By default the search is
//!   pruned with the exact remaining-length bound of Goldberg's interval widths
//!   ([`goldberg`]); [`PlanOptions::interval_pruning`] `= false` runs plain breadth-first
//!   layers instead (independent of Goldberg, for tests).
//! - [`goldberg::plan_goldberg`]: Goldberg's greedy interval algorithm (1993), which yields
//!   a plan of the same (optimal) length.
//! - For a kind whose angles are limited to windows
//!   ([`crate::action::model::ActionFrame::Limited`]: pushers fixed within angle ranges), [`plan`]
//!   runs a layered search that also tracks where the last action may be (module `limited`:
//!   fewest actions, every angle inside its window, alternation kept); Goldberg's
//!   algorithm does not apply. Conveyor fences, whose steps hand on orientation windows
//!   rather than points, have a search of their own ([`crate::fences::search`]).
//! - [`part::plan_part`]: a real part end to end (its kind's model, search cross-checked
//!   with Goldberg, exact replay).
//!
//! # Properties
//!
//! - every plan verifies ([`crate::verify`]) to one orientation modulo the period;
//! - Goldberg's algorithm and the search give the same length;
//! - plans of an `n`-gon have at most `2n − 1` steps (Chen & Ierardi 1995);
//! - the length does not change when the function is shifted (the part rotated).

use std::f64::consts::{PI, TAU};

use crate::action::{model::Action, model::ActionFrame, model::ActionModel};
use crate::angle;
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::plan::{Plan, PlanKind, PlanStep};
use crate::tol::Tolerances;

pub mod branching;
mod costs;
pub mod goldberg;
mod limited;
pub mod part;
pub mod search;

pub(crate) use costs::StepCosts;

pub use goldberg::plan_goldberg;

/// Default for [`PlanOptions::max_states`].
pub const DEFAULT_MAX_STATES: usize = 200_000;

/// Default for [`PlanOptions::beam_width`].
pub const DEFAULT_BEAM_WIDTH: usize = 8;

/// What a caller asks of a plan, and how to search.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Tolerances; `angle` is the smallest margin to a breakpoint an action may have.
    pub tolerances: Tolerances,
    /// The wanted final world orientation (radians, modulo the period). `None`: the first
    /// action is at world angle 0.
    pub final_orientation: Option<f64>,
    /// The part-frame normal (radians) that must face the last fence or jaw at the end;
    /// it must be a stable normal of the function. `None`: any.
    pub final_normal: Option<f64>,
    /// Ask for one final orientation modulo a full turn. A function whose period is less
    /// than 2π (a symmetric part, every squeeze function) cannot give that.
    pub unique_modulo_full_turn: bool,
    /// Prune the search with Goldberg's remaining-length bound (fast, default). When
    /// `false`, search breadth-first without it.
    pub interval_pruning: bool,
    /// Stop with [`PlanError::SearchLimit`] after this many states.
    pub max_states: usize,
    /// With `interval_pruning`, the most states expanded per layer (the cheapest so far).
    /// Plans stay shortest; the total distance is exactly least only when no layer holds
    /// more states than this (`usize::MAX`: always exact, may be slow for functions with
    /// many steps).
    pub beam_width: usize,
    /// How far (radians) from an unstable equilibrium an initial orientation must be for the
    /// first action's guaranteed distance to cover it. A part balanced on a breakpoint (a
    /// vertex pointing straight at the fence) may take arbitrarily long to leave it: the
    /// COR-locus bound grows without limit there, so the first step's distance is the worst
    /// over the starts at least this far from every breakpoint. Default
    /// [`DEFAULT_START_MARGIN`].
    pub start_margin: f64,
    /// The error (radians) of a fence or jaw angle as set on the machine: every action after
    /// the first keeps every orientation that enters it farther than this from a
    /// breakpoint of the function, so an action set up to this far off acts the same.
    /// Default [`DEFAULT_ANGLE_TOLERANCE`]; `0` asks only for the numerical angle
    /// tolerance ([`Tolerances::angle`]).
    pub angle_tolerance: f64,
    /// How far the part as made may differ from its file (CM and vertices), for
    /// [`part::plan_part`]: the plan must hold for every part within these, or the part is
    /// refused (see [`crate::action::robust`]). `None`: the default for the part,
    /// [`crate::action::robust::PartTolerances::default_for`].
    pub part_tolerances: Option<crate::action::robust::PartTolerances>,
}

/// Default [`PlanOptions::angle_tolerance`]: 0.5°, a fence or jaw set with an ordinary
/// protractor or indexing plate (a fixture is set to a fraction of a degree, never to a
/// thousandth).
pub const DEFAULT_ANGLE_TOLERANCE: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Default [`PlanOptions::start_margin`]: 1° (0.01745 rad), well inside any real part's
/// orientation uncertainty, and where the bound for a push is still finite and moderate.
pub const DEFAULT_START_MARGIN: f64 = std::f64::consts::PI / 180.0;

impl PlanOptions {
    /// The defaults with no tolerance but the numerical one: exact fence or jaw angles
    /// (`angle_tolerance` 0) and an exact part (CM and vertex tolerances 0). Plans are then
    /// those of the ideal mechanics, as combinatorial results (shortest plans, Goldberg's
    /// length) are stated; knife edges too shallow to count are still refused.
    pub fn exact() -> Self {
        Self {
            angle_tolerance: 0.0,
            part_tolerances: Some(crate::action::robust::PartTolerances {
                cm: 0.0,
                vertex: 0.0,
            }),
            ..Self::default()
        }
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            final_orientation: None,
            final_normal: None,
            unique_modulo_full_turn: false,
            interval_pruning: true,
            max_states: DEFAULT_MAX_STATES,
            beam_width: DEFAULT_BEAM_WIDTH,
            start_margin: DEFAULT_START_MARGIN,
            angle_tolerance: DEFAULT_ANGLE_TOLERANCE,
            part_tolerances: None,
        }
    }
}

/// Finds a shortest plan (fewest actions, then least total guaranteed distance) that
/// orients a part whose kind is `model`: its step function, allowed actions and step
/// distances (see [`crate::action`]).
///
/// # Errors
///
/// - [`PlanError::Unorientable`] when the request cannot be met: a unique orientation
///   modulo a full turn for a function with a smaller period, a final normal that is not
///   stable, or a function whose intervals stop shrinking;
/// - [`PlanError::InvalidFunction`] for a malformed or non-periodic function;
/// - [`PlanError::Distance`] when the model's step distance fails, and
///   [`PlanError::InvalidDistance`] when it returns a negative value or NaN;
/// - [`PlanError::SearchLimit`] when more than `opts.max_states` states are met.
///
/// # Examples
///
/// A rectangle-like squeeze function (period π, a wide and a narrow step) needs 2 squeezes:
///
/// ```
/// use pushplan::action::{FunctionModel, PlanKind};
/// use pushplan::mechanics::{Step, StepFunction};
/// use pushplan::planners::{plan, PlanOptions};
/// use std::f64::consts::PI;
///
/// let w = 0.6; // half-width of the wide step
/// let mut steps = Vec::new();
/// for j in 0..2 {
///     let o = j as f64 * PI;
///     steps.push(Step { from: o + PI - w, to: o + PI + w, result: o + PI });
///     steps.push(Step { from: o + PI + w, to: o + 2.0 * PI - w, result: o + 1.5 * PI });
/// }
/// let f = StepFunction { steps, period: PI };
/// let m = FunctionModel::new(PlanKind::Squeeze, f, |a: f64, b: f64| (b - a).abs());
/// let p = plan(&m, &PlanOptions::default()).unwrap();
/// assert_eq!(p.steps.len(), 2);
/// ```
pub fn plan(model: &dyn ActionModel, opts: &PlanOptions) -> Result<Plan, PlanError> {
    plan_with(model, &StepCosts::new(model), opts)
}

/// [`plan`] with the model's costs given (so that a caller can share them with
/// [`goldberg::plan_goldberg`]).
pub(crate) fn plan_with(
    model: &dyn ActionModel,
    costs: &StepCosts,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    check_options(opts)?;
    let t = StepTable::new(model.function(), &opts.tolerances)?.with_margin(opts.angle_tolerance);
    check_symmetry(&t, opts)?;
    let target = match opts.final_normal {
        None => None,
        Some(n) => Some(t.normal_index(n).ok_or_else(|| PlanError::Unorientable {
            reason: format!(
                "normal {:.6}° is not a stable normal of the {} function (stable normals modulo {:.6}°: {})",
                n.to_degrees(),
                model.kind().name(),
                t.period.to_degrees(),
                t.results.iter()
                    .map(|r| format!("{:.3}°", r.rem_euclid(t.period).to_degrees()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?),
    };
    match model.frame() {
        ActionFrame::Free => {
            let (moves, last) = search::search(&t, costs, opts, target)?;
            Ok(t.assemble(model.kind(), &moves, last, opts))
        }
        ActionFrame::Limited(limits) => {
            limited::plan(&t, model.kind(), &limits, costs, opts, target)
        }
    }
}

/// Refuses options out of their ranges: a start margin below
/// [`crate::tol::MIN_START_MARGIN`] or from a right angle on, an angle tolerance that is
/// negative, not finite or from 45° on.
pub(crate) fn check_options(opts: &PlanOptions) -> Result<(), PlanError> {
    let m = opts.start_margin;
    if !(crate::tol::MIN_START_MARGIN..0.5 * PI).contains(&m) {
        return Err(PlanError::InvalidOption {
            option: "start_margin",
            reason: format!(
                "must be at least {:.1e}° (below it the first step's distance grows without \
                 bound and f64 cannot tell the covered starts from the breakpoint) and below \
                 90°, got {}°",
                crate::tol::MIN_START_MARGIN.to_degrees(),
                m.to_degrees()
            ),
        });
    }
    let a = opts.angle_tolerance;
    if !(0.0..0.25 * PI).contains(&a) {
        return Err(PlanError::InvalidOption {
            option: "angle_tolerance",
            reason: format!("must be at least 0° and below 45°, got {}°", a.to_degrees()),
        });
    }
    Ok(())
}

pub(crate) fn check_symmetry(t: &StepTable, opts: &PlanOptions) -> Result<(), PlanError> {
    if opts.unique_modulo_full_turn && t.periods > 1 {
        return Err(PlanError::Unorientable {
            reason: format!(
                "the function has period {:.6}° ({}-fold symmetry): orientations can only be \
                 told apart modulo the period, not modulo 360°",
                t.period.to_degrees(),
                t.periods
            ),
        });
    }
    Ok(())
}

/// One action class met by [`StepTable::sweep_classes`].
#[derive(Debug)]
pub(crate) struct ClassView<'a> {
    /// The class is the open interval `(lo, hi)` of relative angles.
    pub lo: f64,
    pub hi: f64,
    /// The image: bit `j` set when some orientation ends in step `j`.
    pub image: &'a [u64],
    /// Whether the image differs from the previous class's (always true for the first).
    pub changed: bool,
    /// Whether the image has at most one normal or an extent below the sweep's limit
    /// (always true without one), kept up to date crossing by crossing.
    pub fits: bool,
    /// The step of each orientation of the state, in the state's order.
    pub steps: &'a [usize],
}

/// One action found by a planner, relative to the previous one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Move {
    /// `φ_k − φ_{k−1}` (0 for the first).
    pub delta: f64,
    /// Margin to the nearest breakpoint; `None` for the first action.
    pub margin: Option<f64>,
    /// Guaranteed distance of the action.
    pub cost: f64,
}

/// A step function reduced to one period: breakpoints `b_i` and results `r_i`,
/// `i < m` (`m` steps per period), with `b_0 ∈ [0, 2π)` and everything unwrapped above it.
#[derive(Debug, Clone)]
pub(crate) struct StepTable {
    /// Steps per period, `m`.
    pub per_period: usize,
    /// The period `p`.
    pub period: f64,
    /// Periods per turn, `k = 2π / p`.
    pub periods: usize,
    /// Breakpoints `b_i` (step starts) of one period, increasing.
    pub breakpoints: Vec<f64>,
    /// Results `r_i` of one period, `r_i ∈ [b_i, b_{i+1}]`.
    pub results: Vec<f64>,
    /// Two angles closer than this are the same angle ([`Tolerances::angle`]).
    pub angle_tol: f64,
    /// Every orientation entering an action after the first stays farther than this from
    /// every breakpoint ([`PlanOptions::angle_tolerance`], at least `angle_tol`).
    pub min_margin: f64,
}

impl StepTable {
    pub fn new(f: &StepFunction, tol: &Tolerances) -> Result<Self, PlanError> {
        let invalid = |reason: String| PlanError::InvalidFunction { reason };
        f.check_invariants(tol.angle).map_err(invalid)?;
        let n = f.steps.len();
        let k = (TAU / f.period).round() as usize;
        if k == 0 || n % k != 0 {
            return Err(invalid(format!(
                "{n} steps cannot repeat {k} times in a turn (period {})",
                f.period
            )));
        }
        let m = n / k;
        let p = f.period;
        for i in m..n {
            let (a, b) = (f.steps[i - m], f.steps[i]);
            if (b.from - a.from - p).abs() > tol.angle
                || (b.result - a.result - p).abs() > tol.angle
            {
                return Err(invalid(format!(
                    "steps {} and {i} differ by more than the period {p}",
                    i - m
                )));
            }
        }
        for (i, s) in f.steps[..m].iter().enumerate() {
            if s.margin() <= tol.angle {
                return Err(invalid(format!(
                    "step {i}: its result lies on a breakpoint (not a stable orientation)"
                )));
            }
        }
        Ok(Self {
            per_period: m,
            period: p,
            periods: k,
            breakpoints: f.steps[..m].iter().map(|s| s.from).collect(),
            results: f.steps[..m].iter().map(|s| s.result).collect(),
            angle_tol: tol.angle,
            min_margin: tol.angle,
        })
    }

    /// The same table with every action's margin above `margin` (radians; at least the
    /// angle tolerance).
    pub fn with_margin(self, margin: f64) -> Self {
        Self {
            min_margin: margin.max(self.angle_tol),
            ..self
        }
    }

    /// Unwrapped breakpoint `l` (any `l`, periodic continuation).
    pub fn breakpoint(&self, l: usize) -> f64 {
        self.breakpoints[l % self.per_period] + (l / self.per_period) as f64 * self.period
    }

    /// Unwrapped result `l`.
    pub fn result(&self, l: usize) -> f64 {
        self.results[l % self.per_period] + (l / self.per_period) as f64 * self.period
    }

    /// The step index (`< m`) containing `psi`, the rotation `result − psi`, and the margin
    /// to the nearest breakpoint; `None` within `tol` of a breakpoint.
    pub fn locate(&self, psi: f64) -> Option<(usize, f64, f64)> {
        let b0 = self.breakpoints[0];
        let x = b0 + (psi - b0).rem_euclid(self.period);
        let i = self.breakpoints.partition_point(|&b| b <= x).max(1) - 1;
        let upper = self.breakpoint(i + 1);
        let margin = (x - self.breakpoints[i]).min(upper - x);
        if margin <= self.angle_tol {
            None
        } else {
            Some((i, self.results[i] - x, margin))
        }
    }

    /// The index of the stable normal `n` (modulo the period), if any.
    pub fn normal_index(&self, n: f64) -> Option<usize> {
        (0..self.per_period).find(|&i| {
            let d = (self.results[i] - n).rem_euclid(self.period);
            d.min(self.period - d) <= self.angle_tol
        })
    }

    /// Whether the state `bits` has at most one normal or an extent below `limit`:
    /// [`StepTable::extent_of_bits`]`(bits) < limit` for two or more normals (the same
    /// comparison, rounding included: `p − gap < limit` for some gap between consecutive
    /// normals), stopping at the first such gap.
    /// The reference the tests hold [`ClassView::fits`] to.
    #[cfg(test)]
    pub fn fits(&self, bits: &[u64], limit: f64) -> bool {
        let mut steps = set_bits(bits);
        let Some(first) = steps.next() else {
            return true;
        };
        let mut prev = first;
        for i in steps {
            if self.period - (self.results[i] - self.results[prev]) < limit {
                return true;
            }
            prev = i;
        }
        first == prev
            || self.period - (self.results[first] + self.period - self.results[prev]) < limit
    }

    /// [`StepTable::extent`]`(members(bits)).0`, without building the list.
    pub fn extent_of_bits(&self, bits: &[u64]) -> f64 {
        let mut steps = set_bits(bits);
        let Some(first) = steps.next() else {
            return 0.0;
        };
        let (mut prev, mut widest, mut n) = (first, f64::NEG_INFINITY, 1usize);
        for i in steps {
            widest = widest.max(self.results[i] - self.results[prev]);
            prev = i;
            n += 1;
        }
        if n > 1 {
            let gap = self.results[first] + self.period - self.results[prev];
            self.period - widest.max(gap)
        } else {
            0.0
        }
    }

    /// Extent of a state (length of the smallest arc modulo `p` holding it) and the
    /// position in `s` where that arc starts.
    pub fn extent(&self, s: &[usize]) -> (f64, usize) {
        if s.len() <= 1 {
            return (0.0, 0);
        }
        let mut best = (f64::NEG_INFINITY, 0);
        for t in 0..s.len() {
            let next = if t + 1 < s.len() {
                self.results[s[t + 1]]
            } else {
                self.results[s[0]] + self.period
            };
            let gap = next - self.results[s[t]];
            if gap > best.0 {
                best = (gap, (t + 1) % s.len());
            }
        }
        (self.period - best.0, best.1)
    }

    /// The action classes of state `s`: open intervals `(lo, hi)` of `δ` (in `[0, 2p)`,
    /// `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i` modulo `p`. The
    /// reference that the tests hold [`StepTable::class_images`] to.
    #[cfg(test)]
    pub fn classes(&self, s: &[usize]) -> Vec<(f64, f64)> {
        let xs: Vec<f64> = s.iter().map(|&si| self.results[si]).collect();
        self.classes_of(&xs)
    }

    /// The action classes of the orientations `xs` (any angles): the open intervals
    /// `(lo, hi)` of `δ` (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive critical
    /// values `b_j − x` modulo `p`, in increasing order.
    pub fn classes_of(&self, xs: &[f64]) -> Vec<(f64, f64)> {
        let mut c: Vec<f64> = Vec::with_capacity(xs.len() * self.per_period);
        for &x in xs {
            for &bj in &self.breakpoints {
                c.push((bj - x).rem_euclid(self.period));
            }
        }
        c.sort_by(f64::total_cmp);
        let mut out = Vec::with_capacity(c.len());
        for w in 0..c.len() {
            let lo = c[w];
            let hi = if w + 1 < c.len() {
                c[w + 1]
            } else {
                c[0] + self.period
            };
            if hi - lo > 2.0 * self.min_margin {
                out.push((lo, hi));
            }
        }
        out
    }

    /// Every action class of state `s` with its image: the open intervals `(lo, hi)` of `δ`
    /// (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i`
    /// modulo `p`, in increasing order, each with the image [`StepTable::image`] gives at its
    /// middle.
    #[cfg(test)]
    pub fn class_images(&self, s: &[usize]) -> Vec<(f64, f64, Vec<usize>)> {
        let mut out = Vec::new();
        self.sweep_classes(s, None, &mut Scratch::default(), |c| {
            out.push((c.lo, c.hi, self.members(c.image)));
            Ok(())
        })
        .expect("the callback does not fail");
        out
    }

    /// Calls `visit` for every action class of state `s`, in increasing order of `δ`: the
    /// open intervals `(lo, hi)` (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive
    /// critical values `b_j − s_i` modulo `p`, each with its image as a bitset of steps and
    /// the step of every orientation of `s` (what [`StepTable::locate`] gives at the class's
    /// middle). Stops at the first error of `visit`.
    ///
    /// One sweep over the sorted critical values instead of locating every orientation in
    /// every class: crossing `b_j − s_i` moves orientation `s_i` into step `j`, so the
    /// sweep updates one orientation per critical value. `O(|s|·m·log |s|)` for the sort
    /// (each orientation's critical values come in two sorted runs), then `O(1)` per
    /// crossing.
    pub fn sweep_classes(
        &self,
        s: &[usize],
        limit: Option<f64>,
        scratch: &mut Scratch,
        mut visit: impl FnMut(&ClassView) -> Result<(), PlanError>,
    ) -> Result<(), PlanError> {
        // (critical value, position in s, step entered), sorted by value; the order among
        // equal values does not matter (the zero-width classes between them are skipped).
        let Scratch {
            entries,
            sorted,
            starts,
            fill,
            step,
            count,
            bits,
            pair_good,
        } = scratch;
        entries.clear();
        for (pos, &si) in s.iter().enumerate() {
            for (j, &bj) in self.breakpoints.iter().enumerate() {
                entries.push((
                    rem_period(bj - self.results[si], self.period),
                    pos as u32,
                    j as u32,
                ));
            }
        }
        bucket_sort(entries, self.period, sorted, starts, fill);
        let crit = &sorted[..];
        // Just above δ = 0 every orientation is still in its own step.
        step.clear();
        step.extend_from_slice(s);
        count.clear();
        count.resize(self.per_period, 0);
        bits.clear();
        bits.resize(self.per_period.div_ceil(64), 0);
        for &si in s {
            count[si] += 1;
            bits[si / 64] |= 1 << (si % 64);
        }
        let mut changed = true;
        let mut size = s.len();
        // With a limit, whether the image fits (see `ClassView::fits`): the occupied steps
        // in cyclic order are the orientations' steps in the state's order, so the gaps
        // between consecutive occupied steps are those between consecutive orientations
        // (pair k: orientation k and the next), and a crossing changes two of them.
        let n = s.len();
        let good = |step: &[usize], k: usize| -> bool {
            let Some(limit) = limit else { return false };
            let (a, b) = (step[k], step[if k + 1 == n { 0 } else { k + 1 }]);
            // The same comparisons, rounding included, as `StepTable::fits`.
            if b > a {
                self.period - (self.results[b] - self.results[a]) < limit
            } else if b < a {
                self.period - (self.results[b] + self.period - self.results[a]) < limit
            } else {
                false
            }
        };
        pair_good.clear();
        pair_good.extend((0..n).map(|k| good(step, k)));
        // Plain slices from here on, so the loop keeps their addresses in registers.
        let (step, count, bits, pair_good) = (
            &mut step[..],
            &mut count[..],
            &mut bits[..],
            &mut pair_good[..],
        );
        let mut n_good = pair_good.iter().filter(|&&g| g).count();
        for w in 0..crit.len() {
            let (lo, pos, j) = crit[w];
            let (pos, j) = (pos as usize, j as usize);
            let old = step[pos];
            count[old] -= 1;
            if count[old] == 0 {
                bits[old / 64] &= !(1 << (old % 64));
                changed = true;
                size -= 1;
            }
            step[pos] = j;
            if limit.is_some() {
                for k in [if pos == 0 { n - 1 } else { pos - 1 }, pos] {
                    let now = good(step, k);
                    if now != pair_good[k] {
                        pair_good[k] = now;
                        if now {
                            n_good += 1;
                        } else {
                            n_good -= 1;
                        }
                    }
                }
            }
            count[j] += 1;
            if count[j] == 1 {
                bits[j / 64] |= 1 << (j % 64);
                changed = true;
                size += 1;
            }
            let hi = if w + 1 < crit.len() {
                crit[w + 1].0
            } else {
                crit[0].0 + self.period
            };
            if hi - lo > 2.0 * self.min_margin {
                visit(&ClassView {
                    lo,
                    hi,
                    image: bits,
                    changed,
                    fits: limit.is_none() || size <= 1 || n_good > 0,
                    steps: step,
                })?;
                changed = false;
            }
        }
        Ok(())
    }

    /// The steps in bitset `bits`, increasing.
    pub fn members(&self, bits: &[u64]) -> Vec<usize> {
        let mut out = Vec::with_capacity(bits.iter().map(|w| w.count_ones() as usize).sum());
        out.extend(set_bits(bits));
        out
    }

    /// The image of state `s` under relative action `delta`, without its cost; `None` if
    /// some orientation meets a breakpoint.
    pub fn image(&self, s: &[usize], delta: f64) -> Option<Vec<usize>> {
        let mut img = Vec::with_capacity(s.len());
        for &si in s {
            let (j, _, _) = self.locate(self.results[si] + delta)?;
            img.push(j);
        }
        img.sort_unstable();
        img.dedup();
        Some(img)
    }

    /// The guaranteed distance of relative action `action.angle` on state `s`: the worst
    /// over the orientations of `s` (each must lie strictly inside a step, as
    /// [`StepTable::image`] checks).
    pub fn cost(&self, s: &[usize], action: &Action, costs: &StepCosts) -> Result<f64, PlanError> {
        self.cost_at(s, action.angle, action, costs)
    }

    /// [`StepTable::cost`] at relative angle `delta`, with the distances seeing `action`
    /// (whose angle is absolute for a limited kind).
    pub fn cost_at(
        &self,
        s: &[usize],
        delta: f64,
        action: &Action,
        costs: &StepCosts,
    ) -> Result<f64, PlanError> {
        let mut cost = 0.0f64;
        for &si in s {
            let Some((_, rot, _)) = self.locate(self.results[si] + delta) else {
                continue;
            };
            let psi = angle::normalize(self.results[si] + delta);
            cost = cost.max(costs.get(action, psi, psi + rot)?);
        }
        Ok(cost)
    }

    /// [`StepTable::cost`] with the step of every orientation known (`steps[k]` for `s[k]`, as
    /// [`StepTable::sweep_classes`] gives them): the same value without locating the
    /// orientations. Stops early, with `None`, as soon as the worst exceeds `limit`.
    pub fn cost_in_class(
        &self,
        s: &[usize],
        steps: &[usize],
        action: &Action,
        limit: f64,
        costs: &StepCosts,
    ) -> Result<Option<f64>, PlanError> {
        let delta = action.angle;
        let b0 = self.breakpoints[0];
        let mut cost = 0.0f64;
        for (&si, &j) in s.iter().zip(steps) {
            let psi = self.results[si] + delta;
            let x = b0 + rem_period(psi - b0, self.period);
            let rot = self.results[j] - x;
            let psi = angle::normalize(psi);
            cost = cost.max(costs.get(action, psi, psi + rot)?);
            if cost > limit {
                return Ok(None);
            }
        }
        Ok(Some(cost))
    }

    /// A lower bound on [`StepTable::cost_in_class`] (without limit): the distance of the one
    /// orientation nearest a breakpoint of its step (where the distance grows without
    /// limit, so often the worst).
    pub fn cost_lower_bound(
        &self,
        s: &[usize],
        steps: &[usize],
        action: &Action,
        costs: &StepCosts,
    ) -> Result<f64, PlanError> {
        let delta = action.angle;
        let b0 = self.breakpoints[0];
        let mut pick = (f64::INFINITY, 0.0, 0.0);
        for (&si, &j) in s.iter().zip(steps) {
            let psi = self.results[si] + delta;
            let x = b0 + rem_period(psi - b0, self.period);
            let upper = if j + 1 < self.per_period {
                self.breakpoints[j + 1]
            } else {
                self.breakpoints[0] + self.period
            };
            let margin = (x - self.breakpoints[j]).min(upper - x);
            if margin < pick.0 {
                pick = (margin, psi, self.results[j] - x);
            }
        }
        let psi = angle::normalize(pick.1);
        costs.get(action, psi, psi + pick.2)
    }

    /// The image of state `s` under relative action `delta` and the guaranteed distance
    /// (worst over `s`); `Ok(None)` if some orientation meets a breakpoint.
    pub fn apply(
        &self,
        s: &[usize],
        action: &Action,
        costs: &StepCosts,
    ) -> Result<Option<(Vec<usize>, f64)>, PlanError> {
        let Some(img) = self.image(s, action.angle) else {
            return Ok(None);
        };
        Ok(Some((img, self.cost(s, action, costs)?)))
    }

    /// The first action of a free kind (relative angle 0).
    pub const FIRST: Action = Action {
        index: 0,
        angle: 0.0,
        window: None,
    };

    /// The guaranteed distance of the first action: the worst over every start at least
    /// `start_margin` from a breakpoint (the distance grows from each step's result towards
    /// both of its breakpoints, so the worst is at one of the two covered ends).
    pub fn first_cost(
        &self,
        first: &Action,
        costs: &StepCosts,
        start_margin: f64,
    ) -> Result<f64, PlanError> {
        let mut cost = 0.0f64;
        for i in 0..self.per_period {
            let (from, to, r) = (self.breakpoint(i), self.breakpoint(i + 1), self.results[i]);
            // The distance grows from the result towards either breakpoint, so the worst
            // covered start on each side is the one `start_margin` inside the breakpoint.
            for end in [from + start_margin, to - start_margin] {
                if end <= from || end >= to || (end - r).abs() <= self.angle_tol {
                    continue;
                }
                let psi = angle::normalize(end);
                cost = cost.max(costs.get(first, psi, psi + (r - end))?);
            }
        }
        Ok(cost)
    }

    /// Turns relative moves into a world plan.
    pub fn assemble(
        &self,
        kind: PlanKind,
        moves: &[Move],
        last: usize,
        opts: &PlanOptions,
    ) -> Plan {
        let mut phi = 0.0;
        let mut angles = Vec::with_capacity(moves.len());
        for (i, mv) in moves.iter().enumerate() {
            if i > 0 {
                phi += mv.delta;
            }
            angles.push(phi);
        }
        let theta = phi + PI - self.results[last];
        let shift = match opts.final_orientation {
            Some(want) => want - theta,
            None => 0.0,
        };
        let theta = theta + shift;
        let steps = moves
            .iter()
            .zip(&angles)
            .map(|(mv, &a)| PlanStep {
                angle: angle::normalize(a + shift),
                margin: mv.margin,
                guaranteed_distance: mv.cost,
            })
            .collect();
        let base = theta.rem_euclid(self.period);
        let finals: Vec<f64> = (0..self.periods)
            .map(|j| base + j as f64 * self.period)
            .collect();
        Plan {
            kind,
            steps,
            final_orientations: finals,
            final_normal: self.results[last].rem_euclid(self.period),
            period: self.period,
            start_margin: opts.start_margin,
            angle_tolerance: self.min_margin,
            part_tolerances: None,
            knife_normals: Vec::new(),
            symmetry_slack: None,
        }
    }
}

/// The indices of the set bits of `bits`, increasing.
fn set_bits(bits: &[u64]) -> SetBits<'_> {
    SetBits {
        words: bits,
        k: 0,
        word: bits.first().copied().unwrap_or(0),
    }
}

/// The iterator of [`set_bits`].
struct SetBits<'a> {
    words: &'a [u64],
    k: usize,
    word: u64,
}

impl Iterator for SetBits<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        while self.word == 0 {
            self.k += 1;
            self.word = *self.words.get(self.k)?;
        }
        let i = self.k * 64 + self.word.trailing_zeros() as usize;
        self.word &= self.word - 1;
        Some(i)
    }
}

/// Buffers that [`StepTable::sweep_classes`] reuses from one call to the next.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    entries: Vec<(f64, u32, u32)>,
    sorted: Vec<(f64, u32, u32)>,
    starts: Vec<u32>,
    fill: Vec<u32>,
    step: Vec<usize>,
    count: Vec<u32>,
    bits: Vec<u64>,
    pair_good: Vec<bool>,
}

/// Sorts `(value, _, _)` entries with values in `[0, p)` by value into `out`: a counting
/// pass into as many buckets as entries (the bucket of a value, `⌊value · n / p⌋`, never
/// decreases with the value), then insertion sort inside each bucket. `O(n)` expected for
/// values spread over the period, as critical values are.
fn bucket_sort(
    v: &[(f64, u32, u32)],
    p: f64,
    out: &mut Vec<(f64, u32, u32)>,
    start: &mut Vec<u32>,
    fill: &mut Vec<u32>,
) {
    let n = v.len();
    out.clear();
    if n < 2 {
        out.extend_from_slice(v);
        return;
    }
    let scale = n as f64 / p;
    let bucket = |x: f64| ((x * scale) as usize).min(n - 1);
    start.clear();
    start.resize(n + 1, 0);
    let start = &mut start[..];
    for e in v {
        start[bucket(e.0) + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    fill.clear();
    fill.extend_from_slice(start);
    out.resize(n, (0.0, 0, 0));
    let (fill, out) = (&mut fill[..], &mut out[..]);
    for &e in v {
        let b = bucket(e.0);
        out[fill[b] as usize] = e;
        fill[b] += 1;
    }
    for k in 0..n {
        let (lo, hi) = (start[k] as usize, start[k + 1] as usize);
        for i in lo + 1..hi {
            let mut j = i;
            while j > lo && out[j - 1].0 > out[j].0 {
                out.swap(j - 1, j);
                j -= 1;
            }
        }
    }
}

/// `x.rem_euclid(p)`, bit for bit, with the remainder taken by subtraction for
/// `x ∈ [−p, 2p)` (exact there by Sterbenz's lemma, or rounded as `rem_euclid` rounds it).
fn rem_period(x: f64, p: f64) -> f64 {
    if (0.0..p).contains(&x) {
        x
    } else if (p..2.0 * p).contains(&x) {
        x - p
    } else if x > -p && x < 0.0 {
        x + p
    } else {
        x.rem_euclid(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::model::FunctionModel;
    use crate::mechanics::Step;

    /// `plan` on the function `f` costed by `d`.
    fn plan_fn(
        kind: PlanKind,
        f: &StepFunction,
        d: impl Fn(f64, f64) -> f64 + Sync,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        plan(&FunctionModel::new(kind, f.clone(), d), opts)
    }

    /// A square-like function: period π/2, one step per period.
    fn square() -> StepFunction {
        let steps = (0..4)
            .map(|j| {
                let o = 0.25 * PI + j as f64 * 0.5 * PI;
                Step {
                    from: o,
                    to: o + 0.5 * PI,
                    result: o + 0.25 * PI,
                }
            })
            .collect();
        StepFunction {
            steps,
            period: 0.5 * PI,
        }
    }

    #[test]
    fn one_step_per_period_needs_one_action() {
        let p = plan_fn(
            PlanKind::Push,
            &square(),
            |_, _| 1.0,
            &PlanOptions::default(),
        )
        .unwrap();
        assert_eq!(p.steps.len(), 1);
        assert_eq!(p.final_orientations.len(), 4);
        // The square's normal 90° faces the fence at φ = 0: θ = φ + π − r = π/2 mod π/2.
        assert!(p.final_orientations[0].abs() < 1e-12);
    }

    #[test]
    fn symmetric_part_cannot_be_unique_modulo_a_full_turn() {
        let opts = PlanOptions {
            unique_modulo_full_turn: true,
            ..Default::default()
        };
        let e = plan_fn(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
        assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
        assert!(e.to_string().contains("4-fold"), "{e}");
    }

    #[test]
    fn unstable_final_normal_is_unorientable() {
        let opts = PlanOptions {
            final_normal: Some(0.25 * PI),
            ..Default::default()
        };
        let e = plan_fn(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
        assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
    }

    #[test]
    fn bad_distance_is_an_error_not_a_panic() {
        let e = plan_fn(
            PlanKind::Push,
            &square(),
            |_, _| f64::NAN,
            &PlanOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e, PlanError::InvalidDistance { .. }));
    }

    #[test]
    fn bucket_sort_sorts() {
        let mut x = 0.123f64;
        for n in [0usize, 1, 2, 7, 100, 1000] {
            let v: Vec<(f64, u32, u32)> = (0..n)
                .map(|i| {
                    // A clustered sequence in [0, p): many values share a bucket.
                    x = (x * 3.7 + 0.31).fract();
                    (if i % 3 == 0 { 0.5 * x * x } else { x } * 2.0, i as u32, 0)
                })
                .collect();
            let mut want = v.clone();
            want.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut got = Vec::new();
            bucket_sort(&v, 2.0, &mut got, &mut Vec::new(), &mut Vec::new());
            let values = |w: &[(f64, u32, u32)]| w.iter().map(|e| e.0).collect::<Vec<_>>();
            assert_eq!(values(&got), values(&want), "n {n}");
        }
    }

    #[test]
    fn rem_period_is_rem_euclid_bit_for_bit() {
        for p in [TAU, PI, TAU / 3.0, 0.7] {
            let mut x = -3.0 * p;
            while x < 4.0 * p {
                for y in [x, x.next_up(), x.next_down()] {
                    assert_eq!(
                        rem_period(y, p).to_bits(),
                        y.rem_euclid(p).to_bits(),
                        "{y} mod {p}"
                    );
                }
                x += 0.000_987_6 * p;
            }
            for k in -3..=4 {
                let y = k as f64 * p;
                for z in [y, y.next_up(), y.next_down()] {
                    assert_eq!(
                        rem_period(z, p).to_bits(),
                        z.rem_euclid(p).to_bits(),
                        "{z} mod {p}"
                    );
                }
            }
        }
    }

    #[test]
    fn classes_split_at_critical_values() {
        let t = StepTable::new(&square(), &Tolerances::default()).unwrap();
        // One normal, one breakpoint per period: one class of width p.
        let c = t.classes(&[0]);
        assert_eq!(c.len(), 1);
        assert!((c[0].1 - c[0].0 - 0.5 * PI).abs() < 1e-12);
    }

    /// A function with `n` steps of uneven widths over one period `2π / k`, repeated `k` times.
    fn uneven(n: usize, k: usize) -> StepFunction {
        let p = TAU / k as f64;
        let w: Vec<f64> = (0..n)
            .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 5.0)
            .collect();
        let total: f64 = w.iter().sum();
        let mut steps = Vec::new();
        let mut from = 0.3;
        for _ in 0..k {
            for (i, wi) in w.iter().enumerate() {
                let width = wi / total * p;
                let frac = 0.2 + 0.6 * ((i * 31) % 17) as f64 / 17.0;
                steps.push(Step {
                    from,
                    to: from + width,
                    result: from + width * frac,
                });
                from += width;
            }
        }
        let last = steps.len() - 1;
        steps[last].to = steps[0].from + TAU;
        StepFunction { steps, period: p }
    }

    /// The sweep gives the classes of `classes` and, for each, the image that locating
    /// every orientation at the class's middle gives.
    #[test]
    fn class_images_agree_with_locating_every_orientation() {
        for (n, k) in [(7, 1), (12, 2), (70, 1), (5, 3)] {
            let t = StepTable::new(&uneven(n, k), &Tolerances::default()).unwrap();
            let states: Vec<Vec<usize>> = vec![
                (0..t.per_period).collect(),
                vec![0],
                (0..t.per_period).step_by(2).collect(),
                (0..t.per_period).filter(|i| i % 3 != 1).collect(),
            ];
            for s in states {
                let swept = t.class_images(&s);
                let classes = t.classes(&s);
                assert_eq!(swept.len(), classes.len(), "n {n}, k {k}, state {s:?}");
                for ((lo, hi, img), (clo, chi)) in swept.iter().zip(&classes) {
                    assert_eq!((*lo, *hi), (*clo, *chi));
                    let want = t
                        .image(&s, 0.5 * (lo + hi))
                        .expect("class middles are inside steps");
                    assert_eq!(img, &want, "n {n}, k {k}, state {s:?}, class ({lo}, {hi})");
                }
                // Each orientation's step, the cost from it, and the image's extent.
                let d = |psi: f64, result: f64| 1.0 + psi.sin() + (result - psi).abs();
                let model = FunctionModel::new(PlanKind::Push, uneven(n, k), d);
                let costs = StepCosts::new(&model);
                let at = |delta: f64| Action {
                    index: 1,
                    angle: delta,
                    window: None,
                };
                for limit in [None, Some(0.3 * t.period), Some(0.7 * t.period)] {
                    t.sweep_classes(&s, limit, &mut Scratch::default(), |c| {
                        if let Some(l) = limit {
                            assert_eq!(c.fits, t.fits(c.image, l), "limit {l}, state {s:?}");
                        } else {
                            assert!(c.fits);
                        }
                        Ok(())
                    })
                    .unwrap();
                }
                t.sweep_classes(&s, None, &mut Scratch::default(), |c| {
                    let mid = 0.5 * (c.lo + c.hi);
                    for (&si, &j) in s.iter().zip(c.steps) {
                        assert_eq!(t.locate(t.results[si] + mid).map(|l| l.0), Some(j));
                    }
                    let full = t.cost(&s, &at(mid), &costs).unwrap();
                    let fast = t.cost_in_class(&s, c.steps, &at(mid), f64::INFINITY, &costs);
                    assert_eq!(fast.unwrap(), Some(full));
                    let cut = t.cost_in_class(&s, c.steps, &at(mid), 0.5 * full, &costs);
                    assert_eq!(cut.unwrap(), None);
                    let members = t.members(c.image);
                    let e = t.extent(&members).0;
                    assert_eq!(t.extent_of_bits(c.image), e);
                    for limit in [e, e.next_up(), 0.5 * e, 2.0 * e + 0.1] {
                        assert_eq!(t.fits(c.image, limit), members.len() <= 1 || e < limit);
                    }
                    Ok(())
                })
                .unwrap();
            }
        }
    }
}
