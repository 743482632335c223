//! DXF files read as parts: [`load_dxf`], [`load_dxf_with`] and [`parse_dxf`].

use std::path::Path;

use dxf::enums::Units;

use crate::geometry::polygon::Part;
use crate::io::dxf::entities::{kind, piece};
use crate::io::dxf::header::bad_insunits;
use crate::io::dxf::loops::{centroid, find_crossing, inside, invalid, join, signed_area};
use crate::io::dxf::options::DxfOptions;
use crate::io::{error::PartFileError, error::PartProblem};
use crate::math::Vec2;
use crate::tol::Tolerances;

/// The unit name of a `$INSUNITS` value.
fn unit_name(u: Units) -> &'static str {
    match u {
        Units::Unitless => "unitless",
        Units::Inches => "in",
        Units::Feet => "ft",
        Units::Miles => "mi",
        Units::Millimeters => "mm",
        Units::Centimeters => "cm",
        Units::Meters => "m",
        Units::Kilometers => "km",
        Units::Microinches => "uin",
        Units::Mils => "mil",
        Units::Yards => "yd",
        Units::Angstroms => "angstrom",
        Units::Nanometers => "nm",
        Units::Microns => "um",
        Units::Decimeters => "dm",
        Units::Decameters => "dam",
        Units::Hectometers => "hm",
        Units::Gigameters => "Gm",
        Units::AstronomicalUnits => "au",
        Units::LightYears => "ly",
        Units::Parsecs => "pc",
        Units::USSurveyFeet => "us-ft",
        Units::USSurveyInch => "us-in",
        Units::USSurveyYard => "us-yd",
        Units::USSurveyMile => "us-mi",
    }
}

/// Loads a DXF part with the default options ([`DxfOptions::default`]).
///
/// # Errors
///
/// As [`load_dxf_with`].
pub fn load_dxf(path: impl AsRef<Path>, tol: &Tolerances) -> Result<Part, PartFileError> {
    load_dxf_with(path, &DxfOptions::default(), tol)
}

/// Loads a DXF part (module docs).
///
/// # Errors
///
/// [`PartFileError::Read`] if the file cannot be read; otherwise
/// [`PartFileError::Invalid`] naming the file and, as the field, the entity handle (or
/// `entities` for the drawing as a whole), or every problem of the outline's geometry.
///
/// # Examples
///
/// ```
/// use dxf::entities::{Entity, EntityType, LwPolyline};
/// use dxf::LwPolylineVertex;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("plate.dxf");
/// let mut d = dxf::Drawing::new();
/// d.header.version = dxf::enums::AcadVersion::R2018; // LWPOLYLINE needs R14 or later
/// d.header.default_drawing_units = dxf::enums::Units::Millimeters;
/// let mut p = LwPolyline::default();
/// p.set_is_closed(true);
/// for (x, y) in [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)] {
///     p.vertices.push(LwPolylineVertex { x, y, ..Default::default() });
/// }
/// d.add_entity(Entity::new(EntityType::LwPolyline(p)));
/// d.save_file(&path).unwrap();
/// let part = pushplan::io::load_part(&path).unwrap();
/// assert_eq!((part.name(), part.units(), part.area()), ("plate", "mm", 800.0));
/// ```
pub fn load_dxf_with(
    path: impl AsRef<Path>,
    opts: &DxfOptions,
    tol: &Tolerances,
) -> Result<Part, PartFileError> {
    let path = path.as_ref();
    if !(opts.chord_tol.is_finite() && opts.chord_tol > 0.0) {
        return Err(invalid(
            path,
            "--chord-tol".into(),
            format!("must be a positive length, got {}", opts.chord_tol),
        ));
    }
    let bytes = crate::fsutil::read_input(path).map_err(|source| PartFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_dxf(&bytes, path, opts, tol)
}

/// Parses the bytes of a DXF file; `path` names it in errors and gives the part's name (its
/// stem).
///
/// # Errors
///
/// As [`load_dxf_with`], without [`PartFileError::Read`].
pub fn parse_dxf(
    bytes: &[u8],
    path: &Path,
    opts: &DxfOptions,
    tol: &Tolerances,
) -> Result<Part, PartFileError> {
    // The dxf crate is not known to panic on bad input, but a loader must never take the
    // process down with it: a panic in it is reported as a malformed file.
    if !(opts.chord_tol.is_finite() && opts.chord_tol > 0.0) {
        return Err(invalid(
            path,
            "--chord-tol".into(),
            format!("must be a positive length, got {}", opts.chord_tol),
        ));
    }
    let drawing = std::panic::catch_unwind(|| dxf::Drawing::load(&mut &bytes[..]))
        .map_err(|_| {
            invalid(
                path,
                String::new(),
                "malformed DXF: the reader failed on this file".into(),
            )
        })?
        .map_err(|e| invalid(path, String::new(), format!("malformed DXF: {e}")))?;
    if let Some(v) = bad_insunits(bytes) {
        return Err(invalid(
            path,
            "$INSUNITS".into(),
            format!(
                "{} is not a unit of the AutoCAD table (an integer from 0 to 24)",
                v.escape_debug()
            ),
        ));
    }
    let units = unit_name(drawing.header.default_drawing_units);
    let mut pieces = Vec::new();
    let mut problems = Vec::new();
    let mut count = 0usize;
    for e in drawing.entities() {
        count += 1;
        match piece(e, opts.chord_tol) {
            Ok(Some(p)) => pieces.push(p),
            Ok(None) => {}
            Err(m) => {
                let handle = e.common.handle.as_string();
                let field = match kind(&e.specific) {
                    Some(k) => format!("entity {handle} ({k})"),
                    None => format!("entity {handle}"),
                };
                problems.push(PartProblem::new(field, m.to_string()));
            }
        }
    }
    if !problems.is_empty() {
        return Err(PartFileError::Invalid {
            path: path.to_path_buf(),
            problems,
        });
    }
    if pieces.is_empty() {
        return Err(invalid(
            path,
            "entities".into(),
            format!(
                "no closed loop: none of the {count} entities is a LWPOLYLINE, POLYLINE, \
                 LINE, ARC or CIRCLE of an outline"
            ),
        ));
    }
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for p in pieces.iter().flat_map(|p| p.points.iter()) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    // The larger side of the bounding box (not the diagonal, which overflows near 1e308).
    let size = (hi - lo).amax();
    let eps = (opts.join_tol * size).max(f64::MIN_POSITIVE);
    let loops = join(pieces, eps, path)?;
    if let Some(l) = loops.iter().find(|l| l.points.len() < 3) {
        return Err(invalid(
            path,
            format!("entity {}", l.origin),
            format!(
                "a closed loop of {} distinct point(s): a loop needs at least 3",
                l.points.len()
            ),
        ));
    }
    if loops.is_empty() {
        return Err(invalid(
            path,
            "entities".into(),
            "no closed loop of at least 3 points".into(),
        ));
    }
    if let Some(((la, ea), (lb, eb))) = find_crossing(&loops) {
        let (ha, hb) = (&loops[la].handles[ea], &loops[lb].handles[eb]);
        let what = if la == lb {
            "the outline crosses itself"
        } else {
            "two loops cross"
        };
        let p = loops[lb].points[eb];
        return Err(invalid(
            path,
            format!("entity {hb}"),
            format!(
                "{what}: an edge of entity {hb} near ({}, {}) meets an edge of entity {ha}",
                p.x, p.y
            ),
        ));
    }
    let outer = (0..loops.len())
        .max_by(|&a, &b| {
            signed_area(&loops[a].points)
                .abs()
                .total_cmp(&signed_area(&loops[b].points).abs())
        })
        .expect("a loop");
    let mut holes = Vec::new();
    for (i, l) in loops.iter().enumerate() {
        if i == outer {
            continue;
        }
        if !inside(l.points[0], &loops[outer].points) {
            return Err(invalid(
                path,
                format!("entity {}", l.handles[0]),
                format!(
                    "a closed loop outside the part's outline (entity {}): a file holds one \
                     part",
                    loops[outer].handles[0]
                ),
            ));
        }
        holes.push(i);
    }
    for &h in &holes {
        for &g in &holes {
            if g != h && inside(loops[h].points[0], &loops[g].points) {
                return Err(invalid(
                    path,
                    format!("entity {}", loops[h].handles[0]),
                    format!(
                        "a loop inside the hole of entity {}: islands inside holes are not \
                         supported",
                        loops[g].handles[0]
                    ),
                ));
            }
        }
    }
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let outline = loops[outer].points.clone();
    let cm = if holes.is_empty() {
        None
    } else {
        let ao = signed_area(&outline).abs();
        let mut m = ao * centroid(&outline);
        let mut a = ao;
        for &h in &holes {
            let ah = signed_area(&loops[h].points).abs();
            m -= ah * centroid(&loops[h].points);
            a -= ah;
        }
        Some(m / a)
    };
    Part::new(name, units.to_string(), outline, cm, tol).map_err(|e| PartFileError::Invalid {
        path: path.to_path_buf(),
        problems: e
            .problems()
            .into_iter()
            .map(|g| {
                let mut p = PartProblem::new(format!("outline ({})", g.field()), g.to_string());
                p.geometry = Some(g.clone());
                p
            })
            .collect(),
    })
}
