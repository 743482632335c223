//! The close rate a push-grasp plan ([`crate::action::push_grasp`]) needs: for each step,
//! the fastest closure ratio for which every orientation entering it is guaranteed to lie
//! flush against the pushing jaw before the other jaw touches it, for a given opening.
//!
//! The first step meets every orientation at least the plan's start margin from an
//! unstable equilibrium of the push: on each side of a push step's stable normal the
//! critical closure falls as the start moves away from it ([`super`], `# Over all
//! orientations`), so the worst covered start is one of the push step's ends, the start
//! margin inside. A later step is met by each class of initial orientations at one normal,
//! found by replaying the plan on the push-grasp function.
//!
//! # Over the plan's tolerance set
//!
//! The limits hold for every part and jaw within the tolerances the plan states: the
//! verdicts are those of [`GraspModel::over`] (pushes and widths bounded over the part
//! tolerances and the jaw's angle tolerance `ε`), the first step's worst starts are moved
//! out by the breakpoints' movement `β` (the part as made has its own breakpoints, up to
//! `β` from the drawing's), and a later step's entering normal is taken at both ends of
//! its interval, `2ε + β` either side (the step before and this one each up to `ε` off, as
//! the plan's margins allow). An end that a jaw that far off may start in another step
//! gives the step a limit of `0`.

use std::f64::consts::PI;

use super::closure::critical_convergence;
use super::model::{GraspModel, Verdict};
use crate::action::kind::PlanKind;
use crate::action::push_grasp::push_grasp_function;
use crate::action::robust::PartTolerances;
use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::plan::Plan;
use crate::tol::Tolerances;

/// The closure limit of one step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StepLimit {
    /// The step's index (0 for the first).
    pub index: usize,
    /// The fastest closure ratio that keeps every entering orientation guaranteed (`+∞`
    /// when every one is already flush; `0` when none can be).
    pub critical_closure: f64,
    /// The entering orientation that sets it (its verdict for closure 0).
    pub worst: Option<Verdict>,
}

/// The closure limits of a push-grasp plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanLimits {
    /// The opening the limits are for.
    pub opening: f64,
    /// One limit per step.
    pub steps: Vec<StepLimit>,
    /// The plan's limit: the smallest of the steps'.
    pub critical_closure: f64,
    /// The hinge grasp's largest convergence angle (radians) for it, if any.
    pub critical_convergence: Option<f64>,
}

/// The closure limits of `plan` (a push-grasp plan of `part`) with the jaws `opening`
/// apart at first contact.
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] for a plan that is not a push-grasp plan.
pub fn plan_closure_limits(
    part: &Part,
    plan: &Plan,
    opening: f64,
    tol: &Tolerances,
) -> Result<PlanLimits, MechanicsError> {
    if plan.kind != crate::action::kind::PlanKind::PushGrasp {
        return Err(MechanicsError::InvalidParameter {
            name: "plan kind",
            requirement: "push-grasp",
            value: f64::NAN,
        });
    }
    let tols = plan.part_tolerances.unwrap_or(PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    });
    let eps = plan.angle_tolerance;
    let model = GraspModel::over(part, 0.5 * PI, &tols, eps, tol)?;
    let beta = PlanKind::Push.angle_allowance(part, &tols);
    let widening = 2.0 * eps + PlanKind::PushGrasp.angle_allowance(part, &tols);
    let g = push_grasp_function(part, tol);
    let mut steps: Vec<StepLimit> = (0..plan.steps.len())
        .map(|index| StepLimit {
            index,
            critical_closure: f64::INFINITY,
            worst: None,
        })
        .collect();
    let mut worsen = |k: usize, psi: f64, result: Option<f64>| {
        let v = model.verdict_psi(psi, opening, 0.0);
        let elsewhere = match (result, v.psi_final) {
            (Some(r), Some(f)) => angle::diff(r, f).abs() > tol.angle,
            (Some(_), None) => true,
            (None, _) => false,
        };
        let critical = if elsewhere { 0.0 } else { v.critical_closure };
        if steps[k].worst.is_none() || critical < steps[k].critical_closure {
            steps[k].critical_closure = critical;
            steps[k].worst = Some(v);
        }
    };
    if plan.steps.is_empty() {
        return Ok(PlanLimits {
            opening,
            steps: Vec::new(),
            critical_closure: f64::INFINITY,
            critical_convergence: Some(0.5 * PI),
        });
    }
    let m = plan.start_margin;
    for s in &model.push_function().steps {
        // A step the part as made may cover starts of (its own is up to β wider at each
        // end); an end outside the nominal step may meet its breakpoint: limit 0.
        if s.to - s.from + 2.0 * beta <= 2.0 * m {
            continue;
        }
        for end in [s.from + m - beta, s.to - m + beta] {
            worsen(0, end, Some(s.result));
        }
    }
    // Later steps: one class per push-grasp step, replayed.
    for s in &g.steps {
        let phi1 = plan.steps[0].angle;
        let mut theta = phi1 + PI - 0.5 * (s.from + s.to);
        for (k, step) in plan.steps.iter().enumerate() {
            let psi = angle::normalize(step.angle + PI - theta);
            if k > 0 {
                let at = model.verdict_psi(psi, opening, 0.0).psi_final;
                for side in [-widening, widening] {
                    worsen(k, psi + side, at);
                }
            }
            let Some(r) = g.eval(psi, tol.angle) else {
                break;
            };
            theta = step.angle + PI - r;
        }
    }
    let critical = steps
        .iter()
        .map(|s| s.critical_closure)
        .fold(f64::INFINITY, f64::min);
    Ok(PlanLimits {
        opening,
        steps,
        critical_closure: critical,
        critical_convergence: critical_convergence(critical),
    })
}
