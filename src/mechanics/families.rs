//! The support families the simulations draw from, one set for the plans' evidence
//! ([`crate::evidence`]) and the belt simulation of fence designs: random tripods and
//! k-point supports inside the part (section 3.3), tripods and k-point supports on its
//! corners (the COR-locus extremes come from them), and *adversarial* supports concentrated
//! where a fence's tip pushes at the exit ([`adversarial_supports`]). [`draw_cycling`] and
//! [`draw_belt`] are the two schedules that cycle through them, run by run.

use rand::Rng;

use crate::angle;
use crate::geometry::contains::{locate_point, PointLocation};
use crate::geometry::hull::edge_normal;
use crate::math::{rotate, Vec2};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::support::{Support, SupportSampler};
use crate::tol::Tolerances;
use crate::tol::{BELT_SIM_LENGTH, DIVISION_FLOOR, SUPPORT_RIM_INSET};

/// A support family (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// A uniform random tripod inside the part.
    Tripod,
    /// A uniform random k-point support inside the part (`k ≥ 4`).
    KPoint,
    /// A support on the part's corners (rim).
    Rim,
    /// An adversarial support near the rim ([`adversarial_supports`]).
    Adversarial,
}

/// The schedule of the plans' evidence: family `family` of run `r` (`r % 4`): a random
/// tripod (0), a random k-point support, `k` from 4 to 8 (1), a tripod on the hull's corners
/// holding the CM, from `corners` when there is one (2), a k-point support on the corners
/// (3). A family the part cannot give (a rectangle has no corner tripod with the CM strictly
/// inside) falls back to the next one (3, then 0), and the family returned says what was
/// drawn.
///
/// # Errors
///
/// The sampler's last error when no family gives a support.
pub fn draw_cycling<R: Rng + ?Sized>(
    sampler: &SupportSampler,
    corners: &[Support],
    family: usize,
    rng: &mut R,
) -> Result<(Support, Family), MechanicsError> {
    let mut last = None;
    for f in [family, 3, 0] {
        let r = match f {
            0 => sampler.tripod(rng).map(|s| (s, Family::Tripod)),
            1 => {
                let k = rng.random_range(4..=8);
                sampler.k_point(rng, k).map(|s| (s, Family::KPoint))
            }
            2 if !corners.is_empty() => {
                let i = rng.random_range(0..corners.len());
                Ok((corners[i].clone(), Family::Rim))
            }
            2 => continue,
            _ => {
                let k = rng.random_range(4..=8);
                sampler.corner_k_point(rng, k).map(|s| (s, Family::Rim))
            }
        };
        match r {
            Ok(drawn) => return Ok(drawn),
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("the fallback families were tried"))
}

/// The schedule of the belt simulation, pass `pass` (`pass % 4`): uniform tripods (0 and
/// 2), a corner tripod (1, and 3 when there are no adversarial supports; when the part has
/// no corner tripod, `tripods` false, a corner 4-point support or else a random 6-point
/// one), an adversarial support of `adversarial` in turn (3).
///
/// # Errors
///
/// The sampler's error.
pub fn draw_belt<R: Rng + ?Sized>(
    sampler: &SupportSampler,
    tripods: bool,
    adversarial: &[Support],
    pass: usize,
    rng: &mut R,
) -> Result<(Support, Family), MechanicsError> {
    match pass % 4 {
        3 if !adversarial.is_empty() => Ok((
            adversarial[(pass / 4) % adversarial.len()].clone(),
            Family::Adversarial,
        )),
        1 | 3 if tripods => sampler.corner_tripod(rng).map(|s| (s, Family::Rim)),
        1 | 3 => sampler
            .corner_k_point(rng, 4)
            .map(|s| (s, Family::Rim))
            .or_else(|_| sampler.k_point(rng, 6).map(|s| (s, Family::KPoint))),
        _ => sampler.tripod(rng).map(|s| (s, Family::Tripod)),
    }
}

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
        let den = u.perp(&e);
        if den.abs() < DIVISION_FLOOR {
            continue;
        }
        // u t = a + e s.
        let t = a.perp(&e) / den;
        let s = a.perp(&u) / den;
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
pub fn adversarial_supports(poly: &[Vec2], hull: &[Vec2], tol: &Tolerances) -> Vec<Support> {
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
        let det = c1.perp(&c2);
        if det.abs() < DIVISION_FLOOR {
            return;
        }
        let w1 = (-mean).perp(&c2) / det;
        let w2 = c1.perp(&-mean) / det;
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
