//! The part against a fence: its diameter, the hull edge of a resting normal, and whether
//! it leaves a fence's tip cleanly.

use std::f64::consts::PI;

use crate::angle;
use crate::fences::belt::Side;
use crate::geometry::polygon::Part;
use crate::mechanics::align::guaranteed_advance;
use crate::mechanics::error::MechanicsError;
use crate::tol::{Tolerances, FENCE_ANGLE_SAMPLES};

/// The guaranteed belt travel of a fence stated at `beta` on `side` that first meets the part
/// at contact orientation `psi` (relative to the fence as set), for the fence set anywhere
/// within `eps` of `beta`: the exact COR-locus bound
/// ([`crate::mechanics::align::guaranteed_advance`]) at [`FENCE_ANGLE_SAMPLES`] face angles
/// evenly across `[β − ε, β + ε]`, the largest. The bound varies smoothly with the face angle
/// over so small a range; the belt simulation, which sets every fence off its angle by up to
/// `ε`, checks it (`docs/fences.md`, *Distances over the angle tolerance*).
///
/// # Errors
///
/// As [`guaranteed_advance`].
pub fn fence_advance(
    part: &Part,
    psi: f64,
    side: Side,
    beta: f64,
    eps: f64,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let n = FENCE_ANGLE_SAMPLES;
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let b = if n > 1 && eps > 0.0 {
            beta - eps + 2.0 * eps * k as f64 / (n - 1) as f64
        } else {
            beta
        };
        let d = guaranteed_advance(part, angle::normalize(psi), side.alpha(b), tol)?.exact;
        worst = worst.max(d);
        if eps <= 0.0 {
            break;
        }
    }
    Ok(worst)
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
