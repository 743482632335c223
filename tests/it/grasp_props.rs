//! Properties of the guaranteed grasp ranges: a wider opening or a slower closure never
//! shrinks them, a part already flush is always guaranteed, the fastest closure and the
//! smallest opening found for a range guarantee every orientation sampled in it (and a
//! little faster or narrower does not), and knife edges end ranges on both sides.

use std::f64::consts::PI;

use proptest::prelude::*;

use pushplan::geometry::stable::push_stable_edges;
use pushplan::geometry::Part;
use pushplan::grasp::{theta_of, Doubt, GraspModel, GuaranteedRange, RangeEnd};
use pushplan::io::load_part;
use pushplan::{angle, Tolerances, Vec2};

use crate::common::star_polygon;

fn part_of(v: &[(f64, f64)]) -> Option<Part> {
    let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new("p", "mm", v, None, &Tolerances::default()).ok()
}

fn library(name: &str) -> Part {
    load_part(format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"))).expect("part loads")
}

/// Whether every range of `small` lies inside a range of `big` (to 1e-9 rad).
fn covered(small: &[GuaranteedRange], big: &[GuaranteedRange]) -> bool {
    small.iter().all(|s| {
        big.iter().any(|b| {
            let lo = angle::normalize(s.from - b.from + 1e-9);
            lo + s.measure() <= b.measure() + 2e-9
        })
    })
}

proptest! {
    #![proptest_config(crate::proptest_config(48))]

    #[test]
    fn wider_openings_and_slower_closures_never_shrink_the_ranges(
        v in star_polygon(3..12),
        w in 1.0f64..1.6,
        dw in 0.0f64..0.3,
        k in 0.0f64..2.0,
        dk in 0.0f64..1.0,
    ) {
        let Some(p) = part_of(&v) else { return Ok(()) };
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
        let opening = w * 2.0 * p.radius();
        let base = m.ranges(opening, k + dk);
        prop_assert!(covered(&base, &m.ranges(opening * (1.0 + dw), k + dk)));
        prop_assert!(covered(&base, &m.ranges(opening, k)));
    }

    /// The ranges (bisection on the monotone margin) agree with the verdict of each
    /// orientation on its own, sampled every 0.1°, away from the ranges' ends.
    #[test]
    fn the_ranges_are_the_orientations_whose_verdict_is_guaranteed(
        v in star_polygon(3..12),
        w in 1.0f64..1.6,
        k in 0.0f64..2.0,
    ) {
        let Some(p) = part_of(&v) else { return Ok(()) };
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
        let opening = w * 2.0 * p.radius();
        let ranges = m.ranges(opening, k);
        let near_end = |t: f64| {
            ranges.iter().any(|r| {
                angle::diff(t, r.from).abs() < 1e-6 || angle::diff(t, r.to).abs() < 1e-6
            })
        };
        for j in 0..3600 {
            let theta = j as f64 * PI / 1800.0 + 1e-7;
            if near_end(theta) {
                continue;
            }
            let v = m.verdict(theta, opening, k);
            prop_assert_eq!(
                v.guaranteed,
                pushplan::grasp::contains(&ranges, theta),
                "θ = {:.4}°: {:?}",
                theta.to_degrees(),
                v
            );
        }
    }

    #[test]
    fn a_flush_part_is_guaranteed_whatever_the_closure(
        v in star_polygon(3..12),
        k in 0.0f64..1e6,
    ) {
        let Some(p) = part_of(&v) else { return Ok(()) };
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
        for e in push_stable_edges(&p, &tol) {
            let psi = e.normal;
            if m.knife_normals().iter().any(|&n| angle::diff(n, psi).abs() < 1e-3) {
                continue;
            }
            let opening = m.width(psi) * 1.001;
            let verdict = m.verdict(theta_of(psi), opening, k);
            prop_assert!(verdict.guaranteed, "{verdict:?}");
            prop_assert_eq!(verdict.guaranteed_distance, 0.0);
        }
    }
}

#[test]
fn the_fastest_closure_and_smallest_opening_of_a_range_are_tight() {
    let tol = Tolerances::default();
    let p = library("hinge-plate");
    let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
    let opening = 45.0;
    // Around the flush pose at 0° (the long edge on the jaw), 4° to either side.
    let (from, to) = ((-4.0f64).to_radians(), 4.0f64.to_radians());
    let req = m.requirement(from, to, opening, 1.0);
    assert!(req.reason.is_none(), "{:?}", req.reason);
    let kappa = req.critical_closure;
    assert!(kappa > 0.0 && kappa.is_finite());
    for j in 0..=400 {
        let theta = from + (to - from) * j as f64 / 400.0;
        let v = m.verdict(theta, opening, kappa * (1.0 - 1e-9));
        assert!(
            v.guaranteed,
            "{:.4}° at κ = {kappa}: {v:?}",
            theta.to_degrees()
        );
    }
    let faster = m.requirement(from, to, opening, kappa * 1.01);
    assert!(!faster.guaranteed);
    // The smallest opening for κ = 1.
    let w = m.requirement(from, to, opening, 1.0).min_opening;
    assert!(m.requirement(from, to, w * (1.0 + 1e-9), 1.0).guaranteed);
    assert!(!m.requirement(from, to, w * 0.999, 1.0).guaranteed);
    // A range across an unstable equilibrium has no closure at all.
    let across = m.requirement(0.0, 120f64.to_radians(), opening, 1.0);
    assert!(!across.guaranteed && across.reason.is_some());
}

/// The L-bracket's CM lies over a hull vertex: the edge with normal 0° is a knife edge
/// (the part may stop on it or turn on to the edge at 56.3°). With a closure that never
/// closes, the range of the 56.3° edge reaches the knife edge and stops short of it, and
/// starts on the far side of it are not guaranteed: both outcomes are possible.
#[test]
fn ranges_end_at_knife_edges_on_both_sides() {
    let tol = Tolerances::default();
    let p = library("l-bracket");
    let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
    assert_eq!(m.knife_normals().len(), 1);
    let knife = m.knife_normals()[0];
    let ranges = m.ranges(1000.0, 0.0);
    let r = ranges
        .iter()
        .find(|r| angle::diff(r.stable_normal, 56.31f64.to_radians()).abs() < 1e-3)
        .expect("a range for the 56.3° edge");
    assert!(
        r.from_end == RangeEnd::KnifeEdge || r.to_end == RangeEnd::KnifeEdge,
        "{r:?}"
    );
    // The knife edge's world orientation is outside every range.
    let theta_knife = theta_of(knife);
    assert!(!pushplan::grasp::contains(&ranges, theta_knife));
    // Just past the knife edge, away from the 56.3° edge: not guaranteed, for any closure.
    for off_deg in [0.5, 2.0, 10.0] {
        let v = m.verdict(theta_of(knife - f64::to_radians(off_deg)), 1000.0, 0.0);
        assert!(!v.guaranteed);
        assert_eq!(v.doubt, Some(Doubt::KnifeEdge), "{off_deg}°: {v:?}");
    }
    // Starts on the near side (turning away from the knife edge) are guaranteed.
    let v = m.verdict(theta_of(knife + 10f64.to_radians()), 1000.0, 0.0);
    assert!(v.guaranteed, "{v:?}");
}
