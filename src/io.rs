//! Serde/RON types for part files, and loading with every problem reported.
//!
//! A part file holds one part:
//!
//! ```ron
//! Part(
//!     name: "l-bracket",
//!     units: "mm",
//!     vertices: [(0.0, 0.0), (40.0, 0.0), (40.0, 10.0), (10.0, 10.0), (10.0, 30.0), (0.0, 30.0)],
//!     center_of_mass: None, // or Some((x, y)); optional, default: the area centroid
//! )
//! ```
//!
//! Vertices form a simple polygon in either winding. [`load_part`] names the file in every
//! error; a malformed file gives the line and column (ron's `SpannedError`); unknown and
//! missing fields are all listed; a well-formed file with bad geometry lists every problem
//! [`crate::geometry::validate::validate`] finds, each with its field (`vertices[3]`,
//! `center_of_mass`).

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error as ThisError;

use crate::geometry::{GeometryError, Part};
use crate::{Tolerances, Vec2};

/// The RON form of a part file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Part", deny_unknown_fields)]
pub struct PartFile {
    /// The part's name.
    pub name: String,
    /// Length unit of the coordinates, e.g. `"mm"`.
    pub units: String,
    /// Polygon vertices `(x, y)`, either winding.
    pub vertices: Vec<(f64, f64)>,
    /// The center of mass; `None` (or absent) means the area centroid.
    #[serde(default)]
    pub center_of_mass: Option<(f64, f64)>,
}

const FIELDS: [&str; 4] = ["name", "units", "vertices", "center_of_mass"];
const REQUIRED: [&str; 3] = ["name", "units", "vertices"];

impl PartFile {
    /// The file form of a part (vertices as given; the CM only if it was given).
    pub fn from_part(part: &Part) -> PartFile {
        PartFile {
            name: part.name().to_string(),
            units: part.units().to_string(),
            vertices: part.vertices().iter().map(|v| (v.x, v.y)).collect(),
            center_of_mass: part
                .center_of_mass_given()
                .then(|| (part.center_of_mass().x, part.center_of_mass().y)),
        }
    }

    /// Pretty RON text of the file.
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a PartFile always serializes")
    }
}

/// One problem of a part file, with the field it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct PartProblem {
    /// The field: `name`, `units`, `vertices`, `vertices[3]`, `center_of_mass`, or an
    /// unknown field's name.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// The geometry error, when the problem is one.
    pub geometry: Option<GeometryError>,
}

impl fmt::Display for PartProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

fn list(problems: &[PartProblem]) -> String {
    problems
        .iter()
        .map(|p| format!("\n  - {p}"))
        .collect::<String>()
}

/// Errors of part files. Every variant names the file.
#[derive(Debug, ThisError)]
pub enum PartFileError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not well-formed RON, or not a `Part(...)`.
    #[error("{path}:{line}:{column}: malformed part file: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The file is well-formed but its content is invalid: every problem found.
    #[error("{path}: invalid part ({} problem{}):{}", problems.len(), if problems.len() == 1 { "" } else { "s" }, list(problems))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Every problem.
        problems: Vec<PartProblem>,
    },
}

impl PartFileError {
    /// The problems of an [`PartFileError::Invalid`] file (empty for the other variants).
    pub fn problems(&self) -> &[PartProblem] {
        match self {
            PartFileError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

/// Loads and validates a part file with the default [`Tolerances`].
///
/// # Errors
///
/// [`PartFileError`]: unreadable file, malformed RON (with line and column), or every
/// problem of its fields and geometry.
pub fn load_part(path: impl AsRef<Path>) -> Result<Part, PartFileError> {
    load_part_with(path, &Tolerances::default())
}

/// [`load_part`] with explicit tolerances.
///
/// # Errors
///
/// As [`load_part`].
pub fn load_part_with(path: impl AsRef<Path>, tol: &Tolerances) -> Result<Part, PartFileError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| PartFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_part_with(&text, path, tol)
}

/// Parses and validates part-file text; `origin` names it in errors (a path or a label).
///
/// # Errors
///
/// As [`load_part`], without [`PartFileError::Read`].
///
/// # Examples
///
/// ```
/// use pushplan::io::parse_part;
/// let p = parse_part(r#"Part(name: "tri", units: "mm", vertices: [(0, 0), (4, 0), (0, 3)])"#, "inline");
/// assert_eq!(p.unwrap().area(), 6.0);
/// let bad = parse_part(r#"Part(name: "x", units: "mm", vertices: [(0, 0), (1, 0)], colour: 3)"#, "inline");
/// let msg = bad.unwrap_err().to_string();
/// assert!(msg.contains("colour") && msg.contains("vertices"));
/// ```
pub fn parse_part(text: &str, origin: impl AsRef<Path>) -> Result<Part, PartFileError> {
    parse_part_with(text, origin.as_ref(), &Tolerances::default())
}

/// [`parse_part`] with explicit tolerances.
///
/// # Errors
///
/// As [`parse_part`].
pub fn parse_part_with(text: &str, origin: &Path, tol: &Tolerances) -> Result<Part, PartFileError> {
    let path = origin.to_path_buf();
    let mut problems = Vec::new();
    // First pass, untyped: every unknown and missing field at once.
    match ron::from_str::<ron::Value>(text) {
        Err(e) => {
            return Err(PartFileError::Syntax {
                path,
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })
        }
        Ok(ron::Value::Map(map)) => {
            let keys: Vec<String> = map
                .keys()
                .filter_map(|k| match k {
                    ron::Value::String(s) => Some(s.clone()),
                    _ => None,
                })
                .collect();
            for k in &keys {
                if !FIELDS.contains(&k.as_str()) {
                    problems.push(PartProblem {
                        field: k.clone(),
                        message: format!("unknown field, expected one of {}", FIELDS.join(", ")),
                        geometry: None,
                    });
                }
            }
            for r in REQUIRED {
                if !keys.iter().any(|k| k == r) {
                    problems.push(PartProblem {
                        field: r.to_string(),
                        message: "missing field".into(),
                        geometry: None,
                    });
                }
            }
        }
        Ok(_) => {}
    }
    if !problems.is_empty() {
        return Err(PartFileError::Invalid { path, problems });
    }
    let file: PartFile = ron::from_str(text).map_err(|e| PartFileError::Syntax {
        path: path.clone(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    })?;
    if file.name.trim().is_empty() {
        problems.push(PartProblem {
            field: "name".into(),
            message: "must not be empty".into(),
            geometry: None,
        });
    }
    if file.units.trim().is_empty() {
        problems.push(PartProblem {
            field: "units".into(),
            message: "must not be empty".into(),
            geometry: None,
        });
    }
    let vertices: Vec<Vec2> = file
        .vertices
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
    let cm = file.center_of_mass.map(|(x, y)| Vec2::new(x, y));
    let part = Part::new(file.name, file.units, vertices, cm, tol);
    match part {
        Ok(part) if problems.is_empty() => Ok(part),
        Ok(_) => Err(PartFileError::Invalid { path, problems }),
        Err(e) => {
            for g in e.problems() {
                problems.push(PartProblem {
                    field: g.field(),
                    message: g.to_string(),
                    geometry: Some(g.clone()),
                });
            }
            Err(PartFileError::Invalid { path, problems })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_ron_reports_line_and_column() {
        let text = "Part(\n  name: \"x\",\n  units: \"mm\"\n  vertices: [],\n)";
        match parse_part(text, "f.ron") {
            Err(PartFileError::Syntax { line, column, .. }) => {
                assert_eq!(line, 4);
                assert!(column >= 1);
            }
            other => panic!("expected a syntax error, got {other:?}"),
        }
    }

    #[test]
    fn every_unknown_and_missing_field_is_listed() {
        let text = r#"Part(name: "x", colour: 1, weight: 2.0)"#;
        let e = parse_part(text, "f.ron").unwrap_err();
        let fields: Vec<&str> = e.problems().iter().map(|p| p.field.as_str()).collect();
        for want in ["colour", "weight", "units", "vertices"] {
            assert!(fields.contains(&want), "{fields:?} lacks {want}");
        }
        assert!(e
            .to_string()
            .starts_with("f.ron: invalid part (4 problems)"));
    }

    #[test]
    fn geometry_problems_name_fields() {
        let text = r#"Part(name: "", units: "mm", vertices: [(0, 0), (1, 1), (1, 0), (0, 1)],
                      center_of_mass: Some((NaN, 0.0)))"#;
        let e = parse_part(text, "bow.ron").unwrap_err();
        let fields: Vec<&str> = e.problems().iter().map(|p| p.field.as_str()).collect();
        assert!(fields.contains(&"name"));
        assert!(fields.contains(&"center_of_mass"));
        assert!(e.problems().iter().any(|p| matches!(
            p.geometry,
            Some(GeometryError::SelfIntersection {
                edge_a: 0,
                edge_b: 2
            })
        )));
    }

    #[test]
    fn round_trip_through_ron() {
        let text = r#"Part(name: "tri", units: "mm", vertices: [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)], center_of_mass: Some((1.0, 1.0)))"#;
        let p = parse_part(text, "t.ron").unwrap();
        let again = parse_part(&PartFile::from_part(&p).to_ron_string(), "t2.ron").unwrap();
        assert_eq!(p, again);
    }
}
