//! Support distributions (weighted points under the part) and their energy-minimizing COR
//! (Peshkin & Sanderson 1985, section 3).
//!
//! The energy-minimizing COR itself is in [`crate::mechanics::cor`]; its items are
//! re-exported here.
//!
//! # Random supports
//!
//! [`SupportSampler`] draws reproducible supports from a seeded RNG: tripods as in section 3.3
//! (three uniform points, weights solved so that the centroid is the CM, rejected if one is
//! negative), k-point supports (k − 3 points with random weights, the last three solved the
//! same way), in a disk or in any simple polygon, and "corner" supports whose points are
//! polygon vertices (disk: points on the rim), the worst cases for the COR.

use rand::Rng;

use crate::angle;
use crate::geometry::contains::even_odd;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

/// A finite support distribution: weighted points, weights normalized to sum 1, centroid at
/// the origin (the CM).
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    points: Vec<Vec2>,
    weights: Vec<f64>,
    radius: f64,
}

impl Support {
    /// A validated support; weights are normalized to sum 1.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when there are no points, the lengths differ, a
    /// coordinate or weight is not finite, a weight is negative, the weights sum to 0, or the
    /// centroid is farther than `tol.length · max|w_i|` from the origin.
    pub fn new(
        points: Vec<Vec2>,
        weights: Vec<f64>,
        tol: &Tolerances,
    ) -> Result<Self, MechanicsError> {
        if points.is_empty() || points.len() != weights.len() {
            return Err(MechanicsError::InvalidParameter {
                name: "support points",
                requirement: "non-empty, one weight per point",
                value: points.len() as f64,
            });
        }
        for p in &points {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(MechanicsError::InvalidParameter {
                    name: "support point",
                    requirement: "finite",
                    value: if p.x.is_finite() { p.y } else { p.x },
                });
            }
        }
        let mut sum = 0.0;
        for &w in &weights {
            if !(w.is_finite() && w >= 0.0) {
                return Err(MechanicsError::InvalidParameter {
                    name: "support weight",
                    requirement: "finite and non-negative",
                    value: w,
                });
            }
            sum += w;
        }
        if sum <= 0.0 {
            return Err(MechanicsError::InvalidParameter {
                name: "sum of support weights",
                requirement: "positive",
                value: sum,
            });
        }
        let weights: Vec<f64> = weights.iter().map(|w| w / sum).collect();
        let radius = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let centroid: Vec2 = points
            .iter()
            .zip(&weights)
            .fold(Vec2::zeros(), |acc, (p, w)| acc + *w * p);
        if centroid.norm() > tol.length * radius.max(f64::MIN_POSITIVE) {
            return Err(MechanicsError::InvalidParameter {
                name: "support centroid distance from the CM",
                requirement: "zero within tol.length times the support radius",
                value: centroid.norm(),
            });
        }
        Ok(Self {
            points,
            weights,
            radius,
        })
    }

    /// The support points.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }
    /// The normalized weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// The largest distance of a support point from the CM.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// `d(r) = Σ S_i |w_i − r|`, the weighted distance of equation 9.
    pub fn distance_moment(&self, r: Vec2) -> f64 {
        self.points
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| w * (p - r).norm())
            .sum()
    }

    /// `v(r) = Σ S_i (w_i − r)/|w_i − r|` (equation 10), points at `r` skipped.
    pub fn direction_moment(&self, r: Vec2) -> Vec2 {
        let mut v = Vec2::zeros();
        for (p, w) in self.points.iter().zip(&self.weights) {
            let d = p - r;
            let n = d.norm();
            if n > 0.0 {
                v += *w * d / n;
            }
        }
        v
    }
}

/// Where support points are drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Region {
    /// The disk of this radius about the CM.
    Disk(f64),
    /// A simple polygon (vertices in order, either orientation), CM at the origin.
    Polygon(Vec<Vec2>),
}

/// Reproducible random supports in a region (module docs).
#[derive(Debug, Clone)]
pub struct SupportSampler {
    region: Region,
    lo: Vec2,
    hi: Vec2,
}

/// Attempts before a rejection sampler gives up.
const MAX_ATTEMPTS: usize = 100_000;

impl SupportSampler {
    /// Supports inside the disk of radius `a`.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] unless `a` is finite and positive.
    pub fn disk(a: f64) -> Result<Self, MechanicsError> {
        if !(a.is_finite() && a > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name: "radius a",
                requirement: "finite and positive",
                value: a,
            });
        }
        Ok(Self {
            region: Region::Disk(a),
            lo: Vec2::new(-a, -a),
            hi: Vec2::new(a, a),
        })
    }

    /// Supports inside a simple polygon given by its vertices, CM at the origin.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] for fewer than 3 vertices, a non-finite
    /// coordinate, zero area, or an origin outside the convex hull (no support can then have
    /// its centroid at the CM).
    pub fn polygon(vertices: &[Vec2], tol: &Tolerances) -> Result<Self, MechanicsError> {
        if vertices.len() < 3 {
            return Err(MechanicsError::InvalidParameter {
                name: "polygon vertices",
                requirement: "at least 3",
                value: vertices.len() as f64,
            });
        }
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        for v in vertices {
            if !(v.x.is_finite() && v.y.is_finite()) {
                return Err(MechanicsError::InvalidParameter {
                    name: "polygon vertex",
                    requirement: "finite",
                    value: f64::NAN,
                });
            }
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let n = vertices.len();
        let area2: f64 = (0..n)
            .map(|i| vertices[i].perp(&vertices[(i + 1) % n]))
            .sum();
        let size = (hi - lo).norm();
        if area2.abs() <= tol.collinear_area * size * size {
            return Err(MechanicsError::InvalidParameter {
                name: "polygon area",
                requirement: "non-zero",
                value: area2 / 2.0,
            });
        }
        // The origin is strictly inside the convex hull iff the vertex directions seen from
        // it leave no angular gap of π or more.
        let inside_hull = max_angular_gap(vertices) < std::f64::consts::PI;
        if !inside_hull {
            return Err(MechanicsError::InvalidParameter {
                name: "polygon CM",
                requirement: "inside the convex hull (the origin is the CM)",
                value: 0.0,
            });
        }
        Ok(Self {
            region: Region::Polygon(vertices.to_vec()),
            lo,
            hi,
        })
    }

    /// The region.
    pub fn region(&self) -> &Region {
        &self.region
    }

    fn contains(&self, p: Vec2) -> bool {
        match &self.region {
            Region::Disk(a) => p.norm_squared() <= a * a,
            // The even-odd rule alone: the boundary has measure zero, and a band would
            // change which seeded draws are accepted.
            Region::Polygon(v) => even_odd(v, p),
        }
    }

    /// A uniform random point of the region (rejection from the bounding box).
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] if the region fills too little of its box.
    pub fn point<R: Rng + ?Sized>(&self, rng: &mut R) -> Result<Vec2, MechanicsError> {
        for _ in 0..MAX_ATTEMPTS {
            let p = Vec2::new(
                rng.random_range(self.lo.x..=self.hi.x),
                rng.random_range(self.lo.y..=self.hi.y),
            );
            if self.contains(p) {
                return Ok(p);
            }
        }
        Err(give_up("uniform point in region"))
    }

    /// A random tripod as in section 3.3: three uniform points, weights solved for the
    /// centroid at the CM, tripods with a negative weight rejected.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] after too many rejections.
    pub fn tripod<R: Rng + ?Sized>(&self, rng: &mut R) -> Result<Support, MechanicsError> {
        for _ in 0..MAX_ATTEMPTS {
            let p = [self.point(rng)?, self.point(rng)?, self.point(rng)?];
            if let Some(b) = barycentric(Vec2::zeros(), &p) {
                return Ok(unchecked(p.to_vec(), b.to_vec()));
            }
        }
        Err(give_up("tripod"))
    }

    /// A random k-point support (`k ≥ 3`): `k − 3` uniform points with random weights of
    /// total `τ`, the remaining three solved for the centroid at the CM (rejected when
    /// negative). `k < 3` is treated as 3.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] after too many rejections.
    pub fn k_point<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        k: usize,
    ) -> Result<Support, MechanicsError> {
        let k = k.max(3);
        for _ in 0..MAX_ATTEMPTS {
            let mut pts = Vec::with_capacity(k);
            for _ in 0..k {
                pts.push(self.point(rng)?);
            }
            if let Some(s) = solve_k(rng, pts) {
                return Ok(s);
            }
        }
        Err(give_up("k-point support"))
    }

    /// A random tripod on the region's corners (polygon vertices; for a disk, uniform points
    /// on the rim): the extreme supports.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] after too many rejections.
    pub fn corner_tripod<R: Rng + ?Sized>(&self, rng: &mut R) -> Result<Support, MechanicsError> {
        self.corner_k_point(rng, 3)
    }

    /// A random k-point support on the region's corners (see [`Self::corner_tripod`]).
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] after too many rejections.
    pub fn corner_k_point<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        k: usize,
    ) -> Result<Support, MechanicsError> {
        let k = k.max(3);
        for _ in 0..MAX_ATTEMPTS {
            let pts: Vec<Vec2> = (0..k)
                .map(|_| match &self.region {
                    Region::Disk(a) => {
                        *a * angle::unit(rng.random_range(0.0..std::f64::consts::TAU))
                    }
                    Region::Polygon(v) => v[rng.random_range(0..v.len())],
                })
                .collect();
            if let Some(s) = solve_k(rng, pts) {
                return Ok(s);
            }
        }
        Err(give_up("corner support"))
    }
}

/// Every tripod of polygon vertices whose triangle holds the CM strictly inside, at most
/// `max` of them (in lexicographic vertex order): the corner supports of a polygon.
pub fn corner_tripods(vertices: &[Vec2], max: usize) -> Vec<Support> {
    let n = vertices.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for l in j + 1..n {
                let p = [vertices[i], vertices[j], vertices[l]];
                if let Some(b) = barycentric(Vec2::zeros(), &p) {
                    out.push(unchecked(p.to_vec(), b.to_vec()));
                    if out.len() >= max {
                        return out;
                    }
                }
            }
        }
    }
    out
}

/// The diametral dipod `±a ω⃗` with weights ½ (the paper's extremal dipods, figure 4-6).
pub fn diametral_dipod(a: f64, omega: f64) -> Support {
    let p = a * angle::unit(omega);
    unchecked(vec![p, -p], vec![0.5, 0.5])
}

fn give_up(what: &str) -> MechanicsError {
    MechanicsError::NoConvergence {
        solver: "support sampler",
        reason: format!("{what}: {MAX_ATTEMPTS} rejections"),
    }
}

fn unchecked(points: Vec<Vec2>, weights: Vec<f64>) -> Support {
    let radius = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
    Support {
        points,
        weights,
        radius,
    }
}

fn solve_k<R: Rng + ?Sized>(rng: &mut R, pts: Vec<Vec2>) -> Option<Support> {
    let k = pts.len();
    let extra = k - 3;
    let mut w = vec![0.0; k];
    let mut target = Vec2::zeros();
    let mut tau = 0.0;
    if extra > 0 {
        tau = rng.random_range(0.0..1.0) * extra as f64 / k as f64;
        let raw: Vec<f64> = (0..extra)
            .map(|_| -(1.0 - rng.random_range(0.0..1.0f64)).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        for (j, r) in raw.iter().enumerate() {
            w[3 + j] = tau * r / sum;
            target -= w[3 + j] * pts[3 + j];
        }
        target /= 1.0 - tau;
    }
    let b = barycentric(target, &[pts[0], pts[1], pts[2]])?;
    for i in 0..3 {
        w[i] = (1.0 - tau) * b[i];
    }
    Some(unchecked(pts, w))
}

/// Barycentric coordinates of `t` in the triangle, `None` if degenerate or if one is not
/// strictly positive.
fn barycentric(t: Vec2, p: &[Vec2; 3]) -> Option<[f64; 3]> {
    let d = (p[1] - p[0]).perp(&(p[2] - p[0]));
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let b1 = (t - p[0]).perp(&(p[2] - p[0])) / d;
    let b2 = (p[1] - p[0]).perp(&(t - p[0])) / d;
    let b0 = 1.0 - b1 - b2;
    (b0 > 0.0 && b1 > 0.0 && b2 > 0.0).then_some([b0, b1, b2])
}

/// The largest angular gap between the directions of the vertices seen from the origin.
fn max_angular_gap(v: &[Vec2]) -> f64 {
    let mut a: Vec<f64> = v
        .iter()
        .filter(|p| p.norm() > 0.0)
        .map(|p| angle::normalize(p.y.atan2(p.x)))
        .collect();
    if a.len() < v.len() {
        return 0.0; // a vertex at the CM
    }
    a.sort_by(f64::total_cmp);
    let mut gap = a[0] + std::f64::consts::TAU - a[a.len() - 1];
    for w in a.windows(2) {
        gap = gap.max(w[1] - w[0]);
    }
    gap
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn support_new_normalizes_and_rejects() {
        let tol = Tolerances::default();
        let s = Support::new(
            vec![Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0)],
            vec![2.0, 2.0],
            &tol,
        )
        .unwrap();
        assert_eq!(s.weights(), &[0.5, 0.5]);
        assert!(Support::new(vec![Vec2::new(1.0, 0.0)], vec![1.0], &tol).is_err());
        assert!(Support::new(vec![Vec2::zeros()], vec![-1.0], &tol).is_err());
        assert!(Support::new(vec![Vec2::zeros()], vec![f64::NAN], &tol).is_err());
        assert!(Support::new(vec![], vec![], &tol).is_err());
    }

    #[test]
    fn tripod_weights_put_centroid_at_cm() {
        let tol = Tolerances::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let sq = [
            Vec2::new(-1.0, -1.0),
            Vec2::new(2.0, -1.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(-1.0, 1.0),
        ];
        let sampler = SupportSampler::polygon(&sq, &tol).unwrap();
        for _ in 0..200 {
            let s = sampler.k_point(&mut rng, 5).unwrap();
            // Re-validate through the checked constructor.
            Support::new(s.points().to_vec(), s.weights().to_vec(), &tol).unwrap();
            for p in s.points() {
                assert!(p.x >= -1.0 && p.x <= 2.0 && p.y.abs() <= 1.0);
            }
        }
    }

    #[test]
    fn polygon_with_cm_outside_hull_is_rejected() {
        let tol = Tolerances::default();
        let tri = [
            Vec2::new(1.0, 1.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 2.0),
        ];
        assert!(SupportSampler::polygon(&tri, &tol).is_err());
    }
}
