//! Parts from CAD: DXF outlines (read with the `dxf` crate).
//!
//! A DXF file holds one part, drawn in the XY plane of model space:
//!
//! - a closed `LWPOLYLINE` or `POLYLINE` (2D), or a loop of `LINE`, `ARC` and open
//!   polylines meeting end to end (within [`DxfOptions::join_tol`] times the drawing's
//!   size), or a `CIRCLE`;
//! - arcs and polyline bulges are flattened to chords no farther than
//!   [`DxfOptions::chord_tol`] from the arc (default [`DEFAULT_CHORD_TOL`] in the drawing's
//!   units), with at least 4 chords per arc and at most [`MAX_CHORDS_PER_ARC`];
//! - several closed loops: the one of largest area is the part, the others must lie inside
//!   it and are **holes**: they move the area centroid (the default center of mass, which
//!   the part then states explicitly) but not the convex hull;
//! - units from the header's `$INSUNITS` (`mm`, `in`, ...; `unitless` when absent or 0, as
//!   in R12 files, which predate it);
//! - the part's name is the file's stem.
//!
//! Other entities (text, dimensions, hatches, blocks, splines, ellipses) are ignored: a
//! spline or ellipse in the outline leaves it open, which is an error naming the entity at
//! the gap. Every error names the file and the entity handle: an open contour, loops or
//! edges that cross, a branch (three ends meeting), a loop outside the part, a loop inside
//! a hole, non-finite numbers, a 3D polyline or mesh, an entity off the XY plane, and a
//! drawing with no closed loop. The outline then goes through the same validation as a
//! RON part file ([`crate::geometry::Part::new`]).

use std::collections::HashMap;
use std::path::Path;

use dxf::entities::EntityType;
use dxf::enums::Units;

use super::{PartFileError, PartProblem};
use crate::geometry::Part;
use crate::{Tolerances, Vec2};

/// The default chord tolerance, in the drawing's units (0.01 mm in a millimetre drawing).
pub const DEFAULT_CHORD_TOL: f64 = 0.01;

/// The most chords one arc or bulge is cut into (a guard against a huge radius with a tiny
/// tolerance).
pub const MAX_CHORDS_PER_ARC: usize = 4096;

/// Options of the DXF loader.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DxfOptions {
    /// The largest distance from a chord to its arc, in the drawing's units.
    pub chord_tol: f64,
    /// Ends closer than this fraction of the drawing's size (the larger side of its
    /// bounding box) are one point when loops are joined: `1e-9`.
    pub join_tol: f64,
}

impl Default for DxfOptions {
    fn default() -> Self {
        Self {
            chord_tol: DEFAULT_CHORD_TOL,
            join_tol: 1e-9,
        }
    }
}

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

/// A piece of outline from one entity: its points in order, closed or open.
#[derive(Debug, Clone)]
struct Piece {
    handle: String,
    what: &'static str,
    points: Vec<Vec2>,
    closed: bool,
}

fn invalid(path: &Path, field: String, message: String) -> PartFileError {
    PartFileError::Invalid {
        path: path.to_path_buf(),
        problems: vec![PartProblem::new(field, message)],
    }
}

/// Points of the arc from angle `a0` sweeping `sweep` (radians, signed) about `c` with
/// radius `r`, without the start point, ending exactly at `end`.
fn arc_points(
    c: Vec2,
    r: f64,
    a0: f64,
    sweep: f64,
    end: Vec2,
    chord_tol: f64,
    out: &mut Vec<Vec2>,
) {
    let per = if chord_tol < r {
        2.0 * (1.0 - chord_tol / r).acos()
    } else {
        std::f64::consts::PI
    };
    let n = ((sweep.abs() / per).ceil() as usize).clamp(4, MAX_CHORDS_PER_ARC);
    for k in 1..n {
        let a = a0 + sweep * k as f64 / n as f64;
        out.push(c + r * Vec2::new(a.cos(), a.sin()));
    }
    out.push(end);
}

/// The points of a polyline with bulges (`(x, y, bulge)`), flattened; a closed polyline
/// gets its closing segment's bulge too.
fn bulged(vertices: &[(f64, f64, f64)], closed: bool, chord_tol: f64) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(vertices.len());
    let n = vertices.len();
    for i in 0..n {
        let (x, y, b) = vertices[i];
        let p = Vec2::new(x, y);
        out.push(p);
        if i + 1 == n && !closed {
            break;
        }
        let (qx, qy, _) = vertices[(i + 1) % n];
        let q = Vec2::new(qx, qy);
        let d = q - p;
        if b == 0.0 || !b.is_finite() || d.norm() == 0.0 {
            continue;
        }
        let theta = 4.0 * b.atan();
        let c = 0.5 * (p + q) + Vec2::new(-d.y, d.x) * ((1.0 - b * b) / (4.0 * b));
        let r = (p - c).norm();
        let a0 = (p.y - c.y).atan2(p.x - c.x);
        arc_points(c, r, a0, theta, q, chord_tol, &mut out);
        out.pop(); // q comes as the next vertex (or is the first, closing the loop)
    }
    out
}

/// The entity's outline piece, or `None` for an entity that is not outline.
fn piece(e: &dxf::entities::Entity, chord_tol: f64) -> Result<Option<Piece>, String> {
    let handle = e.common.handle.as_string();
    let normal = |z: f64, x: f64, y: f64| -> Result<f64, String> {
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err("its extrusion direction is not finite".into());
        }
        if x.abs() > 1e-9 || y.abs() > 1e-9 || z == 0.0 {
            return Err("it is not in the XY plane (extrusion direction off the Z axis)".into());
        }
        Ok(z.signum()) // -1: the object coordinates mirror X
    };
    let (what, points, closed) = match &e.specific {
        EntityType::LwPolyline(p) => {
            let s = normal(
                p.extrusion_direction.z,
                p.extrusion_direction.x,
                p.extrusion_direction.y,
            )?;
            let v: Vec<(f64, f64, f64)> = p
                .vertices
                .iter()
                .map(|v| (s * v.x, v.y, s * v.bulge))
                .collect();
            (
                "LWPOLYLINE",
                bulged(&v, p.is_closed(), chord_tol),
                p.is_closed(),
            )
        }
        EntityType::Polyline(p) => {
            if p.is_3d_polyline() || p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                return Err("a 3D polyline or mesh, not a 2D outline".into());
            }
            let s = normal(p.normal.z, p.normal.x, p.normal.y)?;
            let v: Vec<(f64, f64, f64)> = p
                .vertices()
                .map(|v| (s * v.location.x, v.location.y, s * v.bulge))
                .collect();
            (
                "POLYLINE",
                bulged(&v, p.is_closed(), chord_tol),
                p.is_closed(),
            )
        }
        EntityType::Line(l) => (
            "LINE",
            vec![Vec2::new(l.p1.x, l.p1.y), Vec2::new(l.p2.x, l.p2.y)],
            false,
        ),
        EntityType::Arc(a) => {
            let s = normal(a.normal.z, a.normal.x, a.normal.y)?;
            if !(a.radius.is_finite() && a.radius > 0.0) {
                return Err(format!("radius {} is not a positive number", a.radius));
            }
            let (a0, a1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
            let mut sweep = (a1 - a0).rem_euclid(2.0 * std::f64::consts::PI);
            if sweep == 0.0 {
                sweep = 2.0 * std::f64::consts::PI;
            }
            let c = Vec2::new(a.center.x, a.center.y);
            let at = |t: f64| c + a.radius * Vec2::new(t.cos(), t.sin());
            let mut pts = vec![at(a0)];
            arc_points(c, a.radius, a0, sweep, at(a1), chord_tol, &mut pts);
            let pts = pts.into_iter().map(|p| Vec2::new(s * p.x, p.y)).collect();
            ("ARC", pts, false)
        }
        EntityType::Circle(ci) => {
            let s = normal(ci.normal.z, ci.normal.x, ci.normal.y)?;
            if !(ci.radius.is_finite() && ci.radius > 0.0) {
                return Err(format!("radius {} is not a positive number", ci.radius));
            }
            let c = Vec2::new(s * ci.center.x, ci.center.y);
            let mut pts = vec![c + Vec2::new(ci.radius, 0.0)];
            arc_points(
                c,
                ci.radius,
                0.0,
                2.0 * std::f64::consts::PI,
                c + Vec2::new(ci.radius, 0.0),
                chord_tol,
                &mut pts,
            );
            pts.pop();
            ("CIRCLE", pts, true)
        }
        _ => return Ok(None),
    };
    if let Some(i) = points
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(format!("point {i} is not finite"));
    }
    Ok(Some(Piece {
        handle,
        what,
        points,
        closed,
    }))
}

/// A closed loop and, per edge `i` (from point `i` to `i + 1`), the handle it came from.
#[derive(Debug, Clone)]
struct Loop {
    points: Vec<Vec2>,
    handles: Vec<String>,
    /// The first entity of the loop (for messages even when it has no edge).
    origin: String,
}

fn signed_area(p: &[Vec2]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        / 2.0
}

fn centroid(p: &[Vec2]) -> Vec2 {
    crate::geometry::polygon::signed_area_and_centroid(p).1
}

/// Joins the open pieces end to end into loops. `eps`: the join distance.
fn join(pieces: Vec<Piece>, eps: f64, path: &Path) -> Result<Vec<Loop>, PartFileError> {
    let mut loops = Vec::new();
    let mut open: Vec<Piece> = Vec::new();
    for p in pieces {
        if p.closed {
            let n = p.points.len();
            loops.push(Loop {
                handles: vec![p.handle.clone(); n],
                points: p.points,
                origin: p.handle,
            });
        } else if p.points.len() >= 2 {
            open.push(p);
        }
    }
    // Ends on a grid of cell `eps`: a lookup looks at the 3×3 cells around a point.
    let cell = |q: Vec2| ((q.x / eps).floor() as i64, (q.y / eps).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<(usize, bool)>> = HashMap::new();
    for (i, p) in open.iter().enumerate() {
        for (at_end, q) in [
            (false, p.points[0]),
            (true, *p.points.last().expect("2 points")),
        ] {
            grid.entry(cell(q)).or_default().push((i, at_end));
        }
    }
    let near = |q: Vec2, used: &[bool], skip: usize| -> Vec<(usize, bool)> {
        let (cx, cy) = cell(q);
        let mut out = Vec::new();
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(v) = grid.get(&(cx + dx, cy + dy)) {
                    for &(i, at_end) in v {
                        if i == skip || used[i] {
                            continue;
                        }
                        let e = if at_end {
                            *open[i].points.last().expect("2 points")
                        } else {
                            open[i].points[0]
                        };
                        if (e - q).norm() <= eps {
                            out.push((i, at_end));
                        }
                    }
                }
            }
        }
        out
    };
    let mut used = vec![false; open.len()];
    for start in 0..open.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut points = open[start].points.clone();
        let mut handles = vec![open[start].handle.clone(); points.len() - 1];
        let first = points[0];
        let mut last_piece = start;
        loop {
            let end = *points.last().expect("points");
            if points.len() > 2 && (end - first).norm() <= eps {
                points.pop();
                break; // closed
            }
            let cands = near(end, &used, last_piece);
            match cands.len() {
                0 => {
                    let p = &open[last_piece];
                    return Err(invalid(
                        path,
                        format!("entity {} ({})", p.handle, p.what),
                        format!(
                            "open contour: its end at ({}, {}) meets no other entity's end \
                             (a closed outline is needed; gaps up to {eps:e} are joined)",
                            end.x, end.y
                        ),
                    ));
                }
                1 => {}
                _ => {
                    let names: Vec<String> = std::iter::once(last_piece)
                        .chain(cands.iter().map(|c| c.0))
                        .map(|i| format!("{} ({})", open[i].handle, open[i].what))
                        .collect();
                    return Err(invalid(
                        path,
                        format!("entity {}", open[last_piece].handle),
                        format!(
                            "the outline branches at ({}, {}): entities {} meet there",
                            end.x,
                            end.y,
                            names.join(", ")
                        ),
                    ));
                }
            }
            let (j, at_end) = cands[0];
            used[j] = true;
            let mut next = open[j].points.clone();
            if at_end {
                next.reverse();
            }
            handles.extend(std::iter::repeat_n(open[j].handle.clone(), next.len() - 1));
            points.extend(next.into_iter().skip(1));
            last_piece = j;
        }
        handles.truncate(points.len());
        while handles.len() < points.len() {
            handles.push(open[last_piece].handle.clone());
        }
        loops.push(Loop {
            points,
            handles,
            origin: open[start].handle.clone(),
        });
    }
    // Drop repeated consecutive points (a closing vertex given twice, zero-length lines).
    for l in &mut loops {
        let mut pts = Vec::with_capacity(l.points.len());
        let mut hs = Vec::with_capacity(l.points.len());
        for (i, &p) in l.points.iter().enumerate() {
            if pts.last().is_some_and(|&q: &Vec2| (p - q).norm() <= eps) {
                continue;
            }
            pts.push(p);
            hs.push(l.handles[i].clone());
        }
        while pts.len() > 1 && (pts[pts.len() - 1] - pts[0]).norm() <= eps {
            pts.pop();
            hs.pop();
        }
        l.points = pts;
        l.handles = hs;
    }
    Ok(loops)
}

/// Whether segments `ab` and `cd` intersect (touching counts).
fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let orient = |p: Vec2, q: Vec2, r: Vec2| {
        let v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0) {
        return true;
    }
    (o1 == 0 && on(a, b, c))
        || (o2 == 0 && on(a, b, d))
        || (o3 == 0 && on(c, d, a))
        || (o4 == 0 && on(c, d, b))
}

/// The first pair of edges of `loops` that meet, other than neighbours of one loop:
/// `(loop, edge)` twice. A sweep over x.
fn find_crossing(loops: &[Loop]) -> Option<((usize, usize), (usize, usize))> {
    let mut segs: Vec<(f64, f64, usize, usize)> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        let n = l.points.len();
        for i in 0..n {
            let (a, b) = (l.points[i], l.points[(i + 1) % n]);
            segs.push((a.x.min(b.x), a.x.max(b.x), li, i));
        }
    }
    segs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let seg = |li: usize, i: usize| {
        let l = &loops[li];
        (l.points[i], l.points[(i + 1) % l.points.len()])
    };
    let mut active: Vec<usize> = Vec::new();
    for k in 0..segs.len() {
        let (x0, _, li, i) = segs[k];
        active.retain(|&j| segs[j].1 >= x0);
        let (a, b) = seg(li, i);
        for &j in &active {
            let (_, _, lj, jj) = segs[j];
            if li == lj {
                let n = loops[li].points.len();
                if jj == i || (jj + 1) % n == i || (i + 1) % n == jj {
                    continue;
                }
            }
            let (c, d) = seg(lj, jj);
            let (ylo, yhi) = (a.y.min(b.y), a.y.max(b.y));
            if c.y.max(d.y) < ylo || c.y.min(d.y) > yhi {
                continue;
            }
            if segments_meet(a, b, c, d) {
                return Some(((lj, jj), (li, i)));
            }
        }
        active.push(k);
    }
    None
}

fn inside(p: Vec2, poly: &[Vec2]) -> bool {
    let n = poly.len();
    let mut c = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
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
    let bytes = std::fs::read(path).map_err(|source| PartFileError::Read {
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
    let units = unit_name(drawing.header.default_drawing_units);
    let mut pieces = Vec::new();
    let mut problems = Vec::new();
    let mut count = 0usize;
    for e in drawing.entities() {
        count += 1;
        match piece(e, opts.chord_tol) {
            Ok(Some(p)) => pieces.push(p),
            Ok(None) => {}
            Err(m) => problems.push(PartProblem::new(
                format!("entity {}", e.common.handle.as_string()),
                m,
            )),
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
