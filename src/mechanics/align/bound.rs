//! The guaranteed fence advance of one push: [`align`], [`guaranteed_advance`] and the
//! exact bound's variants.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::align::padded::truncated;
use crate::mechanics::align::walk::{checked_walk, piece_integral, t_of, Walk};
use crate::mechanics::distance::{paper_eq45, paper_eq48, DiskFence};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::Rotation;
use crate::tol;
use crate::tol::Tolerances;

/// One contact vertex and the range of `ψ` over which it touches the fence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPiece {
    /// Index into [`Part::hull`].
    pub hull_vertex: usize,
    /// Index into [`Part::vertices`].
    pub vertex: usize,
    /// `ψ` where the piece starts (unwrapped: `psi_to − psi_from` is the signed change).
    pub psi_from: f64,
    /// `ψ` where it ends.
    pub psi_to: f64,
}

/// Guaranteed fence advances for one push (lengths in the part's units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AdvanceBound {
    /// The exact bound: equation 3 with the COR locus of the circumscribed disk, integrated
    /// over the rotation contact vertex by contact vertex (module docs).
    pub exact: f64,
    /// A bound on the numerical error of `exact` (round-off of the closed form).
    pub error: f64,
    /// The paper's equation 45, when one vertex is the contact throughout; else `None`.
    pub paper_eq45: Option<f64>,
    /// Equation 45 plus the curvature correction of equation 48, same condition.
    pub paper_eq45_48: Option<f64>,
}

/// How a part aligns against a fence.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// The fence face angle `α` (radians).
    pub alpha: f64,
    /// The start `ψ`, normalized to `[0, 2π)`.
    pub psi_start: f64,
    /// The stable edge's outward normal, unwrapped so that `psi_final − psi_start` is the
    /// signed change of `ψ` (normalize it to compare with the push function).
    pub psi_final: f64,
    /// The rotation sense: [`Rotation::Cw`] (`ψ` increases), [`Rotation::Ccw`], or
    /// [`Rotation::Translation`] when an edge already lies flush (the part only translates).
    pub sense: Rotation,
    /// The part's rotation, radians, counter-clockwise positive: `−(psi_final − psi_start)`.
    pub rotation: f64,
    /// The contact vertices in order (empty when no rotation is needed).
    pub contacts: Vec<ContactPiece>,
    /// The stable hull edge reached (from `hull()[k]` to `hull()[k + 1]`).
    pub stable_edge: usize,
    /// The guaranteed advances.
    pub bound: AdvanceBound,
}

impl Alignment {
    /// The exact bound as a function of the rotation so far: `n + 1` points
    /// `(|rotation|, advance)` from the start to the stable edge (for plots), from the same
    /// closed form as [`AdvanceBound::exact`] on partial ranges.
    pub fn bound_trace(&self, part: &Part, n: usize) -> Vec<(f64, f64)> {
        let h = part.hull();
        let a = part.radius();
        let total = self.rotation.abs();
        let n = n.max(1);
        let mut out = Vec::with_capacity(n + 1);
        for j in 0..=n {
            let target = total * j as f64 / n as f64;
            let (mut done, mut x) = (0.0, 0.0);
            for p in &self.contacts {
                let len = (p.psi_to - p.psi_from).abs();
                let take = len.min(target - done);
                if take <= 0.0 {
                    break;
                }
                let t0 = t_of(h[p.hull_vertex], p.psi_from, self.sense);
                x += piece_integral(h[p.hull_vertex].norm(), a, t0, t0 + take).0;
                done += len;
            }
            out.push((target, x / self.alpha.sin()));
        }
        out
    }
}

/// The exact bound of a walk and its round-off estimate: `(exact, error)`.
fn exact_of(h: &[Vec2], a: f64, alpha: f64, w: &Walk) -> (f64, f64) {
    let sa = alpha.sin();
    let (mut total, mut mag) = (0.0, 0.0);
    for &(v, from, to) in &w.pieces {
        let t0 = t_of(h[v], from, w.sense);
        let t1 = t0 + (to - from).abs();
        let (x, m) = piece_integral(h[v].norm(), a, t0, t1);
        total += x;
        mag += m;
    }
    (total / sa, tol::ADVANCE_ROUND_OFF * mag / sa)
}

fn bound_of(h: &[Vec2], a: f64, alpha: f64, w: &Walk) -> Result<AdvanceBound, MechanicsError> {
    let (exact, error) = exact_of(h, a, alpha, w);
    let (mut eq45, mut eq45_48) = (None, None);
    if let [(v, from, to)] = w.pieces[..] {
        let t0 = t_of(h[v], from, w.sense);
        let t1 = t0 + (to - from).abs();
        let (alpha_p, shift) = match w.sense {
            Rotation::Ccw => (PI - alpha, alpha - FRAC_PI_2),
            _ => (alpha, FRAC_PI_2 - alpha),
        };
        let g = DiskFence::new(a, h[v].norm(), alpha_p)?;
        let e45 = paper_eq45(&g, t0 + shift, t1 + shift)?;
        let e48 = paper_eq48(&g, t0 + shift, t1 + shift)?;
        eq45 = Some(e45);
        eq45_48 = Some(e45 + e48);
    }
    Ok(AdvanceBound {
        exact,
        error,
        paper_eq45: eq45,
        paper_eq45_48: eq45_48,
    })
}

/// The alignment of `part` whose part-frame outward normal `psi_start` faces a fence with face
/// angle `alpha` (module docs).
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] when `alpha ∉ (0, π)`, `psi_start` is not finite, or
/// the start is an unstable equilibrium (within `tol.angle` of a vertex pointing straight at
/// the fence, where the push function is undefined and the bound infinite).
pub fn align(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<Alignment, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    let bound = bound_of(h, part.radius(), alpha, &w)?;
    let idx = part.hull_indices();
    Ok(Alignment {
        alpha,
        psi_start: w.psi_start,
        psi_final: w.psi_final,
        sense: w.sense,
        rotation: -(w.psi_final - w.psi_start),
        contacts: w
            .pieces
            .iter()
            .map(|&(v, from, to)| ContactPiece {
                hull_vertex: v,
                vertex: idx[v],
                psi_from: from,
                psi_to: to,
            })
            .collect(),
        stable_edge: w.stable_edge,
        bound,
    })
}

/// The guaranteed fence advance for one push: `psi_start` is the part-frame direction of the
/// outward normal facing the fence (the push function's argument; [`psi_facing_fence`](crate::mechanics::align::psi_facing_fence) for a
/// world pose), `alpha` the fence face angle from its line of motion (`π/2`: head-on). Cheap
/// (no allocation beyond the contact list; a few microseconds): meant for planners, which call
/// it for every step. For a whole capture interval of starts use [`worst_advance_over`].
///
/// # Errors
///
/// As [`align`].
pub fn guaranteed_advance(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<AdvanceBound, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    bound_of(h, part.radius(), alpha, &w)
}

/// The exact bound alone, and where the push ends: `(bound.exact, ψ_final)` of [`align`]
/// (`ψ_final` unwrapped as in [`Alignment::psi_final`]), without the paper's closed forms or
/// the contact list. The planners call it for every orientation of every candidate step.
///
/// # Errors
///
/// As [`align`].
pub fn exact_advance(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<(f64, f64), MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    Ok((exact_of(h, part.radius(), alpha, &w).0, w.psi_final))
}

/// The exact bound of the part of the push from `psi_start` until the normal `until` faces
/// the fence (radians, any unwrapping), or `None` when the contact walk stops at a stable
/// edge (or turns past its start) before it gets there.
///
/// The bound of a push onto a *knife edge* (see [`crate::action::robust`]): an edge that
/// may be stable on the part as made, or not (a CM over its end vertex, a well too shallow
/// to count). [`exact_advance`] walks past such an edge when its nominal well is missing,
/// and the part as made may stop there instead; the travel that guarantees it has reached
/// the edge (or gone past it) is this partial walk's.
///
/// # Errors
///
/// As [`align`].
pub fn exact_advance_until(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    until: f64,
    tol: &Tolerances,
) -> Result<Option<f64>, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    Ok(match truncated(&w, until, tol) {
        None => None,
        Some(None) => Some(0.0),
        Some(Some(partial)) => Some(exact_of(h, part.radius(), alpha, &partial).0),
    })
}

/// The largest exact bound over every start `ψ ∈ [psi_lo, psi_hi]` (one push-function step:
/// both ends must settle on the same stable edge). The advance grows with the distance from
/// the stable edge on either side, so the largest is at one of the two ends; it is infinite
/// at a step's breakpoints, so pass an interval strictly inside the step.
///
/// # Errors
///
/// As [`align`], and [`MechanicsError::InvalidParameter`] when the ends settle on different
/// stable edges.
pub fn worst_advance_over(
    part: &Part,
    psi_lo: f64,
    psi_hi: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let lo = align(part, psi_lo, alpha, tol)?;
    let hi = align(part, psi_hi, alpha, tol)?;
    if lo.stable_edge != hi.stable_edge {
        return Err(MechanicsError::InvalidParameter {
            name: "orientation interval",
            requirement: "inside one push-function step (both ends reach one stable edge)",
            value: psi_hi,
        });
    }
    Ok(lo.bound.exact.max(hi.bound.exact))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::angle;
    use crate::mechanics::distance::tip_lever_advance;
    use crate::mechanics::push::push_function;
    use approx::assert_relative_eq;

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    fn rect() -> Part {
        part(&[(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)])
    }

    #[test]
    fn rectangle_settles_on_the_nearest_long_edge_clockwise_when_psi_is_past_its_normal() {
        let tol = Tolerances::default();
        let p = rect();
        // ψ = 260°: 10° before the bottom normal: ψ must increase: clockwise.
        let al = align(&p, 260f64.to_radians(), FRAC_PI_2, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Cw);
        assert_relative_eq!(al.psi_final, 270f64.to_radians(), epsilon = 1e-12);
        assert_relative_eq!(al.rotation, -10f64.to_radians(), epsilon = 1e-12);
        let al = align(&p, 280f64.to_radians(), FRAC_PI_2, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Ccw);
        assert_relative_eq!(al.rotation, 10f64.to_radians(), epsilon = 1e-12);
        // Already flush: no rotation, zero advance.
        let al = align(&p, 270f64.to_radians(), 1.0, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Translation);
        assert_eq!(al.bound.exact, 0.0);
        // At the corner's direction: unstable, an error.
        let corner = (-10.0f64).atan2(20.0);
        assert!(align(&p, corner, FRAC_PI_2, &tol).is_err());
        assert!(align(&p, 1.0, 0.0, &tol).is_err());
        assert!(align(&p, f64::NAN, 1.0, &tol).is_err());
    }

    #[test]
    fn one_contact_bound_is_the_tip_lever_closed_form_of_distance_rs() {
        let tol = Tolerances::default();
        let p = rect();
        for alpha_deg in [50.0f64, 70.0, 90.0, 130.0] {
            let alpha = alpha_deg.to_radians();
            for psi_deg in [255.0f64, 265.0, 275.0, 290.0] {
                let al = align(&p, psi_deg.to_radians(), alpha, &tol).unwrap();
                assert_eq!(al.contacts.len(), 1);
                let v = p.hull()[al.contacts[0].hull_vertex];
                let t0 = t_of(v, al.contacts[0].psi_from, al.sense);
                let t1 = t0 + al.rotation.abs();
                let (ap, shift) = match al.sense {
                    Rotation::Ccw => (PI - alpha, alpha - FRAC_PI_2),
                    _ => (alpha, FRAC_PI_2 - alpha),
                };
                let g = DiskFence::new(p.radius(), v.norm(), ap).unwrap();
                let tip = tip_lever_advance(&g, t0 + shift, t1 + shift).unwrap();
                assert_relative_eq!(al.bound.exact, tip, max_relative = 1e-10);
                if alpha_deg == 90.0 {
                    assert_relative_eq!(
                        al.bound.paper_eq45.unwrap(),
                        al.bound.exact,
                        max_relative = 1e-10
                    );
                }
                assert!(al.bound.error < 1e-12 * al.bound.exact.max(1.0));
            }
        }
    }

    #[test]
    fn walk_ends_where_the_push_function_says() {
        let tol = Tolerances::default();
        let p = part(&[
            (0.0, 0.0),
            (50.0, 0.0),
            (60.0, 15.0),
            (20.0, 30.0),
            (-5.0, 12.0),
        ]);
        let f = push_function(&p, &tol);
        for i in 0..720 {
            let psi = (i as f64 + 0.37) * TAU / 720.0;
            let (Ok(al), Some(r)) = (align(&p, psi, 1.0, &tol), f.eval(psi, tol.angle)) else {
                continue;
            };
            assert!(
                angle::diff(al.psi_final, r).abs() < 1e-9,
                "ψ {psi}: walk {} vs push {r}",
                al.psi_final
            );
        }
    }
}
