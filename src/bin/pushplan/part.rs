//! `pushplan part PART.ron [--json] [--svg FILE]`: load, validate and analyse a part.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use pushplan::analysis::{PartAnalysis, PartSummary, PlanOutcome, PlanVerdict};
use pushplan::Tolerances;

use crate::output::{check_one_stdout, is_stdout, write_output};

/// Show a part's hull, CM, circumscribed disk, stable edges, symmetry, its push and
/// squeeze functions, and what `pushplan plan KIND` gives for each plan kind.
#[derive(Debug, clap::Args)]
pub struct PartArgs {
    /// The part file (RON).
    pub part: PathBuf,
    // The analysis as JSON (part frame); a picture of the part and its radius and width
    // functions.
    #[command(flatten)]
    pub out: crate::flags::OutputArgs,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

/// Runs the command.
pub fn run(args: &PartArgs) -> anyhow::Result<ExitCode> {
    check_one_stdout(args.out.json, &[("--svg", args.out.svg.as_deref())])?;
    crate::output::check_outputs_apart(
        &[("part file", &args.part)],
        &[("--svg", args.out.svg.as_deref())],
    )?;
    let tol = Tolerances::default();
    let part = args.dxf.load(&args.part, &tol)?;
    let analysis = PartAnalysis::new(&part, &tol);
    if let Some(svg) = &args.out.svg {
        let text = pushplan::render::part::part_svg(&part, &analysis, &tol);
        write_output(svg, text.as_bytes(), "--svg")?;
        if is_stdout(svg) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let summary = analysis.summary(&part, pushplan::job::verdict::plan_verdicts(&part));
    print(args, &summary).map_err(|e| anyhow::Error::new(e).context("writing to stdout"))?;
    Ok(ExitCode::SUCCESS)
}

fn print(args: &PartArgs, summary: &PartSummary) -> std::io::Result<()> {
    let mut out = crate::output::stdout();
    if args.out.json {
        crate::output::print_json(&mut out, summary)?;
    } else {
        writeln!(
            out,
            "part {} ({})",
            crate::output::shown(&summary.name),
            args.part.display()
        )?;
        writeln!(
            out,
            "  vertices {}, hull vertices {}, area {:.4} {u}², CM ({:.4}, {:.4}){}, radius a {:.4} {u}",
            summary.vertex_count,
            summary.hull_vertex_count,
            summary.area,
            summary.center_of_mass[0],
            summary.center_of_mass[1],
            if summary.center_of_mass_given { " given" } else { " (centroid)" },
            summary.radius,
            u = crate::output::shown(&summary.units)
        )?;
        writeln!(
            out,
            "  symmetry order {}, push period {:.3}°, squeeze period {:.3}°",
            summary.symmetry_order, summary.push_period_deg, summary.squeeze_period_deg
        )?;
        writeln!(out, "  push-stable edges ({}):", summary.stable_edges.len())?;
        for e in &summary.stable_edges {
            writeln!(
                out,
                "    vertices {}-{}: normal {:.3}°, height {:.4}, margin {:.4} ({:.3}°), capture [{:.3}°, {:.3}°]",
                e.vertices[0],
                e.vertices[1],
                e.normal_angle_deg,
                e.height,
                e.margin,
                e.angular_margin_deg,
                e.capture_range_deg[0],
                e.capture_range_deg[1]
            )?;
        }
        writeln!(
            out,
            "  squeeze-stable orientations ({}):",
            summary.squeeze_stable.len()
        )?;
        for q in &summary.squeeze_stable {
            writeln!(
                out,
                "    normal {:.3}°, width {:.4}, capture [{:.3}°, {:.3}°]",
                q.normal_angle_deg, q.width, q.capture_range_deg[0], q.capture_range_deg[1]
            )?;
        }
        for (kind, k) in [
            ("push", &summary.push_knife_edges),
            ("squeeze", &summary.squeeze_knife_edges),
        ] {
            if !k.is_empty() {
                writeln!(
                    out,
                    "  {kind}: {} knife edge(s) within the CM tolerance {:.4} {}: the part may \
                     stop on such an edge or go on past it; first: hull edge {}, normal {:.3}°",
                    k.len(),
                    summary.cm_tolerance,
                    crate::output::shown(&summary.units),
                    k[0].hull_edge,
                    k[0].normal_angle_deg
                )?;
            }
        }
        writeln!(out, "  plans (`pushplan plan KIND` with its defaults):")?;
        for v in &summary.plans {
            writeln!(out, "    {}: {}", v.kind, verdict_text(v, &summary.units))?;
        }
        for (kind, c) in [
            ("push", &summary.push_coverage),
            ("squeeze", &summary.squeeze_coverage),
        ] {
            writeln!(
                out,
                "  {kind} plans' step 1, distance against coverage (the starts at least the \
                 margin from an unstable equilibrium; bounds within the CM tolerance):"
            )?;
            for r in &c.rows {
                writeln!(
                    out,
                    "    margin {:>9}°: covers {:>10}, guaranteed distance {}",
                    if r.start_margin_deg < 0.01 {
                        format!("{:.3e}", r.start_margin_deg)
                    } else {
                        format!("{:.3}", r.start_margin_deg)
                    },
                    crate::plan::percent(r.start_coverage),
                    r.guaranteed_distance
                        .map_or_else(|| "unbounded".into(), crate::output::distance_text)
                )?;
            }
            if let Some(why) = &c.refused {
                writeln!(out, "    no {kind} plan: {why}")?;
            }
        }
        writeln!(out, "  geometry hash {}", summary.geometry_hash)?;
    }
    out.flush()
}

/// One plan kind's verdict in words.
fn verdict_text(v: &PlanVerdict, units: &str) -> String {
    let reason = || crate::output::shown(v.reason.as_deref().unwrap_or(""));
    match v.outcome {
        PlanOutcome::Planned => {
            let n = v.steps.unwrap_or(0);
            let finals = v
                .final_orientations_deg
                .iter()
                .map(|t| format!("{}°", crate::output::deg3(*t)))
                .collect::<Vec<_>>()
                .join(", ");
            let mut t = format!(
                "{n} step{}, total guaranteed distance {} {}, final orientation{} {finals}",
                if n == 1 { "" } else { "s" },
                crate::output::distance_text(v.total_guaranteed_distance.unwrap_or(f64::NAN)),
                crate::output::shown(units),
                if v.final_orientations_deg.len() == 1 {
                    ""
                } else {
                    "s"
                },
            );
            if !v.knife_normals_deg.is_empty() {
                t.push_str(&format!(
                    "; branches at the knife edges (normals {})",
                    v.knife_normals_deg
                        .iter()
                        .map(|n| format!("{}°", crate::output::deg3(*n)))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            t
        }
        PlanOutcome::NoPlan => format!("no plan exists: {}", reason()),
        PlanOutcome::Error => format!("error: {}", reason()),
    }
}
