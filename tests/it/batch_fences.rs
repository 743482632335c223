//! `pushplan batch --kinds fences --belt-width W` through the real binary: the designs it
//! writes are those of `pushplan plan fences` on the same belt and pass `pushplan verify`,
//! refused parts are in the report with the designer's reason, reruns skip current designs
//! and redo them when the belt changes, shards merge, and the flags' usage errors exit 2.
//!
//! The expected outcome of every part is not written here: it is what the standalone
//! command `pushplan plan fences` gives for that part and belt (exit 0 and a design, or
//! exit 1 and a reason), so these tests hold whatever the designer decides, and fail when
//! batch differs from it.

use std::collections::BTreeMap;
use std::path::Path;

use pushplan::batch::{BatchReport, PlanRecord, PlanState};
use pushplan::fences::FenceDesign;

use crate::cli_support::{root, run, text};

/// Few simulated passes: the designs stay verified (the designer and `verify` rerun the
/// simulation) and the tests fast.
const PASSES: &str = "40";

/// The parts of `parts/` these tests run: those the designer decides in well under a
/// second on both belts (the others take up to minutes each, and every test designs each
/// part several times; `strategies.rs` and `cli_fences.rs` cover them). On a 400 belt the
/// square has a design and the rest are refused; on a 700 belt the triangle and the gear
/// have one too, so going back to 400 removes files.
const PARTS: [&str; 6] = [
    "blob-1000",
    "equilateral-triangle",
    "gear-24",
    "l-bracket",
    "square",
    "t-part",
];

/// A copy of [`PARTS`] in `dir/parts` (so that `pushplan verify dir/OUT/NAME.fences.ron`
/// finds `dir/parts/NAME.ron`, as it does for `strategies/`).
fn parts_copy(dir: &Path) -> Vec<String> {
    let parts = dir.join("parts");
    std::fs::create_dir(&parts).unwrap();
    let mut names = Vec::new();
    for name in PARTS {
        let file = format!("{name}.ron");
        std::fs::copy(root().join("parts").join(&file), parts.join(&file)).unwrap();
        names.push(name.to_string());
    }
    names.sort();
    names
}

/// What `pushplan plan fences` says of each part on a belt `width` wide: its design, or
/// the reason it gives for refusing.
fn expected(
    dir: &Path,
    names: &[String],
    width: &str,
) -> BTreeMap<String, Result<FenceDesign, String>> {
    let mut out = BTreeMap::new();
    for name in names {
        let file = format!("expected-{name}-{width}.fences.ron");
        let o = run(
            dir,
            &[
                "plan",
                "fences",
                &format!("parts/{name}.ron"),
                "--belt-width",
                width,
                "--sim-passes",
                PASSES,
                "-o",
                &file,
            ],
        );
        let got = match o.status.code() {
            Some(0) => Ok(pushplan::fences::file::read(dir.join(&file)).unwrap()),
            Some(1) => Err(text(&o.stderr)),
            c => panic!("plan fences {name}: exit {c:?}: {}", text(&o.stderr)),
        };
        out.insert(name.clone(), got);
    }
    out
}

fn batch(dir: &Path, args: &[&str]) -> std::process::Output {
    let mut a = vec!["batch"];
    a.extend_from_slice(args);
    run(dir, &a)
}

fn fences_batch(dir: &Path, out: &str, width: &str, extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "parts",
        "-o",
        out,
        "--kinds",
        "fences",
        "--belt-width",
        width,
        "--fence-sim-passes",
        PASSES,
    ];
    a.extend_from_slice(extra);
    batch(dir, &a)
}

fn report(path: &Path) -> BatchReport {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Each part's fence record.
fn fence_records(r: &BatchReport) -> BTreeMap<String, PlanRecord> {
    r.parts
        .iter()
        .map(|p| {
            let recs: Vec<&PlanRecord> = p.plans.iter().filter(|x| x.kind == "fences").collect();
            assert_eq!(recs.len(), 1, "{}: {:?}", p.name, p.plans);
            (p.name.clone(), recs[0].clone())
        })
        .collect()
}

/// The `*.fences.ron` files of a folder with their bytes.
fn fence_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".fences.ron"))
        .map(|p| {
            let n = p.file_name().unwrap().to_string_lossy().into_owned();
            (n, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// Checks a run's output folder against what `plan fences` gives: the designed parts have
/// a file with the same design that `pushplan verify` accepts and a record stating its
/// fences, belt length and margin; the refused ones no file, and a record with the reason.
fn check_against(
    dir: &Path,
    out: &str,
    want: &BTreeMap<String, Result<FenceDesign, String>>,
    verify: bool,
) {
    let r = report(&dir.join(out).join("report.json"));
    assert_eq!(r.kinds, ["fences"]);
    let recs = fence_records(&r);
    assert_eq!(recs.len(), want.len());
    let files = fence_files(&dir.join(out));
    for (name, w) in want {
        let rec = &recs[name];
        let file = format!("{name}.fences.ron");
        match w {
            Ok(d) => {
                assert!(
                    matches!(rec.state, PlanState::Written | PlanState::Current),
                    "{name}: {rec:?}"
                );
                let path = dir.join(out).join(&file);
                let got = pushplan::fences::file::read(&path).unwrap();
                assert_eq!(&got, d, "{name}: batch and `plan fences` differ");
                let s = rec
                    .design
                    .as_ref()
                    .unwrap_or_else(|| panic!("{name}: {rec:?}"));
                assert_eq!(s.fences, d.fences.len());
                // serde_json reads floats to within an ulp (no `float_roundtrip`).
                let near = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
                assert!(near(s.belt_length, d.belt_length), "{name}: {s:?}");
                match (s.min_margin_deg, d.verification.min_margin_deg) {
                    (Some(x), Some(y)) => assert!(near(x, y), "{name}: {s:?}"),
                    (x, y) => assert_eq!(x, y, "{name}"),
                }
                if verify {
                    let o = run(dir, &["verify", &format!("{out}/{file}")]);
                    assert_eq!(
                        o.status.code(),
                        Some(0),
                        "{name}: {}{}",
                        text(&o.stdout),
                        text(&o.stderr)
                    );
                }
            }
            Err(reason) => {
                assert_eq!(rec.state, PlanState::NoPlan, "{name}: {rec:?}");
                assert!(rec.design.is_none());
                assert!(
                    !files.contains_key(&file),
                    "{name}: a file for a refused part"
                );
                // The designer's reason, as `plan fences` prints it.
                let m = rec.message.as_deref().unwrap();
                let why = reason.trim().rsplit("no fence design: ").next().unwrap();
                assert!(m.contains(why), "{name}: {m:?} lacks {why:?}");
            }
        }
    }
    let designed = want.values().filter(|w| w.is_ok()).count();
    assert_eq!(files.len(), designed);
    let totals = r.summary.fences.as_ref().expect("fence totals");
    assert_eq!(totals.designed(), designed);
    assert_eq!(totals.refused, want.len() - designed);
}

#[test]
fn designs_are_those_of_plan_fences_verify_and_reruns_skip_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let names = parts_copy(d);
    let at400 = expected(d, &names, "400");
    let designed = at400.values().filter(|w| w.is_ok()).count();
    assert!(designed >= 1, "no part has a design on a 400 belt");
    assert!(
        designed < names.len(),
        "every part has a design on a 400 belt"
    );
    let o = fences_batch(d, "out", "400", &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(
        stdout.contains(&format!("fence designs: {designed} designed")),
        "{stdout}"
    );
    check_against(d, "out", &at400, true);
    let first = fence_files(&d.join("out"));

    // A rerun designs nothing and leaves the bytes alone.
    let o = fences_batch(d, "out", "400", &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = report(&d.join("out/report.json"));
    let k = &r.summary.kinds["fences"];
    assert_eq!((k.written, k.current), (0, designed));
    check_against(d, "out", &at400, false);
    assert_eq!(fence_files(&d.join("out")), first);

    // A damaged file is not current: only it is redone.
    let (victim, _) = first.iter().next().unwrap();
    std::fs::write(d.join("out").join(victim), "Fences(").unwrap();
    let o = fences_batch(d, "out", "400", &[]);
    assert_eq!(o.status.code(), Some(0));
    let r = report(&d.join("out/report.json"));
    assert_eq!(r.summary.kinds["fences"].written, 1);
    assert_eq!(fence_files(&d.join("out")), first);

    // Another belt width redoes every design, and a file whose part has no design on the
    // new belt is removed (back to 400 after 700).
    let at700 = expected(d, &names, "700");
    let o = fences_batch(d, "out", "700", &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = report(&d.join("out/report.json"));
    let k = &r.summary.kinds["fences"];
    assert_eq!(k.current, 0);
    assert_eq!(k.written, at700.values().filter(|w| w.is_ok()).count());
    check_against(d, "out", &at700, false);
    let o = fences_batch(d, "out", "400", &[]);
    assert_eq!(o.status.code(), Some(0));
    check_against(d, "out", &at400, false);
    assert_eq!(fence_files(&d.join("out")), first);

    // Another simulation count is another fingerprint: redone as well.
    let o = batch(
        d,
        &[
            "parts",
            "-o",
            "out",
            "--kinds",
            "fences",
            "--belt-width",
            "400",
            "--fence-sim-passes",
            "41",
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    let r = report(&d.join("out/report.json"));
    assert_eq!(r.summary.kinds["fences"].written, designed);
}

#[test]
fn fences_join_the_plan_kinds_without_redoing_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    parts_copy(d);
    let o = batch(
        d,
        &["parts", "-o", "out", "--kinds", "push", "--evidence", "2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let pushes = report(&d.join("out/report.json")).summary.kinds["push"].written;
    assert!(pushes > 0);
    // Adding fences (and a belt) does not change the plan files' fingerprint.
    let o = batch(
        d,
        &[
            "parts",
            "-o",
            "out",
            "--kinds",
            "push,fences",
            "--belt-width",
            "400",
            "--fence-sim-passes",
            PASSES,
            "--evidence",
            "2",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = report(&d.join("out/report.json"));
    assert_eq!(r.kinds, ["push", "fences"]);
    assert_eq!(r.summary.kinds["push"].current, pushes);
    assert_eq!(r.summary.kinds["push"].written, 0);
    assert!(r.summary.kinds["fences"].written > 0);
    // Without --kinds, --belt-width adds fences to every plan kind.
    let o = batch(
        d,
        &[
            "parts",
            "-o",
            "all",
            "--belt-width",
            "400",
            "--fence-sim-passes",
            PASSES,
            "--evidence",
            "2",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = report(&d.join("all/report.json"));
    let mut want: Vec<String> = pushplan::plan::PlanKind::ALL
        .iter()
        .map(|k| k.name().to_string())
        .collect();
    want.push("fences".into());
    assert_eq!(r.kinds, want);
    for p in &r.parts {
        assert_eq!(p.plans.len(), want.len(), "{p:?}");
    }
    // And without --belt-width there are no fences.
    let o = batch(d, &["parts", "-o", "none", "--evidence", "2"]);
    assert_eq!(o.status.code(), Some(0));
    let r = report(&d.join("none/report.json"));
    assert!(!r.kinds.contains(&"fences".to_string()));
    assert!(r.summary.fences.is_none());
    assert!(fence_files(&d.join("none")).is_empty());
}

#[test]
fn a_bad_part_fails_alone_and_its_fence_record_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let names = parts_copy(d);
    std::fs::write(
        d.join("parts/broken.ron"),
        "Part(name: \"broken\", vertices: [",
    )
    .unwrap();
    let o = fences_batch(d, "out", "400", &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("broken.ron"),
        "{}",
        text(&o.stderr)
    );
    let r = report(&d.join("out/report.json"));
    let recs = fence_records(&r);
    let broken = &recs["broken"];
    assert_eq!(broken.state, PlanState::Failed);
    assert_eq!(broken.reason, Some(pushplan::batch::FailureReason::BadPart));
    assert!(broken.message.as_deref().unwrap().contains("broken.ron"));
    // The others are as without it.
    std::fs::remove_file(d.join("parts/broken.ron")).unwrap();
    let want = expected(d, &names, "400");
    let designed = want.values().filter(|w| w.is_ok()).count();
    assert_eq!(fence_files(&d.join("out")).len(), designed);
    assert_eq!(r.summary.kinds["fences"].written, designed);
}

#[test]
fn shards_merge_into_the_one_machine_run_with_their_fences() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    parts_copy(d);
    let o = fences_batch(d, "one", "400", &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = fences_batch(d, "sharded", "400", &["--shard", &shard]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    }
    assert_eq!(fence_files(&d.join("one")), fence_files(&d.join("sharded")));
    let o = run(d, &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    let merged = text(&o.stdout);
    let o = run(d, &["report", "one"]);
    let single = text(&o.stdout);
    // The text reports agree from the table on (the first line names the shards).
    let tail = |s: &str| s.lines().skip(1).map(String::from).collect::<Vec<_>>();
    assert_eq!(tail(&merged), tail(&single));
    assert!(merged.contains("fence designs: "), "{merged}");
    let one = report(&d.join("one/report.json"));
    let refused: Vec<String> = fence_records(&one)
        .into_iter()
        .filter(|(_, r)| r.state == PlanState::NoPlan)
        .map(|(n, _)| n)
        .collect();
    assert!(!refused.is_empty());
    for name in &refused {
        assert!(
            merged.contains(&format!(
                "fences refused: parts/{name}.ron: {name}: no fence design"
            )),
            "{name}: {merged}"
        );
    }
    let o = run(d, &["report", "sharded", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        v["summary"]["fences"],
        serde_json::to_value(one.summary.fences.as_ref().unwrap()).unwrap()
    );
    assert_eq!(v["fence_refusals"].as_array().unwrap().len(), refused.len());
    // Shards of another belt are not shards of this run.
    let o = fences_batch(d, "sharded", "700", &["--shard", "1/3"]);
    assert_eq!(o.status.code(), Some(0));
    let o = run(d, &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stdout).contains("not shards of one run"));
}

#[test]
fn belt_flags_without_fences_and_fences_without_a_belt_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    parts_copy(d);
    for (args, names) in [
        (vec!["--kinds", "fences"], "--belt-width"),
        (vec!["--kinds", "push,fences"], "--belt-width"),
        (vec!["--kinds", "push", "--belt-width", "400"], "--kinds"),
        (vec!["--entry", "0,50"], "--belt-width"),
        (vec!["--fence-sim-passes", "5"], "--belt-width"),
        (vec!["--belt-width", "400", "--entry", "0,500"], "--entry"),
        (
            vec!["--belt-width", "400", "--fence-max-angle", "95"],
            "--fence-max-angle",
        ),
        (
            vec!["--belt-width", "400", "--fence-min-angle", "0"],
            "--fence-min-angle",
        ),
        (vec!["--belt-width=-3"], "--belt-width"),
    ] {
        let mut a = vec!["parts", "-o", "out"];
        a.extend_from_slice(&args);
        let o = batch(d, &a);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err}");
        assert!(!d.join("out").exists(), "{args:?} wrote output");
    }
}
