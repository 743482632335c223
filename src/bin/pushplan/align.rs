//! `pushplan align`: the orientation a part reaches against a fence, and the guaranteed fence
//! advance (paper's closed forms, exact bound) checked by simulation with random supports.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use pushplan::mechanics::align::{
    align, disk_exact_bound, orientation_after, psi_facing_fence, AdvanceBound,
};
use pushplan::mechanics::align_stats::{
    simulate_disk_advances, simulate_part_advances, AdvanceStats, SimRequest,
};
use pushplan::mechanics::distance::DiskFence;
use pushplan::mechanics::push::push_function;
use pushplan::render::align::{align_svg, AlignPicture};
use pushplan::report::align::{
    disk_picture, part_picture, AlignReport, AlignRequest, DiskAlignment, DiskRequest,
    PartAlignment, SimulatedAdvances,
};
use pushplan::{angle, Tolerances};

/// The stable orientation a part reaches against a straight frictionless fence and the
/// guaranteed fence advance to reach it, checked by simulating random supports. Part mode:
/// `pushplan align PART.ron --orientation DEG`; disk mode (the paper's section 6 geometry):
/// `pushplan align --disk --radius A --contact-distance C --edge-angle DEG --from DEG --to DEG`.
#[derive(Debug, clap::Args)]
pub struct AlignArgs {
    /// The part file (RON); omit with --disk.
    pub part: Option<PathBuf>,
    /// The part's world orientation, degrees (counter-clockwise rotation of the part frame),
    /// at most 360000 in magnitude.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::flags::angle_deg)]
    pub orientation: Option<f64>,
    /// The fence's world direction of motion, degrees, at most 360000 in magnitude.
    #[arg(
        long = "push-angle",
        default_value_t = 0.0,
        allow_hyphen_values = true,
        value_parser = crate::flags::angle_deg
    )]
    pub push_angle: f64,
    /// The fence face's angle from its line of motion, degrees, in [1, 179]; 90 is
    /// perpendicular (head-on). The advance grows like 1/sin α: within 1° of the line of
    /// motion it is 57 times the head-on one, and a real fence would let the part slide.
    #[arg(
        long = "fence-angle",
        default_value_t = 90.0,
        allow_hyphen_values = true,
        value_parser = crate::flags::fence_angle_deg
    )]
    pub fence_angle: f64,
    /// Number of simulated supports (random tripods, corner tripods; in disk mode also
    /// diametral dipods). 0 skips the simulation; at most 100000, which takes 30 s (disk) to
    /// a minute (a 1000-vertex part) on 2 cores, and about 0.9 GB with --svg (each
    /// support's curve is recorded, about 9 KB).
    #[arg(long, default_value_t = 1000, value_parser = crate::flags::align_samples)]
    pub samples: usize,
    /// Seed of the random supports.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub out: crate::flags::OutputArgs,
    /// The paper's disk geometry instead of a part.
    #[arg(long)]
    pub disk: bool,
    /// Disk mode: radius `a` of the disk about the CM, in [1e-9, 1e9].
    #[arg(long, allow_hyphen_values = true, value_parser = crate::flags::length)]
    pub radius: Option<f64>,
    /// Disk mode: distance `c` of the contact corner from the CM, greater than 0 and at
    /// most the radius: in (0, a].
    #[arg(
        long = "contact-distance",
        allow_hyphen_values = true,
        value_parser = crate::flags::positive_distance
    )]
    pub contact_distance: Option<f64>,
    /// Disk mode: the fence face's angle `α` from the line of motion, degrees, in [1, 179]
    /// (as --fence-angle).
    #[arg(
        long = "edge-angle",
        allow_hyphen_values = true,
        value_parser = crate::flags::fence_angle_deg
    )]
    pub edge_angle: Option<f64>,
    /// Disk mode: start angle `β` (degrees) of the CM seen from the contact, at most 360000
    /// in magnitude.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::flags::angle_deg)]
    pub from: Option<f64>,
    /// Disk mode: end angle `β` (degrees), at most 360000 in magnitude.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::flags::angle_deg)]
    pub to: Option<f64>,
    #[command(flatten)]
    pub dxf: crate::flags::DxfArgs,
}

fn finite(name: &str, v: f64) -> anyhow::Result<f64> {
    if !v.is_finite() {
        bail!("{name} must be a finite number, got {v}");
    }
    Ok(v)
}

fn need(name: &str, v: Option<f64>) -> anyhow::Result<f64> {
    finite(name, v.with_context(|| format!("--disk needs {name}"))?)
}

/// Simulated statistics and the curves (when recorded).
struct SimStats {
    report: SimulatedAdvances,
    stats: AdvanceStats,
}

fn stats(s: AdvanceStats) -> SimStats {
    SimStats {
        report: SimulatedAdvances::from(&s),
        stats: s,
    }
}

/// Runs the command.
pub fn run(args: AlignArgs) -> anyhow::Result<ExitCode> {
    crate::output::check_one_stdout(args.out.json, &[("--svg", args.out.svg.as_deref())])?;
    let (out, table, picture) = if args.disk {
        if args.part.is_some() || args.orientation.is_some() {
            bail!("--disk takes no part file and no --orientation");
        }
        disk(&args)?
    } else {
        if args.radius.is_some()
            || args.contact_distance.is_some()
            || args.edge_angle.is_some()
            || args.from.is_some()
            || args.to.is_some()
        {
            bail!("--radius, --contact-distance, --edge-angle, --from and --to need --disk");
        }
        part_mode(&args)?
    };
    if let Some(svg) = &args.out.svg {
        crate::output::write_output(svg, align_svg(&picture).as_bytes(), "--svg")?;
        if crate::output::is_stdout(svg) {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let result = (|| -> std::io::Result<()> {
        let mut o = crate::output::stdout();
        if args.out.json {
            crate::output::print_json(&mut o, &out)?;
        } else {
            write!(o, "{table}")?;
        }
        o.flush()
    })();
    result.map_err(|e| anyhow::Error::new(e).context("writing to stdout"))?;
    Ok(ExitCode::SUCCESS)
}

fn fence_angle(deg: f64, flag: &str) -> anyhow::Result<f64> {
    finite(flag, deg)?;
    if !(deg > 0.0 && deg < 180.0) {
        bail!("{flag} must be strictly between 0 and 180 degrees, got {deg}");
    }
    Ok(deg.to_radians())
}

fn sim_request(args: &AlignArgs) -> SimRequest {
    SimRequest {
        samples: args.samples,
        seed: args.seed,
        record: args.out.svg.is_some(),
    }
}

type Output = (AlignReport, String, AlignPicture);

fn part_mode(args: &AlignArgs) -> anyhow::Result<Output> {
    let tol = Tolerances::default();
    let path = args
        .part
        .as_ref()
        .context("a part file is required (or --disk)")?;
    let deg = args
        .orientation
        .context("--orientation DEG is required with a part file")?;
    let theta = finite("--orientation", deg)?.to_radians();
    let phi = finite("--push-angle", args.push_angle)?.to_radians();
    let alpha = fence_angle(args.fence_angle, "--fence-angle")?;
    let part = args.dxf.load(path, &tol)?;
    let psi = psi_facing_fence(theta, phi, alpha);
    let al = align(&part, psi, alpha, &tol).map_err(|e| {
        anyhow::anyhow!(
            "--orientation {deg}: the part's outward normal facing the fence is {:.6}° (part frame): {}",
            psi.to_degrees(),
            crate::output::mechanics_message(&e)
        )
    })?;
    let final_theta = orientation_after(angle::normalize(al.psi_final), phi, alpha);
    let push_result = push_function(&part, &tol).eval(psi, tol.angle);
    let hull = part.hull();
    let st = stats(simulate_part_advances(
        hull,
        psi,
        alpha,
        al.rotation.abs(),
        al.bound.exact,
        &sim_request(args),
        &tol,
    )?);
    let b = &al.bound;
    let m = hull.len();
    let idx = part.hull_indices();
    let req = AlignRequest {
        orientation_deg: deg,
        push_angle_deg: args.push_angle,
        fence_angle_deg: args.fence_angle,
    };
    let out = AlignReport::Part(PartAlignment::new(
        &part,
        path,
        &req,
        &al,
        final_theta,
        push_result,
        &st.stats,
    ));
    let mut t = String::new();
    let u = crate::output::shown(part.units());
    t += &format!(
        "align {} ({}) at {deg}°, fence moving along {}°, face at {}°\n",
        crate::output::shown(part.name()),
        path.display(),
        args.push_angle,
        args.fence_angle
    );
    t += &format!(
        "  normal facing the fence ψ {:.4}° → stable edge {} (vertices {}–{}), rotation {:.4}° ({})\n",
        al.psi_start.to_degrees(),
        al.stable_edge,
        idx[al.stable_edge],
        idx[(al.stable_edge + 1) % m],
        al.rotation.to_degrees(),
        al.sense.as_str()
    );
    t += &format!(
        "  final orientation {:.4}°, contact vertices {:?}\n",
        final_theta.to_degrees(),
        al.contacts.iter().map(|c| c.vertex).collect::<Vec<_>>()
    );
    t += &table_rows(b, &st, &u);
    let picture = part_picture(&part, &al, psi, alpha, st.stats.curves);
    Ok((out, t, picture))
}

fn table_rows(b: &AdvanceBound, st: &SimStats, u: &str) -> String {
    let f = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{v:.6} {u}"));
    let mut t = String::new();
    t += "  guaranteed fence advance\n";
    t += &format!(
        "    exact bound (eq. 3, disk locus)  {} (± {:.1e})\n",
        f(Some(b.exact)),
        b.error
    );
    t += &format!("    paper eq. 45                     {}\n", f(b.paper_eq45));
    t += &format!(
        "    paper eq. 45 + 48                {}\n",
        f(b.paper_eq45_48)
    );
    let r = &st.report;
    t += &format!(
        "  simulated ({} supports)           max {}, min {}, max/bound {}\n",
        r.count,
        f(r.max),
        f(r.min),
        r.max_over_bound.map_or("n/a".into(), |v| format!("{v:.4}"))
    );
    if st.stats.max.is_some_and(|m| m > b.exact) {
        t += "  WARNING: a simulated advance exceeds the exact bound\n";
    }
    t
}

fn disk(args: &AlignArgs) -> anyhow::Result<Output> {
    let tol = Tolerances::default();
    let a = need("--radius", args.radius)?;
    let c = need("--contact-distance", args.contact_distance)?;
    anyhow::ensure!(
        c <= a,
        "--contact-distance {c} is farther from the CM than --radius {a}: the contact corner \
         lies in the disk of radius a about the CM, so --contact-distance must be greater \
         than 0 and at most {a} (or --radius at least {c})"
    );
    let alpha_deg = need("--edge-angle", args.edge_angle)?;
    let alpha = fence_angle(alpha_deg, "--edge-angle")?;
    let b0d = need("--from", args.from)?;
    let b1d = need("--to", args.to)?;
    let (b0, b1) = (b0d.to_radians(), b1d.to_radians());
    let g = DiskFence::new(a, c, alpha).map_err(|e| {
        anyhow::anyhow!(
            "invalid --radius, --contact-distance or --edge-angle: {}",
            crate::output::mechanics_message(&e)
        )
    })?;
    let b = disk_exact_bound(&g, b0, b1).map_err(|e| {
        anyhow::anyhow!(
            "invalid --from/--to (--from {b0d}, --to {b1d}) for this geometry: {}",
            crate::output::mechanics_message(&e)
        )
    })?;
    let st = stats(simulate_disk_advances(
        &g,
        b0,
        b1,
        b.exact,
        &sim_request(args),
        &tol,
    )?);
    let req = DiskRequest {
        radius: a,
        contact_distance: c,
        edge_angle_deg: alpha_deg,
        from_deg: b0d,
        to_deg: b1d,
    };
    let out = AlignReport::Disk(DiskAlignment::new(&req, &b, &st.stats));
    let mut t = format!(
        "align --disk: a {a}, c {c}, edge angle {alpha_deg}°, β {b0d}° → {b1d}° (clockwise, rotation {:.4}°)\n",
        -(b1d - b0d)
    );
    t += &table_rows(&b, &st, "");
    let picture = disk_picture(&req, &g, &b, st.stats.curves);
    Ok((out, t, picture))
}
