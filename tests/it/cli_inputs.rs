//! The command line's inputs: only regular files are read, up to a size limit; an output
//! that is one of the inputs is refused before anything is planned; `verify` refuses what
//! it cannot vouch for with exit 1, naming the field.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::cli_support::{part_file, root, run, text};

/// Runs `pushplan args` in `dir`, killed after 30 s (a FIFO read would block for ever).
fn run_bounded(dir: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            child.kill().unwrap();
            panic!("pushplan {args:?} did not return within 30 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Copies `parts/square.ron` into `dir`.
fn copy_square(dir: &Path) {
    std::fs::copy(root().join("parts/square.ron"), dir.join("square.ron")).unwrap();
}

/// `pushplan batch INPUTS -o OUT` of push plans without evidence, writing `OUT/report.json`.
fn batch_push(dir: &Path, inputs: &[&str], out: &str) -> Output {
    let mut args = vec!["batch"];
    args.extend_from_slice(inputs);
    args.extend(["-o", out, "--evidence", "0", "--kinds", "push", "--json"]);
    run_bounded(dir, &args)
}

#[test]
fn a_fifo_a_device_or_a_directory_is_refused_as_a_part() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("x.ron");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    std::fs::create_dir(dir.path().join("d.ron")).unwrap();
    for (path, why) in [
        ("x.ron", "not a regular file"),
        ("/dev/zero", "not a regular file"),
        ("d.ron", "a directory"),
    ] {
        let out = run_bounded(dir.path(), &["part", path]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{path}: {err}");
        assert!(err.contains(path) && err.contains(why), "{path}: {err}");
    }
    // A catalog holding the FIFO: a bad part, the other parts planned, and no hang.
    std::fs::remove_dir(dir.path().join("d.ron")).unwrap();
    copy_square(dir.path());
    let out = batch_push(dir.path(), &["."], "out");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{}{err}", text(&out.stdout));
    assert!(dir.path().join("out/square.push.ron").is_file(), "{err}");
}

#[test]
fn a_file_above_the_input_limit_is_refused_and_the_limit_can_be_raised() {
    let part = part_file("square.ron");
    let size = std::fs::metadata(&part).unwrap().len();
    let small = (size - 1).to_string();
    let out = run(root(), &["part", &part, "--max-input-size", &small]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("above the input limit") && err.contains("--max-input-size"),
        "{err}"
    );
    let exact = size.to_string();
    let out = run(root(), &["part", &part, "--max-input-size", &exact]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::copy(root().join("parts/square.ron"), p.join("sq.ron")).unwrap();
    std::fs::hard_link(p.join("sq.ron"), p.join("hard.ron")).unwrap();
    std::os::unix::fs::symlink(p.join("sq.ron"), p.join("soft.ron")).unwrap();
    let before = std::fs::read(p.join("sq.ron")).unwrap();
    for args in [
        vec!["plan", "push", "sq.ron", "-o", "sq.ron"],
        vec!["plan", "squeeze", "sq.ron", "-o", "./hard.ron"],
        vec!["plan", "push", "soft.ron", "-o", "sq.ron"],
        vec!["part", "sq.ron", "--svg", "soft.ron"],
        vec![
            "plan",
            "fences",
            "sq.ron",
            "--belt-width",
            "500",
            "--svg",
            "hard.ron",
        ],
    ] {
        let out = run(p, &args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("the output would replace it"),
            "{args:?}: {err}"
        );
        assert_eq!(std::fs::read(p.join("sq.ron")).unwrap(), before, "{args:?}");
    }
    let out = run(
        p,
        &[
            "plan",
            "fences",
            "sq.ron",
            "--belt-width",
            "500",
            "-o",
            "a.ron",
            "--svg",
            "a.ron",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("both write a.ron"),
        "{}",
        text(&out.stderr)
    );
}

/// Writes `text` as `strategies/x.ron` under `dir` with `parts/` beside it.
fn plan_beside_parts(dir: &Path, text: &str) {
    std::fs::create_dir_all(dir.join("strategies")).unwrap();
    std::os::unix::fs::symlink(root().join("parts"), dir.join("parts")).unwrap();
    std::fs::write(dir.join("strategies/x.ron"), text).unwrap();
}

#[test]
fn verify_refuses_with_exit_1_what_it_cannot_vouch_for() {
    let committed =
        std::fs::read_to_string(root().join("strategies/rectangle.squeeze.ron")).unwrap();
    let seed_at = committed.find("seed: ").unwrap() + "seed: ".len();
    let seed_end = seed_at + committed[seed_at..].find(',').unwrap();
    let evidence_at = committed.find("    evidence: (").unwrap();
    let cases: Vec<(String, &str)> = vec![
        // Another seed: a squeeze's figures are the same from every start, its starts not.
        (
            format!("{}5{}", &committed[..seed_at], &committed[seed_end..]),
            "mismatch: evidence.starts_digest",
        ),
        (
            committed.replace("cm_tolerance: 0.0325", "cm_tolerance: NaN"),
            "cm_tolerance",
        ),
        (
            committed.replace("cm_tolerance: 0.0325", "cm_tolerance: -1.0"),
            "cm_tolerance",
        ),
        (
            committed.replace("vertex_tolerance: 0.0", "vertex_tolerance: -5.0"),
            "vertex_tolerance",
        ),
        (
            format!("{})\n", &committed[..evidence_at]),
            "missing field named `evidence`",
        ),
        (
            committed.replace("geometry_hash: \"", "geometry_hash: \"0"),
            "geometry hash differs",
        ),
        (
            committed.replace("period_deg: 180.0", "period_deg: 170.0"),
            "period_deg",
        ),
    ];
    for (i, (body, named)) in cases.iter().enumerate() {
        assert_ne!(body, &committed, "case {i} changes the file");
        let dir = tempfile::tempdir().unwrap();
        plan_beside_parts(dir.path(), body);
        let out = run(dir.path(), &["verify", "strategies/x.ron"]);
        let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
        assert_eq!(out.status.code(), Some(1), "case {i}: {all}");
        assert!(all.contains(named), "case {i}: {named} not in {all}");
        assert!(all.contains("NOT VERIFIED"), "case {i}: {all}");
    }
    // A plan whose part cannot be found is an error of the run, which suggests --part.
    let dir = tempfile::tempdir().unwrap();
    plan_beside_parts(
        dir.path(),
        &committed.replace("part: \"rectangle\"", "part: \"rectangle2\""),
    );
    let out = run(dir.path(), &["verify", "strategies/x.ron"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--part"), "{err}");
    // `--evidence 0` writes `evidence: None`, which verifies.
    let out = run(
        dir.path(),
        &[
            "plan",
            "squeeze",
            &part_file("rectangle.ron"),
            "--evidence",
            "0",
            "-o",
            "strategies/none.ron",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(dir.path().join("strategies/none.ron")).unwrap();
    assert!(written.contains("evidence: None"), "{written}");
    let out = run(dir.path(), &["verify", "strategies/none.ron"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
}

/// [`batch_push`]'s exit status and its report (`OUT/report.json`).
fn batch_parts(dir: &Path, inputs: &[&str], out: &str) -> (Option<i32>, serde_json::Value) {
    let o = batch_push(dir, inputs, out);
    let report = std::fs::read(dir.join(out).join("report.json"))
        .unwrap_or_else(|e| panic!("{e}: {}{}", text(&o.stdout), text(&o.stderr)));
    (o.status.code(), serde_json::from_slice(&report).unwrap())
}

#[test]
fn a_batch_walks_each_file_once_and_not_its_own_output() {
    let dir = tempfile::tempdir().unwrap();
    let cat = dir.path().join("cat");
    std::fs::create_dir(&cat).unwrap();
    for p in ["square.ron", "rectangle.ron"] {
        std::fs::copy(root().join("parts").join(p), cat.join(p)).unwrap();
    }
    for run_no in 0..2 {
        let (code, v) = batch_parts(dir.path(), &["cat"], "cat/out");
        assert_eq!(code, Some(0), "run {run_no}: {v}");
        assert_eq!(v["summary"]["parts"], 2, "run {run_no}: {v}");
    }
    // Outputs copied beside the parts are not parts either.
    std::fs::copy(cat.join("out/square.push.ron"), cat.join("square.push.ron")).unwrap();
    // The same folder twice, and a file inside it: each part once, no name clash.
    let (code, v) = batch_parts(dir.path(), &["cat", "cat", "cat/square.ron"], "o2");
    assert_eq!(code, Some(0), "{v}");
    assert_eq!(v["summary"]["parts"], 2, "{v}");
}

/// The report gets the mode of the plans it lists (a shared file system's merge step reads
/// both as another user).
#[test]
fn the_report_has_the_mode_of_the_plans() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    copy_square(dir.path());
    let out = batch_push(dir.path(), &["square.ron"], "out");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mode = |p: &str| {
        std::fs::metadata(dir.path().join(p))
            .unwrap()
            .permissions()
            .mode()
            & 0o777
    };
    assert_eq!(mode("out/report.json"), mode("out/square.push.ron"));
}

/// A part's name and units with an escape code, a NUL and a newline reach the terminal
/// escaped, in every text table that shows them.
#[test]
fn names_and_units_with_control_characters_are_printed_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let body = std::fs::read_to_string(root().join("parts/square.ron")).unwrap();
    let body = body
        .replacen("name: \"square\"", "name: \"sq\\u{1b}[31m\\nx\\u{0}\"", 1)
        .replacen("units: \"mm\"", "units: \"m\\u{7}m\"", 1);
    assert!(body.contains("\\u{1b}"), "the part file names its part");
    std::fs::write(dir.path().join("p.ron"), body).unwrap();
    for args in [
        vec!["part", "p.ron"],
        vec!["plan", "push", "p.ron", "--evidence", "0"],
        vec!["align", "p.ron", "--orientation", "10"],
    ] {
        let out = run(dir.path(), &args);
        let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
        assert!(
            !all.contains(['\u{1b}', '\u{0}', '\u{7}']),
            "{args:?}: raw control characters in {all:?}"
        );
        if out.status.code() == Some(0) {
            assert!(
                all.contains("\\u{1b}") || all.contains("\\u{7}"),
                "{args:?}: {all}"
            );
        }
    }
}

/// A start margin that leaves no start is refused naming the flag and the largest margin
/// the part takes (the square's push steps are 90° wide), not planned into failed evidence.
#[test]
fn a_start_margin_that_leaves_no_start_is_refused_with_the_range() {
    let part = part_file("square.ron");
    let out = run(root(), &["plan", "push", &part, "--start-margin", "46"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--start-margin 46") && err.contains("below 45.000°"),
        "{err}"
    );
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &part,
            "--start-margin",
            "44",
            "--evidence",
            "0",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}
