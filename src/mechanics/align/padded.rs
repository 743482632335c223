//! The guaranteed advance of a push over a whole tolerance set: the exact bound of
//! [`super::exact_advance`] for every part within a CM tolerance and a vertex tolerance of
//! the nominal one, and every fence within an angle tolerance of head-on.
//!
//! # The over-estimate
//!
//! Take the part's orientation as the part-frame direction `ψ` of the fence normal. On a
//! part as made, every hull vertex `v` lies within `δ = δ_cm + δ_v` of its nominal place
//! *relative to the CM*: at a distance `R' ≥ R − δ` from the CM, in a direction within
//! `λ_v = asin(δ/R)` of the nominal one. Its angle `t'` from the fence normal (its own,
//! about the true CM) changes at the rate `ψ` does, so along the push:
//!
//! - the contact's lever arm is `R' sin t' ≥ (R − δ) sin t'`;
//! - the circumscribed radius is at most `a' = a + δ`;
//! - the integrand `k + a²/k` of the exact bound decreases in `k` on `(0, a]` (every lever
//!   arm is at most `a`), so it is at most `(R − δ) sin t' + a'²/((R − δ) sin t')`: the
//!   nominal closed form with `R − δ` and `a'`;
//! - the contact vertex is the support vertex along `ψ` (the CM does not choose it); on the
//!   part as made it is the nominal one except within `ν(e) = asin(2δ_v/|e|)` of each edge
//!   normal, where either end of the edge may touch. Each contact piece is therefore
//!   extended past its switching edges by `ν(e)` and by `λ_v` (its own angle's shift): both
//!   pieces cover the band, and the sum of their integrands covers either vertex;
//! - the push ends where the stable edge lies flush, within `ν(e)` of its nominal normal:
//!   the last piece is extended by that much (and `λ_v`);
//! - the first piece starts at the walk's start `t₀`, *in the part's own angle*: a first
//!   push is costed over the starts at least the start margin from the breakpoints of the
//!   part as made, which is `t' ≥ t₀` for its first contact; a later push is walked from
//!   its entering normal moved back by twice the fence angle tolerance plus the
//!   breakpoints' movement (see [`crate::verify::ToleranceSet`]), which covers `t'` too;
//! - a fence face `ε` off head-on advances `1/sin α ≤ 1/cos ε` times as far along its
//!   motion for the same advance along its normal.
//!
//! The sum over the extended pieces is an over-estimate, not the exact maximum over the
//! set; it is `+∞` when an extension reaches `t' = 0` (the CM may lie over the contact: the
//! part may slide without turning), when `δ ≥ R`, or when an edge is not longer than `2δ_v`
//! (its normal is not known). The property test `tests/it/tolerance_set.rs` checks it with
//! the simulator on parts moved to the corners and boundary of their tolerance sets.

use std::f64::consts::PI;

use crate::angle;
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::align::walk::{checked_walk, piece_integral, t_of, Walk};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::Rotation;
use crate::tol::Tolerances;

/// The tolerance set a guaranteed distance holds over (lengths in the part's units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Padding {
    /// The CM lies within this distance of its nominal place.
    pub cm: f64,
    /// Every vertex lies within this distance of its nominal place.
    pub vertex: f64,
    /// The fence (or jaw) face lies within this angle (radians) of its nominal direction.
    pub angle: f64,
}

impl Padding {
    /// No tolerance: the nominal part and a head-on fence.
    pub const NONE: Padding = Padding {
        cm: 0.0,
        vertex: 0.0,
        angle: 0.0,
    };

    /// `δ = δ_cm + δ_v`: how far a vertex may be from its nominal place relative to the CM.
    pub fn relative(&self) -> f64 {
        self.cm + self.vertex
    }

    /// `ν(e) = asin(2δ_v/|e|)`: how far the normal of an edge of length `len` may turn
    /// (`+∞` when the edge is not longer than `2δ_v`).
    pub fn normal_turn(&self, len: f64) -> f64 {
        if self.vertex <= 0.0 {
            0.0
        } else if 2.0 * self.vertex >= len {
            f64::INFINITY
        } else {
            (2.0 * self.vertex / len).asin()
        }
    }
}

impl Padding {
    /// The largest normal turn over the edges of `hull` ([`Padding::normal_turn`]).
    pub fn largest_normal_turn(&self, hull: &[Vec2]) -> f64 {
        (0..hull.len())
            .map(|e| edge_turn(hull, e, self))
            .fold(0.0, f64::max)
    }
}

/// The normal turn of hull edge `e` (from `h[e]` to `h[e + 1]`).
fn edge_turn(h: &[Vec2], e: usize, pad: &Padding) -> f64 {
    let m = h.len();
    pad.normal_turn((h[(e + 1) % m] - h[e]).norm())
}

/// The padded bound of a walk's pieces (module docs); `end_turn` extends the last piece.
fn padded_of(h: &[Vec2], a: f64, w: &Walk, end_turn: f64, pad: &Padding) -> f64 {
    let m = h.len();
    let delta = pad.relative();
    let a = a + delta;
    // The edge a piece of vertex `v` ends at: `v` clockwise, `v − 1` counter-clockwise.
    let switch_edge = |v: usize| match w.sense {
        Rotation::Ccw => (v + m - 1) % m,
        _ => v,
    };
    let n = w.pieces.len();
    let mut total = 0.0;
    let mut before = 0.0;
    for (k, &(v, from, to)) in w.pieces.iter().enumerate() {
        let r = h[v].norm();
        if delta >= r {
            return f64::INFINITY;
        }
        let own = (delta / r).asin();
        let after = if k + 1 == n {
            end_turn
        } else {
            edge_turn(h, switch_edge(v), pad)
        };
        let t0 = t_of(h[v], from, w.sense);
        let t1 = t0 + (to - from).abs();
        // The first piece starts in the part's own angle (module docs).
        let t0 = if k == 0 { t0 } else { t0 - before - own };
        let t1 = t1 + after + own;
        if !(t0 > 0.0 && t1 < PI && after.is_finite()) {
            return f64::INFINITY;
        }
        total += piece_integral(r - delta, a, t0, t1).0;
        before = after;
    }
    total / pad.angle.cos()
}

/// The guaranteed advance of a head-on push from `psi_start` over the tolerance set `pad`
/// (module docs), and the nominal normal it ends on: `(advance, ψ_final)` as
/// [`super::exact_advance`], which it equals for [`Padding::NONE`].
///
/// # Errors
///
/// As [`super::exact_advance`].
pub fn padded_advance(
    part: &Part,
    psi_start: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<(f64, f64), MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, std::f64::consts::FRAC_PI_2, tol)?;
    if w.pieces.is_empty() {
        return Ok((0.0, w.psi_final));
    }
    let end = edge_turn(h, w.stable_edge, pad);
    Ok((padded_of(h, part.radius(), &w, end, pad), w.psi_final))
}

/// The walk from `w`'s start until the normal `until` faces the fence (see
/// [`super::exact_advance_until`]): `Some(None)` when the start already faces it, `None`
/// when the walk stops (or turns past its start) before.
pub(super) fn truncated(w: &Walk, until: f64, tol: &Tolerances) -> Option<Option<Walk>> {
    let near = |x: f64| angle::diff(x, until).abs() <= 64.0 * tol.angle;
    if near(w.psi_start) && w.pieces.is_empty() {
        return Some(None);
    }
    for (k, &(_, from, to)) in w.pieces.iter().enumerate() {
        let lo = from.min(to);
        let hi = from.max(to);
        // `until` unwrapped next to the piece.
        let u = from + angle::diff(until, from);
        if u >= lo - 64.0 * tol.angle && u <= hi + 64.0 * tol.angle {
            let mut pieces = w.pieces[..k].to_vec();
            let (v, from, _) = w.pieces[k];
            if (u - from).abs() > 0.0 {
                pieces.push((v, from, u));
            }
            return Some(Some(Walk {
                psi_start: w.psi_start,
                psi_final: u,
                sense: w.sense,
                pieces,
                stable_edge: w.stable_edge,
            }));
        }
    }
    None
}

/// [`super::exact_advance_until`] over the tolerance set `pad`: the advance that guarantees
/// the normal `until` has faced the fence on every part and fence within it. The end is
/// extended by the largest normal turn of the part (the edge whose normal `until` is may
/// be any of them).
///
/// # Errors
///
/// As [`super::exact_advance`].
pub fn padded_advance_until(
    part: &Part,
    psi_start: f64,
    until: f64,
    pad: &Padding,
    tol: &Tolerances,
) -> Result<Option<f64>, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, std::f64::consts::FRAC_PI_2, tol)?;
    let Some(partial) = truncated(&w, until, tol) else {
        return Ok(None);
    };
    let Some(partial) = partial.filter(|p| !p.pieces.is_empty()) else {
        return Ok(Some(0.0));
    };
    let end = pad.largest_normal_turn(h);
    Ok(Some(padded_of(h, part.radius(), &partial, end, pad)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::align::{exact_advance, exact_advance_until};
    use crate::testing::rect;
    use approx::assert_relative_eq;

    /// A rectangle pushed onto its long side from 20° off it, one contact: the padded
    /// bound is the integral of `(R − δ) sin t + a'²/((R − δ) sin t)`, summed here by the
    /// midpoint rule, from the start's angle to the end's plus `asin(δ/R)`, over `cos ε`.
    #[test]
    fn one_contact_bound_is_the_padded_integrand_summed() {
        let tol = Tolerances::default();
        let p = rect();
        let pad = Padding {
            cm: 0.4,
            vertex: 0.0,
            angle: 0.01,
        };
        let delta = pad.relative();
        let bottom = 1.5 * PI;
        let psi = bottom - 20f64.to_radians();
        let (got, fin) = padded_advance(&p, psi, &pad, &tol).unwrap();
        assert!((angle::diff(fin, bottom)).abs() < 1e-12);
        // The contact: the corner (−30, −12.5) about the CM (the farthest along ψ), turning
        // clockwise (ψ grows).
        let v = Vec2::new(-30.0, -12.5);
        let (r, gamma) = (v.norm(), v.y.atan2(v.x));
        let t0 = angle::normalize_signed(psi - gamma);
        let t1 = angle::normalize_signed(bottom - gamma) + (delta / r).asin();
        let (rr, aa) = (r - delta, p.radius() + delta);
        let n = 200_000;
        let dt = (t1 - t0) / n as f64;
        let sum: f64 = (0..n)
            .map(|i| {
                let k = rr * (t0 + (i as f64 + 0.5) * dt).sin();
                (k + aa * aa / k) * dt
            })
            .sum();
        assert_relative_eq!(got, sum / pad.angle.cos(), max_relative = 1e-8);
    }

    /// No padding is the exact bound; any padding is more, growing with it.
    #[test]
    fn padding_grows_the_bound_from_the_exact_one() {
        let tol = Tolerances::default();
        let p = rect();
        for psi in [0.1f64, 0.5, 1.2, 2.0, 3.3, 4.4, 5.9] {
            let Ok((exact, fin)) = exact_advance(&p, psi, std::f64::consts::FRAC_PI_2, &tol) else {
                continue;
            };
            let (none, f2) = padded_advance(&p, psi, &Padding::NONE, &tol).unwrap();
            assert_relative_eq!(none, exact, max_relative = 1e-12);
            assert_eq!(fin, f2);
            let mut last = none;
            for d in [0.01, 0.1, 0.5] {
                let pad = Padding {
                    cm: d,
                    vertex: d / 2.0,
                    angle: 0.01,
                };
                let (x, _) = padded_advance(&p, psi, &pad, &tol).unwrap();
                assert!(x > last || exact == 0.0, "ψ {psi}, δ {d}: {x} ≤ {last}");
                last = x;
            }
            let until = exact_advance_until(&p, psi, std::f64::consts::FRAC_PI_2, fin, &tol)
                .unwrap()
                .unwrap();
            let padded = padded_advance_until(&p, psi, fin, &Padding::NONE, &tol)
                .unwrap()
                .unwrap();
            assert_relative_eq!(padded, until, max_relative = 1e-12, epsilon = 1e-12);
        }
    }
}
