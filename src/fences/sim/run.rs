//! The simulation of a design: its passes in parallel, added up into [`SimEvidence`].

use rayon::prelude::*;

use crate::fences::design::FenceDesign;
use crate::fences::sim::evidence::SimEvidence;
use crate::fences::sim::pass::{one_pass, Ctx, Pass};
use crate::fences::sim::steps::{FenceAngles, SimSteps};
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::families::adversarial_supports;
use crate::mechanics::push::push_function;
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::support::SupportSampler;
use crate::tol::Tolerances;
use crate::tol::BELT_SIM_LENGTH;

/// Simulates `passes` passes of `design` for `part` (module docs), seeded by `seed`, at the
/// default step sizes.
///
/// # Errors
///
/// [`MechanicsError`] when the part cannot be sampled (a support region without the CM).
pub fn simulate_design(
    part: &Part,
    design: &FenceDesign,
    seed: u64,
    passes: usize,
    tol: &Tolerances,
) -> Result<SimEvidence, MechanicsError> {
    simulate_design_with(part, design, seed, passes, tol, &SimSteps::default())
}

/// [`simulate_design`] at the step sizes `steps`.
///
/// # Errors
///
/// As [`simulate_design`], and [`MechanicsError::InvalidParameter`] for a step that is not
/// finite and positive.
pub fn simulate_design_with(
    part: &Part,
    design: &FenceDesign,
    seed: u64,
    passes: usize,
    tol: &Tolerances,
    steps: &SimSteps,
) -> Result<SimEvidence, MechanicsError> {
    for (name, v) in [
        ("alignment step", steps.align),
        ("exit step", steps.exit),
        ("slide step", steps.slide),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name,
                requirement: "finite and positive",
                value: v,
            });
        }
    }
    if let FenceAngles::Fixed(e) = steps.fence_angles {
        if !e.is_finite() {
            return Err(MechanicsError::InvalidParameter {
                name: "fence angle error",
                requirement: "finite",
                value: e,
            });
        }
    }
    let poly: Vec<Vec2> = part.vertices_about_cm();
    let sampler = SupportSampler::polygon(&poly, tol)?;
    let f = push_function(part, tol);
    // Whether corner tripods exist (a square's have the CM on an edge: none does), tried
    // once rather than by every pass's rejection sampler.
    let tripods = sampler
        .corner_tripod(&mut chunk_rng(seed, usize::MAX))
        .is_ok();
    let adversarial = adversarial_supports(&poly, part.hull(), tol);
    let ctx = Ctx {
        part,
        design,
        sampler: &sampler,
        tripods,
        adversarial: &adversarial,
        f: &f,
        seed,
        tol,
        steps,
        eps: BELT_SIM_LENGTH * part.radius(),
    };
    let results: Vec<Pass> = (0..passes)
        .into_par_iter()
        .map(|i| one_pass(&ctx, i))
        .collect();
    let mut ev = SimEvidence {
        seed,
        passes,
        ..SimEvidence::default()
    };
    for r in results {
        if let Some((why, kind)) = r.failure {
            ev.failures += 1;
            ev.failure_kinds
                .entry(kind.to_string())
                .or_insert_with(|| (0, why.clone()))
                .0 += 1;
            if ev.first_failure.is_none() {
                ev.first_failure = Some(why);
            }
        }
        ev.max_travel_ratio = ev.max_travel_ratio.max(r.travel_ratio);
        ev.max_length_ratio = ev.max_length_ratio.max(r.length_ratio);
        ev.max_tail_lever_ratio = ev.max_tail_lever_ratio.max(r.tail_lever_ratio);
        ev.max_exit_turn_deg = ev.max_exit_turn_deg.max(r.exit_turn.to_degrees());
        ev.max_exit_turn_ratio = ev.max_exit_turn_ratio.max(r.exit_ratio);
        if r.adversarial {
            ev.adversarial_passes += 1;
            ev.max_exit_turn_ratio_adversarial =
                ev.max_exit_turn_ratio_adversarial.max(r.exit_ratio);
        }
    }
    Ok(ev)
}
