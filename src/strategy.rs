//! Strategy files on disk: the numbers rounded for a byte-stable text, the RON text with a
//! header comment, reading one back, writing one atomically.
//!
//! The file type itself is [`StrategyFile`]; this module owns its files. The text is
//! deterministic: [`round_for_file`] rounds every number to [`FILE_DECIMALS`] places (and
//! turns `-0.0` into `0.0`), so that the same plan always gives the same bytes and
//! `pushplan strategies --check` can compare text.

use std::path::{Path, PathBuf};

use thiserror::Error as ThisError;

use crate::plan::StrategyFile;

/// Decimal places kept in strategy files (degrees and lengths): far below any error that
/// matters to a plan (margins are whole degrees), and enough to make the files byte-stable
/// across builds so that `pushplan strategies --check` can compare text.
pub const FILE_DECIMALS: i32 = 9;

/// Errors of reading, writing or serializing a strategy file.
#[derive(Debug, ThisError)]
pub enum StrategyFileError {
    /// The file could not be read.
    #[error("{path}: cannot read", path = path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a well-formed strategy file (RON).
    #[error("{path}:{message}", path = path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message: `line:column: what` (an unknown or missing field is named).
        message: String,
    },
    /// The file could not be written.
    #[error("writing {path}", path = path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The strategy could not be turned into RON text.
    #[error("serializing the strategy file: {message}")]
    Serialize {
        /// The serializer's message.
        message: String,
    },
}

fn round(x: f64) -> f64 {
    let s = 10f64.powi(FILE_DECIMALS);
    let r = (x * s).round() / s;
    if r == 0.0 {
        0.0 // no "-0.0" in files
    } else {
        r
    }
}

/// A length rounded for a file: as [`round`], but a length below [`SMALL_LENGTH`] keeps
/// [`FILE_DECIMALS`] significant digits.
fn round_length(x: f64) -> f64 {
    let r = if x.abs() >= SMALL_LENGTH || !x.is_finite() || x == 0.0 {
        return round(x);
    } else {
        // A length of a tiny part (or a tiny angle): [`FILE_DECIMALS`] significant digits,
        // so that a nonzero distance is never written as 0.
        let e = 10f64.powi(FILE_DECIMALS - 1 - x.abs().log10().floor() as i32);
        if e.is_finite() {
            (x * e).round() / e
        } else {
            x
        }
    };
    if r == 0.0 {
        0.0 // no "-0.0" in files
    } else {
        r
    }
}

/// Below this magnitude numbers keep [`FILE_DECIMALS`] significant digits rather than
/// decimal places: `10⁻³`, so that every number of a part of ordinary size keeps at least
/// six significant digits with the fixed decimals, and a tiny part's distances do not round
/// to zero.
const SMALL_LENGTH: f64 = 1e-3;

/// `file` with every number rounded to [`FILE_DECIMALS`] places, and no `-0.0`.
///
/// # Examples
///
/// ```
/// use pushplan::strategy::round_for_file;
///
/// let file = pushplan::strategy::read("strategies/square.push.ron")?;
/// let mut noisy = file.clone();
/// noisy.period_deg += 1e-12;
/// assert_eq!(round_for_file(noisy), file);
/// # Ok::<(), pushplan::strategy::StrategyFileError>(())
/// ```
pub fn round_for_file(mut file: StrategyFile) -> StrategyFile {
    for s in &mut file.steps {
        s.angle_deg = round(s.angle_deg);
        s.margin_deg = s.margin_deg.map(round);
        s.guaranteed_distance = round_length(s.guaranteed_distance);
    }
    for t in &mut file.final_orientations_deg {
        *t = round(*t);
    }
    file.final_normal_deg = round(file.final_normal_deg);
    file.period_deg = round(file.period_deg);
    file.total_guaranteed_distance = round_length(file.total_guaranteed_distance);
    file.start_margin_deg = round(file.start_margin_deg);
    file.start_coverage = round(file.start_coverage);
    file.angle_tolerance_deg = round(file.angle_tolerance_deg);
    file.cm_tolerance = file.cm_tolerance.map(round_length);
    file.vertex_tolerance = file.vertex_tolerance.map(round_length);
    for n in &mut file.knife_normals_deg {
        *n = round(*n);
    }
    file.symmetry_slack_deg = file.symmetry_slack_deg.map(round);
    let v = &mut file.verification;
    v.min_margin_deg = v.min_margin_deg.map(round);
    for t in &mut v.final_orientations_deg {
        *t = round(*t);
    }
    file
}

/// The RON text of a strategy file: each line of `header` as a `// ` comment, then the
/// pretty-printed file, then a newline. Round the file first ([`round_for_file`]) for a
/// byte-stable text.
///
/// # Errors
///
/// [`StrategyFileError::Serialize`] if RON cannot represent the file.
///
/// # Examples
///
/// ```
/// use pushplan::strategy::{read, to_ron};
///
/// let path = "strategies/square.push.ron";
/// let header = "Generated by `pushplan strategies` from parts/; do not edit.\n\
///               Regenerate with `cargo run --release -- strategies`; `--check` lists stale files.";
/// let text = to_ron(&read(path)?, header).unwrap();
/// assert_eq!(text, std::fs::read_to_string(path).unwrap());
/// # Ok::<(), pushplan::strategy::StrategyFileError>(())
/// ```
pub fn to_ron(file: &StrategyFile, header: &str) -> Result<String, StrategyFileError> {
    let body =
        ron::ser::to_string_pretty(file, ron::ser::PrettyConfig::default()).map_err(|e| {
            StrategyFileError::Serialize {
                message: e.to_string(),
            }
        })?;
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

/// Reads a strategy file (RON).
///
/// # Errors
///
/// [`StrategyFileError::Read`] if the file cannot be read, [`StrategyFileError::Parse`]
/// (naming the file, the line and column, and an unknown or missing field) if it is not a
/// strategy file.
///
/// # Examples
///
/// ```
/// use pushplan::plan::PlanKind;
///
/// let file = pushplan::strategy::read("strategies/rectangle.squeeze.ron")?;
/// assert_eq!(file.kind, PlanKind::Squeeze);
/// assert!(file.verification.verified);
/// # Ok::<(), pushplan::strategy::StrategyFileError>(())
/// ```
pub fn read(path: impl AsRef<Path>) -> Result<StrategyFile, StrategyFileError> {
    let path = path.as_ref();
    let text = crate::fsutil::read_input_text(path).map_err(|source| StrategyFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    ron::from_str::<StrategyFile>(&text).map_err(|e| StrategyFileError::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Writes the RON text of `file` ([`to_ron`] with `header`) to `path` atomically
/// ([`crate::fsutil::write_atomically`]). The file is written as given: round it first
/// ([`round_for_file`]).
///
/// # Errors
///
/// [`StrategyFileError::Serialize`] as [`to_ron`]; [`StrategyFileError::Write`] if the
/// file cannot be written.
///
/// # Examples
///
/// ```
/// use pushplan::strategy::{read, write};
///
/// let file = read("strategies/square.push.ron")?;
/// let dir = tempfile::tempdir().unwrap();
/// let copy = dir.path().join("square.push.ron");
/// write(&copy, &file, "a copy")?;
/// assert_eq!(read(&copy)?, file);
/// # Ok::<(), pushplan::strategy::StrategyFileError>(())
/// ```
pub fn write(
    path: impl AsRef<Path>,
    file: &StrategyFile,
    header: &str,
) -> Result<(), StrategyFileError> {
    let path = path.as_ref();
    let text = to_ron(file, header)?;
    crate::fsutil::write_atomically(path, text.as_bytes()).map_err(|source| {
        StrategyFileError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{PlanKind, StrategyStep, VerificationEvidence};

    fn file() -> StrategyFile {
        StrategyFile {
            part: "p".into(),
            geometry_hash: "0".into(),
            kind: PlanKind::Push,
            steps: vec![StrategyStep {
                kind: PlanKind::Push,
                angle_deg: -1e-12,
                margin_deg: Some(1.000_000_000_4),
                guaranteed_distance: 2.000_000_000_6,
            }],
            final_orientations_deg: vec![90.0],
            final_normal_deg: 180.0,
            period_deg: 360.0,
            total_guaranteed_distance: 2.000_000_000_6,
            start_margin_deg: 1.0,
            start_coverage: 0.9,
            angle_tolerance_deg: 0.5,
            cm_tolerance: None,
            vertex_tolerance: None,
            knife_normals_deg: Vec::new(),
            symmetry_slack_deg: None,
            verification: VerificationEvidence {
                verified: true,
                classes_checked: 2,
                unstable_equilibria: 2,
                min_margin_deg: None,
                final_orientations_deg: vec![90.000_000_000_1],
            },
            evidence: None,
        }
    }

    #[test]
    fn rounding_keeps_nine_decimals_and_drops_negative_zero() {
        let r = round_for_file(file());
        let s = &r.steps[0];
        assert_eq!(s.angle_deg.to_bits(), 0.0f64.to_bits());
        assert_eq!(s.margin_deg, Some(1.0));
        assert_eq!(s.guaranteed_distance, 2.000_000_001);
        assert_eq!(r.total_guaranteed_distance, 2.000_000_001);
        assert_eq!(r.verification.final_orientations_deg, vec![90.0]);
    }

    #[test]
    fn tiny_numbers_keep_their_significant_digits() {
        assert_eq!(round_length(1.234_567_890_123e-40), 1.234_567_89e-40);
        assert_eq!(round_length(-2.5e-12), -2.5e-12);
        assert_eq!(round_length(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(round_length(-0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(round_length(0.000_999_999_999_9), 0.001);
        assert_eq!(round_length(1e-3 + 1e-13), 0.001);
        // Angles keep fixed decimals: a round-off of zero stays zero.
        assert_eq!(round(-1e-12).to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn text_starts_with_the_header_as_comments_and_reads_back() {
        let f = round_for_file(file());
        let text = to_ron(&f, "line one\nline two").unwrap();
        assert!(text.starts_with("// line one\n// line two\n(\n"));
        assert!(text.ends_with(")\n"));
        assert_eq!(ron::from_str::<StrategyFile>(&text).unwrap(), f);
    }

    #[test]
    fn a_missing_file_is_a_read_error_naming_it() {
        let e = read("no/such/file.ron").unwrap_err();
        assert!(matches!(e, StrategyFileError::Read { .. }));
        assert_eq!(e.to_string(), "no/such/file.ron: cannot read");
    }

    #[test]
    fn an_unknown_field_is_a_parse_error_naming_file_position_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.ron");
        std::fs::write(&path, "(part: \"p\", colour: 1)").unwrap();
        let e = read(&path).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, StrategyFileError::Parse { .. }));
        assert!(msg.starts_with(&format!("{}:1:", path.display())), "{msg}");
        assert!(msg.contains("colour"), "{msg}");
    }

    #[test]
    fn writing_into_a_missing_folder_is_a_write_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing/f.ron");
        let e = write(&path, &file(), "h").unwrap_err();
        assert!(matches!(e, StrategyFileError::Write { .. }));
        assert_eq!(e.to_string(), format!("writing {}", path.display()));
    }
}
