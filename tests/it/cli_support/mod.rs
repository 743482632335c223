//! The CLI tests' shared harness: run the real `pushplan` binary, find example parts, read
//! its output.

use std::path::Path;
use std::process::{Command, Output};

/// The `pushplan` binary built for this test run, in directory `dir`.
pub fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pushplan"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run pushplan")
}

/// The repository root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The path of `parts/<name>`, as a string argument.
pub fn part_file(name: &str) -> String {
    root().join("parts").join(name).display().to_string()
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `pushplan strategies --check --json` over the committed `parts/` and `strategies/`, run
/// once per test binary and shared by the tests that read it (it re-plans and re-designs
/// the whole catalog: minutes).
pub fn committed_check() -> &'static Output {
    static CHECK: std::sync::OnceLock<Output> = std::sync::OnceLock::new();
    CHECK.get_or_init(|| {
        let parts = root().join("parts");
        let out = root().join("strategies");
        run(
            root(),
            &[
                "strategies",
                "--parts",
                parts.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--check",
                "--json",
            ],
        )
    })
}
