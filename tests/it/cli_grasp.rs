//! Runs the real `pushplan grasp` binary: the JSON keys, the exit statuses, the SVG, and
//! bad flags.

use crate::cli_support::{part_file, root, run, text};

fn json(args: &[&str]) -> (serde_json::Value, i32) {
    let out = run(root(), args);
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    (
        serde_json::from_slice(&out.stdout).expect("json"),
        out.status.code().unwrap(),
    )
}

#[test]
fn the_hinge_plate_has_a_range_and_a_critical_convergence_angle() {
    let hinge = part_file("hinge-plate.ron");
    let (j, code) = json(&[
        "grasp",
        &hinge,
        "--opening",
        "45",
        "--convergence",
        "30",
        "--range",
        "-3,3",
        "--angle-tol",
        "0",
        "--cm-tol",
        "0",
        "--json",
    ]);
    assert_eq!(code, 0, "{j:#}");
    let ranges = j["guaranteed_ranges_deg"].as_array().unwrap();
    assert!(!ranges.is_empty());
    // The flush pose 0° (the long edge on the jaw) lies in one of them.
    assert!(ranges.iter().any(|r| {
        let (a, b) = (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
        (a <= 0.0 && b >= 0.0) || (a <= 360.0 && b >= 360.0)
    }));
    let measure = j["guaranteed_measure_deg"].as_f64().unwrap();
    let sum: f64 = ranges
        .iter()
        .map(|r| r[1].as_f64().unwrap() - r[0].as_f64().unwrap())
        .sum();
    assert!((measure - sum).abs() < 1e-9);
    let gamma = j["critical_convergence_deg"].as_f64().unwrap();
    assert!(gamma > 30.0 && gamma <= 90.0, "{gamma}");
    assert_eq!(j["range"]["guaranteed"], true);
    // With the default jaw angle and part tolerances every range shrinks at both ends: by
    // the angle tolerance plus the breakpoints' movement (the erosion) where an unstable
    // equilibrium or a knife edge ends it, by more where the closure does (the pushes and
    // widths are bounds over the part tolerances); ±3° then needs a slower closure than
    // γ = 30°.
    let (d, code) = json(&[
        "grasp",
        &hinge,
        "--opening",
        "45",
        "--convergence",
        "30",
        "--range",
        "-3,3",
        "--json",
    ]);
    assert_eq!(code, 1, "{d:#}");
    assert_eq!(d["angle_tolerance_deg"], 0.5);
    let robust = d["guaranteed_ranges_deg"].as_array().unwrap();
    assert_eq!(robust.len(), ranges.len());
    let pair = |r: &serde_json::Value| (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
    let ends = d["ranges"].as_array().unwrap();
    for ((r, e), info) in robust.iter().zip(ranges).zip(ends) {
        let ((a1, b1), (a0, b0)) = (pair(r), pair(e));
        for (shrink, end) in [(a1 - a0, &info["from_end"]), (b0 - b1, &info["to_end"])] {
            assert!(shrink > 0.5 && shrink < 1.0, "{shrink} at {end}");
        }
    }
    assert_eq!(d["range"]["guaranteed"], false);
    let slower = d["range"]["critical_convergence_deg"].as_f64().unwrap();
    assert!(slower < 30.0 && slower < gamma, "{slower} vs {gamma}");
}

#[test]
fn an_orientation_verdict_carries_its_distances() {
    let rect = part_file("rectangle.ron");
    let (j, code) = json(&[
        "grasp",
        &rect,
        "--opening",
        "70",
        "--closure",
        "1",
        "--orientation",
        "20",
        "--json",
    ]);
    let v = &j["verdict"];
    for key in ["guaranteed_distance", "available_push", "critical_closure"] {
        assert!(v[key].is_number(), "{key}: {v:#}");
    }
    let d = v["guaranteed_distance"].as_f64().unwrap();
    let p = v["available_push"].as_f64().unwrap();
    assert_eq!(v["guaranteed"], d < p);
    assert_eq!(code, if d < p { 0 } else { 1 });
    // Flush for an exact jaw: guaranteed, with an unbounded critical closure (null).
    let flush = |extra: &[&str]| {
        let mut args = vec![
            "grasp",
            &rect,
            "--opening",
            "26",
            "--speed-ratio",
            "1000",
            "--orientation",
            "0",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&args)
    };
    let (j, code) = flush(&["--angle-tol", "0", "--cm-tol", "0"]);
    assert_eq!(code, 0);
    assert_eq!(j["verdict"]["guaranteed"], true);
    assert!(j["verdict"]["critical_closure"].is_null());
    // A jaw that may be 0.5° off does not meet it flush, and this closure leaves no time to
    // turn: guaranteed only nominally.
    let (j, code) = flush(&[]);
    assert_eq!(code, 1);
    assert_eq!(j["verdict"]["guaranteed"], false);
    assert_eq!(j["verdict"]["doubt"], "tolerance");
}

#[test]
fn the_svg_is_written_and_bad_flags_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("g.svg");
    let hinge = part_file("hinge-plate.ron");
    let out = run(
        dir.path(),
        &[
            "grasp",
            &hinge,
            "--opening",
            "45",
            "--convergence",
            "30",
            "--svg",
            svg.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    for (args, flag) in [
        (
            vec!["--opening", "45", "--convergence", "95"],
            "--convergence",
        ),
        (vec!["--opening", "-1", "--closure", "1"], "--opening"),
        (vec!["--opening", "45", "--closure", "nan"], "--closure"),
        (
            vec!["--opening", "45", "--closure", "1", "--range", "10,5"],
            "--range",
        ),
        (vec!["--opening", "45"], "--convergence"),
        (
            vec!["--opening", "45", "--closure", "1", "--speed-ratio", "2"],
            "--speed-ratio",
        ),
    ] {
        let mut a = vec!["grasp", hinge.as_str()];
        a.extend(args);
        let out = run(dir.path(), &a);
        assert_eq!(out.status.code(), Some(2), "{a:?}");
        assert!(
            text(&out.stderr).contains(flag),
            "{a:?}: {}",
            text(&out.stderr)
        );
    }
    let out = run(
        dir.path(),
        &["grasp", "missing.ron", "--opening", "45", "--closure", "1"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("missing.ron"));
}

#[test]
fn plan_push_grasp_reports_the_closure_of_every_step() {
    let hinge = part_file("hinge-plate.ron");
    let (j, code) = json(&["plan", "push-grasp", &hinge, "--opening", "60", "--json"]);
    assert_eq!(code, 0);
    assert_eq!(j["kind"], "push_grasp");
    let limits = &j["closure_limits"];
    let steps = limits["steps"].as_array().unwrap();
    assert_eq!(steps.len(), j["steps"].as_array().unwrap().len());
    let least = steps
        .iter()
        .map(|s| s["critical_closure"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(limits["critical_closure"].as_f64().unwrap(), least);
    assert!(least > 0.0);
    // A wider opening allows a faster closure.
    let (wide, _) = json(&["plan", "push-grasp", &hinge, "--opening", "80", "--json"]);
    assert!(wide["closure_limits"]["critical_closure"].as_f64().unwrap() > least);
    // --opening belongs to push-grasp plans.
    let out = run(root(), &["plan", "push", &hinge, "--opening", "60"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--opening"),
        "{}",
        text(&out.stderr)
    );
}

/// The ends of the guaranteed ranges of `pushplan grasp PART --opening W --closure K`, as
/// `(aligned_deg, from_deg, to_deg, from_end, to_end)`.
fn range_ends(part: &str, opening: &str, closure: &str) -> Vec<(f64, f64, f64, String, String)> {
    let (j, code) = json(&[
        "grasp",
        part,
        "--opening",
        opening,
        "--closure",
        closure,
        "--json",
    ]);
    assert_eq!(code, 0, "{j:#}");
    j["ranges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["aligned_deg"].as_f64().unwrap(),
                r["from_deg"].as_f64().unwrap(),
                r["to_deg"].as_f64().unwrap(),
                r["from_end"].as_str().unwrap().to_string(),
                r["to_end"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// With `--closure 0` the other jaw never closes in: a range ends where the width the part
/// sweeps reaches the opening (`opening`) or short of an unstable equilibrium, never at the
/// closure; and the two copies of a range of the (2-fold symmetric) rectangle, 180° apart,
/// end alike. Both used to fail: the push near an equilibrium has no finite bound, and a
/// closure of 0 times an infinite push (NaN) was taken for a closure too fast, on one copy
/// of the range but not the other.
#[test]
fn range_ends_name_what_ends_them_alike_on_both_copies_of_a_symmetric_range() {
    let rect = part_file("rectangle.ron");
    for (opening, closure, want) in [
        ("50", "0", "opening"),
        ("80", "0", "unstable-equilibrium"),
        ("50", "0.5", "closure"),
    ] {
        let ranges = range_ends(&rect, opening, closure);
        assert!(!ranges.is_empty());
        for (aligned, from, to, from_end, to_end) in &ranges {
            assert_eq!(
                (from_end.as_str(), to_end.as_str()),
                (want, want),
                "{ranges:?}"
            );
            let copy = ranges
                .iter()
                .find(|r| ((r.0 - aligned).rem_euclid(360.0) - 180.0).abs() < 1e-9)
                .unwrap_or_else(|| panic!("no copy of the range aligned at {aligned}°"));
            assert!(
                ((copy.1 - from).rem_euclid(360.0) - 180.0).abs() < 1e-6
                    && ((copy.2 - to).rem_euclid(360.0) - 180.0).abs() < 1e-6,
                "{ranges:?}"
            );
        }
    }
    // No part of the library ends a range at the closure when there is none.
    for e in std::fs::read_dir(root().join("parts")).unwrap() {
        let part = e.unwrap().path().display().to_string();
        for (_, _, _, from_end, to_end) in range_ends(&part, "80", "0") {
            assert!(from_end != "closure" && to_end != "closure", "{part}");
        }
    }
    // The table says the same.
    let out = run(
        root(),
        &["grasp", &rect, "--opening", "50", "--closure", "0"],
    );
    let table = text(&out.stdout);
    assert_eq!(
        table.matches("ends: opening / opening").count(),
        2,
        "{table}"
    );
}
