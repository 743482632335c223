//! The library's main use, end to end: load a part file, plan a squeeze (or push) sequence
//! with its simulated evidence, write the strategy file, read it back and verify it.
//!
//! ```text
//! cargo run --release --example plan_part -- parts/rectangle.ron [push|squeeze|push-grasp] [OUT.ron]
//! ```
//!
//! `OUT.ron` defaults to a file in a temporary folder. The job ([`PlanJob`]) is the one
//! `pushplan plan` and `pushplan strategies` run, and [`check_plan_file`] the check of
//! `pushplan verify`; the command line adds its flags and messages.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pushplan::evidence::DEFAULT_RUNS;
use pushplan::io::load_part;
use pushplan::job::plans::{check_plan_file, PlanJob, PlanStrategyError};
use pushplan::{PlanError, PlanKind, PlanOptions, Tolerances};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: plan_part PART.ron [push|squeeze|push-grasp] [OUT.ron]";
    let Some(path) = args.first() else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let name = args.get(1).map(String::as_str).unwrap_or("squeeze");
    let Some(kind) = PlanKind::ALL.into_iter().find(|k| k.name() == name) else {
        eprintln!("unknown kind {name:?}; {usage}");
        return ExitCode::from(2);
    };
    match run(Path::new(path), kind, args.get(2).map(PathBuf::from)) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(
    path: &Path,
    kind: PlanKind,
    out: Option<PathBuf>,
) -> Result<ExitCode, Box<dyn std::error::Error>> {
    // 1. Load and validate the part (every problem of the file at once, if any).
    let part = load_part(path)?;
    // 2. Plan: the kind's model, the search cross-checked with Goldberg's algorithm, an
    //    exact replay over every initial orientation, the file rounded as written, and the
    //    quasi-static simulator playing the stated plan with random supports.
    let job = PlanJob::new(kind, PlanOptions::default(), DEFAULT_RUNS);
    let planned = match job.plan(&part) {
        Ok(p) => p,
        Err(PlanStrategyError::Plan(PlanError::Unorientable { reason })) => {
            println!("no {kind} plan exists for {}: {reason}", part.name());
            return Ok(ExitCode::from(1));
        }
        Err(e) => return Err(e.into()),
    };
    let ev = planned
        .file
        .evidence
        .as_ref()
        .expect("evidence was asked for");
    println!(
        "{}: {} steps; evidence: {} runs, {} failures, largest simulated/guaranteed travel {}",
        part.name(),
        planned.file.steps.len(),
        ev.runs,
        ev.failures,
        ev.max_ratio
    );
    // 3. The file, written atomically.
    let dir = tempfile::tempdir()?;
    let target = out.unwrap_or_else(|| {
        dir.path()
            .join(format!("{}.{}.ron", part.name(), kind.name()))
    });
    let text = job.render(&planned, "written by examples/plan_part.rs")?;
    pushplan::fsutil::write_atomically(&target, text.as_bytes())?;
    // 4. Read it back and verify every field it states, evidence included, against the part.
    let check = check_plan_file(
        &target,
        Some(path),
        &Default::default(),
        &Tolerances::default(),
    )?;
    let verified = check.is_verified();
    println!(
        "{}: {}",
        target.display(),
        if verified { "VERIFIED" } else { "NOT VERIFIED" }
    );
    Ok(if verified {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
