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

use std::path::Path;

pub mod dxf;
pub mod error;

pub use error::{PartFileError, PartProblem};

use serde::{Deserialize, Serialize};

use crate::geometry::{error::GeometryError, polygon::Part};
use crate::math::Vec2;
use crate::tol::Tolerances;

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
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default().struct_names(true))
            .expect("a PartFile always serializes")
    }
}

/// Loads and validates a part file with the default [`Tolerances`]: RON, or DXF for a
/// `*.dxf` file ([`dxf`], default options).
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
    load_part_opts(path, tol, &dxf::DxfOptions::default())
}

/// [`load_part_with`] with the options of the DXF loader (for a `*.dxf` file).
///
/// # Errors
///
/// As [`load_part`].
pub fn load_part_opts(
    path: impl AsRef<Path>,
    tol: &Tolerances,
    dxf_opts: &dxf::DxfOptions,
) -> Result<Part, PartFileError> {
    let path = path.as_ref();
    if path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("dxf"))
    {
        return dxf::load_dxf_with(path, dxf_opts, tol);
    }
    let bytes = crate::fsutil::read_input(path).map_err(|source| PartFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).expect("the valid prefix");
        let (line, column) = line_column(valid, valid.len());
        PartFileError::Encoding {
            path: path.to_path_buf(),
            line,
            column,
            byte: bytes[e.valid_up_to()],
        }
    })?;
    parse_part_with(text, path, tol)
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
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let syntax = |offset: usize, message: String| {
        let (line, column) = line_column(text, offset);
        PartFileError::Syntax {
            path: origin.to_path_buf(),
            line,
            column,
            message,
        }
    };
    let start = skip_blank(text.as_bytes(), 0);
    let rest = &text.as_bytes()[start..];
    let named = rest.starts_with(b"Part") && skip_blank(rest, 4) < rest.len() && {
        let after = skip_blank(rest, 4);
        rest[after] == b'('
    };
    if !named {
        return Err(syntax(start, "expected `Part(...)`".into()));
    }
    let spanned = |e: ron::error::SpannedError| PartFileError::Syntax {
        path: origin.to_path_buf(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    };
    // First pass, untyped: every unknown, missing and mistyped field at once.
    let map = match ron::from_str::<ron::Value>(text).map_err(spanned)? {
        ron::Value::Map(map) => map,
        ron::Value::Unit => ron::Map::new(),
        ron::Value::Seq(s) if s.is_empty() => ron::Map::new(),
        _ => {
            return Err(syntax(
                start,
                "expected `Part(...)` with named fields: name, units, vertices, center_of_mass"
                    .into(),
            ))
        }
    };
    let at = Positions::of(text.as_bytes(), start);
    let pos = |offset: Option<usize>| offset.map(|o| line_column(text, o));
    let mut problems = Vec::new();
    let problem = |field: &str, message: String, offset: Option<usize>| {
        let mut p = PartProblem::new(field, message);
        p.position = pos(offset);
        p
    };
    let get = |k: &str| map.get(&ron::Value::String(k.into()));
    for (k, _) in map.iter() {
        let key = match k {
            ron::Value::String(s) => s.clone(),
            other => format!("{other:?}"),
        };
        if !FIELDS.contains(&key.as_str()) {
            let message = format!("unknown field, expected one of {}", FIELDS.join(", "));
            problems.push(problem(&key, message, at.field(&key)));
        }
    }
    let missing: Vec<&str> = REQUIRED.into_iter().filter(|k| get(k).is_none()).collect();
    match missing[..] {
        [] => {}
        [one] => problems.push(problem(one, "missing field".into(), None)),
        _ => problems.push(problem(
            "",
            format!("missing fields: {}", missing.join(", ")),
            None,
        )),
    }
    let mut mistyped = false;
    for key in ["name", "units"] {
        match get(key) {
            Some(ron::Value::String(s)) if s.trim().is_empty() => {
                problems.push(problem(key, "must not be empty".into(), at.field(key)));
            }
            Some(ron::Value::String(_)) | None => {}
            Some(_) => {
                problems.push(problem(key, "expected a string".into(), at.field(key)));
                mistyped = true;
            }
        }
    }
    let mut vertices_ok = false;
    match get("vertices") {
        Some(ron::Value::Seq(items)) => {
            vertices_ok = true;
            for (i, item) in items.iter().enumerate() {
                if pair(item).is_none() {
                    let field = format!("vertices[{i}]");
                    let message = "expected a (x, y) pair of numbers".to_string();
                    problems.push(problem(&field, message, at.vertices.get(i).copied()));
                    vertices_ok = false;
                }
            }
        }
        Some(_) => {
            let message = "expected a list of (x, y) pairs of numbers".to_string();
            problems.push(problem("vertices", message, at.field("vertices")));
        }
        None => {}
    }
    mistyped |= get("vertices").is_some() && !vertices_ok;
    match get("center_of_mass") {
        None | Some(ron::Value::Option(None)) => {}
        Some(ron::Value::Option(Some(b))) if pair(b).is_some() => {}
        Some(_) => {
            let message = "expected None or Some((x, y))".to_string();
            problems.push(problem(
                "center_of_mass",
                message,
                at.field("center_of_mass"),
            ));
            mistyped = true;
        }
    }
    if !vertices_ok {
        return Err(PartFileError::Invalid { path, problems });
    }
    // Second pass, typed (as before these checks, so that valid files load the same):
    // the values, or, when another field is mistyped, the untyped pass's numbers.
    let file: RawPart = if mistyped {
        RawPart::from_value(&map)
    } else {
        ron::from_str(text).map_err(spanned)?
    };
    let units = file.units.clone();
    for (i, &(x, y)) in file.vertices.iter().enumerate() {
        for (axis, value) in [("x", x), ("y", y)] {
            if !value.is_finite() {
                let mut p = problem(
                    &format!("vertices[{i}].{axis}"),
                    format!("not finite ({value}): vertex {i} has a non-finite coordinate"),
                    at.vertices.get(i).copied(),
                );
                p.geometry = Some(GeometryError::NonFiniteVertex { vertex: i });
                problems.push(p);
            }
        }
    }
    if let Some((x, y)) = file.center_of_mass {
        for (axis, value) in [("x", x), ("y", y)] {
            if !value.is_finite() {
                let mut p = problem(
                    &format!("center_of_mass.{axis}"),
                    format!("not finite ({value})"),
                    at.field("center_of_mass"),
                );
                p.geometry = Some(GeometryError::NonFiniteCenterOfMass);
                problems.push(p);
            }
        }
    }
    let vertices: Vec<Vec2> = file
        .vertices
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
    let cm = file.center_of_mass.map(|(x, y)| Vec2::new(x, y));
    match Part::new(file.name, file.units, vertices, cm, tol) {
        Ok(part) if problems.is_empty() => return Ok(part),
        Ok(_) => {}
        Err(e) => {
            for g in e.problems() {
                if matches!(
                    g,
                    GeometryError::NonFiniteVertex { .. } | GeometryError::NonFiniteCenterOfMass
                ) {
                    continue; // reported above, by coordinate
                }
                let field = g.field();
                let offset = match g {
                    GeometryError::NonFiniteVertex { vertex }
                    | GeometryError::Spike { vertex }
                    | GeometryError::RepeatedVertex { first: vertex, .. } => {
                        at.vertices.get(*vertex).copied()
                    }
                    _ => at.field(field.split('[').next().unwrap_or(&field)),
                };
                let message = match g {
                    GeometryError::SizeOutOfRange { span, min, max } => {
                        size_message(*span, *min, *max, &units)
                    }
                    other => other.to_string(),
                };
                let mut p = problem(&field, message, offset);
                p.geometry = Some(g.clone());
                problems.push(p);
            }
        }
    }
    Err(PartFileError::Invalid { path, problems })
}

/// The message of [`GeometryError::SizeOutOfRange`], in the file's units.
fn size_message(span: f64, min: f64, max: f64, units: &str) -> String {
    let span = if span >= f64::MAX {
        format!("more than {:e} {units} (the largest f64)", f64::MAX)
    } else {
        format!("{span:e} {units}")
    };
    format!(
        "coordinates span {span}: outside the part sizes {min:e} to {max:e} {units} that the \
         planners can compute with in f64 (they square and multiply lengths in the file's \
         units); rescale the part, e.g. to other units"
    )
}

/// The typed form of a part file: no field required, unknown ones ignored (the untyped pass
/// has reported them).
#[derive(Deserialize)]
#[serde(rename = "Part")]
struct RawPart {
    #[serde(default)]
    name: String,
    #[serde(default)]
    units: String,
    #[serde(default)]
    vertices: Vec<(f64, f64)>,
    #[serde(default)]
    center_of_mass: Option<(f64, f64)>,
}

impl RawPart {
    /// The fields from the untyped pass's values (mistyped ones left at their default).
    fn from_value(map: &ron::Map) -> RawPart {
        let get = |k: &str| map.get(&ron::Value::String(k.into()));
        let string = |k: &str| match get(k) {
            Some(ron::Value::String(s)) => s.clone(),
            _ => String::new(),
        };
        let vertices = match get("vertices") {
            Some(ron::Value::Seq(items)) => items.iter().filter_map(pair).collect(),
            _ => Vec::new(),
        };
        let center_of_mass = match get("center_of_mass") {
            Some(ron::Value::Option(Some(b))) => pair(b),
            _ => None,
        };
        RawPart {
            name: string("name"),
            units: string("units"),
            vertices,
            center_of_mass,
        }
    }
}

/// The numbers of a `(x, y)` pair value.
fn pair(v: &ron::Value) -> Option<(f64, f64)> {
    match v {
        ron::Value::Seq(s) if s.len() == 2 => match (&s[0], &s[1]) {
            (ron::Value::Number(x), ron::Value::Number(y)) => {
                Some(((*x).into_f64(), (*y).into_f64()))
            }
            _ => None,
        },
        _ => None,
    }
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let column = before[line_start..]
        .iter()
        .filter(|&&b| (b & 0xc0) != 0x80)
        .count()
        + 1;
    (line, column)
}

/// The first byte at or after `i` that is not whitespace, a comment or an attribute
/// (`#![...]`).
fn skip_blank(b: &[u8], mut i: usize) -> usize {
    while i < b.len() {
        if b[i].is_ascii_whitespace() {
            i += 1;
        } else if b[i..].starts_with(b"//") {
            i = b[i..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |k| i + k);
        } else if b[i..].starts_with(b"/*") {
            i = b[i + 2..]
                .windows(2)
                .position(|w| w == b"*/")
                .map_or(b.len(), |k| i + 2 + k + 2);
        } else if b[i..].starts_with(b"#![") {
            i = b[i..]
                .iter()
                .position(|&c| c == b']')
                .map_or(b.len(), |k| i + k + 1);
        } else {
            break;
        }
    }
    i
}

/// Byte offsets of the fields' values and of the vertices' elements in a `Part(...)` text,
/// found by a scan of its brackets (strings, characters and comments skipped); only for
/// messages, so a text it does not understand just gives no positions.
struct Positions {
    fields: Vec<(String, usize)>,
    vertices: Vec<usize>,
}

impl Positions {
    fn of(b: &[u8], start: usize) -> Positions {
        let mut at = Positions {
            fields: Vec::new(),
            vertices: Vec::new(),
        };
        let (mut i, mut depth) = (start, 0usize);
        let mut ident: Option<String> = None;
        let (mut in_vertices, mut expect_element) = (false, false);
        while i < b.len() {
            let j = skip_blank(b, i);
            if j != i {
                i = j;
                continue;
            }
            let c = b[i];
            if expect_element && depth == 2 && c != b']' {
                at.vertices.push(i);
                expect_element = false;
            }
            match c {
                b'"' | b'\'' => {
                    i += 1;
                    while i < b.len() && b[i] != c {
                        i += if b[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b'(' | b'[' | b'{' => {
                    depth += 1;
                    if in_vertices && depth == 2 && c == b'[' {
                        expect_element = true;
                    }
                }
                b')' | b']' | b'}' => depth = depth.saturating_sub(1),
                b',' if depth == 1 => in_vertices = false,
                b',' if depth == 2 && in_vertices => expect_element = true,
                b':' if depth == 1 => {
                    if let Some(name) = ident.take() {
                        in_vertices = name == "vertices";
                        at.fields.push((name, skip_blank(b, i + 1)));
                    }
                }
                c if c.is_ascii_alphabetic() || c == b'_' => {
                    let k = b[i..]
                        .iter()
                        .position(|&d| !(d.is_ascii_alphanumeric() || d == b'_'))
                        .map_or(b.len(), |k| i + k);
                    if depth == 1 {
                        ident = Some(String::from_utf8_lossy(&b[i..k]).into_owned());
                    }
                    i = k;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        at
    }

    fn field(&self, name: &str) -> Option<usize> {
        self.fields.iter().find(|(n, _)| n == name).map(|&(_, o)| o)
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
        for want in ["colour", "weight"] {
            assert!(fields.contains(&want), "{fields:?} lacks {want}");
        }
        let msg = e.to_string();
        assert!(msg.starts_with("f.ron: invalid part (3 problems)"), "{msg}");
        assert!(
            msg.contains("f.ron: missing fields: units, vertices"),
            "{msg}"
        );
    }

    #[test]
    fn geometry_problems_name_fields() {
        let text = r#"Part(name: "", units: "mm", vertices: [(0, 0), (1, 1), (1, 0), (0, 1)],
                      center_of_mass: Some((NaN, 0.0)))"#;
        let e = parse_part(text, "bow.ron").unwrap_err();
        let fields: Vec<&str> = e.problems().iter().map(|p| p.field.as_str()).collect();
        assert!(fields.contains(&"name"));
        assert!(fields.contains(&"center_of_mass.x"));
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
