//! `pushplan locus`: the COR locus of a pushed disk (Peshkin & Sanderson 1985).

use std::io::Write;
use std::process::ExitCode;

use anyhow::{bail, Context};
use pushplan::mechanics::locus::PushGeometry;
use pushplan::mechanics::sample::{sample_cor_points, sample_cors, SupportKind};
use pushplan::mechanics::support::SupportSampler;
use pushplan::render::locus::{locus_svg, MAX_DOTS};
use pushplan::report::locus::{LocusReport, LocusSamples};
use pushplan::{Tolerances, Vec2};

/// Points of the dense boundary that sampled CORs are checked against (whatever `--points`).
const CHECK_POINTS: usize = 4096;

/// The COR locus of a disk pushed at a contact point on an edge: extremes, boundary and a
/// Monte-Carlo check with random support tripods.
#[derive(Debug, clap::Args)]
pub struct LocusArgs {
    /// Disk radius `a` about the CM (the part's circumscribed radius), in [1e-9, 1e9].
    #[arg(long, allow_hyphen_values = true, value_parser = crate::flags::length)]
    pub radius: f64,
    /// Contact point `X,Y` in the CM frame (the pusher moves along +x), coordinates at most
    /// 1e9 in magnitude; one outside the disk of --radius (no part's contact) is computed
    /// with a warning.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub contact: Point,
    /// Angle of the pushed edge (or fence face) from the line of pushing, in degrees, at
    /// most 360000 in magnitude and not parallel to the line of pushing.
    #[arg(
        long = "edge-angle",
        allow_hyphen_values = true,
        value_parser = crate::flags::angle_deg
    )]
    pub edge_angle: f64,
    /// Number of boundary points (rounded up to even), 8 to 1000000; the ceiling takes
    /// about 2 s and 250 MB (the boundary is held, and printed with --json).
    #[arg(long, default_value_t = 256, value_parser = crate::flags::locus_points)]
    pub points: usize,
    /// Number of random support tripods whose CORs are sampled, at most 10000000: they are
    /// streamed (constant memory), about 1 s per million on 2 cores.
    #[arg(long, value_parser = crate::flags::locus_samples)]
    pub samples: Option<usize>,
    /// Seed of the random supports.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub out: crate::flags::OutputArgs,
}

/// A parsed `X,Y`.
#[derive(Debug, Clone, Copy)]
pub struct Point(pub f64, pub f64);

fn parse_point(s: &str) -> Result<Point, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 2 {
        return Err(format!(
            "expected X,Y (two numbers separated by a comma), got {s:?}"
        ));
    }
    let num = |t: &str, which: &str| -> Result<f64, String> {
        let v: f64 = t
            .trim()
            .parse()
            .map_err(|_| format!("{which} of X,Y is not a number: {t:?}"))?;
        if !v.is_finite() || v.abs() > crate::flags::LENGTH_RANGE.1 {
            return Err(format!(
                "{which} of X,Y must be a finite number of magnitude at most {:e}, got {t:?}",
                crate::flags::LENGTH_RANGE.1
            ));
        }
        Ok(v)
    };
    Ok(Point(num(parts[0], "X")?, num(parts[1], "Y")?))
}

/// Runs the command.
pub fn run(args: LocusArgs) -> anyhow::Result<ExitCode> {
    if !args.radius.is_finite() || args.radius <= 0.0 {
        bail!("--radius must be a finite number > 0, got {}", args.radius);
    }
    if !args.edge_angle.is_finite() {
        bail!(
            "--edge-angle must be a finite number of degrees, got {}",
            args.edge_angle
        );
    }
    if args.points < 8 {
        bail!("--points must be at least 8, got {}", args.points);
    }
    let tol = Tolerances::default();
    let near_parallel = crate::flags::MIN_FENCE_ANGLE_DEG.to_radians().sin();
    let sin = args.edge_angle.to_radians().sin().abs();
    if sin > 0.0 && sin < near_parallel {
        crate::output::warn_line(format_args!(
            "warning: --edge-angle {}° is within {}° of the line of pushing: the locus reaches \
             far beyond the disk (its extent grows like 1/sin α)",
            args.edge_angle,
            crate::flags::MIN_FENCE_ANGLE_DEG,
        ));
    }
    let c = Vec2::new(args.contact.0, args.contact.1);
    if c.norm() > args.radius * (1.0 + tol.length) {
        crate::output::warn_line(format_args!(
            "warning: --contact {},{} lies outside the disk of --radius {} ({:.6} from the \
             CM): no part of that circumscribed radius touches the pusher there; the locus is \
             computed for the geometry as given",
            args.contact.0,
            args.contact.1,
            args.radius,
            c.norm()
        ));
    }
    let g = PushGeometry::new(args.radius, c, args.edge_angle.to_radians()).map_err(|e| {
        anyhow::anyhow!(
            "invalid --radius, --contact or --edge-angle: {}",
            crate::output::mechanics_message(&e)
        )
    })?;
    let boundary = match g.lever(&tol) {
        Some(_) => Some(
            g.boundary(args.points, &tol)
                .context("computing the boundary")?,
        ),
        None => None,
    };
    let slowest = match &boundary {
        Some(b) => Some(
            b.slowest_rotation()
                .context("computing the slowest rotation")?,
        ),
        None => None,
    };
    let mut out = LocusReport::new(
        &g,
        (args.radius, c, args.edge_angle),
        boundary.as_ref(),
        slowest.as_ref(),
        &tol,
    );
    let sampler = SupportSampler::disk(args.radius)?;
    let mut dots = Vec::new();
    if let Some(m) = args.samples {
        let samples = match g.lever(&tol) {
            Some(_) => {
                let check = g
                    .boundary(CHECK_POINTS.max(args.points), &tol)
                    .context("computing the check boundary")?;
                let st = sample_cors(
                    &g,
                    &check,
                    &sampler,
                    SupportKind::Tripod,
                    m,
                    args.seed,
                    &tol,
                )
                .context("sampling CORs")?;
                LocusSamples::tripods(args.seed, &st)
            }
            None => LocusSamples::translation(args.seed, m),
        };
        out.samples = Some(samples);
        if args.out.svg.is_some() && g.lever(&tol).is_some() {
            dots = sample_cor_points(
                &g,
                &sampler,
                SupportKind::Tripod,
                m.min(MAX_DOTS),
                args.seed,
                &tol,
            )
            .context("sampling CORs for the picture")?;
        }
    }
    if let Some(path) = &args.out.svg {
        let svg = locus_svg(&g, boundary.as_ref(), &dots, &tol);
        crate::output::write_output(path, svg.as_bytes(), "--svg")?;
        if crate::output::is_stdout(path) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let mut o = crate::output::stdout();
    let printed = if args.out.json {
        crate::output::print_json(&mut o, &out)
    } else {
        print_table(&mut o, &out)
    };
    printed
        .and_then(|()| o.flush())
        .context("writing to stdout")?;
    Ok(ExitCode::SUCCESS)
}

/// A closed form of the table: `— (at infinity)` where there is none.
fn closed(x: Option<f64>) -> String {
    x.map_or_else(|| "— (at infinity)".to_string(), |v| format!("{v:.6}"))
}

fn print_table(o: &mut impl Write, v: &LocusReport) -> std::io::Result<()> {
    writeln!(o, "COR locus of a pushed disk (Peshkin & Sanderson 1985)")?;
    writeln!(o, "  {:<34} {}", "rotation", v.rotation)?;
    writeln!(o, "  {:<34} {}", "α·c", closed(finite(v.alpha_dot_c)))?;
    writeln!(o, "  {:<34} {}", "r_min (eq. 31)", closed(v.r_min))?;
    writeln!(o, "  {:<34} {}", "r_tip = a²/(α·c)", closed(v.r_tip))?;
    writeln!(
        o,
        "  {:<34} {}",
        "tip polar angle (deg)",
        closed(v.tip_angle_deg)
    )?;
    writeln!(
        o,
        "  {:<34} {}",
        "radius of curvature at tip",
        closed(v.tip_radius_of_curvature)
    )?;
    writeln!(
        o,
        "  {:<34} {}",
        "radius of curvature at r_min (eq. 34)",
        closed(v.min_radius_of_curvature)
    )?;
    writeln!(
        o,
        "  {:<34} {}",
        "disk crossing angles (deg, eq. 32)",
        v.disk_crossing_angles_deg.map_or_else(
            || closed(None),
            |a| a
                .iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    )?;
    writeln!(
        o,
        "  {:<34} {}",
        "farthest boundary point",
        closed(v.boundary_max_distance)
    )?;
    if let Some(s) = &v.slowest_rotation {
        writeln!(
            o,
            "  {:<34} {:.6} rad per unit push (lever arm {:.6})",
            "slowest rotation", s.rate_rad_per_unit_push, s.lever_arm
        )?;
    }
    match &v.samples {
        Some(LocusSamples::Tripods(s)) => writeln!(
            o,
            "  {:<34} {} CORs, {} outside (tolerance {:.2e}), farthest {}",
            "random tripods",
            s.count,
            s.outside,
            finite(s.outside_tolerance).unwrap_or(0.0),
            finite(s.max_distance).map_or_else(|| "— (translation)".into(), |d| format!("{d:.6}"))
        )?,
        Some(LocusSamples::Translation(s)) => writeln!(
            o,
            "  {:<34} {} CORs, {} outside (tolerance —), farthest — (translation)",
            "random tripods", s.count, s.outside
        )?,
        None => {}
    }
    Ok(())
}

/// `x` when finite (JSON's numbers), else `None`.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}
