//! Planner and verifier tests on step functions of polygons built by the sampling helper
//! in `tests/it/common` (independent of the crate's part model).
//!
//! Distances are the test stand-in [`crate::common::stand_in_distance`] (the rotation), not the
//! mechanics' bound.

use std::f64::consts::{PI, TAU};

use proptest::prelude::*;
use pushplan::action::FunctionModel;
use pushplan::mechanics::StepFunction;
use pushplan::plan::{Plan, PlanKind};
use pushplan::planners::{self, PlanOptions};
use pushplan::verify::verify_plan;
use pushplan::{PlanError, Tolerances};
use rand::{Rng, SeedableRng};

use crate::common::{centroid, hull, push_function, rotate, squeeze_function, stand_in_distance};

/// Options for the combinatorial properties of the planners (shortest plans, Goldberg's
/// length, invariance): no angle tolerance beyond the numerical one, so that every
/// orientable function has a plan (`tests/it/tolerances.rs` checks the tolerance).
fn combinatorial() -> PlanOptions {
    PlanOptions::exact()
}

/// [`planners::plan`] on the function `f` costed by `d`.
fn plan_fn(
    kind: PlanKind,
    f: &StepFunction,
    d: fn(f64, f64) -> f64,
    opts: &PlanOptions,
) -> Result<pushplan::plan::Plan, pushplan::PlanError> {
    planners::plan(&FunctionModel::new(kind, f.clone(), d), opts)
}

/// [`planners::plan_goldberg`] on the function `f` costed by `d`.
fn goldberg_fn(
    kind: PlanKind,
    f: &StepFunction,
    d: fn(f64, f64) -> f64,
    opts: &PlanOptions,
) -> Result<pushplan::plan::Plan, pushplan::PlanError> {
    planners::plan_goldberg(&FunctionModel::new(kind, f.clone(), d), opts)
}

fn squeeze(verts: &[(f64, f64)]) -> StepFunction {
    squeeze_function(verts).expect("well-separated extremes")
}

fn plan_of(kind: PlanKind, f: &StepFunction) -> Plan {
    plan_fn(kind, f, stand_in_distance, &combinatorial()).expect("plan")
}

/// Replays the plan on random initial orientations with [`StepFunction::eval`] (a check
/// separate from `verify_plan`) and returns the final orientations modulo the period.
fn replay_random(f: &StepFunction, p: &Plan, samples: usize) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let tol = Tolerances::default().angle;
    let mut out = Vec::new();
    for _ in 0..samples {
        let mut theta: f64 = rng.random_range(0.0..TAU);
        let mut ok = true;
        for s in &p.steps {
            match f.eval(s.angle + PI - theta, tol) {
                Some(r) => theta = s.angle + PI - r,
                None => ok = false,
            }
        }
        if ok {
            out.push(theta.rem_euclid(f.period));
        }
    }
    out
}

fn same_mod(a: f64, b: f64, p: f64) -> bool {
    let d = (a - b).rem_euclid(p);
    d.min(p - d) < 1e-7
}

fn check_known(verts: &[(f64, f64)], want_len: usize, want_period_deg: f64) {
    let f = squeeze(verts);
    assert!(
        (f.period.to_degrees() - want_period_deg).abs() < 1e-6,
        "period {}°",
        f.period.to_degrees()
    );
    let p = plan_of(PlanKind::Squeeze, &f);
    assert_eq!(p.steps.len(), want_len, "{p:?}");
    let g = goldberg_fn(PlanKind::Squeeze, &f, stand_in_distance, &combinatorial()).unwrap();
    assert_eq!(g.steps.len(), want_len);
    let r = verify_plan(&f, &p.angles(), &Tolerances::default()).unwrap();
    assert!(r.is_verified(), "{r:?}");
    assert!(same_mod(
        r.final_orientations[0],
        p.final_orientations[0],
        f.period
    ));
}

#[test]
fn rectangle_needs_two_squeezes() {
    check_known(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)], 2, 180.0);
}

#[test]
fn square_needs_one_squeeze() {
    check_known(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], 1, 90.0);
}

#[test]
fn equilateral_triangle_needs_one_squeeze() {
    let h = 3f64.sqrt() / 2.0;
    check_known(&[(0.0, 0.0), (1.0, 0.0), (0.5, h)], 1, 60.0);
}

#[test]
fn right_345_triangle_needs_one_squeeze_with_period_180() {
    check_known(&[(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)], 1, 180.0);
}

#[test]
fn one_squeeze_does_not_orient_a_rectangle() {
    // The planner's answer of 2 is not an artefact: one squeeze leaves two orientations.
    let f = squeeze(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)]);
    let r = verify_plan(&f, &[0.4], &Tolerances::default()).unwrap();
    assert_eq!(r.final_orientations.len(), 2);
    assert!(!r.is_verified());
}

#[test]
fn rectangle_cannot_be_unique_modulo_360_by_squeezing() {
    let f = squeeze(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)]);
    let opts = PlanOptions {
        unique_modulo_full_turn: true,
        ..Default::default()
    };
    let e = plan_fn(PlanKind::Squeeze, &f, stand_in_distance, &opts).unwrap_err();
    assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
}

#[test]
fn requested_final_normal_and_orientation_are_met() {
    let f = squeeze(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)]);
    // Normals modulo π: 0 (the short edges, wide step) and π/2 (long edges).
    for normal in [0.0, PI / 2.0] {
        let opts = PlanOptions {
            final_normal: Some(normal),
            final_orientation: Some(0.3),
            ..Default::default()
        };
        let p = plan_fn(PlanKind::Squeeze, &f, stand_in_distance, &opts).unwrap();
        assert!(same_mod(p.final_normal, normal, PI), "{p:?}");
        let r = verify_plan(&f, &p.angles(), &Tolerances::default()).unwrap();
        assert!(r.is_verified());
        assert!(same_mod(r.final_orientations[0], 0.3, PI), "{r:?}");
    }
}

#[test]
fn push_plans_of_known_parts_verify() {
    for verts in [
        vec![(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)],
        vec![(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)],
        vec![(0.0, 0.0), (3.0, 0.0), (3.5, 1.0), (1.0, 2.0)],
    ] {
        let f = push_function(&verts, centroid(&verts)).unwrap();
        let p = plan_of(PlanKind::Push, &f);
        let r = verify_plan(&f, &p.angles(), &Tolerances::default()).unwrap();
        assert!(r.is_verified(), "{verts:?}: {r:?}");
        assert!(p.steps.len() < 2 * verts.len());
    }
}

/// A random convex polygon: hull of points at sorted random angles and radii.
fn polygon() -> impl Strategy<Value = Vec<(f64, f64)>> {
    (3usize..=9, any::<u64>()).prop_map(|(n, seed)| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut a: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
        a.sort_by(f64::total_cmp);
        let pts = a
            .iter()
            .map(|&t| {
                let r = rng.random_range(0.5..1.5);
                (r * t.cos(), r * t.sin())
            })
            .collect();
        hull(pts)
    })
}

fn functions(verts: &[(f64, f64)]) -> Vec<(PlanKind, Option<StepFunction>)> {
    vec![
        (PlanKind::Push, push_function(verts, centroid(verts))),
        (PlanKind::Squeeze, squeeze_function(verts)),
    ]
}

proptest! {
    #![proptest_config(crate::proptest_config(48))]

    #[test]
    fn plans_verify_are_short_and_agree_with_goldberg(verts in polygon()) {
        prop_assume!(verts.len() >= 3);
        let n = verts.len();
        for (kind, f) in functions(&verts) {
            let Some(f) = f else { continue };
            let p = plan_of(kind, &f);
            let r = verify_plan(&f, &p.angles(), &Tolerances::default()).unwrap();
            prop_assert!(r.is_verified(), "{kind:?} {verts:?}: {r:?}");
            prop_assert!(same_mod(r.final_orientations[0], p.final_orientations[0], f.period));
            for t in replay_random(&f, &p, 200) {
                prop_assert!(same_mod(t, p.final_orientations[0], f.period));
            }
            // Chen & Ierardi 1995: at most 2n − 1 actions for an n-gon.
            prop_assert!(p.steps.len() < 2 * n, "{kind:?} n = {n}: {} steps", p.steps.len());
            if let Some(m) = p.min_margin() {
                prop_assert!(r.min_margin.unwrap() >= m - 1e-9);
            }
            let g = goldberg_fn(kind, &f, stand_in_distance, &combinatorial()).unwrap();
            prop_assert_eq!(g.steps.len(), p.steps.len());
            let rg = verify_plan(&f, &g.angles(), &Tolerances::default()).unwrap();
            prop_assert!(rg.is_verified(), "Goldberg {kind:?} {verts:?}: {rg:?}");
            // Goldberg's plan is one of the candidates the exact search compares.
            let exact = PlanOptions { beam_width: usize::MAX, ..combinatorial() };
            let p = plan_fn(kind, &f, stand_in_distance, &exact).unwrap();
            prop_assert!(p.total_distance() <= g.total_distance() + 1e-9);
            // Breadth-first search without Goldberg's bound finds the same length.
            let plain = PlanOptions { interval_pruning: false, max_states: 20_000, ..combinatorial() };
            match plan_fn(kind, &f, stand_in_distance, &plain) {
                Ok(b) => {
                    prop_assert_eq!(b.steps.len(), p.steps.len());
                    prop_assert!((b.total_distance() - p.total_distance()).abs() < 1e-9);
                }
                Err(PlanError::SearchLimit { .. }) => {}
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
    }

    #[test]
    fn plan_length_is_invariant_under_rotation_and_vertex_shift(
        verts in polygon(), a in 0.0..TAU, shift in 0usize..9
    ) {
        prop_assume!(verts.len() >= 3);
        let mut moved = rotate(&verts, a);
        moved.iter_mut().for_each(|v| { v.0 += 3.0; v.1 -= 1.0; });
        let k = shift % moved.len();
        moved.rotate_left(k);
        for ((kind, f), (_, g)) in functions(&verts).into_iter().zip(functions(&moved)) {
            let (Some(f), Some(g)) = (f, g) else { continue };
            prop_assert!((f.period - g.period).abs() < 1e-9);
            prop_assert_eq!(f.steps.len(), g.steps.len());
            let (p, q) = (plan_of(kind, &f), plan_of(kind, &g));
            prop_assert_eq!(p.steps.len(), q.steps.len(), "{:?}", kind);
            // The stand-in distance depends only on rotations, so the optimum is the same.
            prop_assert!((q.total_distance() - p.total_distance()).abs() < 1e-6);
        }
    }
}

#[test]
fn sampling_helper_accepts_most_random_polygons() {
    // Guards the property tests against silently discarding every case.
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut built, mut total) = (0, 0);
    for _ in 0..100 {
        let verts = polygon().new_tree(&mut runner).unwrap().current();
        for (_, f) in functions(&verts) {
            total += 1;
            built += usize::from(f.is_some());
        }
    }
    assert!(built * 10 >= total * 8, "{built} of {total}");
}
