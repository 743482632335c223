//! Property tests of the planners on random convex and star-shaped parts built with the
//! real part model (`Part::new`, `push_function`, `squeeze_function`, the distances of
//! `action::distance`), through `planners::part::plan_part`.
//!
//! - every plan replays exactly to one orientation (`verify_plan`), and an independent
//!   simulation (downhill walk on the support heights of the vertices, no step function)
//!   from random initial orientations ends in that orientation modulo the period;
//! - the search and Goldberg's algorithm give the same length;
//! - length ≤ 2n − 1 for n hull vertices (Chen & Ierardi 1995);
//! - the length does not change when the part is rotated or its vertex list shifted.

use std::f64::consts::{PI, TAU};

use proptest::prelude::*;
use pushplan::geometry::Part;
use pushplan::plan::PlanKind;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::{Tolerances, Vec2};
use rand::{Rng, SeedableRng};

/// Sorted angles with gaps of at least a fraction of the mean gap.
fn angles(n: usize) -> impl Strategy<Value = Vec<f64>> {
    (prop::collection::vec(0.3f64..1.0, n), 0.0..TAU).prop_map(|(g, start)| {
        let total: f64 = g.iter().sum();
        let mut a = start;
        g.iter()
            .map(|w| {
                let t = a;
                a += w / total * TAU;
                t
            })
            .collect()
    })
}

/// A convex polygon: vertices on an ellipse with random axes.
fn convex() -> impl Strategy<Value = Vec<Vec2>> {
    (3usize..=9)
        .prop_flat_map(|n| (angles(n), 1.0f64..3.0))
        .prop_map(|(a, ax)| a.iter().map(|t| Vec2::new(ax * t.cos(), t.sin())).collect())
}

/// A star-shaped polygon about the origin: sorted angles, random radii.
fn star() -> impl Strategy<Value = Vec<Vec2>> {
    (4usize..=10)
        .prop_flat_map(|n| (angles(n), prop::collection::vec(0.4f64..1.0, n)))
        .prop_map(|(a, r)| {
            a.iter()
                .zip(&r)
                .map(|(t, r)| Vec2::new(r * t.cos(), r * t.sin()))
                .collect()
        })
}

fn part(v: Vec<Vec2>) -> Option<Part> {
    Part::new("random", "mm", v, None, &Tolerances::default()).ok()
}

/// The potential of the action about the CM: support height (push) or width (squeeze)
/// of the vertices in part-frame direction `psi`.
fn potential(verts: &[Vec2], kind: PlanKind, psi: f64) -> f64 {
    let u = Vec2::new(psi.cos(), psi.sin());
    let hi = verts.iter().map(|v| v.dot(&u)).fold(f64::MIN, f64::max);
    match kind {
        PlanKind::Push => hi,
        PlanKind::Squeeze => hi + verts.iter().map(|v| -v.dot(&u)).fold(f64::MIN, f64::max),
        PlanKind::PushGrasp => unreachable!("a push-grasp descends the push, then the squeeze"),
    }
}

/// Walks downhill from `psi` to the local minimum of the potential. Like the part model
/// (`pushplan::tol::MIN_WELL_DEPTH_RATIO`), a well shallower than `depth` is walked over:
/// the walk climbs on while the potential stays within `depth` of the well's bottom, and
/// resumes the descent when it drops below the bottom again, onwards or, failing that, back
/// over the wall it came down (a start on a shallow well's low wall). The bottom is refined by
/// ternary search before the climb, so the depth is measured from the true minimum and not
/// from the last grid point (at a kink the two differ by up to slope × `H`, far more than
/// the depth tolerance).
fn descend(verts: &[Vec2], kind: PlanKind, psi: f64, depth: f64) -> f64 {
    if kind == PlanKind::PushGrasp {
        let pushed = descend(verts, PlanKind::Push, psi, depth);
        return descend(verts, PlanKind::Squeeze, pushed, depth);
    }
    let g = |x: f64| potential(verts, kind, x);
    const H: f64 = 1e-4;
    const MAX_CLIMB: usize = 5_000;
    let mut dir: f64 = if g(psi + H) < g(psi - H) { 1.0 } else { -1.0 };
    let mut x = psi;
    let refine = |x: f64| {
        let (mut lo, mut hi) = (x - H, x + H);
        for _ in 0..60 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if g(m1) < g(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        0.5 * (lo + hi)
    };
    'walk: loop {
        while g(x + dir * H) < g(x) {
            x += dir * H;
        }
        x = refine(x);
        let base = g(x);
        // Onwards first, then back: a start just inside a shallow well's lower wall is
        // also merged away by the model, which then sends it over the low side.
        for side in [dir, -dir] {
            let mut y = x;
            for _ in 0..MAX_CLIMB {
                y += side * H;
                let gy = g(y);
                if gy > base + depth {
                    break;
                }
                if gy < base {
                    x = y;
                    dir = side;
                    continue 'walk;
                }
            }
        }
        break;
    }
    x
}

fn dist_mod(a: f64, b: f64, p: f64) -> f64 {
    let d = (a - b).rem_euclid(p);
    d.min(p - d)
}

/// Planning without an angle tolerance beyond the numerical one: the properties here (every
/// orientable part has a plan, at most `2n − 1` steps, invariance) are those of exact
/// planning; `tests/it/tolerances.rs` checks plans under a tolerance.
fn combinatorial() -> PlanOptions {
    PlanOptions::exact()
}

/// Whether planning `p` for `kind` refuses it for a knife edge (a well too shallow to
/// count, or a neutral equilibrium): a case for `tests/it/knife_edges.rs`, not for these
/// properties.
fn knife_edged(p: &pushplan::geometry::Part, kind: PlanKind) -> bool {
    let none = pushplan::action::robust::PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    };
    !kind.knife_edges(p, &none).is_empty()
}

fn check(v: Vec<Vec2>) -> Result<(), TestCaseError> {
    let Some(p) = part(v) else {
        return Err(TestCaseError::reject("invalid part"));
    };
    let verts: Vec<Vec2> = p
        .vertices()
        .iter()
        .map(|x| x - p.center_of_mass())
        .collect();
    let n = p.hull().len();
    let depth = pushplan::tol::MIN_WELL_DEPTH_RATIO * p.radius();
    for kind in PlanKind::ALL {
        if knife_edged(&p, kind) {
            continue;
        }
        let pp = match plan_part(&p, kind, &combinatorial()) {
            Ok(pp) => pp,
            // A push-grasp whose squeeze leaves the push steps that lead to it.
            Err(pushplan::PlanError::Unorientable { reason }) if kind == PlanKind::PushGrasp => {
                prop_assert!(reason.contains("outside that range"), "{reason}");
                continue;
            }
            Err(e) => return Err(TestCaseError::fail(format!("{kind}: {e}"))),
        };
        prop_assert!(pp.report.is_verified(), "{kind:?} plan does not verify");
        prop_assert!(
            pp.plan.steps.len() < 2 * n,
            "{} steps for n = {n}",
            pp.plan.steps.len()
        );
        prop_assert_eq!(pp.goldberg_steps, Some(pp.plan.steps.len()));
        // Independent simulation, when the plan's margins leave room for the walk's step.
        // A well whose depth is within a factor of two of the depth tolerance is kept or
        // merged by the part model on a knife edge (its exact depth against the threshold),
        // so the walk runs at half and at twice the tolerance and a trajectory on which the
        // two disagree is not judged.
        let margin_ok = pp.plan.min_margin().is_none_or(|m| m > 1e-2);
        if margin_ok {
            let per = pp.report.period;
            let want = pp.report.final_orientations[0];
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            'start: for _ in 0..8 {
                let mut theta: f64 = rng.random_range(0.0..TAU);
                for s in &pp.plan.steps {
                    let psi = s.angle + PI - theta;
                    let r = descend(&verts, kind, psi, 0.5 * depth);
                    if dist_mod(r, descend(&verts, kind, psi, 2.0 * depth), TAU) > 1e-6 {
                        continue 'start;
                    }
                    theta = s.angle + PI - r;
                }
                prop_assert!(
                    dist_mod(theta, want, per) < 1e-5,
                    "{kind:?}: simulated end {theta} vs {want} mod {per}"
                );
            }
        }
    }
    Ok(())
}

fn lengths(v: Vec<Vec2>) -> Option<[usize; 2]> {
    let p = part(v)?;
    let opts = combinatorial();
    if PlanKind::ALL.iter().any(|&k| knife_edged(&p, k)) {
        return None;
    }
    Some(
        [PlanKind::Push, PlanKind::Squeeze]
            .map(|k| plan_part(&p, k, &opts).unwrap().plan.steps.len()),
    )
}

fn invariance(v: Vec<Vec2>, beta: f64, shift: usize) -> Result<(), TestCaseError> {
    let Some(base) = lengths(v.clone()) else {
        return Err(TestCaseError::reject("invalid part"));
    };
    let (s, c) = beta.sin_cos();
    let mut moved: Vec<Vec2> = v
        .iter()
        .map(|p| Vec2::new(c * p.x - s * p.y + 3.0, s * p.x + c * p.y - 1.0))
        .collect();
    let k = shift % moved.len();
    moved.rotate_left(k);
    let Some(other) = lengths(moved) else {
        return Err(TestCaseError::reject("rotated part invalid"));
    };
    prop_assert_eq!(base, other, "rotated by {} rad, shifted by {}", beta, k);
    Ok(())
}

proptest! {
    #![proptest_config(crate::proptest_config(64))]

    #[test]
    fn convex_part_plans_verify_simulate_and_are_short(v in convex()) {
        check(v)?;
    }

    #[test]
    fn star_part_plans_verify_simulate_and_are_short(v in star()) {
        check(v)?;
    }

    #[test]
    fn plan_length_is_invariant_under_rotation_and_vertex_shift(
        v in prop_oneof![convex(), star()],
        beta in 0.0..TAU,
        shift in 0usize..10,
    ) {
        invariance(v, beta, shift)?;
    }
}
