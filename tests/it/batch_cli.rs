//! `pushplan batch` and `pushplan report` through the real binary: outputs, reruns that skip
//! current plans, shards merged against a one-machine run, an interrupted run, the hostile
//! corpus of `tests/parts/hostile/`, and exit codes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use pushplan::batch::BatchReport;

use crate::cli_support::{root, run, text};
use crate::synthetic::write_synthetic_catalog;

fn batch(dir: &Path, args: &[&str]) -> std::process::Output {
    let mut a = vec!["batch"];
    a.extend_from_slice(args);
    run(dir, &a)
}

/// Every `*.ron` of a folder with its bytes.
fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

fn report(path: &Path) -> BatchReport {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn catalog(dir: &Path, n: usize) -> PathBuf {
    let parts = dir.join("catalog");
    write_synthetic_catalog(&parts.join("a"), n / 2, 11, 8..=16).unwrap();
    write_synthetic_catalog(&parts.join("b/c"), n - n / 2, 5000, 8..=16).unwrap();
    // Distinct names in the two sub-folders.
    for e in std::fs::read_dir(parts.join("b/c")).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        let new = format!("b-{stem}");
        std::fs::write(
            p.with_file_name(format!("{new}.ron")),
            text.replace(&format!("\"{stem}\""), &format!("\"{new}\"")),
        )
        .unwrap();
        std::fs::remove_file(&p).unwrap();
    }
    parts
}

#[test]
fn a_catalog_is_planned_once_and_a_rerun_skips_current_plans() {
    let dir = tempfile::tempdir().unwrap();
    let parts = catalog(dir.path(), 12);
    let o = batch(dir.path(), &["catalog", "-o", "out", "--evidence", "4"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("12 parts"), "{stdout}");
    let r = report(&dir.path().join("out/report.json"));
    assert_eq!((r.catalog_files, r.parts.len()), (12, 12));
    let first = outputs(&dir.path().join("out"));
    let planned: usize = r.summary.kinds.values().map(|k| k.written).sum();
    assert_eq!(first.len(), planned);
    assert!(planned >= 12, "most parts have plans: {planned}");
    // Every written file is a strategy file that `pushplan verify` accepts, evidence
    // included (recomputed from its seed).
    let (name, _) = first.iter().next().unwrap();
    let stem = name.split('.').next().unwrap();
    let src = [parts.join("a"), parts.join("b/c")]
        .iter()
        .map(|d| d.join(format!("{stem}.ron")))
        .find(|p| p.is_file())
        .unwrap();
    let o = run(
        dir.path(),
        &[
            "verify",
            &format!("out/{name}"),
            "--part",
            &src.display().to_string(),
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("matches the file"));
    // A rerun writes nothing and leaves the bytes alone.
    let o = batch(dir.path(), &["catalog", "-o", "out", "--evidence", "4"]);
    assert_eq!(o.status.code(), Some(0));
    let r = report(&dir.path().join("out/report.json"));
    assert_eq!(
        r.summary.kinds.values().map(|k| k.written).sum::<usize>(),
        0
    );
    assert_eq!(
        r.summary.kinds.values().map(|k| k.current).sum::<usize>(),
        planned
    );
    assert_eq!(outputs(&dir.path().join("out")), first);
    // Remove one file and change the options of nothing: only that one is planned again.
    std::fs::remove_file(dir.path().join("out").join(name)).unwrap();
    let o = batch(dir.path(), &["catalog", "-o", "out", "--evidence", "4"]);
    assert_eq!(o.status.code(), Some(0));
    let r = report(&dir.path().join("out/report.json"));
    assert_eq!(
        r.summary.kinds.values().map(|k| k.written).sum::<usize>(),
        1
    );
    assert_eq!(outputs(&dir.path().join("out")), first);
    // Other options: everything is planned again.
    let o = batch(dir.path(), &["catalog", "-o", "out", "--evidence", "3"]);
    assert_eq!(o.status.code(), Some(0));
    let r = report(&dir.path().join("out/report.json"));
    assert_eq!(
        r.summary.kinds.values().map(|k| k.written).sum::<usize>(),
        planned
    );
}

#[test]
fn shards_merge_into_the_one_machine_run() {
    let dir = tempfile::tempdir().unwrap();
    catalog(dir.path(), 16);
    let o = batch(
        dir.path(),
        &["catalog", "-o", "one", "--evidence", "2", "--json"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = batch(
            dir.path(),
            &[
                "catalog",
                "-o",
                "sharded",
                "--evidence",
                "2",
                "--json",
                "--shard",
                &shard,
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        assert!(dir
            .path()
            .join(format!("sharded/report.{i}-of-3.json"))
            .is_file());
    }
    assert_eq!(
        outputs(&dir.path().join("one")),
        outputs(&dir.path().join("sharded"))
    );
    let o = run(dir.path(), &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("every part was planned exactly once"));
    let o = run(dir.path(), &["report", "sharded", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let one = report(&dir.path().join("one/report.json"));
    assert_eq!(v["summary"]["parts"], 16);
    assert_eq!(
        v["summary"]["kinds"],
        serde_json::to_value(&one.summary.kinds).unwrap()
    );
    // A missing shard is found.
    std::fs::remove_file(dir.path().join("sharded/report.1-of-3.json")).unwrap();
    let o = run(dir.path(), &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(1));
    let out = text(&o.stdout);
    assert!(out.contains("missing shard report(s) 1 of 3"), "{out}");
    // The Slurm variables choose the shard when --shard is not given.
    let o = Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .current_dir(dir.path())
        .args([
            "batch",
            "catalog",
            "-o",
            "sharded",
            "--evidence",
            "2",
            "--json",
        ])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = run(dir.path(), &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    // A report of another catalog does not merge.
    let other = dir.path().join("other");
    write_synthetic_catalog(&other, 3, 99, 8..=10).unwrap();
    let o = batch(
        dir.path(),
        &[
            "other",
            "-o",
            "sharded",
            "--evidence",
            "2",
            "--json",
            "--shard",
            "0/3",
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    let o = run(dir.path(), &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stdout).contains("not shards of one run"));
}

/// `pushplan batch catalog -o OUT --evidence 2 --json` in a Slurm array task whose
/// variables are `vars` (`(name suffix, value)`; the others unset).
fn slurm_task(dir: &Path, out: &str, vars: &[(&str, &str)]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_pushplan"));
    c.current_dir(dir)
        .args(["batch", "catalog", "-o", out, "--evidence", "2", "--json"]);
    for n in ["ID", "COUNT", "MIN", "MAX", "STEP"] {
        c.env_remove(format!("SLURM_ARRAY_TASK_{n}"));
    }
    for (n, v) in vars {
        c.env(format!("SLURM_ARRAY_TASK_{n}"), v);
    }
    c.output().unwrap()
}

/// `sbatch --array=0-12:4` runs tasks 0, 4, 8 and 12 of a 4-task array: they are shards
/// 0 to 3 of 4 (task 4 used to be refused as "4/2: need 0 <= I < N"), which merge into the
/// one-machine run; variables that do not describe one array are refused, naming them.
#[test]
fn a_stepped_slurm_array_is_sharded_by_its_place_in_the_array() {
    let dir = tempfile::tempdir().unwrap();
    catalog(dir.path(), 8);
    let o = batch(
        dir.path(),
        &["catalog", "-o", "one", "--evidence", "2", "--json"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for id in ["0", "4", "8", "12"] {
        let vars = [
            ("ID", id),
            ("MIN", "0"),
            ("MAX", "12"),
            ("STEP", "4"),
            ("COUNT", "4"),
        ];
        let o = slurm_task(dir.path(), "stepped", &vars);
        assert_eq!(o.status.code(), Some(0), "task {id}: {}", text(&o.stderr));
        let i = id.parse::<usize>().unwrap() / 4;
        let shard = dir.path().join(format!("stepped/report.{i}-of-4.json"));
        assert!(shard.is_file(), "task {id}");
    }
    assert_eq!(
        outputs(&dir.path().join("one")),
        outputs(&dir.path().join("stepped"))
    );
    let o = run(dir.path(), &["report", "stepped"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("every part was planned exactly once"));
    for (vars, needle) in [
        (
            vec![
                ("ID", "4"),
                ("MIN", "0"),
                ("MAX", "12"),
                ("STEP", "4"),
                ("COUNT", "3"),
            ],
            "SLURM_ARRAY_TASK_COUNT 3",
        ),
        (
            vec![("ID", "6"), ("MIN", "0"), ("STEP", "4"), ("COUNT", "4")],
            "SLURM_ARRAY_TASK_ID 6",
        ),
    ] {
        let o = slurm_task(dir.path(), "bad", &vars);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{vars:?}: {err}");
        assert!(
            err.contains(needle) && err.contains("SLURM_ARRAY_TASK_STEP 4"),
            "{err}"
        );
        assert!(!dir.path().join("bad").exists(), "{vars:?}");
    }
}

#[test]
fn a_killed_run_leaves_no_partial_file_and_a_rerun_finishes_it() {
    let dir = tempfile::tempdir().unwrap();
    write_synthetic_catalog(&dir.path().join("catalog"), 200, 3, 16..=64).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .current_dir(dir.path())
        .args([
            "batch",
            "catalog",
            "-o",
            "out",
            "--evidence",
            "4",
            "--jobs",
            "2",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill it (SIGKILL) once it has written some plans, while it is writing others.
    let out = dir.path().join("out");
    let t0 = std::time::Instant::now();
    while outputs_or_empty(&out) < 20 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = outputs(&out);
    assert!(!partial.is_empty());
    for (name, bytes) in &partial {
        let text = String::from_utf8(bytes.clone()).unwrap();
        ron::from_str::<pushplan::plan::StrategyFile>(&text)
            .unwrap_or_else(|e| panic!("{name} is not a whole strategy file: {e}"));
    }
    let o = batch(
        dir.path(),
        &["catalog", "-o", "out", "--evidence", "4", "--json"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = report(&out.join("report.json"));
    let current: usize = r.summary.kinds.values().map(|k| k.current).sum();
    assert_eq!(current, partial.len());
    // The finished folder is what one uninterrupted run gives.
    let o = batch(dir.path(), &["catalog", "-o", "clean", "--evidence", "4"]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(outputs(&out), outputs(&dir.path().join("clean")));
}

fn outputs_or_empty(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.path().extension().is_some_and(|x| x == "ron"))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn hostile_inputs_each_get_an_error_and_the_batch_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let corpus = dir.path().join("in");
    std::fs::create_dir(&corpus).unwrap();
    let hostile = root().join("tests/parts/hostile");
    let mut names = Vec::new();
    for e in std::fs::read_dir(&hostile).unwrap() {
        let p = e.unwrap().path();
        names.push(p.file_name().unwrap().to_string_lossy().into_owned());
        std::fs::copy(&p, corpus.join(p.file_name().unwrap())).unwrap();
    }
    // 100,000 vertices (an ellipse), written here rather than committed.
    let n = 100_000;
    let v: Vec<String> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            format!("({:.9}, {:.9})", 50.0 * t.cos(), 30.0 * t.sin())
        })
        .collect();
    std::fs::write(
        corpus.join("many-vertices.ron"),
        format!(
            "Part(name: \"many-vertices\", units: \"mm\", vertices: [{}])",
            v.join(", ")
        ),
    )
    .unwrap();
    std::fs::copy(
        root().join("parts/rectangle.ron"),
        corpus.join("rectangle.ron"),
    )
    .unwrap();
    let before: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let o = batch(
        dir.path(),
        &["in", "-o", "out", "--json", "--evidence", "2"],
    );
    let stderr = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let r = report(&dir.path().join("out/report.json"));
    assert_eq!(r.parts.len(), names.len() + 2);
    for name in &names {
        let rec = r
            .parts
            .iter()
            .find(|p| p.source.ends_with(name.as_str()))
            .unwrap_or_else(|| panic!("{name} not in the report"));
        assert!(rec.failed(), "{name} did not fail: {rec:?}");
        for p in &rec.plans {
            let m = p.message.as_deref().unwrap_or("");
            // The message names the file (or its name) and what is wrong.
            assert!(m.contains(name.as_str()), "{name}: {m}");
        }
    }
    // Names with `..` and `/` are refused, not followed.
    let rec = r
        .parts
        .iter()
        .find(|p| p.source.ends_with("name-dotdot.ron"))
        .unwrap();
    assert!(rec.plans[0]
        .message
        .as_deref()
        .unwrap()
        .contains("field `name`"));
    // The good part is planned, the large one handled (planned or "no plan"), and nothing
    // was written outside OUTDIR.
    let good = r
        .parts
        .iter()
        .find(|p| p.source.ends_with("rectangle.ron"))
        .unwrap();
    assert!(!good.failed());
    let big = r
        .parts
        .iter()
        .find(|p| p.source.ends_with("many-vertices.ron"))
        .unwrap();
    assert!(!big.failed(), "{big:?}");
    let mut after: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    after.retain(|p| !p.ends_with("out"));
    let mut before = before;
    before.sort();
    after.sort();
    assert_eq!(before, after);
    assert!(!Path::new("/tmp/escape.push.ron").exists());
    for f in std::fs::read_dir(dir.path().join("out")).unwrap() {
        let n = f.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            n == "report.json" || n.starts_with("rectangle.") || n.starts_with("many-vertices."),
            "unexpected output {n}"
        );
    }
}

#[test]
fn usage_errors_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.txt"), "").unwrap();
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    for args in [
        vec!["missing", "-o", "out"],
        vec!["notes.txt", "-o", "out"],
        vec!["empty", "-o", "out"],
        vec!["empty", "-o", "out", "--shard", "3/3"],
        vec!["empty", "-o", "out", "--kinds", "wiggle"],
        vec!["empty"],
    ] {
        let o = batch(dir.path(), &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(!text(&o.stderr).is_empty());
    }
    let o = run(dir.path(), &["report", "empty"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("no batch report"));
}
