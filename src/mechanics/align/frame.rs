//! The frames of an alignment (module docs, *Frames*): the normal facing the fence and the
//! orientation after, and the checks of a fence angle and a start.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::angle;
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

/// `ψ = α + π/2 − (θ − φ)`, normalized: the part-frame outward normal facing the fence for a
/// part at world orientation `theta`, fence moving along world direction `phi`, face at
/// `alpha` from the line of motion (module docs).
pub fn psi_facing_fence(theta: f64, phi: f64, alpha: f64) -> f64 {
    angle::normalize(alpha + FRAC_PI_2 - (theta - phi))
}

/// `θ' = φ + α + π/2 − ψ*`, normalized: the world orientation in which the part's edge with
/// outward normal `psi_final` lies flush against the fence.
pub fn orientation_after(psi_final: f64, phi: f64, alpha: f64) -> f64 {
    angle::normalize(phi + alpha + FRAC_PI_2 - psi_final)
}

pub(super) fn check_alpha(alpha: f64, tol: &Tolerances) -> Result<(), MechanicsError> {
    if !(alpha.is_finite() && alpha > tol.angle && alpha < PI - tol.angle) {
        return Err(MechanicsError::InvalidParameter {
            name: "fence angle",
            requirement: "strictly between 0 and 180 degrees",
            value: alpha,
        });
    }
    Ok(())
}

pub(super) fn check_psi(psi: f64) -> Result<(), MechanicsError> {
    if !psi.is_finite() {
        return Err(MechanicsError::InvalidParameter {
            name: "orientation",
            requirement: "finite",
            value: psi,
        });
    }
    Ok(())
}
