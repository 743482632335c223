//! `pushplan verify` recomputes every field a strategy file states: the committed
//! strategies verify as written, and a copy with any one field changed (written into a
//! temporary directory beside its part) exits 1 naming exactly that field, through the
//! command line (text and `--json`) and the library (`verify_strategy`).

use std::path::Path;

use pushplan::io::load_part;
use pushplan::plan::StrategyFile;
use pushplan::verify::verify_strategy;
use pushplan::Tolerances;
use serde_json::Value;

use crate::cli_support::{root, run, text};

/// The committed strategy files, sorted.
fn strategies() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(root().join("strategies"))
        .expect("strategies/")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        // Fence designs have their own format (checked in `fences_designs.rs`).
        .filter(|n| n.ends_with(".ron") && !n.ends_with(".fences.ron"))
        .collect();
    v.sort();
    v
}

fn committed(name: &str) -> StrategyFile {
    let body = std::fs::read_to_string(root().join("strategies").join(name)).unwrap();
    ron::from_str(&body).unwrap()
}

/// The names of the fields that verify reports for `file` (library API).
fn mismatched_fields(file: &StrategyFile) -> Vec<String> {
    let part = load_part(root().join("parts").join(format!("{}.ron", file.part))).unwrap();
    let check = verify_strategy(file, &part, &Tolerances::default()).unwrap();
    assert_eq!(
        check.is_verified(),
        check.mismatches.is_empty() && check.report.is_verified()
    );
    check.mismatches.into_iter().map(|m| m.field).collect()
}

/// Writes `file` as `strategies/plan.ron` in `dir`, with the part `part` (a file of
/// `parts/`) copied beside it as `parts/<part>`.
fn write_with_part(dir: &Path, file: &StrategyFile, part: &str) {
    std::fs::create_dir_all(dir.join("strategies")).unwrap();
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    std::fs::copy(
        root().join("parts").join(part),
        dir.join("parts").join(part),
    )
    .unwrap();
    let body = ron::ser::to_string_pretty(file, ron::ser::PrettyConfig::default()).unwrap();
    std::fs::write(dir.join("strategies/plan.ron"), body).unwrap();
}

#[test]
fn every_committed_strategy_verifies_with_no_mismatch() {
    let names = strategies();
    // 12 parts, three kinds; four pairs have no plan: the right triangle's squeeze (both
    // of its legs are neutral for the jaws and no squeeze orients every branch,
    // `knife_edges.rs`), the push-grasps of the L-bracket and the right triangle (knife
    // edges: push-grasps have no branches) and of the five-sided part (a squeeze result
    // outside its push steps).
    assert_eq!(names.len(), 32);
    for name in names {
        let f = committed(&name);
        assert_eq!(mismatched_fields(&f), Vec::<String>::new(), "{name}");
    }
}

/// One field of one committed file changed, and the fields verify must name.
struct Case {
    file: &'static str,
    edit: fn(&mut StrategyFile),
    fields: &'static [&'static str],
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.steps[1].guaranteed_distance = 0.001,
            fields: &["steps[1].guaranteed_distance"],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.steps[0].guaranteed_distance *= 1.001,
            fields: &["steps[0].guaranteed_distance"],
        },
        Case {
            file: "rectangle.squeeze.ron",
            edit: |f| f.steps[1].guaranteed_distance = f64::INFINITY,
            fields: &["steps[1].guaranteed_distance"],
        },
        // The tolerances the plan is said to hold for: an angle tolerance above its
        // smallest margin (22.4°), and a CM tolerance within which edges flip. The
        // distances are bounds over the angle tolerance too: they no longer match.
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.angle_tolerance_deg = 30.0,
            fields: &[
                "steps[0].guaranteed_distance",
                "steps[1].guaranteed_distance",
                "angle_tolerance_deg",
                "total_guaranteed_distance",
            ],
        },
        Case {
            file: "rectangle.push.ron",
            // Within 20 mm the long sides' stability can flip: the plan would have to branch
            // there, and it does not orient every branch.
            edit: |f| f.cm_tolerance = Some(20.0),
            fields: &[
                "steps[0].guaranteed_distance",
                "steps[1].guaranteed_distance",
                "knife_normals_deg",
                "angle_tolerance_deg",
                "total_guaranteed_distance",
                "verification.verified",
            ],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.total_guaranteed_distance += 1.0,
            fields: &["total_guaranteed_distance"],
        },
        // The first step is costed over starts `start_margin_deg` from a breakpoint: a
        // wider margin lowers it.
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.start_margin_deg = 2.0,
            fields: &[
                "steps[0].guaranteed_distance",
                "total_guaranteed_distance",
                "start_coverage",
            ],
        },
        // The fraction of starts the first step covers: 48 unstable equilibria of the gear
        // at 1° leave 26.7 % out, not 25.7 %; a rectangle's squeeze covers less than all.
        Case {
            file: "gear-24.push.ron",
            edit: |f| f.start_coverage += 0.01,
            fields: &["start_coverage"],
        },
        Case {
            file: "rectangle.squeeze.ron",
            edit: |f| f.start_coverage = 1.0,
            fields: &["start_coverage"],
        },
        Case {
            file: "t-part.squeeze.ron",
            edit: |f| *f.steps[2].margin_deg.as_mut().unwrap() += 0.01,
            fields: &["steps[2].margin_deg"],
        },
        Case {
            file: "t-part.squeeze.ron",
            edit: |f| f.steps[2].margin_deg = None,
            fields: &["steps[2].margin_deg"],
        },
        Case {
            file: "square.push.ron",
            edit: |f| f.steps[0].margin_deg = Some(10.0),
            fields: &["steps[0].margin_deg"],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.final_normal_deg += 1.0,
            fields: &["final_normal_deg"],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.final_orientations_deg.truncate(1),
            fields: &["final_orientations_deg"],
        },
        Case {
            file: "five-sided.push.ron",
            edit: |f| f.final_orientations_deg[0] += 0.5,
            fields: &["final_orientations_deg"],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.period_deg = 90.0,
            fields: &["period_deg"],
        },
        Case {
            file: "rectangle.push.ron",
            edit: |f| f.verification.verified = false,
            fields: &["verification.verified"],
        },
        Case {
            file: "blob-1000.push.ron",
            edit: |f| f.verification.classes_checked += 1,
            fields: &["verification.classes_checked"],
        },
        Case {
            file: "blob-1000.squeeze.ron",
            edit: |f| f.verification.unstable_equilibria -= 1,
            fields: &["verification.unstable_equilibria"],
        },
        Case {
            file: "hinge-plate.push.ron",
            edit: |f| *f.verification.min_margin_deg.as_mut().unwrap() -= 0.01,
            fields: &["verification.min_margin_deg"],
        },
        Case {
            file: "hinge-plate.push.ron",
            edit: |f| f.verification.min_margin_deg = None,
            fields: &["verification.min_margin_deg"],
        },
        Case {
            file: "trapezoid.squeeze.ron",
            edit: |f| f.verification.final_orientations_deg[0] += 1.0,
            fields: &["verification.final_orientations_deg"],
        },
        // Every mismatch is reported, not only the first.
        Case {
            file: "rectangle.push.ron",
            edit: |f| {
                f.steps[1].guaranteed_distance = 35.1;
                f.steps[1].margin_deg = Some(1.0);
                f.verification.verified = false;
            },
            fields: &[
                "steps[1].margin_deg",
                "steps[1].guaranteed_distance",
                "verification.verified",
            ],
        },
    ]
}

#[test]
fn each_tampered_field_is_named_by_the_library() {
    for (i, c) in cases().into_iter().enumerate() {
        let mut f = committed(c.file);
        (c.edit)(&mut f);
        assert_eq!(mismatched_fields(&f), c.fields, "case {i}: {}", c.file);
    }
}

#[test]
fn each_tampered_field_exits_1_and_is_named_on_the_command_line() {
    for (i, c) in cases().into_iter().enumerate() {
        let t = tempfile::tempdir().unwrap();
        let mut f = committed(c.file);
        (c.edit)(&mut f);
        write_with_part(t.path(), &f, &format!("{}.ron", f.part));
        // The default part path: parts/ beside strategies/.
        let out = run(t.path(), &["verify", "strategies/plan.ron"]);
        let stdout = text(&out.stdout);
        assert_eq!(out.status.code(), Some(1), "case {i}: {stdout}");
        assert!(stdout.contains("NOT VERIFIED"), "case {i}: {stdout}");
        for field in c.fields {
            assert!(
                stdout.contains(&format!("mismatch: {field}: the file states")),
                "case {i}: {field} not named in\n{stdout}"
            );
        }
        let out = run(t.path(), &["verify", "strategies/plan.ron", "--json"]);
        assert_eq!(out.status.code(), Some(1), "case {i}");
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["verified"], false);
        let named: Vec<&str> = v["mismatches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["field"].as_str().unwrap())
            .collect();
        assert_eq!(named, c.fields, "case {i}");
    }
}

/// The JSON entry of a changed distance holds what the file states and what the committed
/// file said (the planner's value), which verification recomputes independently.
#[test]
fn json_mismatch_holds_the_stated_and_recomputed_values() {
    let t = tempfile::tempdir().unwrap();
    let original = committed("rectangle.push.ron");
    let mut f = original.clone();
    f.steps[1].guaranteed_distance = 0.001;
    write_with_part(t.path(), &f, "rectangle.ron");
    let out = run(t.path(), &["verify", "strategies/plan.ron", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = &v["mismatches"][0];
    assert_eq!(m["field"], "steps[1].guaranteed_distance");
    assert_eq!(m["stated"].as_f64(), Some(0.001));
    let got = m["recomputed"].as_f64().unwrap();
    let want = original.steps[1].guaranteed_distance;
    assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
}

/// A file for one part verified against another part file with the same geometry but
/// another name (given with `--part`) names the `part` field.
#[test]
fn part_name_must_be_the_part_files_name() {
    let t = tempfile::tempdir().unwrap();
    let f = committed("square.squeeze.ron");
    write_with_part(t.path(), &f, "square.ron");
    let body = std::fs::read_to_string(t.path().join("parts/square.ron")).unwrap();
    let renamed = body.replacen("\"square\"", "\"block\"", 1);
    assert_ne!(body, renamed, "the part file names its part");
    std::fs::write(t.path().join("block.ron"), renamed).unwrap();
    let out = run(
        t.path(),
        &["verify", "strategies/plan.ron", "--part", "block.ron"],
    );
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.contains("mismatch: part: the file states \"square\", recomputed \"block\""),
        "{stdout}"
    );
}

/// Every step's distance and margin of every committed file, changed one at a time, is
/// named (a finite distance raised by 1 unit, an `inf` made finite, a margin moved by
/// 0.01°).
#[test]
fn every_step_of_every_strategy_is_checked() {
    for name in strategies() {
        let original = committed(&name);
        for i in 0..original.steps.len() {
            let mut f = original.clone();
            let d = &mut f.steps[i].guaranteed_distance;
            *d = if d.is_finite() { *d + 1.0 } else { 1.0 };
            let field = format!("steps[{i}].guaranteed_distance");
            assert_eq!(mismatched_fields(&f), [field], "{name}");
            if let Some(m) = original.steps[i].margin_deg {
                let mut f = original.clone();
                f.steps[i].margin_deg = Some(m + 0.01);
                let field = format!("steps[{i}].margin_deg");
                assert_eq!(mismatched_fields(&f), [field], "{name}");
            }
        }
    }
}
