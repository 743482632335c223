//! Planning a real [`Part`]: its kind's action model ([`crate::action`]: the step function
//! and the guaranteed step distances), the search cross-checked with Goldberg's algorithm,
//! and an exact replay with [`crate::verify::verify_plan`].
//!
//! [`plan_part`] runs the graph search ([`super::plan`]) and Goldberg's interval algorithm
//! ([`super::plan_goldberg`]) on the same function and reports both lengths (they must be
//! equal, both being optimal); when the search stops at its state limit, Goldberg's plan is
//! used instead. The plan is then replayed; callers must check
//! [`PartPlan::report`]`.is_verified()` before writing it anywhere.

use crate::action::{ActionModel, PlanKind};
use crate::error::PlanError;
use crate::geometry::Part;
use crate::mechanics::StepFunction;
use crate::plan::{Plan, StrategyFile};
use crate::planners::goldberg::plan_goldberg_with;
use crate::planners::{plan_with, PlanOptions, StepCosts};
use crate::verify::{verify_plan, VerifyReport};

/// Which planner produced [`PartPlan::plan`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerUsed {
    /// The graph search (fewest actions, then least total distance).
    Search,
    /// Goldberg's interval algorithm (the search hit its state limit).
    Goldberg,
}

/// A plan for a part, with what was checked about it.
#[derive(Debug, Clone)]
pub struct PartPlan {
    /// The plan.
    pub plan: Plan,
    /// The push or squeeze function it was planned (and replayed) on.
    pub function: StepFunction,
    /// The exact replay of the plan over every initial orientation.
    pub report: VerifyReport,
    /// The number of steps of Goldberg's plan for the same request (`None` if Goldberg's
    /// algorithm failed where the search succeeded).
    pub goldberg_steps: Option<usize>,
    /// The number of steps of the search's plan (`None` if it hit its state limit).
    pub search_steps: Option<usize>,
    /// Which planner's plan is [`PartPlan::plan`].
    pub planner: PlannerUsed,
}

impl PartPlan {
    /// The strategy-file content for `part` (name, geometry hash, the plan, the replay's
    /// evidence).
    pub fn strategy_file(&self, part: &Part) -> StrategyFile {
        StrategyFile::from_plan(
            part.name(),
            part.geometry_hash(),
            &self.plan,
            self.report.evidence(),
        )
    }
}

/// Plans `part` for `kind` (see the module docs) and replays the plan.
///
/// # Errors
///
/// - [`PlanError::Unorientable`] (as [`crate::Error::Plan`]) with the reason when no plan
///   meets the request (e.g. a unique orientation modulo 360° for a symmetric part);
/// - [`PlanError::Distance`] when a step distance of the kind fails;
/// - the other [`PlanError`]s of the planners and of [`verify_plan`].
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::Part, plan::PlanKind, planners::{part::plan_part, PlanOptions}};
/// use pushplan::{Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let pp = plan_part(&p, PlanKind::Squeeze, &PlanOptions::default()).unwrap();
/// assert_eq!(pp.plan.steps.len(), 2);
/// assert!(pp.report.is_verified());
/// ```
pub fn plan_part(
    part: &Part,
    kind: PlanKind,
    opts: &PlanOptions,
) -> Result<PartPlan, crate::Error> {
    plan_model(kind.model(part, &opts.tolerances).as_ref(), opts)
}

/// Plans the kind `model` (see the module docs) and replays the plan: [`plan_part`] for a
/// model built by the caller.
///
/// # Errors
///
/// As [`plan_part`].
pub fn plan_model(model: &dyn ActionModel, opts: &PlanOptions) -> Result<PartPlan, crate::Error> {
    // One set of kept step distances for both planners (Goldberg's algorithm repeats many
    // of the search's steps).
    let costs = StepCosts::new(model);
    let searched = match plan_with(model, &costs, opts) {
        Ok(p) => Some(p),
        Err(PlanError::SearchLimit { .. }) => None,
        Err(PlanError::Unorientable { reason }) => {
            return Err(tolerance_reason(model, &costs, opts, reason).into())
        }
        Err(e) => return Err(e.into()),
    };
    let goldberg = plan_goldberg_with(model, &costs, opts);
    let (plan, planner, goldberg_steps) = match (searched, goldberg) {
        (Some(p), g) => {
            let g = g.ok().map(|g| g.steps.len());
            (p, PlannerUsed::Search, g)
        }
        (None, Ok(g)) => {
            let n = g.steps.len();
            (g, PlannerUsed::Goldberg, Some(n))
        }
        (None, Err(e)) => return Err(e.into()),
    };
    let function = model.function().clone();
    let report = verify_plan(&function, &plan.angles(), &opts.tolerances)?;
    Ok(PartPlan {
        search_steps: (planner == PlannerUsed::Search).then_some(plan.steps.len()),
        plan,
        function,
        report,
        goldberg_steps,
        planner,
    })
}

/// Bisection steps of [`tolerance_reason`]: the largest workable angle tolerance is found
/// to `2⁻²⁰` of the requested one (under a millionth of a degree for 0.5°).
const TOLERANCE_BISECTIONS: usize = 20;

/// The reason a plan does not exist, saying when the angle tolerance is what prevents it,
/// and the largest tolerance for which a plan exists (found by bisection: a plan for a
/// tolerance is a plan for every smaller one).
fn tolerance_reason(
    model: &dyn ActionModel,
    costs: &StepCosts,
    opts: &PlanOptions,
    reason: String,
) -> PlanError {
    let exists = |tolerance: f64| {
        let o = PlanOptions {
            angle_tolerance: tolerance,
            ..opts.clone()
        };
        !matches!(
            plan_with(model, costs, &o),
            Err(PlanError::Unorientable { .. })
        )
    };
    if opts.angle_tolerance <= opts.tolerances.angle || !exists(0.0) {
        return PlanError::Unorientable { reason };
    }
    let (mut lo, mut hi) = (0.0, opts.angle_tolerance);
    for _ in 0..TOLERANCE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if exists(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    PlanError::Unorientable {
        reason: format!(
            "no {} plan keeps every step farther than the angle tolerance {:.3}° from a \
             breakpoint; the largest angle tolerance any plan keeps is {:.4}° (plans exist \
             below it: set the fences or jaws that precisely, or accept a smaller tolerance)",
            model.kind().name(),
            opts.angle_tolerance.to_degrees(),
            lo.to_degrees()
        ),
    }
}
