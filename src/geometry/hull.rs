//! Convex hull by Andrew's monotone chain.
//!
//! Own implementation rather than parry2d's `convex_hull`: the part model needs the hull as
//! *indices* into the given vertex list (to name vertices in messages and to map stable
//! edges back to the file), it needs collinear points dropped under the crate's own
//! relative [`Tolerances::collinear_area`] (parry keeps or drops them by its own epsilon),
//! and a deterministic start (the lexicographically smallest vertex), so that the hull, and
//! everything derived from it, does not depend on the order or winding of the input.
//!
//! `O(n log n)`; the orientation test is the exact-sign cross product compared against
//! `collinear_area · scale²`.
//!
//! # Edge Cases
//!
//! Duplicate points are kept once (the first index); fewer than 3 non-collinear points give
//! a hull with fewer than 3 vertices.

use crate::{Tolerances, Vec2};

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
}
