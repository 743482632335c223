//! The part against a fence: its diameter, the hull edge of a resting normal, and whether
//! it leaves a fence's tip cleanly.

use std::f64::consts::PI;

use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::geometry::polygon::Part;
use crate::mechanics::align::{padded_advance, Padding};
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

/// The guaranteed belt travel of a fence stated at `beta` on `side` that first meets the part
/// at contact orientation `psi` (relative to the fence as set), for the fence set anywhere
/// within `eps` of `beta` and every part within `pt` of the drawing.
///
/// A frictionless face pushes only along its normal, so the part's motion depends on the
/// fence's advance along its normal alone: the exact COR-locus bound of a face at angle `α`
/// to its motion is the head-on bound `D` over `sin α` (the tests compare it with
/// [`crate::mechanics::align::guaranteed_advance`] at slanted faces). The travel is
/// therefore the padded head-on bound ([`padded_advance`]: an over-estimate over every CM
/// within `pt.cm` and every vertex within `pt.vertex`) over the smallest `sin α` of the
/// face angles `[β − ε, β + ε]` (at one of its ends: `sin` is concave on `(0, π)`). The belt
/// simulation, which sets every fence off its angle by up to `ε`, checks it
/// (`docs/fences.md`, *Distances over the angle tolerance*), and `tests/it/fences_tolerance.rs`
/// simulates parts moved within `pt`.
///
/// # Errors
///
/// As [`padded_advance`]; [`MechanicsError::InvalidParameter`] for a face angle interval that
/// reaches `0` or `180°`.
pub fn fence_advance(
    part: &Part,
    psi: f64,
    side: Side,
    (beta, eps): (f64, f64),
    pt: &PartTolerances,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let sin = [beta - eps, beta + eps]
        .iter()
        .map(|&b| side.alpha(b).sin())
        .fold(f64::INFINITY, f64::min);
    if sin.is_nan() || sin <= 0.0 {
        return Err(MechanicsError::InvalidParameter {
            name: "fence angle",
            requirement: "within its tolerance strictly between 0 and 180 degrees",
            value: beta,
        });
    }
    let pad = Padding {
        cm: pt.cm,
        vertex: pt.vertex,
        angle: 0.0,
    };
    let (d, _) = padded_advance(part, angle::normalize(psi), &pad, tol)?;
    Ok(d / sin)
}

/// The part's diameter: the largest distance between two hull vertices.
pub fn diameter(part: &Part) -> f64 {
    let h = part.hull();
    let mut d: f64 = 0.0;
    for (i, p) in h.iter().enumerate() {
        for q in &h[i + 1..] {
            d = d.max((p - q).norm());
        }
    }
    d
}

/// Whether the part leaves the tip of a fence at angle `beta` from its stable hull edge
/// `edge` without the tip catching the next edge (`docs/fences.md`: the hull's interior angle at
/// the trailing end `A` below `180° − β`), with `margin` radians to spare.
pub fn releases_cleanly(part: &Part, edge: usize, side: Side, beta: f64, margin: f64) -> bool {
    beta + margin < release_limit(part, edge, side)
}

/// The fence angle (radians) below which the part leaves a fence on `side` from its hull
/// edge `edge` without the tip catching the next edge: `180°` minus the hull's interior
/// angle at the edge's trailing end ([`releases_cleanly`]).
pub fn release_limit(part: &Part, edge: usize, side: Side) -> f64 {
    let h = part.hull();
    let m = h.len();
    // Left rail: the counter-clockwise edge runs from the leading end to the trailing end.
    let a_idx = match side {
        Side::Left => (edge + 1) % m,
        Side::Right => edge,
    };
    let prev = h[(a_idx + m - 1) % m];
    let next = h[(a_idx + 1) % m];
    let p = h[a_idx];
    let u = prev - p;
    let v = next - p;
    let interior = u.y.atan2(u.x) - v.y.atan2(v.x);
    PI - angle::normalize(interior)
}

/// The hull edge whose outward normal (part frame) is `normal`, if any.
pub fn edge_of_normal(part: &Part, normal: f64, tol: f64) -> Option<usize> {
    let h = part.hull();
    (0..h.len())
        .find(|&k| angle::diff(crate::geometry::hull::edge_normal(h, k), normal).abs() <= tol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::align::guaranteed_advance;
    use crate::testing::rect;

    const EXACT: PartTolerances = PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    };

    fn l_part() -> Part {
        let v = [
            (0.0, 0.0),
            (40.0, 0.0),
            (40.0, 10.0),
            (10.0, 10.0),
            (10.0, 30.0),
            (0.0, 30.0),
        ];
        let verts = v
            .iter()
            .map(|&(x, y)| crate::math::Vec2::new(x, y))
            .collect();
        Part::new("l", "mm", verts, None, &Tolerances::default()).unwrap()
    }

    #[test]
    fn the_travel_is_the_slanted_exact_bound_for_an_exact_part() {
        let tol = Tolerances::default();
        for p in [rect(), l_part()] {
            for side in [Side::Left, Side::Right] {
                for beta_deg in [15.0f64, 35.0, 60.0, 80.0] {
                    let beta = beta_deg.to_radians();
                    for k in 0..24 {
                        let psi = 0.1 + k as f64 * std::f64::consts::TAU / 24.0;
                        let slanted = guaranteed_advance(&p, psi, side.alpha(beta), &tol)
                            .unwrap()
                            .exact;
                        let ours = fence_advance(&p, psi, side, (beta, 0.0), &EXACT, &tol).unwrap();
                        approx::assert_relative_eq!(ours, slanted, max_relative = 1e-9);
                    }
                }
            }
        }
    }

    #[test]
    fn the_travel_covers_every_face_angle_and_grows_with_the_part_tolerances() {
        let tol = Tolerances::default();
        let p = l_part();
        let (beta, eps) = (40f64.to_radians(), 0.5f64.to_radians());
        let loose = PartTolerances {
            cm: 0.3,
            vertex: 0.05,
        };
        for k in 0..24 {
            let psi = 0.1 + k as f64 * std::f64::consts::TAU / 24.0;
            let ours = fence_advance(&p, psi, Side::Right, (beta, eps), &EXACT, &tol).unwrap();
            for j in 0..=8 {
                let b = beta - eps + 2.0 * eps * j as f64 / 8.0;
                let slanted = guaranteed_advance(&p, psi, b, &tol).unwrap().exact;
                assert!(
                    ours >= slanted * (1.0 - 1e-12),
                    "{psi}: {ours} < {slanted} at {b}"
                );
            }
            let padded = fence_advance(&p, psi, Side::Right, (beta, eps), &loose, &tol).unwrap();
            assert!(padded >= ours, "{psi}: {padded} < {ours}");
        }
    }

    #[test]
    fn a_face_angle_interval_reaching_the_belt_direction_is_refused() {
        let tol = Tolerances::default();
        let e = fence_advance(&rect(), 0.3, Side::Left, (0.001, 0.002), &EXACT, &tol);
        assert!(e.is_err());
    }
}
