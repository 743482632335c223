//! Fence designs for the parts library and random parts: every design verifies by the
//! exact replay and field by field, its angles keep the limits, its last fence has a tail
//! and its final window is at most the tail's end plus the angle tolerance wide, a belt too
//! narrow is refused with the smallest width that works, a part already flush on entry
//! passes.

use std::f64::consts::PI;

use proptest::prelude::*;
use pushplan::angle;
use pushplan::fences::{design, diameter, Belt, DesignOptions, FenceDesign, FenceError, Side};
use pushplan::geometry::Part;
use pushplan::mechanics::push::push_function;
use pushplan::verify::fences::verify_design;
use pushplan::{Tolerances, Vec2};

use crate::cli_support::part_file;

fn load(name: &str) -> Part {
    pushplan::io::load_part_with(part_file(name), &Tolerances::default()).unwrap()
}

fn quick() -> DesignOptions {
    DesignOptions {
        sim_passes: 40,
        ..DesignOptions::default()
    }
}

/// Angles within the limits, push angles on their rails, lengths (tails included) fit the
/// belt with a tip gap of at least the part's diameter, the last fence tailed and the final
/// window at most the tail's end plus the angle tolerance wide.
fn check_limits(d: &FenceDesign, belt: &Belt) {
    let end = d.tail_end_deg.expect("a design with tails");
    assert!(
        d.fences.last().unwrap().tail.is_some(),
        "the last fence has a tail"
    );
    assert!(
        d.final_window_deg <= end + d.angle_tolerance_deg + 1e-9,
        "final window {}° wider than the tail's end {end}° plus the angle tolerance",
        d.final_window_deg
    );
    for f in &d.fences {
        let b = f.angle_deg.to_radians();
        assert!(b >= belt.min_angle - 1e-12 && b <= belt.max_angle + 1e-12);
        assert_eq!(
            Side::of_push_angle(f.push_angle_deg.to_radians())
                .unwrap()
                .0,
            f.side
        );
        let across = f.length * b.sin() + f.tail.as_ref().map_or(0.0, |t| t.across);
        assert!(across + d.part_diameter <= belt.width * (1.0 + 1e-12));
        assert!(f.guaranteed_distance > 0.0);
    }
}

#[test]
fn designs_for_the_parts_library_verify() {
    let tol = Tolerances::default();
    let mut designed = 0;
    // At a belt 12 part diameters wide with the defaults: these get designs; the others
    // are refused with their reasons (the T-part for its angle range, the L-bracket for its
    // knife edge, the blob for a near-straight corner at the tail's end, the 3-4-5
    // triangle, the trapezoid and the offset-CM plate for the belt's width once every fence
    // may be set off by the angle tolerance).
    for name in [
        "rectangle.ron",
        "square.ron",
        "equilateral-triangle.ron",
        "gear-24.ron",
        "five-sided.ron",
        "hinge-plate.ron",
    ] {
        let p = load(name);
        let belt = Belt::new(12.0 * diameter(&p));
        let d = design(&p, &belt, &quick()).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_limits(&d, &belt);
        let m = verify_design(&p, &d, &tol);
        assert!(m.is_empty(), "{name}: {m:?}");
        designed += 1;
    }
    for (name, why) in [
        ("t-part.ron", "with fence angles 2.0°..80.0° a sequence"),
        ("l-bracket.ron", "knife edge"),
        ("blob-1000.ron", "would catch the part"),
        (
            "right-triangle-345.ron",
            "the smallest belt width that fits a design is",
        ),
        (
            "trapezoid.ron",
            "the smallest belt width that fits a design is",
        ),
        (
            "offset-cm-plate.ron",
            "the smallest belt width that fits a design is",
        ),
    ] {
        let p = load(name);
        let belt = Belt::new(12.0 * diameter(&p));
        match design(&p, &belt, &quick()) {
            Err(FenceError::Infeasible { reason }) => {
                assert!(reason.contains(why), "{name}: {reason}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
    assert_eq!(designed, 6);
}

/// Every committed design file reads back and verifies field by field (the simulation
/// rerun with its seed).
#[test]
fn committed_designs_verify() {
    let tol = Tolerances::default();
    let dir = crate::cli_support::root().join("strategies");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".fences.ron") {
            continue;
        }
        let d = pushplan::fences::file::read(&path).unwrap();
        let p = load(&format!("{}.ron", d.part));
        let m = verify_design(&p, &d, &tol);
        assert!(m.is_empty(), "{name}: {m:?}");
        assert_eq!(
            d.belt_width,
            12.0 * diameter(&p),
            "{name}: the catalog's belt"
        );
        n += 1;
    }
    assert!(n >= 3, "{n} designs");
}

/// A tampered design is caught, by field.
#[test]
fn a_changed_field_is_named() {
    let tol = Tolerances::default();
    let p = load("rectangle.ron");
    let d = design(&p, &Belt::new(800.0), &quick()).unwrap();
    let mut e = d.clone();
    e.fences[0].length *= 0.9;
    let m = verify_design(&p, &e, &tol);
    assert!(m.iter().any(|m| m.field == "fences[0].length"), "{m:?}");
    let mut e = d.clone();
    e.fences[1].guaranteed_distance *= 0.5;
    let m = verify_design(&p, &e, &tol);
    assert!(
        m.iter().any(|m| m.field == "fences[1].guaranteed_distance"),
        "{m:?}"
    );
    let mut e = d.clone();
    e.angle_allowance_deg += 0.1;
    let m = verify_design(&p, &e, &tol);
    assert!(m.iter().any(|m| m.field == "angle_allowance_deg"), "{m:?}");
    // A larger CM tolerance than the design was planned for moves the breakpoints more
    // than its margins allow, or at least changes the allowance it states.
    let mut e = d.clone();
    e.cm_tolerance *= 100.0;
    assert!(!verify_design(&p, &e, &tol).is_empty());
    let mut e = d;
    e.fences[1].side = e.fences[0].side;
    assert!(!verify_design(&p, &e, &tol).is_empty());
}

#[test]
fn a_narrow_belt_is_refused_with_the_smallest_width_that_works() {
    let p = load("rectangle.ron");
    let err = design(&p, &Belt::new(300.0), &quick()).unwrap_err();
    let FenceError::Infeasible { reason } = err else {
        panic!("{err}")
    };
    let tail = reason
        .split("smallest belt width that fits a design is ")
        .nth(1)
        .unwrap();
    let w: f64 = tail.split_whitespace().next().unwrap().parse().unwrap();
    assert!(w > 300.0);
    // That width works (with the same default lane, half the belt), a little less does not.
    let ok = design(&p, &Belt::new(w * 1.0001), &quick());
    assert!(ok.is_ok(), "{:?}", ok.err());
    assert!(design(&p, &Belt::new(w * 0.99), &quick()).is_err());
}

#[test]
fn a_lane_narrower_than_the_part_is_refused() {
    let p = load("rectangle.ron");
    let mut belt = Belt::new(800.0);
    belt.entry = Some((0.0, 40.0));
    let err = design(&p, &belt, &quick()).unwrap_err();
    assert!(err.to_string().contains("entry lane"), "{err}");
}

/// A part that arrives already flush against the first fence (a stable orientation) ends
/// where every other does: replayed here with the push function and the windows, not the
/// library's replay.
#[test]
fn a_part_already_flush_on_entry_passes() {
    let tol = Tolerances::default();
    let p = load("rectangle.ron");
    let d = design(&p, &Belt::new(800.0), &quick()).unwrap();
    let f = push_function(&p, &tol);
    let per = d.period_deg.to_radians();
    let fin = d.final_orientations_deg[0].to_radians();
    let phi1 = d.fences[0].push_angle_deg.to_radians();
    for s in &f.steps {
        // Flush on the first fence: ψ is the stable normal itself.
        let mut theta = phi1 + PI - s.result;
        let b0 = pushplan::mechanics::align::guaranteed_advance(
            &p,
            angle::normalize(s.result),
            d.fences[0].side.alpha(d.fences[0].angle_deg.to_radians()),
            &tol,
        )
        .unwrap();
        assert!(
            b0.exact.abs() < 1e-9,
            "flush: no travel needed, got {}",
            b0.exact
        );
        // The angle at which the part leaves a fence: its tail's end, or its tip.
        let gamma = |fence: &pushplan::fences::Fence| {
            fence
                .tail
                .as_ref()
                .map_or(fence.angle_deg, |t| t.end_angle_deg)
                .to_radians()
        };
        for (i, fence) in d.fences.iter().enumerate() {
            let phi = fence.push_angle_deg.to_radians();
            if i > 0 {
                let prev = &d.fences[i - 1];
                // Flush where the part leaves it; both ends of the exit window reach the
                // same normal.
                let sense = prev.side.exit_sense();
                let at_exit = theta + sense * (prev.angle_deg.to_radians() - gamma(prev));
                let ends = [at_exit, at_exit + sense * gamma(prev)];
                let r: Vec<f64> = ends
                    .iter()
                    .map(|t| f.eval(phi + PI - t, tol.angle).unwrap())
                    .collect();
                assert!(angle::diff(r[0], r[1]).abs() < 1e-9);
                theta = phi + PI - r[0];
            } else {
                theta = phi + PI - angle::normalize(s.result);
            }
        }
        // The final orientation is the middle of the last window.
        let last = d.fences.last().unwrap();
        let sense = last.side.exit_sense();
        let eps = d.angle_tolerance_deg.to_radians();
        let at_exit = theta + sense * (last.angle_deg.to_radians() - gamma(last));
        let middle = at_exit + sense * 0.5 * (gamma(last) - eps);
        let dd = (middle - fin).rem_euclid(per);
        assert!(dd.min(per - dd) < 1e-9, "{middle} vs {fin}");
    }
}

fn convex(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<(f64, f64)>> {
    (prop::collection::vec(0.0f64..1.0, n), 0.4f64..1.0).prop_map(|(mut a, sy)| {
        a.sort_by(f64::total_cmp);
        a.iter()
            .map(|t| {
                let t = t * std::f64::consts::TAU;
                (30.0 * t.cos(), 30.0 * sy * t.sin())
            })
            .collect()
    })
}

fn part_of(v: &[(f64, f64)]) -> Option<Part> {
    let tol = Tolerances::default();
    let v: Vec<Vec2> = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new("random", "mm", v, None, &tol).ok()
}

/// A random part gets a design that verifies, or a refusal with a reason (never an error).
fn designs_verify_or_are_refused(v: Vec<(f64, f64)>) -> Result<(), TestCaseError> {
    let Some(p) = part_of(&v) else {
        return Ok(());
    };
    let belt = Belt::new(12.0 * diameter(&p));
    match design(&p, &belt, &quick()) {
        Ok(d) => {
            check_limits(&d, &belt);
            let m = verify_design(&p, &d, &Tolerances::default());
            prop_assert!(m.is_empty(), "{:?}", m);
        }
        Err(FenceError::Infeasible { reason }) => prop_assert!(!reason.is_empty()),
        Err(e) => prop_assert!(false, "{}", e),
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::proptest_config(6))]

    #[test]
    fn random_convex_parts_verify_or_are_refused(v in convex(3..9)) {
        designs_verify_or_are_refused(v)?;
    }

    #[test]
    fn random_star_parts_verify_or_are_refused(v in crate::common::star_polygon(5..12)) {
        designs_verify_or_are_refused(v)?;
    }
}

/// Angle limits too tight are refused with the range that would work, or the statement that
/// none up to 2°..80° does.
#[test]
fn tight_angle_limits_are_refused_with_the_range_needed() {
    let p = load("t-part.ron");
    let err = design(&p, &Belt::new(800.0), &quick())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--fence-min-angle 2 --fence-max-angle 80"),
        "{err}"
    );
    // And that range does give a design, on a belt wide enough.
    let mut wider = Belt::new(3000.0);
    wider.min_angle = 2f64.to_radians();
    wider.max_angle = 80f64.to_radians();
    let d = design(&p, &wider, &quick()).unwrap();
    check_limits(&d, &wider);
    let blob = load("blob-1000.ron");
    let err = design(&blob, &Belt::new(800.0), &quick())
        .unwrap_err()
        .to_string();
    assert!(err.contains("no wider range"), "{err}");
}

/// A regular polygon of `n` sides and circumradius `r`, turned by `turn`.
fn regular(n: usize, r: f64, turn: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let t = turn + k as f64 * std::f64::consts::TAU / n as f64;
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

/// Parts with symmetry get designs (their congruent edges are one resting class): each
/// verifies field by field and keeps the limits.
fn symmetric_part_gets_a_design(v: Vec<(f64, f64)>) -> Result<(), TestCaseError> {
    let p = part_of(&v).expect("a valid part");
    let belt = Belt::new(12.0 * diameter(&p));
    match design(&p, &belt, &quick()) {
        Ok(d) => {
            check_limits(&d, &belt);
            let m = verify_design(&p, &d, &Tolerances::default());
            prop_assert!(m.is_empty(), "{:?}", m);
        }
        Err(e) => prop_assert!(false, "{:?}: {}", v, e),
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::proptest_config(8))]

    #[test]
    fn random_rectangles_get_designs(w in 10.0f64..80.0, ratio in 1.5f64..4.0, turn in 0.0f64..std::f64::consts::TAU) {
        let h = w / ratio;
        let (s, c) = turn.sin_cos();
        let v: Vec<(f64, f64)> = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)]
            .iter()
            .map(|&(x, y)| (c * x - s * y, s * x + c * y))
            .collect();
        symmetric_part_gets_a_design(v)?;
    }

    #[test]
    fn random_regular_polygons_get_designs(n in 3usize..9, r in 5.0f64..50.0, turn in 0.0f64..std::f64::consts::TAU) {
        symmetric_part_gets_a_design(regular(n, r, turn))?;
    }
}

/// A part that no sequence orients is refused with the fewest edges the fences can leave
/// it on: the trapezoid keeps its two parallel edges (normals 180° apart, which no capture
/// interval narrower than 180° can join) apart from the rest, checked here from its push
/// function.
#[test]
fn an_unorientable_part_is_refused_with_what_the_fences_can_do() {
    // The T-part rests on two opposite edges (normals 90° and 270°) that fences of 5°..60°
    // cannot join: after a tailed fence the next one turns the part's normals by ±5°..60°
    // or ±120°..175° (`docs/fences.md`, *What fences can orient*).
    let p = load("t-part.ron");
    let err = design(&p, &Belt::new(2000.0), &quick()).unwrap_err();
    let FenceError::Infeasible { reason } = err else {
        panic!("{err}")
    };
    assert!(
        reason.contains("fewest edges any sequence leaves the part on is 2"),
        "{reason}"
    );
    assert!(reason.contains("states already reached"), "{reason}");
    let f = push_function(&p, &Tolerances::default());
    let widest = f.steps.iter().map(|s| s.to - s.from).fold(0.0, f64::max);
    assert!(widest < PI, "every capture interval is narrower than 180°");
}

/// A part symmetric only to within its tolerances (the 60 × 25 mm rectangle with one
/// vertex moved by 1 µm) is designed modulo the near symmetry: the design states how far
/// the copies' finals differ, verifies field by field, and a stated difference changed is
/// named; the exact rectangle states none.
#[test]
fn a_near_symmetric_part_is_designed_modulo_its_near_symmetry() {
    let tol = Tolerances::default();
    let exact = load("rectangle.ron");
    let v: Vec<Vec2> = exact
        .vertices()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i == 1 {
                p + Vec2::new(0.0, 0.001)
            } else {
                *p
            }
        })
        .collect();
    let p = Part::new("rectangle-near", "mm", v, None, &tol).unwrap();
    assert!(
        push_function(&p, &tol).period > 1.5 * PI,
        "the moved vertex breaks the exact symmetry"
    );
    let belt = Belt::new(12.0 * diameter(&p));
    let d = design(&p, &belt, &quick()).unwrap();
    assert!(
        d.symmetry_slack_deg > 0.0 && d.symmetry_slack_deg < 0.01,
        "{d:?}"
    );
    assert!((d.period_deg - 180.0).abs() < 1e-9);
    let m = verify_design(&p, &d, &tol);
    assert!(m.is_empty(), "{m:?}");
    let mut e = d.clone();
    e.symmetry_slack_deg *= 2.0;
    let m = verify_design(&p, &e, &tol);
    assert!(m.iter().any(|m| m.field == "symmetry_slack_deg"), "{m:?}");
    let n = design(&exact, &belt, &quick()).unwrap();
    assert_eq!(n.symmetry_slack_deg, 0.0);
}
