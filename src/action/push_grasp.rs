//! Push-grasps (Goldberg 1993, *Orienting polygonal parts without sensors*, section 5):
//! frictionless parallel jaws close on the part, one jaw touches it first and pushes it
//! flush (the push function), then the other jaw arrives and the jaws squeeze it (the
//! squeeze function from the pose the push left).
//!
//! # The step function
//!
//! The composition `g(ψ) = s(p(ψ))` of the push function `p` and the squeeze function `s`,
//! `ψ` the part-frame normal facing the pushing jaw. It is a monotone step function with
//! the push function's breakpoints (where two neighbouring push steps end in the same
//! squeeze step they merge) and the push function's period (the squeeze function's period
//! divides it: the width has every rotational symmetry of the part, and period π). Each
//! step's result must lie in its own step, as [`StepFunction`] requires; a part for which
//! the squeeze carries a push result out of the merged step (the part pivots off its
//! pushed edge onto a pose no start of that step pushes to) is refused by
//! [`crate::planners::part::plan_part`] as having no push-grasp plan, with the reason
//! (`unrepresentable`): a limit of the representation, not of the mechanics.
//!
//! # The step distance
//!
//! The pushing jaw's guaranteed normal push until the part is flush (the exact COR-locus
//! bound of [`crate::mechanics::align`], for every support distribution) plus the jaw
//! closure once both jaws touch, `w(p(ψ)) − w(g(ψ))` (exact for frictionless jaws, see
//! [`super::distance`]): `D_push + D_squeeze`.
//!
//! A push-grasp step may hold several push steps (their push results squeeze to the same
//! pose), and the push distance grows without bound at each of their breakpoints, not
//! only at the step's own ends. The planners cost a plan's first step at its steps' ends
//! (`start_margin` inside them), trusting the distance to grow from the result towards
//! them; so the distance from a start `ψ` that lies `δ` inside its step is the worst of
//! the push and closure from `ψ` and from the ends, `δ` inside, of every push step between
//! `ψ` and the one holding the result ([`PushGraspModel::guaranteed`]). At the first step
//! this is the worst over every start at least `start_margin` from every unstable
//! equilibrium of the push; at a later step (one known entering orientation) it is an
//! upper bound, larger than the entering start alone needs when the step holds several
//! push steps. This holds when the other jaw arrives after
//! the push is complete, which depends on the gripper's closure rate and opening:
//! [`crate::grasp::plan_closure_limits`] gives the fastest closure for which every step is
//! guaranteed, and `pushplan plan push-grasp --opening W` prints it.
//!
//! What a plan states is this distance over its tolerance set (verification's direct
//! distance, [`crate::verify::ToleranceSet`]): the padded push of
//! [`super::distance::padded_push_step_distance`] and the closure plus
//! [`super::distance::closure_allowance`].
//!
//! # Guarantee
//!
//! The push part is the bound the quasi-static simulator checks (`tests/it/align_sim.rs`,
//! `tests/it/plan_distances.rs`); the closure phase is the squeeze distance; the ordering
//! of the two phases is checked by simulation in `tests/it/grasp_sim.rs`.

use std::f64::consts::PI;

use super::capabilities::{
    DirectDistances, KindMechanics, KindNames, KnifeWords, SimulatedStep, StepInput,
};
use super::distance::{closure_allowance, padded_push_step_distance, width, PushStepDistances};
use super::error::StepSimulationError;
use super::push::PushKind;
use super::robust::{KnifeEdge, PartTolerances};
use super::squeeze::SqueezeKind;
use super::{kind::PlanKind, model::Action, model::ActionModel};
use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::push::{detect_period, push_function};
use crate::mechanics::simulate::{push_step_options, simulate_part};
use crate::mechanics::squeeze::squeeze_function;
use crate::mechanics::squeeze_sim::simulate_squeeze;
use crate::mechanics::step::{Step, StepFunction, StepOutcome};
use crate::tol::Tolerances;

/// The result of `f` for `psi` (any angle), unwrapped next to `psi`; `None` at a
/// breakpoint (within `angle_tol`).
pub(crate) fn unwrapped_result(f: &StepFunction, psi: f64, angle_tol: f64) -> Option<f64> {
    match f.locate(psi, angle_tol) {
        StepOutcome::Inside(i) => {
            let s = &f.steps[i];
            let x = s.from + angle::normalize(psi - s.from);
            Some(psi + (s.result - x))
        }
        StepOutcome::Breakpoint(_) => None,
    }
}

/// The push-grasp function `s(p(ψ))` of `part` (module docs).
pub fn push_grasp_function(part: &Part, tol: &Tolerances) -> StepFunction {
    compose(&push_function(part, tol), &squeeze_function(part, tol), tol)
}

/// The squeeze of a push result `r1`: the squeeze function's result, unwrapped next to
/// `r1`. At a squeeze breakpoint (a knife edge of the squeeze, which the planners refuse)
/// the part stays (`r1`).
fn squeeze_of(squeeze: &StepFunction, r1: f64) -> f64 {
    unwrapped_result(squeeze, r1, 0.0).unwrap_or(r1)
}

fn compose(push: &StepFunction, squeeze: &StepFunction, tol: &Tolerances) -> StepFunction {
    let raw: Vec<Step> = push
        .steps
        .iter()
        .map(|s| Step {
            from: s.from,
            to: s.to,
            result: squeeze_of(squeeze, s.result),
        })
        .collect();
    let n = raw.len();
    if n == 0 {
        return push.clone();
    }
    let same = |a: &Step, b: &Step| angle::diff(a.result, b.result).abs() <= tol.angle;
    // Start at a step whose result differs from the one before it (cyclically).
    let Some(k) = (0..n).find(|&i| !same(&raw[(i + n - 1) % n], &raw[i])) else {
        let first = raw[0];
        return StepFunction {
            steps: vec![Step {
                from: first.from,
                to: first.from + std::f64::consts::TAU,
                result: first.from + angle::normalize(first.result - first.from),
            }],
            period: std::f64::consts::TAU,
        };
    };
    let mut steps: Vec<Step> = Vec::with_capacity(n);
    for j in 0..n {
        let i = (k + j) % n;
        let shift = if i < k { std::f64::consts::TAU } else { 0.0 };
        let s = Step {
            from: raw[i].from + shift,
            to: raw[i].to + shift,
            result: raw[i].result + shift,
        };
        match steps.last_mut() {
            Some(last) if same(last, &s) => last.to = s.to,
            _ => steps.push(s),
        }
    }
    if steps[0].from >= std::f64::consts::TAU {
        for s in &mut steps {
            s.from -= std::f64::consts::TAU;
            s.to -= std::f64::consts::TAU;
            s.result -= std::f64::consts::TAU;
        }
    }
    // A merged step's result, unwrapped into the step when it lies there on the circle.
    for s in &mut steps {
        let r = s.from + angle::normalize(s.result - s.from);
        if r <= s.to + tol.angle {
            s.result = r;
        }
    }
    let period = detect_period(&steps, tol.angle);
    StepFunction { steps, period }
}

/// Why the push-grasp function of `part` cannot be planned on, if it cannot: a push
/// result that the squeeze carries out of the push steps leading to it (a step whose
/// result lies outside it, which the planners' step functions do not allow).
pub(crate) fn unrepresentable(part: &Part, tol: &Tolerances) -> Option<String> {
    let g = push_grasp_function(part, tol);
    let s = g
        .steps
        .iter()
        .find(|s| s.result < s.from - tol.angle || s.result > s.to + tol.angle)?;
    Some(format!(
        "the squeeze after the push carries every start in [{:.3}°, {:.3}°] to the normal \
         {:.3}°, outside that range: a step whose result lies outside it, which pushplan's \
         step functions do not represent (plan pushes, then squeezes, instead)",
        s.from.to_degrees(),
        s.to.to_degrees(),
        angle::normalize(s.result).to_degrees()
    ))
}

/// Push-grasps with frictionless parallel jaws at any world angle.
#[derive(Debug, Clone)]
pub struct PushGraspModel<'p> {
    function: StepFunction,
    push_fn: StepFunction,
    squeeze_fn: StepFunction,
    push: PushStepDistances<'p>,
    part: &'p Part,
    /// `Some((pad, closure allowance))`: the direct distances over the tolerance set `pad`
    /// (verification), the closure's allowance computed once; `None`: the nominal tables
    /// (planning).
    direct: Option<(Padding, f64)>,
    tol: Tolerances,
}

/// The push-grasp model of `part` (see the module docs, `# Guarantee`).
pub fn push_grasp_model<'p>(part: &'p Part, tol: &Tolerances) -> PushGraspModel<'p> {
    let push_fn = push_function(part, tol);
    let squeeze_fn = squeeze_function(part, tol);
    PushGraspModel {
        function: compose(&push_fn, &squeeze_fn, tol),
        push_fn,
        squeeze_fn,
        push: PushStepDistances::new(part, tol),
        part,
        direct: None,
        tol: *tol,
    }
}

/// The two phases of one push-grasp step's distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PushGraspDistance {
    /// The push-stable normal the pushing jaw leaves the part on (unwrapped next to the
    /// start).
    pub pushed: f64,
    /// The guaranteed normal push of the pushing jaw until the part is flush.
    pub push: f64,
    /// The jaw closure once both jaws touch.
    pub closure: f64,
}

impl PushGraspModel<'_> {
    /// The push and the closure of a step from `psi_start` (radians) to `result`
    /// (unwrapped) for that start alone; the push is `+∞` when the step does not reach
    /// `result`.
    ///
    /// # Errors
    ///
    /// A start at an unstable equilibrium of the push ([`MechanicsError`]).
    pub(crate) fn phases(
        &self,
        psi_start: f64,
        result: f64,
    ) -> Result<PushGraspDistance, MechanicsError> {
        let Some(r1) = unwrapped_result(&self.push_fn, psi_start, self.tol.angle) else {
            return Err(unstable(psi_start));
        };
        let push = match &self.direct {
            Some((pad, _)) => padded_push_step_distance(self.part, psi_start, r1, pad, &self.tol)?,
            None => self.push.get(psi_start, r1)?,
        };
        let r2 = squeeze_of(&self.squeeze_fn, r1);
        let reaches = angle::diff(r2, result).abs() <= self.tol.angle;
        let closure = (width(self.part, r1) - width(self.part, r2)).max(0.0);
        Ok(PushGraspDistance {
            pushed: r1,
            push: if reaches { push } else { f64::INFINITY },
            closure: closure + self.direct.map_or(0.0, |(_, allowance)| allowance),
        })
    }

    /// The guaranteed distance of a step from `psi_start` to `result` (module docs, `#
    /// The step distance`): the push and the closure from `psi_start`, and from every
    /// start between it and the push step holding `result` that is at least as far from
    /// every unstable equilibrium of the push as `psi_start` is from the step's ends.
    ///
    /// # Errors
    ///
    /// As `PushGraspModel::phases`.
    pub fn guaranteed(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError> {
        let g = &self.function;
        let StepOutcome::Inside(i) = g.locate(psi_start, self.tol.angle) else {
            return Err(unstable(psi_start));
        };
        let s = g.steps[i];
        let x = s.from + angle::normalize(psi_start - s.from);
        let total = |psi: f64| self.phases(psi, result).map(|d| d.push + d.closure);
        let mut worst = total(x)?;
        if worst.is_infinite() {
            return Ok(worst);
        }
        let delta = (x - s.from).min(s.to - x);
        // The push steps inside the push-grasp step, unwrapped alongside it (its ends are
        // push breakpoints).
        let push = &self.push_fn.steps;
        let n = push.len();
        let Some(mut j) =
            (0..n).find(|&j| angle::diff(push[j].from, s.from).abs() <= self.tol.angle)
        else {
            return Ok(worst);
        };
        let mut subs: Vec<(f64, f64)> = Vec::new();
        let mut at = s.from;
        while at < s.to - self.tol.angle && subs.len() < n {
            let len = push[j].to - push[j].from;
            subs.push((at, at + len));
            at += len;
            j = (j + 1) % n;
        }
        let holds = |v: f64| subs.iter().position(|&(a, b)| v >= a && v <= b);
        let (Some(j), Some(k)) = (holds(x), holds(s.result)) else {
            return Ok(worst);
        };
        for &(a, b) in &subs[j.min(k)..=j.max(k)] {
            for end in [a + delta, b - delta] {
                if end > a && end < b && (end - x).abs() > self.tol.angle {
                    if let Some(r1) = unwrapped_result(&self.push_fn, end, self.tol.angle) {
                        if (end - r1).abs() > self.tol.angle {
                            worst = worst.max(total(end)?);
                        }
                    }
                }
            }
        }
        Ok(worst)
    }
}

fn unstable(psi: f64) -> MechanicsError {
    MechanicsError::InvalidParameter {
        name: "orientation",
        requirement: "not at an unstable equilibrium (a hull vertex pointing straight at the jaw)",
        value: psi,
    }
}

/// The guaranteed distance of a push-grasp step of `part` from `psi_start` to `result`,
/// computed directly (contact walks, no tables): what verification recomputes.
///
/// # Errors
///
/// As `PushGraspModel::phases`.
pub(crate) fn push_grasp_step_distance(
    part: &Part,
    psi_start: f64,
    result: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let mut m = push_grasp_model(part, tol);
    m.direct = Some((*pad, closure_allowance(part, pad)));
    m.guaranteed(psi_start, result)
}

impl ActionModel for PushGraspModel<'_> {
    fn kind(&self) -> PlanKind {
        PlanKind::PushGrasp
    }

    fn function(&self) -> &StepFunction {
        &self.function
    }

    /// The pushing jaw's guaranteed push plus the closure once both jaws touch (module
    /// docs).
    fn step_distance(
        &self,
        _action: &Action,
        psi_start: f64,
        result: f64,
    ) -> Result<f64, MechanicsError> {
        self.guaranteed(psi_start, result)
    }
}

/// The capabilities of push-grasps (`KindMechanics`): a push, then a squeeze from where
/// it left the part, so each capability combines the push's and the squeeze's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PushGraspKind;

impl KindMechanics for PushGraspKind {
    fn names(&self) -> KindNames {
        KindNames {
            name: "push-grasp",
            angle_key: "push_grasp_angle_deg",
            summary: "Push-grasps: one jaw pushes the part flush, then the jaws squeeze",
            distance_meaning:
                "pushing jaw's normal push until flush (exact COR-locus bound) plus the jaw \
                 closure once both jaws touch",
        }
    }

    fn knife_edges(&self, part: &Part, tols: &PartTolerances) -> Vec<KnifeEdge> {
        // A push, then a squeeze from where it left the part: either may meet a knife edge.
        let mut out = PushKind.knife_edges(part, tols);
        out.extend(SqueezeKind.knife_edges(part, tols));
        out
    }

    fn angle_allowance(&self, part: &Part, tols: &PartTolerances) -> f64 {
        // Its breakpoints are the push function's; the push's results meet the squeeze
        // function's breakpoints.
        PushKind
            .angle_allowance(part, tols)
            .max(SqueezeKind.angle_allowance(part, tols))
    }

    fn start_widening(&self, _part: &Part, _tols: &PartTolerances) -> f64 {
        // The push bound takes its first contact's angle from the part's own breakpoint
        // (its lever arm is at least `(R − δ) sin t` there); a push-grasp's closure does
        // not depend on the start.
        0.0
    }

    fn knife_words(&self) -> KnifeWords {
        KnifeWords {
            what: "the CM's foot (push) or the other jaw's contact (squeeze)",
            tolerance: "CM or vertex",
            room_factor: 0.5,
        }
    }

    fn direct_distance(
        &self,
        part: &Part,
        psi: f64,
        result: f64,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        push_grasp_step_distance(part, psi, result, pad, tol)
    }

    fn direct_distances<'p>(
        &'p self,
        part: &'p Part,
        pad: Padding,
        tol: Tolerances,
    ) -> DirectDistances<'p> {
        // The model (functions and tables) once, not for every call.
        let mut m = push_grasp_model(part, &tol);
        m.direct = Some((pad, closure_allowance(part, &pad)));
        Box::new(move |psi, result| m.guaranteed(psi, result))
    }

    fn unrepresentable(&self, part: &Part, tol: &Tolerances) -> Option<String> {
        unrepresentable(part, tol)
    }

    fn refuses_branches(&self) -> Option<&'static str> {
        // Its function composes the push and the squeeze functions: a knife edge of either
        // would branch inside one step, which the arcs of a branching do not describe.
        Some("set-valued outcomes are planned for pushes and squeezes, not for push-grasps")
    }

    fn branch_step_distance(
        &self,
        _part: &Part,
        _psi_start: f64,
        _result: f64,
        _arc_end: Option<f64>,
        _pad: &Padding,
        _tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        Err(MechanicsError::InvalidParameter {
            name: "plan kind",
            requirement: "a push or a squeeze (push-grasps have no branches)",
            value: f64::NAN,
        })
    }

    fn samples_supports(&self) -> bool {
        true
    }

    fn simulate_step(&self, input: &StepInput<'_>) -> Result<SimulatedStep, StepSimulationError> {
        // The pushing jaw pushes the part flush (the quasi-static push), then the jaws
        // squeeze it from there (the width alone).
        let support = input
            .support
            .ok_or(StepSimulationError::NoSupport { kind: "push-grasp" })?;
        let sim = push_step_options(input.push_function, input.psi);
        let pushed = simulate_part(
            input.part.hull(),
            support,
            input.psi,
            PI / 2.0,
            &sim,
            input.tol,
        )
        .map_err(|reason| StepSimulationError::Push { reason })?;
        let after = angle::normalize(input.psi - pushed.rotation);
        match simulate_squeeze(input.part.hull(), after) {
            Some((closure, dpsi)) => Ok(SimulatedStep {
                travel: pushed.advance + closure,
                rotation: pushed.rotation - dpsi,
                trace: None,
            }),
            None => Err(StepSimulationError::NoStableWidth),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    /// For every sampled start, the composed function gives what the push then the squeeze
    /// give one after the other.
    #[test]
    fn the_function_is_the_push_then_the_squeeze() {
        let tol = Tolerances::default();
        for v in [
            vec![(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)],
            vec![(0.0, 0.0), (40.0, 0.0), (30.0, 20.0), (5.0, 18.0)],
            vec![(0.0, 0.0), (30.0, 0.0), (0.0, 40.0)],
        ] {
            let p = part(&v);
            let (push, sq) = (push_function(&p, &tol), squeeze_function(&p, &tol));
            let g = push_grasp_function(&p, &tol);
            g.check_invariants(tol.angle).unwrap();
            for j in 0..720 {
                let psi = j as f64 * std::f64::consts::TAU / 720.0 + 1e-3;
                let (Some(r1), Some(r)) = (push.eval(psi, 1e-6), g.eval(psi, 1e-6)) else {
                    continue;
                };
                let Some(r2) = sq.eval(r1, 1e-6) else {
                    continue;
                };
                assert!(angle::diff(r, r2).abs() < 1e-9, "ψ = {psi}: {r} vs {r2}");
            }
        }
    }

    #[test]
    fn a_step_costs_the_push_and_the_closure() {
        let tol = Tolerances::default();
        let p = crate::testing::rect();
        let m = push_grasp_model(&p, &tol);
        let psi = 270f64.to_radians() + 0.3;
        let d = m.phases(psi, 270f64.to_radians()).unwrap();
        let push = crate::action::distance::push_step_distance(&p, psi, 270f64.to_radians(), &tol)
            .unwrap();
        assert!((d.push - push).abs() < 1e-9);
        // A rectangle flush on a jaw is squeeze-stable: no further closure.
        assert!(d.closure.abs() < 1e-9);
    }
}
