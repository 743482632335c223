//! The exact bound for the paper's disk geometry ([`DiskFence`]): [`disk_exact_bound`].

use std::f64::consts::FRAC_PI_2;

use crate::mechanics::align::bound::AdvanceBound;
use crate::mechanics::align::walk::piece_integral;
use crate::mechanics::distance::{paper_eq45, paper_eq48, DiskFence};
use crate::mechanics::error::MechanicsError;
use crate::tol;

/// The exact bound of the disk geometry as a function of the rotation, `n + 1` points
/// `(β − β₀, advance)` (see [`disk_exact_bound`]).
pub fn disk_bound_trace(g: &DiskFence, beta_from: f64, beta_to: f64, n: usize) -> Vec<(f64, f64)> {
    let n = n.max(1);
    let t0 = g.alpha + beta_from - FRAC_PI_2;
    (0..=n)
        .map(|j| {
            let d = (beta_to - beta_from) * j as f64 / n as f64;
            (d, piece_integral(g.c, g.a, t0, t0 + d).0 / g.alpha.sin())
        })
        .collect()
}

/// The exact bound for the paper's disk geometry ([`DiskFence`], one corner at distance `c`,
/// `β` from `beta_from` to `beta_to`, clockwise): `(1/sin α) ∫ (k + a²/k) dβ` with
/// `k = −c cos(α + β)` when `k ≤ a` (the tip), `k + a` beyond (the rim), in closed form.
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] when `c > a` (checked first), then as
/// [`paper_eq45`].
pub fn disk_exact_bound(
    g: &DiskFence,
    beta_from: f64,
    beta_to: f64,
) -> Result<AdvanceBound, MechanicsError> {
    if g.c > g.a {
        return Err(MechanicsError::InvalidParameter {
            name: "contact distance",
            requirement: "at most the radius (the contact lies in the circumscribed disk)",
            value: g.c,
        });
    }
    let e45 = paper_eq45(g, beta_from, beta_to)?;
    let e48 = paper_eq48(g, beta_from, beta_to)?;
    // k = c sin t with t = α + β − π/2 ∈ (0, π).
    let t0 = g.alpha + beta_from - FRAC_PI_2;
    let t1 = g.alpha + beta_to - FRAC_PI_2;
    let (x, m) = piece_integral(g.c, g.a, t0, t1);
    let sa = g.alpha.sin();
    Ok(AdvanceBound {
        exact: x / sa,
        error: tol::ADVANCE_ROUND_OFF * m / sa,
        paper_eq45: Some(e45),
        paper_eq45_48: Some(e45 + e48),
    })
}
