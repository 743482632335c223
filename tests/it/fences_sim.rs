//! The belt simulation of fence designs (`pushplan::fences::sim`) on the catalog's designs:
//! it passes them (in a lane clear of the first fence's anchor rail), fails them when the
//! geometry is broken (a fence too short, a belt too narrow, parts entering in the corner
//! of the anchor rail), is deterministic for a seed, and agrees with itself at half the
//! step sizes; the fences set off their angles by the design's tolerance turn the parts
//! differently, and without angle errors the passes are those of the stated angles.

use pushplan::fences::file;
use pushplan::fences::sim::{
    simulate_design, simulate_design_with, FenceAngles, SimEvidence, SimSteps,
};
use pushplan::fences::FenceDesign;
use pushplan::geometry::Part;
use pushplan::Tolerances;

use crate::cli_support::{part_file, root};

fn load(name: &str) -> (Part, FenceDesign) {
    let tol = Tolerances::default();
    let part = pushplan::io::load_part_with(part_file(&format!("{name}.ron")), &tol).unwrap();
    let path = root().join("strategies").join(format!("{name}.fences.ron"));
    let mut d = file::read(&path).unwrap();
    // A lane starting one part radius from the left rail: the passes of the full lane that
    // fail are those entering in the corner of the first fence and its anchor rail
    // (`parts_entering_at_the_anchor_rail_can_cross_it`).
    d.entry.0 = d.entry.0.max(d.part_radius);
    (part, d)
}

fn run(part: &Part, d: &FenceDesign, seed: u64, passes: usize) -> SimEvidence {
    simulate_design(part, d, seed, passes, &Tolerances::default()).unwrap()
}

/// [`run`] with the fences' angle errors set by `fence_angles`.
fn run_at(
    part: &Part,
    d: &FenceDesign,
    seed: u64,
    passes: usize,
    fence_angles: FenceAngles,
) -> SimEvidence {
    let steps = SimSteps {
        fence_angles,
        ..SimSteps::default()
    };
    simulate_design_with(part, d, seed, passes, &Tolerances::default(), &steps).unwrap()
}

/// [`run`] with every fence at its stated angle.
fn run_nominal(part: &Part, d: &FenceDesign, seed: u64, passes: usize) -> SimEvidence {
    run_at(part, d, seed, passes, FenceAngles::Nominal)
}

fn kinds(ev: &SimEvidence) -> Vec<&str> {
    ev.failure_kinds.keys().map(|k| k.as_str()).collect()
}

#[test]
fn the_catalog_designs_pass_in_a_lane_clear_of_the_anchor_rail() {
    for name in ["rectangle", "square", "equilateral-triangle"] {
        let (p, d) = load(name);
        let ev = run_nominal(&p, &d, 5, 400);
        assert_eq!(ev.failures, 0, "{name}: {:?}", ev.failure_kinds);
        assert!(
            ev.max_travel_ratio > 0.3 && ev.max_travel_ratio <= 1.0,
            "{name}: {ev:?}"
        );
        // At the stated angles the turns stay below the end's angle, a third of the bound
        // (which adds the angle tolerance) on a tail to 1°.
        assert!(
            ev.max_exit_turn_ratio > 0.3 && ev.max_exit_turn_ratio < 1.0,
            "{name}: {ev:?}"
        );
        assert!(
            ev.max_length_ratio > 0.2 && ev.max_length_ratio <= 1.0,
            "{name}: {ev:?}"
        );
        assert_eq!(ev.adversarial_passes, 100, "{name}");
        assert!(
            ev.max_exit_turn_ratio_adversarial > 0.0 && ev.max_exit_turn_ratio_adversarial < 1.0,
            "{name}: {ev:?}"
        );
    }
}

/// The catalog's designs with every fence set off its angle by a drawn error within the
/// design's tolerance (turned about its anchor, tail and all): no failure of any kind, every
/// travel within its guarantee and every exit turn below its stated bound (the end's angle
/// plus the tolerance). Before the layout took the tolerance into account the triangle's
/// tail end, 838 mm downstream of its anchor, moved 7.3 mm towards the right rail at `+ε`
/// and the part crossed that rail in 3,791 of 10,000 passes.
#[test]
fn the_catalog_designs_pass_with_their_fences_set_off_their_angles() {
    for name in ["rectangle", "square", "equilateral-triangle"] {
        let (p, d) = load(name);
        let ev = run(&p, &d, 5, 400);
        assert_eq!(ev.failures, 0, "{name}: {:?}", ev.failure_kinds);
        assert!(
            ev.max_exit_turn_ratio > 0.5 && ev.max_exit_turn_ratio < 1.0,
            "{name}: {ev:?}"
        );
        assert!(
            ev.max_travel_ratio > 0.3 && ev.max_travel_ratio <= 1.0,
            "{name}: {ev:?}"
        );
        assert!(
            ev.max_length_ratio > 0.2 && ev.max_length_ratio <= 1.0,
            "{name}: {ev:?}"
        );
    }
}

/// Every fence set `+ε` or `−ε` off: the largest exit turn (a corner tripod's, turning its
/// edge almost to the belt's direction from the last tail's end angle) moves by the error,
/// the largest travel changes, and nothing fails (the stated bound includes the tolerance).
#[test]
fn a_fence_set_off_its_angle_turns_the_part_by_its_error() {
    let (p, d) = load("rectangle");
    let eps = d.angle_tolerance_deg.to_radians();
    assert!(eps > 0.0);
    let nominal = run_nominal(&p, &d, 4, 300);
    assert_eq!(nominal.failures, 0, "{nominal:?}");
    for sign in [1.0, -1.0] {
        let off = run_at(&p, &d, 4, 300, FenceAngles::Fixed(sign * eps));
        let shift = off.max_exit_turn_deg - nominal.max_exit_turn_deg;
        assert!(
            (shift - sign * d.angle_tolerance_deg).abs() < 0.05 * d.angle_tolerance_deg,
            "{sign}: the largest exit turn moves by {shift}°"
        );
        assert!(
            (off.max_travel_ratio - nominal.max_travel_ratio).abs() > 1e-3,
            "{sign}: {off:?}"
        );
        assert_eq!(off.failures, 0, "{sign}: {:?}", off.failure_kinds);
    }
}

/// Without angle errors (every fence at its stated angle, nothing drawn) the passes are
/// those of the simulation before it set fences off their angles: the evidence of two
/// designs frozen in `tests/designs/` (the catalog's before the layout took the angle
/// tolerance into account; seed 4, 300 passes) as that simulator measured them.
#[test]
fn without_angle_errors_the_passes_are_those_at_the_stated_angles() {
    let tol = Tolerances::default();
    for (name, travel, exit_deg, exit_adv, length, lever) in [
        (
            "rectangle",
            0.6000576219124367,
            28.79875238369441,
            0.7825181000272208,
            0.5992118986361739,
            0.7971799721280206,
        ),
        (
            "equilateral-triangle",
            0.5276936399917324,
            0.7297098175441004,
            0.45602350122388857,
            0.5660939728008905,
            0.34516554530324073,
        ),
    ] {
        let p = pushplan::io::load_part_with(part_file(&format!("{name}.ron")), &tol).unwrap();
        let path = root()
            .join("tests/designs")
            .join(format!("{name}.fences.ron"));
        let d = file::read(&path).unwrap();
        let ev = run_nominal(&p, &d, 4, 300);
        assert_eq!(ev.failures, 0, "{name}: {ev:?}");
        assert_eq!(ev.adversarial_passes, 75);
        for (what, got, want) in [
            ("travel", ev.max_travel_ratio, travel),
            ("exit turn", ev.max_exit_turn_deg, exit_deg),
            (
                "adversarial exit",
                ev.max_exit_turn_ratio_adversarial,
                exit_adv,
            ),
            ("length", ev.max_length_ratio, length),
            ("tail lever", ev.max_tail_lever_ratio, lever),
        ] {
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{name} {what}: {got} against {want}"
            );
        }
        // The drawn errors change them.
        let drawn = run(&p, &d, 4, 300);
        assert_ne!(drawn.max_travel_ratio, ev.max_travel_ratio, "{name}");
    }
}

#[test]
fn a_fence_too_short_fails_with_the_contact_off_the_fence() {
    let (p, d) = load("rectangle");
    let ev = run_nominal(&p, &d, 2, 400);
    assert_eq!(ev.failures, 0);
    // 20% shorter than the most any pass used of it.
    let mut short = d.clone();
    short.fences[0].length *= 0.8 * ev.max_length_ratio;
    let bad = run_nominal(&p, &short, 2, 400);
    assert!(bad.failures > 0, "{bad:?}");
    assert!(kinds(&bad).contains(&"contact off the fence"), "{bad:?}");
}

#[test]
fn a_belt_narrower_than_the_layout_fails_at_a_rail() {
    let (p, d) = load("rectangle");
    // The first (left) fence's tip leaves a gap of a part diameter to the right rail: half
    // of it is too little for the part passing the tip.
    let f = &d.fences[0];
    let tip_x = f.length * f.angle_deg.to_radians().sin();
    let mut narrow = d.clone();
    narrow.belt_width = tip_x + 0.5 * d.part_diameter;
    narrow.entry.1 = narrow.entry.1.min(narrow.belt_width);
    let bad = run(&p, &narrow, 3, 200);
    assert!(bad.failures > 0, "{bad:?}");
    let k = kinds(&bad);
    assert!(
        k.contains(&"right rail") || k.contains(&"left rail"),
        "{bad:?}"
    );
}

#[test]
fn parts_entering_at_the_anchor_rail_can_cross_it() {
    // The design as written, lane from the left rail: a part entering within a few
    // millimetres of the rail meets the first fence next to its anchor and, turning against
    // it, swings a corner through the rail (about 1 pass in 300 for the triangle).
    let tol = Tolerances::default();
    let p = pushplan::io::load_part_with(part_file("equilateral-triangle.ron"), &tol).unwrap();
    let mut d = file::read(root().join("strategies/equilateral-triangle.fences.ron")).unwrap();
    d.entry.0 = 0.0;
    let ev = run_nominal(&p, &d, 1, 2000);
    assert!(ev.failures > 0, "{ev:?}");
    assert!(kinds(&ev).contains(&"left rail"), "{ev:?}");
    assert!(
        ev.failures <= 40,
        "{} failures: more than the anchor corner",
        ev.failures
    );
}

#[test]
fn the_simulation_is_deterministic_for_a_seed() {
    let (p, d) = load("rectangle");
    let a = run(&p, &d, 9, 200);
    let b = run(&p, &d, 9, 200);
    assert_eq!(a, b);
    let c = run(&p, &d, 10, 200);
    assert_ne!(a.max_travel_ratio, c.max_travel_ratio);
}

#[test]
fn halving_the_steps_changes_no_stated_digit() {
    let tol = Tolerances::default();
    for name in ["rectangle", "equilateral-triangle"] {
        let (p, d) = load(name);
        // At the stated angles: the steps' convergence, not the errors' draws.
        let s = SimSteps {
            fence_angles: FenceAngles::Nominal,
            ..SimSteps::default()
        };
        let full = simulate_design_with(&p, &d, 4, 200, &tol, &s).unwrap();
        let half = SimSteps {
            align: s.align / 2.0,
            exit: s.exit / 2.0,
            slide: s.slide / 2.0,
            ..s
        };
        let fine = simulate_design_with(&p, &d, 4, 200, &tol, &half).unwrap();
        assert_eq!(full.failures, fine.failures, "{name}");
        assert!(full.max_exit_turn_ratio < 1.0 && fine.max_exit_turn_ratio < 1.0);
        eprintln!(
            "{name}: travel {:.5} / {:.5}, exit {:.5} / {:.5}, length {:.5} / {:.5}",
            full.max_travel_ratio,
            fine.max_travel_ratio,
            full.max_exit_turn_ratio,
            fine.max_exit_turn_ratio,
            full.max_length_ratio,
            fine.max_length_ratio
        );
        for (what, x, y, digits) in [
            // The alignment's travel converges to about two digits at 1/100 rad: the
            // triangle's largest ratio 0.5446 at 1/100, 0.5428 at 1/200.
            ("travel", full.max_travel_ratio, fine.max_travel_ratio, 5e-3),
            // The residual exit after a tail starts where the tail left the contact, often
            // next to the CM's foot, where the exit's explicit steps converge slowly: the
            // largest residual turn moves by about 0.13 of its bound (0.76 / 0.89 on the
            // rectangle), below the bound at both steps.
            (
                "exit",
                full.max_exit_turn_ratio,
                fine.max_exit_turn_ratio,
                0.2,
            ),
            ("length", full.max_length_ratio, fine.max_length_ratio, 1e-3),
            (
                "tail lever",
                full.max_tail_lever_ratio,
                fine.max_tail_lever_ratio,
                1e-2,
            ),
        ] {
            assert!(
                (x - y).abs() <= digits,
                "{name} {what}: {x} at the default steps, {y} at half"
            );
        }
    }
}

#[test]
fn bad_steps_are_refused() {
    let (p, d) = load("square");
    let steps = SimSteps {
        align: 0.0,
        ..SimSteps::default()
    };
    let e = simulate_design_with(&p, &d, 1, 10, &Tolerances::default(), &steps).unwrap_err();
    assert!(e.to_string().contains("alignment step"), "{e}");
}

/// The 24-tooth gear's design with both fences set `+ε`: some parts enter fence 2 a
/// fraction of a degree from a breakpoint, where they start turning slowly, and the
/// stepper's travel at the default step overstates theirs (1.01 of the guarantee over these
/// 2,000 passes before passes reading above it were run again at finer steps). Every pass
/// ends within its guarantee, and nothing fails.
#[test]
fn the_gear_holds_its_guarantee_with_both_fences_set_off() {
    let tol = Tolerances::default();
    let part = pushplan::io::load_part_with(part_file("gear-24.ron"), &tol).unwrap();
    let d = file::read(root().join("strategies").join("gear-24.fences.ron")).unwrap();
    let eps = d.angle_tolerance_deg.to_radians();
    let ev = run_at(&part, &d, 1, 2000, FenceAngles::Fixed(eps));
    assert_eq!(ev.failures, 0, "{:?}", ev.failure_kinds);
    assert!(
        ev.max_travel_ratio > 0.8 && ev.max_travel_ratio <= 1.0,
        "{ev:?}"
    );
}
