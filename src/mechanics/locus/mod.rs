//! The locus of centers of rotation (COR) of a pushed disk over every support distribution
//! (Peshkin & Sanderson 1985, sections 2 to 5).
//!
//! # Frame and conventions
//!
//! The CM of the part is the origin, the part lies in the disk of radius `a` about it, the
//! pusher moves along `+x`, `c` is the contact point and `α` the angle of the pushed edge (or
//! of the fence face) from the line of pushing, `α⃗ = (cos α, sin α)`. Contact is frictionless,
//! table friction Coulomb, motion quasi-static. For a COR `r` the part turns by
//! `δθ = δx · sin α / (α⃗·(c − r))` per push advance `δx` (equation 3).
//!
//! # Rotation sense and the mirror for counter-clockwise rotation
//!
//! Only the projection `k = α⃗·c` enters the locus. The paper assumes `α⃗·(c − r) > 0`,
//! which (for `0 < α < π`) is clockwise rotation. The edge line at angle `α` is the same line
//! as at angle `α + π`, and equation 3 is unchanged when `α⃗ → −α⃗` (both `sin α` and
//! `α⃗·(c − r)` change sign). So every computation here uses the **axis**
//! `e = sign(α⃗·c) α⃗` and `k = |α⃗·c| = e·c ≥ 0`: the counter-clockwise locus of `(α, c)` is
//! the clockwise construction for the edge orientation `α + π`, i.e. the reflection of the
//! locus of `(α, |α⃗·c|)` across the line through the CM perpendicular to `α⃗` (the locus is
//! symmetric about the axis `e`, so this reflection is also the rotation by π about the CM).
//! The sense itself is the sign of the torque of the contact force about the CM:
//! [`Rotation::Cw`] when `sin α · α⃗·c > 0`, [`Rotation::Ccw`] when it is negative, and
//! [`Rotation::Translation`] when `|α⃗·c| ≤ tol.length · a` (the whole locus is at infinity;
//! Mason 1985). For `0 < α < π` this is the paper's `α⃗·c > 0 ⇔ clockwise`.
//!
//! # Local polar coordinates
//!
//! A point of the locus is written `r = ρ (cos φ · (−e) + sin φ · e⊥)`, `e⊥ = e` turned by
//! +90°: `φ = 0` points to the tip (polar angle `π + α` in the paper's CW case), `φ = π`
//! towards the contact side. The paper's `η` (equation 24, `ε = π + α − η`) is `±φ`. The
//! locus is symmetric in `φ ↦ −φ`, and `α⃗·(c − r) = k + ρ cos φ` (in the mirrored sense).
//!
//! # Closed forms (section 5)
//!
//! * `r_min = a k / (2a + k)` at `φ = π` (equation 31);
//! * `r_tip = a² / k` at `φ = 0`, polar angle `π + α` (CW) (section 5.2.1);
//! * radius of curvature at `r_min`: `a k (k + 2a)² / (k³ + 4a k² + 8a² k + 4a³)` (equation 34);
//! * radius of curvature at the tip: the paper's equation 42 reads `r_tip / (1/2 + r_tip⁴/a⁴)`
//!   (the OCR drops the exponent, restored from `d²r/dε² = r_tip(1/2 − r_tip⁴/a⁴)` and the
//!   polar curvature formula `s = r / (1 − r''/r)` at an extremum). **This fails our test**:
//!   the computed boundary and, independently, the Newton CORs of diametral dipods near the
//!   tip have `s = a⁴ / (2 r_tip³) = (α·c)³ / (2a²)` to 1e-5 relative, i.e.
//!   `d²r/dε² = r_tip(1 − 2 r_tip⁴/a⁴)`, twice the printed value. Equation 42 is too large by
//!   a factor tending to 2 for `r_tip ≫ a` (k = 0.2a: 0.00799 vs
//!   0.00400; k = 0.8a: 0.425 vs 0.256). The paper's approximation `s ≈ a⁴/r_tip³`
//!   (equation 47) is therefore twice the truth too, which errs on the safe (long) side for the
//!   push distance of equation 46 as the paper intends. [`PushGeometry::tip_radius_of_curvature`]
//!   returns the verified value, [`PushGeometry::tip_radius_of_curvature_eq42`] the printed
//!   one;
//! * the boundary crosses the disk at `cos φ = (√(k² + 4a²) − k) / (2a)` (equation 32).
//!
//! # Quotient locus (section 4)
//!
//! `q_r = r² v_r / d_r`. For `|r| < a` its boundary is the circle of radius
//! `b = a r / (r + a)` centred at `−r² r̂ / (r + a)` (equation 20, dipods with one leg at the
//! COR and one at `−a r̂`). For `|r| > a` it is the curve of diametral dipods `±a ω⃗`
//! (equation 21). [`PushGeometry::quotient_boundary`] returns either, as vectors based at the
//! COR.
//!
//! # COR-locus boundary
//!
//! Inside the disk, equation 30 (derived again from equation 29; the OCR is damaged):
//! `cos φ = (ρ √(k² + (ρ + a)²) − a k) / (ρ (ρ + a))`, for `r_min ≤ ρ ≤ a`. Outside, for each
//! diametral dipod angle `ω`, `φ` is the direction of `v_r` (equation 35) and `ρ` solves
//! equation 36, `ρ² = |q_r| (k + ρ cos φ)`, by a bracketed root search.
//!
//! ## Finding beyond the paper: the boundary follows the rim for `k > a/√2`
//!
//! Evaluating equation 36 at `ρ = a` gives, in closed form, `f = k/√2 − a(sin(ω/2) +
//! cos(ω/2))/2`, so the outer branch reaches the disk at `ω → 0` only when `k < a/√2`, and
//! there it meets the inner branch continuously at the equation 32 angle (tested). For
//! `a/√2 ≤ k < a` the outer branch ends on the disk at `cos φ_o = k/a`, at a smaller `|φ|`
//! than the equation 32 crossing: between the two the boundary runs **along the rim** `ρ = a`
//! (CORs at a support point on the rim; for `|r|` just above `a` no support point can sit at
//! the COR and the quotient locus shrinks discontinuously to a half disk). For `k ≥ a` the
//! outer branch is empty, `a²/k ≤ a` is not a boundary point, and the locus lies inside the
//! disk: its farthest points are on the rim. [`LocusShape`] names the three cases; random
//! tripods confirm them (tests/it/locus_sampling.rs).
//!
//! ## Do dipods generate the boundary? (paper, section 4, an empirical claim)
//!
//! Checked, not trusted (tests/it/locus_sampling.rs): the CORs of 131,072 random tripods,
//! k-point supports and rim-corner tripods over 32 random geometries (proptest), and of
//! supports in a non-convex polygon, never fall outside the boundary (beyond twice the
//! polyline's sagitta plus `1e-7 a`); the Newton CORs of diametral dipods lie on the outer
//! branch; rim-corner tripods reach the outer branch and the rim arc to 0.99 of its radius
//! in every direction bin; and the equation 30 branch is exactly where the figure 4-5 dipod (one
//! leg at the COR, one at `−a r̂`) stops pinning the COR at its inner leg. So the claim holds
//! wherever we looked. Interior random tripods fill the locus but approach the equation 30 branch
//! slowly (about 0.95 of it near the disk crossing, 0.93–0.97 of `r_min`, in 10⁵ samples).
//!
//! ## Is the tip the slowest rotation?
//!
//! The slowest rotation `sin α / (α⃗·(c − r))` comes from the COR maximizing `α⃗·(c − r)`,
//! i.e. from the support function of the locus in direction `−e`
//! ([`LocusBoundary::support`]). Numerically (tests/it/locus_closed_forms.rs) the maximizer is
//! the tip for every `k < a` we tried, within the solver tolerance, so the paper's claim
//! holds there; for `k ≥ a` the maximizer is the rim point `−a e` and the maximum is `k + a`.
//!
//! # Examples
//!
//! ```
//! use pushplan::mechanics::locus::{PushGeometry, Rotation};
//! use pushplan::{Tolerances, Vec2};
//! // Pushing +x on a vertical edge above the CM turns the part clockwise.
//! let g = PushGeometry::new(1.0, Vec2::new(0.0, 0.5), 90f64.to_radians()).unwrap();
//! let tol = Tolerances::default();
//! assert_eq!(g.rotation(&tol), Rotation::Cw);
//! assert!((g.r_tip(&tol).unwrap() - 2.0).abs() < 1e-12);
//! let b = g.boundary(256, &tol).unwrap();
//! assert_eq!(b.points().len(), 256);
//! ```

mod boundary;
mod closed_form;
mod polyline;
mod push_geometry;

pub use polyline::{Containment, LocusBoundary};
pub(crate) use push_geometry::rotation_of;
pub use push_geometry::{LocusShape, PushGeometry, Rotation, SlowestRotation};
