//! `pushplan locus` run as the real binary.

use std::process::Command;

use serde_json::Value;

fn pushplan(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .args(args)
        .output()
        .expect("run pushplan");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn json_has_the_documented_keys_and_paper_values() {
    let (code, out, err) = pushplan(&[
        "locus",
        "--radius",
        "2",
        "--contact",
        "0,1",
        "--edge-angle",
        "90",
        "--points",
        "64",
        "--samples",
        "5000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rotation"], "cw");
    // a = 2, α·c = 1: r_min = a k/(2a + k) = 0.4, r_tip = a²/k = 4, tip at π + α = 270°.
    assert!((v["r_min"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    assert!((v["r_tip"].as_f64().unwrap() - 4.0).abs() < 1e-12);
    assert!((v["tip_angle_deg"].as_f64().unwrap() - 270.0).abs() < 1e-9);
    for key in ["tip_radius_of_curvature", "min_radius_of_curvature"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert_eq!(v["disk_crossing_angles_deg"].as_array().unwrap().len(), 2);
    let b = v["boundary"].as_array().unwrap();
    assert_eq!(b.len(), 64);
    assert!(b.iter().all(|p| p.as_array().unwrap().len() == 2));
    assert_eq!(v["samples"]["count"], 5000);
    assert_eq!(v["samples"]["outside"], 0);
    let md = v["samples"]["max_distance"].as_f64().unwrap();
    assert!(md > 2.0 && md <= 4.0 + 1e-9);
    assert!(!out.contains("NaN"));
}

#[test]
fn translation_gives_null_never_nan() {
    let (code, out, _) = pushplan(&[
        "locus",
        "--radius",
        "1",
        "--contact",
        "0.5,0",
        "--edge-angle",
        "90",
        "--samples",
        "10",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rotation"], "translation");
    for key in [
        "r_min",
        "r_tip",
        "tip_angle_deg",
        "tip_radius_of_curvature",
        "boundary",
    ] {
        assert!(v[key].is_null(), "{key} should be null");
    }
    assert!(v["samples"]["max_distance"].is_null());
    assert!(!out.contains("NaN"));
}

#[test]
fn ccw_and_table_output() {
    let (code, out, _) = pushplan(&[
        "locus",
        "--radius",
        "1",
        "--contact",
        "0,-0.5",
        "--edge-angle",
        "90",
    ]);
    assert_eq!(code, 0);
    assert!(
        out.contains("ccw") && out.contains("r_tip") && out.contains("2.000000"),
        "{out}"
    );
}

#[test]
fn svg_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("locus.svg");
    let (code, _, err) = pushplan(&[
        "locus",
        "--radius",
        "1",
        "--contact",
        "-0.2,0.4",
        "--edge-angle",
        "70",
        "--samples",
        "2000",
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("<path") && svg.matches("<circle").count() > 1000
    );
}

#[test]
fn bad_input_exits_2_with_a_clear_message() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--radius", "0", "--contact", "0,1", "--edge-angle", "90"],
            "--radius",
        ),
        (
            &["--radius", "-1", "--contact", "0,1", "--edge-angle", "90"],
            "--radius",
        ),
        (
            &["--radius", "NaN", "--contact", "0,1", "--edge-angle", "90"],
            "--radius",
        ),
        (
            &["--radius", "1", "--contact", "0;1", "--edge-angle", "90"],
            "X,Y",
        ),
        (
            &["--radius", "1", "--contact", "0,y", "--edge-angle", "90"],
            "X,Y",
        ),
        (
            &["--radius", "1", "--contact", "NaN,1", "--edge-angle", "90"],
            "finite",
        ),
        (
            &["--radius", "1", "--contact", "1,2,3", "--edge-angle", "90"],
            "X,Y",
        ),
        (
            &["--radius", "1", "--contact", "0,1", "--edge-angle", "inf"],
            "--edge-angle",
        ),
        (
            &["--radius", "1", "--contact", "0,1", "--edge-angle", "0"],
            "edge angle",
        ),
        (
            &[
                "--radius",
                "1",
                "--contact",
                "0,1",
                "--edge-angle",
                "90",
                "--points",
                "3",
            ],
            "--points",
        ),
        (
            &["--radius", "x", "--contact", "0,1", "--edge-angle", "90"],
            "--radius",
        ),
    ];
    for (args, needle) in cases {
        let mut a = vec!["locus"];
        a.extend_from_slice(args);
        let (code, _, err) = pushplan(&a);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: message {err:?} lacks {needle:?}"
        );
        assert!(!err.contains("panicked"), "{args:?}");
    }
}

#[test]
fn contact_outside_the_disk_is_allowed() {
    let (code, out, err) = pushplan(&[
        "locus",
        "--radius",
        "1",
        "--contact",
        "3,2",
        "--edge-angle",
        "45",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["shape"], "rim_only");
}
