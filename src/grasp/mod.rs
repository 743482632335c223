//! Gripper close-rate feasibility: for which initial orientations a closing parallel-jaw
//! gripper is guaranteed to align a part against the jaw that touches it first before the
//! other jaw arrives, and how slowly it must close (the seed paper's section 1: Mason and
//! Paul's hinge grasp "works only for a certain range of initial hinge orientations").
//!
//! # The model
//!
//! Frictionless parallel jaws, quasi-static sliding, any support distribution. The jaws'
//! common normal is the world `y` axis: the *pushing jaw* `J₁` lies below the part and
//! advances along world direction `φ = 90°`, the *other jaw* `J₂` lies above it. A part at
//! world orientation `θ` faces `J₁` with the part-frame normal
//!
//! ```text
//! ψ = φ + π − θ = 270° − θ        (the project convention, crate::mechanics::push)
//! ```
//!
//! At first contact `J₁` touches the part and the jaws are `W` apart (the *opening*). `J₁`
//! touches the part at its support point in direction `ψ` and the part reaches
//! `w(ψ) = ρ(ψ) + ρ(ψ + π)` (the width function) beyond it, so the gap between the part
//! and `J₂` is `W − w(ψ)`. While `J₁` advances a normal distance `p`, the jaws' separation
//! shrinks by `κ·p`, the *closure ratio*, and the part turns from `ψ₀` towards the stable
//! normal `ψ*` of the push function, so
//!
//! ```text
//! gap(p) = W − κ·p − w(ψ(p)).
//! ```
//!
//! Only the jaws' normal motion matters: a frictionless face exerts only a normal force,
//! and sliding a straight face along itself changes nothing for the part.
//!
//! ## The closure ratio of a gripper ([`Closure`])
//!
//! - **Closure ratio** `κ` given directly.
//! - **A gripper translating while closing** (`--speed-ratio R`): the gripper moves along the
//!   jaw normal at speed `V`, pushing with its trailing jaw, and each jaw closes relative to
//!   it at `R·V`. `J₁` moves at `(1 + R)V`, `J₂` towards it at `(R − 1)V`, so the
//!   separation shrinks at `2RV` and `κ = 2R/(1 + R)`: `0` for a gripper that only
//!   translates (a fence: the gap never closes), `1` for `R = 1` (the far jaw stands
//!   still), `→ 2` for a gripper that stands still and closes both jaws (a squeeze).
//! - **The hinge grasp** (`--convergence γ`): both jaws move at the same speed `v`, `J₁`
//!   head-on along its normal and `J₂` on a straight path that converges on the part at
//!   the angle `γ` to the jaw faces (`0 ≤ γ ≤ 90°`). In time `t`, `J₁` advances `p = v·t`
//!   and `J₂` moves `v·t` along its path, `v·t·sin γ` of it along the normal, so
//!   `κ(γ) = 1 + sin γ`: `1` at `γ = 0` (`J₂` slides along its own face and never closes),
//!   `2` at `γ = 90°` (both jaws head-on, a symmetric squeeze). `docs/grasp.svg` draws it.
//!
//! ## The guaranteed push `D(ψ)`
//!
//! The push that turns the part onto its stable edge for every support distribution is the
//! exact bound of [`crate::mechanics::align`] (equation 3 with the COR locus of the
//! circumscribed disk, integrated contact vertex by contact vertex). When `J₁` moves at
//! the angle `α` to its face (`--slant`, default 90°: head-on), that bound is the advance
//! `X(ψ, α)` along its line of motion and the normal push is `D = X·sin α`; since
//! equation 3's lever arm is `α⃗·(c − r)/sin α`, `D` does not depend on `α` (the tests check
//! it), as it should for a frictionless face. The paper's equations 45 + 48 are not used:
//! they are not upper bounds for a slanted jaw (see [`crate::mechanics::align`]).
//!
//! ## The available push
//!
//! On its way from `ψ₀` to `ψ*` the part passes through every pose in between and through
//! no other (the rotation is monotone), so its extent beyond `J₁` is at most
//!
//! ```text
//! w_max(ψ₀) = max { w(ψ) : ψ between ψ₀ and ψ* }
//! ```
//!
//! (computed exactly: the width function is piecewise sinusoidal; its maximum over an
//! interval is at an end, at a kink or at a piece's peak). `J₂` cannot touch the part
//! before `J₁` has pushed `P = (W − w_max)/κ`, the *available push*: conservative, since it
//! charges the widest pose at the moment of the closest approach. The orientation is
//! **guaranteed** when `D < P`, i.e. `κ·D + w_max < W`. The **critical closure**
//! `κ*(ψ₀) = (W − w_max)/D` is the fastest closure for which it still is (unbounded for a
//! part already flush, `D = 0`); for the hinge grasp the **critical convergence angle** is
//! `γ* = asin(κ* − 1)` (90° when `κ* ≥ 2`; none when `κ* < 1`).
//!
//! ## Over all orientations ([`GraspModel::ranges`])
//!
//! On either side of a stable normal, moving the start away from it lengthens the rotation,
//! so `D` grows (see [`crate::mechanics::align::worst_advance_over`]) and the swept interval
//! grows, so `w_max` does not shrink: `κ·D + w_max` is monotone, and the guaranteed starts
//! of one push-function step form one interval around its stable orientation, found by
//! bisection on each side. For a range of orientations inside one step the fastest
//! closure that guarantees it ([`GraspModel::requirement`]) is the smaller `κ*` of its two
//! ends, and the smallest opening the larger `κ·D + w_max`.
//!
//! ## Where ranges end: knife edges
//!
//! - At an **unstable equilibrium** (a breakpoint of the push function: a vertex pointing
//!   straight at `J₁`) the part may turn either way and `D` grows without bound: no range
//!   contains one. A range that would reach it stops `tol.angle` short, and says so
//!   ([`RangeEnd::UnstableEquilibrium`]); the orientations beyond belong to the next step's
//!   range, which is computed on its own.
//! - A **knife edge** ([`PlanKind::knife_edges`](crate::action::PlanKind::knife_edges) for pushes, with the default
//!   part tolerances: a CM over a hull vertex, an edge whose stability flips within the CM
//!   tolerance, a well too shallow to count) may stop the part or let it go on: both are
//!   possible, so the grasp would end in one of two poses. A start whose rotation passes
//!   within a margin of a knife edge's normal (`tol.angle` plus how far the push
//!   function's breakpoints and normals move within the part tolerances,
//!   [`PlanKind::angle_allowance`](crate::action::PlanKind::angle_allowance); on both sides, since within the
//!   tolerances the edge may hold a capture region of its own) is not guaranteed, and a
//!   range stops twice that margin short of it ([`RangeEnd::KnifeEdge`]).
//!
//! # Tightness
//!
//! `tests/it/grasp_sim.rs` runs the quasi-static simulator ([`crate::mechanics::simulate`])
//! with seeded random supports inside the part (random tripods, corner tripods and corner
//! 4-point supports) from starts inside and just outside the guaranteed ranges, and tracks
//! the gap to `J₂` at every step: inside, no support lets `J₂` touch before alignment; just
//! outside, the test prints how often it does. For the hinge plate (45 mm, `κ = 1.5`), the
//! rectangle (70 mm, `κ = 1`), the trapezoid (60 mm, `κ = 0.5`) and the T-part (60 mm,
//! `κ = 2`), seed 1111: 1,968 simulated grasps from inside the ranges, none closing first
//! (the smallest gap 1.8 % of the opening); 0.5° outside, 36 of 984 close first (3.7 %);
//! 3° outside, 274 of 948 (28.9 %). The guarantee is conservative (the circumscribed
//! disk's COR locus; the widest pose charged at the closest approach) without being loose.

mod closure;
mod model;
mod plan;
pub mod tolerance;

pub use closure::{critical_convergence, kappa_of_convergence, kappa_of_speed_ratio, Closure};
pub use model::{
    contains, eroded, measure, psi_of, theta_of, Doubt, GraspModel, GuaranteedRange, RangeEnd,
    Requirement, Verdict, JAW_DIRECTION,
};
pub use plan::{plan_closure_limits, PlanLimits, StepLimit};
