//! [`StepTable`]: a step function reduced to one period, and what the planners ask of it
//! (locating an orientation, images, costs, assembling a plan).

use std::f64::consts::{PI, TAU};

use crate::action::model::Action;
use crate::angle;
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::plan::{Plan, PlanKind, PlanStep};
use crate::tol::Tolerances;

use super::costs::StepCosts;
use super::options::PlanOptions;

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

    /// The fraction of starts over a turn at least `start_margin` from every breakpoint
    /// (the function's own: [`crate::verify::start_coverage`] with no allowance).
    pub fn start_coverage(&self, start_margin: f64) -> f64 {
        let left_out: f64 = (0..self.per_period)
            .map(|i| (self.breakpoint(i + 1) - self.breakpoint(i)).min(2.0 * start_margin))
            .sum();
        (1.0 - self.periods as f64 * left_out / TAU).clamp(0.0, 1.0)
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
            start_coverage: self.start_coverage(opts.start_margin),
            angle_tolerance: self.min_margin,
            part_tolerances: None,
            knife_normals: Vec::new(),
            symmetry_slack: None,
        }
    }
}

/// The indices of the set bits of `bits`, increasing.
pub(super) fn set_bits(bits: &[u64]) -> SetBits<'_> {
    SetBits {
        words: bits,
        k: 0,
        word: bits.first().copied().unwrap_or(0),
    }
}

/// The iterator of [`set_bits`].
pub(super) struct SetBits<'a> {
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

/// `x.rem_euclid(p)`, bit for bit, with the remainder taken by subtraction for
/// `x ∈ [−p, 2p)` (exact there by Sterbenz's lemma, or rounded as `rem_euclid` rounds it).
pub(super) fn rem_period(x: f64, p: f64) -> f64 {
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
