//! Rotational symmetry of a part (its hull and CM), exactly, with a tolerance.
//!
//! The hull is given about the CM, counter-clockwise, with collinear vertices dropped, so a
//! rotation by `2π/k` about the CM maps the hull onto itself iff `k` divides the hull's
//! vertex count `m` and it maps vertex `i` onto vertex `i + m/k` for every `i`. The order is
//! the largest such `k`; each candidate is checked on every vertex (`O(m · d(m))`), so no
//! sampling is involved. Only the hull and CM matter to pushing and squeezing, so a
//! non-convex part's pockets do not count.

use crate::math::Vec2;

/// The largest `k` such that rotating `hull` (about the origin, the CM) by `2π/k` maps it
/// onto itself with every vertex within `eps_len`. At least 1.
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::symmetry::symmetry_order, Vec2};
/// let square = [Vec2::new(-1.0, -1.0), Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0), Vec2::new(-1.0, 1.0)];
/// assert_eq!(symmetry_order(&square, 1e-9), 4);
/// ```
pub fn symmetry_order(hull: &[Vec2], eps_len: f64) -> usize {
    let m = hull.len();
    if m == 0 {
        return 1;
    }
    for k in (2..=m).rev() {
        if m % k != 0 {
            continue;
        }
        let shift = m / k;
        let rot = nalgebra::Rotation2::new(std::f64::consts::TAU / k as f64);
        let ok = (0..m).all(|i| (rot * hull[i] - hull[(i + shift) % m]).norm() <= eps_len);
        if ok {
            return k;
        }
    }
    1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_has_order_two_and_triangle_three() {
        let rect = [
            Vec2::new(-2.0, -1.0),
            Vec2::new(2.0, -1.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(-2.0, 1.0),
        ];
        assert_eq!(symmetry_order(&rect, 1e-9), 2);
        let tri: Vec<Vec2> = (0..3)
            .map(|i| {
                let t = 0.3 + i as f64 * std::f64::consts::TAU / 3.0;
                Vec2::new(t.cos(), t.sin())
            })
            .collect();
        assert_eq!(symmetry_order(&tri, 1e-9), 3);
        let mut skew = tri.clone();
        skew[0].x += 1e-3;
        assert_eq!(symmetry_order(&skew, 1e-9), 1);
    }
}
