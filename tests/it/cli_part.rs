//! Runs the real `pushplan part` binary on good and bad part files.

use crate::cli_support::{part_file, text};

use std::path::PathBuf;
use std::process::{Command, Output};

struct TestEnv {
    dir: tempfile::TempDir,
}

impl TestEnv {
    fn new() -> TestEnv {
        TestEnv {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn run(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_pushplan"))
            .current_dir(self.dir.path())
            .args(args)
            .output()
            .unwrap()
    }
}

#[test]
fn good_part_prints_json_with_every_key_and_writes_svg() {
    let env = TestEnv::new();
    let out = env.run(&[
        "part",
        &part_file("rectangle.ron"),
        "--json",
        "--svg",
        "rect.svg",
    ]);
    assert!(out.status.success(), "stderr: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "name",
        "vertex_count",
        "hull_vertex_count",
        "area",
        "center_of_mass",
        "radius",
        "symmetry_order",
        "push_period_deg",
        "squeeze_period_deg",
        "stable_edges",
        "push_function",
        "squeeze_function",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    // 60 x 25 rectangle: hand values.
    assert_eq!(v["name"], "rectangle");
    assert_eq!(v["vertex_count"], 4);
    assert_eq!(v["area"], 1500.0);
    assert_eq!(v["symmetry_order"], 2);
    assert_eq!(v["push_period_deg"], 180.0);
    assert_eq!(v["squeeze_period_deg"], 180.0);
    let r = v["radius"].as_f64().unwrap();
    assert!((r - (30f64.powi(2) + 12.5f64.powi(2)).sqrt()).abs() < 1e-9);
    let edges = v["stable_edges"].as_array().unwrap();
    assert_eq!(edges.len(), 4);
    for e in edges {
        let n = e["normal_angle_deg"].as_f64().unwrap();
        assert!((n / 90.0 - (n / 90.0).round()).abs() < 1e-9, "normal {n}");
        let c = e["capture_range_deg"].as_array().unwrap();
        assert!(c[0].as_f64().unwrap() < n && n < c[1].as_f64().unwrap());
    }
    for s in v["push_function"].as_array().unwrap() {
        for k in ["from_deg", "to_deg", "result_deg"] {
            assert!(s[k].is_f64(), "{s}");
        }
    }
    let svg = std::fs::read_to_string(env.dir.path().join("rect.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
    // No temporary file left behind.
    let names: Vec<String> = std::fs::read_dir(env.dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["rect.svg".to_string()]);
}

#[test]
fn text_output_names_the_part() {
    let env = TestEnv::new();
    let out = env.run(&["part", &part_file("l-bracket.ron")]);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.contains("part l-bracket") && s.contains("push-stable edges"),
        "{s}"
    );
}

#[test]
fn bad_part_exits_2_naming_the_file_and_every_problem() {
    let env = TestEnv::new();
    let bad = env.write(
        "bow.ron",
        r#"Part(name: "bow", units: "mm", vertices: [(0, 0), (10, 10), (10, 0), (NaN, 10), (0, 10)],
               center_of_mass: Some((50.0, 50.0)))"#,
    );
    let out = env.run(&["part", bad.to_str().unwrap(), "--svg", "x.svg"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("bow.ron"), "{err}");
    assert!(
        err.contains("vertices[3]") && err.contains("non-finite"),
        "{err}"
    );
    assert!(!env.dir.path().join("x.svg").exists());

    let bow = env.write(
        "bow2.ron",
        r#"Part(name: "bow", units: "mm", vertices: [(0, 0), (10, 10), (10, 0), (0, 10)], center_of_mass: Some((50.0, 50.0)))"#,
    );
    let out = env.run(&["part", bow.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("bow2.ron"), "{err}");
    assert!(err.contains("edges 0 and 2 intersect"), "{err}");
    assert!(
        err.contains("center_of_mass: center of mass lies outside"),
        "{err}"
    );

    let fields = env.write(
        "fields.ron",
        r#"Part(name: "f", colour: "red", vertices: [])"#,
    );
    let out = env.run(&["part", fields.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("colour: unknown field") && err.contains("units: missing field"),
        "{err}"
    );

    let broken = env.write(
        "broken.ron",
        "Part(\n  name: \"b\",\n  units: \"mm\"\n  vertices: [],\n)",
    );
    let out = env.run(&["part", broken.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("broken.ron:4:"), "{err}");

    let out = env.run(&["part", "missing.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("missing.ron"));
}

#[test]
fn svg_into_a_missing_directory_fails_cleanly() {
    let env = TestEnv::new();
    let out = env.run(&[
        "part",
        &part_file("square.ron"),
        "--svg",
        "no/such/dir/x.svg",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("no/such/dir/x.svg"));
}

/// A part file of `n` vertices at `radius(t)` from the origin, at angles `t = 2πi/n`,
/// written with 12 decimals.
fn polar_part(name: &str, n: usize, radius: impl Fn(f64) -> f64) -> String {
    let v: Vec<String> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let r = radius(t);
            format!("({:.12}, {:.12})", r * t.cos(), r * t.sin())
        })
        .collect();
    format!(
        "Part(name: \"{name}\", units: \"mm\", vertices: [{}])",
        v.join(", ")
    )
}

/// The symmetry order and the push and squeeze periods (degrees) of `pushplan part --json`,
/// with the numbers of push-stable edges and squeeze-stable orientations.
fn periods(env: &TestEnv, file: &str) -> (u64, f64, f64, usize, usize) {
    let out = env.run(&["part", file, "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    (
        v["symmetry_order"].as_u64().unwrap(),
        v["push_period_deg"].as_f64().unwrap(),
        v["squeeze_period_deg"].as_f64().unwrap(),
        v["stable_edges"].as_array().unwrap().len(),
        v["squeeze_stable"].as_array().unwrap().len(),
    )
}

/// A regular 4000-gon (and 3001-gon) of radius 50 mm has wells 15 nm (27 nm) deep, below the
/// depth that counts (`MIN_WELL_DEPTH_RATIO · a`, 50 nm): merging them one by one left one
/// arbitrary well, periods of 360° and a symmetry order of 4000. They are merged with their
/// images now, so every well stays: the periods are those of the symmetry (the squeeze's
/// divides 180°), and planning is refused as nearly round (exit 1), not for the margin.
#[test]
fn a_fine_regular_polygon_has_the_periods_of_its_symmetry() {
    let env = TestEnv::new();
    for (n, squeeze_order) in [(4000usize, 4000usize), (3001, 6002)] {
        let file = format!("gon{n}.ron");
        env.write(&file, &polar_part("gon", n, |_| 50.0));
        let (order, push, squeeze, edges, squeeze_stable) = periods(&env, &file);
        assert_eq!(order, n as u64);
        assert!((push - 360.0 / n as f64).abs() < 1e-9, "{n}: push {push}°");
        assert!(
            (squeeze - 360.0 / squeeze_order as f64).abs() < 1e-9,
            "{n}: squeeze {squeeze}°"
        );
        assert_eq!((edges, squeeze_stable), (n, squeeze_order));
        for kind in ["push", "squeeze"] {
            let out = env.run(&["plan", kind, &file, "-o", "plan.ron"]);
            let err = text(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{n} {kind}: {err}");
            assert!(err.contains("nearly round"), "{n} {kind}: {err}");
        }
    }
    let out = env.run(&["part", "gon4000.ron"]);
    assert!(
        text(&out.stdout)
            .contains("symmetry order 4000, push period 0.090°, squeeze period 0.090°"),
        "{}",
        text(&out.stdout)
    );
}

/// An 8-fold wobble of 1 µm on a 40 mm circle, drawn with 4000 vertices: eight wells 2 µm
/// deep among thousands of 20 nm ones. Merging the shallow ones one by one left eight wells
/// that no longer repeated every 45° (push period 360°, squeeze 90°).
#[test]
fn a_tessellated_symmetric_part_keeps_its_symmetry_when_wells_merge() {
    let env = TestEnv::new();
    env.write(
        "wobble.ron",
        &polar_part("wobble", 4000, |t| 40.0 + 0.001 * (8.0 * t).cos()),
    );
    let (order, push, squeeze, edges, squeeze_stable) = periods(&env, "wobble.ron");
    assert_eq!((order, edges, squeeze_stable), (8, 8, 8));
    assert!(
        (push - 45.0).abs() < 1e-9 && (squeeze - 45.0).abs() < 1e-9,
        "{push}° {squeeze}°"
    );
}

/// `part` states, for each plan kind, what `plan KIND` does: for the L-bracket (a push
/// knife edge) and the five-sided part (a squeeze knife edge), the text and JSON verdicts
/// agree with `plan`'s exit status, its step count, its final orientations and, for a
/// refusal, its reason; no knife edge is reported as "no plan claimed" any more.
#[test]
fn part_verdicts_are_what_plan_does() {
    let dir = crate::cli_support::root();
    let mut planned = 0;
    let mut refused = 0;
    for name in ["l-bracket.ron", "five-sided.ron"] {
        let part = part_file(name);
        let out = crate::cli_support::run(dir, &["part", &part, "--json"]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let verdicts = j["plans"].as_array().expect("plans");
        let shown = crate::cli_support::run(dir, &["part", &part]);
        assert_eq!(shown.status.code(), Some(0));
        let shown = text(&shown.stdout);
        assert!(!shown.contains("is claimed"), "{shown}");
        assert_eq!(verdicts.len(), 3, "{j}");
        for v in verdicts {
            let kind = v["kind"].as_str().unwrap();
            let plan = crate::cli_support::run(dir, &["plan", kind, &part, "--json"]);
            match plan.status.code() {
                Some(0) => {
                    planned += 1;
                    let p: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
                    let n = p["steps"].as_array().unwrap().len();
                    assert_eq!(v["outcome"], "planned", "{name} {kind}: {v}");
                    assert_eq!(v["steps"].as_u64(), Some(n as u64), "{name} {kind}: {v}");
                    assert_eq!(
                        v["final_orientations_deg"], p["final_orientations_deg"],
                        "{name} {kind}"
                    );
                    let line = format!("    {kind}: {n} step");
                    assert!(shown.contains(&line), "{name}: no {line:?} in {shown}");
                }
                Some(1) => {
                    refused += 1;
                    let err = text(&plan.stderr);
                    let reason = v["reason"].as_str().expect("a reason");
                    assert_eq!(v["outcome"], "no_plan", "{name} {kind}: {v}");
                    assert!(
                        err.contains(&format!("no {kind} plan exists: {reason}")),
                        "{name} {kind}: plan says {err}, part says {reason}"
                    );
                    let line = format!("    {kind}: no plan exists: {reason}");
                    assert!(shown.contains(&line), "{name}: no {line:?} in {shown}");
                }
                code => panic!("{name} {kind}: plan exits {code:?}: {}", text(&plan.stderr)),
            }
        }
    }
    // Both outcomes are compared: the knife-edge plans and the push-grasp refusals.
    assert!(
        planned >= 4 && refused >= 2,
        "{planned} planned, {refused} refused"
    );
}
