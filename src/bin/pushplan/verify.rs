//! `pushplan verify PLAN.ron [--part PART.ron] [--json]`: replay a strategy file exactly
//! over every initial orientation (with `pushplan::verify`, not the planners' search).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pushplan::evidence::EvidenceCheck;
use pushplan::job::error::VerifyFileError;
use pushplan::job::fences::DesignFileCheck;
use pushplan::job::verify::{check_as, kind_of_file, FileCheck};
use pushplan::plan::StrategyFile;
use pushplan::verify::{FieldMismatch, VerifyReport};
use pushplan::Tolerances;

use crate::output::opt_deg;

/// Replay a strategy file (or check a fence design: the file's `kind` tells which) exactly over every class of initial orientations, check that it
/// leaves the part in one orientation modulo the period, and recompute every field it
/// states (part name, margins, guaranteed distances and their total, final orientations and
/// normal, period, verification evidence), listing each one that differs.
///
/// When the file carries simulated evidence, recompute it from its seed and runs with the
/// quasi-static simulator and say whether it matches.
///
/// Exit status: 0 verified; 1 refused: the plan does not orient the part, a stated field is
/// not what the part gives, the simulated evidence differs or fails, the file is malformed
/// (a field missing, unknown or out of range) or made for another geometry; 2 error (a file
/// or the part cannot be read).
#[derive(Debug, clap::Args)]
pub struct VerifyArgs {
    /// The strategy file or fence design (RON).
    pub plan: PathBuf,
    /// The part file. Default: `parts/<part name>.ron` in the folder above the file's
    /// folder (the layout `parts/` next to `strategies/`), else in the current directory.
    #[arg(long, value_name = "PART.ron")]
    pub part: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

/// Runs the command: the check of the job of the file's own `kind` tag ([`check_as`]).
pub fn run(args: &VerifyArgs) -> anyhow::Result<ExitCode> {
    let tol = Tolerances::default();
    let kind = kind_of_file(&args.plan);
    let design = kind == pushplan::action::FileKind::Fences;
    let c = check_as(
        kind,
        &args.plan,
        args.part.as_deref(),
        &args.dxf.options(),
        &tol,
    );
    let c = match c {
        Ok(c) => c,
        Err(e) if is_verdict(&e) => {
            // The file was read and is refused: a verdict on its content, not an error of
            // the run.
            eprintln!("{:#}", verify_error(e, design));
            eprintln!("NOT VERIFIED: the file is refused (see above)");
            return Ok(ExitCode::from(1));
        }
        Err(e) => return Err(verify_error(e, design)),
    };
    let c = match c {
        FileCheck::Plan(c) => *c,
        FileCheck::Design(c) => return verify_design(args, &c),
    };
    let ok = c.is_verified();
    let printed = if args.json {
        crate::output::print_json(&mut crate::output::stdout(), &c.report(&args.plan))
    } else {
        print_table(
            args,
            &c.part_path,
            &c.file,
            &c.check.report,
            &c.check.mismatches,
            c.evidence.as_ref(),
            ok,
        )
    };
    crate::output::verdict_exit(printed, ok)
}

/// Whether a file that could not be checked is refused for what it states (exit 1): it is
/// malformed (a field missing, unknown or out of range), made for another geometry, or asks
/// for what cannot be recomputed. A file or part that cannot be read is an error (exit 2).
pub fn is_verdict(e: &VerifyFileError) -> bool {
    use pushplan::fences::file::DesignFileError;
    use pushplan::strategy::StrategyFileError;
    match e {
        VerifyFileError::ReadPlan(StrategyFileError::Parse { .. })
        | VerifyFileError::ReadDesign(DesignFileError::Parse { .. })
        | VerifyFileError::InvalidPlan { .. }
        | VerifyFileError::GeometryMismatch { .. }
        | VerifyFileError::Replay { .. }
        | VerifyFileError::Evidence { .. } => true,
        VerifyFileError::ReadPlan(_)
        | VerifyFileError::ReadDesign(_)
        | VerifyFileError::NotAPartName { .. }
        | VerifyFileError::Part(_) => false,
    }
}

/// The message of a file that could not be checked (`design`: a fence design), naming
/// the flag or command that helps.
pub fn verify_error(e: VerifyFileError, design: bool) -> anyhow::Error {
    match e {
        VerifyFileError::NotAPartName { file, name } if design => anyhow::anyhow!(
            "{}: field `part` {name:?} is not a part name (give --part)",
            file.display()
        ),
        VerifyFileError::NotAPartName { file, name } => anyhow::anyhow!(
            "{}: field `part`: {name:?} is not a part name (a file stem in parts/, without \
             a path separator, `.` or `..`); give the part file with --part",
            file.display()
        ),
        VerifyFileError::GeometryMismatch {
            file,
            part,
            planned,
            found,
        } => {
            let (what, command) = if design {
                ("design", "pushplan plan fences")
            } else {
                ("plan", "pushplan plan")
            };
            anyhow::anyhow!(
                "{}: geometry hash differs: the {what} was made for geometry {planned} but {} \
                 has {found}; refusing to verify a {what} for another part (re-plan with \
                 `{command}`)",
                file.display(),
                part.display()
            )
        }
        VerifyFileError::ReadPlan(e) => anyhow::Error::new(e),
        VerifyFileError::ReadDesign(e) => anyhow::Error::new(e),
        VerifyFileError::Part(e) => anyhow::Error::new(e)
            .context("loading the file's part (give the part file with --part)"),
        other @ (VerifyFileError::InvalidPlan { .. }
        | VerifyFileError::Replay { .. }
        | VerifyFileError::Evidence { .. }) => anyhow::anyhow!("{other}"),
    }
}

fn print_table(
    args: &VerifyArgs,
    part_path: &Path,
    file: &StrategyFile,
    report: &VerifyReport,
    mismatches: &[FieldMismatch],
    evidence: Option<&EvidenceCheck>,
    ok: bool,
) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    writeln!(
        out,
        "{}: {} plan of {} steps for part {} ({})",
        args.plan.display(),
        file.kind.name(),
        file.steps.len(),
        crate::output::shown(&file.part),
        part_path.display()
    )?;
    writeln!(
        out,
        "  classes checked {}, unstable equilibria {}: {}",
        report.classes_checked,
        report.unstable_equilibria.len(),
        report
            .unstable_equilibria
            .iter()
            .map(|t| format!("{}°", crate::output::deg3(t.to_degrees())))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    writeln!(
        out,
        "  final orientation{} modulo {:.3}°: {}; smallest margin {}°",
        if report.final_orientations.len() == 1 {
            ""
        } else {
            "s"
        },
        report.period.to_degrees(),
        report
            .final_orientations
            .iter()
            .map(|t| format!("{}°", crate::output::deg3(t.to_degrees())))
            .collect::<Vec<_>>()
            .join(", "),
        opt_deg(report.min_margin.map(f64::to_degrees))
    )?;
    for c in &report.failures {
        writeln!(
            out,
            "  initial orientations ({:.3}°, {:.3}°) meet a breakpoint at step {}",
            c.initial.0.to_degrees(),
            c.initial.1.to_degrees(),
            c.step + 1
        )?;
    }
    for m in mismatches {
        writeln!(out, "  mismatch: {m}")?;
    }
    match evidence {
        None => writeln!(out, "  simulated evidence: none in the file")?,
        Some(e) => {
            let r = &e.recomputed;
            writeln!(
                out,
                "  simulated evidence (seed {}): {} runs, {} simulated steps, {} failures, \
                 largest simulated/guaranteed {}: {}",
                r.seed,
                r.runs,
                r.simulated_steps,
                r.failures,
                r.max_ratio,
                match (e.matches(), r.holds()) {
                    (true, true) => "matches the file".to_string(),
                    (false, _) => format!(
                        "DIFFERS from the file ({} failures, largest ratio {})",
                        e.stated.failures, e.stated.max_ratio
                    ),
                    (true, false) => "matches the file, but the plan FAILS it".to_string(),
                }
            )?;
            for (field, stated, recomputed) in e.differences() {
                writeln!(
                    out,
                    "  mismatch: {field}: the file states {stated}, recomputed {recomputed}"
                )?;
            }
            if let Some(f) = &r.first_failure {
                writeln!(out, "  first failed run: {f}")?;
            }
        }
    }
    writeln!(
        out,
        "  {}",
        if ok {
            "VERIFIED: every initial orientation ends in one orientation modulo the period, \
             and every stated field is what the part gives"
        } else if report.is_verified() && mismatches.is_empty() {
            "NOT VERIFIED: the simulated evidence does not match the file or fails"
        } else if report.is_verified() {
            "NOT VERIFIED: the file states fields the part does not give"
        } else {
            "NOT VERIFIED: the plan does not orient the part"
        }
    )?;
    out.flush()
}

/// `pushplan verify DESIGN.ron` (a file whose `kind` is `"fences"`): the design file read
/// back, replayed exactly and every stated field recomputed (the simulation rerun with its
/// seed); exit 1 listing each field that differs.
fn verify_design(args: &VerifyArgs, c: &DesignFileCheck) -> anyhow::Result<ExitCode> {
    let (d, part_path, mismatches) = (&c.design, &c.part_path, &c.mismatches);
    let ok = c.is_verified();
    let mut out = crate::output::stdout();
    let printed = (|| -> std::io::Result<()> {
        if args.json {
            crate::output::print_json(&mut out, &c.report(&args.plan))?;
        } else {
            crate::fences::print_table(&mut out, d, &args.plan.display().to_string())?;
            if ok {
                writeln!(
                    out,
                    "  verify: every stated field recomputed from {}: OK",
                    part_path.display()
                )?;
            } else {
                writeln!(
                    out,
                    "  verify: {} field(s) differ from {}:",
                    mismatches.len(),
                    part_path.display()
                )?;
                for m in mismatches {
                    writeln!(
                        out,
                        "    {}: stated {}, recomputed {}",
                        m.field, m.stated, m.recomputed
                    )?;
                }
            }
        }
        out.flush()
    })();
    crate::output::verdict_exit(printed, ok)
}
