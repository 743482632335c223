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
