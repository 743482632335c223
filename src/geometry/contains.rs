//! Where a point lies relative to a polygon: inside, outside or on its boundary
//! ([`locate_point`]), the one point-in-polygon test of the crate.

use crate::geometry::validate::point_segment_distance;
use crate::math::Vec2;

/// Where a point lies relative to a polygon ([`locate_point`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointLocation {
    /// Strictly inside (even-odd rule), farther than the tolerance from every edge.
    Inside,
    /// Strictly outside, farther than the tolerance from every edge.
    Outside,
    /// Within the tolerance of an edge.
    Boundary,
}

impl PointLocation {
    /// Inside or on the boundary: the point belongs to the closed polygon.
    pub fn in_closed(self) -> bool {
        self != PointLocation::Outside
    }
}

/// Where `q` lies relative to the polygon `poly` (vertices in order, either orientation;
/// edge `i` from vertex `i − 1` to `i`): [`PointLocation::Boundary`] within distance `eps`
/// of an edge, else inside or outside by the even-odd rule (a ray along `+x`).
///
/// # Tolerances
///
/// `eps` is a length (`tol.length` times the polygon's size where a band is meant; `0`
/// for the boundary alone, as the support sampler's rejection test uses, whose draws must
/// not depend on a band). An empty polygon holds nothing.
///
/// # Examples
///
/// ```
/// use pushplan::geometry::contains::{locate_point, PointLocation};
/// use pushplan::math::Vec2;
///
/// let sq = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0)];
/// assert_eq!(locate_point(&sq, Vec2::new(1.0, 1.0), 1e-9), PointLocation::Inside);
/// assert_eq!(locate_point(&sq, Vec2::new(3.0, 1.0), 1e-9), PointLocation::Outside);
/// assert_eq!(locate_point(&sq, Vec2::new(2.0, 1.0), 1e-9), PointLocation::Boundary);
/// ```
pub fn locate_point(poly: &[Vec2], q: Vec2, eps: f64) -> PointLocation {
    let n = poly.len();
    if n == 0 {
        return PointLocation::Outside;
    }
    let mut j = n - 1;
    for i in 0..n {
        if point_segment_distance(q, poly[i], poly[j]) <= eps {
            return PointLocation::Boundary;
        }
        j = i;
    }
    if even_odd(poly, q) {
        PointLocation::Inside
    } else {
        PointLocation::Outside
    }
}

/// The even-odd rule alone (a ray from `q` along `+x` crosses the boundary an odd number
/// of times), without the boundary band of [`locate_point`]: a point on an edge gets
/// whichever side the rounding gives. For the support sampler's rejection test, whose
/// boundary has measure zero and which draws many points per support.
pub(crate) fn even_odd(poly: &[Vec2], q: Vec2) -> bool {
    let n = poly.len();
    if n == 0 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if q.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Vec<Vec2> {
        [
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect()
    }

    #[test]
    fn a_non_convex_polygon_in_either_orientation() {
        let mut p = l_shape();
        for _ in 0..2 {
            assert_eq!(
                locate_point(&p, Vec2::new(0.5, 2.0), 0.0),
                PointLocation::Inside
            );
            assert_eq!(
                locate_point(&p, Vec2::new(3.0, 0.5), 0.0),
                PointLocation::Inside
            );
            assert_eq!(
                locate_point(&p, Vec2::new(2.0, 2.0), 0.0),
                PointLocation::Outside
            );
            assert_eq!(
                locate_point(&p, Vec2::new(-1.0, 0.5), 0.0),
                PointLocation::Outside
            );
            p.reverse();
        }
    }

    #[test]
    fn the_boundary_band_is_the_tolerance() {
        let p = l_shape();
        // On an edge and at a vertex, exactly.
        assert_eq!(
            locate_point(&p, Vec2::new(2.0, 1.0), 0.0),
            PointLocation::Boundary
        );
        assert_eq!(
            locate_point(&p, Vec2::new(1.0, 3.0), 0.0),
            PointLocation::Boundary
        );
        // Just off the reflex corner's edge, either side: the band decides.
        for y in [1.0 - 1e-6, 1.0 + 1e-6] {
            let q = Vec2::new(2.0, y);
            assert_eq!(locate_point(&p, q, 1e-5), PointLocation::Boundary);
            let want = if y < 1.0 {
                PointLocation::Inside
            } else {
                PointLocation::Outside
            };
            assert_eq!(locate_point(&p, q, 1e-7), want);
            assert_eq!(locate_point(&p, q, 1e-7).in_closed(), y < 1.0);
        }
        assert_eq!(
            locate_point(&[], Vec2::zeros(), 1.0),
            PointLocation::Outside
        );
    }
}
