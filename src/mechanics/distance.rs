//! Guaranteed fence advance: the closed forms of section 6 of Peshkin & Sanderson (1985).
//!
//! # Geometry (the paper's figures 6-1 to 6-4)
//!
//! The fence moves along +x; its face makes angle `α` with the line of motion (`α = 90°` is
//! a head-on push). A corner of the part at distance `c` from the CM touches the fence. `β`
//! is the angle of the CM, seen from the contact, from the direction of motion, so in the
//! CM frame the contact is at `c·(−cos β, sin β)` and `α⃗·c⃗ = −c cos(α + β)`, positive (a
//! clockwise rotation) for `α + β` in `(90°, 270°)`. As the part turns clockwise, `β` grows
//! at the rotation rate.
//!
//! # The lever arm
//!
//! Equation 3 gives the rotation per unit advance `δθ/δx = sin α / (α⃗·(c⃗ − r⃗))`: the
//! advance per unit rotation is `α⃗·(c⃗ − r⃗) / sin α`. The derivation is short: a rotation
//! `ω` about `r⃗` moves the contact with velocity `ω ẑ × (c⃗ − r⃗)`, whose component along the
//! face normal `n⃗ = (sin α, −cos α)` is `−ω α⃗·(c⃗ − r⃗)`; it must equal the fence's normal
//! speed `sin α` per unit advance. Equations 44–48 instead use `y`, the distance of the COR
//! from the line of motion through the contact: `dx = y dβ`. The two agree when `α = 90°`
//! and differ otherwise. With the tip of the COR locus (`r⃗ = −r_tip α⃗`) as the slowest
//! COR, equation 3 gives `dx/dβ = (α⃗·c⃗ + r_tip) / sin α`, whose integral is
//! [`tip_lever_advance`]; the paper's `y_approx = c sin β + r_tip sin α` gives equation 45,
//! [`paper_eq45`].
//!
//! For the paper's example (`α = 70°`, `c = 0.8125 a`, `β` from 40° to 60°) equation 45
//! gives `1.0543 a` (the paper prints 1.054; it says "disk diameter a" but its number is for
//! radius `a`), equation 48 adds `0.0015 a`, and the equation-3 integral gives `1.0994 a`.
//! Which is right is settled by simulation in the alignment tests.

use crate::mechanics::error::MechanicsError;

/// The paper's disk-and-fence geometry of section 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskFence {
    /// Radius of the disk circumscribed about the part, centred on the CM.
    pub a: f64,
    /// Distance from the CM to the contact corner.
    pub c: f64,
    /// Angle of the fence face from the line of motion (radians, in `(0, π)`).
    pub alpha: f64,
}

impl DiskFence {
    /// Validates the geometry.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when `a ≤ 0`, `c ≤ 0`, `α ∉ (0, π)` or any value
    /// is not finite.
    pub fn new(a: f64, c: f64, alpha: f64) -> Result<Self, MechanicsError> {
        let bad = |name, requirement, value| MechanicsError::InvalidParameter {
            name,
            requirement,
            value,
        };
        if !(a.is_finite() && a > 0.0) {
            return Err(bad("radius", "finite and positive", a));
        }
        if !(c.is_finite() && c > 0.0) {
            return Err(bad("contact distance", "finite and positive", c));
        }
        if !(alpha.is_finite() && alpha > 0.0 && alpha < std::f64::consts::PI) {
            return Err(bad(
                "edge angle",
                "strictly between 0 and 180 degrees",
                alpha,
            ));
        }
        Ok(Self { a, c, alpha })
    }

    /// `α⃗·c⃗` at angle `β`: positive while the part turns clockwise.
    pub fn alpha_dot_c(&self, beta: f64) -> f64 {
        -self.c * (self.alpha + beta).cos()
    }

    /// Checks that the whole range `[beta_from, beta_to]` turns clockwise (`α⃗·c⃗ > 0`),
    /// which the closed forms assume.
    fn check_range(&self, beta_from: f64, beta_to: f64) -> Result<(), MechanicsError> {
        for (name, b) in [("from angle", beta_from), ("to angle", beta_to)] {
            if !b.is_finite() {
                return Err(MechanicsError::InvalidParameter {
                    name,
                    requirement: "finite",
                    value: b,
                });
            }
        }
        if beta_to < beta_from {
            return Err(MechanicsError::InvalidParameter {
                name: "to angle",
                requirement: "at least the from angle",
                value: beta_to,
            });
        }
        // α·c = −c cos(α+β) > 0 on the whole range: α+β stays in (π/2, 3π/2).
        let lo = self.alpha + beta_from;
        let hi = self.alpha + beta_to;
        let half_pi = std::f64::consts::FRAC_PI_2;
        if lo <= half_pi || hi >= 3.0 * half_pi {
            return Err(MechanicsError::InvalidParameter {
                name: "from/to angles",
                requirement: "such that the part turns clockwise throughout (90° < α + β < 270°)",
                value: if lo <= half_pi { beta_from } else { beta_to },
            });
        }
        Ok(())
    }
}

/// `log |(1 + sin u) / (1 − sin u)|`, twice the integral of `sec u`.
fn log_sec_integral(u: f64) -> f64 {
    let s = u.sin();
    ((1.0 + s) / (1.0 - s)).abs().ln()
}

/// The indefinite integral of equation 45, `x(β)`.
fn eq45_x(g: &DiskFence, beta: f64) -> f64 {
    let u = g.alpha + beta;
    -g.c * beta.cos() - g.a * g.a * g.alpha.sin() / (2.0 * g.c) * log_sec_integral(u)
}

/// The indefinite integral of equation 48, `x_adnl(β)`.
fn eq48_x(g: &DiskFence, beta: f64) -> f64 {
    let s = (g.alpha + beta).sin();
    -g.c.powi(3) / (g.a * g.a) * (1.0 - g.alpha.sin()) * (s - s.powi(3) / 3.0)
}

/// The indefinite integral of `(α⃗·c⃗ + r_tip) / sin α` over `β` (equation 3 with the tip).
fn tip_lever_x(g: &DiskFence, beta: f64) -> f64 {
    let u = g.alpha + beta;
    (-g.c * u.sin() - g.a * g.a / (2.0 * g.c) * log_sec_integral(u)) / g.alpha.sin()
}

/// The paper's equation 45: the fence advance for `β` from `beta_from` to `beta_to`, with
/// the distance of the COR-locus tip from the line of motion as the lever arm.
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] when the range is reversed, not finite, or leaves
/// the clockwise range `90° < α + β < 270°`.
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::distance::{paper_eq45, DiskFence};
/// let g = DiskFence::new(1.0, 0.8125, 70f64.to_radians()).unwrap();
/// let dx = paper_eq45(&g, 40f64.to_radians(), 60f64.to_radians()).unwrap();
/// assert!((dx - 1.054).abs() < 5e-4); // the paper's worked example
/// ```
pub fn paper_eq45(g: &DiskFence, beta_from: f64, beta_to: f64) -> Result<f64, MechanicsError> {
    g.check_range(beta_from, beta_to)?;
    Ok(eq45_x(g, beta_to) - eq45_x(g, beta_from))
}

/// The paper's correction, equation 48: the additional advance from the curvature of the
/// locus at its tip (equation 42, approximated by `s ≈ a⁴ / r_tip³`, equation 47).
///
/// # Errors
///
/// As [`paper_eq45`].
pub fn paper_eq48(g: &DiskFence, beta_from: f64, beta_to: f64) -> Result<f64, MechanicsError> {
    g.check_range(beta_from, beta_to)?;
    Ok(eq48_x(g, beta_to) - eq48_x(g, beta_from))
}

/// The advance with equation 3's lever arm `α⃗·(c⃗ − r⃗) / sin α` evaluated at the tip of the
/// COR locus, `r⃗ = −r_tip α⃗`, integrated in closed form over `β`.
///
/// # Errors
///
/// As [`paper_eq45`].
pub fn tip_lever_advance(
    g: &DiskFence,
    beta_from: f64,
    beta_to: f64,
) -> Result<f64, MechanicsError> {
    g.check_range(beta_from, beta_to)?;
    Ok(tip_lever_x(g, beta_to) - tip_lever_x(g, beta_from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn paper_example() -> (DiskFence, f64, f64) {
        (
            DiskFence::new(1.0, 0.8125, 70f64.to_radians()).unwrap(),
            40f64.to_radians(),
            60f64.to_radians(),
        )
    }

    #[test]
    fn eq45_reproduces_the_papers_worked_example() {
        let (g, b0, b1) = paper_example();
        // The paper prints 1.054a (three decimals).
        assert_relative_eq!(paper_eq45(&g, b0, b1).unwrap(), 1.054, epsilon = 5e-4);
    }

    #[test]
    fn eq48_is_a_small_positive_correction_and_vanishes_head_on() {
        let (g, b0, b1) = paper_example();
        let extra = paper_eq48(&g, b0, b1).unwrap();
        assert!(extra > 0.0 && extra < 0.01, "{extra}");
        let head_on = DiskFence::new(1.0, 0.8125, 90f64.to_radians()).unwrap();
        assert_relative_eq!(
            paper_eq48(&head_on, 0.1, 0.5).unwrap(),
            0.0,
            epsilon = 1e-15
        );
    }

    /// Integrates `dx/dβ` by the midpoint rule from the definitions, independently of the
    /// antiderivatives above.
    fn integrate(f: impl Fn(f64) -> f64, b0: f64, b1: f64) -> f64 {
        let n = 20_000;
        let h = (b1 - b0) / n as f64;
        (0..n).map(|i| f(b0 + (i as f64 + 0.5) * h) * h).sum()
    }

    #[test]
    fn antiderivatives_match_their_integrands() {
        let (g, b0, b1) = paper_example();
        let r_tip = |b: f64| g.a * g.a / g.alpha_dot_c(b);
        // Equation 44: y = c sin β + r_tip sin α.
        let y44 = integrate(|b| g.c * b.sin() + r_tip(b) * g.alpha.sin(), b0, b1);
        assert_relative_eq!(paper_eq45(&g, b0, b1).unwrap(), y44, epsilon = 1e-8);
        // Equation 3 at the tip: (α·c + r_tip) / sin α.
        let y3 = integrate(|b| (g.alpha_dot_c(b) + r_tip(b)) / g.alpha.sin(), b0, b1);
        assert_relative_eq!(tip_lever_advance(&g, b0, b1).unwrap(), y3, epsilon = 1e-8);
        // Equation 47's curvature term: s (1 − sin α) with s = a⁴ / r_tip³.
        let y48 = integrate(
            |b| g.a.powi(4) / r_tip(b).powi(3) * (1.0 - g.alpha.sin()),
            b0,
            b1,
        );
        assert_relative_eq!(paper_eq48(&g, b0, b1).unwrap(), y48, epsilon = 1e-8);
    }

    #[test]
    fn head_on_push_makes_both_lever_arms_agree() {
        let g = DiskFence::new(2.0, 1.5, 90f64.to_radians()).unwrap();
        let (b0, b1) = (0.2, 1.1);
        assert_relative_eq!(
            paper_eq45(&g, b0, b1).unwrap(),
            tip_lever_advance(&g, b0, b1).unwrap(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn ranges_outside_clockwise_rotation_are_refused() {
        let g = DiskFence::new(1.0, 0.5, 70f64.to_radians()).unwrap();
        assert!(paper_eq45(&g, 0.0, 0.5).is_err()); // α + β = 70° < 90°
        assert!(paper_eq45(&g, 0.6, 0.5).is_err()); // reversed
        assert!(paper_eq45(&g, f64::NAN, 0.5).is_err());
        assert!(DiskFence::new(0.0, 0.5, 1.0).is_err());
        assert!(DiskFence::new(1.0, 0.5, 0.0).is_err());
    }
}
