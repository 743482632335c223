//! The final orientations a plan states are orientations the part rests in: for a part
//! symmetric only to within its tolerances (a 100 × 4 mm sliver with one corner 0.5 mm
//! high, oriented modulo 180°), each copy of its function ends at its own orientation, and
//! the plan lists those, not the first one shifted by the period. Checked by the
//! quasi-static simulator (pushes run until an edge lies flush), independent of the step
//! function replay that states them.

use std::f64::consts::{PI, TAU};

use pushplan::evidence::FINAL_ORIENTATION_TOLERANCE;
use pushplan::geometry::Part;
use pushplan::job::plans::PlanJob;
use pushplan::mechanics::simulate::{simulate_part, SimOptions};
use pushplan::mechanics::support::corner_tripods;
use pushplan::mechanics::StepOutcome;
use pushplan::plan::PlanKind;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::verify::verify_strategy;
use pushplan::{angle, Tolerances, Vec2};

/// The near-symmetric sliver: a 100 × 4 mm strip whose right end is 4.5 mm high.
fn sliver() -> Part {
    let v = [(0.0, 0.0), (100.0, 0.0), (100.0, 4.5), (0.0, 4.0)];
    let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new("sliver", "mm", v, None, &Tolerances::default()).expect("valid part")
}

fn dist_mod(a: f64, b: f64, p: f64) -> f64 {
    let d = (a - b).rem_euclid(p);
    d.min(p - d)
}

#[test]
fn the_slivers_stated_final_orientations_are_where_the_simulated_part_rests() {
    let tol = Tolerances::default();
    let part = sliver();
    let pp = plan_part(&part, PlanKind::Push, &PlanOptions::default()).expect("a push plan");
    let plan = &pp.plan;
    // The case at hand: oriented modulo 180° while its own function has period 360°.
    let slack = plan
        .symmetry_slack
        .expect("a plan modulo its near symmetry");
    assert!((plan.period - PI).abs() < 1e-12, "{}", plan.period);
    assert!(slack > 1e-3, "the copies differ visibly: {slack}");
    let finals = &plan.final_orientations;
    assert_eq!(finals.len(), 2, "{finals:?}");
    // The stated orientations agree modulo the period to within the stated slack.
    assert!(dist_mod(finals[0], finals[1], plan.period) <= slack + 1e-9);
    // Every start at least the start margin from an unstable equilibrium, pushed to rest at
    // every step by the simulator, with the part's corner tripods in turn.
    let own = PlanKind::Push.function(&part, &tol);
    let supports = corner_tripods(&part.vertices_about_cm(), 8);
    assert!(!supports.is_empty());
    let sim = SimOptions::default();
    let mut reached = vec![0usize; finals.len()];
    let n = 720;
    let mut runs = 0;
    for k in 0..n {
        let theta0 = (k as f64 + 0.5) * TAU / n as f64;
        let phi1 = plan.steps[0].angle;
        if !matches!(
            own.locate(phi1 + PI - theta0, plan.start_margin),
            StepOutcome::Inside(_)
        ) {
            continue;
        }
        let support = &supports[k % supports.len()];
        let mut theta = theta0;
        for (i, step) in plan.steps.iter().enumerate() {
            let psi = angle::normalize(step.angle + PI - theta);
            let s = simulate_part(part.hull(), support, psi, 0.5 * PI, &sim, &tol)
                .unwrap_or_else(|e| panic!("start {theta0}: step {i} from ψ = {psi}: {e}"));
            theta = step.angle + PI - (psi - s.rotation);
        }
        runs += 1;
        let (j, d) = finals
            .iter()
            .map(|&t| dist_mod(theta, t, TAU))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d <= FINAL_ORIENTATION_TOLERANCE,
            "start {:.3}° ends at {:.6}°, {d:.3e} rad from the nearest stated {:.6}°",
            theta0.to_degrees(),
            angle::normalize(theta).to_degrees(),
            finals[j].to_degrees()
        );
        reached[j] += 1;
    }
    assert!(runs > n / 2, "only {runs} starts");
    assert!(
        reached.iter().all(|&r| r > 0),
        "a stated orientation no start reaches: {:?} reached {reached:?}",
        finals.iter().map(|t| t.to_degrees()).collect::<Vec<_>>()
    );
}

/// `verify` recomputes the orientations the part rests in: the file states them, and the
/// first orientation shifted by the period (what plans stated before) is a mismatch named
/// `final_orientations_deg`, and so is a file that lists its copies a period apart.
#[test]
fn verify_recomputes_the_slivers_final_orientations() {
    let tol = Tolerances::default();
    let part = sliver();
    let planned = PlanJob::new(PlanKind::Push, PlanOptions::default(), 16)
        .plan(&part)
        .expect("a verified plan with its evidence");
    let file = &planned.file;
    let check = verify_strategy(file, &part, &tol).unwrap();
    assert!(check.is_verified(), "{:?}", check.mismatches);
    let f = &file.final_orientations_deg;
    assert_eq!(f.len(), 2);
    assert!(
        (f[1] - f[0] - 180.0).abs() > 0.1,
        "the copies end a period apart: {f:?}"
    );
    let mut shifted = file.clone();
    shifted.final_orientations_deg = vec![f[0], f[0] + 180.0];
    let check = verify_strategy(&shifted, &part, &tol).unwrap();
    assert!(
        check
            .mismatches
            .iter()
            .any(|m| m.field == "final_orientations_deg"),
        "{:?}",
        check.mismatches
    );
}
