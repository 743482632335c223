//! The squeeze function of a part: exact, as a monotone step function.
//!
//! # Convention
//!
//! Frictionless parallel jaws close on the part. The argument `ψ` is the **part-frame
//! direction of the outward normal facing one jaw** (the other faces `ψ + π`); the jaws
//! are `w(ψ) = ρ(ψ) + ρ(ψ + π)` apart at first contact and the part turns the way that
//! **lowers `w`**, so the breakpoints are the local maxima of `w` and each step's
//! `result` is the width-minimizing direction it descends to. The steps cover the whole
//! circle; since `w(ψ + π) = w(ψ)` they repeat with period `π` or a divisor of it (found
//! by [`crate::mechanics::push::detect_period`]). In the world, jaws closing along `φ` on a
//! part at `θ` have `ψ = φ + π − θ` and leave `θ' = φ + π − result` (modulo π), as for a
//! push ([`crate::mechanics::push::world_result`] applies).
//!
//! # Properties
//!
//! - the period divides π;
//! - the function agrees with a numerical descent of the brute-force width.

use crate::geometry::polygon::Part;
use crate::geometry::stable::squeeze_critical_points;
use crate::mechanics::push::steps_from_critical;
use crate::mechanics::step::StepFunction;
use crate::tol::Tolerances;

/// The squeeze function of `part` (see the module docs for the convention).
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::Part, mechanics::squeeze::squeeze_function, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let f = squeeze_function(&p, &tol);
/// assert!((f.period - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn squeeze_function(part: &Part, tol: &Tolerances) -> StepFunction {
    let crit = squeeze_critical_points(part, &part.diameter_function(tol), tol);
    steps_from_critical(&crit, tol)
}
