//! The guaranteed distances that push plans state, checked by the quasi-static simulator
//! (independent of the bound's lever-arm formula): replay each plan from every initial class
//! and from the edges of the first step's coverage, push with random and corner supports
//! inside the part's own polygon, and compare the simulated fence advance with the step's
//! `guaranteed_distance`.

use std::f64::consts::PI;

use pushplan::io::load_part;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions, STEP_TOLERANCE};
use pushplan::mechanics::support::{corner_tripods, Support, SupportSampler};
use pushplan::plan::PlanKind;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::{angle, Tolerances, Vec2};

/// Supports inside the part's polygon: corner tripods (the worst cases) and random tripods.
fn supports(vertices: &[Vec2], tol: &Tolerances, seed: u64) -> Vec<Support> {
    let mut out = corner_tripods(vertices, 24);
    let sampler = SupportSampler::polygon(vertices, tol).expect("polygon sampler");
    let mut rng = chunk_rng(seed, 0);
    for i in 0..48 {
        let s = if i % 2 == 0 {
            sampler.tripod(&mut rng)
        } else {
            sampler.corner_tripod(&mut rng)
        };
        if let Ok(s) = s {
            out.push(s);
        }
    }
    assert!(out.len() >= 24, "too few supports: {}", out.len());
    out
}

#[test]
fn simulated_pushes_never_exceed_the_plans_guaranteed_distances() {
    let tol = Tolerances::default();
    let opts = PlanOptions::default();
    let alpha = PI / 2.0;
    let sim = SimOptions::default();
    let mut checked = 0usize;
    let mut worst_ratio = 0.0f64;
    for name in [
        "rectangle",
        "hinge-plate",
        "trapezoid",
        "five-sided",
        "t-part",
    ] {
        let path = format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        let part = load_part(&path).expect("part loads");
        let pp = plan_part(&part, PlanKind::Push, &opts).expect("push plan");
        let f = &pp.function;
        let polygon: Vec<Vec2> = part.vertices_about_cm();
        let sups = supports(&polygon, &tol, 7);
        // Starts of the first push: every class middle, and the covered edges of each step
        // (the start margin inside each breakpoint), where the first step's bound is worst.
        let mut starts: Vec<f64> = Vec::new();
        for s in &f.steps {
            starts.push(0.5 * (s.from + s.to));
            for end in [s.from + opts.start_margin, s.to - opts.start_margin] {
                if (end - s.result).abs() > 10.0 * tol.angle && end > s.from && end < s.to {
                    starts.push(end);
                }
            }
        }
        for &psi0 in &starts {
            // World orientation with the first push along φ₁ (ψ = φ + π − θ).
            let phi1 = pp.plan.steps[0].angle;
            let mut theta = phi1 + PI - psi0;
            for (i, step) in pp.plan.steps.iter().enumerate() {
                let psi = angle::normalize(step.angle + PI - theta);
                let Some(result) = f.eval(psi, tol.angle) else {
                    panic!("{name}: step {i} meets a breakpoint from ψ0 = {psi0}");
                };
                if step.guaranteed_distance.is_finite() {
                    for sup in &sups {
                        let s = simulate_part(part.hull(), sup, psi, alpha, &sim, &tol)
                            .expect("simulation runs");
                        let bound = step.guaranteed_distance;
                        assert!(
                            s.advance <= bound * (1.0 + STEP_TOLERANCE) + 1e-9 * part.radius(),
                            "{name}: step {i} from ψ = {psi}: simulated {} > guaranteed {bound}",
                            s.advance
                        );
                        worst_ratio = worst_ratio.max(s.advance / bound);
                        checked += 1;
                    }
                }
                theta = step.angle + PI - result;
            }
        }
    }
    assert!(checked > 1000, "only {checked} simulated pushes");
    // The bound is for the worst start of each step; it must not be vacuous either.
    assert!(
        worst_ratio > 0.5,
        "largest simulated/guaranteed only {worst_ratio}"
    );
    println!("{checked} simulated pushes, largest simulated/guaranteed {worst_ratio:.3}");
}
