//! `pushplan plan fences PART.ron --belt-width W [--fence-min-angle DEG] [--fence-max-angle
//! DEG] [--entry X0,X1] [--fence-sim-passes N] [-o FILE] [--json] [--svg FILE]`: design
//! conveyor fences, verify them (exact replay and belt simulation), write the design file;
//! and `pushplan verify` of a design file ([`verify`]).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use pushplan::fences::{DesignOptions, FenceDesign, FenceError};
use pushplan::job::fences::{DesignJobError, FenceJob};
use pushplan::Tolerances;

use crate::output::{check_one_stdout, is_stdout, write_output};

/// The header of design files written by the command line.
pub const HEADER: &str = "pushplan fence design: verified by exact replay (windows included) and \
by a belt simulation.\nRegenerate with `pushplan plan fences`; check with `pushplan verify`.";

/// Design fences over a conveyor belt that leave a part in one orientation from any
/// orientation on entry, each long enough by the exact alignment bound; verify by exact
/// replay and a belt simulation before writing.
///
/// Exit status: 0 design found and verified, 1 no design fits (the reason says what would:
/// the smallest belt width or the angle range), 2 error.
#[derive(Debug, clap::Args)]
#[command(mut_arg("belt_width", |a| a.required(true)))]
pub struct FencesArgs {
    /// The part file (RON).
    pub part: PathBuf,
    /// Width of the belt between its rails, in the part's units.
    #[arg(long, value_name = "W", value_parser = crate::flags::length)]
    pub belt_width: Option<f64>,
    #[command(flatten)]
    pub belt: crate::flags::BeltArgs,
    #[command(flatten)]
    pub tolerances: crate::flags::ToleranceArgs,
    /// Ignored: fence angles are searched exactly over their critical values, not on a
    /// grid (kept so that old scripts run).
    #[arg(long, value_name = "DEG", hide = true)]
    pub angle_step: Option<f64>,
    /// Seed of the simulation.
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub seed: u64,
    /// Write the design file (RON) to FILE (`-`: stdout, no table).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    // The design as JSON; a picture of the belt, rails, fences and the part at first
    // contact, flush and leaving each fence.
    #[command(flatten)]
    pub out: crate::flags::OutputArgs,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

/// Runs `pushplan plan fences`.
pub fn run(args: &FencesArgs) -> anyhow::Result<ExitCode> {
    check_one_stdout(
        args.out.json,
        &[
            ("-o", args.output.as_deref()),
            ("--svg", args.out.svg.as_deref()),
        ],
    )?;
    crate::output::check_outputs_apart(
        &[("part file", &args.part)],
        &[
            ("-o", args.output.as_deref()),
            ("--svg", args.out.svg.as_deref()),
        ],
    )?;
    args.tolerances.check()?;
    anyhow::ensure!(
        args.tolerances.angle_tol < 10.0,
        "--angle-tol must be below 10 degrees for fences, got {}",
        args.tolerances.angle_tol
    );
    if args.angle_step.is_some() {
        crate::output::warn_line(format_args!(
            "--angle-step is ignored: fence angles are searched over their critical values"
        ));
    }
    let tol = Tolerances::default();
    let part = args.dxf.load(&args.part, &tol)?;
    let width = args
        .belt_width
        .expect("clap requires --belt-width of plan fences");
    let belt = args.belt.belt(width)?;
    let part_tolerances = args.tolerances.part_tolerances(&part)?;
    let opts = DesignOptions {
        angle_tolerance: args.tolerances.angle_tol.to_radians(),
        tail_end: args.belt.tail_end(),
        part_tolerances: Some(part_tolerances),
        sim_seed: args.seed,
        sim_passes: args.belt.sim_passes(),
        ..DesignOptions::default()
    };
    let job = FenceJob {
        design: opts,
        ..FenceJob::new(belt)
    };
    let d = match job.plan(&part) {
        Ok(d) => d,
        Err(DesignJobError::NoDesign { reason, .. }) => {
            crate::output::warn_line(format_args!(
                "{}: no fence design: {reason}",
                args.part.display()
            ));
            return Ok(ExitCode::from(1));
        }
        Err(DesignJobError::Design(e @ FenceError::InvalidBelt { .. })) => {
            return Err(crate::flags::belt_error(e))
        }
        Err(DesignJobError::Design(e)) => {
            anyhow::bail!("designing fences for {}: {e}", args.part.display())
        }
    };
    if let Some(svg) = &args.out.svg {
        let text = pushplan::render::fences::design_svg(&part, &d, &tol);
        write_output(svg, text.as_bytes(), "--svg")?;
        if is_stdout(svg) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    if let Some(out) = &args.output {
        let text = job.render(&d, HEADER)?;
        write_output(out, text.as_bytes(), "-o")?;
        if is_stdout(out) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    print(args, &d).map_err(|e| anyhow::Error::new(e).context("writing to stdout"))?;
    Ok(ExitCode::SUCCESS)
}

fn print(args: &FencesArgs, d: &FenceDesign) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    if args.out.json {
        return crate::output::print_json(&mut out, d);
    }
    print_table(&mut out, d, &args.part.display().to_string())?;
    if let Some(o) = &args.output {
        writeln!(out, "  wrote {}", o.display())?;
    }
    if let Some(o) = &args.out.svg {
        writeln!(out, "  drew {}", o.display())?;
    }
    out.flush()
}

/// The exit windows of a fence, the first few of them when there are many (a part with a
/// large symmetry has one per congruent edge).
fn windows_text(w: &[(f64, f64)]) -> String {
    const SHOWN: usize = 6;
    let mut t: Vec<String> = w
        .iter()
        .take(SHOWN)
        .map(|w| format!("{:.2}..{:.2}", w.0, w.1))
        .collect();
    if w.len() > SHOWN {
        t.push(format!("… ({} in all)", w.len()));
    }
    t.join(", ")
}

/// The table of a design (also used by `verify`).
pub fn print_table(out: &mut impl Write, d: &FenceDesign, source: &str) -> std::io::Result<()> {
    let u = crate::output::shown(&d.units);
    writeln!(
        out,
        "part {} ({source}): {} fence{} on a belt {} {u} wide, {:.3} {u} long (entry lane {}..{})",
        crate::output::shown(&d.part),
        d.fences.len(),
        if d.fences.len() == 1 { "" } else { "s" },
        d.belt_width,
        d.belt_length,
        d.entry.0,
        d.entry.1
    )?;
    writeln!(
        out,
        "  {:>5}  {:>5}  {:>9}  {:>14}  {:>10}  {:>10}  {:>19}  {:>10}  {:>25}  exit windows (deg)",
        "fence",
        "rail",
        "angle_deg",
        "push_angle_deg",
        "position",
        "length",
        "guaranteed_distance",
        "margin_deg",
        "tail (length, to end_deg)"
    )?;
    for (i, f) in d.fences.iter().enumerate() {
        writeln!(
            out,
            "  {:>5}  {:>5}  {:>9.3}  {:>14.3}  {:>10.3}  {:>10.3}  {:>19.4}  {:>10}  {:>25}  {}",
            i + 1,
            f.side.name(),
            f.angle_deg,
            f.push_angle_deg,
            f.position,
            f.length,
            f.guaranteed_distance,
            crate::output::opt_deg(f.margin_deg),
            f.tail.as_ref().map_or_else(
                || "straight".to_string(),
                |t| format!(
                    "{:.3}, to {}°",
                    t.length,
                    crate::output::deg3(t.end_angle_deg)
                )
            ),
            windows_text(&f.exit_window_deg)
        )?;
    }
    writeln!(
        out,
        "  final orientation{}: {} (period {:.3}°), each the middle of the window the part \
         leaves the design in, {}° wide",
        if d.final_orientations_deg.len() == 1 {
            ""
        } else {
            "s"
        },
        d.final_orientations_deg
            .iter()
            .map(|t| format!("{}°", crate::output::deg3(*t)))
            .collect::<Vec<_>>()
            .join(", "),
        d.period_deg,
        crate::output::deg3(d.final_window_deg)
    )?;
    if d.symmetry_slack_deg > 0.0 {
        writeln!(
            out,
            "  near-symmetric: the part's copies differ by up to {:.3e}°, so it is oriented \
             modulo {:.3}° to within that (every margin keeps it too)",
            d.symmetry_slack_deg, d.period_deg
        )?;
    }
    writeln!(
        out,
        "  tolerances: fence angles ±{}°, CM {} {u}, vertices {} {u} (angle allowance {}°): \
         each exit window is widened by the angle tolerance at its flush end and keeps more \
         than {}° from every breakpoint of the next fence",
        crate::output::deg3(d.angle_tolerance_deg),
        d.cm_tolerance,
        d.vertex_tolerance,
        crate::output::deg3(d.angle_allowance_deg),
        crate::output::deg3(d.angle_tolerance_deg + d.angle_allowance_deg)
    )?;
    writeln!(
        out,
        "  distances are belt travel in {u}: the COR-locus bound over every part within the CM \
         and vertex tolerances and every face angle within the angle tolerance; fence 1 \
         covers starts at least {}° from an unstable equilibrium of the fence as set",
        crate::output::deg3(d.start_margin_deg)
    )?;
    let v = &d.verification;
    let s = &v.simulation;
    writeln!(
        out,
        "  verified: exact replay of {} classes, smallest window margin {}°; belt simulation \
         (seed {}): {} passes, {} failures, travel ≤ {:.4} of guaranteed, exit turn ≤ {:.3}° \
         ({:.5} of its bound)",
        v.classes_checked,
        crate::output::opt_deg(v.min_margin_deg),
        s.seed,
        s.passes,
        s.failures,
        s.max_travel_ratio,
        s.max_exit_turn_deg,
        s.max_exit_turn_ratio
    )
}
