//! Runs the real `pushplan align` binary: both forms, JSON keys, SVG, bad input.

use crate::cli_support::{part_file, run, text};

#[test]
fn part_mode_prints_every_json_key_and_writes_the_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &[
            "align",
            &part_file("rectangle.ron"),
            "--orientation",
            "20",
            "--samples",
            "200",
            "--json",
            "--svg",
            "a.svg",
        ],
    );
    assert!(out.status.success(), "stderr: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // A 60 x 25 plate at 20°, fence along +x: the 60 mm edge ends flush (orientation 0),
    // one contact corner, so the paper's closed forms apply.
    assert!((v["final_orientation_deg"].as_f64().unwrap() - 0.0).abs() < 1e-9);
    assert!((v["rotation_deg"].as_f64().unwrap() + 20.0).abs() < 1e-9);
    let exact = v["bound"]["exact"].as_f64().unwrap();
    assert!(v["bound"]["paper_eq45"].is_f64() && v["bound"]["paper_eq45_48"].is_f64());
    assert_eq!(v["simulated"]["count"], 200);
    let max = v["simulated"]["max"].as_f64().unwrap();
    let min = v["simulated"]["min"].as_f64().unwrap();
    assert!(
        0.0 < min && min <= max && max <= exact,
        "{min} {max} {exact}"
    );
    let svg = std::fs::read_to_string(dir.path().join("a.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("exact bound") && svg.matches("<polyline").count() >= 201);
    // No temporary file left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn several_contacts_give_null_paper_forms_and_a_table_by_default() {
    let dir = tempfile::tempdir().unwrap();
    // The L-bracket at 60° turns over an unstable hull edge: two contact vertices, so the
    // paper's one-corner closed forms do not apply.
    let out = run(
        dir.path(),
        &[
            "align",
            &part_file("l-bracket.ron"),
            "--orientation",
            "60",
            "--samples",
            "100",
            "--json",
        ],
    );
    assert!(out.status.success(), "stderr: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["contacts"].as_array().unwrap().len(), 2, "{v}");
    assert!(v["bound"]["paper_eq45"].is_null() && v["bound"]["paper_eq45_48"].is_null());
    assert!(v["simulated"]["max"].as_f64().unwrap() <= v["bound"]["exact"].as_f64().unwrap());
    assert!(!text(&out.stdout).contains("NaN"));
    let out = run(
        dir.path(),
        &[
            "align",
            &part_file("l-bracket.ron"),
            "--orientation",
            "33",
            "--samples",
            "20",
        ],
    );
    assert!(out.status.success());
    let t = text(&out.stdout);
    assert!(
        t.contains("exact bound") && t.contains("paper eq. 45"),
        "{t}"
    );
}

#[test]
fn disk_mode_reproduces_the_papers_example() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &[
            "align",
            "--disk",
            "--radius",
            "1",
            "--contact-distance",
            "0.8125",
            "--edge-angle",
            "70",
            "--from",
            "40",
            "--to",
            "60",
            "--samples",
            "400",
            "--json",
        ],
    );
    assert!(out.status.success(), "stderr: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The paper prints 1.054a for equation 45.
    assert!((v["bound"]["paper_eq45"].as_f64().unwrap() - 1.054).abs() < 5e-4);
    assert!(v["final_orientation_deg"].is_null());
    assert!(v["simulated"]["max"].as_f64().unwrap() <= v["bound"]["exact"].as_f64().unwrap());
}

#[test]
fn bad_input_exits_2_with_a_message_naming_the_flag_or_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.ron"), "Part(name: \"x\", units: \"mm\", vertices: [(0.0, 0.0), (1.0, 0.0)], center_of_mass: None)").unwrap();
    let rect = part_file("rectangle.ron");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["align", &rect], "--orientation"),
        (
            vec![
                "align",
                &rect,
                "--orientation",
                "20",
                "--fence-angle",
                "180",
            ],
            "--fence-angle",
        ),
        (
            vec!["align", &rect, "--orientation", "20", "--fence-angle", "0"],
            "--fence-angle",
        ),
        (
            vec!["align", &rect, "--orientation", "NaN"],
            "--orientation",
        ),
        (
            vec!["align", &rect, "--orientation", "abc"],
            "--orientation",
        ),
        (
            vec!["align", "missing.ron", "--orientation", "20"],
            "missing.ron",
        ),
        (vec!["align", "bad.ron", "--orientation", "20"], "bad.ron"),
        (
            vec!["align", &rect, "--orientation", "20", "--radius", "1"],
            "--disk",
        ),
        (
            vec!["align", "--disk", "--radius", "1"],
            "--contact-distance",
        ),
        (
            vec![
                "align",
                "--disk",
                "--radius",
                "1",
                "--contact-distance",
                "2",
                "--edge-angle",
                "70",
                "--from",
                "40",
                "--to",
                "60",
            ],
            "--contact-distance 2",
        ),
        (
            vec![
                "align",
                "--disk",
                "--radius",
                "1",
                "--contact-distance",
                "0.5",
                "--edge-angle",
                "70",
                "--from",
                "0",
                "--to",
                "60",
            ],
            "--from/--to",
        ),
        (
            vec![
                "align",
                "--disk",
                "--radius",
                "-1",
                "--contact-distance",
                "0.5",
                "--edge-angle",
                "70",
                "--from",
                "40",
                "--to",
                "60",
            ],
            "radius",
        ),
        // A corner of the 60 x 25 plate straight at the fence: unstable.
        (
            vec!["align", &rect, "--orientation", "157.38013505195957"],
            "unstable",
        ),
        (vec!["align"], "part file"),
    ];
    for (args, needle) in cases {
        let out = run(dir.path(), &args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err:?} lacks {needle:?}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// A contact farther from the CM than the disk's radius is impossible: it is refused naming
/// `--contact-distance` and `--radius` with the range that is accepted, before the angles
/// are looked at (it used to blame `--from/--to`); 0 is refused by the flag itself, and the
/// help states the range that is accepted.
#[test]
fn a_contact_beyond_the_radius_blames_the_disk_flags_with_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let disk = |c: &str, from: &str| {
        let args = [
            "align",
            "--disk",
            "--radius",
            "1",
            "--contact-distance",
            c,
            "--edge-angle",
            "70",
            "--from",
            from,
            "--to",
            "60",
            "--samples",
            "0",
        ];
        let out = run(dir.path(), &args);
        (out.status.code(), text(&out.stderr))
    };
    // Good angles (the paper's) and bad ones (a turn the wrong way): the radius is blamed.
    for from in ["40", "0"] {
        let (code, err) = disk("2", from);
        assert_eq!(code, Some(2), "{err}");
        assert!(
            err.contains("--contact-distance 2")
                && err.contains("--radius 1")
                && err.contains("greater than 0 and at most 1")
                && !err.contains("--from"),
            "{err}"
        );
    }
    let (code, err) = disk("0", "40");
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--contact-distance") && err.contains("greater than 0"),
        "{err}"
    );
    // The largest contact distance, the radius itself, is taken.
    let (code, err) = disk("1", "40");
    assert_eq!(code, Some(0), "{err}");
    let help = text(&run(dir.path(), &["align", "--help"]).stdout);
    let line = help
        .lines()
        .skip_while(|l| !l.contains("--contact-distance"))
        .nth(1)
        .unwrap_or_default();
    assert!(
        line.contains("greater than 0") && line.contains("(0, a]"),
        "{help}"
    );
}
