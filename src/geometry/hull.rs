//! Convex hull by Andrew's monotone chain.
//!
//! Own implementation rather than parry2d's: the part model needs the hull as *indices* into
//! the given vertex list (to name vertices in messages and to map stable edges back to the
//! file), it needs collinear points dropped under the crate's own relative
//! [`Tolerances::collinear_area`], and a deterministic start (the lexicographically smallest
//! vertex), so that the hull, and everything derived from it, does not depend on the order or
//! winding of the input.
//!
//! # Why not `parry2d_f64::transformation::convex_hull_idx`
//!
//! parry 0.25's `convex_hull_idx` (quickhull, the same function as `convex_hull2_idx`) was
//! compared with [`convex_hull`] on every part in `parts/` and on 2,000 each of random convex
//! polygons, random star-shaped non-convex ones, rectangles with extra points on their edges,
//! polygons with near-duplicate vertices (offset by `1e-12`) and integer grids (exact
//! duplicates and exactly collinear points). It does not give the same hull vertices in the
//! same order, for four reasons (each was shown by a test that called parry 0.25; it was
//! dropped with the dev-dependency, which cost about 200 s of CPU in every fresh test build,
//! and [`convex_hull`] is now checked against a brute-force definition instead):
//!
//! * **Start vertex.** parry starts at the first surviving facet of its quickhull, often
//!   its initial support point along `+x` (the first vertex of largest `x`), not at the
//!   lexicographically smallest vertex: the unit square listed from
//!   `(1, 1)` gives `[0, 1, 2, 3]` from parry and `[2, 3, 0, 1]` here. On `parts/`, 4 of the
//!   12 hulls (`five-sided`, `t-part`, `gear-24`, `blob-1000`) start elsewhere; on the
//!   random convex polygons, 89 %. The orientation (counter-clockwise) is the same.
//! * **Exactly collinear points.** parry keeps some of them: in `[(0, 1), (0, 0), (2, 0),
//!   (0, 2)]` the point `(0, 1)` lies on the edge from `(0, 2)` to `(0, 0)`, and parry returns
//!   `[2, 3, 0, 1]` where this hull returns `[1, 2, 3]`. Which collinear points parry keeps
//!   depends on the order in which quickhull meets them (on the integer grids, 45 % of the
//!   hulls have a different vertex set).
//! * **Tolerance.** parry drops a point only within an *absolute* distance `100 ε ≈ 2.2e-14`
//!   of an edge, whatever the part's size; this hull uses the relative area tolerance
//!   `collinear_area · scale²`. `(5, −1e-12)` below the edge from `(0, 0)` to `(10, 0)` is a
//!   hull vertex for parry and collinear here; near-duplicate vertices likewise become
//!   extra hull vertices (56 % of those polygons differ in their vertex set), and one of the
//!   2,000 random convex polygons differs too (three nearly collinear vertices within 0.01
//!   of each other on a circle of radius 10: the middle one is within the relative
//!   tolerance here, outside parry's absolute one).
//! * **Degenerate input.** parry panics ("Failed to build the 2d convex hull of this point
//!   cloud") when there are fewer than two distinct points; this hull returns them, and
//!   validation reports the problem (no panics on user input).
//!
//! Exact agreement held on 8 of the 12 parts only. Rotating parry's result to the
//! lexicographically smallest start would fix the first point, not the others: the
//! collinear-point and tolerance differences change the hull's vertex set, hence the stable
//! edges and plans of parts with such vertices, so parry's hull cannot be a drop-in
//! replacement with bit-identical results. The current hull stays.
//!
//! `O(n log n)`; the orientation test is the exact-sign cross product compared against
//! `collinear_area · scale²`.
//!
//! # Edge Cases
//!
//! Duplicate points are kept once (the first index); fewer than 3 non-collinear points give
//! a hull with fewer than 3 vertices.

use crate::math::Vec2;
use crate::tol::Tolerances;

/// Turn direction of three points, with a degenerate case (within tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// Counter-clockwise (left) turn.
    Ccw,
    /// Clockwise (right) turn.
    Cw,
    /// Collinear within the tolerance.
    Degenerate,
}

/// The orientation of `a → b → c`, degenerate when `|cross| ≤ eps_area` (an area, i.e.
/// `tol.collinear_area · scale²`).
pub fn orientation(a: Vec2, b: Vec2, c: Vec2, eps_area: f64) -> Orientation {
    let cross = (b - a).perp(&(c - a));
    if cross > eps_area {
        Orientation::Ccw
    } else if cross < -eps_area {
        Orientation::Cw
    } else {
        Orientation::Degenerate
    }
}

/// Outward normal of hull edge `i` (from `hull[i]` to `hull[i + 1]`, counter-clockwise
/// hull), in `[0, 2π)`.
pub fn edge_normal(hull: &[Vec2], i: usize) -> f64 {
    let d = hull[(i + 1) % hull.len()] - hull[i];
    crate::angle::normalize(d.y.atan2(d.x) - std::f64::consts::FRAC_PI_2)
}

/// The support height `ρ(ψ) = max over vertices of v·u(ψ)` of `hull` (about its CM): how
/// far the hull reaches along `ψ`.
pub fn support_height(hull: &[Vec2], psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    hull.iter()
        .map(|v| v.x * c + v.y * s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The width `w(ψ) = ρ(ψ) + ρ(ψ + π)` of `hull` along `ψ`: the separation of parallel
/// jaws along `ψ`, the one support-function width of the crate.
pub fn width(hull: &[Vec2], psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
    for v in hull {
        let h = v.x * c + v.y * s;
        hi = hi.max(h);
        lo = lo.min(h);
    }
    hi - lo
}

/// The diagonal of the bounding box of `points` (0 for an empty list): the length scale of
/// validation and of the hull tolerance.
pub fn bbox_diagonal(points: &[Vec2]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}

/// Indices of the convex hull of `points`, counter-clockwise, starting at the
/// lexicographically smallest point, with collinear points (within
/// `tol.collinear_area · scale²`, `scale` the bounding-box diagonal) dropped.
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::hull::convex_hull, Tolerances, Vec2};
/// let pts = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(1.0, 0.5),
///            Vec2::new(2.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
/// assert_eq!(convex_hull(&pts, &Tolerances::default()), vec![0, 1, 3, 5]);
/// ```
pub fn convex_hull(points: &[Vec2], tol: &Tolerances) -> Vec<usize> {
    let scale = bbox_diagonal(points);
    let eps = tol.collinear_area * scale * scale;
    let mut idx: Vec<usize> = (0..points.len()).collect();
    idx.sort_by(|&i, &j| {
        let (p, q) = (points[i], points[j]);
        p.x.total_cmp(&q.x)
            .then(p.y.total_cmp(&q.y))
            .then(i.cmp(&j))
    });
    idx.dedup_by(|&mut j, &mut i| points[i] == points[j]);
    if idx.len() < 3 {
        return idx;
    }
    let mut hull: Vec<usize> = Vec::with_capacity(idx.len() + 1);
    // Lower chain then upper chain.
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(idx.iter())
        } else {
            Box::new(idx.iter().rev())
        };
        for &i in iter {
            while hull.len() >= start + 2 {
                let a = points[hull[hull.len() - 2]];
                let b = points[hull[hull.len() - 1]];
                if orientation(a, b, points[i], eps) == Orientation::Ccw {
                    break;
                }
                hull.pop();
            }
            hull.push(i);
        }
        // The last point of each chain is the first of the next.
        hull.pop();
    }
    if hull.len() < 3 {
        // All collinear.
        hull.truncate(2);
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_shape_hull_drops_reflex_vertex() {
        let pts: Vec<Vec2> = [
            (0.0, 0.0),
            (40.0, 0.0),
            (40.0, 10.0),
            (10.0, 10.0),
            (10.0, 30.0),
            (0.0, 30.0),
        ]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
        let h = convex_hull(&pts, &Tolerances::default());
        assert_eq!(h, vec![0, 1, 2, 4, 5]);
    }

    #[test]
    fn collinear_points_are_dropped_and_hull_is_ccw() {
        let pts: Vec<Vec2> = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 1.0), (1.0, 0.0)]
            .iter()
            .map(|&(x, y)| Vec2::new(x, y))
            .collect();
        let h = convex_hull(&pts, &Tolerances::default());
        assert_eq!(h, vec![0, 4, 2, 1]);
    }

    /// The hull against a brute-force definition on integer points (exact arithmetic): a
    /// point is a hull vertex iff it lies in no closed triangle and on no segment of other
    /// distinct points; the hull lists each such point once (its first index),
    /// counter-clockwise from the lexicographically smallest.
    #[test]
    fn hull_matches_brute_force_extreme_points_on_integer_grids() {
        use rand::{Rng, SeedableRng};
        let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp(&(b - o));
        // A closed triangle of positive area (a degenerate one is covered by its segments).
        let in_triangle = |p: Vec2, a: Vec2, b: Vec2, c: Vec2| {
            if cross(a, b, c) == 0.0 {
                return false;
            }
            let (d1, d2, d3) = (cross(a, b, p), cross(b, c, p), cross(c, a, p));
            let neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
            let pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
            !(neg && pos)
        };
        let on_segment =
            |p: Vec2, a: Vec2, b: Vec2| cross(a, b, p) == 0.0 && (p - a).dot(&(p - b)) <= 0.0;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        for _ in 0..400 {
            let n = rng.random_range(3..12);
            let pts: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.random_range(0..6) as f64, rng.random_range(0..6) as f64))
                .collect();
            // Distinct points, each at its first index.
            let firsts: Vec<usize> = (0..n).filter(|&i| !pts[..i].contains(&pts[i])).collect();
            let others = |i: usize| firsts.iter().copied().filter(move |&j| j != i);
            let extreme: Vec<usize> = firsts
                .iter()
                .copied()
                .filter(|&i| {
                    let o: Vec<usize> = others(i).collect();
                    let p = pts[i];
                    let mut inside = false;
                    for (x, &a) in o.iter().enumerate() {
                        for (y, &b) in o.iter().enumerate().skip(x + 1) {
                            inside |= on_segment(p, pts[a], pts[b]);
                            for &c in &o[y + 1..] {
                                inside |= in_triangle(p, pts[a], pts[b], pts[c]);
                            }
                        }
                    }
                    !inside
                })
                .collect();
            let h = convex_hull(&pts, &Tolerances::default());
            let mut got = h.clone();
            got.sort_unstable();
            if extreme.len() < 3 {
                // All collinear: the hull degenerates to the extreme points themselves.
                assert_eq!(got, extreme, "{pts:?}: {h:?}");
                continue;
            }
            assert_eq!(got, extreme, "{pts:?}");
            let start = *extreme
                .iter()
                .min_by(|&&i, &&j| {
                    pts[i]
                        .x
                        .total_cmp(&pts[j].x)
                        .then(pts[i].y.total_cmp(&pts[j].y))
                })
                .unwrap();
            assert_eq!(h[0], start, "{pts:?}");
            for k in 0..h.len() {
                let (a, b, c) = (
                    pts[h[k]],
                    pts[h[(k + 1) % h.len()]],
                    pts[h[(k + 2) % h.len()]],
                );
                assert!(
                    cross(a, b, c) > 0.0,
                    "not a counter-clockwise turn: {pts:?} {h:?}"
                );
            }
        }
    }
}
