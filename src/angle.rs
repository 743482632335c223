//! Angle helpers: the library works in radians; files and flags use degrees.

use std::f64::consts::{PI, TAU};

/// Normalizes an angle to `[0, 2π)`.
///
/// Non-finite input is returned unchanged (callers validate their inputs first).
pub fn normalize(theta: f64) -> f64 {
    // Fast paths, bit for bit what `rem_euclid` gives: inside one turn of the range the
    // remainder is `θ ∓ 2π`, exact for `θ ∈ [2π, 4π)` (Sterbenz) and rounded exactly as
    // `rem_euclid` rounds it for `θ ∈ [−2π, 0)`.
    if (0.0..TAU).contains(&theta) {
        return theta;
    }
    if (TAU..2.0 * TAU).contains(&theta) {
        return theta - TAU;
    }
    if !theta.is_finite() {
        return theta;
    }
    let t = theta.rem_euclid(TAU);
    // rem_euclid can return TAU itself for tiny negative inputs.
    if t >= TAU {
        0.0
    } else {
        t
    }
}

/// Normalizes an angle to `[-π, π)`.
pub(crate) fn normalize_signed(theta: f64) -> f64 {
    let t = normalize(theta + PI);
    t - PI
}

/// The wrapped difference `a - b`, in `[-π, π)`. Compare angles with this, never with `==`.
pub fn diff(a: f64, b: f64) -> f64 {
    normalize_signed(a - b)
}

/// The unit vector at angle `theta` (the paper's notation: `α⃗ = (cos α, sin α)`).
pub fn unit(theta: f64) -> crate::math::Vec2 {
    crate::math::Vec2::new(theta.cos(), theta.sin())
}

/// The distance between the angles `a` and `b` modulo the period `p` (in `[0, p/2]`).
pub fn dist_mod(a: f64, b: f64, p: f64) -> f64 {
    let d = (a - b).rem_euclid(p);
    d.min(p - d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normalize_wraps_into_range() {
        assert_relative_eq!(normalize(-PI / 2.0), 1.5 * PI, epsilon = 1e-15);
        assert_relative_eq!(normalize(5.0 * PI), PI, epsilon = 1e-12);
        assert!(normalize(-1e-300) < TAU);
        assert_eq!(normalize(0.0), 0.0);
    }

    /// The fast paths give exactly what the remainder gives.
    #[test]
    fn normalize_is_the_euclidean_remainder_bit_for_bit() {
        let mut x = -3.0 * TAU;
        while x < 5.0 * TAU {
            for y in [x, x.next_up(), x.next_down()] {
                let want = y.rem_euclid(TAU);
                let want = if want >= TAU { 0.0 } else { want };
                assert_eq!(normalize(y).to_bits(), want.to_bits(), "{y}");
            }
            x += 0.001_234_567;
        }
        for k in -2..=4 {
            let y = k as f64 * TAU;
            for z in [y, y.next_up(), y.next_down()] {
                let want = z.rem_euclid(TAU);
                let want = if want >= TAU { 0.0 } else { want };
                assert_eq!(normalize(z).to_bits(), want.to_bits(), "{z}");
            }
        }
    }

    #[test]
    fn diff_is_wrapped() {
        assert_relative_eq!(diff(0.1, TAU - 0.1), 0.2, epsilon = 1e-12);
        assert_relative_eq!(diff(TAU - 0.1, 0.1), -0.2, epsilon = 1e-12);
    }
}
