//! Parsers of numeric flags: each refuses what the computation cannot honour (not a
//! number, infinite, out of its range, or more work than a machine should be asked for),
//! so the user gets a message naming the flag and the accepted range instead of an
//! internal error or a meaningless number.

/// The largest magnitude of an angle flag, in degrees: 1000 turns. An f64 near it still
/// holds the angle to about 6·10⁻¹¹°, far below the library's angle tolerance of 10⁻⁹ rad;
/// near 10¹⁶° it could not tell 0° from 360°.
pub const MAX_ANGLE_DEG: f64 = 360_000.0;

/// The smallest `--start-margin`, in degrees: the library's [`pushplan::tol::MIN_START_MARGIN`]
/// (10⁻⁶ rad, about 5.7·10⁻⁵°). The guaranteed first-step distance grows without bound as
/// the margin shrinks, and a start much nearer an unstable equilibrium is not told from it
/// in f64 (below about 10⁻¹⁰° the distance came out as an error or a wrong 0).
pub const MIN_START_MARGIN_DEG: f64 =
    pushplan::tol::MIN_START_MARGIN * (180.0 / std::f64::consts::PI);

/// The fence face's angle from its motion must lie in `[MIN_FENCE_ANGLE_DEG, 180° −
/// MIN_FENCE_ANGLE_DEG]`: the advance grows like `1/sin α`, and a face within 1° of its
/// own motion asks for an advance 57 times the head-on one (kilometres for a 30 mm part
/// at 10⁻⁴°), which no real fence gives without the part sliding along it.
pub const MIN_FENCE_ANGLE_DEG: f64 = 1.0;

/// The smallest and largest length flag (`--radius`, `--contact-distance`, the coordinates
/// of `--contact`) in the part's units: the locus formulas take fourth powers of lengths,
/// which must stay far inside f64's range.
pub const LENGTH_RANGE: (f64, f64) = (1e-9, 1e9);

/// The most `--points` of a locus boundary: 1,000,000 take about 2 s and 250 MB with
/// `--json` (the boundary is printed), 1.5 s and 250 MB without.
pub const MAX_LOCUS_POINTS: usize = 1_000_000;

/// The most `locus --samples`: the random tripods are streamed (constant memory), about
/// 1 s per million on a 2-core machine, so 10,000,000 take about 10 s.
pub const MAX_LOCUS_SAMPLES: usize = 10_000_000;

/// The most `align --samples`: each support is one simulated push, 0.3 ms (disk) to 0.5 ms
/// (a 1000-vertex part) on a 2-core machine, so 100,000 take 30 s to a minute; with
/// `--svg` each records its curve, about 9 KB, 0.9 GB at the ceiling.
pub const MAX_ALIGN_SAMPLES: usize = 100_000;

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a number: {s:?}"))?;
    if !v.is_finite() {
        return Err(format!("must be a finite number, got {s}"));
    }
    Ok(v)
}

/// An angle in degrees: finite, at most [`MAX_ANGLE_DEG`] in magnitude.
pub fn angle_deg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v.abs() > MAX_ANGLE_DEG {
        return Err(format!(
            "must be an angle between -{MAX_ANGLE_DEG} and {MAX_ANGLE_DEG} degrees (1000 \
             turns; beyond, f64 rounding swamps the angle), got {s}"
        ));
    }
    Ok(v)
}

/// A distance in the part's units, in `[0, LENGTH_RANGE.1]`.
pub fn distance(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let hi = LENGTH_RANGE.1;
    if !(0.0..=hi).contains(&v) {
        return Err(format!("must be a distance between 0 and {hi:e}, got {s}"));
    }
    Ok(v)
}

/// A distance from the CM in the part's units, in `(0, LENGTH_RANGE.1]`.
pub fn positive_distance(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let hi = LENGTH_RANGE.1;
    if !(v > 0.0 && v <= hi) {
        return Err(format!(
            "must be a distance greater than 0 and at most {hi:e}, got {s}"
        ));
    }
    Ok(v)
}

/// A fence face angle in degrees, in `[1, 179]` ([`MIN_FENCE_ANGLE_DEG`]).
pub fn fence_angle_deg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let (lo, hi) = (MIN_FENCE_ANGLE_DEG, 180.0 - MIN_FENCE_ANGLE_DEG);
    if !(lo..=hi).contains(&v) {
        return Err(format!(
            "must be between {lo} and {hi} degrees (strictly between 0 and 180, and at least \
             {lo}° from the line of motion, where the advance grows like 1/sin α), got {s}"
        ));
    }
    Ok(v)
}

/// A start margin in degrees, in `[MIN_START_MARGIN_DEG, 90)`.
pub fn start_margin_deg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if !(MIN_START_MARGIN_DEG..90.0).contains(&v) {
        return Err(format!(
            "must be at least {MIN_START_MARGIN_DEG:.4e} degrees (1e-6 rad: the distance grows \
             without bound as the margin shrinks, and f64 cannot tell a nearer start from the \
             unstable equilibrium) and less than 90, got {s}"
        ));
    }
    Ok(v)
}

/// A fraction of the starts for `--coverage`, strictly between 0 and 1.
pub fn coverage_fraction(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if !(v > 0.0 && v < 1.0) {
        return Err(format!(
            "must be a fraction strictly between 0 and 1 (0.999: 99.9 % of all start \
             orientations), got {s}"
        ));
    }
    Ok(v)
}

/// A length in the part's units, in [`LENGTH_RANGE`].
pub fn length(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let (lo, hi) = LENGTH_RANGE;
    if !(lo..=hi).contains(&v) {
        return Err(format!(
            "must be a length between {lo:e} and {hi:e}, got {s}"
        ));
    }
    Ok(v)
}

fn count(s: &str, lo: usize, hi: usize, cost: &str) -> Result<usize, String> {
    let v: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("not a whole number >= 0: {s:?}"))?;
    if v < lo || v > hi {
        return Err(format!(
            "must be between {lo} and {hi} ({cost} at the ceiling), got {s}"
        ));
    }
    Ok(v)
}

/// `locus --points`: 8 to [`MAX_LOCUS_POINTS`].
pub fn locus_points(s: &str) -> Result<usize, String> {
    count(s, 8, MAX_LOCUS_POINTS, "about 2 s and 250 MB")
}

/// `locus --samples`: 0 to [`MAX_LOCUS_SAMPLES`].
pub fn locus_samples(s: &str) -> Result<usize, String> {
    count(s, 0, MAX_LOCUS_SAMPLES, "about 10 s")
}

/// `align --samples`: 0 to [`MAX_ALIGN_SAMPLES`].
pub fn align_samples(s: &str) -> Result<usize, String> {
    count(
        s,
        0,
        MAX_ALIGN_SAMPLES,
        "30 s to a minute, and 0.9 GB with --svg",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_refuse_what_f64_cannot_hold() {
        assert_eq!(angle_deg("-720"), Ok(-720.0));
        assert!(angle_deg("1e300")
            .unwrap_err()
            .contains("between -360000 and"));
        assert!(angle_deg("NaN").unwrap_err().contains("finite"));
        assert!(angle_deg("inf").unwrap_err().contains("finite"));
    }

    #[test]
    fn the_start_margin_has_a_floor() {
        assert_eq!(start_margin_deg("1e-4"), Ok(1e-4));
        assert!(start_margin_deg("5e-5").is_err());
        assert!(start_margin_deg("1e-15")
            .unwrap_err()
            .contains("at least 5.7296e-5 degrees (1e-6 rad"));
        assert!(start_margin_deg("90").is_err());
        assert!(start_margin_deg("0").is_err());
    }

    #[test]
    fn counts_have_a_ceiling() {
        assert_eq!(locus_points("8"), Ok(8));
        assert!(locus_points("7").is_err());
        assert!(locus_points("1000001")
            .unwrap_err()
            .contains("between 8 and 1000000"));
        assert!(align_samples("-1").unwrap_err().contains("whole number"));
    }
}

/// The DXF reading options of every command that reads a part file.
#[derive(Debug, Clone, clap::Args)]
pub struct DxfArgs {
    /// The chord tolerance of DXF arcs and bulges, in the drawing's units: every chord lies
    /// within this distance of its arc (RON part files are read as they are).
    #[arg(long = "chord-tol", value_name = "LEN", default_value_t = pushplan::io::dxf::DEFAULT_CHORD_TOL, value_parser = length, allow_hyphen_values = true)]
    pub chord_tol: f64,
}

impl DxfArgs {
    /// The DXF loader's options of these flags.
    pub fn options(&self) -> pushplan::io::dxf::DxfOptions {
        pushplan::io::dxf::DxfOptions {
            chord_tol: self.chord_tol,
            ..pushplan::io::dxf::DxfOptions::default()
        }
    }

    /// Loads the part file `path` (RON, or DXF with these options).
    pub fn load(
        &self,
        path: &std::path::Path,
        tol: &pushplan::Tolerances,
    ) -> Result<pushplan::geometry::Part, pushplan::io::PartFileError> {
        pushplan::io::load_part_opts(path, tol, &self.options())
    }
}

/// The tolerances a plan or a grasp holds for: the fence or jaw angle error and how far the
/// part as made may be from its file.
#[derive(Debug, Clone, clap::Args)]
pub struct ToleranceArgs {
    /// The error of a fence or jaw angle as set on the machine, in degrees: a plan keeps
    /// every step after the first farther than DEG from a breakpoint (when no plan does,
    /// exit 1 with the largest tolerance a plan keeps); a grasp's ranges hold for a jaw up to
    /// DEG off.
    #[arg(
        long = "angle-tol",
        value_name = "DEG",
        default_value_t = 0.5,
        allow_hyphen_values = true
    )]
    pub angle_tol: f64,
    /// How far the part's real CM may be from the file's, in the part's units. Default:
    /// 0.001 times the part's circumscribed radius (0.03 mm on a 30 mm part). The result
    /// holds for every CM within it.
    #[arg(long = "cm-tol", value_name = "LEN", allow_hyphen_values = true)]
    pub cm_tol: Option<f64>,
    /// How far each real vertex may be from the file's, in the part's units. Default 0.
    #[arg(
        long = "vertex-tol",
        value_name = "LEN",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub vertex_tol: f64,
}

impl ToleranceArgs {
    /// Refuses an angle tolerance outside `[0°, 45°)` and a negative or non-finite length,
    /// naming the flag (before the part is read).
    pub fn check(&self) -> anyhow::Result<()> {
        anyhow::ensure!(
            self.angle_tol.is_finite() && (0.0..45.0).contains(&self.angle_tol),
            "--angle-tol must be at least 0 and below 45 degrees, got {}",
            self.angle_tol
        );
        for (flag, v) in [
            ("--cm-tol", self.cm_tol.unwrap_or(0.0)),
            ("--vertex-tol", self.vertex_tol),
        ] {
            anyhow::ensure!(
                v.is_finite() && v >= 0.0,
                "{flag} must be a length of at least 0, got {v}"
            );
        }
        Ok(())
    }

    /// The part tolerances for `part` (its default CM tolerance unless `--cm-tol`), each
    /// below its circumscribed radius.
    pub fn part_tolerances(
        &self,
        part: &pushplan::geometry::Part,
    ) -> anyhow::Result<pushplan::action::robust::PartTolerances> {
        let mut t = pushplan::action::robust::PartTolerances::default_for(part);
        if let Some(cm) = self.cm_tol {
            t.cm = cm;
        }
        t.vertex = self.vertex_tol;
        for (flag, v) in [("--cm-tol", t.cm), ("--vertex-tol", t.vertex)] {
            anyhow::ensure!(
                v < part.radius(),
                "{flag} {v} {} is not below the part's circumscribed radius {:.4} {}",
                part.units(),
                part.radius(),
                part.units()
            );
        }
        Ok(t)
    }
}

/// The outputs of a command that prints a report and can draw it: `--json` and `--svg`.
#[derive(Debug, Clone, clap::Args)]
pub struct OutputArgs {
    /// Print the report as JSON instead of a table (angles in degrees, lengths in the
    /// part's units; `null` for an unbounded number; the fields are documented in the
    /// library's `pushplan::report`).
    #[arg(long)]
    pub json: bool,
    /// Write an SVG picture to FILE; `-` writes it to stdout instead of the table.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<std::path::PathBuf>,
}

/// The belt of a fence design, past its width (which `plan fences` requires and `batch`
/// takes to design fences at all): the fence angle limits, the entry lane and the belt
/// simulation. The same flags in every command; unset, each is the designer's default.
#[derive(Debug, Clone, clap::Args)]
pub struct BeltArgs {
    /// Smallest fence angle to the belt's motion, degrees (default 5).
    #[arg(long = "fence-min-angle", alias = "min-angle", value_name = "DEG")]
    pub min_angle: Option<f64>,
    /// Largest fence angle to the belt's motion, degrees (default 60).
    #[arg(long = "fence-max-angle", alias = "max-angle", value_name = "DEG")]
    pub max_angle: Option<f64>,
    /// The lane X0,X1 (across the belt, from the left rail) every point of an arriving part
    /// lies in. Default: from a part diameter off the left rail to the middle of the belt,
    /// D,W/2 (a fence leaves a gap at its tip, so parts arriving in that gap could not be
    /// caught; a part arriving against the rail is pinched between it and the first fence).
    #[arg(long, value_name = "X0,X1", value_parser = parse_entry, allow_hyphen_values = true)]
    pub entry: Option<(f64, f64)>,
    /// Simulated passes through each design (random supports, entries and orientations),
    /// 1 to 1000000. Default: the designer's, 400.
    #[arg(
        long = "fence-sim-passes",
        alias = "sim-passes",
        value_name = "N",
        value_parser = clap::value_parser!(u32).range(1..=1_000_000)
    )]
    pub sim_passes: Option<u32>,
    /// The angle to the belt's motion, degrees, at which every fence's curved tail ends
    /// (default 1): the part leaves the design in a window this wide plus the angle
    /// tolerance. Smaller is narrower and longer (a tail's length grows as ln(1/angle)).
    #[arg(long = "tail-end", value_name = "DEG")]
    pub tail_end: Option<f64>,
}

impl BeltArgs {
    /// The flags given, by name.
    pub fn given(&self) -> Vec<&'static str> {
        [
            ("--fence-min-angle", self.min_angle.is_some()),
            ("--fence-max-angle", self.max_angle.is_some()),
            ("--entry", self.entry.is_some()),
            ("--fence-sim-passes", self.sim_passes.is_some()),
            ("--tail-end", self.tail_end.is_some()),
        ]
        .into_iter()
        .filter_map(|(f, given)| given.then_some(f))
        .collect()
    }

    /// The belt `width` wide with these flags, validated: a usage error names the flag of a
    /// field out of range.
    pub fn belt(&self, width: f64) -> anyhow::Result<pushplan::fences::Belt> {
        let mut belt = pushplan::fences::Belt::new(width);
        if let Some(a) = self.min_angle {
            belt.min_angle = a.to_radians();
        }
        if let Some(a) = self.max_angle {
            belt.max_angle = a.to_radians();
        }
        if let Some(e) = self.entry {
            belt.entry = Some(e);
        }
        belt.validate().map_err(belt_error)?;
        Ok(belt)
    }

    /// The tails' end angle (radians): `--tail-end`, or the default.
    pub fn tail_end(&self) -> f64 {
        self.tail_end
            .unwrap_or(pushplan::fences::DEFAULT_TAIL_END_DEG)
            .to_radians()
    }

    /// The designer's simulated passes: `--fence-sim-passes`, or the default.
    pub fn sim_passes(&self) -> usize {
        self.sim_passes
            .map_or(pushplan::fences::sim::DEFAULT_PASSES, |n| n as usize)
    }
}

/// A belt error as a usage error naming the flag.
pub fn belt_error(e: pushplan::fences::FenceError) -> anyhow::Error {
    match e {
        pushplan::fences::FenceError::InvalidBelt { field, reason } => {
            let flag = match field {
                "belt width" => "--belt-width",
                "min angle" => "--fence-min-angle",
                "max angle" => "--fence-max-angle",
                "tail end" => "--tail-end",
                "angle tolerance" => "--angle-tol",
                "entry" => "--entry",
                _ => return anyhow::anyhow!("{field} {reason}"),
            };
            anyhow::anyhow!("{flag}: {field} {reason}")
        }
        other => anyhow::Error::new(other),
    }
}

/// `--entry X0,X1`: two distances, `X0 < X1`.
pub fn parse_entry(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("must be X0,X1, got {s:?}"))?;
    let x0 = distance(a)?;
    let x1 = distance(b)?;
    if x0 >= x1 {
        return Err(format!("must be X0,X1 with X0 < X1, got {s}"));
    }
    Ok((x0, x1))
}
