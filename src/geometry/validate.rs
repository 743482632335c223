//! Validation of a part's polygon, returning every problem at once (like geo's
//! `Validation`).
//!
//! Checks, in order (later checks are skipped when they cannot be evaluated):
//!
//! 1. at least 3 vertices ([`GeometryError::TooFewVertices`]);
//! 2. finite coordinates of every vertex and of the given CM
//!    ([`GeometryError::NonFiniteVertex`], [`GeometryError::NonFiniteCenterOfMass`]);
//! 3. no two vertices within `tol.length · scale` ([`GeometryError::RepeatedVertex`]),
//!    found by sorting on `x`, so `O(n log n)` for parts without clusters;
//! 4. no vertex whose two edges are collinear within `tol.collinear_area · scale²` and
//!    point back on each other ([`GeometryError::Spike`]: zero-width spikes and
//!    backtracking); a collinear vertex *between* its neighbours is allowed (redundant);
//! 5. no two non-adjacent edges touching or crossing ([`GeometryError::SelfIntersection`]),
//!    by a sweep over edges sorted by their smallest `x`;
//! 6. area at least [`crate::tol::MIN_AREA_RATIO`]` · scale²` ([`GeometryError::ZeroArea`]);
//! 7. the CM (given, or the centroid of a polygon with area) strictly inside the convex hull,
//!    by more than `tol.length · scale` from every
//!    hull edge ([`GeometryError::CenterOfMassOutsideHull`],
//!    [`GeometryError::CenterOfMassOnHullBoundary`]).
//!
//! `scale` is the diagonal of the vertices' bounding box.
//!
//! # Edge Cases
//!
//! A polygon that touches itself at a repeated vertex reports the repetition and the
//! touching edges. Nothing here panics, whatever the input.

use crate::geometry::hull::{bbox_diagonal, convex_hull, orientation, Orientation};
use crate::geometry::polygon::signed_area_and_centroid;
use crate::geometry::GeometryError;
use crate::tol::MIN_AREA_RATIO;
use crate::{Tolerances, Vec2};

/// Every problem of the polygon `vertices` with optional CM (default: the area centroid).
/// An empty list means the part is valid.
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::{validate::validate, GeometryError}, Tolerances, Vec2};
/// // A bow tie: edges 0 and 2 cross.
/// let v = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)];
/// let v: Vec<Vec2> = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
/// let problems = validate(&v, None, &Tolerances::default());
/// assert!(problems.contains(&GeometryError::SelfIntersection { edge_a: 0, edge_b: 2 }));
/// ```
pub fn validate(vertices: &[Vec2], cm: Option<Vec2>, tol: &Tolerances) -> Vec<GeometryError> {
    validate_with_hull(vertices, cm, tol).0
}

/// [`validate`], also returning the convex hull's indices when it was computed (so that
/// [`crate::geometry::Part::new`] need not compute it again).
pub(crate) fn validate_with_hull(
    vertices: &[Vec2],
    cm: Option<Vec2>,
    tol: &Tolerances,
) -> (Vec<GeometryError>, Option<Vec<usize>>) {
    let mut problems = Vec::new();
    let n = vertices.len();
    if n < 3 {
        problems.push(GeometryError::TooFewVertices { count: n });
    }
    let mut finite = true;
    for (i, v) in vertices.iter().enumerate() {
        if !(v.x.is_finite() && v.y.is_finite()) {
            problems.push(GeometryError::NonFiniteVertex { vertex: i });
            finite = false;
        }
    }
    let cm_finite = cm.is_none_or(|c| c.x.is_finite() && c.y.is_finite());
    if !cm_finite {
        problems.push(GeometryError::NonFiniteCenterOfMass);
    }
    if n < 3 || !finite {
        return (problems, None);
    }
    let scale = bbox_diagonal(vertices);
    let eps_len = tol.length * scale;
    let eps_area = tol.collinear_area * scale * scale;

    // 3. Repeated vertices.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| vertices[i].x.total_cmp(&vertices[j].x));
    let mut repeated = vec![false; n];
    for a in 0..n {
        let i = order[a];
        for &j in &order[a + 1..] {
            if vertices[j].x - vertices[i].x > eps_len {
                break;
            }
            if (vertices[j] - vertices[i]).norm() <= eps_len {
                problems.push(GeometryError::RepeatedVertex {
                    first: i.min(j),
                    second: i.max(j),
                });
                repeated[i] = true;
                repeated[j] = true;
            }
        }
    }

    // 4. Spikes (collinear backtracking).
    for i in 0..n {
        let p = vertices[(i + n - 1) % n];
        let v = vertices[i];
        let q = vertices[(i + 1) % n];
        if (v - p).norm() <= eps_len || (q - v).norm() <= eps_len {
            continue; // reported as repeated
        }
        if orientation(p, v, q, eps_area) == Orientation::Degenerate && (v - p).dot(&(q - v)) < 0.0
        {
            problems.push(GeometryError::Spike { vertex: i });
        }
    }

    // 5. Self-intersections of non-adjacent edges.
    // Edge bounding boxes, widened by the length tolerance.
    let bbox: Vec<[f64; 4]> = (0..n)
        .map(|e| {
            let (a, b) = (vertices[e], vertices[(e + 1) % n]);
            [
                a.x.min(b.x) - eps_len,
                a.x.max(b.x) + eps_len,
                a.y.min(b.y) - eps_len,
                a.y.max(b.y) + eps_len,
            ]
        })
        .collect();
    let mut edges: Vec<usize> = (0..n).collect();
    edges.sort_by(|&a, &b| bbox[a][0].total_cmp(&bbox[b][0]));
    let mut active: Vec<usize> = Vec::new();
    let mut crossings = Vec::new();
    for &e in &edges {
        let [lo, _, ylo, yhi] = bbox[e];
        active.retain(|&f| bbox[f][1] >= lo);
        for &f in &active {
            let adjacent = (e + 1) % n == f || (f + 1) % n == e;
            if adjacent || bbox[f][2] > yhi || bbox[f][3] < ylo {
                continue;
            }
            let (a, b) = (vertices[e], vertices[(e + 1) % n]);
            let (c, d) = (vertices[f], vertices[(f + 1) % n]);
            if segments_touch(a, b, c, d, eps_area) {
                crossings.push((e.min(f), e.max(f)));
            }
        }
        active.push(e);
    }
    crossings.sort_unstable();
    for (edge_a, edge_b) in crossings {
        problems.push(GeometryError::SelfIntersection { edge_a, edge_b });
    }

    // 6. Area.
    let (signed, centroid) = signed_area_and_centroid(vertices);
    let area = signed.abs();
    if area.is_nan() || area < MIN_AREA_RATIO * scale * scale {
        problems.push(GeometryError::ZeroArea { area, scale });
        if cm.is_none() {
            return (problems, None); // no centroid to check
        }
    }

    // 7. CM strictly inside the hull (a given CM is checked even when the polygon has
    // other problems, as long as the hull has area).
    if !cm_finite {
        return (problems, None);
    }
    let c = cm.unwrap_or(centroid);
    let hull = convex_hull(vertices, tol);
    let m = hull.len();
    if m < 3 {
        return (problems, Some(hull));
    }
    let mut worst = (f64::INFINITY, 0usize);
    for k in 0..m {
        let a = vertices[hull[k]];
        let b = vertices[hull[(k + 1) % m]];
        let e = b - a;
        let d = e.perp(&(c - a)) / e.norm(); // > 0 inside (hull is CCW)
        if d < worst.0 {
            worst = (d, k);
        }
    }
    let (d, k) = worst;
    let (from_vertex, to_vertex) = (hull[k], hull[(k + 1) % m]);
    if d < -eps_len {
        problems.push(GeometryError::CenterOfMassOutsideHull {
            distance: -d,
            from_vertex,
            to_vertex,
        });
    } else if d <= eps_len {
        problems.push(GeometryError::CenterOfMassOnHullBoundary {
            from_vertex,
            to_vertex,
        });
    }
    (problems, Some(hull))
}

/// Whether the closed segments `ab` and `cd` share a point (degenerate orientations count
/// as touching when the point lies within the segment's extent).
fn segments_touch(a: Vec2, b: Vec2, c: Vec2, d: Vec2, eps_area: f64) -> bool {
    let o1 = orientation(a, b, c, eps_area);
    let o2 = orientation(a, b, d, eps_area);
    let o3 = orientation(c, d, a, eps_area);
    let o4 = orientation(c, d, b, eps_area);
    let proper = o1 != o2
        && o3 != o4
        && o1 != Orientation::Degenerate
        && o2 != Orientation::Degenerate
        && o3 != Orientation::Degenerate
        && o4 != Orientation::Degenerate;
    if proper {
        return true;
    }
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        // r collinear with pq: within its bounding box?
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (o1 == Orientation::Degenerate && on(a, b, c))
        || (o2 == Orientation::Degenerate && on(a, b, d))
        || (o3 == Orientation::Degenerate && on(c, d, a))
        || (o4 == Orientation::Degenerate && on(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Vec2> {
        v.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
    }

    fn check(v: &[(f64, f64)], cm: Option<(f64, f64)>) -> Vec<GeometryError> {
        validate(
            &pts(v),
            cm.map(|(x, y)| Vec2::new(x, y)),
            &Tolerances::default(),
        )
    }

    #[test]
    fn valid_square_has_no_problems() {
        assert!(check(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)], None).is_empty());
    }

    #[test]
    fn every_problem_is_reported_at_once() {
        // Repeated vertex 1/2, and a CM far outside.
        let p = check(
            &[(0., 0.), (1., 0.), (1., 0.), (1., 1.), (0., 1.)],
            Some((5.0, 5.0)),
        );
        assert!(p.contains(&GeometryError::RepeatedVertex {
            first: 1,
            second: 2
        }));
        assert!(p
            .iter()
            .any(|e| matches!(e, GeometryError::CenterOfMassOutsideHull { .. })));
    }

    #[test]
    fn bad_classes_each_give_their_error() {
        assert_eq!(
            check(&[(0., 0.), (1., 0.)], None),
            vec![GeometryError::TooFewVertices { count: 2 }]
        );
        assert!(check(&[(0., 0.), (f64::NAN, 0.), (1., 1.)], None)
            .contains(&GeometryError::NonFiniteVertex { vertex: 1 }));
        assert!(check(&[(0., 0.), (2., 0.), (1., 0.), (1., 1.)], None)
            .contains(&GeometryError::Spike { vertex: 1 }));
        assert!(check(&[(0., 0.), (1., 0.), (2., 0.)], None)
            .iter()
            .any(|e| matches!(e, GeometryError::ZeroArea { .. })));
        assert!(
            check(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)], Some((1.0, 0.0)))
                .iter()
                .any(|e| matches!(e, GeometryError::CenterOfMassOnHullBoundary { .. }))
        );
        assert!(check(
            &[(0., 0.), (2., 0.), (2., 2.), (0., 2.)],
            Some((f64::INFINITY, 0.0))
        )
        .contains(&GeometryError::NonFiniteCenterOfMass));
    }

    #[test]
    fn collinear_vertex_inside_an_edge_is_allowed() {
        assert!(check(&[(0., 0.), (1., 0.), (2., 0.), (2., 1.), (0., 1.)], None).is_empty());
    }
}
