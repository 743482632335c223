//! Unit tests of the point-outcome planners and of the step table.

use std::f64::consts::{PI, TAU};

use super::classes::{bucket_sort, Scratch};
use super::costs::StepCosts;
use super::dispatch::plan;
use super::options::PlanOptions;
use super::table::rem_period;
use super::table::StepTable;
use crate::action::model::Action;
use crate::action::model::FunctionModel;
use crate::mechanics::Step;
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::plan::{Plan, PlanKind};
use crate::tol::Tolerances;

/// `plan` on the function `f` costed by `d`.
fn plan_fn(
    kind: PlanKind,
    f: &StepFunction,
    d: impl Fn(f64, f64) -> f64 + Sync,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    plan(&FunctionModel::new(kind, f.clone(), d), opts)
}

/// A square-like function: period π/2, one step per period.
fn square() -> StepFunction {
    let steps = (0..4)
        .map(|j| {
            let o = 0.25 * PI + j as f64 * 0.5 * PI;
            Step {
                from: o,
                to: o + 0.5 * PI,
                result: o + 0.25 * PI,
            }
        })
        .collect();
    StepFunction {
        steps,
        period: 0.5 * PI,
    }
}

#[test]
fn one_step_per_period_needs_one_action() {
    let p = plan_fn(
        PlanKind::Push,
        &square(),
        |_, _| 1.0,
        &PlanOptions::default(),
    )
    .unwrap();
    assert_eq!(p.steps.len(), 1);
    assert_eq!(p.final_orientations.len(), 4);
    // The square's normal 90° faces the fence at φ = 0: θ = φ + π − r = π/2 mod π/2.
    assert!(p.final_orientations[0].abs() < 1e-12);
}

#[test]
fn symmetric_part_cannot_be_unique_modulo_a_full_turn() {
    let opts = PlanOptions {
        unique_modulo_full_turn: true,
        ..Default::default()
    };
    let e = plan_fn(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
    assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
    assert!(e.to_string().contains("4-fold"), "{e}");
}

#[test]
fn unstable_final_normal_is_unorientable() {
    let opts = PlanOptions {
        final_normal: Some(0.25 * PI),
        ..Default::default()
    };
    let e = plan_fn(PlanKind::Push, &square(), |_, _| 1.0, &opts).unwrap_err();
    assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
}

#[test]
fn bad_distance_is_an_error_not_a_panic() {
    let e = plan_fn(
        PlanKind::Push,
        &square(),
        |_, _| f64::NAN,
        &PlanOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlanError::InvalidDistance { .. }));
}

#[test]
fn bucket_sort_sorts() {
    let mut x = 0.123f64;
    for n in [0usize, 1, 2, 7, 100, 1000] {
        let v: Vec<(f64, u32, u32)> = (0..n)
            .map(|i| {
                // A clustered sequence in [0, p): many values share a bucket.
                x = (x * 3.7 + 0.31).fract();
                (if i % 3 == 0 { 0.5 * x * x } else { x } * 2.0, i as u32, 0)
            })
            .collect();
        let mut want = v.clone();
        want.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut got = Vec::new();
        bucket_sort(&v, 2.0, &mut got, &mut Vec::new(), &mut Vec::new());
        let values = |w: &[(f64, u32, u32)]| w.iter().map(|e| e.0).collect::<Vec<_>>();
        assert_eq!(values(&got), values(&want), "n {n}");
    }
}

#[test]
fn rem_period_is_rem_euclid_bit_for_bit() {
    for p in [TAU, PI, TAU / 3.0, 0.7] {
        let mut x = -3.0 * p;
        while x < 4.0 * p {
            for y in [x, x.next_up(), x.next_down()] {
                assert_eq!(
                    rem_period(y, p).to_bits(),
                    y.rem_euclid(p).to_bits(),
                    "{y} mod {p}"
                );
            }
            x += 0.000_987_6 * p;
        }
        for k in -3..=4 {
            let y = k as f64 * p;
            for z in [y, y.next_up(), y.next_down()] {
                assert_eq!(
                    rem_period(z, p).to_bits(),
                    z.rem_euclid(p).to_bits(),
                    "{z} mod {p}"
                );
            }
        }
    }
}

#[test]
fn classes_split_at_critical_values() {
    let t = StepTable::new(&square(), &Tolerances::default()).unwrap();
    // One normal, one breakpoint per period: one class of width p.
    let c = t.classes(&[0]);
    assert_eq!(c.len(), 1);
    assert!((c[0].1 - c[0].0 - 0.5 * PI).abs() < 1e-12);
}

/// A function with `n` steps of uneven widths over one period `2π / k`, repeated `k` times.
fn uneven(n: usize, k: usize) -> StepFunction {
    let p = TAU / k as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 5.0)
        .collect();
    let total: f64 = w.iter().sum();
    let mut steps = Vec::new();
    let mut from = 0.3;
    for _ in 0..k {
        for (i, wi) in w.iter().enumerate() {
            let width = wi / total * p;
            let frac = 0.2 + 0.6 * ((i * 31) % 17) as f64 / 17.0;
            steps.push(Step {
                from,
                to: from + width,
                result: from + width * frac,
            });
            from += width;
        }
    }
    let last = steps.len() - 1;
    steps[last].to = steps[0].from + TAU;
    StepFunction { steps, period: p }
}

/// The sweep gives the classes of `classes` and, for each, the image that locating
/// every orientation at the class's middle gives.
#[test]
fn class_images_agree_with_locating_every_orientation() {
    for (n, k) in [(7, 1), (12, 2), (70, 1), (5, 3)] {
        let t = StepTable::new(&uneven(n, k), &Tolerances::default()).unwrap();
        let states: Vec<Vec<usize>> = vec![
            (0..t.per_period).collect(),
            vec![0],
            (0..t.per_period).step_by(2).collect(),
            (0..t.per_period).filter(|i| i % 3 != 1).collect(),
        ];
        for s in states {
            let swept = t.class_images(&s);
            let classes = t.classes(&s);
            assert_eq!(swept.len(), classes.len(), "n {n}, k {k}, state {s:?}");
            for ((lo, hi, img), (clo, chi)) in swept.iter().zip(&classes) {
                assert_eq!((*lo, *hi), (*clo, *chi));
                let want = t
                    .image(&s, 0.5 * (lo + hi))
                    .expect("class middles are inside steps");
                assert_eq!(img, &want, "n {n}, k {k}, state {s:?}, class ({lo}, {hi})");
            }
            // Each orientation's step, the cost from it, and the image's extent.
            let d = |psi: f64, result: f64| 1.0 + psi.sin() + (result - psi).abs();
            let model = FunctionModel::new(PlanKind::Push, uneven(n, k), d);
            let costs = StepCosts::new(&model);
            let at = |delta: f64| Action {
                index: 1,
                angle: delta,
                window: None,
            };
            for limit in [None, Some(0.3 * t.period), Some(0.7 * t.period)] {
                t.sweep_classes(&s, limit, &mut Scratch::default(), |c| {
                    if let Some(l) = limit {
                        assert_eq!(c.fits, t.fits(c.image, l), "limit {l}, state {s:?}");
                    } else {
                        assert!(c.fits);
                    }
                    Ok(())
                })
                .unwrap();
            }
            t.sweep_classes(&s, None, &mut Scratch::default(), |c| {
                let mid = 0.5 * (c.lo + c.hi);
                for (&si, &j) in s.iter().zip(c.steps) {
                    assert_eq!(t.locate(t.results[si] + mid).map(|l| l.0), Some(j));
                }
                let full = t.cost(&s, &at(mid), &costs).unwrap();
                let fast = t.cost_in_class(&s, c.steps, &at(mid), f64::INFINITY, &costs);
                assert_eq!(fast.unwrap(), Some(full));
                let cut = t.cost_in_class(&s, c.steps, &at(mid), 0.5 * full, &costs);
                assert_eq!(cut.unwrap(), None);
                let members = t.members(c.image);
                let e = t.extent(&members).0;
                assert_eq!(t.extent_of_bits(c.image), e);
                for limit in [e, e.next_up(), 0.5 * e, 2.0 * e + 0.1] {
                    assert_eq!(t.fits(c.image, limit), members.len() <= 1 || e < limit);
                }
                Ok(())
            })
            .unwrap();
        }
    }
}
