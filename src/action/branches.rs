//! Set-valued outcomes at knife edges: the part may stop on an edge or go on past it.
//!
//! A *knife edge* ([`PlanKind::knife_edges`](crate::action::PlanKind::knife_edges)) is a hull edge whose stability can flip
//! within the part tolerances: a CM whose foot on the edge lies within the CM tolerance of
//! the edge's end (a CM exactly over a hull vertex is a neutral equilibrium), a squeeze
//! whose jaws' contacts barely overlap, or a well too shallow to count. Planning as if the
//! edge were stable, or as if it were not, holds for one side only. Instead, a push (or
//! squeeze) whose part turns onto a knife edge has a *set* of outcomes:
//!
//! - the part stops with the edge flush, or
//! - it goes on turning the same way, past the edge, towards the next edge that is surely
//!   stable (through any further knife edges turned onto the same way).
//!
//! Past a neutral edge the part starts turning with no torque (or a vanishing one), so no
//! finite travel guarantees it has left the edge: after the step it may rest anywhere on the
//! *arc* of normals from the knife edge to that next stable one. The next step must then
//! take the whole arc into one capture interval, away from every breakpoint, which it does
//! in bounded travel (every orientation of the arc is then farther than the step's margin
//! from an unstable equilibrium).
//!
//! # The function with branches
//!
//! [`Branching::new`] starts from the kind's step function (where a knife edge may be a
//! stable normal or merged away) and makes every knife edge a stable normal:
//!
//! - a knife edge that is a result of the function keeps its step, which now has an arc
//!   outcome: it goes on through its *narrow side* (the breakpoint next to it, where the well
//!   vanishes as the edge loses its stability) into the neighbouring step, and on to that
//!   step's result;
//! - a knife edge inside a step (no well there on the nominal part) splits the step: the
//!   orientations that turn onto the edge on their way to the step's result may stop on it
//!   (a new step whose result is the edge, arc outcome up to the step's result), the others
//!   still reach the result. The new breakpoint is put just past the edge
//!   ([`SPLIT_OFFSET`] angle tolerances); every later action keeps its margin from it, on
//!   top of the breakpoints' movement within the tolerances.
//!
//! Every other step's outcome is its result, as before. [`Branching::model`] costs the steps:
//! a push onto a knife edge by the travel until the edge faces the fence (the part has then
//! reached the edge or gone past it: [`crate::mechanics::align::exact_advance_until`]); a
//! squeeze onto one by the closure to the arc's far end (the jaws close until the part is
//! stalled, on the edge or past it, and the width falls all along the turn; the simulated
//! evidence of `crate::evidence` caught an earlier version that stopped at the edge); any
//! other step by the kind's own distance.
//!
//! The planners ([`crate::planners::branching`]) search over sets of outcomes (points and
//! arcs); verification ([`crate::verify::verify_branching`]) replays every branch.

use std::f64::consts::TAU;

use super::error::BranchingError;
use super::robust::PartTolerances;
use super::{kind::PlanKind, model::Action, model::ActionModel};
use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::align::Padding;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::{Step, StepFunction};
use crate::tol::Tolerances;

/// How far past a knife edge (in angle tolerances, [`Tolerances::angle`]) the breakpoint
/// that splits a step at it is put (see the module docs).
pub const SPLIT_OFFSET: f64 = 64.0;

/// A kind's step function with every knife edge made stable, and the set of outcomes of
/// every step (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Branching {
    /// The kind.
    pub kind: PlanKind,
    /// The step function with every knife edge a stable normal.
    pub function: StepFunction,
    /// One entry per step of [`Branching::function`]: `None` when the part surely stops on
    /// the step's result; `Some((lo, hi))` when the result is a knife edge, the arc of
    /// part-frame normals (radians, unwrapped next to the result, `lo ≤ result ≤ hi`) the
    /// part may rest on after the step.
    pub arcs: Vec<Option<(f64, f64)>>,
    /// The knife edges' normals, in `[0, 2π)`, increasing (every copy over a full turn).
    pub knife_normals: Vec<f64>,
    /// The numerical angle tolerance the function was built with.
    pub angle_tol: f64,
}

impl Branching {
    /// The function with branches of `kind` for `part` within `tols` (see the module docs),
    /// or `None` when the part has no knife edge for `kind`.
    ///
    /// # Errors
    ///
    /// [`BranchingError`], when the knife edges cannot be told apart from each other or from
    /// the breakpoints (two within [`SPLIT_OFFSET`] angle tolerances), or when every edge a
    /// part may turn onto is a knife edge.
    pub fn new(
        part: &Part,
        kind: PlanKind,
        tols: &PartTolerances,
        tol: &Tolerances,
    ) -> Result<Option<Self>, BranchingError> {
        let knives = kind.knife_edges(part, tols);
        if knives.is_empty() {
            return Ok(None);
        }
        if let Some(why) = kind.mechanics().refuses_branches() {
            return Err(BranchingError::Refused { why });
        }
        let f = kind.function(part, tol);
        let eps = SPLIT_OFFSET * tol.angle;
        let p = f.period;
        let k = (TAU / p).round() as usize;
        // Every copy of every knife normal over a turn (the function repeats each period).
        let mut normals: Vec<f64> = Vec::new();
        for kn in &knives {
            for j in 0..k {
                let n = angle::normalize(kn.normal + j as f64 * p);
                if !normals.iter().any(|&m| angle::diff(m, n).abs() <= eps) {
                    normals.push(n);
                }
            }
        }
        normals.sort_by(f64::total_cmp);
        // Steps as (from, to, result, knife, continues upwards).
        let mut steps: Vec<(Step, bool, bool)> =
            f.steps.iter().map(|&s| (s, false, false)).collect();
        for &n in &normals {
            let at = steps
                .iter()
                .position(|(s, _, _)| {
                    let x = s.from + (n - s.from).rem_euclid(TAU);
                    x < s.to
                })
                .ok_or(BranchingError::OutsideSteps { normal: n })?;
            let (s, knife, _) = steps[at];
            let x = s.from + (n - s.from).rem_euclid(TAU);
            if x - s.from <= eps || s.to - x <= eps {
                return Err(BranchingError::OnBreakpoint {
                    normal: n,
                    kind: kind.name(),
                });
            }
            if (x - s.result).abs() <= eps {
                if knife {
                    continue;
                }
                // A stable normal of the function: it goes on through its narrow side.
                let up = s.to - s.result < s.result - s.from;
                steps[at] = (s, true, up);
            } else if knife {
                return Err(BranchingError::SharedCapture {
                    first: s.result.rem_euclid(TAU),
                    second: n,
                });
            } else if x < s.result {
                // Turning up onto the edge on the way to the result: may stop on it.
                let lower = Step {
                    from: s.from,
                    to: x + eps,
                    result: x,
                };
                let upper = Step {
                    from: x + eps,
                    to: s.to,
                    result: s.result,
                };
                if upper.to - upper.result <= eps && upper.result - upper.from <= eps {
                    return Err(BranchingError::NearStable { normal: n });
                }
                steps.splice(at..=at, [(lower, true, true), (upper, false, false)]);
            } else {
                let lower = Step {
                    from: s.from,
                    to: x - eps,
                    result: s.result,
                };
                let upper = Step {
                    from: x - eps,
                    to: s.to,
                    result: x,
                };
                steps.splice(at..=at, [(lower, false, false), (upper, true, false)]);
            }
        }
        let n = steps.len();
        let mut arcs = Vec::with_capacity(n);
        for i in 0..n {
            let (s, knife, up) = steps[i];
            if !knife {
                arcs.push(None);
                continue;
            }
            // Walk through the narrow side to the next step, on through knife steps going
            // the same way, to a surely stable result.
            let mut j = i;
            let mut shift = 0.0;
            let mut end = s.result;
            for walked in 0.. {
                if walked >= n {
                    return Err(BranchingError::OnlyKnives {
                        kind: kind.name(),
                        normal: s.result,
                    });
                }
                if up {
                    j += 1;
                    if j == n {
                        j = 0;
                        shift += TAU;
                    }
                } else if j == 0 {
                    j = n - 1;
                    shift -= TAU;
                } else {
                    j -= 1;
                }
                let (t, t_knife, t_up) = steps[j];
                end = t.result + shift;
                if !t_knife || t_up != up {
                    break;
                }
            }
            arcs.push(Some((s.result.min(end), s.result.max(end))));
        }
        let function = StepFunction {
            steps: steps.iter().map(|&(s, _, _)| s).collect(),
            period: p,
        };
        function
            .check_invariants(tol.angle)
            .map_err(|reason| BranchingError::Invariants {
                kind: kind.name(),
                reason,
            })?;
        Ok(Some(Self {
            kind,
            function,
            arcs,
            knife_normals: normals,
            angle_tol: tol.angle,
        }))
    }

    /// Whether `normal` (radians, any unwrapping) is a knife edge's.
    pub(crate) fn is_knife_normal(&self, normal: f64) -> bool {
        let eps = SPLIT_OFFSET * self.angle_tol;
        self.knife_normals
            .iter()
            .any(|&n| angle::diff(n, normal).abs() <= eps)
    }

    /// The action model planning on [`Branching::function`] (see the module docs).
    pub fn model<'a>(&'a self, part: &'a Part, tol: &Tolerances) -> BranchModel<'a> {
        BranchModel {
            branching: self,
            part,
            tol: *tol,
            inner: self.kind.model(part, tol),
        }
    }

    /// The far end of the arc outcome of the knife edge with normal `result` (radians,
    /// unwrapped next to it): the surely stable normal the part may go on to.
    pub(crate) fn arc_end(&self, result: f64) -> Option<f64> {
        let eps = SPLIT_OFFSET * self.angle_tol;
        self.function
            .steps
            .iter()
            .zip(&self.arcs)
            .find_map(|(s, a)| match a {
                Some((lo, hi)) if angle::diff(s.result, result).abs() <= eps => {
                    let far = if (s.result - lo).abs() <= eps {
                        *hi
                    } else {
                        *lo
                    };
                    Some(result + (far - s.result))
                }
                _ => None,
            })
    }

    /// The guaranteed travel of a step from `psi_start` onto the knife edge with normal
    /// `result` (see the module docs), `+∞` when the part does not turn onto it:
    ///
    /// - a push: the fence's travel until the edge faces it (the part has then reached the
    ///   edge or gone past it; past a neutral edge no finite travel guarantees more);
    /// - a squeeze: the jaws close until the part is stalled, on the edge or on the surely
    ///   stable edge past it, so the closure to the narrower of the two: the arc's far end
    ///   (the width falls all along the turn).
    ///
    /// # Errors
    ///
    /// As [`crate::mechanics::align::exact_advance_until`]. `pad` is the tolerance set
    /// (see [`crate::action::capabilities`]'s `direct_distance`; [`Padding::NONE`] when
    /// planning).
    pub(crate) fn knife_step_distance(
        &self,
        part: &Part,
        psi_start: f64,
        result: f64,
        pad: &Padding,
        tol: &Tolerances,
    ) -> Result<f64, MechanicsError> {
        self.kind.mechanics().branch_step_distance(
            part,
            psi_start,
            result,
            self.arc_end(result),
            pad,
            tol,
        )
    }
}

/// The action model of a [`Branching`] (see the module docs).
pub struct BranchModel<'a> {
    branching: &'a Branching,
    part: &'a Part,
    tol: Tolerances,
    /// The kind's own model, for the steps onto surely stable edges.
    inner: Box<dyn ActionModel + 'a>,
}

impl BranchModel<'_> {
    /// The function with branches.
    pub fn branching(&self) -> &Branching {
        self.branching
    }
}

impl ActionModel for BranchModel<'_> {
    fn kind(&self) -> PlanKind {
        self.branching.kind
    }

    fn function(&self) -> &StepFunction {
        &self.branching.function
    }

    fn step_distance(
        &self,
        action: &Action,
        psi_start: f64,
        result: f64,
    ) -> Result<f64, MechanicsError> {
        if self.branching.is_knife_normal(result) {
            return self.branching.knife_step_distance(
                self.part,
                psi_start,
                result,
                &Padding::NONE,
                &self.tol,
            );
        }
        self.inner.step_distance(action, psi_start, result)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    fn part(v: &[(f64, f64)], cm: Option<(f64, f64)>) -> Part {
        let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        Part::new(
            "p",
            "mm",
            v,
            cm.map(|(x, y)| Vec2::new(x, y)),
            &Tolerances::default(),
        )
        .unwrap()
    }

    const RECT: [(f64, f64); 4] = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];

    #[test]
    fn no_knife_edge_no_branching() {
        let p = part(&RECT, None);
        let t = PartTolerances::default_for(&p);
        for kind in PlanKind::ALL {
            assert_eq!(
                Branching::new(&p, kind, &t, &Tolerances::default()),
                Ok(None)
            );
        }
    }

    /// The CM a micron inside the end x = 60 of the bottom edge (normal 270°): the edge's
    /// well is merged away on the nominal part, and the function with branches has it back
    /// as a stable normal whose arc reaches the next surely stable normal, the right side
    /// (0°), turning up through the edge's end vertex direction.
    #[test]
    fn a_shallow_edge_becomes_a_branch_towards_the_next_stable_edge() {
        let p = part(&RECT, Some((59.999, 12.5)));
        let tol = Tolerances::default();
        let b = Branching::new(&p, PlanKind::Push, &PartTolerances::default_for(&p), &tol)
            .unwrap()
            .unwrap();
        let down = 1.5 * std::f64::consts::PI;
        assert!(b.is_knife_normal(down));
        let i = b
            .function
            .steps
            .iter()
            .position(|s| angle::diff(s.result, down).abs() < 1e-9)
            .expect("the edge is a stable normal of the function with branches");
        let (lo, hi) = b.arcs[i].expect("an arc outcome");
        assert!((lo - b.function.steps[i].result).abs() < 1e-12);
        // The right side's normal, 0° ≡ 360°, unwrapped above 270°.
        assert!((hi - TAU).abs() < 1e-9, "{}", hi.to_degrees());
        // The top edge (90°) is the other knife edge, its foot as near the end (60, 25):
        // it goes on down to the right side. Every other step's outcome is its result.
        let up = 0.5 * std::f64::consts::PI;
        let j = b
            .function
            .steps
            .iter()
            .position(|s| angle::diff(s.result, up).abs() < 1e-9)
            .unwrap();
        let (lo, hi) = b.arcs[j].unwrap();
        assert!(angle::diff(lo, 0.0).abs() < 1e-9 && (hi - lo - up).abs() < 1e-9);
        assert_eq!(b.arcs.iter().filter(|a| a.is_some()).count(), 2);
    }
}
