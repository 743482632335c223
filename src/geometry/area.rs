//! A polygon's signed area and area centroid.

use crate::math::Vec2;

/// Signed area (positive for counter-clockwise) and area centroid of a polygon.
pub fn signed_area_and_centroid(vertices: &[Vec2]) -> (f64, Vec2) {
    let n = vertices.len();
    if n == 0 {
        return (0.0, Vec2::zeros());
    }
    let o = vertices[0];
    let (mut a2, mut c) = (0.0, Vec2::zeros());
    for i in 0..n {
        let p = vertices[i] - o;
        let q = vertices[(i + 1) % n] - o;
        let cross = p.perp(&q);
        a2 += cross;
        c += (p + q) * cross;
    }
    let area = a2 / 2.0;
    if area == 0.0 {
        return (0.0, o);
    }
    (area, o + c / (3.0 * a2))
}
