//! Output helpers shared by the commands: the library's file writers with `anyhow`
//! context, and number formats.

use std::path::Path;

use pushplan::plan::{PlanKind, StrategyFile};

/// Writes `bytes` to `path` atomically ([`pushplan::fsutil::write_atomically`]).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    Ok(pushplan::fsutil::write_atomically(path, bytes)?)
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

/// `file` with every number rounded for the file ([`pushplan::strategy::round_for_file`]).
pub fn rounded(file: StrategyFile) -> StrategyFile {
    pushplan::strategy::round_for_file(file)
}

/// The RON text of a strategy file, with a header comment naming the command that wrote
/// it ([`pushplan::strategy::to_ron`]).
pub fn strategy_ron(file: &StrategyFile, header: &str) -> anyhow::Result<String> {
    Ok(pushplan::strategy::to_ron(file, header)?)
}

/// Reads a strategy file (RON), naming the file and the field or position on error
/// ([`pushplan::strategy::read`]).
pub fn read_strategy(path: &Path) -> anyhow::Result<StrategyFile> {
    Ok(pushplan::strategy::read(path)?)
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
