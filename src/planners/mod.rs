//! Push and squeeze planners on step functions.
//!
//! # Model
//!
//! A plan is a sequence of actions at world angles `φ₁, φ₂, …` (see [`crate::plan`] for the
//! conventions). Only the differences `δ = φ_{k+1} − φ_k` matter: if the part rests with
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
//!   the orientations entering it, `max_{s∈S} d(s + δ, f(s + δ))`, from a caller's callback
//!   `d(ψ_start, result)` (for the first step, the worst over every start at least
//!   [`PlanOptions::start_margin`] from a breakpoint, at the covered ends of each step;
//!   `+∞` counts as an unbounded step, which the search avoids first). By default the search is
//!   pruned with the exact remaining-length bound of Goldberg's interval widths
//!   ([`goldberg`]); [`PlanOptions::interval_pruning`] `= false` runs plain breadth-first
//!   layers instead (independent of Goldberg, for tests).
//! - [`goldberg::plan_goldberg`]: Goldberg's greedy interval algorithm (1993), which yields
//!   a plan of the same (optimal) length.
//! - [`part::plan_part`]: a real part end to end (its function, the guaranteed distances
//!   of [`distance`], search cross-checked with Goldberg, exact replay).
//!
//! # Properties
//!
//! - every plan verifies ([`crate::verify`]) to one orientation modulo the period;
//! - Goldberg's algorithm and the search give the same length;
//! - plans of an `n`-gon have at most `2n − 1` steps (Chen & Ierardi 1995);
//! - the length does not change when the function is shifted (the part rotated).

use std::f64::consts::{PI, TAU};

use crate::angle;
use crate::error::PlanError;
use crate::mechanics::StepFunction;
use crate::plan::{Plan, PlanKind, PlanStep};
use crate::tol::Tolerances;

pub mod distance;
pub mod goldberg;
pub mod part;
pub mod search;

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
}

/// Default [`PlanOptions::start_margin`]: 1° (0.01745 rad), well inside any real part's
/// orientation uncertainty, and where the bound for a push is still finite and moderate.
pub const DEFAULT_START_MARGIN: f64 = std::f64::consts::PI / 180.0;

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
        }
    }
}

/// Finds a shortest plan (fewest actions, then least total guaranteed distance) that
/// orients the part whose push or squeeze function is `f`.
///
/// `distance(ψ_start, result)` is the guaranteed distance for a part that meets the fence
/// (or jaw) with part-frame normal `ψ_start ∈ [0, 2π)` and rotates to the stable normal
/// `result` (`result − ψ_start` is the signed rotation).
///
/// # Errors
///
/// - [`PlanError::Unorientable`] when the request cannot be met: a unique orientation
///   modulo a full turn for a function with a smaller period, a final normal that is not
///   stable, or a function whose intervals stop shrinking;
/// - [`PlanError::InvalidFunction`] for a malformed or non-periodic function;
/// - [`PlanError::InvalidDistance`] when the callback returns a negative value or NaN;
/// - [`PlanError::SearchLimit`] when more than `opts.max_states` states are met.
///
/// # Examples
///
/// A rectangle-like squeeze function (period π, a wide and a narrow step) needs 2 squeezes:
///
/// ```
/// use pushplan::mechanics::{Step, StepFunction};
/// use pushplan::plan::PlanKind;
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
/// let p = plan(PlanKind::Squeeze, &f, |a: f64, b: f64| (b - a).abs(), &PlanOptions::default())
///     .unwrap();
/// assert_eq!(p.steps.len(), 2);
/// ```
pub fn plan(
    kind: PlanKind,
    f: &StepFunction,
    distance: impl Fn(f64, f64) -> f64,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    let t = Table::new(f, &opts.tolerances)?;
    check_symmetry(&t, opts)?;
    let target = match opts.final_normal {
        None => None,
        Some(n) => Some(t.normal_index(n).ok_or_else(|| PlanError::Unorientable {
            reason: format!(
                "normal {:.6}° is not a stable normal of the {} function (stable normals modulo {:.6}°: {})",
                n.to_degrees(),
                kind_name(kind),
                t.p.to_degrees(),
                t.r.iter()
                    .map(|r| format!("{:.3}°", r.rem_euclid(t.p).to_degrees()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?),
    };
    let (moves, last) = search::search(&t, &distance, opts, target)?;
    Ok(t.assemble(kind, &moves, last, opts))
}

fn kind_name(kind: PlanKind) -> &'static str {
    match kind {
        PlanKind::Push => "push",
        PlanKind::Squeeze => "squeeze",
    }
}

pub(crate) fn check_symmetry(t: &Table, opts: &PlanOptions) -> Result<(), PlanError> {
    if opts.unique_modulo_full_turn && t.k > 1 {
        return Err(PlanError::Unorientable {
            reason: format!(
                "the function has period {:.6}° ({}-fold symmetry): orientations can only be \
                 told apart modulo the period, not modulo 360°",
                t.p.to_degrees(),
                t.k
            ),
        });
    }
    Ok(())
}

/// One action class met by [`Table::sweep_classes`].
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

/// A step function reduced to one period: breakpoints `b[i]` and results `r[i]`,
/// `i < m`, with `b[0] ∈ [0, 2π)` and everything unwrapped above it.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    /// Steps per period.
    pub m: usize,
    /// Period.
    pub p: f64,
    /// Periods per turn.
    pub k: usize,
    /// Breakpoints (step starts) of one period, increasing.
    pub b: Vec<f64>,
    /// Results of one period, `r[i] ∈ [b[i], b[i+1]]`.
    pub r: Vec<f64>,
    /// Smallest admissible margin to a breakpoint.
    pub tol: f64,
}

impl Table {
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
            m,
            p,
            k,
            b: f.steps[..m].iter().map(|s| s.from).collect(),
            r: f.steps[..m].iter().map(|s| s.result).collect(),
            tol: tol.angle,
        })
    }

    /// Unwrapped breakpoint `l` (any `l`, periodic continuation).
    pub fn bu(&self, l: usize) -> f64 {
        self.b[l % self.m] + (l / self.m) as f64 * self.p
    }

    /// Unwrapped result `l`.
    pub fn ru(&self, l: usize) -> f64 {
        self.r[l % self.m] + (l / self.m) as f64 * self.p
    }

    /// The step index (`< m`) containing `psi`, the rotation `result − psi`, and the margin
    /// to the nearest breakpoint; `None` within `tol` of a breakpoint.
    pub fn locate(&self, psi: f64) -> Option<(usize, f64, f64)> {
        let b0 = self.b[0];
        let x = b0 + (psi - b0).rem_euclid(self.p);
        let i = self.b.partition_point(|&b| b <= x).max(1) - 1;
        let upper = self.bu(i + 1);
        let margin = (x - self.b[i]).min(upper - x);
        if margin <= self.tol {
            None
        } else {
            Some((i, self.r[i] - x, margin))
        }
    }

    /// The index of the stable normal `n` (modulo the period), if any.
    pub fn normal_index(&self, n: f64) -> Option<usize> {
        (0..self.m).find(|&i| {
            let d = (self.r[i] - n).rem_euclid(self.p);
            d.min(self.p - d) <= self.tol
        })
    }

    /// Whether the state `bits` has at most one normal or an extent below `limit`:
    /// [`Table::extent_of_bits`]`(bits) < limit` for two or more normals (the same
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
            if self.p - (self.r[i] - self.r[prev]) < limit {
                return true;
            }
            prev = i;
        }
        first == prev || self.p - (self.r[first] + self.p - self.r[prev]) < limit
    }

    /// [`Table::extent`]`(members(bits)).0`, without building the list.
    pub fn extent_of_bits(&self, bits: &[u64]) -> f64 {
        let mut steps = set_bits(bits);
        let Some(first) = steps.next() else {
            return 0.0;
        };
        let (mut prev, mut widest, mut n) = (first, f64::NEG_INFINITY, 1usize);
        for i in steps {
            widest = widest.max(self.r[i] - self.r[prev]);
            prev = i;
            n += 1;
        }
        if n > 1 {
            let gap = self.r[first] + self.p - self.r[prev];
            self.p - widest.max(gap)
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
                self.r[s[t + 1]]
            } else {
                self.r[s[0]] + self.p
            };
            let gap = next - self.r[s[t]];
            if gap > best.0 {
                best = (gap, (t + 1) % s.len());
            }
        }
        (self.p - best.0, best.1)
    }

    /// The action classes of state `s`: open intervals `(lo, hi)` of `δ` (in `[0, 2p)`,
    /// `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i` modulo `p`. The
    /// reference that the tests hold [`Table::class_images`] to.
    #[cfg(test)]
    pub fn classes(&self, s: &[usize]) -> Vec<(f64, f64)> {
        let mut c: Vec<f64> = Vec::with_capacity(s.len() * self.m);
        for &si in s {
            for &bj in &self.b {
                c.push((bj - self.r[si]).rem_euclid(self.p));
            }
        }
        c.sort_by(f64::total_cmp);
        let mut out = Vec::with_capacity(c.len());
        for w in 0..c.len() {
            let lo = c[w];
            let hi = if w + 1 < c.len() {
                c[w + 1]
            } else {
                c[0] + self.p
            };
            if hi - lo > 2.0 * self.tol {
                out.push((lo, hi));
            }
        }
        out
    }

    /// Every action class of state `s` with its image: the open intervals `(lo, hi)` of `δ`
    /// (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i`
    /// modulo `p`, in increasing order, each with the image [`Table::image`] gives at its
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
    /// the step of every orientation of `s` (what [`Table::locate`] gives at the class's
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
            for (j, &bj) in self.b.iter().enumerate() {
                entries.push((rem_period(bj - self.r[si], self.p), pos as u32, j as u32));
            }
        }
        bucket_sort(entries, self.p, sorted, starts, fill);
        let crit = &sorted[..];
        // Just above δ = 0 every orientation is still in its own step.
        step.clear();
        step.extend_from_slice(s);
        count.clear();
        count.resize(self.m, 0);
        bits.clear();
        bits.resize(self.m.div_ceil(64), 0);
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
            // The same comparisons, rounding included, as `Table::fits`.
            if b > a {
                self.p - (self.r[b] - self.r[a]) < limit
            } else if b < a {
                self.p - (self.r[b] + self.p - self.r[a]) < limit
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
                crit[0].0 + self.p
            };
            if hi - lo > 2.0 * self.tol {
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
            let (j, _, _) = self.locate(self.r[si] + delta)?;
            img.push(j);
        }
        img.sort_unstable();
        img.dedup();
        Some(img)
    }

    /// The guaranteed distance of relative action `delta` on state `s`: the worst over the
    /// orientations of `s` (each must lie strictly inside a step, as [`Table::image`]
    /// checks).
    pub fn cost(
        &self,
        s: &[usize],
        delta: f64,
        distance: &dyn Fn(f64, f64) -> f64,
    ) -> Result<f64, PlanError> {
        let mut cost = 0.0f64;
        for &si in s {
            let Some((_, rot, _)) = self.locate(self.r[si] + delta) else {
                continue;
            };
            let psi = angle::normalize(self.r[si] + delta);
            cost = cost.max(checked(distance, psi, psi + rot)?);
        }
        Ok(cost)
    }

    /// [`Table::cost`] with the step of every orientation known (`steps[k]` for `s[k]`, as
    /// [`Table::sweep_classes`] gives them): the same value without locating the
    /// orientations. Stops early, with `None`, as soon as the worst exceeds `limit`.
    pub fn cost_in_class(
        &self,
        s: &[usize],
        steps: &[usize],
        delta: f64,
        limit: f64,
        distance: &dyn Fn(f64, f64) -> f64,
    ) -> Result<Option<f64>, PlanError> {
        let b0 = self.b[0];
        let mut cost = 0.0f64;
        for (&si, &j) in s.iter().zip(steps) {
            let psi = self.r[si] + delta;
            let x = b0 + rem_period(psi - b0, self.p);
            let rot = self.r[j] - x;
            let psi = angle::normalize(psi);
            cost = cost.max(checked(distance, psi, psi + rot)?);
            if cost > limit {
                return Ok(None);
            }
        }
        Ok(Some(cost))
    }

    /// A lower bound on [`Table::cost_in_class`] (without limit): the distance of the one
    /// orientation nearest a breakpoint of its step (where the distance grows without
    /// limit, so often the worst).
    pub fn cost_lower_bound(
        &self,
        s: &[usize],
        steps: &[usize],
        delta: f64,
        distance: &dyn Fn(f64, f64) -> f64,
    ) -> Result<f64, PlanError> {
        let b0 = self.b[0];
        let mut pick = (f64::INFINITY, 0.0, 0.0);
        for (&si, &j) in s.iter().zip(steps) {
            let psi = self.r[si] + delta;
            let x = b0 + rem_period(psi - b0, self.p);
            let upper = if j + 1 < self.m {
                self.b[j + 1]
            } else {
                self.b[0] + self.p
            };
            let margin = (x - self.b[j]).min(upper - x);
            if margin < pick.0 {
                pick = (margin, psi, self.r[j] - x);
            }
        }
        let psi = angle::normalize(pick.1);
        checked(distance, psi, psi + pick.2)
    }

    /// The image of state `s` under relative action `delta` and the guaranteed distance
    /// (worst over `s`); `Ok(None)` if some orientation meets a breakpoint.
    pub fn apply(
        &self,
        s: &[usize],
        delta: f64,
        distance: &dyn Fn(f64, f64) -> f64,
    ) -> Result<Option<(Vec<usize>, f64)>, PlanError> {
        let Some(img) = self.image(s, delta) else {
            return Ok(None);
        };
        Ok(Some((img, self.cost(s, delta, distance)?)))
    }

    /// The guaranteed distance of the first action: the worst over every start at least
    /// `start_margin` from a breakpoint (the distance grows from each step's result towards
    /// both of its breakpoints, so the worst is at one of the two covered ends).
    pub fn first_cost(
        &self,
        distance: &dyn Fn(f64, f64) -> f64,
        start_margin: f64,
    ) -> Result<f64, PlanError> {
        let mut cost = 0.0f64;
        for i in 0..self.m {
            let (from, to, r) = (self.bu(i), self.bu(i + 1), self.r[i]);
            // The distance grows from the result towards either breakpoint, so the worst
            // covered start on each side is the one `start_margin` inside the breakpoint.
            for end in [from + start_margin, to - start_margin] {
                if end <= from || end >= to || (end - r).abs() <= self.tol {
                    continue;
                }
                let psi = angle::normalize(end);
                cost = cost.max(checked(distance, psi, psi + (r - end))?);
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
        let theta = phi + PI - self.r[last];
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
        let base = theta.rem_euclid(self.p);
        let finals: Vec<f64> = (0..self.k).map(|j| base + j as f64 * self.p).collect();
        Plan {
            kind,
            steps,
            final_orientations: finals,
            final_normal: self.r[last].rem_euclid(self.p),
            period: self.p,
            start_margin: opts.start_margin,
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

/// Buffers that [`Table::sweep_classes`] reuses from one call to the next.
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

fn checked(distance: &dyn Fn(f64, f64) -> f64, psi: f64, result: f64) -> Result<f64, PlanError> {
    let d = distance(psi, result);
    // +∞ is a legitimate answer: no finite distance is guaranteed (a start whose walk meets
    // a zero-torque contact, where the part may translate without turning).
    if d >= 0.0 {
        Ok(d)
    } else {
        Err(PlanError::InvalidDistance { psi, value: d })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::Step;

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
        let p = plan(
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
        let e = plan(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
        assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
        assert!(e.to_string().contains("4-fold"), "{e}");
    }

    #[test]
    fn unstable_final_normal_is_unorientable() {
        let opts = PlanOptions {
            final_normal: Some(0.25 * PI),
            ..Default::default()
        };
        let e = plan(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
        assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
    }

    #[test]
    fn bad_distance_is_an_error_not_a_panic() {
        let e = plan(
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
        let t = Table::new(&square(), &Tolerances::default()).unwrap();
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
            let t = Table::new(&uneven(n, k), &Tolerances::default()).unwrap();
            let states: Vec<Vec<usize>> = vec![
                (0..t.m).collect(),
                vec![0],
                (0..t.m).step_by(2).collect(),
                (0..t.m).filter(|i| i % 3 != 1).collect(),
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
                for limit in [None, Some(0.3 * t.p), Some(0.7 * t.p)] {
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
                        assert_eq!(t.locate(t.r[si] + mid).map(|l| l.0), Some(j));
                    }
                    let full = t.cost(&s, mid, &d).unwrap();
                    let fast = t.cost_in_class(&s, c.steps, mid, f64::INFINITY, &d);
                    assert_eq!(fast.unwrap(), Some(full));
                    let cut = t.cost_in_class(&s, c.steps, mid, 0.5 * full, &d);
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
