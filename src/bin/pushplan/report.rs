//! `pushplan report OUTDIR [--json]`: merge the batch reports of an output folder (one per
//! shard) into one summary and check that every part was planned exactly once
//! ([`pushplan::batch::merge_reports`]).
//!
//! Exit status: 0 every part planned exactly once and none failed, 1 some part failed or
//! the shards do not add up (missing, repeated or foreign shards, parts missing or planned
//! twice), 2 no report or an unreadable one.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use pushplan::batch::{merge_reports, BatchSummary, PartRecord};
use pushplan::report::batch::MergedReportJson;

/// Merge the batch reports (report.json, report.I-of-N.json) of an output folder and check
/// that every part was planned exactly once.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The output folder of `pushplan batch`.
    pub dir: PathBuf,
    /// Print the merged report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let m = merge_reports(&args.dir)?;
    let mut out = crate::output::stdout();
    if args.json {
        crate::output::print_json(&mut out, &MergedReportJson::new(&args.dir, &m))
            .context("writing to stdout")?;
    } else {
        writeln!(
            out,
            "{} report(s) of {} shard(s): {} parts of a catalog of {}, {} failed",
            m.files.len(),
            m.shards,
            m.summary.parts,
            m.catalog_files,
            m.summary.failed_parts
        )
        .context("writing to stdout")?;
        print_table(&mut out, &m.summary).context("writing to stdout")?;
        print_fences(&mut out, &m.summary).context("writing to stdout")?;
        for (source, reason) in m.fence_refusals.iter().take(MAX_REFUSALS) {
            writeln!(out, "fences refused: {source}: {reason}").context("writing to stdout")?;
        }
        let refused = m.summary.fences.as_ref().map_or(0, |f| f.refused);
        if refused > MAX_REFUSALS {
            writeln!(
                out,
                "fences refused: ... and {} more (see --json, which lists the first {} with \
                 their reasons)",
                refused - MAX_REFUSALS,
                pushplan::batch::FENCE_REFUSALS_KEPT
            )
            .context("writing to stdout")?;
        }
        for r in &m.failures {
            for msg in failure_messages(r) {
                writeln!(out, "failed: {msg}").context("writing to stdout")?;
            }
        }
        for p in &m.problems {
            writeln!(out, "problem: {p}").context("writing to stdout")?;
        }
        if m.problems.is_empty() {
            writeln!(out, "every part was planned exactly once").context("writing to stdout")?;
        }
    }
    out.flush().context("writing to stdout")?;
    Ok(if m.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The refused fence designs listed one by one in the text report; `--json` lists all.
const MAX_REFUSALS: usize = 20;

/// The fence designs of a run, when it designed fences: how many by their number of fences,
/// refused parts, the longest belt and the smallest window margin (with their parts).
pub fn print_fences(out: &mut impl Write, s: &BatchSummary) -> std::io::Result<()> {
    let Some(f) = &s.fences else { return Ok(()) };
    let by: Vec<String> = f
        .by_fence_count
        .iter()
        .map(|(n, c)| format!("{c} with {n} fence{}", if *n == 1 { "" } else { "s" }))
        .collect();
    writeln!(
        out,
        "fence designs: {} designed{}, {} refused (no design fits the belt)",
        f.designed(),
        if by.is_empty() {
            String::new()
        } else {
            format!(" ({})", by.join(", "))
        },
        f.refused
    )?;
    if let Some(b) = &f.longest_belt {
        writeln!(out, "  longest belt: {:.3} ({})", b.value, b.part)?;
    }
    if let Some(m) = &f.smallest_margin {
        writeln!(
            out,
            "  smallest window margin: {:.3}° ({})",
            m.value, m.part
        )?;
    }
    Ok(())
}

/// A failed part's messages, each once (a part-level failure is recorded for every kind),
/// each prefixed with its reason word.
pub fn failure_messages(r: &PartRecord) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for p in &r.plans {
        if let (Some(reason), Some(msg)) = (p.reason, &p.message) {
            let line = format!("({}) {msg}", reason.as_str());
            if !out.contains(&line) {
                out.push(line);
            }
        }
    }
    out
}

/// The summary table: plans per kind, failures by reason.
pub fn print_table(out: &mut impl Write, s: &BatchSummary) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<12} {:>9} {:>9} {:>9} {:>9}",
        "kind", "written", "current", "no plan", "failed"
    )?;
    for (k, c) in &s.kinds {
        writeln!(
            out,
            "{:<12} {:>9} {:>9} {:>9} {:>9}",
            k, c.written, c.current, c.no_plan, c.failed
        )?;
    }
    if !s.failures.is_empty() {
        let by: Vec<String> = s.failures.iter().map(|(r, n)| format!("{r} {n}")).collect();
        writeln!(out, "failures by reason: {}", by.join(", "))?;
    }
    if s.unreadable_folders > 0 {
        writeln!(out, "unreadable folders: {}", s.unreadable_folders)?;
    }
    Ok(())
}
