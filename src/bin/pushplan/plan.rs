//! `pushplan plan push|squeeze PART.ron [-o FILE] [--json] [--final-orientation DEG]`:
//! plan, verify, write the strategy file.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use pushplan::error::PlanError;
use pushplan::plan::{PlanKind, StrategyFile};
use pushplan::planners::part::{plan_part, PartPlan, PlannerUsed};
use pushplan::planners::PlanOptions;
use pushplan::Tolerances;

use crate::output::{
    check_one_stdout, is_stdout, kind_parser, opt_deg, rounded, strategy_ron, write_output,
};

/// Plan fence pushes or parallel-jaw squeezes that orient a part from any initial
/// orientation; replay the plan exactly before writing it. Conveyor fences over a belt:
/// `pushplan plan fences PART.ron --belt-width W` (flags: `pushplan plan fences --help`).
///
/// Exit status: 0 plan found and verified, 1 no plan exists (the reason is printed),
/// 2 error (bad part file, unwritable output).
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// Push (fence), squeeze (parallel jaws) or push-grasp (one jaw pushes, then both squeeze).
    #[arg(value_parser = kind_parser())]
    pub kind: PlanKind,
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

/// Runs the command.
pub fn run(args: &PlanArgs) -> anyhow::Result<ExitCode> {
    check_one_stdout(args.json, &[("-o", args.output.as_deref())])?;
    let tol = Tolerances::default();
    args.tolerances.check()?;
    let part = args.dxf.load(&args.part, &tol)?;
    let part_tolerances = args.tolerances.part_tolerances(&part)?;
    let kind = args.kind;
    anyhow::ensure!(
        args.opening.is_none() || kind == PlanKind::PushGrasp,
        "--opening applies to push-grasp plans only, not {}",
        kind.name()
    );
    let opts = PlanOptions {
        tolerances: tol,
        final_orientation: args.final_orientation.map(f64::to_radians),
        unique_modulo_full_turn: args.final_orientation.is_some() && !args.modulo_period,
        start_margin: args.start_margin.to_radians(),
        angle_tolerance: args.tolerances.angle_tol.to_radians(),
        part_tolerances: Some(part_tolerances),
        ..PlanOptions::default()
    };
    let pp = match plan_part(&part, kind, &opts) {
        Ok(pp) => pp,
        Err(PlanError::Unorientable { reason }) => {
            crate::output::warn_line(format_args!(
                "{}: no {} plan exists: {reason}",
                args.part.display(),
                kind_word(kind)
            ));
            return Ok(ExitCode::from(1));
        }
        Err(e) => {
            return Err(crate::output::in_degrees(
                e.into(),
                format_args!(
                    "planning {} with --start-margin {}°",
                    args.part.display(),
                    args.start_margin
                ),
            ))
        }
    };
    anyhow::ensure!(
        pp.report.is_verified(),
        "internal error: the {} plan for {} did not verify ({} failing classes, {} final \
         orientations); nothing written",
        kind_word(kind),
        args.part.display(),
        pp.report.failures.len(),
        pp.report.final_orientations.len()
    );
    let mut file = rounded(pp.strategy_file(&part));
    if args.evidence > 0 {
        let stated = file.to_plan()?;
        let seed = pushplan::evidence::default_seed(&part, kind);
        let ev = pushplan::evidence::compute(&part, &stated, args.evidence, seed, &tol);
        anyhow::ensure!(
            ev.holds(),
            "{}: the {} plan's simulated evidence fails ({} of {} runs; largest \
             simulated/guaranteed {}): {}; nothing written",
            args.part.display(),
            kind_word(kind),
            ev.failures,
            ev.runs,
            ev.max_ratio,
            ev.first_failure.as_deref().unwrap_or("ratio above 1")
        );
        file.evidence = Some(ev);
    }
    if let Some(out) = &args.output {
        let text = strategy_ron(&file, HEADER)?;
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
    print(args, &pp, &file, part.units(), limits.as_ref())
        .map_err(|e| anyhow::Error::new(e).context("writing to stdout"))?;
    Ok(ExitCode::SUCCESS)
}

/// `push` or `squeeze`.
pub fn kind_word(kind: PlanKind) -> &'static str {
    kind.name()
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
) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    if args.json {
        let mut value = serde_json::to_value(file)?;
        if let (Some(l), Some(map)) = (limits, value.as_object_mut()) {
            map.insert("closure_limits".into(), closure_limits_json(l));
        }
        serde_json::to_writer_pretty(&mut out, &value)?;
        writeln!(out)?;
        return out.flush();
    }
    writeln!(
        out,
        "part {} ({}): {} plan of {} step{} ({})",
        file.part,
        args.part.display(),
        kind_word(file.kind),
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
        "  final orientation{}: {} (period {:.3}°); total guaranteed distance {}",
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
        crate::output::distance_text(file.total_guaranteed_distance)
    )?;
    writeln!(
        out,
        "  distances are in {}: {}; step 1 covers starts at least {}° from an unstable equilibrium",
        units,
        file.kind.distance_meaning(),
        crate::output::deg3(file.start_margin_deg)
    )?;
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
            "  holds for fence or jaw angles within {}° of the plan's, a CM within {:.4} {units} \
             and vertices within {:.4} {units} of the part file's",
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

/// The closure limits as JSON: `null` for an unbounded closure.
fn closure_limits_json(l: &pushplan::grasp::PlanLimits) -> serde_json::Value {
    let finite = |x: f64| x.is_finite().then_some(x);
    serde_json::json!({
        "opening": l.opening,
        "critical_closure": finite(l.critical_closure),
        "critical_convergence_deg": l.critical_convergence.map(f64::to_degrees),
        "steps": l.steps.iter().map(|s| serde_json::json!({
            "step": s.index + 1,
            "critical_closure": finite(s.critical_closure),
            "worst_guaranteed_distance": s.worst.and_then(|v| finite(v.guaranteed_distance)),
            "worst_swept_width": s.worst.map(|v| v.swept_width),
        })).collect::<Vec<_>>(),
    })
}
