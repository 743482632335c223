//! The start coverage of a plan's first step: the fraction of start orientations, over a
//! full turn, to which its stated distance applies.
//!
//! A first step's guaranteed distance holds for the starts at least the start margin `m`
//! from every unstable equilibrium (breakpoint) *of the part as made* (a part balanced on
//! a vertex may take arbitrarily long to leave it). On one part, with steps of widths
//! `w'_i` around the turn (`Σ w'_i = 2π`), the starts left out are the `m` inside each end
//! of each step, all of a step narrower than `2m`:
//!
//! ```text
//! covered(m) = 1 − Σ_i min(w'_i, 2m) / 2π.
//! ```
//!
//! Within the part tolerances every breakpoint moves by at most the kind's allowance `A`
//! ([`crate::action::PlanKind::angle_allowance`]), so every step is at most `2A` wider than
//! on the nominal function, and a part within the tolerances has no breakpoint the nominal
//! function (with every knife edge made a stable normal: [`crate::action::branches`]) has
//! not: an edge whose stability may flip is a knife edge, and a knife edge that is not
//! stable on the part as made only removes a breakpoint. (That rests on the knife edges
//! found being all the edges that may flip; `tests/it/coverage.rs` says where sampling
//! found otherwise.) The stated coverage is therefore the lower bound
//!
//! ```text
//! covered(m) ≥ 1 − Σ_i min(w_i + 2A, 2m) / 2π
//! ```
//!
//! over the nominal widths `w_i`: exact (`1 − 2mN/2π` for `N` breakpoints) as long as
//! every step is wider than `2m`, whatever the tolerances. The fence or jaw angle does not
//! enter: the part's start is unknown anyway, and an action turned by some angle meets the
//! same set of starts turned by it.
//!
//! [`margin_for_coverage`] inverts it: the largest margin whose lower bound is at least a
//! wanted fraction (the bound is continuous and non-increasing in `m`).

use std::f64::consts::TAU;

use crate::mechanics::StepFunction;

/// The lower bound on the fraction of start orientations (over a full turn) at least
/// `start_margin` (radians) from every breakpoint of a part whose breakpoints lie within
/// `allowance` (radians) of those of `f` (module docs), in `[0, 1]`.
///
/// # Examples
///
/// A rectangle's push function has four breakpoints (its corners' directions) per turn, all
/// far apart: a 1° margin leaves out 8° of 360°.
///
/// ```
/// use pushplan::{action::PlanKind, geometry::Part, Tolerances, Vec2};
/// use pushplan::verify::start_coverage;
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let f = PlanKind::Push.function(&p, &tol);
/// let c = start_coverage(&f, 1f64.to_radians(), 0.0);
/// assert!((c - (1.0 - 8.0 / 360.0)).abs() < 1e-12);
/// ```
pub fn start_coverage(f: &StepFunction, start_margin: f64, allowance: f64) -> f64 {
    let left_out: f64 = f
        .steps
        .iter()
        .map(|s| (s.to - s.from + 2.0 * allowance).min(2.0 * start_margin))
        .sum();
    (1.0 - left_out / TAU).clamp(0.0, 1.0)
}

/// The largest start margin (radians) whose [`start_coverage`] on `f` within `allowance`
/// is at least `fraction` (in `(0, 1)`): the margin `m` where the uncovered measure
/// `Σ_i min(c_i, 2m)`, `c_i = w_i + 2A`, reaches `(1 − fraction)·2π` (it grows with `m`
/// piece by piece linearly, reaching `Σ c_i ≥ 2π` once `2m` passes every `c_i`). `None`
/// for a fraction outside `(0, 1)` or a function without steps.
///
/// # Examples
///
/// ```
/// use pushplan::{action::PlanKind, geometry::Part, Tolerances, Vec2};
/// use pushplan::verify::{margin_for_coverage, start_coverage};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let f = PlanKind::Push.function(&p, &tol);
/// // Four breakpoints: 99 % leaves 3.6° out, 0.45° on each side of each.
/// let m = margin_for_coverage(&f, 0.0, 0.99).unwrap();
/// assert!((m.to_degrees() - 0.45).abs() < 1e-9);
/// assert!((start_coverage(&f, m, 0.0) - 0.99).abs() < 1e-12);
/// ```
pub fn margin_for_coverage(f: &StepFunction, allowance: f64, fraction: f64) -> Option<f64> {
    if !(fraction > 0.0 && fraction < 1.0) || f.steps.is_empty() {
        return None;
    }
    let budget = (1.0 - fraction) * TAU;
    // Half of each step's widest width: below it, the step leaves out 2m.
    let mut halves: Vec<f64> = f
        .steps
        .iter()
        .map(|s| 0.5 * (s.to - s.from + 2.0 * allowance))
        .collect();
    halves.sort_by(f64::total_cmp);
    let n = halves.len();
    // With m in [halves[k−1], halves[k]]: the k narrowest steps are left out whole, the
    // others by 2m each.
    let mut whole = 0.0;
    let mut lo = 0.0;
    for (k, &h) in halves.iter().enumerate() {
        let at_h = 2.0 * whole + 2.0 * (n - k) as f64 * h;
        if at_h >= budget {
            let m = (budget - 2.0 * whole) / (2.0 * (n - k) as f64);
            return Some(m.max(lo));
        }
        whole += h;
        lo = h;
    }
    // Every step left out whole already leaves out `Σ c_i ≥ 2π > budget`.
    Some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::Step;

    fn function(widths_deg: &[f64]) -> StepFunction {
        let mut from = 0.0;
        let steps = widths_deg
            .iter()
            .map(|w| {
                let w = w.to_radians();
                let s = Step {
                    from,
                    to: from + w,
                    result: from + 0.5 * w,
                };
                from += w;
                s
            })
            .collect();
        StepFunction { steps, period: TAU }
    }

    /// Steps of 10°, 50° and 300°: a 2° margin leaves out 4° of each (12°); a 6° margin all
    /// of the 10° step and 12° of the others (34°); the tolerances' 1° allowance widens only
    /// the narrow step's share (12° of it, not 10°, at 6°).
    #[test]
    fn coverage_by_hand() {
        let f = function(&[10.0, 50.0, 300.0]);
        let c = |m: f64, a: f64| start_coverage(&f, m.to_radians(), a.to_radians());
        assert!((c(2.0, 0.0) - (1.0 - 12.0 / 360.0)).abs() < 1e-12);
        assert!((c(6.0, 0.0) - (1.0 - 34.0 / 360.0)).abs() < 1e-12);
        assert!((c(2.0, 1.0) - (1.0 - 12.0 / 360.0)).abs() < 1e-12);
        assert!((c(6.0, 1.0) - (1.0 - 36.0 / 360.0)).abs() < 1e-12);
        assert_eq!(c(200.0, 0.0), 0.0);
    }

    /// The margin picked meets the fraction, and a margin a little wider does not, on both
    /// sides of a narrow step's whole width.
    #[test]
    fn the_margin_for_a_coverage_is_the_largest_meeting_it() {
        let f = function(&[10.0, 50.0, 300.0]);
        for a in [0.0, 0.5f64.to_radians()] {
            for p in [0.5, 0.9, 0.95, 0.97, 0.99, 0.999] {
                let m = margin_for_coverage(&f, a, p).unwrap();
                assert!(start_coverage(&f, m, a) >= p - 1e-12, "{p}: {m}");
                assert!(start_coverage(&f, m * (1.0 + 1e-6), a) < p, "{p}: {m}");
            }
        }
        assert_eq!(margin_for_coverage(&f, 0.0, 1.0), None);
        assert_eq!(margin_for_coverage(&f, 0.0, 0.0), None);
        assert_eq!(margin_for_coverage(&f, 0.0, f64::NAN), None);
    }
}
