//! The adversarial supports of the simulation: nearly all the weight where the tip pushes
//! at the exit, balanced about the CM.

use crate::angle;
use crate::fences::sim::world::cross;
use crate::geometry::contains::{locate_point, PointLocation};
use crate::geometry::hull::edge_normal;
use crate::math::{rotate, Vec2};
use crate::mechanics::support::Support;
use crate::tol::Tolerances;
use crate::tol::{BELT_SIM_LENGTH, DIVISION_FLOOR, SUPPORT_RIM_INSET};

/// Whether `q` lies strictly inside the polygon `poly`.
fn inside(poly: &[Vec2], q: Vec2) -> bool {
    locate_point(poly, q, 0.0) == PointLocation::Inside
}

/// The point of the part (polygon about the CM) on the ray from the CM along `dir`, just
/// inside where the ray first leaves the part.
fn rim_along(poly: &[Vec2], dir: Vec2) -> Option<Vec2> {
    let u = dir / dir.norm();
    let m = poly.len();
    let mut best = f64::INFINITY;
    for k in 0..m {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        let e = b - a;
        let den = cross(u, e);
        if den.abs() < DIVISION_FLOOR {
            continue;
        }
        // u t = a + e s.
        let t = cross(a, e) / den;
        let s = cross(a, u) / den;
        if t > 0.0 && (0.0..=1.0).contains(&s) {
            best = best.min(t);
        }
    }
    let q = u * (best * (1.0 - SUPPORT_RIM_INSET));
    (best.is_finite() && inside(poly, q)).then_some(q)
}

/// Adversarial supports concentrated near the part's rim where the tip pushes at the exit:
/// for every hull vertex, nearly all the weight just inside it (balanced about the CM by
/// one point on the opposite rim); for every hull edge, the weight at both its ends; for
/// every hull edge whose CM foot lies inside it, the weight at the foot.
pub(super) fn adversarial_supports(poly: &[Vec2], hull: &[Vec2], tol: &Tolerances) -> Vec<Support> {
    let m = hull.len();
    let shrink = 1.0 - SUPPORT_RIM_INSET;
    let mut out = Vec::new();
    let balanced = |pts: Vec<Vec2>, out: &mut Vec<Support>| {
        // Equal weights on `pts`, balanced through the CM by two points on the opposite rim,
        // 15° either side of the ray opposite their mean (two points, not one: a support on
        // one line through the CM is degenerate for the COR solver).
        let mean = pts.iter().fold(Vec2::zeros(), |a, p| a + p) / pts.len() as f64;
        if mean.norm() <= BELT_SIM_LENGTH * hull.iter().map(|h| h.norm()).fold(0.0, f64::max) {
            return;
        }
        let g = 15f64.to_radians();
        let (Some(c1), Some(c2)) = (
            rim_along(poly, rotate(-mean, g)),
            rim_along(poly, rotate(-mean, -g)),
        ) else {
            return;
        };
        // w1 c1 + w2 c2 = −mean (the points of `pts` weigh 1 in all).
        let det = cross(c1, c2);
        if det.abs() < DIVISION_FLOOR {
            return;
        }
        let w1 = cross(-mean, c2) / det;
        let w2 = cross(c1, -mean) / det;
        if !(w1 > 0.0 && w2 > 0.0) {
            return;
        }
        let k = pts.len() as f64;
        let mut w = vec![1.0 / k; pts.len()];
        w.extend([w1, w2]);
        let mut p = pts;
        p.extend([c1, c2]);
        if let Ok(s) = Support::new(p, w, tol) {
            out.push(s);
        }
    };
    for v in hull {
        if inside(poly, v * shrink) {
            balanced(vec![v * shrink], &mut out);
        }
    }
    for j in 0..m {
        let (a, b) = (hull[j] * shrink, hull[(j + 1) % m] * shrink);
        if inside(poly, a) && inside(poly, b) {
            balanced(vec![a, b], &mut out);
        }
    }
    for j in 0..m {
        let (p0, p1) = (hull[j], hull[(j + 1) % m]);
        let nu = angle::unit(edge_normal(hull, j));
        let foot = nu * nu.dot(&p0);
        if (p1 - p0).dot(&(foot - p0)) > 0.0 && (p0 - p1).dot(&(foot - p1)) > 0.0 {
            let q = foot * shrink;
            if inside(poly, q) {
                balanced(vec![q], &mut out);
            }
        }
    }
    out
}
