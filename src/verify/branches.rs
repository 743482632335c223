//! Exact replay of every branch of a plan for a part with knife edges
//! ([`crate::action::branches`]), with its steps' margins and distances recomputed.
//!
//! As [`super::verify_plan`], one class of initial orientations per step of the function
//! with branches (over a full turn); each class now carries a *range* of world
//! orientations, a single one for a point outcome, an arc for a knife edge (the part may
//! rest anywhere from the edge to the next surely stable one). Each later action `φ_k`
//! meets the range at part-frame normals `[φ_k + π − θ_hi, φ_k + π − θ_lo]`, which must lie
//! strictly inside one step, both ends farther than the angle tolerance from its
//! breakpoints; the range then becomes that step's outcome (a point, or its arc). The plan
//! verifies when no class met or straddled a breakpoint and every class ends as a point at
//! one orientation modulo the period.
//!
//! The distances are the direct ones ([`crate::action::distance::push_step_distance`],
//! [`crate::action::distance::squeeze_step_distance`], and onto a knife edge
//! [`crate::action::branches::Branching::knife_step_distance`]), worst at the two ends of each range.

use std::f64::consts::PI;

use super::error::DistanceError;
use super::recompute::{first_step, worsen_range, Recomputed, ToleranceSet};
use super::replay::{ClassFailure, VerifyReport};
use crate::action::branches::Branching;
use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::StepOutcome;
use crate::plan::error::PlanError;
use crate::tol::Tolerances;

/// The direct distance of a step of `b`'s kind from `psi` to `result`, over `pad`.
fn distance(
    b: &Branching,
    part: &Part,
    psi: f64,
    result: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<f64, DistanceError> {
    if b.is_knife_normal(result) {
        b.knife_step_distance(part, psi, result, pad, tol)
            .map_err(|reason| DistanceError { psi, reason })
    } else {
        super::recompute::direct_distance(b.kind, part, psi, result, pad, tol)
    }
}

/// Replays the world action angles `angles` (radians) over every branch of the function
/// with branches `b` of `part` (see the module docs), recomputing each step's margin and
/// distance (the first step's over the starts at least `start_margin` from a breakpoint),
/// each distance a bound over the tolerance set `set`.
///
/// # Errors
///
/// [`PlanError::InvalidFunction`] when `b`'s function breaks its invariants,
/// [`PlanError::InvalidPlan`] when there are no angles or one is not finite.
pub fn verify_branching(
    b: &Branching,
    part: &Part,
    angles: &[f64],
    start_margin: f64,
    set: &ToleranceSet,
    tol: &Tolerances,
) -> Result<(VerifyReport, Recomputed), PlanError> {
    let f = &b.function;
    super::replay::check_input(f, angles, tol)?;
    let pad = set.padding();
    let d = |psi: f64, result: f64| distance(b, part, psi, result, &pad, tol);
    let mut steps = first_step(f, angles.len(), start_margin, set.start_widening, tol, d);
    // The part-frame normals a step's outcome leaves facing the action: (lo, hi) about the
    // step's result.
    let outcome = |i: usize| b.arcs[i].unwrap_or((f.steps[i].result, f.steps[i].result));
    let phi1 = angles[0];
    let mut unstable = Vec::with_capacity(f.steps.len());
    let mut finals = Vec::new();
    let mut failures = Vec::new();
    let mut min_margin: Option<f64> = None;
    let mut final_normal = None;
    'class: for (c, s) in f.steps.iter().enumerate() {
        unstable.push(angle::normalize(phi1 + PI - s.from));
        // World orientations (lo, hi) and the outcome's step.
        let (n_lo, n_hi) = outcome(c);
        let mut theta = (phi1 + PI - n_hi, phi1 + PI - n_lo);
        let mut at = c;
        let fail = |k: usize, failures: &mut Vec<ClassFailure>| {
            failures.push(ClassFailure {
                initial: (phi1 + PI - s.to, phi1 + PI - s.from),
                step: k,
            })
        };
        for (k, &phi) in angles.iter().enumerate().skip(1) {
            let (psi_lo, psi_hi) = (phi + PI - theta.1, phi + PI - theta.0);
            let StepOutcome::Inside(i) = f.locate(psi_lo, tol.angle) else {
                fail(k, &mut failures);
                continue 'class;
            };
            let st = f.steps[i];
            let x_lo = st.from + angle::normalize(psi_lo - st.from);
            let x_hi = x_lo + (psi_hi - psi_lo);
            if x_hi >= st.to - tol.angle {
                fail(k, &mut failures);
                continue 'class;
            }
            let margin = (x_lo - st.from).min(st.to - x_hi);
            min_margin = Some(min_margin.map_or(margin, |m: f64| m.min(margin)));
            let step = &mut steps[k];
            step.margin = Some(step.margin.map_or(margin, |m| m.min(margin)));
            let w = set.entry_widening();
            worsen_range(&mut step.guaranteed_distance, d, &st, (x_lo, x_hi), w);
            // The new outcome, unwrapped next to ψ.
            let shift = psi_lo - x_lo;
            let (o_lo, o_hi) = outcome(i);
            theta = (phi + PI - (o_hi + shift), phi + PI - (o_lo + shift));
            at = i;
        }
        if b.arcs[at].is_some() {
            // Ends on an arc: the part may rest anywhere on it.
            fail(angles.len() - 1, &mut failures);
            continue;
        }
        final_normal.get_or_insert(f.steps[at].result.rem_euclid(f.period));
        finals.push(theta.0.rem_euclid(f.period));
    }
    unstable.sort_by(f64::total_cmp);
    let report = VerifyReport {
        classes_checked: f.steps.len(),
        unstable_equilibria: unstable,
        final_orientations: super::replay::merge_modulo(finals, f.period, tol.angle),
        min_margin,
        failures,
        period: f.period,
    };
    Ok((
        report,
        Recomputed {
            steps,
            final_normal,
            start_coverage: super::covered::start_coverage(f, start_margin, set.allowance),
        },
    ))
}
