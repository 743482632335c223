//! DXF entities as pieces of outline: lines, arcs and polylines flattened to chords.

use dxf::entities::EntityType;
use thiserror::Error as ThisError;

use crate::io::dxf::options::MAX_CHORDS_PER_ARC;
use crate::math::Vec2;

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
    /// A point of the flattened entity is not finite.
    #[error("point {index} is not finite")]
    PointNotFinite {
        /// The point's index in the piece.
        index: usize,
    },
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
pub(super) fn bulged(vertices: &[(f64, f64, f64)], closed: bool, chord_tol: f64) -> Vec<Vec2> {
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
                bulged(&v, p.is_closed(), chord_tol),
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
