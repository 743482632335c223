//! The ground of the crate's geometry: the 2-D vector type and its rotation.

/// The 2-D vector type used throughout the crate.
pub type Vec2 = nalgebra::Vector2<f64>;

/// `v` turned counter-clockwise by `theta` radians: `(c x − s y, s x + c y)` with
/// `(s, c) = theta.sin_cos()`, the one rotation of a vector of the crate.
///
/// # Examples
///
/// ```
/// use pushplan::math::{rotate, Vec2};
///
/// let v = rotate(Vec2::new(1.0, 0.0), std::f64::consts::FRAC_PI_2);
/// assert!(v.x.abs() < 1e-15 && (v.y - 1.0).abs() < 1e-15);
/// ```
pub fn rotate(v: Vec2, theta: f64) -> Vec2 {
    let (s, c) = theta.sin_cos();
    rotate_sc(v, s, c)
}

/// `v` turned counter-clockwise by the angle whose sine and cosine are `s` and `c` (the
/// same arithmetic as [`rotate`], for a caller that turns many vectors by one angle).
pub fn rotate_sc(v: Vec2, s: f64, c: f64) -> Vec2 {
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation2;

    /// nalgebra's `Rotation2 * Vector2` rounds exactly as [`rotate`] (each component is
    /// the same two products added), so either may stand for the other.
    #[test]
    fn rotate_is_nalgebras_rotation_bit_for_bit() {
        let mut x: f64 = 0.123_456_789;
        for k in 0..2000 {
            x = (x * 3.987_654_321 + 0.314_159).fract();
            let th = (x - 0.5) * 40.0;
            let v = Vec2::new(1e3 * (x - 0.3), -7.0 * (k as f64 * 0.37).sin());
            let a = rotate(v, th);
            let b = Rotation2::new(th) * v;
            assert_eq!(
                (a.x.to_bits(), a.y.to_bits()),
                (b.x.to_bits(), b.y.to_bits()),
                "{th} {v:?}"
            );
        }
    }
}
