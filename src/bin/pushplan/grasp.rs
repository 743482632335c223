//! `pushplan grasp PART.ron --opening W (--convergence DEG | --speed-ratio R | --closure K)
//! [--orientation DEG] [--range FROM,TO] [--slant DEG] [--json] [--svg FILE]`: for which
//! initial orientations a closing gripper is guaranteed to align the part on the jaw that
//! touches first before the other jaw arrives.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use pushplan::grasp::tolerance::TolerantGrasp;
use pushplan::grasp::{Closure, GuaranteedRange, Requirement, Verdict};
use pushplan::report::grasp::{GraspReport, GraspRequest, VerdictReport};
use pushplan::Tolerances;

use crate::output::{check_one_stdout, deg3, distance_text, is_stdout, write_output};

/// Whether a gripper closing on a part is guaranteed to turn it flush against the jaw that
/// touches it first before the other jaw arrives (frictionless parallel jaws, any support
/// distribution). The pushing jaw advances along world 90° (from below); orientations are
/// world orientations of the part.
///
/// Exit status: 0 the orientation or range asked for is guaranteed (or, without one, some
/// orientation is), 1 it is not, 2 error.
#[derive(Debug, clap::Args)]
#[command(group(
    clap::ArgGroup::new("rate").required(true).args(["convergence", "speed_ratio", "closure"])
))]
pub struct GraspArgs {
    /// The part file (RON).
    pub part: PathBuf,
    /// The jaws' opening at first contact, in the part's units (1e-9 to 1e9).
    #[arg(long, value_name = "W", value_parser = crate::flags::length)]
    pub opening: f64,
    /// The hinge grasp: both jaws move at the same speed, the pushing jaw head-on, the
    /// other converging on the part at DEG to the jaw faces (0 to 90): closure 1 + sin DEG.
    #[arg(long, value_name = "DEG", value_parser = convergence_deg)]
    pub convergence: Option<f64>,
    /// A gripper translating along the jaw normal while each jaw closes at R times its
    /// speed (0 to 1e6): closure 2R/(1 + R).
    #[arg(long, value_name = "R", value_parser = ratio)]
    pub speed_ratio: Option<f64>,
    /// The closure ratio itself: the jaws' separation shrinks by K per unit of the pushing
    /// jaw's normal advance (0 to 1e6).
    #[arg(long, value_name = "K", value_parser = ratio)]
    pub closure: Option<f64>,
    /// The verdict for one initial world orientation (degrees).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true, value_parser = crate::flags::angle_deg)]
    pub orientation: Option<f64>,
    /// The fastest closure and the smallest opening that guarantee every initial world
    /// orientation from FROM to TO degrees (counter-clockwise, less than a turn).
    #[arg(long, value_name = "FROM,TO", allow_hyphen_values = true, value_parser = range_deg)]
    pub range: Option<(f64, f64)>,
    /// The angle between the pushing jaw's motion and its face, degrees (1 to 179; 90:
    /// head-on). The guaranteed normal push does not depend on it; the advance along the
    /// jaw's motion is the normal push over sin(slant).
    #[arg(long, value_name = "DEG", default_value_t = 90.0, value_parser = crate::flags::fence_angle_deg)]
    pub slant: f64,
    // The result as JSON; a picture of the part between the jaws at first contact and
    // aligned, and the guaranteed ranges on a circle of orientations.
    #[command(flatten)]
    pub out: crate::flags::OutputArgs,
    #[command(flatten)]
    pub tolerances: crate::flags::ToleranceArgs,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

/// The largest `--closure` and `--speed-ratio`: a closure of 10⁶ already leaves a
/// micrometre of push per metre of opening.
const MAX_RATIO: f64 = 1e6;

fn ratio(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a number: {s:?}"))?;
    if !(v.is_finite() && (0.0..=MAX_RATIO).contains(&v)) {
        return Err(format!(
            "must be a ratio between 0 and {MAX_RATIO:e}, got {s}"
        ));
    }
    Ok(v)
}

fn convergence_deg(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a number: {s:?}"))?;
    if !(v.is_finite() && (0.0..=90.0).contains(&v)) {
        return Err(format!(
            "must be an angle between 0 and 90 degrees (from the jaw faces), got {s}"
        ));
    }
    Ok(v)
}

fn range_deg(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("must be FROM,TO in degrees, got {s:?}"))?;
    let from = crate::flags::angle_deg(a)?;
    let to = crate::flags::angle_deg(b)?;
    let span = to - from;
    if !(0.0..360.0).contains(&span) {
        return Err(format!(
            "TO must be at least FROM and less than a turn beyond it (counter-clockwise), got {s}"
        ));
    }
    Ok((from, to))
}

/// Runs the command.
pub fn run(args: &GraspArgs) -> anyhow::Result<ExitCode> {
    check_one_stdout(args.out.json, &[("--svg", args.out.svg.as_deref())])?;
    crate::output::check_outputs_apart(
        &[("part file", &args.part)],
        &[("--svg", args.out.svg.as_deref())],
    )?;
    args.tolerances.check()?;
    let tol = Tolerances::default();
    let part = args.dxf.load(&args.part, &tol)?;
    let (closure, model_name, value) = match (args.convergence, args.speed_ratio, args.closure) {
        (Some(g), _, _) => (Closure::Convergence(g.to_radians()), "convergence_deg", g),
        (_, Some(r), _) => (Closure::SpeedRatio(r), "speed_ratio", r),
        (_, _, Some(k)) => (Closure::Ratio(k), "closure", k),
        _ => anyhow::bail!("one of --convergence, --speed-ratio, --closure is required"),
    };
    let closure = closure
        .checked()
        .map_err(|e| anyhow::anyhow!("{}", crate::output::mechanics_message(&e)))?;
    let kappa = closure.kappa();
    let slant = args.slant.to_radians();
    let tols = args.tolerances.part_tolerances(&part)?;
    let angle_tol = args.tolerances.angle_tol.to_radians();
    let grasp = TolerantGrasp::new(&part, slant, angle_tol, &tols, &tol)
        .map_err(|e| anyhow::anyhow!("--slant: {}", crate::output::mechanics_message(&e)))?;
    let model = &grasp.model;
    let ranges = grasp.ranges(args.opening, kappa);
    let verdict = args
        .orientation
        .map(|o| grasp.verdict(o.to_radians(), args.opening, kappa, &ranges));
    let requirement = args
        .range
        .map(|(a, b)| grasp.requirement(a.to_radians(), (b - a).to_radians(), args.opening, kappa));
    if let Some(svg) = &args.out.svg {
        let text = pushplan::render::grasp::grasp_svg(
            model,
            args.opening,
            kappa,
            &ranges,
            verdict.as_ref(),
            args.convergence.map(f64::to_radians),
        );
        write_output(svg, text.as_bytes(), "--svg")?;
        if is_stdout(svg) {
            return Ok(exit(&ranges, verdict.as_ref(), requirement.as_ref()));
        }
    }
    let request = GraspRequest {
        opening: args.opening,
        closure: (model_name, value, kappa),
        slant_deg: args.slant,
        angle_tolerance_deg: args.tolerances.angle_tol,
        part_tolerances: tols,
        range_deg: args.range,
    };
    let report = GraspReport::new(
        &part,
        &request,
        &ranges,
        verdict.as_ref(),
        requirement.as_ref(),
    );
    print(args, &report, closure.is_hinge()).context("writing to stdout")?;
    Ok(exit(&ranges, verdict.as_ref(), requirement.as_ref()))
}

fn exit(ranges: &[GuaranteedRange], v: Option<&Verdict>, r: Option<&Requirement>) -> ExitCode {
    let ok = match (v, r) {
        (None, None) => !ranges.is_empty(),
        _ => v.is_none_or(|v| v.guaranteed) && r.is_none_or(|r| r.guaranteed),
    };
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn end_text(e: pushplan::grasp::RangeEnd) -> &'static str {
    match e {
        pushplan::grasp::RangeEnd::Closure => "closure",
        pushplan::grasp::RangeEnd::Opening => "opening",
        pushplan::grasp::RangeEnd::UnstableEquilibrium => "unstable equilibrium",
        pushplan::grasp::RangeEnd::KnifeEdge => "knife edge",
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "unbounded".into(), |v| format!("{v:.4}"))
}

fn print(args: &GraspArgs, j: &GraspReport, hinge: bool) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    if args.out.json {
        return crate::output::print_json(&mut out, j);
    }
    let u = crate::output::shown(&j.units);
    writeln!(
        out,
        "grasp {} ({})",
        crate::output::shown(&j.part),
        args.part.display()
    )?;
    writeln!(
        out,
        "  opening {:.4} {u}, closure ratio κ = {:.6} ({} = {}), pushing jaw along {}°, slant {}°",
        j.opening,
        j.closure.kappa,
        j.closure.model,
        j.closure.value,
        j.jaw_direction_deg,
        j.slant_deg
    )?;
    writeln!(
        out,
        "  holds for a jaw within {}° of its angle, a CM within {:.4} {u} and vertices within \
         {:.4} {u} of the part file's",
        deg3(j.angle_tolerance_deg),
        j.cm_tolerance,
        j.vertex_tolerance
    )?;
    writeln!(
        out,
        "  guaranteed ranges ({}, {:.3}° in all):",
        j.ranges.len(),
        j.guaranteed_measure_deg
    )?;
    for r in &j.ranges {
        writeln!(
            out,
            "    [{}°, {}°] → aligned at {}° (stable normal {}°); ends: {} / {}",
            deg3(r.from_deg),
            deg3(r.to_deg),
            deg3(r.aligned_deg),
            deg3(r.stable_normal_deg),
            end_text(r.from_end),
            end_text(r.to_end)
        )?;
    }
    if j.ranges.is_empty() {
        writeln!(
            out,
            "    none: the opening is at most the part's width in every flush pose, or the \
             closure is too fast for every start"
        )?;
    }
    let verdict = |out: &mut crate::output::Stdout, v: &VerdictReport| -> std::io::Result<()> {
        writeln!(
            out,
            "    {}°: {}; guaranteed push D {}, available push {}, critical closure κ* {}{}; \
             widths {:.4} at contact, {:.4} swept{}",
            deg3(v.orientation_deg),
            if v.guaranteed {
                "guaranteed"
            } else {
                "NOT guaranteed"
            },
            distance_text(v.guaranteed_distance.unwrap_or(f64::INFINITY)),
            opt(v.available_push),
            opt(v.critical_closure),
            if hinge {
                format!(
                    ", critical convergence γ* {}",
                    v.critical_convergence_deg.map_or_else(
                        || "none (even 0° closes too fast)".into(),
                        |g| format!("{g:.3}°")
                    )
                )
            } else {
                String::new()
            },
            v.start_width,
            v.swept_width,
            match v.doubt {
                Some(pushplan::grasp::Doubt::KnifeEdge) => {
                    " (passes a knife edge: the part may stop there or go on)".to_string()
                }
                Some(pushplan::grasp::Doubt::UnstableEquilibrium) => {
                    " (at an unstable equilibrium: the part may turn either way)".to_string()
                }
                Some(pushplan::grasp::Doubt::Tolerance) => {
                    " (guaranteed for the nominal jaw and part only: within the angle \
                     tolerance plus the breakpoints' movement of a range's end)"
                        .to_string()
                }
                None => String::new(),
            }
        )
    };
    if let Some(v) = &j.verdict {
        writeln!(out, "  orientation:")?;
        verdict(&mut out, v)?;
    }
    if let Some(r) = &j.range {
        writeln!(
            out,
            "  range [{}°, {}°]: {}",
            deg3(r.from_deg),
            deg3(r.to_deg),
            if r.guaranteed {
                "guaranteed"
            } else {
                "NOT guaranteed"
            }
        )?;
        if let Some(reason) = &r.reason {
            writeln!(out, "    no closure guarantees it: {reason}")?;
        } else {
            writeln!(
                out,
                "    fastest closure κ {} for opening {:.4}{}; smallest opening {} for κ = {:.6}",
                opt(r.critical_closure),
                j.opening,
                if hinge {
                    format!(
                        " (convergence γ ≤ {})",
                        r.critical_convergence_deg
                            .map_or_else(|| "none".into(), |g| format!("{g:.3}°"))
                    )
                } else {
                    String::new()
                },
                opt(r.min_opening),
                j.closure.kappa
            )?;
        }
        for v in &r.ends {
            verdict(&mut out, v)?;
        }
    }
    out.flush()
}
