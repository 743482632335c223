//! `strategies/` must be what `pushplan strategies` writes from `parts/` (golden files):
//! this runs the real binary with `--check` (once, shared with `cli_hygiene.rs`:
//! [`crate::cli_support::committed_check`]). Regenerate with
//! `cargo run --release -- strategies`.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn committed_strategies_are_up_to_date_and_verify() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let parts = root.join("parts");
    let out_dir = root.join("strategies");
    let out = crate::cli_support::committed_check();
    assert_eq!(
        out.status.code(),
        Some(0),
        "stale strategies (regenerate with `cargo run --release -- strategies`):\n{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    // Every part has both files, and each replays (default part path).
    for e in std::fs::read_dir(&parts).unwrap() {
        let stem = e
            .unwrap()
            .path()
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        for kind in ["push", "squeeze"] {
            let f = out_dir.join(format!("{stem}.{kind}.ron"));
            if !f.exists() {
                // No file: the planner must refuse the part, with its reason.
                let part = parts.join(format!("{stem}.ron"));
                let p = run(&["plan", kind, part.to_str().unwrap()]);
                assert_eq!(
                    p.status.code(),
                    Some(1),
                    "{}: {}",
                    f.display(),
                    text(&p.stderr)
                );
                assert!(
                    text(&p.stderr).contains("plan exists"),
                    "{}",
                    text(&p.stderr)
                );
                continue;
            }
            let v = run(&["verify", f.to_str().unwrap()]);
            assert_eq!(
                v.status.code(),
                Some(0),
                "{}: {}",
                f.display(),
                text(&v.stdout)
            );
        }
    }
}

#[test]
fn check_lists_stale_missing_and_orphaned_files_and_writing_fixes_them() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let t = tempfile::tempdir().unwrap();
    let parts = t.path().join("parts");
    let out = t.path().join("strategies");
    std::fs::create_dir_all(&parts).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    for p in ["rectangle.ron", "square.ron"] {
        std::fs::copy(root.join("parts").join(p), parts.join(p)).unwrap();
    }
    std::fs::write(
        parts.join("broken.ron"),
        "Part(name: \"broken\", units: \"mm\", vertices: [(0.0, 0.0)], center_of_mass: None)",
    )
    .unwrap();
    let args = |check: bool| {
        let mut a = vec![
            "strategies".to_string(),
            "--parts".into(),
            parts.display().to_string(),
            "--out".into(),
            out.display().to_string(),
        ];
        if check {
            a.push("--check".into());
        }
        a
    };
    let runv = |a: Vec<String>| run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    // The broken part is reported (exit 2) and does not stop the others.
    let w = runv(args(false));
    assert_eq!(w.status.code(), Some(2));
    assert!(
        text(&w.stderr).contains("broken.ron"),
        "{}",
        text(&w.stderr)
    );
    for f in [
        "rectangle.push.ron",
        "rectangle.squeeze.ron",
        "square.push.ron",
        "square.squeeze.ron",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    std::fs::remove_file(parts.join("broken.ron")).unwrap();
    let c = runv(args(true));
    assert_eq!(c.status.code(), Some(0), "{}", text(&c.stdout));
    // Make one stale, one missing, one orphaned.
    let f = out.join("rectangle.squeeze.ron");
    let s = std::fs::read_to_string(&f).unwrap().replace("45.0", "44.0");
    std::fs::write(&f, s).unwrap();
    std::fs::remove_file(out.join("square.push.ron")).unwrap();
    std::fs::write(out.join("ghost.push.ron"), "()").unwrap();
    let before = std::fs::read_to_string(&f).unwrap();
    let c = runv(args(true));
    assert_eq!(c.status.code(), Some(1));
    let listing = text(&c.stdout);
    assert!(
        listing.contains("stale") && listing.contains("rectangle.squeeze.ron"),
        "{listing}"
    );
    assert!(
        listing.contains("missing") && listing.contains("square.push.ron"),
        "{listing}"
    );
    assert!(listing.contains("ghost.push.ron"), "{listing}");
    assert_eq!(
        std::fs::read_to_string(&f).unwrap(),
        before,
        "--check wrote"
    );
    assert!(!out.join("square.push.ron").exists());
    let w = runv(args(false));
    assert_eq!(w.status.code(), Some(0), "{}", text(&w.stderr));
    std::fs::remove_file(out.join("ghost.push.ron")).unwrap();
    let c = runv(args(true));
    assert_eq!(c.status.code(), Some(0), "{}", text(&c.stdout));
}
