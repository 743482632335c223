//! Plans replayed on parts as made: random convex parts are planned with CM and vertex
//! tolerances and an angle tolerance, then each plan is replayed, with every action's angle
//! off by up to the angle tolerance, on copies of the part whose CM and vertices are moved
//! at random within their tolerances. The perturbed parts' push and squeeze functions come
//! from the test's own sampling (`common`), not the crate's, and the replay from
//! `verify::verify_plan`; every class must end in the claimed orientation.

use std::f64::consts::{PI, TAU};

use proptest::prelude::*;
use pushplan::action::robust::PartTolerances;
use pushplan::action::PlanKind;
use pushplan::geometry::Part;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::verify::verify_plan;
use pushplan::{PlanError, Tolerances, Vec2};
use rand::{Rng, SeedableRng};

use crate::common;

/// A point uniformly inside the disk of radius `r`.
fn in_disk(rng: &mut impl Rng, r: f64) -> (f64, f64) {
    let (t, s) = (
        rng.random_range(0.0..TAU),
        r * rng.random_range(0.0f64..1.0).sqrt(),
    );
    (s * t.cos(), s * t.sin())
}

fn dist_mod(a: f64, b: f64, p: f64) -> f64 {
    let d = (a - b).rem_euclid(p);
    d.min(p - d)
}

proptest! {
    #![proptest_config(crate::proptest_config(32))]

    #[test]
    fn plans_hold_on_parts_perturbed_within_their_tolerances(v in crate::common::star_polygon(5..10), seed in any::<u64>()) {
        let tol = Tolerances::default();
        let verts: Vec<Vec2> = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let Ok(part) = Part::new("random", "mm", verts, None, &tol) else {
            return Ok(());
        };
        let a = part.radius();
        let tols = PartTolerances { cm: 0.005 * a, vertex: 0.001 * a };
        let angle_tol = 0.5f64.to_radians();
        let opts = PlanOptions {
            angle_tolerance: angle_tol,
            part_tolerances: Some(tols),
            ..PlanOptions::default()
        };
        let cm = part.center_of_mass();
        let h = part.hull();
        let shortest_edge = (0..h.len())
            .map(|k| (h[(k + 1) % h.len()] - h[k]).norm())
            .fold(f64::INFINITY, f64::min);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        for kind in PlanKind::ALL {
            let pp = match plan_part(&part, kind, &opts) {
                Ok(pp) => pp,
                Err(PlanError::Unorientable { .. }) => continue,
                Err(e) => return Err(TestCaseError::fail(format!("{kind}: {e}"))),
            };
            let claimed = pp.plan.final_orientations[0];
            let period = pp.plan.period;
            // The last action's angle error moves the final orientation with it, and so
            // may an edge normal turned by the vertex tolerance.
            // A part symmetric only to within its tolerances ends within the difference
            // between its copies of the orientation claimed modulo the smaller period.
            let slack = angle_tol
                + (2.0 * tols.vertex / shortest_edge).min(1.0).asin()
                + pp.plan.symmetry_slack.unwrap_or(0.0)
                + 1e-6;
            for _ in 0..6 {
                let (dx, dy) = in_disk(&mut rng, tols.cm);
                let moved: Vec<(f64, f64)> = v
                    .iter()
                    .map(|&(x, y)| {
                        let (ex, ey) = in_disk(&mut rng, tols.vertex);
                        (x + ex, y + ey)
                    })
                    .collect();
                let c = (cm.x + dx, cm.y + dy);
                let angles: Vec<f64> = pp
                    .plan
                    .angles()
                    .iter()
                    .map(|&phi| phi + rng.random_range(-0.99..0.99) * angle_tol)
                    .collect();
                let f = match kind {
                    PlanKind::Push => common::push_function(&moved, c),
                    PlanKind::Squeeze => common::squeeze_function(&moved),
                    // A push-grasp is the push, then the squeeze from where it left the part:
                    // replayed start by start on the moved part's own two functions (the
                    // composition may not be a step function of the moved part: a squeeze
                    // result outside the push steps leading to it).
                    PlanKind::PushGrasp => {
                        let (Some(push), Some(squeeze)) =
                            (common::push_function(&moved, c), common::squeeze_function(&moved))
                        else {
                            continue;
                        };
                        for k in 0..3600 {
                            let mut theta = (k as f64 + 0.5) * TAU / 3600.0;
                            let mut started = true;
                            for (i, &phi) in angles.iter().enumerate() {
                                let psi = phi + PI - theta;
                                let r = push
                                    .eval(psi, tol.angle)
                                    .and_then(|r| squeeze.eval(r, tol.angle));
                                match r {
                                    Some(r) => theta = phi + PI - r,
                                    // A start on an unstable equilibrium of the first push.
                                    None if i == 0 => {
                                        started = false;
                                        break;
                                    }
                                    None => prop_assert!(
                                        false,
                                        "{kind}: start {k} meets a breakpoint at step {i} on {moved:?}"
                                    ),
                                }
                            }
                            if started {
                                prop_assert!(
                                    dist_mod(theta, claimed, period) < slack,
                                    "{kind}: start {k} ends at {theta}, claimed {claimed} mod {period} (slack {slack})"
                                );
                            }
                        }
                        continue;
                    }
                };
                let Some(f) = f else { continue };
                let r = verify_plan(&f, &angles, &tol).expect("replay");
                prop_assert!(r.failures.is_empty(), "{kind}: {:?} on {moved:?}", r.failures);
                for &fin in &r.final_orientations {
                    prop_assert!(
                        dist_mod(fin, claimed, period) < slack,
                        "{kind}: ends at {fin}, claimed {claimed} mod {period} (slack {slack})"
                    );
                }
            }
        }
    }
}
