//! Mechanics of pushing: the COR locus of a disk (Peshkin & Sanderson 1985), support
//! distributions and their energy-minimizing COR, push and squeeze functions.
//!
//! # Equations of the seed paper
//!
//! Peshkin & Sanderson (1985), *The Motion of a Pushed, Sliding Object*, numbered as in the
//! paper. Where the printed form is wrong or damaged, the module docs say so and what the code
//! uses instead.
//!
//! | Equation | Meaning | Implemented by |
//! |---|---|---|
//! | 3 | rotation per unit push advance, `δθ/δx = sin α / (α⃗·(c − r))` | [`locus::PushGeometry::rotation_rate`], [`cor::CorSolution::rotation_rate`], [`distance::tip_lever_advance`], [`align::guaranteed_advance`], [`simulate::simulate`] |
//! | 8 | the energy-minimizing COR: `d α⃗ = v (α⃗·(c − r))` | [`cor::cor`], [`cor::cor_from`] |
//! | 9 | weighted distance of the support from the COR, `d(r) = Σ S_i \|w_i − r\|` | [`support::Support::distance_moment`] |
//! | 10 | weighted direction of the support from the COR, `v(r)` | [`support::Support::direction_moment`] |
//! | 20 | quotient-locus boundary for `\|r\| < a`: a circle of radius `a r / (r + a)` | [`locus::PushGeometry::quotient_boundary`] |
//! | 21 | quotient-locus boundary for `\|r\| > a`: the diametral dipods `±a ω⃗` | [`locus::PushGeometry::quotient_boundary`], [`locus::PushGeometry::boundary`] |
//! | 24 | the polar angle `ε = π + α − η` of a locus point (notation; the code's `φ`) | [`locus`] (module docs) |
//! | 29 | the boundary condition inside the disk, from which equation 30 follows | [`locus`] (module docs) |
//! | 30 | COR-locus boundary inside the disk, `cos φ(ρ)` for `r_min ≤ ρ ≤ a` | [`locus::PushGeometry::boundary`] |
//! | 31 | nearest boundary point, `r_min = a k / (2a + k)` | [`locus::PushGeometry::r_min`], [`locus::PushGeometry::r_min_point`] |
//! | 32 | where the equation 30 branch crosses the disk | [`locus::PushGeometry::disk_crossing_phi`], [`locus::PushGeometry::disk_crossing_angles`] |
//! | 34 | radius of curvature of the boundary at `r_min` | [`locus::PushGeometry::min_radius_of_curvature`] |
//! | 35 | direction `φ` of a boundary point outside the disk (of `v_r`) | [`locus::PushGeometry::boundary`] |
//! | 36 | distance `ρ` of a boundary point outside the disk, `ρ² = \|q_r\| (k + ρ cos φ)` | [`locus::PushGeometry::boundary`] |
//! | 42 | radius of curvature at the tip, as printed (twice the true value) | [`locus::PushGeometry::tip_radius_of_curvature_eq42`]; verified value: [`locus::PushGeometry::tip_radius_of_curvature`] |
//! | 44 | the paper's lever arm, `y = c sin β + r_tip sin α` | [`distance::paper_eq45`] (its integrand) |
//! | 45 | fence advance with the lever arm of equation 44 | [`distance::paper_eq45`], [`align::AdvanceBound::paper_eq45`] |
//! | 46 | push distance involving the tip's radius of curvature `s` | cited only: [`locus`] (module docs), for the safe side of equation 47 |
//! | 47 | the tip's radius of curvature approximated, `s ≈ a⁴ / r_tip³` | [`distance::paper_eq48`] |
//! | 48 | additional advance from the tip's curvature | [`distance::paper_eq48`], [`align::AdvanceBound::paper_eq45_48`] |

pub mod cor;
pub mod error;
pub mod families;
pub mod locus;
pub mod sample;
pub mod simulate;
pub mod step;
pub mod stepper;
pub mod support;

pub use step::{Step, StepFunction, StepOutcome};
pub mod align;
pub mod align_stats;
pub mod distance;
pub mod push;
pub mod squeeze;
pub mod squeeze_sim;
