//! Plans replayed on parts as made: random convex parts are planned with CM and vertex
//! tolerances and an angle tolerance, then each plan is replayed, with every action's angle
//! off by up to the angle tolerance, on copies of the part whose CM and vertices are moved
//! at random within their tolerances. The perturbed parts' push and squeeze functions come
//! from the test's own sampling (`common`), not the crate's, and the replay from
//! `verify::verify_plan`; every class must end in the claimed orientation.

use std::f64::consts::TAU;

use proptest::prelude::*;
use pushplan::action::robust::PartTolerances;
use pushplan::action::PlanKind;
use pushplan::geometry::Part;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::verify::verify_plan;
use pushplan::{Error, PlanError, Tolerances, Vec2};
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
                Err(Error::Plan(PlanError::Unorientable { .. })) => continue,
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
                let f = match kind {
                    PlanKind::Push => common::push_function(&moved, (cm.x + dx, cm.y + dy)),
                    PlanKind::Squeeze => common::squeeze_function(&moved),
                    // The composition of the two, on the moved part as the library builds
                    // it (the composition itself is checked against the push then the
                    // squeeze in `push_grasp_plans.rs`).
                    PlanKind::PushGrasp => {
                        let pts = moved.iter().map(|&(x, y)| pushplan::Vec2::new(x, y)).collect();
                        let c = pushplan::Vec2::new(cm.x + dx, cm.y + dy);
                        pushplan::geometry::Part::new("moved", "mm", pts, Some(c), &tol)
                            .ok()
                            .map(|p| pushplan::action::push_grasp::push_grasp_function(&p, &tol))
                    }
                };
                let Some(f) = f else { continue };
                let angles: Vec<f64> = pp
                    .plan
                    .angles()
                    .iter()
                    .map(|&phi| phi + rng.random_range(-0.99..0.99) * angle_tol)
                    .collect();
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
