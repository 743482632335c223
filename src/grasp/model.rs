//! The grasp model of a part: guaranteed ranges of a closing gripper, verdicts and
//! requirements, and the range arithmetic (erosion, measure, membership).

use std::f64::consts::{FRAC_PI_2, PI};

use super::closure::critical_convergence;
use crate::action::distance::padded_push_step_distance;
use crate::action::kind::PlanKind;
use crate::action::push_grasp::unwrapped_result;
use crate::action::robust::PartTolerances;
use crate::angle;
use crate::geometry::{polygon::Part, radius::PiecewiseSinusoid};
use crate::mechanics::align::{exact_advance, Padding};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::push::push_function;
use crate::mechanics::step::{StepFunction, StepOutcome};
use crate::tol::Tolerances;

/// The world direction along which the pushing jaw advances (radians): `90°`, up.
pub const JAW_DIRECTION: f64 = FRAC_PI_2;

/// Bisection steps for a range end: halves the bracket (at most a step's width) 60 times,
/// below `2π · 2⁻⁶⁰ ≈ 5·10⁻¹⁸` rad, past f64's resolution of the angle.
const BISECTION_STEPS: usize = 60;

/// `ψ = φ + π − θ` for the pushing jaw ([`JAW_DIRECTION`]): the part-frame normal facing it.
pub fn psi_of(theta: f64) -> f64 {
    angle::normalize(JAW_DIRECTION + PI - theta)
}

/// `θ = φ + π − ψ`, normalized: the world orientation whose normal `psi` faces the pushing
/// jaw.
pub fn theta_of(psi: f64) -> f64 {
    angle::normalize(JAW_DIRECTION + PI - psi)
}

/// A part between the jaws: its push function, width function and knife edges.
#[derive(Debug, Clone)]
pub struct GraspModel<'p> {
    part: &'p Part,
    tol: Tolerances,
    slant: f64,
    push: StepFunction,
    width: PiecewiseSinusoid,
    /// Candidate maxima of `w`: every kink and every interior peak, `(ψ ∈ [0, 2π), w)`,
    /// sorted by angle.
    peaks: Vec<(f64, f64)>,
    /// Normals (radians, `[0, 2π)`) of the push knife edges.
    knives: Vec<f64>,
    /// How close to a knife edge's normal a rotation may pass: `tol.angle` plus how far
    /// the push function's breakpoints and normals move within the part tolerances.
    knife_margin: f64,
    /// The tolerance set the pushes and widths are bounds over ([`Padding::NONE`]: the
    /// part as drawn, [`GraspModel::new`]).
    pad: Padding,
    /// How far (radians) the push function's breakpoints and stable normals move within
    /// the part tolerances of `pad` (`0` for the part as drawn).
    allowance: f64,
}

/// Why an orientation is not guaranteed, when it is not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Doubt {
    /// The start is within `tol.angle` of an unstable equilibrium: the part may turn either
    /// way and no finite push is guaranteed.
    UnstableEquilibrium,
    /// The rotation passes a knife edge: the part may stop there or go on.
    KnifeEdge,
    /// Guaranteed for the nominal jaw and part, but within the angle tolerance plus the
    /// breakpoints' movement of a range's end: a jaw set that far off, or a part as made,
    /// may not be (see [`eroded`]).
    Tolerance,
}

/// What happens to one initial orientation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// The world orientation (radians, `[0, 2π)`).
    pub theta: f64,
    /// The part-frame normal facing the pushing jaw (radians, `[0, 2π)`).
    pub psi: f64,
    /// The stable normal the push ends on (radians, unwrapped next to `psi`); `None` at an
    /// unstable equilibrium.
    pub psi_final: Option<f64>,
    /// The world orientation after the push (radians); `None` at an unstable equilibrium.
    pub theta_final: Option<f64>,
    /// `D`: the guaranteed normal push of the pushing jaw (`+∞` when none is finite).
    pub guaranteed_distance: f64,
    /// The width at first contact, `w(ψ₀)`.
    pub start_width: f64,
    /// `w_max`: the largest width over every pose the part passes through.
    pub swept_width: f64,
    /// The opening `W`.
    pub opening: f64,
    /// The closure ratio `κ`.
    pub closure: f64,
    /// `P = (W − w_max)/κ`: how far the pushing jaw may advance before the other jaw can
    /// touch (`+∞` for `κ = 0` and a part that fits; negative when it does not fit).
    pub available_push: f64,
    /// `κ* = (W − w_max)/D`: the fastest closure that still guarantees this orientation
    /// (`+∞` for a part already flush; `0` when `D` is unbounded or the part does not fit).
    pub critical_closure: f64,
    /// `γ*` (radians) of the hinge grasp for `κ*`, `None` when even `γ = 0` is too fast.
    pub critical_convergence: Option<f64>,
    /// Whether the part is guaranteed aligned before the other jaw touches it.
    pub guaranteed: bool,
    /// Why not, when the reason is a knife edge rather than the closure.
    pub doubt: Option<Doubt>,
}

/// How one end of a guaranteed range is fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RangeEnd {
    /// The closure: beyond it the other jaw may touch before the part is aligned.
    Closure,
    /// The opening: beyond it the part's width as it turns reaches the opening, so it may
    /// touch the other jaw whatever the closure (also at a closure ratio of 0).
    Opening,
    /// `tol.angle` short of an unstable equilibrium (both sides possible; no finite push
    /// covers it).
    UnstableEquilibrium,
    /// `tol.angle` short of a knife edge's normal (the part may stop there or go on).
    KnifeEdge,
}

/// One guaranteed range of initial world orientations: every start in `[from, to]`
/// aligns on the same stable edge before the other jaw touches.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GuaranteedRange {
    /// Smallest orientation (radians, `[0, 2π)`).
    pub from: f64,
    /// Largest (radians, `from ≤ to < from + 2π`; above `2π` when the range wraps).
    pub to: f64,
    /// The world orientation the part ends in (the stable edge flush with the pushing jaw).
    pub aligned: f64,
    /// The stable edge's part-frame outward normal (radians).
    pub stable_normal: f64,
    /// What ends the range at `from`.
    pub from_end: RangeEnd,
    /// What ends it at `to`.
    pub to_end: RangeEnd,
}

impl GuaranteedRange {
    /// Its measure (radians).
    pub fn measure(&self) -> f64 {
        self.to - self.from
    }
}

/// The fastest closure and the smallest opening that guarantee a range of orientations.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Requirement {
    /// The verdicts at the range's two ends (the worst starts: see the module docs).
    pub ends: [Verdict; 2],
    /// The fastest closure ratio for the opening given (`0` when none).
    pub critical_closure: f64,
    /// The hinge grasp's largest convergence angle (radians) for it, if any.
    pub critical_convergence: Option<f64>,
    /// The smallest opening for the closure given (`+∞` when none).
    pub min_opening: f64,
    /// Whether the range is guaranteed with the opening and closure given.
    pub guaranteed: bool,
    /// Why no closure can guarantee it, when none can.
    pub reason: Option<String>,
}

impl<'p> GraspModel<'p> {
    /// The model of `part` between the jaws, the pushing jaw moving at `slant` (radians) to
    /// its face (`π/2`: head-on; see the module docs: the normal push does not depend on it).
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when `slant` is not within `(tol.angle, π −
    /// tol.angle)`.
    pub fn new(part: &'p Part, slant: f64, tol: &Tolerances) -> Result<Self, MechanicsError> {
        Self::build(
            part,
            slant,
            &PartTolerances::default_for(part),
            Padding::NONE,
            tol,
        )
    }

    /// The model of `part` whose pushes, widths and critical closures are bounds over a
    /// tolerance set: every part with its CM within `tols.cm` and its vertices within
    /// `tols.vertex` of the drawing, and a jaw face up to `angle_tolerance` (radians) off
    /// the direction it moves in. A verdict at `ψ` holds for every such part whose own
    /// normal `ψ` faces the jaw (a jaw set off turns `ψ` too: [`super::tolerance::TolerantGrasp`]
    /// moves the starts):
    ///
    /// - the push `D` is the padded advance of [`crate::mechanics::align::padded_advance`]
    ///   (an over-estimate of the exact bound over the set), from the start moved at least
    ///   the breakpoints' movement `β` ([`PlanKind::angle_allowance`]) away from the stable
    ///   normal (on both sides for a start within `β` of it: the part as made may rest up
    ///   to that far from it);
    /// - the swept width is the nominal one over the rotation extended by `β` past the
    ///   stable normal, plus `2δ_v` (every width of a part whose vertices are within `δ_v`
    ///   of their place is within `2δ_v` of the nominal one); the CM does not enter it;
    /// - knife edges are those of `tols`, avoided by `tol.angle + β`.
    ///
    /// Equal to [`GraspModel::new`]'s numbers for exact tolerances, except that its knife
    /// edges are those of `tols`.
    ///
    /// # Errors
    ///
    /// As [`GraspModel::new`].
    pub fn over(
        part: &'p Part,
        slant: f64,
        tols: &PartTolerances,
        angle_tolerance: f64,
        tol: &Tolerances,
    ) -> Result<Self, MechanicsError> {
        let pad = Padding {
            cm: tols.cm,
            vertex: tols.vertex,
            angle: angle_tolerance,
        };
        Self::build(part, slant, tols, pad, tol)
    }

    fn build(
        part: &'p Part,
        slant: f64,
        tols: &PartTolerances,
        pad: Padding,
        tol: &Tolerances,
    ) -> Result<Self, MechanicsError> {
        if !(slant.is_finite() && slant > tol.angle && slant < PI - tol.angle) {
            return Err(MechanicsError::InvalidParameter {
                name: "jaw slant",
                requirement: "strictly between 0 and 180 degrees",
                value: slant,
            });
        }
        let width = part.diameter_function(tol);
        let mut peaks = Vec::with_capacity(2 * width.pieces.len());
        for p in &width.pieces {
            peaks.push((angle::normalize(p.from), p.value(p.from)));
            let ph = p.from + angle::normalize(p.phase() - p.from);
            if ph > p.from && ph < p.to {
                peaks.push((angle::normalize(ph), p.amplitude()));
            }
        }
        peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
        let movement = PlanKind::Push.angle_allowance(part, tols);
        let knife_margin = tol.angle + movement;
        let knives = PlanKind::Push
            .knife_edges(part, tols)
            .iter()
            .map(|k| angle::normalize(k.normal))
            .collect();
        Ok(Self {
            part,
            tol: *tol,
            slant,
            push: push_function(part, tol),
            width,
            peaks,
            knives,
            knife_margin,
            pad,
            allowance: if pad == Padding::NONE { 0.0 } else { movement },
        })
    }

    /// The tolerance set the model's numbers hold over ([`Padding::NONE`] for
    /// [`GraspModel::new`]).
    pub fn padding(&self) -> Padding {
        self.pad
    }

    /// How far (radians) the breakpoints and stable normals move within the model's
    /// tolerance set (`0` for [`GraspModel::new`]).
    pub fn allowance(&self) -> f64 {
        self.allowance
    }

    /// The part.
    pub fn part(&self) -> &Part {
        self.part
    }

    /// The push function the jaw's push follows.
    pub fn push_function(&self) -> &StepFunction {
        &self.push
    }

    /// The width `w(ψ)` of the part across the jaws.
    pub fn width(&self, psi: f64) -> f64 {
        self.width.eval(psi)
    }

    /// The largest width over `ψ ∈ [lo, hi]` (`hi − lo < 2π`): exact.
    pub fn max_width(&self, lo: f64, hi: f64) -> f64 {
        let mut best = self.width(lo).max(self.width(hi));
        let span = hi - lo;
        let start = angle::normalize(lo);
        let i0 = self.peaks.partition_point(|p| p.0 < start);
        let n = self.peaks.len();
        for k in 0..n {
            let (a, w) = self.peaks[(i0 + k) % n];
            let off = angle::normalize(a - start);
            if off > span {
                break;
            }
            best = best.max(w);
        }
        best
    }

    /// The normals of the part's push knife edges (radians).
    pub fn knife_normals(&self) -> &[f64] {
        &self.knives
    }

    /// `D(ψ)`, the guaranteed normal push, and the stable normal reached (unwrapped), for a
    /// start inside step `step` of the push function; `(+∞, result)` when the bound cannot
    /// be computed (within `tol.angle` of an unstable equilibrium).
    fn push_of(&self, psi: f64, result: f64) -> f64 {
        let off = psi - result;
        if self.pad == Padding::NONE {
            if off.abs() <= self.tol.angle {
                return 0.0;
            }
            return match exact_advance(self.part, angle::normalize(psi), self.slant, &self.tol) {
                Ok((x, _)) => x * self.slant.sin(),
                Err(_) => f64::INFINITY,
            };
        }
        let b = self.allowance;
        if off.abs() <= self.tol.angle && b == 0.0 && self.pad.vertex == 0.0 {
            return 0.0;
        }
        // The start moved at least `β` away from the stable normal, on both sides when it
        // lies within `β` of it (see `GraspModel::over`).
        let bound = |s: f64| {
            padded_push_step_distance(self.part, s, result, &self.pad, &self.tol)
                .unwrap_or(f64::INFINITY)
        };
        if off.abs() > b {
            bound(psi)
        } else {
            bound(result - b).max(bound(result + b))
        }
    }

    /// The largest width the part passes through on its rotation from `psi` to `result`
    /// (unwrapped next to it), over the model's tolerance set: the rotation extended by
    /// the allowance past `result` and `2δ_v` added (see [`GraspModel::over`]).
    fn swept(&self, psi: f64, result: f64) -> f64 {
        let b = self.allowance;
        self.max_width(psi.min(result - b), psi.max(result + b)) + 2.0 * self.pad.vertex
    }

    /// Whether the rotation from `psi` to `result` passes within the knife margin of a
    /// knife edge's normal.
    fn passes_knife(&self, psi: f64, result: f64) -> bool {
        let (lo, hi) = if psi < result {
            (psi, result)
        } else {
            (result, psi)
        };
        self.knives.iter().any(|&k| {
            let off = angle::normalize(k - lo + self.knife_margin);
            off <= hi - lo + 2.0 * self.knife_margin
        })
    }

    /// The stable normal reached from `psi` (unwrapped next to it), `None` at a breakpoint.
    fn result_of(&self, psi: f64) -> Option<f64> {
        unwrapped_result(&self.push, psi, self.tol.angle)
    }

    /// The verdict for a start with part-frame normal `psi` facing the pushing jaw.
    pub fn verdict_psi(&self, psi: f64, opening: f64, kappa: f64) -> Verdict {
        let psi = angle::normalize(psi);
        let start_width = self.width(psi) + 2.0 * self.pad.vertex;
        let Some(result) = self.result_of(psi) else {
            return Verdict {
                theta: theta_of(psi),
                psi,
                psi_final: None,
                theta_final: None,
                guaranteed_distance: f64::INFINITY,
                start_width,
                swept_width: start_width,
                opening,
                closure: kappa,
                available_push: available(opening, start_width, kappa),
                critical_closure: 0.0,
                critical_convergence: None,
                guaranteed: false,
                doubt: Some(Doubt::UnstableEquilibrium),
            };
        };
        let d = self.push_of(psi, result);
        let swept = self.swept(psi, result);
        let knife = self.passes_knife(psi, result);
        let room = opening - swept;
        let critical = if room <= 0.0 || knife {
            0.0
        } else if d == 0.0 {
            f64::INFINITY
        } else {
            room / d
        };
        let guaranteed = !knife && room > 0.0 && kappa * d < room;
        Verdict {
            theta: theta_of(psi),
            psi,
            psi_final: Some(result),
            theta_final: Some(theta_of(result)),
            guaranteed_distance: d,
            start_width,
            swept_width: swept,
            opening,
            closure: kappa,
            available_push: available(opening, swept, kappa),
            critical_closure: critical,
            critical_convergence: critical_convergence(critical),
            guaranteed,
            doubt: if knife {
                Some(Doubt::KnifeEdge)
            } else if d.is_infinite() {
                Some(Doubt::UnstableEquilibrium)
            } else {
                None
            },
        }
    }

    /// The verdict for a part at world orientation `theta` (radians).
    pub fn verdict(&self, theta: f64, opening: f64, kappa: f64) -> Verdict {
        self.verdict_psi(psi_of(theta), opening, kappa)
    }

    /// The guaranteed ranges of initial world orientations for opening `opening` and
    /// closure ratio `kappa`, sorted by `from` (see the module docs), one per stable edge
    /// at most.
    pub fn ranges(&self, opening: f64, kappa: f64) -> Vec<GuaranteedRange> {
        let ta = self.tol.angle;
        let mut out = Vec::new();
        for s in &self.push.steps {
            let r = s.result;
            if self.passes_knife(r, r) || self.swept(r, r) >= opening {
                continue;
            }
            // Each side: how far from r a start may be (t) before the bound or a knife
            // edge stops it.
            let side = |dir: f64, len: f64| -> (f64, RangeEnd) {
                let mut limit = len - ta;
                let mut end = RangeEnd::UnstableEquilibrium;
                for &k in &self.knives {
                    let off = angle::normalize(dir * (k - r));
                    let cut = off - self.knife_margin;
                    if off < len + self.knife_margin && cut < limit {
                        limit = cut.max(0.0);
                        end = RangeEnd::KnifeEdge;
                    }
                }
                // Why the start `t` from r is not guaranteed, if it is not: the width it
                // sweeps reaches the opening, its push has no finite bound (too near the
                // unstable equilibrium), or the closure leaves too little push.
                let why_not = |t: f64| -> Option<RangeEnd> {
                    let psi = r + dir * t;
                    let w = self.swept(psi, r);
                    if w >= opening {
                        return Some(RangeEnd::Opening);
                    }
                    let d = self.push_of(psi, r);
                    if !d.is_finite() {
                        return Some(RangeEnd::UnstableEquilibrium);
                    }
                    (kappa * d + w >= opening).then_some(RangeEnd::Closure)
                };
                if limit <= 0.0 {
                    return (0.0, end);
                }
                let Some(mut why) = why_not(limit) else {
                    return (limit, end);
                };
                let (mut good, mut bad) = (0.0, limit);
                for _ in 0..BISECTION_STEPS {
                    let mid = 0.5 * (good + bad);
                    if mid <= good || mid >= bad {
                        break;
                    }
                    match why_not(mid) {
                        None => good = mid,
                        Some(w) => (bad, why) = (mid, w),
                    }
                }
                (good, why)
            };
            let (t_up, up_end) = side(1.0, s.to - r);
            let (t_down, down_end) = side(-1.0, r - s.from);
            // ψ = r + t maps to θ = θ_r − t: the ψ-side above r is the θ-side below.
            let aligned = theta_of(r);
            let from = angle::normalize(aligned - t_up);
            out.push(GuaranteedRange {
                from,
                to: from + t_up + t_down,
                aligned,
                stable_normal: angle::normalize(r),
                from_end: up_end,
                to_end: down_end,
            });
        }
        out.sort_by(|a, b| a.from.total_cmp(&b.from));
        out
    }

    /// What the world range `[from, to]` (radians, `from ≤ to < from + 2π`) needs: the
    /// fastest closure for `opening`, the smallest opening for `kappa`, and whether
    /// `opening` and `kappa` guarantee it.
    pub fn requirement(&self, from: f64, to: f64, opening: f64, kappa: f64) -> Requirement {
        let ends = [
            self.verdict(from, opening, kappa),
            self.verdict(to, opening, kappa),
        ];
        let fail = |reason: String| Requirement {
            ends,
            critical_closure: 0.0,
            critical_convergence: None,
            min_opening: f64::INFINITY,
            guaranteed: false,
            reason: Some(reason),
        };
        // ψ runs from ψ(to) up to ψ(from): both ends and everything between in one step.
        let lo = psi_of(to);
        let step = match self.push.locate(lo, self.tol.angle) {
            StepOutcome::Inside(i) => self.push.steps[i],
            StepOutcome::Breakpoint(_) => {
                return fail(format!(
                    "{:.3}° is an unstable equilibrium (a vertex pointing straight at the jaw)",
                    angle::normalize(to).to_degrees()
                ))
            }
        };
        let x = step.from + angle::normalize(lo - step.from);
        if x + (to - from) >= step.to - self.tol.angle {
            return fail(format!(
                "the range crosses an unstable equilibrium at {:.3}° (a vertex pointing \
                 straight at the jaw), where no finite push is guaranteed",
                theta_of(step.to).to_degrees()
            ));
        }
        if let Some(v) = ends.iter().find(|v| v.doubt == Some(Doubt::KnifeEdge)) {
            return fail(format!(
                "starting at {:.3}° the part turns past a knife edge (it may stop there or \
                 go on)",
                v.theta.to_degrees()
            ));
        }
        let critical = ends[0].critical_closure.min(ends[1].critical_closure);
        let min_opening = ends
            .iter()
            .map(|v| kappa * v.guaranteed_distance + v.swept_width)
            .fold(0.0, f64::max);
        Requirement {
            ends,
            critical_closure: critical,
            critical_convergence: critical_convergence(critical),
            min_opening,
            guaranteed: ends[0].guaranteed && ends[1].guaranteed,
            reason: None,
        }
    }
}

fn available(opening: f64, swept: f64, kappa: f64) -> f64 {
    let room = opening - swept;
    if kappa > 0.0 {
        room / kappa
    } else if room > 0.0 {
        f64::INFINITY
    } else {
        room
    }
}

/// The ranges that hold for a pushing jaw set up to `by` (radians) off its nominal angle,
/// and for a part as made whose push breakpoints and normals move by up to the rest of
/// `by`: each range eroded by `by` at both ends, those that vanish left out.
///
/// A jaw turned by `δ` meets a part at world orientation `θ` as the nominal jaw meets one at
/// `θ + δ`, so the orientations guaranteed for every `|δ| ≤ by` are those whose whole
/// neighbourhood `[θ − by, θ + by]` is guaranteed nominally. A breakpoint that moves by up
/// to the allowance moves an unstable-equilibrium end with it. The closure ends move only
/// through the bound's dependence on the CM (relative changes of order `δ_cm / |v|`), which
/// the erosion does not add.
pub fn eroded(ranges: &[GuaranteedRange], by: f64) -> Vec<GuaranteedRange> {
    ranges
        .iter()
        .filter(|r| r.to - r.from > 2.0 * by)
        .map(|r| GuaranteedRange {
            from: angle::normalize(r.from + by),
            to: angle::normalize(r.from + by) + (r.to - r.from - 2.0 * by),
            ..*r
        })
        .collect()
}

/// The total measure (radians) of a list of ranges.
pub fn measure(ranges: &[GuaranteedRange]) -> f64 {
    ranges
        .iter()
        .map(GuaranteedRange::measure)
        .fold(0.0, |a, b| a + b)
}

/// Whether the world orientation `theta` lies in one of `ranges`.
pub fn contains(ranges: &[GuaranteedRange], theta: f64) -> bool {
    ranges
        .iter()
        .any(|r| angle::normalize(theta - r.from) <= r.to - r.from)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;
    use approx::assert_relative_eq;

    #[test]
    fn the_max_width_is_the_brute_force_maximum() {
        let p = rect();
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let brute = |lo: f64, hi: f64| {
            (0..=20000)
                .map(|j| {
                    let psi = lo + (hi - lo) * j as f64 / 20000.0;
                    p.hull()
                        .iter()
                        .map(|h| h.dot(&angle::unit(psi)))
                        .fold(f64::MIN, f64::max)
                        + p.hull()
                            .iter()
                            .map(|h| h.dot(&angle::unit(psi + PI)))
                            .fold(f64::MIN, f64::max)
                })
                .fold(f64::MIN, f64::max)
        };
        for (lo, hi) in [(0.1, 0.3), (0.1, 1.2), (5.9, 6.6), (3.0, 3.2)] {
            assert_relative_eq!(m.max_width(lo, hi), brute(lo, hi), epsilon = 1e-6);
        }
    }

    #[test]
    fn the_normal_push_does_not_depend_on_the_slant() {
        let p = rect();
        let tol = Tolerances::default();
        let head_on = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let d0 = head_on.verdict(0.3, 100.0, 1.0).guaranteed_distance;
        assert!(d0 > 0.0 && d0.is_finite());
        for slant in [0.4, 1.0, 2.3] {
            let m = GraspModel::new(&p, slant, &tol).unwrap();
            let d = m.verdict(0.3, 100.0, 1.0).guaranteed_distance;
            assert_relative_eq!(d, d0, max_relative = 1e-9);
        }
    }

    #[test]
    fn a_flush_part_is_guaranteed_for_any_closure() {
        let p = rect();
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        // The long edge flush on the jaw: θ = 0 has ψ = 270°, the bottom edge's normal.
        let v = m.verdict(0.0, 26.0, 1e6);
        assert!(v.guaranteed);
        assert_eq!(v.guaranteed_distance, 0.0);
        assert!(v.critical_closure.is_infinite());
        // A part that does not fit is never guaranteed.
        assert!(!m.verdict(0.0, 24.0, 0.0).guaranteed);
    }
}
