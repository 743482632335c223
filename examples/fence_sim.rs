//! Runs the belt simulation of a fence design file and prints its evidence (JSON), with the
//! failures by kind:
//!
//! ```text
//! cargo run --release --example fence_sim -- PART.ron DESIGN.fences.ron [PASSES] [SEED] [DIVISOR]
//! ```
//!
//! `PASSES` defaults to 10,000 and `SEED` to the design's recorded seed. `DIVISOR` divides
//! every step size of the simulation (default one; two is the convergence check of the
//! module docs of `pushplan::fences::sim`). Unlike `pushplan plan fences`, which refuses a
//! design whose simulation fails, this reports the failures of an existing design.

use std::process::ExitCode;

use pushplan::fences::sim::{simulate_design_with, SimSteps};
use pushplan::Tolerances;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: fence_sim PART.ron DESIGN.fences.ron [PASSES] [SEED] [DIVISOR]";
    let run = || -> Result<String, String> {
        let (Some(part), Some(file)) = (args.first(), args.get(1)) else {
            return Err(usage.into());
        };
        let num = |i: usize| -> Result<Option<u64>, String> {
            args.get(i)
                .map(|s| {
                    s.parse::<u64>().map_err(|_| {
                        format!("argument {}: {s:?} is not a whole number; {usage}", i + 1)
                    })
                })
                .transpose()
        };
        let tol = Tolerances::default();
        let part = pushplan::io::load_part_with(part, &tol).map_err(|e| e.to_string())?;
        let design = pushplan::fences::file::read(file).map_err(|e| e.to_string())?;
        let passes = num(2)?.unwrap_or(10_000) as usize;
        let seed = num(3)?.unwrap_or(design.verification.simulation.seed);
        let div = num(4)?.unwrap_or(1).max(1) as f64;
        let d = SimSteps::default();
        let steps = SimSteps {
            align: d.align / div,
            exit: d.exit / div,
            slide: d.slide / div,
            ..d
        };
        let ev = simulate_design_with(&part, &design, seed, passes, &tol, &steps)
            .map_err(|e| e.to_string())?;
        serde_json::to_string_pretty(&ev).map_err(|e| e.to_string())
    };
    match run() {
        Ok(s) => {
            println!("{s}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
