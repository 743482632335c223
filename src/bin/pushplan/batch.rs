//! `pushplan batch PATH... -o OUTDIR [--kinds K,...] [--jobs N] [--shard I/N] [--evidence N]
//! [--chord-tol LEN] [--belt-width W [--fence-min-angle DEG] [--fence-max-angle DEG]
//! [--entry X0,X1] [--fence-sim-passes N]] [--json]`: plan a catalog ([`pushplan::batch`])
//! into OUTDIR, with its report (`report.json`, `report.I-of-N.json` for a shard) whether
//! or not `--json` asks for the outcome as JSON on stdout.
//!
//! Kinds: every plan kind, and `fences` (conveyor fence designs, [`pushplan::batch::fences`])
//! which needs a belt: `--kinds fences` without `--belt-width` is a usage error. Without
//! `--kinds` the default is every plan kind, plus `fences` when `--belt-width` is given. A
//! belt flag with `--kinds` that leaves out `fences` is a usage error too, not a warning: a
//! belt that is silently not used is a mistake a user of a long (cluster) run sees only
//! when the designs are missing.
//!
//! Exit status: 0 every part planned (a part and kind with no plan is a normal outcome), 1
//! some part failed (see the summary and the report), 2 usage error (bad flag, missing
//! input, no part files, output folder not writable).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use pushplan::action::FileKind;
use pushplan::batch::fences::FenceJob;
use pushplan::batch::{run_batch, BatchOptions, BatchOutcome, BatchProgress, Shard};
use pushplan::catalog::CatalogOptions;
use pushplan::fences::DesignOptions;
use pushplan::plan::PlanKind;
use pushplan::report::batch::BatchRunJson;

use crate::output::warn_line;

/// The parser of `--kinds`: the file kinds' names (the plan kinds and `fences`).
fn batch_kind_parser() -> impl clap::builder::TypedValueParser<Value = FileKind> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let mut values: Vec<PossibleValue> = PlanKind::ALL
        .map(|k| PossibleValue::new(k.name()).help(k.summary()))
        .to_vec();
    values.push(
        PossibleValue::new(FileKind::Fences.name())
            .help("conveyor fence designs (needs --belt-width)"),
    );
    PossibleValuesParser::new(values).map(|name| {
        FileKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .expect("the parser accepts only the file kinds' names")
    })
}

/// Plan every part file (`*.ron`, `*.dxf`) of some files and folders (recursively), for
/// each plan kind, in parallel; write `OUTDIR/NAME.KIND.ron` atomically, skipping plans
/// that are current; print a summary. Exit 1 when any part failed, 2 on usage errors.
#[derive(Debug, clap::Args)]
pub struct BatchArgs {
    /// Part files and folders (walked recursively for `*.ron` and `*.dxf`).
    #[arg(required = true, value_name = "PATH")]
    pub paths: Vec<PathBuf>,
    /// The output folder (created if missing).
    #[arg(short = 'o', long = "out", value_name = "OUTDIR")]
    pub out: PathBuf,
    /// The plan kinds, comma-separated, and `fences` (conveyor fence designs, which need
    /// --belt-width). Default: every plan kind, plus fences when --belt-width is given.
    #[arg(long, value_delimiter = ',', value_parser = batch_kind_parser(), value_name = "KIND,...")]
    pub kinds: Vec<FileKind>,
    /// Worker threads. Default: one per core.
    #[arg(long, short = 'j', value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub jobs: Option<u16>,
    /// Plan only shard I of N (0 <= I < N), chosen by a hash of each file's stem. Default
    /// inside a Slurm array job: the task's place in the array, (SLURM_ARRAY_TASK_ID −
    /// SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP of SLURM_ARRAY_TASK_COUNT (a range with
    /// a step, like --array=0-252:4, is fine; a list with gaps is refused).
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Simulated runs of each plan's Monte-Carlo evidence (quasi-static simulator, seed from
    /// the part's geometry hash and the kind), stored in every plan file; 0 for none. A plan
    /// whose evidence fails is refused. At most 100000.
    #[arg(long, value_name = "N", default_value_t = pushplan::evidence::DEFAULT_RUNS, value_parser = evidence_runs)]
    pub evidence: usize,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
    /// Print the run's outcome as JSON on stdout instead of the table. The report
    /// OUTDIR/report.json (report.I-of-N.json for a shard), which `pushplan report OUTDIR`
    /// merges, is written either way.
    #[arg(long)]
    pub json: bool,
    /// Design conveyor fences for every part too (`OUTDIR/NAME.fences.ron`, as `pushplan
    /// plan fences`), on a belt this wide between its rails, in the parts' units.
    #[arg(long, value_name = "W", value_parser = crate::flags::length)]
    pub belt_width: Option<f64>,
    // The belt's other flags (with --belt-width).
    #[command(flatten)]
    pub belt: crate::flags::BeltArgs,
}

/// The fence job of the flags: `None` when fences are not asked for.
///
/// # Errors
///
/// A usage error naming the flag: `fences` in `--kinds` without `--belt-width`, a belt flag
/// without `fences` in `--kinds`, a belt field out of range.
pub fn fence_job(args: &BatchArgs) -> anyhow::Result<Option<FenceJob>> {
    let asked = args.kinds.contains(&FileKind::Fences);
    let mut belt_flags: Vec<&str> = args.belt.given();
    if args.belt_width.is_some() {
        belt_flags.insert(0, "--belt-width");
    }
    let Some(width) = args.belt_width else {
        anyhow::ensure!(
            !asked,
            "--kinds fences needs --belt-width W (the belt's width between its rails, in the \
             parts' units)"
        );
        anyhow::ensure!(
            belt_flags.is_empty(),
            "{}: only for fence designs: give --belt-width W too",
            belt_flags.join(", ")
        );
        return Ok(None);
    };
    anyhow::ensure!(
        args.kinds.is_empty() || asked,
        "{} given but --kinds does not include fences: add fences to --kinds, or leave the \
         belt flags out",
        belt_flags.join(", ")
    );
    let belt = args.belt.belt(width)?;
    let design = DesignOptions {
        sim_passes: args.belt.sim_passes(),
        tail_end: args.belt.tail_end(),
        ..DesignOptions::default()
    };
    Ok(Some(FenceJob {
        design,
        ..FenceJob::new(belt)
    }))
}

/// `--evidence`: 0 to [`pushplan::evidence::MAX_RUNS`] runs.
pub fn evidence_runs(s: &str) -> Result<usize, String> {
    let v: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("not a whole number >= 0: {s:?}"))?;
    let max = pushplan::evidence::MAX_RUNS;
    if v > max {
        return Err(format!(
            "must be at most {max} (about 100 s per plan at the ceiling), got {s}"
        ));
    }
    Ok(v)
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| e.message)
}

/// Header of the generated files (the options line is added by the library).
pub const HEADER: &str = "Generated by `pushplan batch`; do not edit.";

fn progress_bar(total: usize) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "planning {pos}/{len} parts {wide_bar} {per_sec} eta {eta}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// Runs the command.
pub fn run(args: &BatchArgs) -> anyhow::Result<ExitCode> {
    let shard = match args.shard {
        Some(s) => s,
        None => Shard::from_slurm(|k| std::env::var(k).ok())?.unwrap_or(Shard::ALL),
    };
    let mut catalog = CatalogOptions::new(HEADER);
    catalog.evidence_runs = args.evidence;
    catalog.dxf = args.dxf.options();
    let fences = fence_job(args)?;
    if !args.kinds.is_empty() {
        let mut kinds = Vec::new();
        for &k in &args.kinds {
            if let Some(k) = k.plan_kind() {
                if !kinds.contains(&k) {
                    kinds.push(k);
                }
            }
        }
        catalog.kinds = kinds;
    }
    let opts = BatchOptions {
        catalog,
        out_dir: args.out.clone(),
        shard,
        write_report: true,
        fences,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.map_or(0, usize::from))
        .build()
        .context("starting the worker threads")?;
    let bar = std::sync::OnceLock::<indicatif::ProgressBar>::new();
    let outcome = pool.install(|| {
        run_batch(&args.paths, &opts, &|p: BatchProgress| {
            bar.get_or_init(|| progress_bar(p.total)).inc(1);
        })
    })?;
    if let Some(b) = bar.get() {
        b.finish_and_clear();
    }
    let leftovers = &outcome.leftovers;
    if !leftovers.removed.is_empty() {
        warn_line(format_args!(
            "note: removed {} temporary file(s) left in {} by runs that died",
            leftovers.removed.len(),
            opts.out_dir.display()
        ));
    }
    for (path, e) in &leftovers.failed {
        warn_line(format_args!(
            "warning: {}: left by a run that died, but cannot be removed: {e}",
            path.display()
        ));
    }
    for r in &outcome.failures {
        for m in crate::report::failure_messages(r) {
            warn_line(format_args!("error: {m}"));
        }
    }
    let mut out = crate::output::stdout();
    if args.json {
        crate::output::print_json(&mut out, &BatchRunJson::new(&opts, &outcome))
    } else {
        print_summary(&mut out, &opts, &outcome)
    }
    .context("writing to stdout")?;
    out.flush().context("writing to stdout")?;
    Ok(if outcome.summary.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_summary(
    out: &mut impl Write,
    opts: &BatchOptions,
    outcome: &BatchOutcome,
) -> std::io::Result<()> {
    let s = &outcome.summary;
    let shard = if opts.shard.count > 1 {
        format!(" (shard {}/{})", opts.shard.index, opts.shard.count)
    } else {
        String::new()
    };
    writeln!(
        out,
        "{} parts{shard} in {:.1} s ({:.1} parts/s), {} failed, into {}",
        s.parts,
        s.seconds,
        s.parts as f64 / s.seconds.max(1e-9),
        s.failed_parts,
        opts.out_dir.display()
    )?;
    crate::report::print_table(out, s)?;
    crate::report::print_fences(out, s)?;
    if let Some(p) = &outcome.report_path {
        let why = if s.fences.as_ref().is_some_and(|f| f.refused > 0) {
            " (with each refused part's reason)"
        } else {
            ""
        };
        writeln!(out, "report: {}{why}", p.display())?;
    }
    Ok(())
}
