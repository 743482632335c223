//! Validation of a part's polygon, returning every problem at once (like geo's
//! `Validation`).
//!
//! Checks, in order (later checks are skipped when they cannot be evaluated):
//!
//! 1. at least 3 vertices ([`GeometryError::TooFewVertices`]);
//! 2. finite coordinates of every vertex and of the given CM
//!    ([`GeometryError::NonFiniteVertex`], [`GeometryError::NonFiniteCenterOfMass`]);
//! 3. a size (bounding-box diagonal) that is a finite f64 within
//!    [`crate::tol::MIN_PART_SIZE`]` ..= `[`crate::tol::MAX_PART_SIZE`]
//!    ([`GeometryError::SizeOutOfRange`]); the checks below still run when it is finite;
//! 4. no two vertices within `tol.length · scale` ([`GeometryError::RepeatedVertex`]),
//!    found by sorting on `x`, so `O(n log n)` for parts without clusters;
//! 5. no vertex whose two edges are collinear within `tol.collinear_area · scale²` and
//!    point back on each other ([`GeometryError::Spike`]: zero-width spikes and
//!    backtracking); a collinear vertex *between* its neighbours is allowed (redundant);
//! 6. no two non-adjacent edges touching, crossing or within `tol.length · scale`
//!    ([`GeometryError::SelfIntersection`]), decided with exact orientation predicates
//!    (Shewchuk's, from the `robust` crate), by a sweep along the axis in which the edges
//!    overlap least;
//! 7. area at least [`crate::tol::MIN_AREA_RATIO`]` · scale²` ([`GeometryError::ZeroArea`]);
//! 8. the CM (given, or the centroid of a polygon with area) strictly inside the convex hull,
//!    by more than `tol.length · scale` from every
//!    hull edge ([`GeometryError::CenterOfMassOutsideHull`],
//!    [`GeometryError::CenterOfMassOnHullBoundary`]).
//!
//! `scale` is the diagonal of the vertices' bounding box. Every check runs on the vertices
//! scaled by the power of two that brings `scale` near 1: exact, so the verdicts are those
//! on the file's numbers, and free of overflow and underflow at any representable size.
//!
//! # Edge Cases
//!
//! A polygon that touches itself at a repeated vertex reports the repetition and the
//! touching edges. Nothing here panics, whatever the input.

use crate::geometry::area::signed_area_and_centroid;
use crate::geometry::error::GeometryError;
use crate::geometry::hull::{bbox_diagonal, convex_hull, orientation, Orientation};
use crate::math::Vec2;
use crate::tol::Tolerances;
use crate::tol::{MAX_PART_SIZE, MIN_AREA_RATIO, MIN_PART_SIZE};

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
/// [`crate::geometry::polygon::Part::new`] need not compute it again).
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
    // Every test below runs on the vertices scaled by a power of two, `2^-k`, that brings
    // the bounding-box diagonal near 1: exact, so the predicates decide on the file's own
    // numbers, and nothing overflows or underflows when lengths are squared.
    let Some(scaled) = Scaled::new(vertices) else {
        problems.push(size_problem(vertices));
        return (problems, None);
    };
    if let Some(problem) = size_range_problem(scaled.diagonal) {
        // Geometry checks still run (they are scale-free); the hull is left to `Part::new`,
        // which never gets here.
        problems.push(problem);
    }
    let vertices = &scaled.vertices[..];
    let cm_scaled = cm.map(|c| scaled.apply(c));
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
    for (edge_a, edge_b) in crossings(vertices, eps_len) {
        problems.push(GeometryError::SelfIntersection { edge_a, edge_b });
    }

    // 6. Area (scaled back to the file's units for the message only).
    let (signed, centroid) = signed_area_and_centroid(vertices);
    let area = signed.abs();
    if area.is_nan() || area < MIN_AREA_RATIO * scale * scale {
        problems.push(GeometryError::ZeroArea {
            area: scaled.unscale(scaled.unscale(area)),
            scale: scaled.diagonal,
        });
        if cm.is_none() {
            return (problems, None); // no centroid to check
        }
    }

    // 7. CM strictly inside the hull (a given CM is checked even when the polygon has
    // other problems, as long as the hull has area).
    if !cm_finite {
        return (problems, None);
    }
    // The hull of the scaled vertices: the same indices as on the file's (scaling by a
    // power of two is exact, tolerances included).
    let hull = convex_hull(vertices, tol);
    let m = hull.len();
    if m < 3 {
        return (problems, Some(hull));
    }
    let c = cm_scaled.unwrap_or(centroid);
    let mut worst = (f64::INFINITY, 0usize);
    for k in 0..m {
        let a = vertices[hull[k]];
        let b = vertices[hull[(k + 1) % m]];
        let e = b - a;
        let d = e.perp(&(c - a)) / e.norm(); // > 0 inside (hull is CCW)
                                             // A CM too far away to scale (or to take the cross product with) is outside.
        let d = if d.is_nan() { f64::NEG_INFINITY } else { d };
        if d < worst.0 {
            worst = (d, k);
        }
    }
    let (d, k) = worst;
    let (from_vertex, to_vertex) = (hull[k], hull[(k + 1) % m]);
    if d < -eps_len {
        let distance = if d.is_finite() {
            scaled.unscale(-d)
        } else {
            let given = cm.expect("only a given CM can lie that far");
            (given - scaled.original(vertices[from_vertex])).norm()
        };
        problems.push(GeometryError::CenterOfMassOutsideHull {
            distance,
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

/// Vertices scaled by `2^-k`, the power of two that brings their bounding-box diagonal into
/// `[1, 2)`. Scaling by a power of two is exact (as long as nothing underflows), so every
/// predicate decides on the file's own numbers, and squares of lengths stay near 1.
struct Scaled {
    vertices: Vec<Vec2>,
    /// The bounding-box diagonal in the file's units.
    diagonal: f64,
    /// The exponent `k`.
    exponent: i32,
}

/// `x · 2^e` for any `e` a scaling of f64 values can need, in two exact steps (each factor
/// is a normal number).
fn times_pow2(x: f64, e: i32) -> f64 {
    let half = e / 2;
    x * 2f64.powi(half) * 2f64.powi(e - half)
}

impl Scaled {
    /// `None` when the diagonal of the bounding box is not a finite f64.
    fn new(vertices: &[Vec2]) -> Option<Scaled> {
        let (lo, hi) = bounding_box(vertices);
        let diagonal = (hi.x - lo.x).hypot(hi.y - lo.y);
        if !diagonal.is_finite() {
            return None;
        }
        let exponent = if diagonal > 0.0 {
            diagonal.log2().floor() as i32
        } else {
            0
        };
        Some(Scaled {
            vertices: vertices
                .iter()
                .map(|v| Vec2::new(times_pow2(v.x, -exponent), times_pow2(v.y, -exponent)))
                .collect(),
            diagonal,
            exponent,
        })
    }

    /// A point in the scaled frame (may overflow to infinity for a far-away point).
    fn apply(&self, p: Vec2) -> Vec2 {
        Vec2::new(
            times_pow2(p.x, -self.exponent),
            times_pow2(p.y, -self.exponent),
        )
    }

    /// A scaled length in the file's units.
    fn unscale(&self, length: f64) -> f64 {
        times_pow2(length, self.exponent)
    }

    /// A scaled point in the file's units.
    fn original(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.unscale(p.x), self.unscale(p.y))
    }
}

/// The corners `(lo, hi)` of the bounding box of a non-empty point list.
fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// The problem of vertices whose bounding box has no finite diagonal: the span, computed
/// on halved coordinates, exceeds the largest f64.
fn size_problem(vertices: &[Vec2]) -> GeometryError {
    let (lo, hi) = bounding_box(vertices);
    let half = ((hi.x / 2.0 - lo.x / 2.0).hypot(hi.y / 2.0 - lo.y / 2.0)).min(f64::MAX / 2.0);
    GeometryError::SizeOutOfRange {
        span: half * 2.0,
        min: MIN_PART_SIZE,
        max: MAX_PART_SIZE,
    }
}

/// The problem of a part whose size (bounding-box diagonal) lies outside
/// [`MIN_PART_SIZE`]` ..= `[`MAX_PART_SIZE`], if it does.
fn size_range_problem(diagonal: f64) -> Option<GeometryError> {
    (diagonal > 0.0 && !(MIN_PART_SIZE..=MAX_PART_SIZE).contains(&diagonal)).then_some(
        GeometryError::SizeOutOfRange {
            span: diagonal,
            min: MIN_PART_SIZE,
            max: MAX_PART_SIZE,
        },
    )
}

/// The sign of the orientation of `a → b → c`, exact (Shewchuk's adaptive predicate).
fn orient_exact(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let p = |v: Vec2| robust::Coord { x: v.x, y: v.y };
    robust::orient2d(p(a), p(b), p(c))
}

/// Pairs `(e, f)`, `e < f`, of non-adjacent edges that touch, cross, or come within
/// `eps_len` of each other, sorted.
///
/// A sweep along the axis in which the edges overlap least (the sum of the edges' extents
/// over the polygon's extent): each edge is tested only against the edges whose widened
/// extents overlap its own in that axis, then by bounding box, then exactly.
fn crossings(vertices: &[Vec2], eps_len: f64) -> Vec<(usize, usize)> {
    let n = vertices.len();
    let (lo, hi) = bounding_box(vertices);
    let (mut run_x, mut run_y) = (0.0, 0.0);
    for e in 0..n {
        let d = vertices[(e + 1) % n] - vertices[e];
        run_x += d.x.abs();
        run_y += d.y.abs();
    }
    let sweep_x = run_x * (hi.y - lo.y) <= run_y * (hi.x - lo.x);
    // Edge boxes [along lo, along hi, across lo, across hi], widened by the length tolerance.
    let bbox: Vec<[f64; 4]> = (0..n)
        .map(|e| {
            let (a, b) = (vertices[e], vertices[(e + 1) % n]);
            let (a, b) = if sweep_x { (a, b) } else { (a.yx(), b.yx()) };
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
    let mut found = Vec::new();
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
            if segments_touch(a, b, c, d, eps_len) {
                found.push((e.min(f), e.max(f)));
            }
        }
        active.push(e);
    }
    found.sort_unstable();
    found
}

/// Whether the closed segments `ab` and `cd` share a point (decided exactly) or come
/// within `eps_len` of each other (two points that close are the same point).
fn segments_touch(a: Vec2, b: Vec2, c: Vec2, d: Vec2, eps_len: f64) -> bool {
    let o1 = orient_exact(a, b, c);
    let o2 = orient_exact(a, b, d);
    let o3 = orient_exact(c, d, a);
    let o4 = orient_exact(c, d, b);
    let opposite = |s: f64, t: f64| (s > 0.0 && t < 0.0) || (s < 0.0 && t > 0.0);
    if opposite(o1, o2) && opposite(o3, o4) {
        return true;
    }
    // Exactly collinear with a segment: on it when within its bounding box.
    let within = |p: Vec2, q: Vec2, r: Vec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    if (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
    {
        return true;
    }
    // Disjoint: the nearest points are an endpoint and the other segment.
    point_segment_distance(c, a, b) <= eps_len
        || point_segment_distance(d, a, b) <= eps_len
        || point_segment_distance(a, c, d) <= eps_len
        || point_segment_distance(b, c, d) <= eps_len
}

/// The distance from `p` to the closed segment `ab`.
pub(crate) fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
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

    #[test]
    fn huge_and_tiny_squares_get_only_the_size_problem() {
        for side in [1e308, 1e300, 1e-300, 1e-308, 1e-320] {
            let p = check(&[(0., 0.), (side, 0.), (side, side), (0., side)], None);
            assert_eq!(p.len(), 1, "{side}: {p:?}");
            assert!(
                matches!(p[0], GeometryError::SizeOutOfRange { span, .. } if span > side),
                "{side}: {p:?}"
            );
        }
    }

    #[test]
    fn a_span_beyond_the_largest_f64_is_refused() {
        let p = check(&[(-1e308, 0.), (1e308, 0.), (0., 1e308)], None);
        assert_eq!(
            p,
            vec![GeometryError::SizeOutOfRange {
                span: f64::MAX,
                min: MIN_PART_SIZE,
                max: MAX_PART_SIZE
            }]
        );
    }

    #[test]
    fn verdicts_do_not_depend_on_the_size() {
        let bow = [(0., 0.), (1., 1.), (1., 0.), (0., 1.)];
        let spike = [(0., 0.), (2., 0.), (1., 0.), (1., 1.)];
        for side in [1e-300, 1e-40, 1.0, 1e40, 1e300] {
            let at = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
                v.iter().map(|&(x, y)| (x * side, y * side)).collect()
            };
            let p = check(&at(&bow), None);
            assert!(
                p.contains(&GeometryError::SelfIntersection {
                    edge_a: 0,
                    edge_b: 2
                }),
                "{side}: {p:?}"
            );
            assert!(check(&at(&spike), None).contains(&GeometryError::Spike { vertex: 1 }));
            let cm = Some((0.5 * side, 0.0));
            assert!(check(&at(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)]), cm)
                .iter()
                .any(|e| matches!(e, GeometryError::CenterOfMassOnHullBoundary { .. })));
        }
    }
}
