//! Monte-Carlo evidence for a plan from the quasi-static simulator, reproducible from a seed.
//!
//! The exact replay ([`crate::verify`]) proves that a plan orients the part; the evidence
//! checks the *distances* it states, by a different route: each run draws an initial
//! orientation and a support distribution and plays the whole plan through a simulator
//! that knows nothing of the bounds, comparing every simulated fence (or jaw) travel with
//! the step's `guaranteed_distance` and the final orientation with the plan's.
//!
//! # A run
//!
//! Run `r` draws from `ChaCha8Rng` seeded with [`Evidence::seed`] on stream `r`
//! ([`crate::mechanics::sample::chunk_rng`]), so the result depends only on the part, the
//! plan, the seed and the number of runs, never on the threads:
//!
//! 1. an initial part-frame normal `ψ₀` facing the first fence, uniform on the circle,
//!    drawn again while it lies within the plan's start margin of a breakpoint (the
//!    guarantee is for those starts only; at a breakpoint the part balances);
//! 2. for pushes, a support distribution inside the part's own polygon, cycling through
//!    four families: a random tripod and a random k-point support (`k` from 4 to 8) of
//!    section 3.3, and a tripod and a k-point support on the polygon's corners (rim
//!    supports: the COR-locus extremes come from them), drawn by
//!    [`crate::mechanics::families::draw_cycling`];
//! 3. each step is simulated from the orientation the previous simulated step left:
//!    pushes with [`crate::mechanics::simulate::simulate_part`] (a fence perpendicular to
//!    its motion, the part's hull about its CM; its step refined near a breakpoint, see
//!    [`MIN_SIM_STEP`]), squeezes with [`simulate_squeeze`](crate::mechanics::squeeze_sim::simulate_squeeze);
//! 4. a **failure** is a simulated travel above the step's guaranteed distance (beyond the
//!    simulator's step tolerance [`STEP_TOLERANCE`] and round-off), a final orientation
//!    that is not one of the plan's (within [`FINAL_ORIENTATION_TOLERANCE`]: the plan
//!    lists every orientation of a turn the part rests in, so a part symmetric only to
//!    within its tolerances must end at its own copy's, not within the slack of another),
//!    or a simulation that does not finish. The largest ratio of simulated to guaranteed travel is kept; it must not
//!    exceed 1 (up to the same tolerance).
//!
//! # Squeezes: no support is sampled
//!
//! Between frictionless parallel jaws that both touch, the part can only turn the way that
//! lowers the jaw separation, and the separation is the width `w(ψ)` at every instant,
//! whatever the support distribution ([`crate::action::distance`]). [`simulate_squeeze`](crate::mechanics::squeeze_sim::simulate_squeeze)
//! therefore follows the rotation down the hull's width directly (from one edge-flush event
//! to the next, see there), without a support; `supports` counts 0 for squeeze runs. The phase before the second jaw touches
//! is not part of the guaranteed distance and is not simulated.
//!
//! # Cost and the default number of runs
//!
//! A simulated push takes about 0.1–1 ms (hundreds of steps of a Newton solve for the
//! COR); a run of a plan costs its steps' sum. [`DEFAULT_RUNS`] is 16: the measured cost per
//! plan is in `docs/batch.md` ("Cost") and `docs/measurements.md`, with its commands.

use std::f64::consts::PI;

use rand::Rng;
use rayon::prelude::*;

use crate::action::capabilities::StepInput;
use crate::angle;
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::families::{draw_cycling, Family};
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::simulate::STEP_TOLERANCE;
use crate::mechanics::support::{corner_tripods, Support, SupportSampler};
use crate::mechanics::StepFunction;
pub use crate::plan::evidence::Evidence;
use crate::plan::evidence::RATIO_DECIMALS;
use crate::plan::{Plan, PlanKind};
use crate::tol::Tolerances;

/// The default number of simulated runs per plan (`--evidence`), chosen from the measured
/// cost (module docs, `docs/batch.md`): enough to meet each support family four times and to start
/// from many orientation classes, cheap enough that evidence does not dominate a batch.
pub const DEFAULT_RUNS: usize = 16;

/// How far (radians) a simulated final orientation may lie from the plan's.
pub const FINAL_ORIENTATION_TOLERANCE: f64 = 1e-6;

/// The seed of a part's plan of `kind` when none is given: a stable hash of the geometry
/// hash and the kind, so that a plan's evidence is reproducible and files are byte-stable.
pub fn default_seed(part: &Part, kind: PlanKind) -> u64 {
    let text = format!("{}:{}", part.geometry_hash(), kind.name());
    crate::hash::stable_hash(text.as_bytes())
}

/// One run's outcome.
#[derive(Debug, Clone, Default)]
struct RunOutcome {
    tripods: usize,
    k_point: usize,
    rim: usize,
    steps: usize,
    max_ratio: f64,
    failure: Option<String>,
    /// The start drawn (`ψ₀`), for [`Evidence::starts_digest`].
    start: Option<f64>,
}

/// The support of a push run's family `family` ([`draw_cycling`], module docs), counted in
/// `out` by what was drawn.
fn draw_support(
    sampler: &SupportSampler,
    corners: &[Support],
    family: usize,
    rng: &mut rand_chacha::ChaCha8Rng,
    out: &mut RunOutcome,
) -> Result<Support, DrawSupportError> {
    let (s, drawn) = draw_cycling(sampler, corners, family, rng).map_err(DrawSupportError)?;
    match drawn {
        Family::Tripod => out.tripods += 1,
        Family::KPoint => out.k_point += 1,
        Family::Rim | Family::Adversarial => out.rim += 1,
    }
    Ok(s)
}

/// No support of any family could be drawn inside the part.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("drawing a support: {0}")]
struct DrawSupportError(MechanicsError);

/// The turn (radians, positive) at which a push from `psi` turning by `rotation` (the
/// simulator's sign: the normal facing the fence goes from `psi` to `psi − rotation`) meets
/// the first knife normal strictly inside its turn, if any.
fn knife_crossed(knives: &[f64], psi: f64, rotation: f64) -> Option<f64> {
    let end = psi - rotation;
    let (lo, hi) = (psi.min(end), psi.max(end));
    knives
        .iter()
        .flat_map(|&n| (-2..=2).map(move |j| n + j as f64 * 2.0 * PI))
        .filter(|&m| m > lo + 1e-9 && m < hi - 1e-9)
        .map(|m| (m - psi).abs())
        .min_by(f64::total_cmp)
}

/// From a recorded trace of `(|rotation|, advance)`: the advance at which the turn reached
/// `turn`, and the turn when the advance reached `budget` (interpolated).
fn trace_at(trace: &[(f64, f64)], turn: f64, budget: f64) -> (f64, f64) {
    let interpolate = |k: usize, key: usize, x: f64| -> f64 {
        let (a, b) = (trace[k - 1], trace[k]);
        let (xa, xb, ya, yb) = if key == 0 {
            (a.0, b.0, a.1, b.1)
        } else {
            (a.1, b.1, a.0, b.0)
        };
        if xb > xa {
            ya + (yb - ya) * (x - xa) / (xb - xa)
        } else {
            yb
        }
    };
    let reach = match trace.iter().position(|&(r, _)| r >= turn) {
        Some(0) => 0.0,
        Some(k) => interpolate(k, 0, turn),
        None => f64::INFINITY,
    };
    let at = match trace.iter().position(|&(_, a)| a >= budget) {
        Some(0) => 0.0,
        Some(k) => interpolate(k, 1, budget),
        None => trace.last().map_or(0.0, |t| t.0),
    };
    (reach, at)
}

pub use crate::mechanics::simulate::MIN_SIM_STEP;

#[allow(clippy::too_many_arguments)]
fn run_once(
    part: &Part,
    plan: &Plan,
    function: &StepFunction,
    push_function: &StepFunction,
    sampler: Option<&SupportSampler>,
    corners: &[Support],
    seed: u64,
    r: usize,
    tol: &Tolerances,
) -> RunOutcome {
    let mut out = RunOutcome::default();
    let mut rng = chunk_rng(seed, r);
    let fail = |out: &mut RunOutcome, m: String| {
        out.failure = Some(format!("run {r}: {m}"));
    };
    // 1. The start, away from the breakpoints by the start margin.
    let margin = plan.start_margin.max(tol.angle);
    let mut psi0 = None;
    for _ in 0..10_000 {
        let p = rng.random_range(0.0..2.0 * PI);
        if matches!(
            function.locate(p, margin),
            crate::mechanics::StepOutcome::Inside(_)
        ) {
            psi0 = Some(p);
            break;
        }
    }
    let Some(psi0) = psi0 else {
        fail(&mut out, "no start outside the start margin".into());
        return out;
    };
    out.start = Some(psi0);
    // 2. The support (pushes).
    let support = match (plan.kind.mechanics().samples_supports(), sampler) {
        (true, Some(s)) => match draw_support(s, corners, r % 4, &mut rng, &mut out) {
            Ok(s) => Some(s),
            Err(m) => {
                fail(&mut out, m.to_string());
                return out;
            }
        },
        _ => None,
    };
    // 3. The steps. World orientation θ with ψ = φ + π − θ.
    let slack = 1e-9 * part.radius();
    let mut theta = plan.steps[0].angle + PI - psi0;
    for (i, step) in plan.steps.iter().enumerate() {
        let psi = angle::normalize(step.angle + PI - theta);
        let input = StepInput {
            part,
            support: support.as_ref(),
            psi,
            function,
            push_function,
            record: !plan.knife_normals.is_empty(),
            tol,
        };
        let s = match plan.kind.mechanics().simulate_step(&input) {
            Ok(s) => s,
            Err(why) => {
                fail(&mut out, format!("step {i}: {why}"));
                return out;
            }
        };
        let (travel, rotation) = match &s.trace {
            // A push past a knife edge (a branch, see `crate::action::branches`): the fence
            // stops at the guaranteed travel, by which the part must have reached the edge;
            // it may still be turning, and the next push starts wherever it then is.
            Some(trace) => {
                let g = step.guaranteed_distance;
                match knife_crossed(&plan.knife_normals, psi, s.rotation) {
                    Some(turn) if s.travel > g * (1.0 + STEP_TOLERANCE) + slack => {
                        let (reach, at_g) = trace_at(trace, turn, g * (1.0 + STEP_TOLERANCE));
                        if reach > g * (1.0 + STEP_TOLERANCE) + slack {
                            fail(
                                &mut out,
                                format!(
                                    "step {i} from ψ = {:.6}°: simulated travel {reach} to the \
                                     knife edge exceeds the guaranteed {g}",
                                    psi.to_degrees()
                                ),
                            );
                        }
                        (reach, s.rotation.signum() * at_g)
                    }
                    _ => (s.travel, s.rotation),
                }
            }
            None => (s.travel, s.rotation),
        };
        out.steps += 1;
        let g = step.guaranteed_distance;
        if g.is_finite() {
            if travel > g * (1.0 + STEP_TOLERANCE) + slack {
                fail(
                    &mut out,
                    format!(
                        "step {i} from ψ = {:.6}°: simulated travel {travel} exceeds the \
                         guaranteed {g}",
                        psi.to_degrees()
                    ),
                );
            }
            if g > 0.0 {
                out.max_ratio = out.max_ratio.max(travel / g);
            }
        }
        theta += rotation;
    }
    // 4. The final orientation: one the plan lists over a full turn (a part symmetric
    // only to within its tolerances too: each copy ends at its own).
    let near = plan
        .final_orientations
        .iter()
        .map(|&t| angle::dist_mod(theta, t, 2.0 * PI))
        .fold(f64::INFINITY, f64::min);
    if near > FINAL_ORIENTATION_TOLERANCE && out.failure.is_none() {
        fail(
            &mut out,
            format!(
                "ends at {:.6}°, {:.3e} rad from the plan's final orientation",
                angle::normalize(theta).to_degrees(),
                near
            ),
        );
    }
    out
}

/// Simulates `runs` runs of `plan` on `part` from `seed` (module docs), in parallel.
///
/// `runs == 0` gives an evidence of no runs.
///
/// # Examples
///
/// ```
/// use pushplan::evidence::{compute, default_seed};
/// use pushplan::plan::PlanKind;
/// use pushplan::planners::{part::plan_part, PlanOptions};
///
/// let part = pushplan::io::load_part("parts/rectangle.ron").unwrap();
/// let pp = plan_part(&part, PlanKind::Push, &PlanOptions::default()).unwrap();
/// let tol = pushplan::Tolerances::default();
/// let ev = compute(&part, &pp.plan, 8, default_seed(&part, PlanKind::Push), &tol);
/// assert_eq!((ev.runs, ev.failures), (8, 0));
/// assert!(ev.max_ratio > 0.0 && ev.max_ratio <= 1.0);
/// ```
pub fn compute(part: &Part, plan: &Plan, runs: usize, seed: u64, tol: &Tolerances) -> Evidence {
    let function = plan.kind.function(part, tol);
    let polygon: Vec<Vec2> = part.vertices_about_cm();
    let push_function = PlanKind::Push.function(part, tol);
    let samples = plan.kind.mechanics().samples_supports();
    let sampler = match samples {
        true => match SupportSampler::polygon(&polygon, tol) {
            Ok(s) => Some(s),
            Err(e) => {
                return Evidence {
                    runs,
                    seed,
                    tripods: 0,
                    k_point_supports: 0,
                    rim_supports: 0,
                    simulated_steps: 0,
                    failures: runs,
                    max_ratio: 0.0,
                    starts_digest: starts_digest(std::iter::empty()),
                    first_failure: Some(format!("no supports inside the part: {e}")),
                }
            }
        },
        _ => None,
    };
    let corners = match samples {
        true => corner_tripods(part.hull(), 64),
        false => Vec::new(),
    };
    let outcomes: Vec<RunOutcome> = (0..runs)
        .into_par_iter()
        .map(|r| {
            run_once(
                part,
                plan,
                &function,
                &push_function,
                sampler.as_ref(),
                &corners,
                seed,
                r,
                tol,
            )
        })
        .collect();
    let scale = 10f64.powi(RATIO_DECIMALS);
    let max_ratio = outcomes.iter().map(|o| o.max_ratio).fold(0.0, f64::max);
    Evidence {
        runs,
        seed,
        tripods: outcomes.iter().map(|o| o.tripods).sum(),
        k_point_supports: outcomes.iter().map(|o| o.k_point).sum(),
        rim_supports: outcomes.iter().map(|o| o.rim).sum(),
        simulated_steps: outcomes.iter().map(|o| o.steps).sum(),
        failures: outcomes.iter().filter(|o| o.failure.is_some()).count(),
        max_ratio: (max_ratio * scale).round() / scale,
        starts_digest: starts_digest(outcomes.iter().map(|o| o.start)),
        first_failure: outcomes.iter().find_map(|o| o.failure.clone()),
    }
}

/// [`Evidence::starts_digest`] of the runs' starts, in run order (`None`: a run that drew
/// none).
fn starts_digest(starts: impl Iterator<Item = Option<f64>>) -> String {
    let mut h = crate::hash::StableHasher::new();
    for s in starts {
        match s {
            Some(x) => h.write(&x.to_bits().to_le_bytes()),
            None => h.write(&[0xff]),
        }
    }
    format!("{:016x}", h.finish())
}

/// The result of [`check`]: the evidence a file states against the one recomputed from its
/// seed.
#[derive(Debug, Clone, PartialEq)]
pub struct EvidenceCheck {
    /// What the file states.
    pub stated: Evidence,
    /// What the simulator gives now from the same seed and number of runs.
    pub recomputed: Evidence,
}

impl EvidenceCheck {
    /// Whether the two are the same (the ratio to its 6 decimals, within one unit of the
    /// last place for round-off across platforms).
    pub fn matches(&self) -> bool {
        self.differences().is_empty()
    }

    /// Each field of the evidence whose stated value differs from the recomputed one:
    /// `(field, stated, recomputed)`, the field as written in the file (`evidence.failures`).
    pub fn differences(&self) -> Vec<(String, String, String)> {
        let (a, b) = (&self.stated, &self.recomputed);
        let mut out = Vec::new();
        let mut count = |name: &str, x: usize, y: usize| {
            if x != y {
                out.push((format!("evidence.{name}"), x.to_string(), y.to_string()));
            }
        };
        count("runs", a.runs, b.runs);
        count("tripods", a.tripods, b.tripods);
        count("k_point_supports", a.k_point_supports, b.k_point_supports);
        count("rim_supports", a.rim_supports, b.rim_supports);
        count("simulated_steps", a.simulated_steps, b.simulated_steps);
        count("failures", a.failures, b.failures);
        if a.seed != b.seed {
            out.push((
                "evidence.seed".into(),
                a.seed.to_string(),
                b.seed.to_string(),
            ));
        }
        if (a.max_ratio - b.max_ratio).abs() > 1.5 * 10f64.powi(-RATIO_DECIMALS) {
            out.push((
                "evidence.max_ratio".into(),
                a.max_ratio.to_string(),
                b.max_ratio.to_string(),
            ));
        }
        if a.starts_digest != b.starts_digest {
            out.push((
                "evidence.starts_digest".into(),
                format!("{:?}", a.starts_digest),
                format!(
                    "{:?} (the runs drawn from seed {})",
                    b.starts_digest, b.seed
                ),
            ));
        }
        out
    }
}

/// The most runs a file may state for [`check`] to recompute (about 100 s of a plan's
/// simulation at the ceiling).
pub const MAX_RUNS: usize = 100_000;

/// A file states more simulated runs than [`check`] recomputes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("field `evidence.runs`: {runs} is more than the {MAX_RUNS} runs verify recomputes")]
pub struct TooManyRuns {
    /// The runs the file states.
    pub runs: usize,
}

/// Recomputes the evidence of a plan from its stated seed and runs.
///
/// # Errors
///
/// [`TooManyRuns`], naming the field `evidence.runs`, when the file states more than
/// [`MAX_RUNS`] (a hostile file must not keep `pushplan verify` busy for ever).
pub fn check(
    stated: &Evidence,
    part: &Part,
    plan: &Plan,
    tol: &Tolerances,
) -> Result<EvidenceCheck, TooManyRuns> {
    if stated.runs > MAX_RUNS {
        return Err(TooManyRuns { runs: stated.runs });
    }
    Ok(EvidenceCheck {
        stated: stated.clone(),
        recomputed: compute(part, plan, stated.runs, stated.seed, tol),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;

    #[test]
    fn evidence_is_reproducible_and_independent_of_threads() {
        let p = rect();
        let tol = Tolerances::default();
        let pp = crate::planners::part::plan_part(
            &p,
            PlanKind::Push,
            &crate::planners::options::PlanOptions::default(),
        )
        .unwrap();
        let a = compute(&p, &pp.plan, 12, 7, &tol);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = pool.install(|| compute(&p, &pp.plan, 12, 7, &tol));
        assert_eq!(a, b);
        assert_eq!(a.tripods + a.k_point_supports + a.rim_supports, 12);
        assert!(a.holds(), "{a:?}");
        let c = compute(&p, &pp.plan, 12, 8, &tol);
        assert_ne!(a.max_ratio, c.max_ratio, "another seed draws other runs");
    }

    #[test]
    fn a_step_entering_next_to_a_breakpoint_is_simulated_with_a_finer_step() {
        // With a fence angle tolerance of 0.0005°, step 2 enters 6e-6 rad from the
        // rectangle's diagonal; a fixed step of 1/400 rad simulated an advance 1.8 times
        // the bound there.
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.001), (0.0, 25.0)];
        let p = Part::new(
            "r",
            "mm",
            v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
            None,
            &tol,
        )
        .unwrap();
        let opts = crate::planners::options::PlanOptions {
            angle_tolerance: 0.0005f64.to_radians(),
            part_tolerances: Some(crate::action::robust::PartTolerances {
                cm: 0.0,
                vertex: 0.0,
            }),
            ..crate::planners::options::PlanOptions::default()
        };
        let pp = crate::planners::part::plan_part(&p, PlanKind::Push, &opts).unwrap();
        let ev = compute(&p, &pp.plan, 8, default_seed(&p, PlanKind::Push), &tol);
        assert!(ev.holds(), "{ev:?}");
        let f = PlanKind::Push.function(&p, &tol);
        let near = crate::mechanics::simulate::push_step_options(&f, 22.620201f64.to_radians());
        assert!(near.max_step < 1e-5, "{near:?}");
    }

    #[test]
    fn a_plan_with_a_halved_distance_fails_its_evidence() {
        let p = rect();
        let tol = Tolerances::default();
        for kind in [PlanKind::Push, PlanKind::Squeeze] {
            let pp = crate::planners::part::plan_part(
                &p,
                kind,
                &crate::planners::options::PlanOptions::default(),
            )
            .unwrap();
            let mut plan = pp.plan.clone();
            for s in &mut plan.steps {
                s.guaranteed_distance *= 0.3;
            }
            let ev = compute(&p, &plan, 16, 1, &tol);
            assert!(ev.failures > 0 && !ev.holds(), "{kind:?}: {ev:?}");
            assert!(ev.first_failure.unwrap().contains("exceeds the guaranteed"));
            // A wrong final orientation fails too.
            let mut plan = pp.plan.clone();
            for t in &mut plan.final_orientations {
                *t = angle::normalize(*t + 0.3);
            }
            let ev = compute(&p, &plan, 4, 1, &tol);
            assert_eq!(ev.failures, 4, "{kind:?}: {ev:?}");
        }
    }
}
