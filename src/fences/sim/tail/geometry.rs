//! The tail simulator's geometry: the flush edge's lever ([`EdgeGeometry`]) and the tail's
//! points by tangent angle ([`Curve`]).

use crate::angle;
use crate::fences::tail::TailShape;
use crate::geometry::hull::edge_normal;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;

/// The lever geometry of the flush edge, part frame (about the CM).
#[derive(Debug, Clone, Copy)]
pub(super) struct EdgeGeometry {
    /// The edge's first vertex (a point of its line).
    pub(super) p0: Vec2,
    /// The edge's outward normal's angle.
    pub(super) nu: f64,
    /// The edge's outward normal.
    pub(super) nu_v: Vec2,
    /// The CM's foot `F`.
    pub(super) foot: Vec2,
    /// The unit vector from `F` to the trailing end `A`.
    pub(super) dir: Vec2,
    /// `e = |FA|`.
    pub(super) e: f64,
    /// The edge's direction angle (from its first vertex to its second).
    pub(super) alpha: f64,
}

impl EdgeGeometry {
    /// The lever geometry of hull edge `edge` (`left`: on the left rail, where `A` is the
    /// edge's second vertex; on the right, its first).
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] for an index out of range or an edge whose foot
    /// is not strictly inside it.
    pub(super) fn new(hull: &[Vec2], edge: usize, left: bool) -> Result<Self, MechanicsError> {
        let m = hull.len();
        if m < 3 || edge >= m {
            return Err(MechanicsError::InvalidParameter {
                name: "edge",
                requirement: "a hull edge index",
                value: edge as f64,
            });
        }
        let (p0, p1) = (hull[edge], hull[(edge + 1) % m]);
        let nu = edge_normal(hull, edge);
        let nu_v = angle::unit(nu);
        let foot = nu_v * nu_v.dot(&p0);
        let a_pt = if left { p1 } else { p0 };
        let fa = a_pt - foot;
        let e = fa.norm();
        if !(e > 0.0 && (p1 - p0).dot(&(foot - p0)) > 0.0 && (p0 - p1).dot(&(foot - p1)) > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name: "edge",
                requirement: "a stable edge (the CM's foot strictly inside it)",
                value: edge as f64,
            });
        }
        let d = p1 - p0;
        Ok(Self {
            p0,
            nu,
            nu_v,
            foot,
            dir: fa / e,
            e,
            alpha: d.y.atan2(d.x),
        })
    }
}

/// A tail's points by tangent angle, from its start: [`TailShape::point_at`] from the
/// origin, in logarithmic time (the points at the pieces' ends computed once).
pub(super) struct Curve<'a> {
    shape: &'a TailShape,
    pts: Vec<Vec2>,
}

impl<'a> Curve<'a> {
    /// The curve of `shape`.
    pub(super) fn new(shape: &'a TailShape) -> Self {
        Self {
            shape,
            pts: shape.points(Vec2::zeros()),
        }
    }

    /// The point of tangent angle `g`, clamped to the tail's angles.
    pub(super) fn at(&self, g: f64) -> Vec2 {
        let nodes = &self.shape.nodes;
        let last = nodes.len() - 1;
        if g >= nodes[0] {
            return self.pts[0];
        }
        if g <= nodes[last] {
            return self.pts[last];
        }
        // The piece from nodes[i] > g down to nodes[i + 1] ≤ g.
        let i = nodes[1..].partition_point(|&x| x > g);
        let (g1, r) = (nodes[i], self.shape.radii[i]);
        let dx = r * (g.cos() - g1.cos());
        let dy = r * (g1.sin() - g.sin());
        let d = if self.shape.side.exit_sense() > 0.0 {
            Vec2::new(dx, dy)
        } else {
            Vec2::new(-dx, dy)
        };
        self.pts[i] + d
    }
}
