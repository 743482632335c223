//! What a strategy file states about its steps, recomputed from the part alone: each step's
//! margin and guaranteed distance, and the normal facing the last action at the end.
//!
//! The plan is walked class by class as in [`super::verify_plan`] (one open class of initial
//! orientations per step of the function, over a full turn), recording where every class
//! meets every action. No planner code is used, and the distances are the kinds' direct
//! ones (the push contact walk [`push_step_distance`], the squeeze width over the hull
//! [`squeeze_step_distance`]), not the lookup tables the planners cost their steps with.

use std::f64::consts::PI;

use super::error::DistanceError;
use crate::action::kind::PlanKind;
use crate::action::robust::PartTolerances;
use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::{StepFunction, StepOutcome};
use crate::tol::Tolerances;

/// The tolerance set a plan's distances are bounds over: every action's angle within
/// `angle` of the plan's, on its own, and the part within `part` of the drawing.
///
/// - A first step meets every start; it is costed over the starts at least the start
///   margin from every breakpoint *of the part as made*: over the nominal starts at least
///   the margin less `start_widening` from the nominal ones (the breakpoints' movement for
///   a squeeze; none for a push, whose bound measures the start from the part's own
///   breakpoint).
/// - A later step meets the part on the normal the step before left facing it, off by
///   both actions' angle errors and by the turn of that stable edge's normal: within
///   `2·angle + allowance` of the nominal one.
/// - The rest (lever arms, radius, contact switches, the end, the fence's face angle, the
///   widths) is the kind's padding ([`Padding`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceSet {
    /// Each action's angle lies within this (radians) of the plan's, independently.
    pub angle: f64,
    /// The CM and vertex tolerances.
    pub part: PartTolerances,
    /// How far a breakpoint or a stable normal moves within `part` (radians): the kind's
    /// [`PlanKind::angle_allowance`].
    pub allowance: f64,
    /// How far a first step's covered starts widen on the nominal function (radians): the
    /// kind's [`PlanKind::start_widening`].
    pub start_widening: f64,
}

impl ToleranceSet {
    /// The nominal part and exact actions.
    pub const NOMINAL: ToleranceSet = ToleranceSet {
        angle: 0.0,
        part: PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        },
        allowance: 0.0,
        start_widening: 0.0,
    };

    /// The set of a plan of `kind` for `part`: angle tolerance `angle` (radians) and the
    /// part tolerances `part` (`None`: exact).
    pub fn of(kind: PlanKind, part: &Part, angle: f64, tols: Option<PartTolerances>) -> Self {
        let tols = tols.unwrap_or(PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        });
        ToleranceSet {
            angle,
            part: tols,
            allowance: kind.angle_allowance(part, &tols),
            start_widening: kind.start_widening(part, &tols),
        }
    }

    /// The padding of the kind's distances.
    pub fn padding(&self) -> Padding {
        Padding {
            cm: self.part.cm,
            vertex: self.part.vertex,
            angle: self.angle,
        }
    }

    /// How far (radians) a later step's entering normal may be from the nominal one:
    /// `2·angle + allowance`.
    pub fn entry_widening(&self) -> f64 {
        2.0 * self.angle + self.allowance
    }
}

/// One step of a plan, recomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct RecomputedStep {
    /// Smallest distance (radians) from the normal any class meets this step with to a
    /// breakpoint of the function. `None` for the first step (which meets every normal),
    /// and for a later step that no class reaches away from a breakpoint.
    pub margin: Option<f64>,
    /// The worst guaranteed distance over the orientations entering the step (`+∞`:
    /// unbounded), or why one of them could not be computed.
    pub guaranteed_distance: Result<f64, DistanceError>,
}

/// The recomputed steps of a plan and where it leaves the part.
#[derive(Debug, Clone, PartialEq)]
pub struct Recomputed {
    /// One entry per step of the plan.
    pub steps: Vec<RecomputedStep>,
    /// The part-frame normal facing the last action at the end, in `[0, period)`, of the
    /// first class that meets no breakpoint (`None` if every class meets one).
    pub final_normal: Option<f64>,
    /// The fraction of starts the first step's distance covers, a lower bound over the
    /// tolerance set ([`super::start_coverage`]).
    pub start_coverage: f64,
}

impl Recomputed {
    /// The sum of the steps' distances, or the first reason one could not be computed.
    pub fn total_distance(&self) -> Result<f64, DistanceError> {
        self.steps
            .iter()
            .map(|s| s.guaranteed_distance.clone())
            .sum()
    }
}

/// The direct guaranteed distance of a step of `kind` from `psi` to `result`, over the
/// padding `pad`: the kind's own, not the planners' tables. One call, for the replay of
/// branches; [`recompute_steps`] takes the kind's distances for a whole plan at once.
pub(super) fn direct_distance(
    kind: PlanKind,
    part: &Part,
    psi: f64,
    result: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<f64, DistanceError> {
    let d = kind
        .mechanics()
        .direct_distance(part, psi, result, pad, tol);
    d.map_err(|reason| DistanceError { psi, reason })
}

/// The worst of `worst` and the distances from the ends of the normals `[lo − w, hi + w]`
/// entering step `st` (unwrapped next to it), each turning to its result: `+∞` when the
/// widened range reaches a breakpoint (no margin covers it).
pub(super) fn worsen_range(
    worst: &mut Result<f64, DistanceError>,
    distance: impl Fn(f64, f64) -> Result<f64, DistanceError>,
    st: &crate::mechanics::Step,
    (lo, hi): (f64, f64),
    w: f64,
) {
    let (lo, hi) = (lo - w, hi + w);
    if lo <= st.from || hi >= st.to {
        if let Ok(d) = worst {
            *d = f64::INFINITY;
        }
        return;
    }
    for x in [lo, hi] {
        worsen(worst, &distance, x, st.result - x);
    }
}

/// The worst of `worst` and the distance from `psi` (any angle) turning by `rotation`.
pub(super) fn worsen(
    worst: &mut Result<f64, DistanceError>,
    distance: impl Fn(f64, f64) -> Result<f64, DistanceError>,
    psi: f64,
    rotation: f64,
) {
    if let Ok(w) = worst {
        let psi = angle::normalize(psi);
        *worst = distance(psi, psi + rotation).map(|d| w.max(d));
    }
}

/// One unset entry per step of an `n`-step plan, the first with its distance: the worst
/// over every start at least `start_margin` from a breakpoint of `f` (the distance grows
/// from a step's result towards both breakpoints, so the worse of the two covered ends of
/// each step; an end outside the step, or on its result, covers nothing), each end moved
/// `widening` towards its breakpoint (the breakpoints' movement within the part
/// tolerances), at most onto it.
pub(super) fn first_step(
    f: &StepFunction,
    n: usize,
    start_margin: f64,
    widening: f64,
    tol: &Tolerances,
    distance: impl Fn(f64, f64) -> Result<f64, DistanceError>,
) -> Vec<RecomputedStep> {
    let mut steps: Vec<RecomputedStep> = (0..n)
        .map(|_| RecomputedStep {
            margin: None,
            guaranteed_distance: Ok(0.0),
        })
        .collect();
    if let Some(first) = steps.first_mut() {
        for s in &f.steps {
            for (end, out) in [
                (s.from + start_margin, -widening),
                (s.to - start_margin, widening),
            ] {
                if end <= s.from || end >= s.to || (end - s.result).abs() <= tol.angle {
                    continue;
                }
                // Past the breakpoint the part as made may start in the next step; its
                // distance is at most the one from the breakpoint itself (a squeeze's width
                // is largest there; a push does not widen).
                let far = (end + out).clamp(s.from, s.to);
                worsen(
                    &mut first.guaranteed_distance,
                    &distance,
                    far,
                    s.result - far,
                );
            }
        }
    }
    steps
}

/// Recomputes the margins and guaranteed distances of the plan of world action angles
/// `angles` (radians) on `f`, the step function of `kind` for `part`, with the first step
/// costed over the starts at least `start_margin` (radians) from a breakpoint, every
/// distance a bound over the tolerance set `set` ([`ToleranceSet`]).
///
/// - The first step meets every normal: inside step `[from, to)` with result `r` the
///   distance grows from `r` towards both breakpoints, so the worst covered start is at one
///   of the two ends `from + start_margin` and `to − start_margin` (an end that falls
///   outside the step, or on `r`, covers nothing).
/// - A later step is met by each class at one normal `ψ`, strictly inside a step with
///   result `r`: its distance from `ψ` turning by `r − ψ`, and its margin to the nearer
///   breakpoint, worst over the classes (a class that meets a breakpoint is left out from
///   there on; the replay reports it).
pub(crate) fn recompute_steps(
    kind: PlanKind,
    part: &Part,
    f: &StepFunction,
    angles: &[f64],
    start_margin: f64,
    set: &ToleranceSet,
    tol: &Tolerances,
) -> Recomputed {
    let pad = set.padding();
    let direct = kind.mechanics().direct_distances(part, pad, *tol);
    let distance =
        |psi: f64, result: f64| direct(psi, result).map_err(|reason| DistanceError { psi, reason });
    let widening = set.start_widening;
    let mut steps = first_step(f, angles.len(), start_margin, widening, tol, distance);
    let start_coverage = super::covered::start_coverage(f, start_margin, set.allowance);
    let Some(&phi1) = angles.first() else {
        return Recomputed {
            steps,
            final_normal: None,
            start_coverage,
        };
    };
    let mut final_normal = None;
    'class: for s in &f.steps {
        let mut theta = phi1 + PI - s.result;
        let mut normal = s.result;
        for (k, &phi) in angles.iter().enumerate().skip(1) {
            let psi = phi + PI - theta;
            let StepOutcome::Inside(i) = f.locate(psi, tol.angle) else {
                continue 'class;
            };
            let st = f.steps[i];
            let x = st.from + angle::normalize(psi - st.from);
            let margin = (x - st.from).min(st.to - x);
            let step = &mut steps[k];
            step.margin = Some(step.margin.map_or(margin, |m| m.min(margin)));
            let w = set.entry_widening();
            worsen_range(&mut step.guaranteed_distance, distance, &st, (x, x), w);
            normal = st.result;
            theta = phi + PI - (st.result + (psi - x));
        }
        final_normal.get_or_insert(normal.rem_euclid(f.period));
    }
    Recomputed {
        steps,
        final_normal,
        start_coverage,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;

    /// A 60 × 25 rectangle squeezed once: the worst covered start lies 1° from a diagonal
    /// (the breakpoint between the two wide and the two narrow sides), and the jaws close
    /// from the width there to the nearer side's width, by hand from the corners.
    #[test]
    fn first_squeeze_of_a_rectangle_is_costed_one_start_margin_from_a_diagonal() {
        let tol = Tolerances::default();
        let p = rect();
        let f = PlanKind::Squeeze.function(&p, &tol);
        let m = 1f64.to_radians();
        let r = recompute_steps(
            PlanKind::Squeeze,
            &p,
            &f,
            &[0.0],
            m,
            &ToleranceSet::NOMINAL,
            &tol,
        );
        let diag = 25f64.atan2(60.0);
        // Width along ψ of the rectangle: 60 |cos ψ| + 25 |sin ψ|.
        let w = |psi: f64| 60.0 * psi.cos().abs() + 25.0 * psi.sin().abs();
        // Past the diagonal towards the 25-wide normal (π/2) the width falls to 25; before
        // it, towards 0, to 60. The first is the larger closure.
        let want = (w(diag + m) - 25.0).max(w(diag - m) - 60.0);
        let got = r.steps[0].guaranteed_distance.clone().unwrap();
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        assert_eq!(r.steps[0].margin, None);
    }

    /// Two squeezes 45° apart: every class meets the second squeeze 45° from a stable
    /// normal, and the margin is the distance of that normal to the nearer diagonal.
    #[test]
    fn second_squeeze_margin_is_measured_to_the_nearer_breakpoint() {
        let tol = Tolerances::default();
        let p = rect();
        let f = PlanKind::Squeeze.function(&p, &tol);
        let r = recompute_steps(
            PlanKind::Squeeze,
            &p,
            &f,
            &[0.0, PI / 4.0],
            0.0,
            &ToleranceSet::NOMINAL,
            &tol,
        );
        let diag = 25f64.atan2(60.0);
        // Normals 0 and π/2 turned by 45°: 45° is (45° − 22.6°) from the diagonal at 22.6°,
        // 135° is (157.4° − 135°) from the next diagonal: the same 22.38°.
        let want = PI / 4.0 - diag;
        let got = r.steps[1].margin.unwrap();
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        assert!(r.final_normal.is_some());
    }
}
