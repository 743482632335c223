//! Push-grasp plans (push with one jaw, then squeeze): the first step's stated distance
//! covers every sampled start at least the start margin from every unstable equilibrium of
//! the push, measured as the push then the squeeze one after the other (the push bound of
//! `mechanics::align` and the width drop, not the model's own combination); the function
//! is the push function followed by the squeeze function, sampled independently from the
//! part's vertices; and the closure limits that `plan push-grasp --opening` reports are
//! met by the grasp verdicts of the orientations entering each step.

use std::f64::consts::{PI, TAU};

use pushplan::action::distance::{push_step_distance, width};
use pushplan::action::PlanKind;
use pushplan::grasp::{plan_closure_limits, GraspModel};
use pushplan::io::load_part;
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::squeeze::squeeze_function;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::{angle, Tolerances};

const PARTS: [&str; 5] = [
    "rectangle",
    "hinge-plate",
    "trapezoid",
    "t-part",
    "offset-cm-plate",
];

#[test]
fn the_first_step_covers_every_start_away_from_the_push_breakpoints() {
    let tol = Tolerances::default();
    let opts = PlanOptions::default();
    for name in PARTS {
        let part = load_part(format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let pp = plan_part(&part, PlanKind::PushGrasp, &opts).expect("push-grasp plan");
        assert!(pp.report.is_verified());
        let stated = pp.plan.steps[0].guaranteed_distance;
        let push = push_function(&part, &tol);
        let squeeze = squeeze_function(&part, &tol);
        let breakpoints: Vec<f64> = push.breakpoints().collect();
        let mut worst = 0.0f64;
        for j in 0..3600 {
            let psi = j as f64 * TAU / 3600.0 + 1e-4;
            if breakpoints
                .iter()
                .any(|&b| angle::diff(psi, b).abs() < opts.start_margin)
            {
                continue;
            }
            let r1 = push.eval(psi, tol.angle).unwrap();
            let r1 = psi + angle::diff(r1, psi);
            let d = push_step_distance(&part, psi, r1, &tol).unwrap();
            let r2 = squeeze
                .eval(r1, tol.angle)
                .expect("no squeeze breakpoint at a push result");
            let total = d + (width(&part, r1) - width(&part, r2)).max(0.0);
            worst = worst.max(total);
            assert!(
                total <= stated * (1.0 + 1e-9),
                "{name}: ψ = {:.3}° needs {total} > stated {stated}",
                psi.to_degrees()
            );
        }
        // Not vacuous: the sampled starts come close to the stated worst.
        assert!(
            worst > 0.9 * stated,
            "{name}: worst sampled {worst} of {stated}"
        );
    }
}

#[test]
fn the_closure_limits_keep_every_entering_orientation_guaranteed() {
    let tol = Tolerances::default();
    let opts = PlanOptions::default();
    for name in PARTS {
        let part = load_part(format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let pp = plan_part(&part, PlanKind::PushGrasp, &opts).unwrap();
        let opening = 2.2 * part.radius();
        let limits = plan_closure_limits(&part, &pp.plan, opening, &tol).unwrap();
        let kappa = limits.critical_closure * (1.0 - 1e-9);
        let model = GraspModel::new(&part, PI / 2.0, &tol).unwrap();
        let g = &pp.function;
        // Replay 720 initial orientations; every orientation entering a step (the first
        // step's away from the push breakpoints by the start margin) is guaranteed.
        let breakpoints: Vec<f64> = push_function(&part, &tol).breakpoints().collect();
        let mut checked = 0;
        for j in 0..720 {
            let psi0 = j as f64 * TAU / 720.0 + 1e-4;
            if breakpoints
                .iter()
                .any(|&b| angle::diff(psi0, b).abs() < opts.start_margin)
            {
                continue;
            }
            let mut theta = pp.plan.steps[0].angle + PI - psi0;
            for step in &pp.plan.steps {
                let psi = angle::normalize(step.angle + PI - theta);
                let v = model.verdict_psi(psi, opening, kappa);
                assert!(v.guaranteed, "{name}: {v:?} at κ = {kappa}");
                checked += 1;
                let Some(r) = g.eval(psi, tol.angle) else {
                    panic!("{name}: a breakpoint");
                };
                theta = step.angle + PI - r;
            }
        }
        assert!(checked > 100);
        // A closure 1 % faster fails some entering orientation.
        if limits.critical_closure.is_finite() && limits.critical_closure > 0.0 {
            let worst = limits
                .steps
                .iter()
                .min_by(|a, b| a.critical_closure.total_cmp(&b.critical_closure))
                .and_then(|s| s.worst)
                .unwrap();
            assert!(
                !model
                    .verdict_psi(worst.psi, opening, limits.critical_closure * 1.01)
                    .guaranteed
            );
        }
    }
}
