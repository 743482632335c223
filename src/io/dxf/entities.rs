//! DXF entities as pieces of outline: lines, arcs and polylines flattened to chords.

use dxf::entities::EntityType;
use thiserror::Error as ThisError;

use crate::io::dxf::options::MAX_CHORDS_PER_ARC;
use crate::math::Vec2;
use crate::tol::STRAIGHT_BULGE;

/// A piece of outline from one entity: its points in order, closed or open.
#[derive(Debug, Clone)]
pub(super) struct Piece {
    pub(super) handle: String,
    pub(super) what: &'static str,
    pub(super) points: Vec<Vec2>,
    pub(super) closed: bool,
}

/// Why an entity cannot be a piece of outline (a problem of the part file, named by the
/// entity's handle).
#[derive(Debug, Clone, PartialEq, ThisError)]
pub(super) enum EntityError {
    /// Its extrusion direction has a coordinate that is not finite.
    #[error("its extrusion direction is not finite")]
    ExtrusionNotFinite,
    /// Its extrusion direction is not along the Z axis.
    #[error("it is not in the XY plane (extrusion direction off the Z axis)")]
    NotInPlane,
    /// A 3D polyline or a mesh.
    #[error("a 3D polyline or mesh, not a 2D outline")]
    NotPlanar,
    /// An arc or circle whose radius is not a positive number.
    #[error("radius {radius} is not a positive number")]
    Radius {
        /// The radius.
        radius: f64,
    },
    /// A vertex's bulge (group code 42) is NaN or infinite.
    #[error("vertex {vertex} has bulge {bulge} (group code 42), which is not a finite number")]
    BulgeNotFinite {
        /// The vertex's index in the polyline.
        vertex: usize,
        /// The bulge.
        bulge: f64,
    },
    /// A point of the flattened entity is not finite.
    #[error("point {index} is not finite")]
    PointNotFinite {
        /// The point's index in the piece.
        index: usize,
    },
}

/// How many chords flatten an arc of radius `r` sweeping `sweep` radians within
/// `chord_tol` (at least 4, at most [`MAX_CHORDS_PER_ARC`]).
fn chord_count(r: f64, sweep: f64, chord_tol: f64) -> usize {
    let per = if chord_tol < r {
        2.0 * (1.0 - chord_tol / r).acos()
    } else {
        std::f64::consts::PI
    };
    ((sweep.abs() / per).ceil() as usize).clamp(4, MAX_CHORDS_PER_ARC)
}

/// Points of the arc from angle `a0` sweeping `sweep` (radians, signed) about `c` with
/// radius `r`, without the start point, ending exactly at `end`.
pub(super) fn arc_points(
    c: Vec2,
    r: f64,
    a0: f64,
    sweep: f64,
    end: Vec2,
    chord_tol: f64,
    out: &mut Vec<Vec2>,
) {
    let n = chord_count(r, sweep, chord_tol);
    for k in 1..n {
        let a = a0 + sweep * k as f64 / n as f64;
        out.push(c + r * Vec2::new(a.cos(), a.sin()));
    }
    out.push(end);
}

/// Points of the arc from `p` to `q` with bulge `b` (`tan` of a quarter of its signed
/// sweep), without `p` and `q`. Each point is `p` plus the rotation's displacement of `p`
/// about the centre, so a flat arc (a far centre) costs no precision; a bulge below
/// [`STRAIGHT_BULGE`] in magnitude is a straight segment and adds no point.
fn bulge_points(p: Vec2, q: Vec2, b: f64, chord_tol: f64, out: &mut Vec<Vec2>) {
    let d = q - p;
    if b.abs() < STRAIGHT_BULGE || d.norm() == 0.0 {
        return;
    }
    let sweep = 4.0 * b.atan();
    // From the centre to p: the centre is (1 − b²)/(4b) chords to the left of the midpoint.
    let v = -0.5 * d - Vec2::new(-d.y, d.x) * ((1.0 - b * b) / (4.0 * b));
    let n = chord_count(v.norm(), sweep, chord_tol);
    for k in 1..n {
        let phi = sweep * k as f64 / n as f64;
        let (sin, cos_m1) = (phi.sin(), -2.0 * (0.5 * phi).sin().powi(2));
        out.push(p + Vec2::new(cos_m1 * v.x - sin * v.y, sin * v.x + cos_m1 * v.y));
    }
}

/// The points of a polyline with bulges (`(x, y, bulge)`), flattened; a closed polyline
/// gets its closing segment's bulge too.
///
/// # Errors
///
/// [`EntityError::BulgeNotFinite`] for a NaN or infinite bulge (on any vertex, used or
/// not).
pub(super) fn bulged(
    vertices: &[(f64, f64, f64)],
    closed: bool,
    chord_tol: f64,
) -> Result<Vec<Vec2>, EntityError> {
    if let Some(i) = vertices.iter().position(|v| !v.2.is_finite()) {
        return Err(EntityError::BulgeNotFinite {
            vertex: i,
            bulge: vertices[i].2,
        });
    }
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
        bulge_points(p, Vec2::new(qx, qy), b, chord_tol, &mut out);
    }
    Ok(out)
}

/// The name of an outline entity's type (`LWPOLYLINE`, ...), or `None` for an entity that
/// is not outline.
pub(super) fn kind(e: &EntityType) -> Option<&'static str> {
    Some(match e {
        EntityType::LwPolyline(_) => "LWPOLYLINE",
        EntityType::Polyline(_) => "POLYLINE",
        EntityType::Line(_) => "LINE",
        EntityType::Arc(_) => "ARC",
        EntityType::Circle(_) => "CIRCLE",
        _ => return None,
    })
}

/// The entity's outline piece, or `None` for an entity that is not outline.
pub(super) fn piece(
    e: &dxf::entities::Entity,
    chord_tol: f64,
) -> Result<Option<Piece>, EntityError> {
    let handle = e.common.handle.as_string();
    let normal = |z: f64, x: f64, y: f64| -> Result<f64, EntityError> {
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(EntityError::ExtrusionNotFinite);
        }
        if x.abs() > 1e-9 || y.abs() > 1e-9 || z == 0.0 {
            return Err(EntityError::NotInPlane);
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
                bulged(&v, p.is_closed(), chord_tol)?,
                p.is_closed(),
            )
        }
        EntityType::Polyline(p) => {
            if p.is_3d_polyline() || p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                return Err(EntityError::NotPlanar);
            }
            let s = normal(p.normal.z, p.normal.x, p.normal.y)?;
            let v: Vec<(f64, f64, f64)> = p
                .vertices()
                .map(|v| (s * v.location.x, v.location.y, s * v.bulge))
                .collect();
            (
                "POLYLINE",
                bulged(&v, p.is_closed(), chord_tol)?,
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
                return Err(EntityError::Radius { radius: a.radius });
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
                return Err(EntityError::Radius { radius: ci.radius });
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
        return Err(EntityError::PointNotFinite { index: i });
    }
    Ok(Some(Piece {
        handle,
        what,
        points,
        closed,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_turn_bulge_is_a_semicircle_and_a_tiny_one_adds_no_point() {
        let (p, q) = (Vec2::new(30.0, 0.0), Vec2::new(30.0, 10.0));
        let mut out = Vec::new();
        bulge_points(p, q, 1.0, 0.01, &mut out);
        assert!(out.len() > 4);
        let c = Vec2::new(30.0, 5.0);
        for v in &out {
            assert!(((v - c).norm() - 5.0).abs() < 1e-12 && v.x > 30.0, "{v:?}");
        }
        for b in [1e-300, -1e-13, 0.0] {
            out.clear();
            bulge_points(p, q, b, 0.01, &mut out);
            assert!(out.is_empty(), "bulge {b}: {out:?}");
        }
        let e = bulged(&[(0.0, 0.0, 0.0), (1.0, 0.0, f64::NAN)], false, 0.01);
        assert!(matches!(
            e,
            Err(EntityError::BulgeNotFinite { vertex: 1, .. })
        ));
    }
}
