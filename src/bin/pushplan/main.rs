//! The `pushplan` command line: parses flags and calls the library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod align;
mod batch;
mod fences;
mod flags;
mod grasp;
mod locus;
mod output;
mod part;
mod plan;
mod report;
mod strategies;
mod verify;

/// Plans sensorless orienting strategies for flat parts, with guaranteed push distances.
#[derive(Debug, Parser)]
#[command(name = "pushplan", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The largest input file read (part, DXF, strategy, design or report), in bytes;
    /// larger files, and anything but a regular file (a FIFO, a device), are refused.
    #[arg(long, global = true, value_name = "BYTES", default_value_t = pushplan::fsutil::DEFAULT_INPUT_LIMIT)]
    max_input_size: u64,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The stable orientation against a fence and the guaranteed fence advance to reach it.
    Align(align::AlignArgs),
    /// Whether a closing gripper aligns a part before the other jaw touches: guaranteed
    /// ranges, critical closure, the hinge grasp's critical convergence angle.
    Grasp(grasp::GraspArgs),
    /// The COR locus of a pushed disk: extremes, boundary, sampled CORs, SVG.
    Locus(locus::LocusArgs),
    /// Load and validate a part; show its hull, CM, disk, stable edges, symmetry, and push
    /// and squeeze functions.
    Part(part::PartArgs),
    /// Plan pushes, squeezes, push-grasps or conveyor fences that orient a part; verify,
    /// then write the strategy file.
    Plan(plan::PlanCommand),
    /// Replay a strategy file or check a fence design exactly over every initial
    /// orientation.
    Verify(verify::VerifyArgs),
    /// Write (or --check) the strategy files of every part in a folder.
    Strategies(strategies::StrategiesArgs),
    /// Plan a catalog of part files and folders in parallel, with a report; shardable.
    Batch(batch::BatchArgs),
    /// Merge the batch reports of an output folder and check every part was planned once.
    Report(report::ReportArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    pushplan::fsutil::set_input_limit(cli.max_input_size);
    let result = match cli.command {
        Command::Align(args) => align::run(args),
        Command::Grasp(args) => grasp::run(&args),
        Command::Locus(args) => locus::run(args),
        Command::Part(args) => part::run(&args),
        Command::Plan(args) => args.kind.run(),
        Command::Verify(args) => verify::run(&args),
        Command::Strategies(args) => strategies::run(&args),
        Command::Batch(args) => batch::run(&args),
        Command::Report(args) => report::run(&args),
    };
    finish(result)
}

/// The exit code of a command's result, printing its error.
fn finish(result: anyhow::Result<ExitCode>) -> ExitCode {
    match result {
        Ok(code) => code,
        Err(e) => {
            output::warn_line(format_args!("error: {}", error_text(&e)));
            ExitCode::from(2)
        }
    }
}

/// `e` and its causes joined by `: ` (as `{:#}` does), leaving out a cause whose text the
/// message before it already ends with (a library error that prints its source and also
/// returns it from `source()`).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.ends_with(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
