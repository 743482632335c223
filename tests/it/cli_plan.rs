//! Runs the real `pushplan plan` and `pushplan verify` binaries on the parts in `parts/`.

use crate::cli_support::{part_file, root, run, text};

use std::path::PathBuf;
use std::process::Output;

use serde_json::Value;

fn plan_json(kind: &str, part: &str) -> Value {
    let out = run(root(), &["plan", kind, &part_file(part), "--json"]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn steps(v: &Value) -> usize {
    v["steps"].as_array().unwrap().len()
}

#[test]
fn known_plans_from_the_issue() {
    let rect = plan_json("squeeze", "rectangle.ron");
    assert_eq!(steps(&rect), 2);
    for part in ["square.ron", "equilateral-triangle.ron"] {
        for kind in ["squeeze", "push"] {
            assert_eq!(steps(&plan_json(kind, part)), 1, "{kind} {part}");
        }
    }
    // Squeezed along a leg, the 3-4-5 triangle's right-angle corner lies exactly over the
    // end of the other leg: a neutral equilibrium, so no squeeze plan is claimed (issue 9).
    let out = run(
        root(),
        &["plan", "squeeze", &part_file("right-triangle-345.ron")],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("neutral equilibrium"),
        "{}",
        text(&out.stderr)
    );
    let tri = plan_json("push", "right-triangle-345.ron");
    assert!((tri["period_deg"].as_f64().unwrap() - 360.0).abs() < 1e-9);
}

#[test]
fn json_has_the_issue_keys_and_the_squeeze_distance_is_the_width_drop() {
    let v = plan_json("squeeze", "rectangle.ron");
    assert_eq!(v["kind"], "squeeze");
    for s in v["steps"].as_array().unwrap() {
        assert!(s["squeeze_angle_deg"].is_number(), "{s}");
        assert!(s.get("push_angle_deg").is_none());
        assert!(s["guaranteed_distance"].is_number());
    }
    // A 60 x 25 rectangle, width w(ψ) = 60|cos ψ| + 25|sin ψ|: the first squeeze may start
    // just past the diagonal (the widest direction, 65 mm) and end on the narrow width 25.
    // The guarantee covers starts at least the default start margin (1°) from that
    // unstable equilibrium: the worst is 1° past the diagonal, towards the narrow side.
    assert!((v["start_margin_deg"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let worst = 25f64.atan2(60.0) + 1f64.to_radians();
    let want = 60.0 * worst.cos() + 25.0 * worst.sin() - 25.0;
    let d0 = v["steps"][0]["guaranteed_distance"].as_f64().unwrap();
    assert!((d0 - want).abs() < 1e-6, "{d0} vs {want}");
    assert!(d0 < 40.0 && d0 > 39.0, "{d0}");
    assert_eq!(v["final_orientations_deg"].as_array().unwrap().len(), 2);
    assert!((v["period_deg"].as_f64().unwrap() - 180.0).abs() < 1e-9);
    assert_eq!(v["verification"]["verified"], true);
    let p = plan_json("push", "t-part.ron");
    assert_eq!(p["kind"], "push");
    assert!(p["steps"][0]["push_angle_deg"].is_number());
    assert!((p["period_deg"].as_f64().unwrap() - 360.0).abs() < 1e-9);
}

#[test]
fn human_output_is_a_table_with_the_cross_check() {
    let out = run(root(), &["plan", "squeeze", &part_file("rectangle.ron")]);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("squeeze_angle_deg"), "{s}");
    assert!(s.contains("Goldberg's algorithm: 2 steps, equal"), "{s}");
}

struct Tmp {
    dir: tempfile::TempDir,
}

impl Tmp {
    fn new() -> Tmp {
        Tmp {
            dir: tempfile::tempdir().unwrap(),
        }
    }
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
    fn run(&self, args: &[&str]) -> Output {
        run(self.dir.path(), args)
    }
}

#[test]
fn verify_accepts_written_plans_and_the_committed_strategies() {
    let t = Tmp::new();
    for (kind, part) in [("squeeze", "rectangle.ron"), ("push", "t-part.ron")] {
        let out = t.run(&["plan", kind, &part_file(part), "-o", "plan.ron"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let out = t.run(&["verify", "plan.ron", "--part", &part_file(part)]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
        assert!(text(&out.stdout).contains("VERIFIED"));
    }
    // The default part path: parts/<name>.ron next to strategies/.
    let out = run(
        root(),
        &["verify", "strategies/rectangle.squeeze.ron", "--json"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verified"], true);
    assert_eq!(v["classes_checked"], 4);
    assert_eq!(v["unstable_equilibria_deg"].as_array().unwrap().len(), 4);
    assert_eq!(v["final_orientations_deg"].as_array().unwrap().len(), 1);
}

fn committed(name: &str) -> String {
    std::fs::read_to_string(root().join("strategies").join(name)).unwrap()
}

#[test]
fn verify_refuses_a_plan_whose_hash_differs() {
    let t = Tmp::new();
    let plan = committed("rectangle.squeeze.ron");
    let hash_line = plan
        .lines()
        .find(|l| l.contains("geometry_hash"))
        .unwrap()
        .to_string();
    let edited = plan.replace(&hash_line, "    geometry_hash: \"0123456789abcdef\",");
    std::fs::write(t.path("edited.ron"), edited).unwrap();
    let out = t.run(&[
        "verify",
        "edited.ron",
        "--part",
        &part_file("rectangle.ron"),
    ]);
    assert_eq!(out.status.code(), Some(1), "a verdict, not an error");
    let e = text(&out.stderr);
    assert!(
        e.contains("geometry hash differs") && e.contains("edited.ron"),
        "{e}"
    );
    // The right file for another part is refused too.
    let out = t.run(&[
        "verify",
        &root()
            .join("strategies/rectangle.squeeze.ron")
            .display()
            .to_string(),
        "--part",
        &part_file("square.ron"),
    ]);
    assert_eq!(out.status.code(), Some(1), "a verdict, not an error");
}

#[test]
fn tampered_angle_is_not_verified() {
    let t = Tmp::new();
    // Two squeezes at the same angle leave a rectangle in two orientations.
    let plan = committed("rectangle.squeeze.ron")
        .replace("squeeze_angle_deg: 45.0,", "squeeze_angle_deg: 0.0,");
    assert!(plan.matches("squeeze_angle_deg: 0.0,").count() == 2);
    std::fs::write(t.path("tampered.ron"), plan).unwrap();
    let out = t.run(&[
        "verify",
        "tampered.ron",
        "--part",
        &part_file("rectangle.ron"),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    assert!(text(&out.stdout).contains("NOT VERIFIED"));
    let out = t.run(&[
        "verify",
        "tampered.ron",
        "--part",
        &part_file("rectangle.ron"),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verified"], false);
    assert_eq!(v["final_orientations_deg"].as_array().unwrap().len(), 2);
}

#[test]
/// A malformed strategy file is refused (exit 1: a verdict on what it states), naming the
/// file and the field; a file that cannot be read is an error (exit 2).
fn bad_strategy_files_exit_1_naming_file_and_field() {
    let t = Tmp::new();
    let good = committed("rectangle.squeeze.ron");
    let cases = [
        (
            "syntax.ron",
            "(part: \"rectangle\",".to_string(),
            "syntax.ron",
        ),
        (
            "missing.ron",
            good.replace("    period_deg: 180.0,\n", ""),
            "period_deg",
        ),
        (
            "wrongkey.ron",
            good.replace("squeeze_angle_deg: 45.0,", "push_angle_deg: 45.0,"),
            "steps[1].squeeze_angle_deg",
        ),
        (
            "period.ron",
            good.replace("period_deg: 180.0,", "period_deg: 70.0,"),
            "period_deg",
        ),
    ];
    for (name, body, want) in cases {
        std::fs::write(t.path(name), body).unwrap();
        let out = t.run(&["verify", name, "--part", &part_file("rectangle.ron")]);
        assert_eq!(out.status.code(), Some(1), "{name}");
        let e = text(&out.stderr);
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let out = t.run(&["verify", "absent.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("absent.ron"));
}

#[test]
fn bad_part_file_exits_2_with_every_problem() {
    let t = Tmp::new();
    std::fs::write(
        t.path("bad.ron"),
        "Part(name: \"bad\", units: \"mm\", vertices: [(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)], center_of_mass: Some((5.0, 5.0)))",
    )
    .unwrap();
    let out = t.run(&["plan", "push", "bad.ron"]);
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(e.contains("bad.ron"), "{e}");
    assert!(
        e.contains("vertices[1]") && e.contains("center_of_mass"),
        "{e}"
    );
    assert!(out.stdout.is_empty());
    assert!(!t.path("bad.push.ron").exists());
}

#[test]
fn final_orientation_request_is_met_or_refused_with_a_reason() {
    let v = {
        let out = run(
            root(),
            &[
                "plan",
                "push",
                &part_file("t-part.ron"),
                "--final-orientation",
                "30",
                "--json",
            ],
        );
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        serde_json::from_slice::<Value>(&out.stdout).unwrap()
    };
    let fin = v["final_orientations_deg"].as_array().unwrap();
    assert_eq!(fin.len(), 1);
    assert!((fin[0].as_f64().unwrap() - 30.0).abs() < 1e-6, "{fin:?}");
    // A rectangle squeezed is symmetric under a half turn: 30° cannot be told from 210°.
    let out = run(
        root(),
        &[
            "plan",
            "squeeze",
            &part_file("rectangle.ron"),
            "--final-orientation",
            "30",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("period"),
        "{}",
        text(&out.stderr)
    );
    // Modulo the period it is possible.
    let out = run(
        root(),
        &[
            "plan",
            "squeeze",
            &part_file("rectangle.ron"),
            "--final-orientation",
            "30",
            "--modulo-period",
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let fin: Vec<f64> = v["final_orientations_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(fin.iter().any(|t| (t - 30.0).abs() < 1e-6), "{fin:?}");
}
