//! Plans under an angle tolerance: every step after the first keeps every orientation
//! farther than the tolerance from a breakpoint, as the independent replay
//! (`verify::verify_plan`) measures it; parts that need finer angles are refused with the
//! largest tolerance that works, and that figure is checked by planning on both sides of it.

use proptest::prelude::*;
use pushplan::action::PlanKind;
use pushplan::geometry::Part;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::verify::{verify_plan, verify_plan_modulo};
use pushplan::{PlanError, Tolerances, Vec2};

use crate::cli_support::{run, text};

fn part(name: &str, v: &[(f64, f64)]) -> Part {
    let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new(name, "mm", v, None, &Tolerances::default()).expect("valid part")
}

/// The fence or jaw tolerance `deg` alone, on an exact part.
fn with_tolerance(deg: f64) -> PlanOptions {
    PlanOptions {
        angle_tolerance: deg.to_radians(),
        ..PlanOptions::exact()
    }
}

/// The replay's smallest margin of a plan for `p`, or the planner's refusal.
fn replayed_margin(p: &Part, kind: PlanKind, opts: &PlanOptions) -> Result<Option<f64>, PlanError> {
    let pp = plan_part(p, kind, opts)?;
    let f = kind.function(p, &Tolerances::default());
    let tol = Tolerances::default();
    // A part symmetric only to within the tolerances is oriented modulo that symmetry.
    let r = match pp.plan.symmetry_slack {
        Some(slack) => verify_plan_modulo(&f, &pp.plan.angles(), &tol, pp.plan.period, slack),
        None => verify_plan(&f, &pp.plan.angles(), &tol),
    }
    .expect("replay");
    assert!(r.is_verified(), "{}: {r:?}", p.name());
    Ok(r.min_margin)
}

/// The largest angle tolerance (degrees) a refusal states.
fn stated_largest(e: &PlanError) -> f64 {
    let msg = e.to_string();
    let at = msg
        .find("the largest angle tolerance any plan keeps is ")
        .unwrap_or_else(|| panic!("no largest tolerance in: {msg}"));
    let rest = &msg[at + "the largest angle tolerance any plan keeps is ".len()..];
    rest[..rest.find('°').expect("degrees")]
        .parse()
        .expect("a number")
}

#[test]
fn every_example_plan_keeps_its_margin_above_the_default_tolerance() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("parts");
    let opts = PlanOptions::default();
    let tol = opts.angle_tolerance;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        let p = pushplan::io::load_part(&path).unwrap();
        for kind in PlanKind::ALL {
            match replayed_margin(&p, kind, &opts) {
                Ok(Some(m)) => assert!(m > tol, "{} {kind}: margin {m} <= {tol}", p.name()),
                Ok(None) => {}
                Err(PlanError::Unorientable { .. }) => {}
                Err(e) => panic!("{} {kind}: {e}", p.name()),
            }
        }
    }
}

/// The 1 µm rectangle of issue 9, case 4.
const RECT_1UM: [(f64, f64); 4] = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.001), (0.0, 25.0)];

/// `opts` asking for one orientation modulo a full turn.
fn unique(opts: PlanOptions) -> PlanOptions {
    PlanOptions {
        unique_modulo_full_turn: true,
        ..opts
    }
}

/// Issue 9, case 4: one vertex of the 60 × 25 mm rectangle moved by 1 µm makes the part
/// lose its symmetry, and the plan that tells the two halves apart needs a 0.001° step.
/// Asked to tell them apart (one orientation modulo a full turn), it is refused with the
/// largest tolerance that works.
#[test]
fn issue_9_a_rectangle_moved_by_a_micron_is_refused_with_the_largest_workable_tolerance() {
    let p = part("rect-1um", &RECT_1UM);
    // With the default CM tolerance the breakpoints alone may move by more than any plan's
    // margin.
    let e = plan_part(&p, PlanKind::Push, &unique(PlanOptions::default())).unwrap_err();
    assert!(matches!(e, PlanError::Unorientable { .. }), "{e}");
    assert!(e.to_string().contains("CM and vertex tolerances"), "{e}");
    // On an exact part, the fence angle alone.
    let e = plan_part(&p, PlanKind::Push, &unique(with_tolerance(0.5))).unwrap_err();
    let largest = stated_largest(&e);
    assert!(largest > 0.0 && largest < 0.5, "{largest}");
    // Below the stated figure a plan exists, and its replayed margins keep it.
    let below = 0.9 * largest;
    let m = replayed_margin(&p, PlanKind::Push, &unique(with_tolerance(below)))
        .expect("a plan below the stated tolerance")
        .expect("a plan of several steps");
    assert!(m.to_degrees() > below, "{} <= {below}", m.to_degrees());
    // Above it none does.
    let above = 1.1 * largest;
    assert!(matches!(
        plan_part(&p, PlanKind::Push, &unique(with_tolerance(above))),
        Err(PlanError::Unorientable { .. })
    ));
}

/// The same part when any orientation will do: its halves differ by less than the
/// tolerances blur, so it is oriented modulo 180°, stating the difference it ignores. The
/// replay on its own push function (period 360°) ends in the two stated orientations, to
/// within that difference.
#[test]
fn issue_9_a_rectangle_moved_by_a_micron_is_oriented_modulo_its_near_symmetry() {
    let p = part("rect-1um", &RECT_1UM);
    let tol = Tolerances::default();
    for opts in [PlanOptions::default(), with_tolerance(0.5)] {
        let pp = plan_part(&p, PlanKind::Push, &opts).expect("a plan modulo 180°");
        let plan = &pp.plan;
        assert_eq!(plan.steps.len(), 2);
        assert!((plan.period - std::f64::consts::PI).abs() < 1e-12);
        let slack = plan.symmetry_slack.expect("the ignored difference");
        // The copies differ by about 1 µm over the 25 mm side, seen from the CM.
        assert!(slack > 1e-6 && slack < 1e-4, "{slack}");
        for s in &plan.steps[1..] {
            assert!(s.margin.unwrap() > opts.angle_tolerance + slack);
        }
        let f = PlanKind::Push.function(&p, &tol);
        assert!((f.period - std::f64::consts::TAU).abs() < 1e-12);
        let r = verify_plan(&f, &plan.angles(), &tol).unwrap();
        assert!(r.failures.is_empty(), "{r:?}");
        assert_eq!(r.final_orientations.len(), 2, "{r:?}");
        for got in &r.final_orientations {
            let near = plan
                .final_orientations
                .iter()
                .map(|w| pushplan::angle::diff(*got, *w).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                near <= slack + 1e-9,
                "{got} vs {:?}",
                plan.final_orientations
            );
        }
    }
}

#[test]
fn the_cli_exits_1_naming_the_angle_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("rect-1um.ron");
    std::fs::write(
        &f,
        r#"Part(name: "rect-1um", units: "mm", vertices: [(0.0, 0.0), (60.0, 0.0), (60.0, 25.001), (0.0, 25.0)], center_of_mass: None)"#,
    )
    .unwrap();
    let f = f.display().to_string();
    // Asked for one orientation modulo a full turn: the halves must be told apart.
    let exact = ["--cm-tol", "0", "--final-orientation", "0"];
    let out = run(
        dir.path(),
        &["plan", "push", &f, exact[0], exact[1], exact[2], exact[3]],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("action angles each within 0.500°"),
        "{}",
        text(&out.stderr)
    );
    let out = run(
        dir.path(),
        &[
            "plan",
            "push",
            &f,
            exact[0],
            exact[1],
            exact[2],
            exact[3],
            "--angle-tol",
            "0.0004",
            // Its steps meet the part within 10⁻⁵ rad of unstable equilibria, where the
            // simulator's COR solver may not converge: no simulated evidence is asked of it.
            "--evidence",
            "0",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // The default CM tolerance alone moves the breakpoints more than any plan allows.
    let out = run(dir.path(), &["plan", "push", &f, exact[2], exact[3]]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("CM and vertex tolerances"),
        "{}",
        text(&out.stderr)
    );
    // Any orientation will do: oriented modulo 180°, and verify agrees.
    let o = dir.path().join("rect-1um.push.ron");
    let out = run(dir.path(), &["plan", "push", &f, "-o", o.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("oriented modulo 180.000°"),
        "{}",
        text(&out.stdout)
    );
    let out = run(dir.path(), &["verify", o.to_str().unwrap(), "--part", &f]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    // A stated difference that is not the part's is caught by field.
    let body = std::fs::read_to_string(&o).unwrap();
    let at = body.find("symmetry_slack_deg: ").unwrap();
    let line_end = at + body[at..].find(',').unwrap();
    let tampered = format!(
        "{}symmetry_slack_deg: 0.5{}",
        &body[..at],
        &body[line_end..]
    );
    std::fs::write(&o, tampered).unwrap();
    let out = run(dir.path(), &["verify", o.to_str().unwrap(), "--part", &f]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    assert!(
        text(&out.stdout).contains("symmetry_slack_deg"),
        "{}",
        text(&out.stdout)
    );
    for bad in ["--angle-tol=-1", "--cm-tol=-1", "--vertex-tol=nan"] {
        let out = run(dir.path(), &["plan", "push", &f, bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let flag = &bad[..bad.find('=').unwrap()];
        assert!(
            text(&out.stderr).contains(flag),
            "{bad}: {}",
            text(&out.stderr)
        );
    }
}

/// Issue 9, case 3: the first step's distance grows as the start margin shrinks, and a
/// margin below what f64 can honour is refused rather than costed as 0.
#[test]
fn issue_9_the_first_step_bound_is_monotone_in_the_start_margin_and_has_a_floor() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("parts");
    for name in ["rectangle", "trapezoid", "t-part", "hinge-plate"] {
        let p = pushplan::io::load_part(dir.join(format!("{name}.ron"))).unwrap();
        for kind in PlanKind::ALL {
            let mut last = 0.0f64;
            for deg in [10.0, 5.0, 2.0, 1.0, 0.5, 0.1, 0.01, 0.001] {
                let opts = PlanOptions {
                    start_margin: f64::to_radians(deg),
                    ..PlanOptions::default()
                };
                let d = plan_part(&p, kind, &opts).unwrap().plan.steps[0].guaranteed_distance;
                assert!(d >= last, "{name} {kind}: {d} at {deg}° < {last}");
                last = d;
            }
        }
        let tiny = PlanOptions {
            start_margin: 1e-15,
            ..PlanOptions::default()
        };
        let e = plan_part(&p, PlanKind::Push, &tiny).unwrap_err();
        assert!(e.to_string().contains("start_margin"), "{e}");
    }
}

proptest! {
    #![proptest_config(crate::proptest_config(48))]

    /// Whatever the tolerance, a plan keeps it in the replay, and a refusal states a
    /// largest tolerance at which a plan exists.
    #[test]
    fn plans_keep_the_requested_angle_tolerance(v in crate::common::star_polygon(5..12), deg in 0.05f64..3.0) {
        let Ok(p) = Part::new("random", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &Tolerances::default()) else {
            return Ok(());
        };
        for kind in PlanKind::ALL {
            match replayed_margin(&p, kind, &with_tolerance(deg)) {
                Ok(Some(m)) => prop_assert!(m.to_degrees() > deg, "{kind}: {} <= {deg}", m.to_degrees()),
                Ok(None) => {}
                Err(e @ PlanError::Unorientable { .. }) => {
                    if e.to_string().contains("largest angle tolerance") {
                        let largest = stated_largest(&e);
                        prop_assert!(largest < deg);
                        if largest > 1e-3 {
                            let m = replayed_margin(&p, kind, &with_tolerance(0.9 * largest));
                            prop_assert!(m.is_ok(), "{kind}: no plan at 0.9 × {largest}: {m:?}");
                        }
                    }
                }
                Err(e) => prop_assert!(false, "{kind}: {e}"),
            }
        }
    }
}
