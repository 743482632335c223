//! The library's main use, end to end: load a part file, plan a squeeze (or push) sequence,
//! gather simulated evidence, write the strategy file, read it back and verify it.
//!
//! ```text
//! cargo run --release --example plan_part -- parts/rectangle.ron [push|squeeze|push-grasp] [OUT.ron]
//! ```
//!
//! `OUT.ron` defaults to a file in a temporary folder. This is what `pushplan plan` does,
//! less its flags and messages.

use std::process::ExitCode;

use pushplan::evidence;
use pushplan::io::load_part;
use pushplan::plan::PlanKind;
use pushplan::planners::{part::plan_part, PlanOptions};
use pushplan::strategy::{read, round_for_file, write};
use pushplan::verify::verify_strategy;
use pushplan::{PlanError, Tolerances};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: plan_part PART.ron [push|squeeze|push-grasp] [OUT.ron]";
    let Some(path) = args.first() else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let kind = match args.get(1).map(String::as_str).unwrap_or("squeeze") {
        "push" => PlanKind::Push,
        "squeeze" => PlanKind::Squeeze,
        "push-grasp" => PlanKind::PushGrasp,
        other => {
            eprintln!("unknown kind {other:?}; {usage}");
            return ExitCode::from(2);
        }
    };
    match run(path, kind, args.get(2)) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(
    path: &str,
    kind: PlanKind,
    out: Option<&String>,
) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let tol = Tolerances::default();
    // 1. Load and validate the part (every problem of the file at once, if any).
    let part = load_part(path)?;
    // 2. Plan: the kind's model, the search cross-checked with Goldberg's algorithm, and an
    //    exact replay over every initial orientation.
    let planned = match plan_part(&part, kind, &PlanOptions::default()) {
        Ok(p) => p,
        Err(PlanError::Unorientable { reason }) => {
            println!("no {kind} plan exists for {}: {reason}", part.name());
            return Ok(ExitCode::from(1));
        }
        Err(e) => return Err(e.into()),
    };
    println!(
        "{}: {} steps, verified by replay: {}",
        part.name(),
        planned.plan.steps.len(),
        planned.report.is_verified()
    );
    // 3. Evidence: the quasi-static simulator plays the plan with random supports and checks
    //    every stated distance.
    let seed = evidence::default_seed(&part, kind);
    let ev = evidence::compute(&part, &planned.plan, evidence::DEFAULT_RUNS, seed, &tol);
    println!(
        "evidence: {} runs, {} failures, largest simulated/guaranteed travel {}",
        ev.runs, ev.failures, ev.max_ratio
    );
    // 4. The file: rounded as written, with its evidence; written atomically.
    let mut file = round_for_file(planned.strategy_file(&part));
    file.evidence = Some(ev);
    let dir = tempfile::tempdir()?;
    let target = match out {
        Some(p) => std::path::PathBuf::from(p),
        None => dir
            .path()
            .join(format!("{}.{}.ron", part.name(), kind.name())),
    };
    write(&target, &file, "written by examples/plan_part.rs")?;
    // 5. Read it back and verify every field it states against the part.
    let check = verify_strategy(&read(&target)?, &part, &tol)?;
    println!(
        "{}: {}",
        target.display(),
        if check.is_verified() {
            "VERIFIED"
        } else {
            "NOT VERIFIED"
        }
    );
    Ok(if check.is_verified() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
