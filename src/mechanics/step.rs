//! Monotone step functions on the circle: the shape of push and squeeze functions.
//!
//! A push (or squeeze) function maps the part-frame direction `ψ` of the outward normal
//! that faces the fence (or one jaw) to the part-frame direction of the outward normal of
//! the stable edge the part settles on. It is constant between breakpoints (the unstable
//! equilibria, local maxima of the radius or diameter function) and its value on each step
//! is a fixed point inside that step (a local minimum).
//!
//! # Representation
//!
//! `steps` are contiguous and sorted: `steps[i].to == steps[i + 1].from`, and the last
//! step ends one full turn after the first starts (`last.to == first.from + 2π`), so the
//! steps cover the whole circle once, whatever the period. `from` of the first step is in
//! `[0, 2π)`; later `from`/`to` values may exceed `2π` (unwrapped), and `result` lies in
//! `[from, to]`, unwrapped the same way.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use crate::angle;

/// One step: every `ψ` strictly inside `(from, to)` leads to `result`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Start of the step (radians, unwrapped; see the module docs).
    pub from: f64,
    /// End of the step (radians, unwrapped).
    pub to: f64,
    /// The stable direction reached (radians, in `[from, to]`).
    pub result: f64,
}

impl Step {
    /// The smaller distance from `result` to either end: how far `ψ` may err from the
    /// stable direction and still come back to it.
    pub fn margin(&self) -> f64 {
        (self.result - self.from).min(self.to - self.result)
    }
}

/// Where an angle falls in a [`StepFunction`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// Strictly inside step `i`.
    Inside(usize),
    /// Within the angle tolerance of the breakpoint that starts step `i` (an unstable
    /// equilibrium: the part may go either way).
    Breakpoint(usize),
}

/// A monotone step function on the circle with a period (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepFunction {
    /// Steps, contiguous, covering the circle once.
    pub steps: Vec<Step>,
    /// The smallest period in radians (`2π / k` for some whole `k`).
    pub period: f64,
}

impl StepFunction {
    /// Locates `psi` (any real angle): strictly inside a step, or at a breakpoint within
    /// `angle_tol` radians.
    ///
    /// # Panics
    ///
    /// Never; an empty function reports `Breakpoint(0)`.
    pub fn locate(&self, psi: f64, angle_tol: f64) -> StepOutcome {
        if self.steps.is_empty() {
            return StepOutcome::Breakpoint(0);
        }
        let start = self.steps[0].from;
        // Bring psi into [start, start + 2π).
        let x = start + angle::normalize(psi - start);
        // Binary search on `from`.
        let i = match self
            .steps
            .binary_search_by(|s| s.from.partial_cmp(&x).expect("finite breakpoints"))
        {
            Ok(i) => i,
            Err(0) => 0,
            Err(i) => i - 1,
        };
        let s = &self.steps[i];
        let n = self.steps.len();
        if (x - s.from).abs() <= angle_tol {
            StepOutcome::Breakpoint(i)
        } else if (s.to - x).abs() <= angle_tol {
            StepOutcome::Breakpoint((i + 1) % n)
        } else {
            StepOutcome::Inside(i)
        }
    }

    /// The result (normalized to `[0, 2π)`) for `psi` strictly inside a step, `None` at a
    /// breakpoint.
    pub fn eval(&self, psi: f64, angle_tol: f64) -> Option<f64> {
        match self.locate(psi, angle_tol) {
            StepOutcome::Inside(i) => Some(angle::normalize(self.steps[i].result)),
            StepOutcome::Breakpoint(_) => None,
        }
    }

    /// The breakpoints (normalized to `[0, 2π)`), in step order.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.steps.iter().map(|s| angle::normalize(s.from))
    }

    /// Checks the representation invariants: contiguous steps covering one turn, results
    /// inside their steps. Returns a description of the first violation.
    pub fn check_invariants(&self, angle_tol: f64) -> Result<(), String> {
        let n = self.steps.len();
        if n == 0 {
            return Err("no steps".into());
        }
        let first = self.steps[0];
        if !(0.0..TAU).contains(&first.from) {
            return Err(format!(
                "first step starts at {} outside [0, 2π)",
                first.from
            ));
        }
        for (i, s) in self.steps.iter().enumerate() {
            if s.from.partial_cmp(&s.to) != Some(std::cmp::Ordering::Less) {
                return Err(format!("step {i} is empty or reversed"));
            }
            if s.result < s.from - angle_tol || s.result > s.to + angle_tol {
                return Err(format!("step {i} result outside its step"));
            }
            if i + 1 < n && (self.steps[i + 1].from - s.to).abs() > angle_tol {
                return Err(format!("steps {i} and {} are not contiguous", i + 1));
            }
        }
        let last = self.steps[n - 1];
        if (last.to - first.from - TAU).abs() > angle_tol {
            return Err("steps do not cover exactly one turn".into());
        }
        // The period must divide the turn: k periods of it span 2π within k angle tolerances.
        let k = (TAU / self.period).round();
        if self.period.is_nan()
            || self.period <= 0.0
            || (k * self.period - TAU).abs() > k * angle_tol
        {
            return Err(format!("period {} does not divide 2π", self.period));
        }
        Ok(())
    }
}

impl StepFunction {
    /// The largest difference (radians, around the circle) between the breakpoints of this
    /// function and those of `other`, and between their results, each sorted around the
    /// circle; infinite when their numbers of steps differ.
    pub fn distance_to(&self, other: &StepFunction) -> f64 {
        if self.steps.len() != other.steps.len() {
            return f64::INFINITY;
        }
        let sorted = |h: &StepFunction, from: bool| {
            let mut v: Vec<f64> = h
                .steps
                .iter()
                .map(|s| angle::normalize(if from { s.from } else { s.result }))
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let n = self.steps.len();
        let mut worst: f64 = 0.0;
        for from in [true, false] {
            let (a, b) = (sorted(self, from), sorted(other, from));
            if n == 0 {
                continue;
            }
            // Pair them around the circle: `b` turned so that its nearest to `a[0]` comes
            // first (a breakpoint just past 0 sorts last in one and first in the other).
            let shift = (0..n)
                .min_by(|&i, &j| {
                    angle::diff(a[0], b[i])
                        .abs()
                        .total_cmp(&angle::diff(a[0], b[j]).abs())
                })
                .unwrap_or(0);
            for (i, x) in a.iter().enumerate() {
                worst = worst.max(angle::diff(*x, b[(i + shift) % n]).abs());
            }
        }
        worst
    }

    /// The function with the larger symmetry it has to within `slack` (radians), if any:
    /// the largest `k' > k` periods per turn (a multiple of this function's `k`, dividing its
    /// number of steps) whose copies' breakpoints and results differ from a turn of `2π/k'`
    /// by at most `slack`, each step averaged over its copies, and how far apart the two
    /// functions are: the larger of that difference between copies and the largest
    /// difference between a breakpoint or result of this function and the averaged one
    /// (the copies' differences may add up along the part, so the second may be larger).
    ///
    /// A part drawn a micron off a symmetry has a function of period `2π`, whose halves no
    /// tolerance-bound plan can tell apart: planned on the symmetrized function, it is
    /// oriented modulo the smaller period (see [`crate::planners::part::plan_part`]).
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::mechanics::{Step, StepFunction};
    /// use std::f64::consts::{PI, TAU};
    /// // Two steps of a half turn each, one copy 1e-6 rad off.
    /// let steps = vec![
    ///     Step { from: 0.1, to: 0.1 + PI, result: 1.0 },
    ///     Step { from: 0.1 + PI, to: 0.1 + TAU, result: 1.0 + PI + 1e-6 },
    /// ];
    /// let f = StepFunction { steps, period: TAU };
    /// let (g, off) = f.near_symmetry(1e-5).unwrap();
    /// assert!((g.period - PI).abs() < 1e-15 && (off - 1e-6).abs() < 1e-12);
    /// assert!(f.near_symmetry(1e-7).is_none());
    /// ```
    pub fn near_symmetry(&self, slack: f64) -> Option<(StepFunction, f64)> {
        let n = self.steps.len();
        let k = (TAU / self.period).round() as usize;
        let mut best = None;
        for k2 in (2 * k..=n).step_by(k.max(1)) {
            if n % k2 != 0 {
                continue;
            }
            let m = n / k2;
            let p = TAU / k2 as f64;
            let mut off = 0.0f64;
            for i in 0..n - m {
                let (a, b) = (self.steps[i], self.steps[i + m]);
                off = off
                    .max((b.from - a.from - p).abs())
                    .max((b.result - a.result - p).abs());
            }
            if off > slack {
                continue;
            }
            let mut steps = Vec::with_capacity(n);
            for c in 0..k2 {
                for i in 0..m {
                    let mean = |g: fn(&Step) -> f64| {
                        (0..k2)
                            .map(|d| g(&self.steps[i + d * m]) - d as f64 * p)
                            .sum::<f64>()
                            / k2 as f64
                            + c as f64 * p
                    };
                    steps.push(Step {
                        from: mean(|s| s.from),
                        to: 0.0,
                        result: mean(|s| s.result),
                    });
                }
            }
            // The averaged first breakpoint may fall just below 0 (or the last at 2π): turn
            // the list by a whole turn so that it starts in [0, 2π) again.
            if steps[0].from < 0.0 {
                let s0 = steps.remove(0);
                steps.push(Step {
                    from: s0.from + TAU,
                    to: 0.0,
                    result: s0.result + TAU,
                });
            }
            if steps[n - 1].from >= TAU {
                let last = steps.pop().expect("n > 0");
                steps.insert(
                    0,
                    Step {
                        from: last.from - TAU,
                        to: 0.0,
                        result: last.result - TAU,
                    },
                );
            }
            for i in 0..n {
                steps[i].to = if i + 1 < n {
                    steps[i + 1].from
                } else {
                    steps[0].from + TAU
                };
            }
            if !(0.0..TAU).contains(&steps[0].from) {
                continue;
            }
            let g = StepFunction { steps, period: p };
            let apart = off.max(self.distance_to(&g));
            best = Some((g, apart));
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The distance between two functions pairs their breakpoints around the circle, also
    /// when one of them sorts first in one function and last in the other.
    #[test]
    fn distance_to_pairs_breakpoints_across_zero() {
        let f = StepFunction {
            steps: vec![
                Step {
                    from: 1e-4,
                    to: PI,
                    result: 1.0,
                },
                Step {
                    from: PI,
                    to: TAU + 1e-4,
                    result: 4.0,
                },
            ],
            period: TAU,
        };
        let g = StepFunction {
            steps: vec![
                Step {
                    from: 0.5,
                    to: PI + 2e-4,
                    result: 1.0 + 3e-4,
                },
                Step {
                    from: PI + 2e-4,
                    to: TAU - 1e-4 + 0.0,
                    result: 4.0,
                },
            ],
            period: TAU,
        };
        // Breakpoints {1e-4, π} against {0.5, π + 2e-4}: 0.5 off; results 3e-4 off.
        assert!((f.distance_to(&g) - (0.5 - 1e-4)).abs() < 1e-12);
        let h = StepFunction {
            steps: vec![
                Step {
                    from: PI - 1e-4,
                    to: TAU - 2e-4,
                    result: 4.0,
                },
                Step {
                    from: TAU - 2e-4,
                    to: TAU + PI - 1e-4,
                    result: 1.0,
                },
            ],
            period: TAU,
        };
        // {1e-4, π} against {π − 1e-4, 2π − 2e-4}: 3e-4 and 1e-4 apart once paired.
        assert!(
            (f.distance_to(&h) - 3e-4).abs() < 1e-12,
            "{}",
            f.distance_to(&h)
        );
        assert_eq!(f.distance_to(&f), 0.0);
    }

    /// A near symmetry whose averaged first breakpoint falls just below 0 is still found
    /// (the steps turned by a whole turn), and the function is valid.
    #[test]
    fn near_symmetry_with_a_first_breakpoint_just_below_zero() {
        let e = 1e-7;
        let steps = vec![
            Step {
                from: 0.0,
                to: PI - e,
                result: 1.0,
            },
            Step {
                from: PI - e,
                to: TAU,
                result: 1.0 + PI + e,
            },
        ];
        let f = StepFunction { steps, period: TAU };
        // The copies' breakpoints average to −e/2.
        let (g, off) = f.near_symmetry(1e-5).expect("a near symmetry");
        assert!((g.period - PI).abs() < 1e-15);
        assert!((off - e).abs() < 1e-12);
        assert!(
            g.check_invariants(1e-12).is_ok(),
            "{:?}",
            g.check_invariants(1e-12)
        );
        assert!((0.0..TAU).contains(&g.steps[0].from));
        assert!((g.steps[0].from - (PI - 0.5 * e)).abs() < 1e-12);
        assert!((g.steps[1].from - (TAU - 0.5 * e)).abs() < 1e-12);
    }

    fn two_steps() -> StepFunction {
        StepFunction {
            steps: vec![
                Step {
                    from: 0.5,
                    to: 0.5 + PI,
                    result: 1.0,
                },
                Step {
                    from: 0.5 + PI,
                    to: 0.5 + TAU,
                    result: 0.6 + PI,
                },
            ],
            period: TAU,
        }
    }

    #[test]
    fn locate_wraps_and_finds_breakpoints() {
        let f = two_steps();
        f.check_invariants(1e-9).unwrap();
        assert_eq!(f.locate(1.0, 1e-9), StepOutcome::Inside(0));
        assert_eq!(f.locate(0.1, 1e-9), StepOutcome::Inside(1));
        assert_eq!(f.locate(0.1 + TAU, 1e-9), StepOutcome::Inside(1));
        assert_eq!(f.locate(0.5, 1e-9), StepOutcome::Breakpoint(0));
        assert_eq!(f.locate(0.5 + PI - 1e-12, 1e-9), StepOutcome::Breakpoint(1));
        assert_eq!(f.eval(0.1, 1e-9), Some(0.6 + PI));
        assert_eq!(f.eval(0.5, 1e-9), None);
    }

    #[test]
    fn invariants_catch_gaps() {
        let mut f = two_steps();
        f.steps[1].from += 0.1;
        assert!(f.check_invariants(1e-9).is_err());
    }
}
