//! Curved fence tails: the shortest tail that keeps the part's edge flush while the fence
//! turns from its angle `β` to the tail's end angle `γ_end`, for every support distribution,
//! every edge the fence may hold and every part within its tolerances (`docs/fences.md`,
//! *Curved tails*).
//!
//! # The rule
//!
//! On a tail of tangent angle `γ` (to the belt's motion) and radius of curvature `R(γ)`, a
//! part resting on a hull edge (CM at distance `h` from the edge, the CM's foot `F` at `e`
//! from the edge's trailing end `A`) is pushed at the tangent point `P`, `k` behind `F`. Per
//! unit belt travel it turns at `ω = sin γ / (k + t·r)` (equation 3, `r` the COR, `t` the unit
//! vector from `A` to `F`) and the contact drifts along the edge at
//! `dk/dx = cos γ − ω (R + h + n·r)` (`n` the inward normal). The part keeps the edge as long
//! as `k < e`; at `k = e` the COR lies in the locus `L(a, e)` of the part's disk, so the
//! contact never reaches `A` when
//!
//! ```text
//! R(γ) ≥ R*(γ) = max over r ∈ L(a, e) of ŷ·(r − A) / sin γ
//!             = (S(γ) + e cos γ) / sin γ − h,   S(γ) = max over r ∈ L(a, e) of u(γ)·r,
//! ```
//!
//! `u(γ) = cos γ t − sin γ n` the belt's direction in the edge's frame. The locus does not
//! depend on `h`, grows with `a` (more supports) and is symmetric about the CM's line along
//! `t`.
//!
//! # The bound computed
//!
//! [`design_tail`] takes, per piece of the tail, a radius that bounds `R*` from above over
//! the piece's angles widened by the angle tolerance `ε` (the fence may be set `ε` off, and
//! the tail turns with it), over the edges given, and over the part tolerances `δ = cm +
//! vertex`: the locus of the largest disk `a + δ` (monotone), the smallest `h − δ`
//! (monotone), and `e` at `e − δ`, `e`, `e + δ` (sampled; `e` is not monotone). `S` is the
//! largest of the locus polyline's vertices plus its sagitta (the boundary lies within the
//! sagitta of its chords), and between angles the numerator is Lipschitz with constant
//! `M = max |r − A|` over the locus, so `max N ≤ (N(γ₁) + N(γ₂) + M |γ₂ − γ₁|) / 2` on each
//! half-piece. The tail is the chain of circular arcs of those radii, pieces spaced evenly
//! in `ln sin γ` (the tail's arc length is `∫ R dγ ≈ L ln sin γ` near the belt's direction).
//!
//! Near the belt's direction `R* ≈ (e + a²/e) cot γ − h`, a tractrix offset by `h`: no finite
//! tail reaches `γ = 0`, so a tail stops at `γ_end` and the part leaves its end like a
//! straight fence's tip at `γ_end`, turning by less than `γ_end` ([`super::exit`]).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::geometry::hull::edge_normal;
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::PushGeometry;
use crate::tol::Tolerances;

/// The default tail end angle, degrees from the belt's direction of motion.
pub const DEFAULT_TAIL_END_DEG: f64 = 1.0;

/// Pieces (circular arcs) of a designed tail.
pub const TAIL_PIECES: usize = 128;

/// Points of the COR-locus polyline a tail is bounded with.
const LOCUS_POINTS: usize = 256;

/// A curved tail as a design file states it: the chain of circular arcs through
/// `polyline`, each arc leaving its point at that point's `tangent_deg` and reaching the
/// next point at the next one's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tail {
    /// The tangent's angle to the belt's motion at the tail's end (degrees).
    pub end_angle_deg: f64,
    /// Arc length of the tail.
    pub length: f64,
    /// How far the tail reaches across the belt, from its start.
    pub across: f64,
    /// How far the tail reaches along the belt, from its start.
    pub along: f64,
    /// The arcs' end points in belt coordinates (`x` from the left rail, `y` along the
    /// belt), the first at the end of the straight section.
    pub polyline: Vec<(f64, f64)>,
    /// The tangent's angle to the belt's motion at each point of `polyline` (degrees).
    pub tangent_deg: Vec<f64>,
}

/// A tail's shape: piece `i` is an arc of radius `radii[i]` from tangent angle `nodes[i]` to
/// `nodes[i + 1]` (radians, decreasing from the fence angle to the end angle).
#[derive(Debug, Clone, PartialEq)]
pub struct TailShape {
    /// The rail the fence is on (the right rail mirrors the left).
    pub side: Side,
    /// Tangent angles at the pieces' ends, `nodes[0] = β`, last the end angle.
    pub nodes: Vec<f64>,
    /// The pieces' radii of curvature (0: a corner).
    pub radii: Vec<f64>,
}

impl TailShape {
    /// The unit tangent (downstream) at tangent angle `g`.
    pub fn tangent(&self, g: f64) -> Vec2 {
        let (s, c) = g.sin_cos();
        match self.side {
            Side::Left => Vec2::new(s, c),
            Side::Right => Vec2::new(-s, c),
        }
    }

    /// The displacement of an arc of radius `r` from tangent angle `g1` down to `g0`.
    fn chord(&self, r: f64, g1: f64, g0: f64) -> Vec2 {
        let dx = r * (g0.cos() - g1.cos());
        let dy = r * (g1.sin() - g0.sin());
        match self.side {
            Side::Left => Vec2::new(dx, dy),
            Side::Right => Vec2::new(-dx, dy),
        }
    }

    /// The points at the pieces' ends, from `start`.
    pub fn points(&self, start: Vec2) -> Vec<Vec2> {
        let mut p = start;
        let mut out = vec![p];
        for (i, &r) in self.radii.iter().enumerate() {
            p += self.chord(r, self.nodes[i], self.nodes[i + 1]);
            out.push(p);
        }
        out
    }

    /// The point of the tail (from `start`) whose tangent angle is `g`, clamped to the tail's
    /// angles.
    pub fn point_at(&self, start: Vec2, g: f64) -> Vec2 {
        let mut p = start;
        for (i, &r) in self.radii.iter().enumerate() {
            let (g1, g0) = (self.nodes[i], self.nodes[i + 1]);
            if g >= g0 {
                return p + self.chord(r, g1, g.min(g1));
            }
            p += self.chord(r, g1, g0);
        }
        p
    }

    /// The tangent angle at the start.
    pub fn start_angle(&self) -> f64 {
        self.nodes[0]
    }

    /// The tangent angle at the end.
    pub fn end_angle(&self) -> f64 {
        *self.nodes.last().expect("a tail has nodes")
    }

    /// Arc length.
    pub fn length(&self) -> f64 {
        self.radii
            .iter()
            .enumerate()
            .map(|(i, r)| r * (self.nodes[i] - self.nodes[i + 1]))
            .sum()
    }

    /// The end point's offset from the start: across the belt (positive into the belt from
    /// the fence's rail) and along it.
    pub fn extent(&self) -> (f64, f64) {
        let d = self.points(Vec2::zeros());
        let end = d.last().copied().unwrap_or_else(Vec2::zeros);
        (end.x.abs(), end.y)
    }

    /// The same shape with every radius scaled by `s` (the curve scaled about its start).
    pub fn scaled(&self, s: f64) -> TailShape {
        TailShape {
            side: self.side,
            nodes: self.nodes.clone(),
            radii: self.radii.iter().map(|r| r * s).collect(),
        }
    }

    /// The same shape on a fence turned by `e` about its anchor (positive `e` increases the
    /// fence's angle to the belt's motion, on either rail): every tangent angle shifted by
    /// `e`, the radii kept (the curve turned rigidly about its start).
    pub fn rotated(&self, e: f64) -> TailShape {
        TailShape {
            side: self.side,
            nodes: self.nodes.iter().map(|g| g + e).collect(),
            radii: self.radii.clone(),
        }
    }

    /// The part of the tail from tangent angle `beta` down (the tail of a fence at `beta`
    /// cut from one designed for a steeper fence: each piece keeps its radius, which bounds
    /// `R*` over the whole piece). `None` when `beta` is not within the tail's angles.
    pub fn cut(&self, beta: f64) -> Option<TailShape> {
        let end = self.end_angle();
        if !(beta > end && beta <= self.start_angle()) {
            return None;
        }
        let i = (0..self.radii.len()).find(|&i| self.nodes[i + 1] < beta)?;
        let mut nodes = vec![beta];
        nodes.extend_from_slice(&self.nodes[i + 1..]);
        Some(TailShape {
            side: self.side,
            nodes,
            radii: self.radii[i..].to_vec(),
        })
    }

    /// The part of the tail down to tangent angle `end` (a tail that hands the part on
    /// with its edge at `end` to the belt's motion instead of the full tail's end: each
    /// piece kept, or cut short, keeps its radius, which bounds `R*` over it). `None`
    /// unless `end` lies strictly within the tail's angles.
    pub fn truncate(&self, end: f64) -> Option<TailShape> {
        if !(end > self.end_angle() && end < self.start_angle()) {
            return None;
        }
        let k = (0..self.radii.len()).find(|&i| self.nodes[i + 1] <= end)?;
        let mut nodes = self.nodes[..=k].to_vec();
        nodes.push(end);
        Some(TailShape {
            side: self.side,
            nodes,
            radii: self.radii[..=k].to_vec(),
        })
    }

    /// The file's description of this shape starting at `start` (belt coordinates).
    pub fn to_tail(&self, start: Vec2) -> Tail {
        let (across, along) = self.extent();
        Tail {
            end_angle_deg: self.end_angle().to_degrees(),
            length: self.length(),
            across,
            along,
            polyline: self.points(start).iter().map(|p| (p.x, p.y)).collect(),
            tangent_deg: self.nodes.iter().map(|g| g.to_degrees()).collect(),
        }
    }

    /// The shape a file's [`Tail`] describes: the radii from its chords and tangents.
    ///
    /// # Errors
    ///
    /// A description of what is inconsistent: fewer than two points, tangents not
    /// decreasing, or a chord that is not the arc's.
    pub fn from_tail(side: Side, tail: &Tail) -> Result<TailShape, String> {
        let n = tail.polyline.len();
        if n < 2 || tail.tangent_deg.len() != n {
            return Err(format!(
                "a tail needs at least two points and one tangent per point, got {} points and \
                 {} tangents",
                n,
                tail.tangent_deg.len()
            ));
        }
        let nodes: Vec<f64> = tail.tangent_deg.iter().map(|g| g.to_radians()).collect();
        let mut radii = Vec::with_capacity(n - 1);
        for i in 0..n - 1 {
            let (g1, g0) = (nodes[i], nodes[i + 1]);
            if !(g1.is_finite() && g0.is_finite() && g0 < g1) {
                return Err(format!(
                    "tangent {} ({}°) is not below tangent {} ({}°)",
                    i + 2,
                    tail.tangent_deg[i + 1],
                    i + 1,
                    tail.tangent_deg[i]
                ));
            }
            let p = Vec2::new(tail.polyline[i].0, tail.polyline[i].1);
            let q = Vec2::new(tail.polyline[i + 1].0, tail.polyline[i + 1].1);
            let chord = q - p;
            let len = chord.norm();
            let r = len / (2.0 * (0.5 * (g1 - g0)).sin());
            let shape = TailShape {
                side,
                nodes: vec![g1, g0],
                radii: vec![r],
            };
            let want = shape.chord(r, g1, g0);
            if !r.is_finite() || (want - chord).norm() > 1e-6 * len.max(1e-9) + 1e-9 {
                return Err(format!(
                    "the chord from point {} to point {} is not an arc leaving at {}° and \
                     arriving at {}°",
                    i + 1,
                    i + 2,
                    tail.tangent_deg[i],
                    tail.tangent_deg[i + 1]
                ));
            }
            radii.push(r);
        }
        Ok(TailShape { side, nodes, radii })
    }
}

/// Why no tail can be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TailError {
    /// The CM's foot may lie at the edge's trailing end within the part tolerances: no
    /// finite tail keeps the edge.
    #[error(
        "the CM's foot on the edge with normal {normal_deg:.3}° lies within {e:.6} of its \
         trailing end on the {} rail, not more than the part tolerances ({delta:.6}): no tail \
         keeps that edge",
        .side.name()
    )]
    FootAtTrailingEnd {
        /// The edge's outward normal (part frame, degrees).
        normal_deg: f64,
        /// The rail.
        side: Side,
        /// The distance `e` from the foot to the trailing end.
        e: f64,
        /// The part tolerances `cm + vertex`.
        delta: f64,
    },
    /// The CM's foot is not on the edge: it is not a resting edge.
    #[error("the edge with normal {normal_deg:.3}° does not hold the CM's foot")]
    NotResting {
        /// The edge's outward normal (part frame, degrees).
        normal_deg: f64,
    },
    /// The end angle is not above the angle tolerance, or not below the fence's angle.
    #[error(
        "the tail's end angle {end_deg}° must be above the angle tolerance {tolerance_deg}° \
         and below the fence angle {beta_deg}°"
    )]
    EndAngle {
        /// The end angle (degrees).
        end_deg: f64,
        /// The angle tolerance (degrees).
        tolerance_deg: f64,
        /// The fence's angle (degrees).
        beta_deg: f64,
    },
    /// The COR locus could not be computed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
}

/// What a tail must hold, for one edge: the trailing end `A` and the foot's offsets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeLever {
    /// `e = |FA|`, the CM's foot to the edge's trailing end.
    pub e: f64,
    /// `h`, the CM's distance from the edge's line.
    pub h: f64,
}

/// The lever geometry of hull edge `edge` on `side`'s rail: `A` is the edge's end that
/// trails on that rail (left: the edge's second vertex, right: its first).
///
/// # Errors
///
/// [`TailError::NotResting`] when the CM's foot is not strictly inside the edge.
pub fn edge_lever(part: &Part, edge: usize, side: Side) -> Result<EdgeLever, TailError> {
    let hull = part.hull();
    let m = hull.len();
    let (p0, p1) = (hull[edge], hull[(edge + 1) % m]);
    let nu = edge_normal(hull, edge);
    let nu_v = angle::unit(nu);
    let h = nu_v.dot(&p0);
    let foot = nu_v * h;
    let inside = (p1 - p0).dot(&(foot - p0)) > 0.0 && (p0 - p1).dot(&(foot - p1)) > 0.0;
    if !inside {
        return Err(TailError::NotResting {
            normal_deg: nu.to_degrees(),
        });
    }
    let a_pt = match side {
        Side::Left => p1,
        Side::Right => p0,
    };
    Ok(EdgeLever {
        e: (a_pt - foot).norm(),
        h,
    })
}

/// The numerator `N(γ) = S(γ) + e cos γ` bounded from above on the locus `L(a, e)`, with
/// the Lipschitz constant of `N` in `γ`.
struct Numerator {
    points: Vec<Vec2>,
    sagitta: f64,
    e: f64,
    lipschitz: f64,
}

impl Numerator {
    fn new(a: f64, e: f64, h: f64, tol: &Tolerances) -> Result<Self, MechanicsError> {
        // The edge's frame: t = (0, 1), n = (1, 0); A = −h n − e t. The edge direction is at
        // π/2, the contact A, so the lever is e.
        let c = Vec2::new(-h, -e);
        let g = PushGeometry::new(a, c, 0.5 * std::f64::consts::PI)?;
        let b = g.boundary(LOCUS_POINTS, tol)?;
        let sagitta = b.max_sagitta();
        let points = b.points().to_vec();
        let far = points.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
        Ok(Self {
            points,
            sagitta,
            e,
            lipschitz: far + sagitta,
        })
    }

    /// An upper bound on `N(γ)`.
    fn at(&self, g: f64) -> f64 {
        let (s, c) = g.sin_cos();
        // u = cos γ t − sin γ n.
        let u = Vec2::new(-s, c);
        let best = self
            .points
            .iter()
            .map(|p| u.dot(p))
            .fold(f64::NEG_INFINITY, f64::max);
        best + self.sagitta + self.e * c
    }

    /// An upper bound on `N` over `[g0, g1]` from its values at the ends and the middle.
    fn max_over(&self, g0: f64, g1: f64) -> f64 {
        let gm = 0.5 * (g0 + g1);
        let (n0, nm, n1) = (self.at(g0), self.at(gm), self.at(g1));
        let w = 0.5 * (g1 - g0);
        let half = |x: f64, y: f64| 0.5 * (x + y + self.lipschitz * w);
        half(n0, nm).max(half(nm, n1))
    }
}

/// What the tail must hold and how it is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailSpec {
    /// The fence's angle `β` (radians).
    pub beta: f64,
    /// The tail's end angle `γ_end` (radians).
    pub end: f64,
    /// The fence's angle error as set (radians).
    pub angle_tolerance: f64,
    /// The part tolerances.
    pub part_tolerances: PartTolerances,
    /// Pieces.
    pub pieces: usize,
}

/// The shortest guaranteed tail (module docs) for a fence on `side` that may hold any of the
/// hull edges `edges`.
///
/// # Errors
///
/// [`TailError`] when an edge cannot be held or the angles are out of range.
pub fn design_tail(
    part: &Part,
    edges: &[usize],
    side: Side,
    spec: &TailSpec,
    tol: &Tolerances,
) -> Result<TailShape, TailError> {
    let eps = spec.angle_tolerance;
    if !(spec.end > eps && spec.end < spec.beta && spec.end.is_finite()) {
        return Err(TailError::EndAngle {
            end_deg: spec.end.to_degrees(),
            tolerance_deg: eps.to_degrees(),
            beta_deg: spec.beta.to_degrees(),
        });
    }
    let delta = spec.part_tolerances.cm + spec.part_tolerances.vertex;
    let a = part.radius() + delta;
    let mut levers: Vec<(f64, f64)> = Vec::new();
    for &edge in edges {
        let lever = edge_lever(part, edge, side)?;
        if lever.e <= delta {
            return Err(TailError::FootAtTrailingEnd {
                normal_deg: edge_normal(part.hull(), edge).to_degrees(),
                side,
                e: lever.e,
                delta,
            });
        }
        let h = lever.h - delta;
        if delta > 0.0 {
            levers.extend([(lever.e - delta, h), (lever.e, h), (lever.e + delta, h)]);
        } else {
            levers.push((lever.e, h));
        }
    }
    // Each lever's locus on its own (the costly part, one boundary each): in parallel,
    // the first error in the edges' order reported.
    let nums: Vec<(Numerator, f64)> = levers
        .par_iter()
        .map(|&(e, h)| Numerator::new(a, e, h, tol).map(|n| (n, h)))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    let n = spec.pieces.max(1);
    let (l0, l1) = (spec.beta.sin().ln(), spec.end.sin().ln());
    let mut nodes = Vec::with_capacity(n + 1);
    nodes.push(spec.beta);
    for i in 1..n {
        let l = l0 + (l1 - l0) * i as f64 / n as f64;
        nodes.push(l.exp().asin());
    }
    nodes.push(spec.end);
    let radii = (0..n)
        .map(|i| {
            let (g_hi, g_lo) = (nodes[i] + eps, nodes[i + 1] - eps);
            let s = g_lo.sin();
            nums.iter()
                .map(|(num, h)| num.max_over(g_lo, g_hi) / s - h)
                .fold(0.0, f64::max)
        })
        .collect();
    Ok(TailShape { side, nodes, radii })
}

/// `R*(γ)` for one edge at nominal geometry, to the polyline's vertices (no sagitta, no
/// Lipschitz pad): for tests and pictures.
///
/// # Errors
///
/// As [`design_tail`].
pub fn nominal_radius(
    part: &Part,
    edge: usize,
    side: Side,
    g: f64,
    tol: &Tolerances,
) -> Result<f64, TailError> {
    let lever = edge_lever(part, edge, side)?;
    let num = Numerator::new(part.radius(), lever.e, lever.h, tol)?;
    Ok((num.at(g) - num.sagitta) / g.sin() - lever.h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;

    fn spec(beta_deg: f64, pt: PartTolerances, eps: f64) -> TailSpec {
        TailSpec {
            beta: beta_deg.to_radians(),
            end: 1f64.to_radians(),
            angle_tolerance: eps,
            part_tolerances: pt,
            pieces: TAIL_PIECES,
        }
    }

    #[test]
    fn near_the_belt_direction_the_radius_is_an_offset_tractrix() {
        // R* ≈ (e + a²/e) cot γ − h: the locus tip a²/e on the edge's line.
        let p = rect();
        let tol = Tolerances::default();
        let a = p.radius();
        for edge in 0..4 {
            let l = edge_lever(&p, edge, Side::Left).unwrap();
            let g = 0.2f64.to_radians();
            let r = nominal_radius(&p, edge, Side::Left, g, &tol).unwrap();
            let approx = (l.e + a * a / l.e) / g.tan() - l.h;
            assert!((r / approx - 1.0).abs() < 2e-3, "{r} vs {approx}");
        }
    }

    #[test]
    fn the_designed_radius_bounds_the_nominal_one_and_is_close_to_it() {
        let p = rect();
        let tol = Tolerances::default();
        let zero = PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        };
        for edge in 0..4 {
            for side in [Side::Left, Side::Right] {
                let s = design_tail(&p, &[edge], side, &spec(40.0, zero, 0.0), &tol).unwrap();
                for i in 0..s.radii.len() {
                    for f in [0.0, 0.3, 0.7, 1.0] {
                        let g = s.nodes[i + 1] + f * (s.nodes[i] - s.nodes[i + 1]);
                        let r = nominal_radius(&p, edge, side, g, &tol).unwrap();
                        assert!(s.radii[i] >= r, "piece {i}: {} < {r}", s.radii[i]);
                    }
                    // Within 5 % of the largest nominal value on the piece.
                    let r_lo = nominal_radius(&p, edge, side, s.nodes[i + 1], &tol).unwrap();
                    let r_hi = nominal_radius(&p, edge, side, s.nodes[i], &tol).unwrap();
                    let top = r_lo.max(r_hi).max(0.0);
                    assert!(s.radii[i] <= 1.05 * top + 1e-6 * p.radius(), "{i}");
                }
            }
        }
    }

    #[test]
    fn tolerances_lengthen_the_tail() {
        let p = rect();
        let tol = Tolerances::default();
        let zero = PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        };
        let some = PartTolerances {
            cm: 0.5,
            vertex: 0.1,
        };
        let a = design_tail(&p, &[0], Side::Left, &spec(40.0, zero, 0.0), &tol).unwrap();
        let b = design_tail(&p, &[0], Side::Left, &spec(40.0, some, 0.0), &tol).unwrap();
        let c = design_tail(
            &p,
            &[0],
            Side::Left,
            &spec(40.0, zero, 0.5f64.to_radians()),
            &tol,
        )
        .unwrap();
        assert!(b.length() > a.length());
        assert!(c.length() > a.length());
    }

    #[test]
    fn a_file_tail_gives_back_its_shape() {
        let p = rect();
        let tol = Tolerances::default();
        let pt = PartTolerances::default_for(&p);
        for side in [Side::Left, Side::Right] {
            let s = design_tail(
                &p,
                &[0, 1],
                side,
                &spec(30.0, pt, 0.5f64.to_radians()),
                &tol,
            )
            .unwrap();
            let start = Vec2::new(100.0, 40.0);
            let t = s.to_tail(start);
            let back = TailShape::from_tail(side, &t).unwrap();
            for (x, y) in back.radii.iter().zip(&s.radii) {
                assert!((x - y).abs() <= 1e-9 * y.max(1.0), "{x} vs {y}");
            }
            // The point at the end angle is the polyline's last point.
            let end = s.point_at(start, s.end_angle());
            let last = t.polyline.last().unwrap();
            assert!((end - Vec2::new(last.0, last.1)).norm() < 1e-9);
            // The tail turns towards the belt's direction, into the belt.
            assert!(t.across > 0.0 && t.along > 0.0);
        }
    }

    #[test]
    fn a_foot_at_the_trailing_end_has_no_tail() {
        // A right triangle: on one edge the CM's foot is near a corner.
        let tol = Tolerances::default();
        let p =
            crate::geometry::polygon::test_part("t", &[(0.0, 0.0), (40.0, 0.0), (0.0, 5.0)], &tol);
        let pt = PartTolerances {
            cm: 14.0,
            vertex: 0.0,
        };
        let any_refused = (0..3).any(|e| {
            [Side::Left, Side::Right].into_iter().any(|side| {
                matches!(
                    design_tail(&p, &[e], side, &spec(30.0, pt, 0.0), &tol),
                    Err(TailError::FootAtTrailingEnd { .. })
                )
            })
        });
        assert!(any_refused);
    }

    #[test]
    fn the_end_angle_must_clear_the_angle_tolerance() {
        let p = rect();
        let tol = Tolerances::default();
        let pt = PartTolerances::default_for(&p);
        let mut s = spec(30.0, pt, 1f64.to_radians());
        s.end = 1f64.to_radians();
        assert!(matches!(
            design_tail(&p, &[0], Side::Left, &s, &tol),
            Err(TailError::EndAngle { .. })
        ));
    }
}
