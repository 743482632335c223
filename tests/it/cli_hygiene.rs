//! The command line's hygiene: output paths that are not regular files, closed pipes,
//! flags with absurd values, bounded work, and the JSON of every command.

use crate::cli_support::{part_file, root, run, text};

use std::io::Read;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn plan_ron() -> String {
    let out = run(
        root(),
        &["plan", "push", &part_file("square.ron"), "-o", "-"],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    text(&out.stdout)
}

#[test]
fn output_dash_prints_the_ron_and_no_table() {
    let ron = plan_ron();
    assert!(ron.starts_with("// Written by `pushplan plan`"), "{ron}");
    assert!(ron.contains("part: \"square\""), "{ron}");
    assert!(
        !ron.contains("geometry hash d"),
        "the table is suppressed: {ron}"
    );
    assert!(!root().join("-").exists(), "no file named - is written");
}

#[test]
fn output_dash_with_json_is_an_error() {
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &part_file("square.ron"),
            "-o",
            "-",
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: --json and -o - both write to stdout; give -o a file name\n"
    );
}

#[cfg(unix)]
#[test]
fn output_to_dev_null_leaves_a_character_device() {
    use std::os::unix::fs::FileTypeExt;
    let out = run(
        root(),
        &["plan", "push", &part_file("square.ron"), "-o", "/dev/null"],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let meta = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(meta.file_type().is_char_device(), "/dev/null was replaced");
}

#[cfg(unix)]
#[test]
fn output_through_a_symlink_keeps_the_symlink() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.ron");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.ron");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let out = run(
        dir.path(),
        &["plan", "push", &part_file("square.ron"), "-o", "link.ron"],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_symlink(), "the symlink was replaced");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), plan_ron());
}

#[cfg(unix)]
#[test]
fn output_to_a_fifo_writes_into_it() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.svg");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = run(
        dir.path(),
        &["part", &part_file("square.ron"), "--svg", "fifo.svg"],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let svg = reader.join().unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"), "{svg}");
    assert!(svg.trim_end().ends_with("</svg>"));
    use std::os::unix::fs::FileTypeExt;
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(meta.file_type().is_fifo(), "the FIFO was replaced");
}

#[test]
fn output_to_a_directory_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("out")).unwrap();
    let out = run(
        dir.path(),
        &["plan", "push", &part_file("square.ron"), "-o", "out"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: -o out: writing the file: out is a directory, not a file\n"
    );
    assert!(dir.path().join("out").is_dir());
}

/// Every command, with and without `--json`, and the `-`/stdout outputs.
fn every_command() -> Vec<Vec<String>> {
    let strategy = root().join("strategies/blob-1000.push.ron");
    let strategy = strategy.display().to_string();
    let blob = part_file("blob-1000.ron");
    let locus = "locus --radius 1 --contact 0,-0.5 --edge-angle 60";
    let base: Vec<String> = vec![
        format!("part {blob}"),
        format!("plan push {blob}"),
        format!("plan squeeze {blob}"),
        format!("verify {strategy}"),
        format!("{locus} --samples 100"),
        format!("align {blob} --orientation 10 --samples 20"),
        "align --disk --radius 1 --contact-distance 0.5 --edge-angle 90 --from 10 --to 80 \
         --samples 20"
            .to_string(),
        "strategies --check".to_string(),
    ];
    let mut all: Vec<Vec<String>> = Vec::new();
    for b in &base {
        let words: Vec<String> = b.split_whitespace().map(String::from).collect();
        let mut json = words.clone();
        json.push("--json".into());
        all.push(words);
        all.push(json);
    }
    for extra in [
        format!("plan push {blob} -o -"),
        format!("part {blob} --svg -"),
        format!("{locus} --svg -"),
        format!("{locus} --points 20000 --json"),
    ] {
        all.push(extra.split_whitespace().map(String::from).collect());
    }
    all
}

/// Runs `args` with stdout a pipe that is closed after `read` bytes (0: at once).
fn closed_pipe(args: &[String], read: usize) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .current_dir(root())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run pushplan");
    let mut stdout = child.stdout.take().expect("piped stdout");
    if read > 0 {
        let mut buf = vec![0u8; read];
        stdout.read_exact(&mut buf).expect("the first bytes");
    }
    drop(stdout);
    child.wait_with_output().expect("wait for pushplan")
}

#[test]
fn a_closed_pipe_ends_every_command_quietly_with_exit_0() {
    for args in every_command() {
        for read in [0, 1] {
            let out = closed_pipe(&args, read);
            let stderr = text(&out.stderr);
            assert!(
                !stderr.contains("panicked"),
                "{args:?} (pipe closed after {read} bytes) panicked: {stderr}"
            );
            assert_eq!(
                out.status.code(),
                Some(0),
                "{args:?} (pipe closed after {read} bytes): {stderr}"
            );
            assert!(
                !stderr.contains("error"),
                "{args:?} (pipe closed after {read} bytes): {stderr}"
            );
        }
    }
}

/// `pushplan strategies --parts PARTS --json EXTRA` in `dir`.
fn strategies_json(dir: &Path, parts: &Path, extra: &[&str]) -> (Output, Value) {
    let mut args = vec!["strategies", "--parts", parts.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let out = run(dir, &args);
    let v = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&out.stdout)));
    (out, v)
}

fn states(v: &Value) -> Vec<(String, String)> {
    v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["file"].as_str().unwrap().to_string(),
                f["state"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

#[test]
fn strategies_json_reports_every_file_and_keeps_the_exit_codes() {
    let out = crate::cli_support::committed_check();
    let v: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&out.stdout)));
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let s = states(&v);
    // 12 parts, three kinds, and a fence design file each.
    assert_eq!(s.len(), 48);
    assert!(
        s.iter()
            .all(|(_, st)| st == "up-to-date" || st == "no-plan"),
        "{s:?}"
    );
    let no_plan = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["file"] == "right-triangle-345.squeeze.ron")
        .expect("the right triangle's squeeze");
    assert_eq!(no_plan["file"], "right-triangle-345.squeeze.ron");
    assert_eq!(no_plan["state"], "no-plan");
    assert!(no_plan["reason"]
        .as_str()
        .unwrap()
        .contains("no plan exists"));
    assert!(s.iter().any(|(f, _)| f == "square.push.ron"));
    // The fence designs are listed too: one written per designable part, a reason for the
    // others.
    let fence = |file: &str| {
        v["files"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["file"] == file)
            .unwrap_or_else(|| panic!("{file} not listed"))
            .clone()
    };
    let square = fence("square.fences.ron");
    assert_eq!(
        (&square["kind"], &square["state"]),
        (&"fences".into(), &"up-to-date".into())
    );
    let refused = fence("offset-cm-plate.fences.ron");
    assert_eq!(refused["state"], "no-plan");
    assert!(refused["reason"]
        .as_str()
        .unwrap()
        .contains("no fence design"));
    assert_eq!(
        v["files"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|f| f["kind"] == "fences" && f["state"] == "up-to-date")
            .count(),
        std::fs::read_dir(root().join("strategies"))
            .unwrap()
            .filter(|e| e
                .as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".fences.ron"))
            .count()
    );
    assert_eq!(v["files"][0]["kind"], "push");
    assert!(v["files"][0]["part_file"]
        .as_str()
        .unwrap()
        .ends_with("blob-1000.ron"));

    // A small catalog (the whole one takes minutes a run): the square (every kind and a
    // fence design) and the L-bracket (no push-grasp, no fences).
    let dir = tempfile::tempdir().unwrap();
    let parts = tempfile::tempdir().unwrap();
    for p in ["square.ron", "l-bracket.ron"] {
        std::fs::copy(root().join("parts").join(p), parts.path().join(p)).unwrap();
    }
    std::fs::write(dir.path().join("square.push.ron"), "stale").unwrap();
    std::fs::write(dir.path().join("gone.push.ron"), "orphan").unwrap();
    std::fs::write(dir.path().join("gone.fences.ron"), "orphan").unwrap();
    let (out, v) = strategies_json(dir.path(), parts.path(), &["--out", ".", "--check"]);
    assert_eq!(out.status.code(), Some(1));
    let s = states(&v);
    assert!(
        s.contains(&("square.push.ron".into(), "stale".into())),
        "{s:?}"
    );
    assert!(s.contains(&("square.squeeze.ron".into(), "missing".into())));
    assert!(s.contains(&("square.fences.ron".into(), "missing".into())));
    assert_eq!(
        v["orphans"],
        serde_json::json!(["./gone.fences.ron", "./gone.push.ron"])
    );

    let (out, v) = strategies_json(dir.path(), parts.path(), &["--out", "."]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let s = states(&v);
    assert!(
        s.iter().all(|(_, st)| st == "written" || st == "no-plan"),
        "{s:?}"
    );
    let f = &v["files"].as_array().unwrap()[0];
    assert_eq!(f["was"], "missing");
    assert_eq!(f["reason"], Value::Null);
}

#[test]
fn strategies_json_names_the_failure_reason() {
    let parts = tempfile::tempdir().unwrap();
    let square = std::fs::read_to_string(root().join("parts/square.ron")).unwrap();
    std::fs::write(parts.path().join("other-name.ron"), square).unwrap();
    let out_dir = tempfile::tempdir().unwrap();
    let out = run(
        out_dir.path(),
        &[
            "strategies",
            "--parts",
            parts.path().to_str().unwrap(),
            "--out",
            ".",
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = states(&v);
    assert_eq!(
        s,
        vec![
            ("other-name.push.ron".to_string(), "failed".to_string()),
            ("other-name.squeeze.ron".to_string(), "failed".to_string()),
            (
                "other-name.push-grasp.ron".to_string(),
                "failed".to_string()
            ),
            ("other-name.fences.ron".to_string(), "failed".to_string())
        ]
    );
    let reason = v["files"][0]["reason"].as_str().unwrap();
    assert!(reason.contains("square"), "{reason}");
}

fn assert_degrees_only(stderr: &str) {
    assert!(!stderr.contains(" rad"), "an angle in radians: {stderr}");
    assert!(!stderr.contains("psi ="), "{stderr}");
    assert!(stderr.contains('°'), "no angle in degrees: {stderr}");
}

#[test]
fn mechanics_errors_quote_angle_flags_in_degrees() {
    let cases: Vec<Vec<String>> = vec![
        vec![
            "align".into(),
            part_file("square.ron"),
            "--orientation".into(),
            "45".into(),
        ],
        "align --disk --radius 1 --contact-distance 0.5 --edge-angle 90 --from 10 --to 200"
            .split_whitespace()
            .map(String::from)
            .collect(),
        "locus --radius 1 --contact 0,-0.5 --edge-angle 180"
            .split_whitespace()
            .map(String::from)
            .collect(),
    ];
    for args in cases {
        let out = run(root(), &args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = text(&out.stderr);
        assert_degrees_only(&stderr);
        assert!(
            stderr.trim_end().ends_with(".000000°"),
            "{args:?}: the value is not in degrees: {stderr}"
        );
    }
}

/// Runs `pushplan args` and returns its exit code and stderr.
fn refused(args: &[&str]) -> (Option<i32>, String) {
    let out = run(root(), args);
    (out.status.code(), text(&out.stderr))
}

#[test]
fn absurd_numeric_flags_are_refused_naming_the_flag_and_range() {
    let square = part_file("square.ron");
    let sq = square.as_str();
    let locus = ["locus", "--radius", "1", "--contact", "0,-0.5"];
    let with = |base: &[&str], extra: &[&'static str]| -> Vec<String> {
        base.iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
    };
    let cases: Vec<(Vec<String>, &str, &str)> = vec![
        (
            with(&["align", sq], &["--orientation=1e300"]),
            "--orientation",
            "between -360000 and 360000 degrees",
        ),
        (
            with(
                &["align", sq],
                &["--orientation=10", "--fence-angle=0.0001"],
            ),
            "--fence-angle",
            "between 1 and 179 degrees",
        ),
        (
            with(&["align", sq], &["--orientation=10", "--push-angle=inf"]),
            "--push-angle",
            "finite",
        ),
        (
            with(&["align", sq], &["--orientation=10", "--samples=1000001"]),
            "--samples",
            "between 0 and 100000",
        ),
        (
            with(&["plan", "push", sq], &["--final-orientation=1e16"]),
            "--final-orientation",
            "between -360000 and 360000 degrees",
        ),
        (
            with(&["plan", "push", sq], &["--start-margin=1e-15"]),
            "--start-margin",
            "at least 5.7296e-5 degrees (1e-6 rad",
        ),
        (
            with(&["plan", "push", sq], &["--start-margin=1e-300"]),
            "--start-margin",
            "at least 5.7296e-5 degrees (1e-6 rad",
        ),
        (
            with(&["plan", "push", sq], &["--start-margin=NaN"]),
            "--start-margin",
            "finite",
        ),
        (
            with(
                &["locus", "--radius", "1e300", "--contact", "0,0"],
                &["--edge-angle", "90"],
            ),
            "--radius",
            "between 1e-9 and 1e9",
        ),
        (
            with(&locus, &["--edge-angle", "1e300"]),
            "--edge-angle",
            "between -360000 and 360000 degrees",
        ),
        (
            with(&locus, &["--edge-angle", "90", "--points", "100000000"]),
            "--points",
            "between 8 and 1000000",
        ),
        (
            with(&locus, &["--edge-angle", "90", "--samples", "100000000"]),
            "--samples",
            "between 0 and 10000000",
        ),
        (
            with(
                &["align", "--disk", "--radius", "1"],
                &[
                    "--contact-distance=-1",
                    "--edge-angle=90",
                    "--from=10",
                    "--to=20",
                ],
            ),
            "--contact-distance",
            "greater than 0 and at most 1e9",
        ),
    ];
    for (args, flag, range) in cases {
        let (code, stderr) = refused(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(flag), "{args:?}: no {flag}: {stderr}");
        assert!(stderr.contains(range), "{args:?}: no {range:?}: {stderr}");
        assert!(!stderr.contains("internal error"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_locus_contact_outside_the_disk_is_warned_about() {
    let out = run(
        root(),
        &[
            "locus",
            "--radius",
            "1",
            "--contact",
            "5,5",
            "--edge-angle",
            "90",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    assert_eq!(
        text(&out.stderr),
        "warning: --contact 5,5 lies outside the disk of --radius 1 (7.071068 from the CM): no \
         part of that circumscribed radius touches the pusher there; the locus is computed for \
         the geometry as given\n"
    );
}

#[test]
fn the_start_margin_floor_still_plans() {
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &part_file("rectangle.ron"),
            "--start-margin=1e-4",
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = v["steps"][0]["guaranteed_distance"].as_f64().unwrap();
    assert!(d > 100.0, "a 1e-4° margin needs a long first push, got {d}");
}

/// A strategy folder beside a `parts/` folder, with `square.push.ron` naming `part`.
fn strategy_naming(dir: &Path, part: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("strategies/square.push.ron")).unwrap();
    let square = std::fs::read_to_string(root().join("parts/square.ron")).unwrap();
    std::fs::create_dir_all(dir.join("strategies")).unwrap();
    std::fs::create_dir_all(dir.join("parts/a")).unwrap();
    std::fs::write(dir.join("x.ron"), &square).unwrap();
    std::fs::write(dir.join("parts/a/b.ron"), &square).unwrap();
    let path = dir.join("strategies/t.ron");
    let named = text.replace("part: \"square\"", &format!("part: {part:?}"));
    assert_ne!(named, text);
    std::fs::write(&path, named).unwrap();
    path
}

#[test]
fn verify_refuses_a_part_name_that_leaves_parts() {
    for name in ["../x", "a/b", "/etc/passwd", "", ".", ".."] {
        let dir = tempfile::tempdir().unwrap();
        let plan = strategy_naming(dir.path(), name);
        let out = run(dir.path(), &["verify", plan.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name:?}: {stderr}");
        assert!(
            stderr.contains(&format!("field `part`: {name:?} is not a part name")),
            "{name:?}: {stderr}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let plan = strategy_naming(dir.path(), "../x");
    let x = dir.path().join("x.ron");
    let out = run(
        dir.path(),
        &[
            "verify",
            plan.to_str().unwrap(),
            "--part",
            x.to_str().unwrap(),
        ],
    );
    assert_ne!(out.status.code(), Some(2), "--part is still accepted");
}
