//! Fence alignment of a part: the first contact, the rotation sense, the sequence of contact
//! vertices, the stable orientation reached, and the guaranteed fence advance (the seed
//! paper's section 6, generalized from one corner of a disk to a polygon).
//!
//! # Frames
//!
//! The *paper frame* is the world rotated by `−φ` (`φ` = push angle, the fence's world
//! direction of motion), so the fence moves along `+x`. Its face makes angle `α ∈ (0, π)` with
//! the line of motion (`α = π/2`: a head-on fence), face tangent `α⃗ = (cos α, sin α)`, normal
//! into the part `n⃗ = (sin α, −cos α)`. A part at world orientation `θ` has paper-frame
//! orientation `Θ = θ − φ`. The outward normal that faces the fence is `−n⃗`, at part-frame
//! angle
//!
//! ```text
//! ψ = α + π/2 − (θ − φ)                       ([`psi_facing_fence`])
//! θ' = φ + α + π/2 − ψ*                        ([`orientation_after`])
//! ```
//!
//! where `ψ*` is the push function's result (the stable edge's outward normal); for
//! `α = π/2` these are the project convention `ψ = φ + π − θ`, `θ' = φ + π − ψ*`
//! ([`crate::mechanics::push`]).
//!
//! # Contact sequence
//!
//! The contact is the hull vertex `h` of largest `h·u(ψ)` (the radius function's support
//! vertex; in the paper frame the vertex minimizing `n⃗·p`). In the paper frame the contact
//! is `c = R(Θ) h` and the part-frame direction of `α⃗` is `ψ − π/2`, so
//!
//! ```text
//! α⃗·c = h·u(ψ − π/2) = −ρ'(ψ),
//! ```
//!
//! the tangential offset of the contact from the CM's foot on the fence. `α⃗·c > 0` is a
//! clockwise turn (the paper's convention: the torque of the contact force `n⃗` about the CM is
//! `c × n⃗ = −α⃗·c`), which makes `ψ` *increase*; counter-clockwise makes it decrease. Either
//! way `ρ` decreases (Mason's rule). When `ψ` reaches the normal of the hull edge ahead of the
//! contact the edge lies flush; it is stable when the next vertex would turn the part the other
//! way (its `ρ'` has the opposite sign: the CM projects strictly inside the edge), else the
//! contact moves on to that vertex. The property tests check that this walk ends where the
//! push function says.
//!
//! # The exact bound (equation 3 with the COR locus of the circumscribed disk)
//!
//! Equation 3, `δθ/δx = sin α / (α⃗·(c − r))`, gives the advance per unit rotation
//! `α⃗·(c − r)/sin α` (see [`crate::mechanics::distance`] for the derivation). The part's
//! support lies in its own polygon, inside the disk of radius `a` (the part's circumscribed
//! radius about the CM), so its COR lies in that disk's COR locus, and the advance is at most
//!
//! ```text
//! X = (1/sin α) ∫ L(k(ψ)) |dψ|,   L(k) = max over the locus of α⃗·(c − r) = k + a²/k,
//! ```
//!
//! with `k = |α⃗·c| ≤ |c| ≤ a`. `L = k + r_tip` is the paper's claim that the tip of the locus
//! is its farthest point in the direction `−α⃗`: the locus engine's tests
//! (`slowest_rotation_is_at_the_tip_for_k_below_a_and_on_the_rim_above`) show it holds for
//! every `k < a`, and at `k = a` both the tip and the rim give `2a`. On the piece of contact
//! vertex `h = R u(γ)`, `k = R sin t` with `t = ψ − γ` (clockwise) or `t = γ − ψ`
//! (counter-clockwise), `t ∈ (0, π/2)`, so the integral is in closed form:
//!
//! ```text
//! ∫ (R sin t + a²/(R sin t)) dt = R (cos t₀ − cos t₁) + (a²/R) ln(tan(t₁/2) / tan(t₀/2)).
//! ```
//!
//! Its numerical error is round-off only; [`AdvanceBound::error`] states a bound
//! (`32 ε Σ|terms|`). [`exact_bound_by_locus`] computes the same integral independently, by
//! Gauss–Legendre quadrature of the locus engine's support function (the slowest COR of the
//! computed boundary), with the difference of an `n`- and a `2n`-point rule as its error
//! estimate; the tests check that the two agree. The bound diverges (logarithmically) as the
//! start approaches an unstable equilibrium, a vertex pointing straight at the fence: such a
//! start (within `tol.angle`) is an error.
//!
//! # The paper's closed forms
//!
//! Equations 45 and 45 + 48 ([`crate::mechanics::distance`]) hold when one vertex is the
//! contact for the whole rotation. In the paper's frame that contact is `c (−cos β, sin β)`
//! with `α⃗·c = −c cos(α + β) = c sin t`, so `β = π/2 + t − α` (clockwise); for a
//! counter-clockwise turn the geometry is mirrored across the line of motion (`α → π − α`,
//! `β = t − π/2 + α`). Otherwise they are `None`. With the eq-3 lever the exact bound for one
//! contact is [`crate::mechanics::distance::tip_lever_advance`]; equation 45 uses the
//! distance from the line of motion instead and is smaller for a slanted fence. The
//! simulator ([`crate::mechanics::simulate`]) settles it: for the paper's example it exceeds
//! equations 45 and 45 + 48 by about 3 % and stays under the exact bound (0.991 of it), so
//! equation 3's lever arm is the right one and the paper's closed forms are not upper bounds
//! for a slanted fence (they are for a head-on one, where they equal the exact bound).
//!
//! # Examples
//!
//! ```
//! use pushplan::mechanics::align::{align, guaranteed_advance};
//! use pushplan::{geometry::Part, Tolerances, Vec2};
//! let tol = Tolerances::default();
//! let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
//! let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
//! // The bottom edge's normal (270°) 10° away from the fence, head-on fence: one contact.
//! let al = align(&p, 280f64.to_radians(), 90f64.to_radians(), &tol).unwrap();
//! assert!((al.psi_final - 270f64.to_radians()).abs() < 1e-12);
//! assert_eq!(al.contacts.len(), 1);
//! let b = guaranteed_advance(&p, 280f64.to_radians(), 90f64.to_radians(), &tol).unwrap();
//! assert!(b.exact > 0.0 && b.paper_eq45.is_some());
//! ```

mod bound;
mod disk;
mod frame;
mod padded;
mod quadrature;
mod table;
mod walk;

pub use bound::{
    align, exact_advance, exact_advance_until, guaranteed_advance, worst_advance_over,
    AdvanceBound, Alignment, ContactPiece,
};
pub use disk::{disk_bound_trace, disk_exact_bound};
pub use frame::{orientation_after, psi_facing_fence};
pub use padded::{padded_advance, padded_advance_until, Padding};
pub use quadrature::{exact_bound_by_locus, gauss_legendre};
pub use table::AdvanceTable;
