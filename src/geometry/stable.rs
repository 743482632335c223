//! Push-stable edges and squeeze-stable orientations.
//!
//! A hull edge is *push-stable* when the CM projects strictly inside it: with the edge's
//! endpoints `A`, `B` about the CM and `ê = (B − A)/|B − A|`, the foot of the perpendicular
//! from the CM is at distance `−A·ê` from `A` and `B·ê` from `B`; both must be positive.
//! This is exactly a local minimum of the radius function at the edge's outward normal
//! (left slope `A·ê < 0`, right slope `B·ê > 0`; see [`crate::geometry::radius`]).
//!
//! The *margin* of a stable edge is `min(−A·ê, B·ê)`, the distance from the foot to the
//! nearer end; its *angular margin* `atan(margin / h)`, with `h = ρ(n)` the edge's distance
//! from the CM, is the angle the part may tip about that end before the CM passes over it.
//! The *capture range* is the interval of `ψ` (between the neighbouring local maxima of `ρ`)
//! from which a push settles on the edge.
//!
//! A squeeze-stable orientation is a local minimum of the width function `w`, with its
//! capture range between the neighbouring maxima of `w`.
//!
//! Edges whose well is shallower than [`crate::tol::MIN_WELL_DEPTH_RATIO`]` · a` (a CM
//! projecting within a hair of an edge's end) are not reported: they are merged away with
//! their neighbouring maximum, exactly as the push function merges them. A part with
//! rotational symmetry of order `k` has them merged with their images (the width function
//! with order `k` or `2k`, whichever is even, since it also has period π), so what is
//! reported keeps the symmetry; the last well of each turn of `2π/k` is kept however
//! shallow (a fine regular polygon keeps all its wells), and the knife-edge check
//! ([`crate::action::robust`]) then refuses to plan on it.
//!
//! All angles are part-frame directions of outward normals (radians).

use std::f64::consts::TAU;

use crate::angle;
use crate::geometry::{
    polygon::Part, radius::CriticalPoint, radius::Extremum, radius::PiecewiseSinusoid,
};
use crate::tol::{Tolerances, MIN_WELL_DEPTH_RATIO};

/// A push-stable hull edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StableEdge {
    /// Hull edge index `k` (from `hull()[k]` to `hull()[k + 1]`).
    pub hull_edge: usize,
    /// The edge's end vertices as indices into the given vertex list.
    pub vertices: (usize, usize),
    /// Outward normal direction in the part frame, in `[0, 2π)`.
    pub normal: f64,
    /// Distance from the CM to the edge's line (`ρ(normal)`).
    pub height: f64,
    /// Distance from the CM's foot on the edge to the nearer end (> 0).
    pub margin: f64,
    /// `atan(margin / height)`, radians.
    pub angular_margin: f64,
    /// Capture range `(from, to)`, radians, unwrapped so that `from < normal < to` when
    /// `normal` is unwrapped alike (`from` may be negative).
    pub capture: (f64, f64),
}

/// A squeeze-stable orientation (a local minimum of the width function).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqueezeStable {
    /// The direction `ψ` (outward normal facing one jaw), in `[0, 2π)`.
    pub normal: f64,
    /// The width there.
    pub width: f64,
    /// Capture range `(from, to)`, as for [`StableEdge::capture`].
    pub capture: (f64, f64),
}

/// The minima of `f` with their capture ranges `(min, from, to)`, unwrapped so that
/// `from < min.angle < to`, the min's angle normalized to `[0, 2π)` and the range shifted
/// alike.
pub(crate) fn minima_with_capture(crit: &[CriticalPoint]) -> Vec<(CriticalPoint, f64, f64)> {
    let n = crit.len();
    let mut out = Vec::new();
    for (k, c) in crit.iter().enumerate() {
        if c.kind != Extremum::Min || n < 2 {
            continue;
        }
        let prev = if k == 0 {
            crit[n - 1].angle - TAU
        } else {
            crit[k - 1].angle
        };
        let next = if k + 1 == n {
            crit[0].angle + TAU
        } else {
            crit[k + 1].angle
        };
        let a = angle::normalize(c.angle);
        let shift = a - c.angle;
        let mut cc = *c;
        cc.angle = a;
        out.push((cc, prev + shift, next + shift));
    }
    out
}

/// The push-stable edges of a part, in order of their normals from the radius function's
/// start.
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::{stable::push_stable_edges, Part}, Tolerances, Vec2};
/// let v = [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)];
/// let tol = Tolerances::default();
/// let p = Part::new("t", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// // The CM (4/3, 1) projects inside the two legs and the hypotenuse: all three are stable.
/// assert_eq!(push_stable_edges(&p, &tol).len(), 3);
/// ```
pub fn push_stable_edges(part: &Part, tol: &Tolerances) -> Vec<StableEdge> {
    let rho = part.radius_function();
    push_stable_edges_from(part, &rho, &push_critical_points(part, &rho, tol))
}

/// The critical points of `part`'s radius function `rho` that its push function and
/// push-stable edges are built from: wells shallower than `MIN_WELL_DEPTH_RATIO · a` are
/// merged away with their images under the part's rotational symmetry (module docs).
pub(crate) fn push_critical_points(
    part: &Part,
    rho: &PiecewiseSinusoid,
    tol: &Tolerances,
) -> Vec<CriticalPoint> {
    rho.critical_points_symmetric(
        tol.angle,
        MIN_WELL_DEPTH_RATIO * part.radius(),
        part.symmetry_order(tol),
        tol.length * part.radius(),
    )
}

/// The critical points of `part`'s width function `w` that its squeeze function and
/// squeeze-stable orientations are built from, as [`push_critical_points`]; the symmetry
/// order is the part's or twice it, whichever is even (`w` has period π too), and values
/// match within twice the radius function's tolerance (`w` is a sum of two of its values).
pub(crate) fn squeeze_critical_points(
    part: &Part,
    w: &PiecewiseSinusoid,
    tol: &Tolerances,
) -> Vec<CriticalPoint> {
    let k = part.symmetry_order(tol);
    w.critical_points_symmetric(
        tol.angle,
        MIN_WELL_DEPTH_RATIO * part.radius(),
        if k % 2 == 0 { k } else { 2 * k },
        2.0 * tol.length * part.radius(),
    )
}

/// [`push_stable_edges`] from an already computed radius function `rho` of `part` and its
/// critical points `crit` (as [`PiecewiseSinusoid::critical_points`] returns them).
pub(crate) fn push_stable_edges_from(
    part: &Part,
    rho: &PiecewiseSinusoid,
    crit: &[CriticalPoint],
) -> Vec<StableEdge> {
    let hull = part.hull();
    let m = hull.len();
    minima_with_capture(crit)
        .into_iter()
        .filter(|(c, _, _)| c.at_kink)
        .map(|(c, from, to)| {
            let k = rho.pieces[c.piece].support;
            let (a, b) = (hull[k], hull[(k + 1) % m]);
            let e = (b - a).normalize();
            let margin = (-a.dot(&e)).min(b.dot(&e));
            let height = c.value;
            StableEdge {
                hull_edge: k,
                vertices: (part.hull_indices()[k], part.hull_indices()[(k + 1) % m]),
                normal: c.angle,
                height,
                margin,
                angular_margin: margin.atan2(height),
                capture: (from, to),
            }
        })
        .collect()
}

/// The squeeze-stable orientations: the local minima of the width function over the whole
/// circle (each appears with its opposite, `ψ + π`).
pub fn squeeze_stable_orientations(part: &Part, tol: &Tolerances) -> Vec<SqueezeStable> {
    let w: PiecewiseSinusoid = part.diameter_function(tol);
    squeeze_stable_from(&squeeze_critical_points(part, &w, tol))
}

/// [`squeeze_stable_orientations`] from the width function's critical points.
pub(crate) fn squeeze_stable_from(crit: &[CriticalPoint]) -> Vec<SqueezeStable> {
    minima_with_capture(crit)
        .into_iter()
        .map(|(c, from, to)| SqueezeStable {
            normal: c.angle,
            width: c.value,
            capture: (from, to),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rectangle_edges_margins_by_hand() {
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
        let p = crate::geometry::polygon::test_part("r", &v, &tol);
        let e = push_stable_edges(&p, &tol);
        assert_eq!(e.len(), 4);
        for s in &e {
            // Long edges: height 10, margin 20; short edges: height 20, margin 10.
            if s.height < 15.0 {
                assert_relative_eq!(s.margin, 20.0, epsilon = 1e-9);
            } else {
                assert_relative_eq!(s.margin, 10.0, epsilon = 1e-9);
            }
            let want = if s.height < 15.0 {
                2f64.atan()
            } else {
                0.5f64.atan()
            };
            assert_relative_eq!(s.angular_margin, want, epsilon = 1e-9);
        }
    }
}
