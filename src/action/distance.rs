//! Guaranteed distances of push and squeeze steps: what [`super::push::PushModel`] and
//! [`super::squeeze::SqueezeModel`] give as [`super::model::ActionModel::step_distance`].
//!
//! A step distance `d(ψ_start, result)` is the distance the fence (or the jaws) must
//! travel so that a part meeting it with part-frame normal `ψ_start` has certainly turned
//! to the stable normal `result` (`result − ψ_start` is the signed rotation, unwrapped).
//! The planners take the worst over the orientations entering each step.
//!
//! # Squeeze (exact under the model)
//!
//! Frictionless parallel jaws, **both touching**: the contact forces are normal to the jaws,
//! so the part can only turn the way that lowers the jaw separation, and the separation is
//! the width `w(ψ) = ρ(ψ) + ρ(ψ + π)` at every instant. The rotation is therefore fixed by
//! the width function alone, whatever the support distribution (the pressure on the table
//! changes how fast the part slides sideways, not the separation at a given orientation):
//! while the part turns from `ψ_start` to `result`, the jaws close by exactly
//!
//! ```text
//! d_squeeze(ψ_start, result) = w(ψ_start) − w(result).
//! ```
//!
//! [`squeeze_step_distance`] evaluates `w` exactly from the hull about the CM
//! (`ρ(ψ) = max_v ⟨v, (cos ψ, sin ψ)⟩`, which is the part's diameter function at `ψ`).
//!
//! **Assumption, not included:** the phase before the second jaw touches. A part lying off
//! the jaws' centre line is first pushed by one jaw alone, sliding and turning as under a
//! fence; that travel depends on the initial position and on the support distribution
//! (issue 4's COR-locus bound covers a single pusher), and is not part of this distance.
//! The squeeze distance here is the jaw closure *from the moment both jaws touch*.
//!
//! # Push (exact COR-locus bound)
//!
//! Every push distance goes through ONE function, [`push_step_distance`]: the guaranteed
//! fence advance of [`crate::mechanics::align::guaranteed_advance`] for a fence face
//! perpendicular to its motion. It integrates the slowest rotation over the COR locus of the
//! part's circumscribed disk (Peshkin & Sanderson 1985, equation 3), contact vertex by
//! contact vertex, so it holds for every support distribution; the quasi-static simulator
//! checks it (`tests/it/align_sim.rs`). The bound grows without limit as the start approaches an
//! unstable equilibrium (a vertex pointing straight at the fence), which is why the first
//! action of a plan is costed over starts at least [`crate::planners::options::PlanOptions::start_margin`] from
//! every breakpoint.
//!
//! The drop of the radius function, `ρ(ψ_start) − ρ(result)`, is a lower bound on the same
//! advance (the fence must at least follow the CM's height above it); the tests check that
//! the exact bound never falls below it.
//!
//! # Over the tolerance set
//!
//! The functions above are for the part as drawn; the planners cost their steps with them.
//! What a plan *states* is a bound over its whole tolerance set ([`Padding`]): the padded
//! push of [`padded_push_step_distance`] ([`crate::mechanics::align::padded_advance`] has the
//! derivation) and the padded squeeze of [`padded_squeeze_step_distance`], from the far end
//! of the orientations that may enter the step (the caller's:
//! [`crate::verify::ToleranceSet`]).

use std::f64::consts::FRAC_PI_2;

use crate::geometry::polygon::Part;
use crate::geometry::support_index::SupportIndex;
use crate::mechanics::align::{exact_advance, padded_advance, AdvanceTable, Padding};
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

/// The support height `ρ(ψ) = max_v ⟨v, (cos ψ, sin ψ)⟩` of the hull about the CM: the
/// radius function at `ψ`, evaluated exactly (any `ψ`, not only `[0, 2π)`).
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::Part, action::distance::support_height, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// assert!((support_height(&p, 0.0) - 20.0).abs() < 1e-12);
/// assert!((support_height(&p, -std::f64::consts::FRAC_PI_2) - 10.0).abs() < 1e-12);
/// ```
pub fn support_height(part: &Part, psi: f64) -> f64 {
    crate::geometry::hull::support_height(part.hull(), psi)
}

/// The width `w(ψ) = ρ(ψ) + ρ(ψ + π)`: the jaw separation of parallel jaws along `ψ`.
pub fn width(part: &Part, psi: f64) -> f64 {
    crate::geometry::hull::width(part.hull(), psi)
}

/// The jaw closure of a squeeze step, `w(ψ_start) − w(result)` (see the module docs: exact
/// for frictionless jaws once both touch; the one-jaw phase before is not included),
/// clamped at 0 against round-off.
///
/// # Examples
///
/// A 40 × 20 rectangle squeezed from its diagonal direction down onto its short width:
///
/// ```
/// use pushplan::{geometry::Part, action::distance::squeeze_step_distance, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let diag = (20.0f64).atan2(40.0); // normal along the diagonal: the widest direction
/// let d = squeeze_step_distance(&p, diag, std::f64::consts::FRAC_PI_2);
/// assert!((d - (20.0f64.hypot(40.0) - 20.0)).abs() < 1e-9);
/// ```
pub fn squeeze_step_distance(part: &Part, psi_start: f64, result: f64) -> f64 {
    (width(part, psi_start) - width(part, result)).max(0.0)
}

/// [`squeeze_step_distance`] for many steps of one part: the same widths, from the two
/// support vertices of an indexed lookup instead of a pass over the hull.
///
/// # Examples
///
/// ```
/// use pushplan::action::distance::{squeeze_step_distance, SqueezeStepDistances};
/// use pushplan::{geometry::Part, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let d = SqueezeStepDistances::new(&p);
/// let up = std::f64::consts::FRAC_PI_2;
/// assert!((d.get(1.2, up) - squeeze_step_distance(&p, 1.2, up)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct SqueezeStepDistances<'p> {
    part: &'p Part,
    support: SupportIndex,
}

impl<'p> SqueezeStepDistances<'p> {
    /// The index of `part`'s hull.
    pub fn new(part: &'p Part) -> Self {
        Self {
            part,
            support: SupportIndex::new(part.hull()),
        }
    }

    /// [`width`]`(part, psi)`, bit for bit: the highest and lowest heights are taken over
    /// the looked-up support vertices and their neighbours, which hold the extreme even at
    /// a cone boundary (a flush edge, where the lookup may return either end).
    pub fn width(&self, psi: f64) -> f64 {
        let h = self.part.hull();
        let m = h.len();
        let (s, c) = psi.sin_cos();
        let height = |v: usize| h[v].x * c + h[v].y * s;
        let around = |v: usize| [(v + m - 1) % m, v, (v + 1) % m].map(height);
        let up = crate::angle::normalize(psi);
        let down = crate::angle::normalize(up + std::f64::consts::PI);
        let hi = around(self.support.vertex(up))
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        let lo = around(self.support.vertex(down))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        hi - lo
    }

    /// [`squeeze_step_distance`]`(part, psi_start, result)`, to round-off.
    pub fn get(&self, psi_start: f64, result: f64) -> f64 {
        (self.width(psi_start) - self.width(result)).max(0.0)
    }
}

/// The guaranteed fence advance of a push step that meets the part with part-frame normal
/// `psi_start` and leaves it on the stable normal `result` (radians, `result − psi_start`
/// the signed rotation), for a fence face perpendicular to its motion.
///
/// # Errors
///
/// Those of [`crate::mechanics::align::exact_advance`]: a start at an unstable equilibrium (within
/// `tol.angle` of a breakpoint).
///
/// # Unbounded
///
/// `+∞` (no finite guarantee) when the walk meets a zero-torque contact (a hull edge whose
/// CM projection falls exactly on its end vertex: the part may translate without turning),
/// or stops at a stable edge too shallow for the push function to count before `result`.
pub fn push_step_distance(
    part: &Part,
    psi_start: f64,
    result: f64,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let psi = crate::angle::normalize(psi_start);
    let walked = exact_advance(part, psi, FRAC_PI_2, tol)?;
    Ok(reaching(walked, result, tol))
}

/// [`push_step_distance`] over the tolerance set `pad`: the padded advance of
/// [`crate::mechanics::align::padded_advance`] (an over-estimate of the exact bound's
/// largest value over every part and fence within `pad`), `+∞` when the nominal walk does
/// not end at `result`. The caller passes the far end of the entering orientations as
/// `psi_start`. Equal to [`push_step_distance`] for [`Padding::NONE`].
///
/// # Errors
///
/// As [`push_step_distance`].
pub fn padded_push_step_distance(
    part: &Part,
    psi_start: f64,
    result: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let psi = crate::angle::normalize(psi_start);
    let walked = padded_advance(part, psi, pad, tol)?;
    Ok(reaching(walked, result, tol))
}

/// [`squeeze_step_distance`] over the tolerance set `pad`: `+ 4δ_v`. On a part whose
/// vertices are each within `δ_v` of their place, every width is within `2δ_v` of the
/// nominal one at the same orientation; the start (the caller's far end of the entering
/// orientations) is the widest the part can enter with, and the result, a local minimum
/// of the width, is at most `2δ_v` wider than the part as made ends at, wherever within
/// its normal's turn that is. The jaws' angle does not enter: they close along their own
/// normal. The CM does not enter either (module docs).
pub fn padded_squeeze_step_distance(
    part: &Part,
    psi_start: f64,
    result: f64,
    pad: &Padding,
) -> f64 {
    squeeze_step_distance(part, psi_start, result) + 4.0 * pad.vertex
}

/// What a push-grasp's closure from the pushed normal may add over the tolerance set
/// `pad`: `4δ_v` as a squeeze ([`padded_squeeze_step_distance`]), and the width's change
/// while the pushed normal turns by up to the largest normal turn `ν` of the part (`|w'| ≤
/// 2a`, so at most `2aν`): the pushed edge is a push-stable edge, not a local maximum of
/// the width.
pub fn closure_allowance(part: &Part, pad: &Padding) -> f64 {
    4.0 * pad.vertex + 2.0 * part.radius() * pad.largest_normal_turn(part.hull())
}

/// The advance `exact` if the walk ends at `result`, else `+∞`.
fn reaching((exact, psi_final): (f64, f64), result: f64, tol: &Tolerances) -> f64 {
    // `result` is unwrapped relative to `psi_start`; compare the end normals on the circle.
    if crate::angle::diff(psi_final, result).abs() > tol.angle {
        // The contact walk stops at a stable edge before `result`: a well of the radius
        // function shallower than `tol::MIN_WELL_DEPTH_RATIO · a`, which the push function
        // treats as flat (see `geometry::radius`). An ideal quasi-static part may stay in
        // it, so no finite distance guarantees that it reaches `result`.
        return f64::INFINITY;
    }
    exact
}

/// [`push_step_distance`] for many steps of one part: the same bound, looked up in the
/// part's precomputed contact walks ([`AdvanceTable`], head-on fence) instead of walking
/// the hull for every call. The planners call it for every orientation of every
/// candidate step.
///
/// # Examples
///
/// ```
/// use pushplan::action::distance::{push_step_distance, PushStepDistances};
/// use pushplan::{geometry::Part, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let d = PushStepDistances::new(&p, &tol);
/// // 1.2 rad lies past the corner (20, 10) about the CM: the part turns onto its long side.
/// let up = std::f64::consts::FRAC_PI_2;
/// let (fast, walked) = (d.get(1.2, up).unwrap(), push_step_distance(&p, 1.2, up, &tol).unwrap());
/// assert!(fast.is_finite() && (fast - walked).abs() < 1e-12);
/// // A normal the push does not reach has no finite distance, in both.
/// assert!(d.get(1.2, 0.0).unwrap().is_infinite());
/// ```
#[derive(Debug, Clone)]
pub struct PushStepDistances<'p> {
    table: AdvanceTable<'p>,
    tol: Tolerances,
}

impl<'p> PushStepDistances<'p> {
    /// The table of `part`.
    pub fn new(part: &'p Part, tol: &Tolerances) -> Self {
        let table = AdvanceTable::new(part, FRAC_PI_2, tol)
            .expect("a head-on fence angle is valid for every part");
        Self { table, tol: *tol }
    }

    /// [`push_step_distance`]`(part, psi_start, result, tol)`, to round-off.
    ///
    /// # Errors
    ///
    /// As [`push_step_distance`].
    pub fn get(&self, psi_start: f64, result: f64) -> Result<f64, MechanicsError> {
        let looked_up = self.table.exact_advance(psi_start)?;
        Ok(reaching(looked_up, result, &self.tol))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;
    use crate::testing::rect;
    use std::f64::consts::FRAC_PI_2;

    /// The squeeze distance equals the closure of a rigid rectangle rotated in small steps
    /// between two parallel lines, measured from its vertices directly.
    #[test]
    fn squeeze_distance_matches_rotated_vertices() {
        let p = rect();
        let verts: Vec<Vec2> = p.vertices_about_cm();
        let sep = |psi: f64| {
            let u = Vec2::new(psi.cos(), psi.sin());
            let d: Vec<f64> = verts.iter().map(|v| v.dot(&u)).collect();
            d.iter().cloned().fold(f64::MIN, f64::max) - d.iter().cloned().fold(f64::MAX, f64::min)
        };
        for psi in [0.1, 0.7, 1.2, 2.0, 3.0] {
            let r = FRAC_PI_2 * (psi / FRAC_PI_2).round();
            let want = (sep(psi) - sep(r)).max(0.0);
            assert!((squeeze_step_distance(&p, psi, r) - want).abs() < 1e-9);
        }
        // From the 60-wide side onto the 25-wide side: the diagonal is the breakpoint.
        let diag = 25f64.atan2(60.0);
        let d = squeeze_step_distance(&p, diag, 0.0);
        assert!((d - (65.0 - 60.0)).abs() < 1e-9, "{d}");
    }

    #[test]
    fn push_distance_is_at_least_the_drop_of_the_cm_height() {
        let p = rect();
        let tol = Tolerances::default();
        // From just past the corner direction (CM height = half-diagonal 32.5) down onto the
        // long side (12.5 below the CM): the fence follows the CM at least that far.
        let corner = (12.5f64).atan2(30.0);
        for start in [
            corner + 0.01,
            corner + 0.3,
            FRAC_PI_2 - 0.2,
            FRAC_PI_2 - 0.01,
        ] {
            let d = push_step_distance(&p, start, FRAC_PI_2, &tol).unwrap();
            let drop = support_height(&p, start) - support_height(&p, FRAC_PI_2);
            assert!(d >= drop - 1e-9, "start {start}: {d} < drop {drop}");
        }
        // At the unstable corner direction itself no distance is guaranteed.
        assert!(push_step_distance(&p, corner, FRAC_PI_2, &tol).is_err());
        // A result the part does not reach is not guaranteed at any finite distance.
        let d = push_step_distance(&p, corner + 0.3, 0.0, &tol).unwrap();
        assert!(d.is_infinite());
    }
}
