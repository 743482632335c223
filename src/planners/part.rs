//! Planning a real [`Part`]: its kind's action model ([`crate::action`]: the step function
//! and the guaranteed step distances), the search cross-checked with Goldberg's algorithm,
//! and an exact replay with [`crate::verify::verify_plan`].
//!
//! [`plan_part`] runs the graph search ([`super::dispatch::plan`]) and Goldberg's interval algorithm
//! ([`super::goldberg::plan_goldberg`]) on the same function and reports both lengths (they must be
//! equal, both being optimal); when the search stops at its state limit, Goldberg's plan is
//! used instead. The plan is then replayed; callers must check
//! [`PartPlan::report`]`.is_verified()` before writing it anywhere.

use crate::action::branches::Branching;
use crate::action::robust::{KnifeEdge, PartTolerances};
use crate::action::symmetric::SymmetrizedModel;
use crate::action::{kind::PlanKind, model::ActionModel};
use crate::geometry::polygon::Part;
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::plan::{Plan, StrategyFile};
use crate::planners::branching::plan_branching;
use crate::planners::goldberg::plan_goldberg_with;
use crate::planners::{costs::StepCosts, dispatch::plan_with, options::PlanOptions};
use crate::verify::{
    reached_orientations, recompute_steps, verify_branching, verify_plan, verify_plan_modulo,
    Recomputed, ToleranceSet, VerifyReport,
};

/// Which planner produced [`PartPlan::plan`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerUsed {
    /// The graph search (fewest actions, then least total distance).
    Search,
    /// Goldberg's interval algorithm (the search hit its state limit).
    Goldberg,
    /// The search over set-valued outcomes of a part with knife edges
    /// ([`crate::planners::branching`]; Goldberg's algorithm does not apply).
    Branching,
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
/// - [`PlanError::Unorientable`] with the reason when no plan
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
pub fn plan_part(part: &Part, kind: PlanKind, opts: &PlanOptions) -> Result<PartPlan, PlanError> {
    let tols = opts
        .part_tolerances
        .unwrap_or_else(|| PartTolerances::default_for(part));
    let knives = kind.knife_edges(part, &tols);
    if nearly_round(part, &knives) {
        return Err(PlanError::Unorientable {
            reason: knife_reason(part, kind, &tols, &knives),
        });
    }
    if let Some(reason) = kind.mechanics().unrepresentable(part, &opts.tolerances) {
        return Err(PlanError::Unorientable { reason });
    }
    // Every breakpoint and stable normal may move by the allowance on a part within the
    // tolerances: the steps keep it on top of the fence or jaw angle tolerance.
    let allowance = kind.angle_allowance(part, &tols);
    if opts.angle_tolerance + allowance >= 0.25 * std::f64::consts::PI {
        return Err(PlanError::Unorientable {
            reason: format!(
                "within the CM tolerance {:.4} {u} and the vertex tolerance {:.4} {u} the \
                 {} function's breakpoints may move by {:.3}°: no step can keep a margin to them",
                tols.cm,
                tols.vertex,
                kind.name(),
                allowance.to_degrees(),
                u = part.units()
            ),
        });
    }
    if !knives.is_empty() {
        return plan_branches(part, kind, opts, &tols, &knives, allowance);
    }
    let model = kind.model(part, &opts.tolerances);
    let set = ToleranceSet::of(kind, part, opts.angle_tolerance, Some(tols));
    let mut pp = match plan_with_allowance(model.as_ref(), opts, allowance) {
        Ok(mut pp) => {
            // The planners cost steps on the nominal part; the plan states bounds over the
            // whole tolerance set.
            let re = recompute_steps(
                kind,
                part,
                &pp.function,
                &pp.plan.angles(),
                pp.plan.start_margin,
                &set,
                &opts.tolerances,
            );
            state_bounds(&mut pp, &re, part)?;
            pp
        }
        Err(PlanError::Unorientable { reason }) => {
            match plan_near_symmetric(part, model.as_ref(), opts, allowance, &set)? {
                Some(pp) => pp,
                None => return Err(PlanError::Unorientable { reason }),
            }
        }
        Err(e) => return Err(e),
    };
    pp.plan.part_tolerances = Some(tols);
    Ok(pp)
}

/// Sets the plan's step distances to the recomputed bounds over its tolerance set,
/// refusing a plan with a step no finite distance guarantees on every part within it.
fn state_bounds(pp: &mut PartPlan, re: &Recomputed, part: &Part) -> Result<(), PlanError> {
    for (k, (step, r)) in pp.plan.steps.iter_mut().zip(&re.steps).enumerate() {
        let d = r
            .guaranteed_distance
            .clone()
            .map_err(|e| PlanError::Unorientable {
                reason: e.to_string(),
            })?;
        if !d.is_finite() {
            return Err(PlanError::Unorientable {
                reason: format!(
                    "step {} of the {} plan has no finite guaranteed distance over the \
                     tolerance set (a lever arm within the CM and vertex tolerances of zero, \
                     or an entering orientation that may reach a breakpoint); part {}",
                    k + 1,
                    pp.plan.kind.name(),
                    part.name()
                ),
            });
        }
        step.guaranteed_distance = d;
    }
    pp.plan.start_coverage = re.start_coverage;
    Ok(())
}

/// A plan modulo the larger symmetry the part has to within the tolerances, when its own
/// function has none that a plan can keep (see [`crate::action::symmetric`]): planned on
/// the symmetrized function with every margin above the difference it ignores too, and
/// replayed on the part's own function modulo the smaller period. `None` when the part is
/// not symmetric to within the angle tolerance plus the breakpoints' movement, when a
/// unique orientation modulo a full turn is asked for, or when no plan exists on the
/// symmetrized function either.
fn plan_near_symmetric(
    part: &Part,
    model: &dyn ActionModel,
    opts: &PlanOptions,
    allowance: f64,
    set: &ToleranceSet,
) -> Result<Option<PartPlan>, PlanError> {
    let own = model.function();
    let slack = opts.angle_tolerance + allowance;
    let Some((symmetrized, off)) = own.near_symmetry(slack) else {
        return Ok(None);
    };
    if opts.unique_modulo_full_turn || off <= opts.tolerances.angle {
        return Ok(None);
    }
    let period = symmetrized.period;
    let sym = SymmetrizedModel::new(model, symmetrized, opts.tolerances.angle);
    let mut pp = match plan_with_allowance(&sym, opts, allowance + off) {
        Ok(pp) => pp,
        Err(PlanError::Unorientable { .. }) => return Ok(None),
        Err(e) => return Err(e),
    };
    // The replay that counts: on the part's own function, modulo the smaller period.
    let angles = pp.plan.angles();
    pp.report = verify_plan_modulo(own, &angles, &opts.tolerances, period, off)?;
    // The steps' margins and distances on the part itself (the direct distances, from its
    // own breakpoints), not on the symmetrized function.
    let re = recompute_steps(
        model.kind(),
        part,
        own,
        &angles,
        pp.plan.start_margin,
        set,
        &opts.tolerances,
    );
    for (step, r) in pp.plan.steps.iter_mut().zip(&re.steps) {
        step.margin = r.margin;
    }
    state_bounds(&mut pp, &re, part)?;
    // Where the part itself ends: the replay on its own function, one orientation per
    // copy (they agree modulo the smaller period only to within `off`).
    if let Some(normal) = re.final_normal {
        pp.plan.final_orientations = reached_orientations(own, &angles, &opts.tolerances)?;
        pp.plan.final_normal = normal.rem_euclid(period);
    }
    pp.plan.symmetry_slack = Some(off);
    Ok(Some(pp))
}

/// Why no `kind` plan orients `part` whatever the options, when most of its hull edges are
/// knife edges within `tols` (a nearly round part, a fine tessellation of a circle);
/// `None` otherwise. [`plan_part`] refuses such a part before anything else, with this
/// reason.
///
/// # Examples
///
/// ```
/// use pushplan::{action::robust::PartTolerances, geometry::Part, plan::PlanKind};
/// use pushplan::{planners::part::nearly_round_reason, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// // A regular 4000-gon of radius 50: every well is 15 nm deep.
/// let at = |i: usize| std::f64::consts::TAU * i as f64 / 4000.0;
/// let v = (0..4000).map(|i| 50.0 * Vec2::new(at(i).cos(), at(i).sin())).collect();
/// let p = Part::new("c", "mm", v, None, &tol).unwrap();
/// let why = nearly_round_reason(&p, PlanKind::Push, &PartTolerances::default_for(&p));
/// assert!(why.unwrap().contains("nearly round"));
/// let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
/// let r = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// assert!(nearly_round_reason(&r, PlanKind::Push, &PartTolerances::default_for(&r)).is_none());
/// ```
pub fn nearly_round_reason(part: &Part, kind: PlanKind, tols: &PartTolerances) -> Option<String> {
    let knives = kind.knife_edges(part, tols);
    nearly_round(part, &knives).then(|| knife_reason(part, kind, tols, &knives))
}

/// Whether most hull edges are knife edges: a nearly round part (a fine tessellation of a
/// circle), which no plan orients.
fn nearly_round(part: &Part, knives: &[KnifeEdge]) -> bool {
    knives.len() > 3 && 2 * knives.len() > part.hull().len()
}

/// [`plan_part`] for a part with knife edges: every branch planned
/// ([`crate::planners::branching`]) and replayed ([`crate::verify::verify_branching`]).
fn plan_branches(
    part: &Part,
    kind: PlanKind,
    opts: &PlanOptions,
    tols: &PartTolerances,
    knives: &[KnifeEdge],
    allowance: f64,
) -> Result<PartPlan, PlanError> {
    let refuse = |why: String| -> PlanError {
        PlanError::Unorientable {
            reason: format!("{}; {why}", knife_reason(part, kind, tols, knives)),
        }
    };
    let branching = Branching::new(part, kind, tols, &opts.tolerances)
        .map_err(|e| refuse(e.to_string()))?
        .expect("a part with knife edges has branches");
    let model = branching.model(part, &opts.tolerances);
    let robust = PlanOptions {
        angle_tolerance: 2.0 * opts.angle_tolerance + allowance,
        ..opts.clone()
    };
    let mut plan = match plan_branching(&branching, &model, &robust) {
        Ok(p) => p,
        Err(PlanError::Unorientable { reason }) => {
            return Err(refuse(branch_tolerance_reason(
                &branching, &model, opts, allowance, reason,
            )))
        }
        Err(e) => return Err(e),
    };
    let set = ToleranceSet::of(kind, part, opts.angle_tolerance, Some(*tols));
    let (report, re) = verify_branching(
        &branching,
        part,
        &plan.angles(),
        plan.start_margin,
        &set,
        &opts.tolerances,
    )?;
    plan.angle_tolerance = opts.angle_tolerance;
    plan.part_tolerances = Some(*tols);
    let mut pp = PartPlan {
        search_steps: Some(plan.steps.len()),
        plan,
        function: branching.function.clone(),
        report,
        goldberg_steps: None,
        planner: PlannerUsed::Branching,
    };
    state_bounds(&mut pp, &re, part)?;
    Ok(pp)
}

/// Why a part with knife edges is refused, in words (see [`crate::action::robust`]).
fn knife_reason(
    part: &Part,
    kind: PlanKind,
    tols: &PartTolerances,
    knives: &[KnifeEdge],
) -> String {
    let u = part.units();
    let n = part.hull().len();
    let exact = part.length_tolerance(&crate::tol::Tolerances::default());
    let describe = |k: &KnifeEdge| {
        let words = kind.mechanics().knife_words();
        let (what, tolerance, room) = (words.what, words.tolerance, words.room_factor * k.room);
        let at = if k.offset.abs() <= exact {
            format!(
                "{what} lies exactly at its end (a neutral equilibrium: the part may balance \
                 there or go on)"
            )
        } else if k.room == 0.0 {
            format!(
                "{what} lies {:.2e} {u} inside its end, a well too shallow to count",
                k.offset
            )
        } else {
            format!(
                "{what} lies {:.4} {u} {} its end; a {tolerance} tolerance below {room:.4} \
                 {u} would settle it",
                k.offset.abs(),
                if k.offset > 0.0 { "inside" } else { "outside" }
            )
        };
        format!(
            "hull edge {} (normal {:.3}°): {at}",
            k.hull_edge,
            k.normal.to_degrees()
        )
    };
    let head = format!(
        "the part may stop on an edge or go on past it, within the CM tolerance {:.4} {u} and \
         the vertex tolerance {:.4} {u}",
        tols.cm, tols.vertex
    );
    if knives.len() > 3 && 2 * knives.len() > n {
        // Most edges: a nearly round part (a fine tessellation of a circle).
        let flattest = knives
            .iter()
            .map(|k| {
                let h = part.hull()[k.hull_edge]
                    .dot(&crate::math::Vec2::new(k.normal.cos(), k.normal.sin()));
                (h.hypot(k.offset.max(0.0)) - h).max(0.0)
            })
            .fold(0.0f64, f64::max);
        format!(
            "the part is nearly round for a {}: {} of its {n} hull edges are knife edges \
             (its deepest well is {:.2e} {u}, {:.1e} of its radius); {head}; first: {}",
            kind.name(),
            knives.len(),
            flattest,
            flattest / part.radius(),
            describe(&knives[0])
        )
    } else {
        format!(
            "{head}: {}",
            knives.iter().map(describe).collect::<Vec<_>>().join("; ")
        )
    }
}

/// Plans the kind `model` (see the module docs) and replays the plan: [`plan_part`] for a
/// model built by the caller.
///
/// # Errors
///
/// As [`plan_part`].
pub fn plan_model(model: &dyn ActionModel, opts: &PlanOptions) -> Result<PartPlan, PlanError> {
    plan_with_allowance(model, opts, 0.0)
}

/// [`plan_model`] with every step's margin kept above twice the angle tolerance (each
/// action may err on its own, so the normal entering a step may be off by both errors)
/// plus `allowance` (radians: how far the breakpoints may move on a part within its
/// tolerances); the plan states the angle tolerance alone.
fn plan_with_allowance(
    model: &dyn ActionModel,
    opts: &PlanOptions,
    allowance: f64,
) -> Result<PartPlan, PlanError> {
    // One set of kept step distances for both planners (Goldberg's algorithm repeats many
    // of the search's steps).
    let costs = StepCosts::new(model);
    let stated = opts.angle_tolerance;
    let robust = PlanOptions {
        angle_tolerance: 2.0 * opts.angle_tolerance + allowance,
        ..opts.clone()
    };
    let opts = &robust;
    let searched = match plan_with(model, &costs, opts) {
        Ok(p) => Some(p),
        Err(PlanError::SearchLimit { .. }) => None,
        Err(PlanError::Unorientable { reason }) => {
            return Err(tolerance_reason(model, &costs, opts, allowance, reason))
        }
        Err(e) => return Err(e),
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
        (None, Err(e)) => return Err(e),
    };
    let function = model.function().clone();
    let report = verify_plan(&function, &plan.angles(), &opts.tolerances)?;
    let mut plan = plan;
    plan.angle_tolerance = stated;
    Ok(PartPlan {
        search_steps: (planner == PlannerUsed::Search).then_some(plan.steps.len()),
        plan,
        function,
        report,
        goldberg_steps,
        planner,
    })
}

/// Why no plan orients every branch, saying when the fence or jaw angle tolerance is what
/// prevents it and the largest one any plan keeps (as [`tolerance_reason`]).
fn branch_tolerance_reason(
    branching: &Branching,
    model: &dyn ActionModel,
    opts: &PlanOptions,
    allowance: f64,
    reason: String,
) -> String {
    let exists = |tolerance: f64| {
        let o = PlanOptions {
            angle_tolerance: 2.0 * tolerance + allowance,
            ..opts.clone()
        };
        !matches!(
            plan_branching(branching, model, &o),
            Err(PlanError::Unorientable { .. })
        )
    };
    if opts.angle_tolerance <= opts.tolerances.angle || !exists(0.0) {
        return reason;
    }
    let lo = largest_with(0.0, opts.angle_tolerance, exists);
    format!(
        "no plan that orients every branch holds for action angles each within {:.3}° (every \
         step farther than twice that, plus the breakpoints' movement, from a breakpoint); \
         the largest angle tolerance any such plan keeps is {:.4}°",
        opts.angle_tolerance.to_degrees(),
        lo.to_degrees()
    )
}

/// Bisection steps of [`tolerance_reason`]: the largest workable angle tolerance is found
/// to `2⁻²⁰` of the requested one (under a millionth of a degree for 0.5°).
const TOLERANCE_BISECTIONS: usize = 20;

/// The largest tolerance in `[from, to]` for which `exists` (true at `from`, and for every
/// tolerance below one where it is true), to [`TOLERANCE_BISECTIONS`] halvings.
fn largest_with(from: f64, to: f64, exists: impl Fn(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (from, to);
    for _ in 0..TOLERANCE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if exists(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The reason a plan does not exist, saying when the angle tolerance is what prevents it,
/// and the largest tolerance for which a plan exists (found by bisection: a plan for a
/// tolerance is a plan for every smaller one).
fn tolerance_reason(
    model: &dyn ActionModel,
    costs: &StepCosts,
    opts: &PlanOptions,
    allowance: f64,
    reason: String,
) -> PlanError {
    // `opts.angle_tolerance` is the margin kept, twice the tolerance plus the allowance;
    // the figures stated are the fence or jaw tolerance alone.
    let exists = |tolerance: f64| {
        let o = PlanOptions {
            angle_tolerance: 2.0 * tolerance + allowance,
            ..opts.clone()
        };
        !matches!(
            plan_with(model, costs, &o),
            Err(PlanError::Unorientable { .. })
        )
    };
    let requested = 0.5 * (opts.angle_tolerance - allowance);
    let largest = |from: f64, to: f64| largest_with(from, to, exists);
    if requested <= opts.tolerances.angle || !exists(0.0) {
        if allowance <= 0.0 || !exists(-0.5 * allowance) {
            return PlanError::Unorientable { reason };
        }
        // The part tolerances alone leave no room: the largest margin any plan keeps is
        // less than what they move the breakpoints by.
        let margin = allowance + 2.0 * largest(-0.5 * allowance, 0.0);
        return PlanError::Unorientable {
            reason: format!(
                "no {} plan holds on every part within the CM and vertex tolerances: they \
                 move the breakpoints by up to {:.4}°, and the largest margin any plan keeps \
                 is {:.4}° (part tolerances about {:.1} times smaller would leave room for \
                 exact fence angles)",
                model.kind().name(),
                allowance.to_degrees(),
                margin.to_degrees(),
                allowance / margin.max(f64::MIN_POSITIVE)
            ),
        };
    }
    let lo = largest(0.0, requested);
    PlanError::Unorientable {
        reason: format!(
            "no {} plan holds for action angles each within {:.3}° (every step farther than \
             twice that, plus the breakpoints' movement, from a breakpoint); the largest \
             angle tolerance any plan keeps is {:.4}° (plans exist below it: set the fences \
             or jaws that precisely, or accept a smaller tolerance)",
            model.kind().name(),
            requested.to_degrees(),
            lo.to_degrees()
        ),
    }
}
