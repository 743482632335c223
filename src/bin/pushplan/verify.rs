//! `pushplan verify PLAN.ron [--part PART.ron] [--json]`: replay a strategy file exactly
//! over every initial orientation (with `pushplan::verify`, not the planners' search).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pushplan::error::PlanError;
use pushplan::evidence::EvidenceCheck;
use pushplan::plan::StrategyFile;
use pushplan::report::verify::{
    file_kind, is_part_name, part_path, verified, FileKind, PlanVerification,
};
use pushplan::verify::{verify_strategy, FieldMismatch, VerifyReport};
use pushplan::Tolerances;

use crate::output::{opt_deg, read_strategy};

/// Replay a strategy file (or check a fence design: the file's `kind` tells which) exactly over every class of initial orientations, check that it
/// leaves the part in one orientation modulo the period, and recompute every field it
/// states (part name, margins, guaranteed distances and their total, final orientations and
/// normal, period, verification evidence), listing each one that differs.
///
/// When the file carries simulated evidence, recompute it from its seed and runs with the
/// quasi-static simulator and say whether it matches.
///
/// Exit status: 0 verified, 1 the plan does not orient the part, a stated field is not
/// what the part gives, or the simulated evidence differs or fails, 2 error (bad file, part not found, geometry hash differs).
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

/// Runs the command: a fence design or a strategy file by the file's own `kind` tag
/// ([`file_kind`]); a file whose tag cannot be read by its name (`*.fences.ron` a design),
/// so that its error is the reader's.
pub fn run(args: &VerifyArgs) -> anyhow::Result<ExitCode> {
    let tag = std::fs::read_to_string(&args.plan)
        .ok()
        .and_then(|text| file_kind(&text));
    let is_design = match tag {
        Some(FileKind::Fences) => true,
        Some(FileKind::Plan(_)) => false,
        None => args
            .plan
            .file_name()
            .is_some_and(|n| n.to_string_lossy().ends_with(".fences.ron")),
    };
    if is_design {
        return crate::fences::verify(args);
    }
    let tol = Tolerances::default();
    let file = read_strategy(&args.plan)?;
    file.to_plan()
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.plan.display()))?;
    let part_path = match &args.part {
        Some(p) => p.clone(),
        None => {
            check_part_name(&args.plan, &file.part)?;
            part_path(&args.plan, &file.part)
        }
    };
    let part = args.dxf.load(&part_path, &tol)?;
    let check = match verify_strategy(&file, &part, &tol) {
        Ok(c) => c,
        Err(PlanError::GeometryMismatch { planned, found }) => anyhow::bail!(
            "{}: geometry hash differs: the plan was made for geometry {planned} but {} has \
             {found}; refusing to verify a plan for another part (re-plan with `pushplan plan`)",
            args.plan.display(),
            part_path.display(),
        ),
        Err(e) => anyhow::bail!("{}: {e}", args.plan.display()),
    };
    // The simulated evidence, recomputed from the file's seed and runs.
    let evidence = match (&file.evidence, file.to_plan()) {
        (Some(stated), Ok(plan)) => Some(
            pushplan::evidence::check(stated, &part, &plan, &tol)
                .map_err(|e| anyhow::anyhow!("{}: {e}", args.plan.display()))?,
        ),
        _ => None,
    };
    let ok = verified(&check, evidence.as_ref());
    let (report, mismatches) = (&check.report, &check.mismatches);
    let printed = if args.json {
        let r = PlanVerification::new(&args.plan, &part_path, &file, &check, evidence.as_ref());
        crate::output::print_json(&mut crate::output::stdout(), &r)
    } else {
        print_table(
            args,
            &part_path,
            &file,
            report,
            mismatches,
            evidence.as_ref(),
            ok,
        )
    };
    crate::output::verdict_exit(printed, ok)
}

/// Refuses a field `part` that would make the default lookup `parts/<part>.ron` leave
/// `parts/`: empty, `.`, `..`, absolute, or with a path separator.
fn check_part_name(plan: &Path, name: &str) -> anyhow::Result<()> {
    if !is_part_name(name) {
        anyhow::bail!(
            "{}: field `part`: {name:?} is not a part name (a file stem in parts/, without \
             a path separator, `.` or `..`); give the part file with --part",
            plan.display()
        );
    }
    Ok(())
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
        crate::plan::kind_word(file.kind),
        file.steps.len(),
        file.part,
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
