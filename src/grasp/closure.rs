//! How a gripper's motion fixes the closure ratio `κ` (see the module docs of
//! [`crate::grasp`] for the derivations).

use std::f64::consts::FRAC_PI_2;

use crate::mechanics::error::MechanicsError;

/// How fast the other jaw closes on the part while the pushing jaw pushes it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Closure {
    /// The closure ratio `κ` itself: the gap between the jaws shrinks by `κ·p` while the
    /// pushing jaw advances `p` along its normal (`κ ≥ 0`).
    Ratio(f64),
    /// A gripper that translates along the jaws' normal, pushing with its trailing jaw,
    /// while each jaw closes relative to the gripper at `R` times the gripper's speed:
    /// `κ = 2R/(1 + R)` (`R ≥ 0`).
    SpeedRatio(f64),
    /// The hinge grasp: both jaws move at the same speed, the pushing jaw head-on along its
    /// normal, the other on a straight path that converges on the part at angle `γ` to the
    /// jaw faces (radians, `0 ≤ γ ≤ π/2`): `κ = 1 + sin γ`.
    Convergence(f64),
}

impl Closure {
    /// Checks the parameter's domain.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] for a negative or non-finite ratio, or a
    /// convergence angle outside `[0, π/2]`.
    pub fn checked(self) -> Result<Self, MechanicsError> {
        let bad = |name, requirement, value| {
            Err(MechanicsError::InvalidParameter {
                name,
                requirement,
                value,
            })
        };
        match self {
            Closure::Ratio(k) if !(k.is_finite() && k >= 0.0) => {
                bad("closure ratio", "finite and at least 0", k)
            }
            Closure::SpeedRatio(r) if !(r.is_finite() && r >= 0.0) => {
                bad("speed ratio", "finite and at least 0", r)
            }
            Closure::Convergence(g) if !(g.is_finite() && (0.0..=FRAC_PI_2).contains(&g)) => {
                bad("convergence angle", "between 0 and 90 degrees", g)
            }
            c => Ok(c),
        }
    }

    /// The closure ratio `κ`.
    pub fn kappa(self) -> f64 {
        match self {
            Closure::Ratio(k) => k,
            Closure::SpeedRatio(r) => kappa_of_speed_ratio(r),
            Closure::Convergence(g) => kappa_of_convergence(g),
        }
    }

    /// Whether this is the hinge grasp (its critical convergence angle applies).
    pub fn is_hinge(self) -> bool {
        matches!(self, Closure::Convergence(_))
    }
}

/// `κ = 2R/(1 + R)` for a gripper translating along the jaw normal at speed `V` whose jaws
/// each close at `R·V` relative to it: the pushing jaw moves at `(1 + R)V`, the other
/// towards it at `(R − 1)V`, so the gap closes at `2RV`.
pub fn kappa_of_speed_ratio(r: f64) -> f64 {
    if r.is_infinite() {
        2.0
    } else {
        2.0 * r / (1.0 + r)
    }
}

/// `κ = 1 + sin γ` for the hinge grasp: the pushing jaw advances `v·t` along its normal,
/// the other jaw moves `v·t` along its path, whose component along the jaw normal is
/// `v·t·sin γ`.
pub fn kappa_of_convergence(gamma: f64) -> f64 {
    1.0 + gamma.sin()
}

/// The largest convergence angle `γ*` whose closure `1 + sin γ` is at most `kappa`:
/// `π/2` when `kappa ≥ 2` (any hinge grasp), `None` when `kappa < 1` (even `γ = 0`, the
/// other jaw sliding along its face, closes faster: the pushing jaw alone gives `κ = 1`).
pub fn critical_convergence(kappa: f64) -> Option<f64> {
    if kappa.is_nan() || kappa < 1.0 {
        None
    } else if kappa >= 2.0 {
        Some(FRAC_PI_2)
    } else {
        Some((kappa - 1.0).asin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_closures_reduce_to_their_limits() {
        // No closing: the gripper carries the part along, the gap never shrinks.
        assert_eq!(kappa_of_speed_ratio(0.0), 0.0);
        // Jaws closing as fast as the gripper moves: the far jaw stands still.
        assert_eq!(kappa_of_speed_ratio(1.0), 1.0);
        assert_eq!(kappa_of_speed_ratio(f64::INFINITY), 2.0);
        assert_relative_eq!(kappa_of_convergence(0.0), 1.0);
        assert_relative_eq!(kappa_of_convergence(FRAC_PI_2), 2.0);
    }

    #[test]
    fn the_critical_convergence_inverts_the_closure() {
        for g in [0.0, 0.1, 0.7, 1.2, FRAC_PI_2] {
            let k = kappa_of_convergence(g);
            assert_relative_eq!(critical_convergence(k).unwrap(), g, epsilon = 1e-7);
        }
        assert_eq!(critical_convergence(0.99), None);
        assert_eq!(critical_convergence(f64::INFINITY), Some(FRAC_PI_2));
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(Closure::Ratio(-1.0).checked().is_err());
        assert!(Closure::SpeedRatio(f64::NAN).checked().is_err());
        assert!(Closure::Convergence(2.0).checked().is_err());
        assert!(Closure::Convergence(0.5).checked().is_ok());
    }
}
