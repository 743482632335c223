//! [`plan`]: the planner that a model's frame calls for (the search for free angles, the
//! layered search for limited ones).

use crate::action::model::{ActionFrame, ActionModel};
use crate::plan::error::PlanError;
use crate::plan::Plan;

use super::costs::StepCosts;
use super::options::{check_options, PlanOptions};
use super::table::{check_symmetry, StepTable};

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
            let (moves, last) = super::search::search(&t, costs, opts, target)?;
            Ok(t.assemble(model.kind(), &moves, last, opts))
        }
        ActionFrame::Limited(limits) => {
            super::limited::plan(&t, model.kind(), &limits, costs, opts, target)
        }
    }
}
