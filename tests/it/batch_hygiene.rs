//! `pushplan batch` and what it leaves in OUTDIR, through the real binary: the temporary
//! files of killed runs are removed by the next run, and only those (never a live run's,
//! never a user's file that looks like one); every run, shard or not, writes its report,
//! with the mode of the plans; `--json` chooses stdout only.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use pushplan::batch::BatchReport;
use pushplan::temporary::{create_in, host_name, Temporary};

use crate::cli_support::{root, run, text};
use crate::synthetic::write_synthetic_catalog;

/// `pushplan batch ARGS` in `dir`, in the background, its output discarded.
fn spawn_batch(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .current_dir(dir)
        .arg("batch")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// The names in `dir` that contain `.PID@` (the temporary files of process `pid`).
fn files_of(dir: &Path, pid: u32) -> Vec<String> {
    let tag = format!(".{pid}@");
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(&tag))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Waits (at most 60 s) until process `pid` has its records file in `dir`, and returns it.
fn records_of(dir: &Path, child: &mut Child) -> PathBuf {
    let prefix = format!(".pushplan-records.{}@", child.id());
    let t0 = Instant::now();
    loop {
        if let Some(n) = files_of(dir, child.id())
            .into_iter()
            .find(|n| n.starts_with(&prefix))
        {
            return dir.join(n);
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before it wrote its records"
        );
        assert!(t0.elapsed() < Duration::from_secs(60), "no records file");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Whether this process ignores SIGINT (and so the runs it starts do): bit 1 of `SigIgn`
/// in `/proc/self/status`; `false` where that cannot be read.
fn sigint_ignored() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("SigIgn:"))
                .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        })
        .is_some_and(|mask| mask & (1 << 1) != 0)
}

/// Copies parts of `parts/` into `dir/NAME`.
fn small_catalog(dir: &Path, name: &str, parts: &[&str]) -> PathBuf {
    let to = dir.join(name);
    std::fs::create_dir_all(&to).unwrap();
    for p in parts {
        let f = format!("{p}.ron");
        std::fs::copy(root().join("parts").join(&f), to.join(&f)).unwrap();
    }
    to
}

/// Two runs killed while planning (one by SIGKILL, one by SIGINT as Ctrl-C sends it)
/// leave their records files (and a killed write its `.tmp`); a run that is still alive
/// (another shard in the same OUTDIR) holds its own, and this test holds a live output
/// temporary; the user keeps files that look like temporary files. A rerun removes
/// exactly the killed runs' files, and once the live run is killed too, the next rerun
/// removes its files as well.
#[cfg(unix)]
#[test]
fn a_rerun_removes_what_killed_runs_left_and_nothing_else() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Planning this takes minutes on one thread: every run below is alive until killed.
    write_synthetic_catalog(&d.join("slow"), 200, 3, 16..=64).unwrap();
    small_catalog(d, "small", &["square", "l-bracket", "equilateral-triangle"]);
    let out = d.join("out");
    let slow = ["slow", "-o", "out", "--evidence", "4", "--jobs", "1"];

    // Alive throughout: another shard planning into the same folder (started first: every
    // run removes the dead runs' files when it starts).
    let mut live = spawn_batch(
        d,
        &[
            "slow",
            "-o",
            "out",
            "--evidence",
            "4",
            "--jobs",
            "1",
            "--shard",
            "1/2",
        ],
    );
    let live_records = records_of(&out, &mut live);
    // Two more, alive at once (the second started while the first was planning: it left
    // the first's records alone), then killed.
    let mut killed = spawn_batch(d, &slow);
    let killed_records = records_of(&out, &mut killed);
    let mut interrupted = spawn_batch(d, &slow);
    let interrupted_records = records_of(&out, &mut interrupted);
    assert!(killed_records.is_file());
    killed.kill().unwrap(); // SIGKILL
    killed.wait().unwrap();
    // A background job of a non-interactive shell ignores SIGINT, and so do its children
    // (this test's runs among them): there, Ctrl-C's signal cannot stop the run, and
    // SIGTERM stands in for it.
    let signal = if sigint_ignored() { "TERM" } else { "INT" };
    let st = Command::new("kill")
        .args(["-s", signal, &interrupted.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let status = interrupted.wait().unwrap();
    assert!(!status.success(), "SIG{signal} ended the run: {status:?}");
    assert!(killed_records.is_file() && interrupted_records.is_file());
    // A write that a kill cut short leaves `.pushplan.PID@HOST.XXXXXX.tmp`: one such file
    // of the SIGKILLed run (its pid and host, no process holding it).
    let name = killed_records.file_name().unwrap().to_str().unwrap();
    let cut = out.join(format!(
        "{}.tmp",
        name.replacen(".pushplan-records.", ".pushplan.", 1)
    ));
    std::fs::write(&cut, "StrategyFile(part: \"half").unwrap();
    let dead: Vec<(u32, Vec<String>)> = [killed.id(), interrupted.id()]
        .into_iter()
        .map(|pid| (pid, files_of(&out, pid)))
        .collect();

    // And a live temporary of this process.
    let held = create_in(&out, Temporary::Output).unwrap();

    // The user's files that look like temporary files, and some that have their very form
    // but are not regular files.
    let host = host_name();
    let pid = killed.id();
    let mut users: Vec<PathBuf> = [
        ".pushplan-records",
        ".pushplan-records.notes",
        ".pushplan-recordsAbC123",
        ".pushplanAbC123.tmp",
        "draft.tmp",
        "x.push.ron.tmp",
    ]
    .iter()
    .map(|n| out.join(n))
    .collect();
    users.push(out.join(format!(".pushplan.{pid}@{host}.abcdef.tmp.bak")));
    users.push(out.join(format!(".pushplan.{pid}@{host}.abcdefg.tmp")));
    users.push(out.join(format!(".pushplan-records.{pid}@{host}.abcdef.json")));
    for (i, u) in users.iter().enumerate() {
        std::fs::write(u, format!("user file {i}")).unwrap();
    }
    let target = d.join("target.txt");
    std::fs::write(&target, "the link's target").unwrap();
    let link = out.join(format!(".pushplan.{pid}@{host}.LiNk00.tmp"));
    symlink(&target, &link).unwrap();
    let folder = out.join(format!(".pushplan-records.{pid}@{host}.Dir000"));
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("inside"), "kept").unwrap();

    // The rerun (of a small catalog: what it plans does not matter here).
    let o = run(
        d,
        &[
            "batch",
            "small",
            "-o",
            "out",
            "--evidence",
            "2",
            "--jobs",
            "1",
        ],
    );
    let stderr = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    let removed: usize = dead.iter().map(|(_, f)| f.len()).sum();
    assert!(removed >= 3, "{dead:?}");
    assert!(
        stderr.contains(&format!(
            "note: removed {removed} temporary file(s) left in out by runs that died"
        )),
        "{stderr}"
    );
    for (pid, files) in &dead {
        for f in files {
            assert!(!out.join(f).exists(), "{pid}: {f} was not removed");
        }
    }
    assert!(
        live.try_wait().unwrap().is_none(),
        "the live run ended before the rerun did: the test checks nothing"
    );
    assert!(live_records.is_file(), "a live run's records were removed");
    assert!(held.path().is_file(), "a live temporary was removed");
    for (i, u) in users.iter().enumerate() {
        assert_eq!(
            std::fs::read_to_string(u).unwrap(),
            format!("user file {i}"),
            "{}",
            u.display()
        );
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "the link's target"
    );
    assert_eq!(
        std::fs::read_to_string(folder.join("inside")).unwrap(),
        "kept"
    );

    // Dead now: the next rerun removes the run's files, and this process's temporary
    // once it is dropped (its lock goes with it: no process holds it).
    live.kill().unwrap();
    live.wait().unwrap();
    let held_path = held.path().to_path_buf();
    let kept = held.keep().unwrap().0; // the file stays, closed below
    drop(kept);
    assert!(held_path.is_file());
    let o = run(
        d,
        &[
            "batch",
            "small",
            "-o",
            "out",
            "--evidence",
            "2",
            "--jobs",
            "1",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(files_of(&out, live.id()).is_empty());
    assert!(!held_path.exists());
    assert!(text(&o.stderr).contains("note: removed"));
    // Nothing was left this time: no note.
    let o = run(
        d,
        &[
            "batch",
            "small",
            "-o",
            "out",
            "--evidence",
            "2",
            "--jobs",
            "1",
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    assert!(
        !text(&o.stderr).contains("note: removed"),
        "{}",
        text(&o.stderr)
    );
    for u in &users {
        assert!(u.is_file(), "{}", u.display());
    }
}

fn report(path: &Path) -> BatchReport {
    serde_json::from_slice(&std::fs::read(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `pushplan batch ARGS` in `dir` under the umask 022 (through `sh`).
fn batch_umask_022(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg("umask 022 && exec \"$0\" batch \"$@\"")
        .arg(env!("CARGO_BIN_EXE_pushplan"))
        .args(args)
        .output()
        .unwrap()
}

/// The mode bits (`0o777`) of every file in `dir`, by name.
#[cfg(unix)]
fn modes(dir: &Path) -> std::collections::BTreeMap<String, u32> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .map(|e| {
            let mode = e.metadata().unwrap().permissions().mode() & 0o777;
            (e.file_name().to_string_lossy().into_owned(), mode)
        })
        .collect()
}

/// Shard runs without `--json` write their reports (`pushplan report` merges them into
/// what a one-machine run gives), with the plans' mode; `--json` changes stdout only.
#[cfg(unix)]
#[test]
fn shards_without_json_write_reports_that_merge() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_catalog(d, "cat", &["square", "l-bracket", "equilateral-triangle"]);
    for i in 0..2 {
        let shard = format!("{i}/2");
        let o = batch_umask_022(
            d,
            &["cat", "-o", "sharded", "--evidence", "2", "--shard", &shard],
        );
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let name = format!("report.{i}-of-2.json");
        let stdout = text(&o.stdout);
        assert!(
            stdout.contains(&format!("report: sharded/{name}")),
            "{stdout}"
        );
        let r = report(&d.join("sharded").join(&name));
        assert_eq!((r.shard.index, r.shard.count, r.catalog_files), (i, 2, 3));
    }
    let o = run(d, &["report", "sharded"]);
    let stdout = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    assert!(
        stdout.contains("2 report(s) of 2 shard(s): 3 parts"),
        "{stdout}"
    );
    assert!(
        stdout.contains("every part was planned exactly once"),
        "{stdout}"
    );
    // Every output, plans and reports, has the mode a plan has: 0644 under the umask 022.
    let m = modes(&d.join("sharded"));
    assert!(m.keys().any(|n| n.ends_with(".push.ron")), "{m:?}");
    assert_eq!(m.keys().filter(|n| n.starts_with("report.")).count(), 2);
    for (name, mode) in &m {
        assert_eq!(*mode, 0o644, "{name}: {mode:o}");
    }
    // One machine, without --json: report.json, and the same counts as the shards merged.
    let o = batch_umask_022(d, &["cat", "-o", "one", "--evidence", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let one = report(&d.join("one/report.json"));
    assert_eq!(modes(&d.join("one")).values().max(), Some(&0o644));
    assert_eq!(modes(&d.join("one")).values().min(), Some(&0o644));
    let o = run(d, &["report", "sharded", "--json"]);
    let merged: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        merged["summary"]["kinds"],
        serde_json::to_value(&one.summary.kinds).unwrap()
    );
    // --json: the outcome on stdout, the report written as without it.
    std::fs::remove_file(d.join("sharded/report.0-of-2.json")).unwrap();
    let o = batch_umask_022(
        d,
        &[
            "cat",
            "-o",
            "sharded",
            "--evidence",
            "2",
            "--shard",
            "0/2",
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(&o.stdout)));
    assert_eq!(v["report"], "sharded/report.0-of-2.json");
    assert_eq!(v["ok"], true);
    assert_eq!(
        (v["shard"]["index"].as_u64(), v["shard"]["count"].as_u64()),
        (Some(0), Some(2))
    );
    let r = report(&d.join("sharded/report.0-of-2.json"));
    assert_eq!(v["summary"]["parts"].as_u64(), Some(r.parts.len() as u64));
    let written: usize = r.summary.kinds.values().map(|k| k.written).sum();
    assert_eq!(written, 0, "the rerun found every plan current");
    let o = run(d, &["report", "sharded"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
}
