//! `pushplan plan push|squeeze|push-grasp PART.ron [-o FILE] [--json] [--final-orientation
//! DEG]`: plan, verify, write the strategy file (the plan kind's job, [`PlanJob::plan`]);
//! `pushplan plan fences`
//! is [`crate::fences`].

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use pushplan::error::PlanError;
use pushplan::job::plans::{PlanJob, PlanStrategyError};
use pushplan::plan::{PlanKind, StrategyFile};
use pushplan::planners::part::{nearly_round_reason, PartPlan, PlannerUsed};
use pushplan::planners::PlanOptions;
use pushplan::report::plan::{ClosureLimits, CoverageRequest, PlanReport};
use pushplan::verify::{CoverageChoice, FirstStep};
use pushplan::Tolerances;

use crate::output::{check_one_stdout, is_stdout, opt_deg, write_output};

/// Plan pushes, squeezes or push-grasps that orient a part from any initial orientation,
/// or conveyor fences over a belt; verify the plan before writing it.
///
/// Exit status: 0 plan found and verified, 1 no plan exists (the reason is printed),
/// 2 error (bad part file, unwritable output).
#[derive(Debug, clap::Args)]
#[command(subcommand_required = true, arg_required_else_help = true)]
pub struct PlanCommand {
    /// What to plan.
    #[command(subcommand)]
    pub kind: PlanKindCommand,
}

/// The kinds of `pushplan plan`: one subcommand per plan kind of the library's one list
/// ([`PlanKind::ALL`], named and summarised by it), and conveyor fences.
#[derive(Debug)]
pub enum PlanKindCommand {
    /// `pushplan plan push|squeeze|push-grasp`.
    Plan(PlanKind, PlanArgs),
    /// `pushplan plan fences`.
    Fences(crate::fences::FencesArgs),
}

/// The subcommand name of conveyor fence designs.
const FENCES: &str = "fences";

/// What every plan kind's long help adds to its summary.
const PLAN_LONG_ABOUT: &str = "Plan the steps that orient a part from any initial \
orientation; replay the plan exactly before writing it.\n\nExit status: 0 plan found and \
verified, 1 no plan exists (the reason is printed), 2 error (bad part file, unwritable output).";

impl PlanKindCommand {
    /// Runs the command.
    pub fn run(&self) -> anyhow::Result<ExitCode> {
        match self {
            Self::Plan(kind, args) => run(*kind, args),
            Self::Fences(args) => crate::fences::run(args),
        }
    }
}

impl clap::FromArgMatches for PlanKindCommand {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        match m.subcommand() {
            Some((FENCES, sub)) => Ok(Self::Fences(crate::fences::FencesArgs::from_arg_matches(
                sub,
            )?)),
            Some((name, sub)) => match PlanKind::ALL.into_iter().find(|k| k.name() == name) {
                Some(kind) => Ok(Self::Plan(kind, PlanArgs::from_arg_matches(sub)?)),
                None => Err(clap::Error::new(clap::error::ErrorKind::InvalidSubcommand)),
            },
            None => Err(clap::Error::new(clap::error::ErrorKind::MissingSubcommand)),
        }
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl clap::Subcommand for PlanKindCommand {
    fn augment_subcommands(cmd: clap::Command) -> clap::Command {
        use clap::Args;
        let cmd = PlanKind::ALL.into_iter().fold(cmd, |cmd, kind| {
            // After the flags: a flattened group's doc comment would set the about text.
            cmd.subcommand(
                PlanArgs::augment_args(clap::Command::new(kind.name()))
                    .about(kind.summary())
                    .long_about(format!("{}.\n\n{PLAN_LONG_ABOUT}", kind.summary())),
            )
        });
        // Its about text is the doc comment of `FencesArgs`.
        cmd.subcommand(crate::fences::FencesArgs::augment_args(clap::Command::new(
            FENCES,
        )))
    }

    fn augment_subcommands_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_subcommands(cmd)
    }

    fn has_subcommand(name: &str) -> bool {
        name == FENCES || PlanKind::ALL.iter().any(|k| k.name() == name)
    }
}

// The flags of a plan kind (no doc comment: clap would take it for the about text, which
// `PlanKindCommand` sets from the kind).
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The part file (RON).
    pub part: PathBuf,
    /// Write the strategy file (RON) to FILE: atomically when FILE is missing or a regular
    /// file, written through when it is a symlink, device or FIFO; `-` writes the RON to
    /// stdout instead of the table (and cannot be combined with --json).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Print the strategy as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Ask for this final world orientation in degrees, unique modulo 360°. A part whose
    /// function has a smaller period (any symmetric part, every squeeze) cannot give that:
    /// exit 1 with the reason, unless --modulo-period. At most 360000 in magnitude.
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        value_parser = crate::flags::angle_deg
    )]
    pub final_orientation: Option<f64>,
    /// With --final-orientation: accept the orientation modulo the function's period.
    #[arg(long, requires = "final_orientation")]
    pub modulo_period: bool,
    /// The first step's guaranteed distance covers every initial orientation at least DEG
    /// degrees from an unstable equilibrium (a part balanced on a vertex may take
    /// arbitrarily long to leave it, so no finite distance covers those). At least 5.73e-5
    /// (1e-6 rad, the library's floor) and below 90: the distance grows without bound as the
    /// margin shrinks, and f64 cannot tell a nearer start from the equilibrium itself.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 1.0,
        value_parser = crate::flags::start_margin_deg
    )]
    pub start_margin: f64,
    /// Pick the start margin instead: the largest whose first step covers at least this
    /// fraction of all start orientations (strictly between 0 and 1, e.g. 0.999), a lower
    /// bound over the CM and vertex tolerances; prints the first step's distance there
    /// and at the default margin. Exit 1 when even the smallest margin allowed covers less.
    #[arg(
        long,
        value_name = "P",
        conflicts_with = "start_margin",
        value_parser = crate::flags::coverage_fraction
    )]
    pub coverage: Option<f64>,
    #[command(flatten)]
    pub tolerances: crate::flags::ToleranceArgs,
    /// push-grasp only: the jaws' opening at first contact, in the part's units; prints,
    /// step by step, the fastest closure ratio that keeps every orientation entering the
    /// step guaranteed to lie flush before the other jaw touches, and the plan's limit.
    #[arg(long, value_name = "W", value_parser = crate::flags::length)]
    pub opening: Option<f64>,
    /// Simulated runs of the plan's Monte-Carlo evidence (quasi-static simulator; seed from
    /// the part's geometry hash and the kind), stored in the strategy file; 0 for none. A
    /// plan whose evidence fails is refused (exit 2). At most 100000.
    #[arg(long, value_name = "N", default_value_t = pushplan::evidence::DEFAULT_RUNS, value_parser = crate::batch::evidence_runs)]
    pub evidence: usize,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

/// Header of written strategy files.
pub const HEADER: &str = "Written by `pushplan plan`; replay with `pushplan verify`.";

/// Runs `pushplan plan KIND` for a plan kind.
pub fn run(kind: PlanKind, args: &PlanArgs) -> anyhow::Result<ExitCode> {
    check_one_stdout(args.json, &[("-o", args.output.as_deref())])?;
    crate::output::check_outputs_apart(
        &[("part file", &args.part)],
        &[("-o", args.output.as_deref())],
    )?;
    let tol = Tolerances::default();
    args.tolerances.check()?;
    let part = args.dxf.load(&args.part, &tol)?;
    let part_tolerances = args.tolerances.part_tolerances(&part)?;
    anyhow::ensure!(
        args.opening.is_none() || kind == PlanKind::PushGrasp,
        "--opening applies to push-grasp plans only, not {}",
        kind.name()
    );
    // A nearly round part is refused whatever the start margin (its steps are as narrow
    // as its edges): say so rather than blame the margin.
    if let Some(reason) = nearly_round_reason(&part, kind, &part_tolerances) {
        crate::output::warn_line(format_args!(
            "{}: no {} plan exists: {reason}",
            args.part.display(),
            kind.name()
        ));
        return Ok(ExitCode::from(1));
    }
    let choice = match args.coverage {
        Some(p) => {
            let c = pushplan::verify::choose_start_margin(
                &part,
                kind,
                Some(part_tolerances),
                args.tolerances.angle_tol.to_radians(),
                p,
                &tol,
            );
            match c {
                Ok(c) => Some(c),
                Err(PlanError::Unorientable { reason }) => {
                    crate::output::warn_line(format_args!(
                        "{}: no {} plan for --coverage {p}: {reason}",
                        args.part.display(),
                        kind.name()
                    ));
                    return Ok(ExitCode::from(1));
                }
                Err(e) => return Err(e.into()),
            }
        }
        None => None,
    };
    let start_margin = choice
        .as_ref()
        .map_or(args.start_margin, |c| c.chosen.start_margin.to_degrees());
    let opts = PlanOptions {
        tolerances: tol,
        final_orientation: args.final_orientation.map(f64::to_radians),
        unique_modulo_full_turn: args.final_orientation.is_some() && !args.modulo_period,
        start_margin: start_margin.to_radians(),
        angle_tolerance: args.tolerances.angle_tol.to_radians(),
        part_tolerances: Some(part_tolerances),
        ..PlanOptions::default()
    };
    let job = PlanJob::new(kind, opts, args.evidence);
    let planned = match job.plan(&part) {
        Ok(planned) => planned,
        Err(PlanStrategyError::Plan(PlanError::Unorientable { reason })) => {
            crate::output::warn_line(format_args!(
                "{}: no {} plan exists: {reason}",
                args.part.display(),
                kind.name()
            ));
            return Ok(ExitCode::from(1));
        }
        Err(PlanStrategyError::Plan(e)) => {
            return Err(crate::output::in_degrees(
                e.into(),
                format_args!(
                    "planning {} with --start-margin {}°",
                    args.part.display(),
                    start_margin
                ),
            ))
        }
        Err(PlanStrategyError::NotVerified {
            failures,
            final_orientations,
        }) => anyhow::bail!(
            "internal error: the {} plan for {} did not verify ({failures} failing classes, \
             {final_orientations} final orientations); nothing written",
            kind.name(),
            args.part.display(),
        ),
        Err(PlanStrategyError::StatedPlan(e)) => return Err(e.into()),
        Err(PlanStrategyError::StartMargin { widest, .. }) => anyhow::bail!(
            "--start-margin {}° leaves no start to plan for: the widest step of {}'s {} \
             function is {:.3}° wide, so the margin must be below {:.3}°",
            start_margin,
            crate::output::shown(part.name()),
            kind.name(),
            widest.to_degrees(),
            0.5 * widest.to_degrees()
        ),
        Err(PlanStrategyError::Evidence { evidence: ev }) => anyhow::bail!(
            "{}: the {} plan's simulated evidence fails ({} of {} runs; largest \
             simulated/guaranteed {}): {}; nothing written",
            args.part.display(),
            kind.name(),
            ev.failures,
            ev.runs,
            ev.max_ratio,
            ev.first_failure.as_deref().unwrap_or("ratio above 1")
        ),
    };
    let (pp, file) = (&planned.plan, &planned.file);
    if let Some(out) = &args.output {
        let text = job.render(&planned, HEADER)?;
        write_output(out, text.as_bytes(), "-o")?;
        if is_stdout(out) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let limits = match args.opening {
        Some(w) => Some(
            pushplan::grasp::plan_closure_limits(&part, &pp.plan, w, &tol)
                .map_err(|e| anyhow::anyhow!("{}", crate::output::mechanics_message(&e)))?,
        ),
        None => None,
    };
    print(
        args,
        pp,
        file,
        &crate::output::shown(part.units()),
        limits.as_ref(),
        choice.as_ref(),
    )
    .map_err(|e| anyhow::Error::new(e).context("writing to stdout"))?;
    Ok(ExitCode::SUCCESS)
}

/// A fraction as a percentage with three decimals, never rounded up to 100 %.
pub fn percent(f: f64) -> String {
    let p = (100_000.0 * f).floor() / 1000.0;
    format!("{p:.3} %")
}

/// A start margin in degrees: four decimals, or four significant digits below 0.01°.
fn margin_text(deg: f64) -> String {
    if deg < 0.01 {
        format!("{deg:.4e}")
    } else {
        format!("{deg:.4}")
    }
}

/// A first step's guaranteed distance for a sentence.
fn first_distance(f: &FirstStep) -> String {
    match &f.guaranteed_distance {
        Ok(d) => crate::output::distance_text(*d),
        Err(e) => format!("none ({e})"),
    }
}

/// The cross-check of the search against Goldberg's algorithm, in words.
pub fn cross_check(pp: &PartPlan) -> String {
    match (pp.planner, pp.search_steps, pp.goldberg_steps) {
        (PlannerUsed::Search, Some(s), Some(g)) if s == g => {
            format!("search; Goldberg's algorithm: {g} steps, equal")
        }
        (PlannerUsed::Search, Some(s), Some(g)) => {
            format!("search ({s} steps); Goldberg's algorithm: {g} steps, DIFFERENT")
        }
        (PlannerUsed::Search, _, None) => "search; Goldberg's algorithm failed".into(),
        (PlannerUsed::Branching, ..) => {
            "search over every branch at the knife edges (Goldberg's algorithm does not apply)"
                .into()
        }
        (PlannerUsed::Goldberg, ..) => {
            "Goldberg's algorithm (the search hit its state limit)".into()
        }
        (PlannerUsed::Search, None, Some(_)) => "search".into(),
    }
}

fn print(
    args: &PlanArgs,
    pp: &PartPlan,
    file: &StrategyFile,
    units: &str,
    limits: Option<&pushplan::grasp::PlanLimits>,
    choice: Option<&CoverageChoice>,
) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    if args.json {
        let report = PlanReport {
            file: file.clone(),
            closure_limits: limits.map(ClosureLimits::from),
            coverage_request: choice.map(CoverageRequest::from),
        };
        return crate::output::print_json(&mut out, &report);
    }
    writeln!(
        out,
        "part {} ({}): {} plan of {} step{} ({})",
        crate::output::shown(&file.part),
        args.part.display(),
        file.kind.name(),
        file.steps.len(),
        if file.steps.len() == 1 { "" } else { "s" },
        cross_check(pp)
    )?;
    let key = file.kind.angle_key();
    writeln!(
        out,
        "  {:>4}  {:>18}  {:>10}  {:>19}",
        "step", key, "margin_deg", "guaranteed_distance"
    )?;
    for (i, s) in file.steps.iter().enumerate() {
        let a = s.angle_deg;
        writeln!(
            out,
            "  {:>4}  {:>18.3}  {:>10}  {:>19}",
            i + 1,
            a,
            opt_deg(s.margin_deg),
            crate::output::distance_text(s.guaranteed_distance)
        )?;
    }
    writeln!(
        out,
        "  final orientation{}: {} (period {:.3}°{}); total guaranteed distance {}",
        if file.final_orientations_deg.len() == 1 {
            ""
        } else {
            "s"
        },
        file.final_orientations_deg
            .iter()
            .map(|t| format!("{}°", crate::output::deg3(*t)))
            .collect::<Vec<_>>()
            .join(", "),
        file.period_deg,
        file.symmetry_slack_deg
            .map_or_else(String::new, |s| format!(
                ", alike modulo it to within the symmetry slack {s:.4}°"
            )),
        crate::output::distance_text(file.total_guaranteed_distance)
    )?;
    writeln!(
        out,
        "  distances are in {}: {}; step 1 covers the starts at least {}° from an unstable \
         equilibrium, {} of all start orientations (at least, within the tolerances below); \
         nearer starts get no guaranteed distance",
        units,
        file.kind.distance_meaning(),
        crate::output::deg3(file.start_margin_deg),
        percent(file.start_coverage)
    )?;
    if let Some(c) = choice {
        writeln!(
            out,
            "  --coverage {}: the largest start margin covering that is {}°; step 1 guarantees \
             {} there, against {} at the default margin of {}° (covering {})",
            c.wanted,
            margin_text(c.chosen.start_margin.to_degrees()),
            first_distance(&c.chosen),
            first_distance(&c.default),
            crate::output::deg3(c.default.start_margin.to_degrees()),
            percent(c.default.coverage)
        )?;
    }
    let v = &file.verification;
    writeln!(
        out,
        "  verified: {} classes, {} unstable equilibria, smallest margin {}°",
        v.classes_checked,
        v.unstable_equilibria,
        opt_deg(v.min_margin_deg)
    )?;
    if let (Some(cm), Some(vertex)) = (file.cm_tolerance, file.vertex_tolerance) {
        writeln!(
            out,
            "  holds, distances included, for fence or jaw angles each within {}° of the plan's, a \
             CM within {:.4} {units} and vertices within {:.4} {units} of the part file's",
            crate::output::deg3(file.angle_tolerance_deg),
            cm,
            vertex
        )?;
    }
    if let Some(slack) = file.symmetry_slack_deg {
        writeln!(
            out,
            "  the part is symmetric only to within its tolerances (copies of its function \
             differ by {slack:.4}°, less than the tolerances blur): oriented modulo {}°, \
             its copies told apart by no plan",
            crate::output::deg3(file.period_deg)
        )?;
    }
    if !file.knife_normals_deg.is_empty() {
        writeln!(
            out,
            "  branches at knife edges (normals {}): within those tolerances the part may stop on \
             such an edge or go on past it; every branch is planned and replayed",
            file.knife_normals_deg
                .iter()
                .map(|n| format!("{}°", crate::output::deg3(*n)))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    if let Some(l) = limits {
        writeln!(
            out,
            "  with the jaws {:.4} {units} apart at first contact, the fastest closure ratio κ \
             that keeps every orientation entering a step flush before the other jaw touches:",
            l.opening
        )?;
        for s in &l.steps {
            writeln!(
                out,
                "    step {}: κ ≤ {}{}",
                s.index + 1,
                kappa_text(s.critical_closure),
                s.worst.map_or_else(String::new, |v| format!(
                    " (worst entering orientation: push {}, widest pose {:.4} {units})",
                    crate::output::distance_text(v.guaranteed_distance),
                    v.swept_width
                ))
            )?;
        }
        writeln!(
            out,
            "    plan: κ ≤ {} (hinge grasp: convergence γ ≤ {})",
            kappa_text(l.critical_closure),
            l.critical_convergence.map_or_else(
                || "none: even 0° closes too fast".into(),
                |g| format!("{:.3}°", g.to_degrees())
            )
        )?;
    }
    if let Some(e) = &file.evidence {
        writeln!(
            out,
            "  simulated: {} runs (seed {}; {} tripods, {} k-point, {} rim supports), {} \
             failures, largest simulated/guaranteed {}",
            e.runs, e.seed, e.tripods, e.k_point_supports, e.rim_supports, e.failures, e.max_ratio
        )?;
    }
    writeln!(out, "  geometry hash {}", file.geometry_hash)?;
    if let Some(o) = &args.output {
        writeln!(out, "  wrote {}", o.display())?;
    }
    out.flush()
}

fn kappa_text(k: f64) -> String {
    if k.is_finite() {
        format!("{k:.4}")
    } else {
        "unbounded (every entering orientation is flush)".into()
    }
}
