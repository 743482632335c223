//! `pushplan plan fences` and `pushplan verify` of a design file, through the real binary.

use crate::cli_support::{part_file, root, run, text};

#[test]
fn plan_fences_json_carries_the_fields() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &[
            "plan",
            "fences",
            &part_file("rectangle.ron"),
            "--belt-width",
            "800",
            "--json",
            "--sim-passes",
            "40",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["kind"], "fences");
    assert_eq!(j["belt_width"], 800.0);
    assert!(j["belt_length"].as_f64().unwrap() > 0.0);
    assert!(j["period_deg"].as_f64().unwrap() > 0.0);
    assert!(!j["final_orientations_deg"].as_array().unwrap().is_empty());
    let fences = j["fences"].as_array().unwrap();
    assert!(fences.len() >= 2);
    for f in fences {
        for key in [
            "angle_deg",
            "push_angle_deg",
            "position",
            "length",
            "guaranteed_distance",
        ] {
            assert!(f[key].is_number(), "{key}");
        }
        assert!(f["side"] == "left" || f["side"] == "right");
        assert!(f["exit_window_deg"].is_array());
        assert!(f.get("margin_deg").is_some());
    }
}

#[test]
fn a_written_design_verifies_and_a_tampered_one_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rectangle.fences.ron");
    let f = file.display().to_string();
    let svg = dir.path().join("belt.svg").display().to_string();
    let part = part_file("rectangle.ron");
    let args = [
        "plan",
        "fences",
        &part,
        "--belt-width",
        "800",
        "--sim-passes",
        "40",
        "-o",
        &f,
        "--svg",
        &svg,
    ];
    let out = run(dir.path(), &args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let out = run(dir.path(), &["verify", &f, "--part", &part]);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let body = std::fs::read_to_string(&file).unwrap();
    let i = body.find("belt_length: ").unwrap() + "belt_length: ".len();
    let tampered = format!("{}1{}", &body[..i], &body[i..]);
    std::fs::write(&file, tampered).unwrap();
    let out = run(dir.path(), &["verify", &f, "--part", &part]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stdout).contains("belt_length"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn a_narrow_belt_exits_1_with_the_width_that_fits() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &[
            "plan",
            "fences",
            &part_file("rectangle.ron"),
            "--belt-width",
            "200",
            "--sim-passes",
            "10",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("smallest belt width"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn bad_flags_name_themselves() {
    let dir = tempfile::tempdir().unwrap();
    let part = part_file("rectangle.ron");
    let out = run(
        dir.path(),
        &[
            "plan",
            "fences",
            &part,
            "--belt-width",
            "800",
            "--entry",
            "500,900",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--entry"),
        "{}",
        text(&out.stderr)
    );
    let out = run(
        dir.path(),
        &[
            "plan",
            "fences",
            &part,
            "--belt-width",
            "800",
            "--max-angle",
            "95",
        ],
    );
    // `--max-angle` is the old spelling of `--fence-max-angle`, the belt flag's name in
    // every command; the message names the flag by that name.
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--fence-max-angle: max angle"),
        "{}",
        text(&out.stderr)
    );
    let out = run(dir.path(), &["plan", "fences", &part]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn help_plan_lists_every_kind_and_fences() {
    let dir = tempfile::tempdir().unwrap();
    for args in [&["help", "plan"][..], &["plan", "--help"]] {
        let out = run(dir.path(), args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let help = text(&out.stdout);
        for kind in ["push", "squeeze", "push-grasp", "fences"] {
            assert!(
                help.lines()
                    .any(|l| l.trim_start().starts_with(&format!("{kind} "))),
                "{args:?} does not list {kind}:\n{help}"
            );
        }
    }
}

#[test]
fn a_design_written_anywhere_verifies_by_its_kind_tag() {
    // The design's file name says nothing of its kind: `verify` reads its `kind` tag.
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("design.ron");
    let design = design.to_str().unwrap();
    let out = run(
        root(),
        &[
            "plan",
            "fences",
            "parts/rectangle.ron",
            "--belt-width",
            "780",
            "--fence-sim-passes",
            "20",
            "-o",
            design,
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // From the folder holding `parts/`, the part is found by its name.
    let out = run(root(), &["verify", design]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout)
            .contains("verify: every stated field recomputed from parts/rectangle.ron: OK"),
        "{}",
        text(&out.stdout)
    );
    let out = run(root(), &["verify", design, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["kind"], "fences");
    assert_eq!(v["verified"], true);
    // A strategy file named like a design is replayed as the plan it is.
    let plan = dir.path().join("plan.fences.ron");
    std::fs::copy(root().join("strategies/rectangle.push.ron"), &plan).unwrap();
    let out = run(
        root(),
        &[
            "verify",
            plan.to_str().unwrap(),
            "--part",
            "parts/rectangle.ron",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("push plan of 2 steps"),
        "{}",
        text(&out.stdout)
    );
}
