//! Planning a real [`Part`]: its push or squeeze function, the guaranteed distances of
//! [`super::distance`], the search cross-checked with Goldberg's algorithm, and an exact
//! replay with [`crate::verify::verify_plan`].
//!
//! [`plan_part`] runs the graph search ([`super::plan`]) and Goldberg's interval algorithm
//! ([`super::plan_goldberg`]) on the same function and reports both lengths (they must be
//! equal, both being optimal); when the search stops at its state limit, Goldberg's plan is
//! used instead. The plan is then replayed; callers must check
//! [`PartPlan::report`]`.is_verified()` before writing it anywhere.

use std::cell::RefCell;

use rustc_hash::FxHashMap;

use crate::error::PlanError;
use crate::geometry::Part;
use crate::mechanics::push::push_function;
use crate::mechanics::squeeze::squeeze_function;
use crate::mechanics::StepFunction;
use crate::plan::{Plan, PlanKind, StrategyFile};
use crate::planners::distance::{
    push_step_distance, squeeze_step_distance, PushStepDistances, SqueezeStepDistances,
};
use crate::planners::{plan, plan_goldberg, PlanOptions};
use crate::verify::{verify_plan, VerifyReport};
use crate::Tolerances;

/// The push or squeeze function of `part`.
pub fn step_function(part: &Part, kind: PlanKind, tol: &Tolerances) -> StepFunction {
    match kind {
        PlanKind::Push => push_function(part, tol),
        PlanKind::Squeeze => squeeze_function(part, tol),
    }
}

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

/// The guaranteed distance of a step of kind `kind` for `part` (see
/// [`super::distance`]): [`push_step_distance`] or [`squeeze_step_distance`].
///
/// # Errors
///
/// Those of [`push_step_distance`].
pub fn step_distance(
    part: &Part,
    kind: PlanKind,
    psi_start: f64,
    result: f64,
    tol: &Tolerances,
) -> Result<f64, crate::Error> {
    match kind {
        PlanKind::Push => push_step_distance(part, psi_start, result, tol),
        PlanKind::Squeeze => Ok(squeeze_step_distance(part, psi_start, result)),
    }
}

/// Plans `part` for `kind` (see the module docs) and replays the plan.
///
/// # Errors
///
/// - [`PlanError::Unorientable`] (as [`crate::Error::Plan`]) with the reason when no plan
///   meets the request (e.g. a unique orientation modulo 360° for a symmetric part);
/// - the errors of [`push_step_distance`];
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
    let tol = opts.tolerances;
    let function = step_function(part, kind, &tol);
    let failure: RefCell<Option<crate::Error>> = RefCell::new(None);
    // `step_distance`, with the push bound looked up in the part's precomputed walks.
    let pushes = PushStepDistances::new(part, &tol);
    let squeezes = SqueezeStepDistances::new(part);
    let step = |psi: f64, result: f64| match kind {
        PlanKind::Push => pushes.get(psi, result),
        PlanKind::Squeeze => Ok(squeezes.get(psi, result)),
    };
    // The planners ask for the same start many times (the states of a layer share
    // orientations and class boundaries, and Goldberg's algorithm repeats the search's
    // steps), so the answers are kept, keyed by the exact arguments.
    let known: RefCell<FxHashMap<(u64, u64), f64>> = RefCell::new(
        FxHashMap::with_capacity_and_hasher(4096, Default::default()),
    );
    let distance = |psi: f64, result: f64| {
        let key = (psi.to_bits(), result.to_bits());
        if let Some(&d) = known.borrow().get(&key) {
            return d;
        }
        match step(psi, result) {
            Ok(d) => {
                known.borrow_mut().insert(key, d);
                d
            }
            Err(e) => {
                failure.borrow_mut().get_or_insert(e.into());
                f64::NAN
            }
        }
    };
    let take_failure = |e: PlanError| -> crate::Error {
        match failure.borrow_mut().take() {
            Some(f) => f,
            None => e.into(),
        }
    };
    let searched = match plan(kind, &function, distance, opts) {
        Ok(p) => Some(p),
        Err(PlanError::SearchLimit { .. }) => None,
        Err(e) => return Err(take_failure(e)),
    };
    let goldberg = plan_goldberg(kind, &function, distance, opts);
    let (plan, planner, goldberg_steps) = match (searched, goldberg) {
        (Some(p), g) => {
            let g = g.ok().map(|g| g.steps.len());
            (p, PlannerUsed::Search, g)
        }
        (None, Ok(g)) => {
            let n = g.steps.len();
            (g, PlannerUsed::Goldberg, Some(n))
        }
        (None, Err(e)) => return Err(take_failure(e)),
    };
    let report = verify_plan(&function, &plan.angles(), &tol)?;
    Ok(PartPlan {
        search_steps: (planner == PlannerUsed::Search).then_some(plan.steps.len()),
        plan,
        function,
        report,
        goldberg_steps,
        planner,
    })
}
