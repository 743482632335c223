//! Output helpers shared by the commands: atomic file writes, strategy-file text.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use pushplan::plan::{PlanKind, StrategyFile};

/// Writes `bytes` to a temporary file next to `path`, then renames it into place, so that
/// `path` is never left half-written.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> anyhow::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The parser of a plan kind on the command line: the names of [`PlanKind::ALL`], each
/// with its summary as help.
pub fn kind_parser() -> impl clap::builder::TypedValueParser<Value = PlanKind> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(PlanKind::ALL.map(|k| PossibleValue::new(k.name()).help(k.summary())))
        .map(|name| {
            PlanKind::ALL
                .into_iter()
                .find(|k| k.name() == name)
                .expect("the parser accepts only the kinds' names")
        })
}

/// Decimal places kept in strategy files (degrees and lengths): far below any error that
/// matters to a plan (margins are whole degrees), and enough to make the files byte-stable
/// across builds so that `pushplan strategies --check` can compare text.
pub const FILE_DECIMALS: i32 = 9;

fn round(x: f64) -> f64 {
    let s = 10f64.powi(FILE_DECIMALS);
    let r = (x * s).round() / s;
    if r == 0.0 {
        0.0 // no "-0.0" in files
    } else {
        r
    }
}

/// `file` with every number rounded to [`FILE_DECIMALS`] places.
pub fn rounded(mut file: StrategyFile) -> StrategyFile {
    for s in &mut file.steps {
        s.angle_deg = round(s.angle_deg);
        s.margin_deg = s.margin_deg.map(round);
        s.guaranteed_distance = round(s.guaranteed_distance);
    }
    for t in &mut file.final_orientations_deg {
        *t = round(*t);
    }
    file.final_normal_deg = round(file.final_normal_deg);
    file.period_deg = round(file.period_deg);
    file.total_guaranteed_distance = round(file.total_guaranteed_distance);
    file.start_margin_deg = round(file.start_margin_deg);
    let v = &mut file.verification;
    v.min_margin_deg = v.min_margin_deg.map(round);
    for t in &mut v.final_orientations_deg {
        *t = round(*t);
    }
    file
}

/// The RON text of a strategy file, with a header comment naming the command that wrote
/// it.
pub fn strategy_ron(file: &StrategyFile, header: &str) -> anyhow::Result<String> {
    let body = ron::ser::to_string_pretty(file, ron::ser::PrettyConfig::default())
        .context("serializing the strategy file")?;
    let mut text = String::new();
    for line in header.lines() {
        text.push_str("// ");
        text.push_str(line);
        text.push('\n');
    }
    text.push_str(&body);
    text.push('\n');
    Ok(text)
}

/// Reads a strategy file (RON), naming the file and the field or position on error.
pub fn read_strategy(path: &Path) -> anyhow::Result<StrategyFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    ron::from_str::<StrategyFile>(&text).map_err(|e| anyhow::anyhow!("{}:{e}", path.display()))
}

/// Formats a margin in degrees, or `—` when absent.
pub fn opt_deg(x: Option<f64>) -> String {
    match x {
        Some(v) => format!("{v:.3}"),
        None => "—".into(),
    }
}

/// Formats degrees with 3 decimals, without a `-0.000` for values that round to zero.
pub fn deg3(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" {
        "0.000".into()
    } else {
        s
    }
}

/// A guaranteed distance for a table: `unbounded` where no finite distance is guaranteed.
pub fn distance_text(d: f64) -> String {
    if d.is_finite() {
        format!("{d:.4}")
    } else {
        "unbounded".to_string()
    }
}
