//! Exact replay of a step function's plan over every initial orientation (see the module
//! docs of [`crate::verify`]).

use std::f64::consts::PI;

use crate::angle;
use crate::mechanics::{StepFunction, StepOutcome};
use crate::plan::error::PlanError;
use crate::plan::VerificationEvidence;
use crate::tol::Tolerances;

/// A class of initial orientations that met a breakpoint during replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassFailure {
    /// The class's initial orientation range `(from, to)` in world radians (unwrapped,
    /// `from < to`).
    pub initial: (f64, f64),
    /// The step (0-based) whose action met a breakpoint.
    pub step: usize,
}

/// The outcome of replaying a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifyReport {
    /// Initial orientation classes replayed.
    pub classes_checked: usize,
    /// Initial world orientations at breakpoints of the composed map (unstable
    /// equilibria), in `[0, 2π)`, sorted.
    pub unstable_equilibria: Vec<f64>,
    /// Distinct final orientations modulo the period, in `[0, period)`, sorted.
    pub final_orientations: Vec<f64>,
    /// Smallest distance to a breakpoint met by any class after the first action
    /// (`None` for one-action plans).
    pub min_margin: Option<f64>,
    /// Classes that met a breakpoint.
    pub failures: Vec<ClassFailure>,
    /// The period of the function.
    pub period: f64,
}

impl VerifyReport {
    /// Every class reached the same orientation modulo the period, away from breakpoints.
    pub fn is_verified(&self) -> bool {
        self.failures.is_empty() && self.final_orientations.len() == 1
    }

    /// The evidence to store in a strategy file (degrees).
    pub fn evidence(&self) -> VerificationEvidence {
        VerificationEvidence {
            verified: self.is_verified(),
            classes_checked: self.classes_checked,
            unstable_equilibria: self.unstable_equilibria.len(),
            min_margin_deg: self.min_margin.map(f64::to_degrees),
            final_orientations_deg: self
                .final_orientations
                .iter()
                .map(|t| t.to_degrees())
                .collect(),
        }
    }
}

/// Replays the world action angles `angles` (radians) on the push or squeeze function `f`
/// over every initial orientation (see the module docs).
///
/// A plan that does not verify is not an error: check [`VerifyReport::is_verified`].
///
/// # Errors
///
/// [`PlanError::InvalidFunction`] when `f` breaks its invariants,
/// [`PlanError::InvalidPlan`] when there are no angles or one is not finite.
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::{Step, StepFunction};
/// use pushplan::verify::verify_plan;
/// use pushplan::Tolerances;
/// use std::f64::consts::PI;
///
/// // One step per quarter turn (a square): any single push orients it modulo 90°.
/// let steps = (0..4)
///     .map(|j| {
///         let o = 0.25 * PI + j as f64 * 0.5 * PI;
///         Step { from: o, to: o + 0.5 * PI, result: o + 0.25 * PI }
///     })
///     .collect();
/// let f = StepFunction { steps, period: 0.5 * PI };
/// let report = verify_plan(&f, &[0.3], &Tolerances::default()).unwrap();
/// assert!(report.is_verified());
/// assert_eq!(report.classes_checked, 4);
/// ```
pub fn verify_plan(
    f: &StepFunction,
    angles: &[f64],
    tol: &Tolerances,
) -> Result<VerifyReport, PlanError> {
    verify_plan_modulo(f, angles, tol, f.period, 0.0)
}

/// [`verify_plan`] with the final orientations taken modulo `period`, a fraction of `f`'s
/// period, and merged when closer than `within` (radians; plus the angle tolerance): the
/// replay of a plan for a part symmetric to within its tolerances, oriented modulo the
/// larger symmetry's period up to the difference `within` between its function's copies
/// (see [`crate::action::symmetric`]).
///
/// # Errors
///
/// As [`verify_plan`], and [`PlanError::InvalidPlan`] for a `period` that does not divide
/// `f`'s.
pub fn verify_plan_modulo(
    f: &StepFunction,
    angles: &[f64],
    tol: &Tolerances,
    period: f64,
    within: f64,
) -> Result<VerifyReport, PlanError> {
    check_input(f, angles, tol)?;
    let k = f.period / period;
    if !(k.is_finite() && k >= 1.0 - 1e-9 && (k - k.round()).abs() <= 1e-9) {
        return Err(PlanError::InvalidPlan {
            field: "period_deg".into(),
            reason: format!(
                "{}° does not divide the function's period {}°",
                period.to_degrees(),
                f.period.to_degrees()
            ),
        });
    }
    let phi1 = angles[0];
    let mut unstable = Vec::with_capacity(f.steps.len());
    let mut finals: Vec<f64> = Vec::new();
    let mut failures = Vec::new();
    let mut min_margin: Option<f64> = None;
    'class: for s in &f.steps {
        unstable.push(angle::normalize(phi1 + PI - s.from));
        let mut theta = phi1 + PI - s.result;
        for (k, &phi) in angles.iter().enumerate().skip(1) {
            let psi = phi + PI - theta;
            match f.locate(psi, tol.angle) {
                StepOutcome::Inside(i) => {
                    let st = f.steps[i];
                    let x = st.from + angle::normalize(psi - st.from);
                    let margin = (x - st.from).min(st.to - x);
                    min_margin = Some(min_margin.map_or(margin, |m: f64| m.min(margin)));
                    theta = phi + PI - (st.result + (psi - x));
                }
                StepOutcome::Breakpoint(_) => {
                    failures.push(ClassFailure {
                        initial: (phi1 + PI - s.to, phi1 + PI - s.from),
                        step: k,
                    });
                    continue 'class;
                }
            }
        }
        finals.push(theta.rem_euclid(period));
    }
    unstable.sort_by(f64::total_cmp);
    Ok(VerifyReport {
        classes_checked: f.steps.len(),
        unstable_equilibria: unstable,
        final_orientations: merge_modulo(finals, period, tol.angle + within),
        min_margin,
        failures,
        period,
    })
}

/// The world orientations (radians, in `[0, 2π)`, sorted) a part whose push or squeeze
/// function is `f` rests in after the world action angles `angles`: the final orientations
/// of the exact replay on `f` itself ([`verify_plan`], modulo `f`'s period), each with its
/// copies a period apart over a full turn. Every one is reached by some start, and every
/// start that meets no breakpoint ends at one of them.
///
/// For a plan modulo a smaller period ([`verify_plan_modulo`], a part symmetric only to
/// within its tolerances) these are where the part itself ends, which differ from one copy
/// to the next by up to the ignored difference.
///
/// # Errors
///
/// As [`verify_plan`].
pub fn reached_orientations(
    f: &StepFunction,
    angles: &[f64],
    tol: &Tolerances,
) -> Result<Vec<f64>, PlanError> {
    let r = verify_plan(f, angles, tol)?;
    let k = (2.0 * PI / f.period).round().max(1.0) as usize;
    let mut v: Vec<f64> = r
        .final_orientations
        .iter()
        .flat_map(|&t| (0..k).map(move |j| t + j as f64 * f.period))
        .collect();
    v.sort_by(f64::total_cmp);
    Ok(v)
}

/// Refuses a function that breaks its invariants and a plan without steps or with an angle
/// that is not finite.
pub(super) fn check_input(
    f: &StepFunction,
    angles: &[f64],
    tol: &Tolerances,
) -> Result<(), PlanError> {
    f.check_invariants(tol.angle)
        .map_err(|reason| PlanError::InvalidFunction { reason })?;
    if angles.is_empty() {
        return Err(PlanError::InvalidPlan {
            field: "steps".into(),
            reason: "a plan needs at least one step".into(),
        });
    }
    if let Some(i) = angles.iter().position(|a| !a.is_finite()) {
        return Err(PlanError::InvalidPlan {
            field: format!("steps[{i}]"),
            reason: "angle must be finite".into(),
        });
    }
    Ok(())
}

/// Sorts values in `[0, p)` and merges those closer than `eps` (also across `0 ≡ p`).
pub(super) fn merge_modulo(mut v: Vec<f64>, p: f64, eps: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for x in v {
        match out.last() {
            Some(&l) if x - l <= eps => {}
            _ => out.push(x),
        }
    }
    if out.len() > 1 && out[0] + p - out[out.len() - 1] <= eps {
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::Step;

    /// Rectangle-like squeeze function: wide steps of half-width `w` around 0 and π.
    fn rect(w: f64) -> StepFunction {
        let mut steps = Vec::new();
        for j in 0..2 {
            let o = j as f64 * PI;
            steps.push(Step {
                from: o + PI - w,
                to: o + PI + w,
                result: o + PI,
            });
            steps.push(Step {
                from: o + PI + w,
                to: o + 2.0 * PI - w,
                result: o + 1.5 * PI,
            });
        }
        StepFunction { steps, period: PI }
    }

    #[test]
    fn one_squeeze_leaves_a_rectangle_in_two_orientations() {
        let f = rect(0.6);
        f.check_invariants(1e-9).unwrap();
        let r = verify_plan(&f, &[0.0], &Tolerances::default()).unwrap();
        assert_eq!(r.final_orientations.len(), 2);
        assert!(!r.is_verified());
    }

    #[test]
    fn two_squeezes_by_hand_orient_a_rectangle() {
        // After the first squeeze at 0 the part rests with normal π or 3π/2 facing the jaw.
        // Turning the jaws by δ = −π/4 meets them at ψ = r + δ = 3π/4 and 5π/4, both in the
        // wide step around π (half-width 0.9 > π/4), so both end at π.
        let f = rect(0.9);
        f.check_invariants(1e-9).unwrap();
        let r = verify_plan(&f, &[0.0, -PI / 4.0], &Tolerances::default()).unwrap();
        assert!(r.is_verified(), "{r:?}");
        assert!((r.min_margin.unwrap() - (0.9 - PI / 4.0)).abs() < 1e-12);
        assert_eq!(r.unstable_equilibria.len(), 4);
    }

    #[test]
    fn reached_orientations_are_the_copies_of_the_replay_over_a_turn() {
        // Two squeezes orient the rectangle function modulo π: the replay's one final,
        // and the same a half turn on.
        let f = rect(0.9);
        let tol = Tolerances::default();
        let r = verify_plan(&f, &[0.0, -PI / 4.0], &tol).unwrap();
        let got = reached_orientations(&f, &[0.0, -PI / 4.0], &tol).unwrap();
        assert_eq!(got.len(), 2);
        assert!((got[0] - r.final_orientations[0]).abs() < 1e-12);
        assert!((got[1] - got[0] - PI).abs() < 1e-12);
    }

    #[test]
    fn merging_wraps_around_the_period() {
        let v = merge_modulo(vec![1e-12, PI - 1e-12, 1.0], PI, 1e-9);
        assert_eq!(v.len(), 2);
    }
}
