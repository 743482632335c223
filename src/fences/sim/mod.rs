//! The belt simulation of a fence design: random supports inside the part (seeded), random
//! entry orientations and lane positions, through the whole design with its geometry, the
//! part's hull checked against the rails and every fence at every step.
//!
//! # What is modelled
//!
//! Each pass draws an orientation `θ₀`, a lane position (every point of the part inside the
//! entry lane, uniform) and a support: a uniform tripod inside the part (half the passes),
//! a tripod on the part's corners (a quarter), or (a quarter, each in turn) an *adversarial*
//! support concentrated where the tip pushes at the exit: nearly all the weight just inside
//! one hull vertex, at both ends of one hull edge, or at the CM's foot on one hull edge,
//! balanced about the CM by two points on the opposite rim. It draws, per fence
//! independently, the error `e ∈ [−ε, ε]` of the fence's angle as set (`ε` the design's
//! `angle_tolerance_deg`; `−ε`, `+ε` or uniform, each with probability 1/3, after the support
//! and before `θ₀`; [`FenceAngles`] sets them instead): the fence is turned by `e` about its anchor,
//! its tail with it (every tangent angle `+ e`), positive `e` increasing its angle `β` to the
//! belt's motion on either rail. Then, fence by fence, in the world (fences fixed, the belt
//! carrying the part along `+y`), every geometric check and every motion against the fence
//! as set (angle `β' = β + e`, push angle `φ' = 360° − β'` on the left rail, `180° + β'` on
//! the right), what the design claims at its stated angle:
//!
//! 1. *first contact*: the part, carried along `+y`, touches the fence's line; the contact
//!    must lie on the fence (`0 ≤ s ≤ L`) and the part must reach it from upstream (not
//!    behind where it left the previous fence);
//! 2. *alignment*: the quasi-static simulator ([`crate::mechanics::stepper::push`], the
//!    stepper of [`crate::mechanics::simulate::simulate`]) in the world frame: each step turns
//!    the part by at most [`ALIGN_STEP`] about the energy-minimizing COR of the support for
//!    the contact's force ([`crate::mechanics::cor::cor_from`]), then the belt carries the
//!    part until it touches the fence again (the belt frame and the paper frame agree to
//!    rounding: unit test `the_belt_frame_and_the_paper_frame_agree`). At every step the
//!    contact must lie on the fence; the edge reached (its normal read at `φ'`) must be the
//!    push function's at the *stated* push angle (the design keeps every entering window
//!    more than `ε` from a breakpoint, so the fence as set gives the same edge); the belt
//!    travel is compared with the fence's stated guaranteed distance;
//! 3. *flush*: the CM's foot `F` on the flush edge must lie on the fence (between its
//!    anchor and its tip: beyond the tip the part would leave before it is aligned, behind
//!    the anchor it would pivot about it);
//! 4. *slide*: the part translates along the fence (frictionless: it stays flush while `F`
//!    has not passed the tip) in steps of at most [`SLIDE_STEP`] part radii (at most
//!    [`MAX_SLIDE_STEPS`]: the motion is a straight line, so the checks at the steps' ends
//!    cover it) until the exit's start point is at the tip;
//! 5. *exit*: [`crate::fences::exit::simulate_exit_observed`] from there, every step's position
//!    checked; the last step is bisected so that the exit ends exactly when the tip leaves
//!    the part at the edge's trailing end `A` (no slack in the hand-over), from the tip at
//!    `β'` (a tail's end at its end angle `+ e`). The turn is compared with the bound the
//!    file states (`exit_turn_bound_deg`, [`crate::fences::exit_turn_bound`]; a turn at or
//!    beyond it is a failure), must be in the rail's sense, and the tip must not catch the
//!    next edge;
//! 6. *hand-over*: carried along `+y` from where it left the tip, no hull vertex may reach
//!    the fence it left, and the tip's path relative to the part must miss the part; then
//!    the next fence's first contact.
//!
//! At every step of 1–5, every hull vertex must lie on the belt (`0 ≤ x ≤ W`: neither rail
//! crossed, the anchor rail included) and on the part's side of every fence it lies
//! along. After the last fence the orientation (before the last exit turn) must be the
//! design's final orientation modulo the period. Counted: failures (must be 0), by kind
//! ([`SimEvidence::failure_kinds`], with the first of each); the largest ratio of simulated travel to
//! guaranteed (must be ≤ 1); the largest exit turn and its ratio to the bound (must be
//! < 1), also among the adversarial passes alone; the largest share of a fence's length a
//! contact used. Passes whose first contact is within the start margin of an unstable
//! equilibrium of the first fence as set (its push angle with its error) are drawn again
//! (the first fence's distance does not cover them; it is bounded for such starts at every
//! angle within the tolerance, [`crate::fences::fence_advance`]). The angle errors
//! are drawn before `θ₀` for that reason.
//!
//! # What is not
//!
//! Contact with a rail is not simulated, it is a failure: a part touching a rail while on a
//! fence is pushed by two walls, which the simulator does not model. Fences other than the
//! one in contact are checked only for crossing, not for a second contact reached between
//! fences (the layout leaves a part diameter). The belt's friction is the support's
//! (quasi-static, Coulomb, no inertia); the fences are frictionless.
//!
//! # Numbers
//!
//! `cargo run --release --example fence_sim -- parts/NAME.ron strategies/NAME.fences.ron`
//! (10,000 passes, seed 1), on the designs of `strategies/` (the catalog's belt, 12 part
//! diameters, the default lane from one part diameter off the left rail to the middle),
//! measured with every fence at its stated angle ([`FenceAngles::Nominal`]):
//! the rectangle (780 mm belt, 2 fences) 0 failures, travel at most 0.913 of the guarantee,
//! exit turn at most 0.9995 of its bound (0.83 for the adversarial supports), at most 0.69
//! of a fence's length used; the square (1 fence) 0 failures, 0.851, 0.9996 (adversarial
//! 0.71), 0.69; the equilateral triangle (1 fence) 0 failures, 0.546, 0.9999 (adversarial
//! 0.81), 0.59; the 24-tooth gear (2 fences at 2° and 2.5°) 0 failures, 0.931, 0.70
//! (adversarial 0.003), 0.82. The exit bound is tight for long edges (corner tripods turn
//! the edge almost all the way to the belt's direction; the supports concentrated at the
//! tip turn it less) and looser for the gear's short tooth tops, which the tip crosses
//! before the part has turned all the way; the fence lengths are conservative by 1.2× to
//! 1.7× (the length bound uses the disk of radius `a` and the whole guaranteed travel).
//!
//! With the fences set off their angles (the default, errors drawn within 0.5°), on the
//! designs whose layout and distances hold over that tolerance (10,000 passes, seed 1): the
//! rectangle 0 failures, travel at most 0.897 of the guarantee, exit turn at most 0.9992 of
//! its bound (which adds the tolerance to the end's angle; 0.81 adversarial), 0.685 of a
//! fence's length; the square 0, 0.911, 0.817, 0.682; the equilateral triangle 0, 0.541,
//! 0.856, 0.607; the 24-tooth gear 0 failures, travel at most 0.9995. The stepper turns the
//! part at the rate of each step's start, which near an equilibrium overstates the travel:
//! at the default step the gear's pass 2509 (both fences set `+ε`, the part entering fence 2
//! 0.38° from a breakpoint, where it starts turning slowly) read 1.037 of fence 2's
//! guarantee, while the exact bound at its contact orientation and face angle is 85.26 mm
//! against 87.74 simulated; a pass whose travel reads above a guarantee is therefore run
//! again at alignment steps 4 and 16 times finer and the finest result kept
//! (`pass::one_pass`; test `the_gear_holds_its_guarantee_with_both_fences_set_off`).
//! (Before the layout took the
//! tolerance into account, the triangle's old design crossed the right rail in 3,791 of
//! 10,000 such passes: its tail's end, 838 mm downstream of the anchor, moved 7.3 mm towards
//! that rail at `+ε`.) Run with `cargo run --release --example fence_sim -- PART DESIGN
//! 10000 1 [DIVISOR]`, the divisor dividing the steps.
//!
//! *The anchor rail.* With the lane starting at the left rail (the planner's default
//! before it kept a clearance, `(0, W/2)`), a part entering within a few millimetres of the rail meets a left first
//! fence next to its anchor and, turning against it, swings a corner through the rail
//! (by up to 0.08 mm): 14 passes in 10,000 for the rectangle's design, 6 for the square's,
//! 32 for the triangle's (and 1 each with the contact behind the anchor). A lane starting
//! one part radius off the rail removes them all; the default lane keeps a diameter
//! ([`crate::fences::RAIL_CLEARANCE_DIAMETERS`]).
//!
//! # Speed
//!
//! The belt simulation's cost and its largest exit-turn ratio are measured in
//! `docs/measurements.md` ("Conveyor fences"), with the commands that give them: the
//! `fence_sim` example under `/usr/bin/time`, and `cargo bench --bench fences -- simulation`.
//!
//! # Step sizes
//!
//! Alignment [`ALIGN_STEP`] = 1/100 rad, exit [`EXIT_STEP`] = 1/800 rad with at most
//! `4 · step` part radii of CM motion per exit step, slide [`SLIDE_STEP`] = 0.01 radii.
//! Halving all three (test `halving_the_steps_changes_no_stated_digit`, 200 passes): the
//! exit-turn ratios agree to 5 digits (rectangle 0.99535, triangle 0.98170), the length
//! ratios to 4 (0.60546; 0.54404 → 0.54400), the travel ratios to 2 (rectangle 0.5686 → 0.5677, triangle 0.5446 → 0.5428: the
//! default step overstates the travel by about 0.3%, on the safe side of the `≤ 1` check).

mod align;
pub(super) mod evidence;
mod failure;
mod pass;
mod run;
mod steps;
pub mod tail;
mod world;

pub use evidence::{SimEvidence, DEFAULT_PASSES};
pub use run::{simulate_design, simulate_design_with};
pub use steps::{FenceAngles, SimSteps, ALIGN_STEP, EXIT_STEP, MAX_SLIDE_STEPS, SLIDE_STEP};
