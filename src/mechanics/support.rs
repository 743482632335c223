//! Support distributions (weighted points under the part) and their energy-minimizing COR
//! (Peshkin & Sanderson 1985, section 3).
//!
//! # The energy
//!
//! For a support `S` (points `w_i`, weights `S_i ≥ 0`, `Σ S_i = 1`, centroid at the CM) the
//! COR `r` minimizes `E(r) = d(r) / L(r)` over the half-plane `L(r) = e·(c − r) > 0`, with
//! `d(r) = Σ S_i |w_i − r|` (equation 8) and `e = sign(α⃗·c) α⃗` (the mirror of
//! [`crate::mechanics::locus`]: the counter-clockwise case is the clockwise one for the edge
//! orientation `α + π`, which leaves equation 3 unchanged). With `g = ∇d = Σ S_i (r − w_i) /
//! |r − w_i|` and `H_d = Σ S_i (I − u_i u_iᵀ) / |r − w_i|`:
//!
//! * `∇E = g / L + d e / L²` (zero ⇔ equation 8, `d α⃗ = v (α⃗·(c − r))` with `v = −g`);
//! * `∇²E = H_d / L + (g eᵀ + e gᵀ) / L² + 2 d e eᵀ / L³`, which at the minimum reduces to
//!   `H_d / L` (positive definite unless every support point is collinear with `r`).
//!
//! `E` is quasi-convex (its sublevel sets `d − λL ≤ 0` are convex), so its minimum is unique
//! when `d` is strictly convex (section 3.3).
//!
//! # The kink at a support point
//!
//! At `r = w_i` the energy is not differentiable. Its directional derivative along `h` is
//! `((L g_i + d e)·h + L S_i |h|) / L²` with `g_i` the gradient of the other points' part,
//! so `w_i` is the minimum iff `|g_i + E e| ≤ S_i` (the subgradient test). [`cor`] checks
//! every support point this way first (a third to a half of random tripods end there) and
//! runs Newton only when none passes.
//!
//! # Newton, safeguarded
//!
//! Newton steps on `E` with the analytic Hessian, made "saddle-free" (eigenvalues replaced by
//! their absolute values, floored) so that where `E` is not convex (far along the tip,
//! `E ≈ 1 − k/ρ` is concave radially) the step still descends with the right length; a
//! backtracking (Armijo) line search keeps `L > 0` and decreases `E`, and a trust region caps
//! the step at `4(|r| + scale)`. Iterates drawn into a support point's kink (which the
//! subgradient test rejected) leave along that point's steepest-descent direction. It stops when the step is below
//! `tol.solver · scale` (scale: the support's radius, at least `|c|`).
//!
//! # Random supports
//!
//! [`SupportSampler`] draws reproducible supports from a seeded RNG: tripods as in section 3.3
//! (three uniform points, weights solved so that the centroid is the CM, rejected if one is
//! negative), k-point supports (k − 3 points with random weights, the last three solved the
//! same way), in a disk or in any simple polygon, and "corner" supports whose points are
//! polygon vertices (disk: points on the rim), the worst cases for the COR.

use rand::Rng;

use crate::error::MechanicsError;
use crate::mechanics::locus::{rotation_of, Rotation};
use crate::{angle, tol, Tolerances, Vec2};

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

/// How the energy-minimizing COR was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorKind {
    /// A smooth minimum (`∇E = 0`), found by Newton.
    Smooth,
    /// The COR is support point `i` (subgradient test).
    AtSupportPoint(usize),
    /// Pure translation: the COR is at infinity.
    Translation,
}

/// The energy-minimizing COR of a support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorSolution {
    /// The rotation sense.
    pub rotation: Rotation,
    /// The COR, `None` for translation.
    pub cor: Option<Vec2>,
    /// How it was found.
    pub kind: CorKind,
    /// Newton iterations used (0 at a support point or for translation).
    pub iterations: usize,
    /// `E = d / |α⃗·(c − r)|` at the COR, `None` for translation.
    pub energy: Option<f64>,
}

impl CorSolution {
    /// The rotation per unit push, `δθ/δx = sin α / (α⃗·(c − r))` (equation 3), positive
    /// clockwise (paper's convention); 0 for translation.
    pub fn rotation_rate(&self, contact: Vec2, alpha: f64) -> f64 {
        match self.cor {
            Some(r) => alpha.sin() / angle::unit(alpha).dot(&(contact - r)),
            None => 0.0,
        }
    }
}

/// The energy-minimizing COR of `support` pushed at `contact` on an edge at angle `alpha`,
/// started from the CM.
///
/// # Errors
///
/// See [`cor_from`].
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::support::{cor, CorKind, Support};
/// use pushplan::{Tolerances, Vec2};
/// let tol = Tolerances::default();
/// // All the weight at the CM: the part turns about its CM.
/// let s = Support::new(vec![Vec2::zeros()], vec![1.0], &tol).unwrap();
/// let sol = cor(&s, Vec2::new(0.0, -0.5), 90f64.to_radians(), &tol).unwrap();
/// assert_eq!(sol.kind, CorKind::AtSupportPoint(0));
/// ```
pub fn cor(
    support: &Support,
    contact: Vec2,
    alpha: f64,
    tol: &Tolerances,
) -> Result<CorSolution, MechanicsError> {
    cor_from(support, contact, alpha, None, tol)
}

/// Energy-minimizing COR with an optional start (for example the previous COR of a
/// simulation or a sampling run); a start outside the valid half-plane is replaced by the
/// CM (a non-finite start is an error).
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] for a non-finite contact, angle or start;
/// [`MechanicsError::NoConvergence`] if Newton does not converge within
/// [`tol::MAX_NEWTON_ITERATIONS`] or the iterates run off to infinity (which a valid support
/// cannot do: the locus is bounded).
///
/// # Tolerances
///
/// Translation when `|α⃗·c| ≤ tol.length · scale`; convergence when `|L ∇E| ≤ tol.solver`,
/// or when the step is below `tol.solver · scale` and `|L ∇E| ≤ tol::COR_STATIONARITY`;
/// scale = `max(support radius, |c|)`.
pub fn cor_from(
    support: &Support,
    contact: Vec2,
    alpha: f64,
    start: Option<Vec2>,
    tol: &Tolerances,
) -> Result<CorSolution, MechanicsError> {
    if !(contact.x.is_finite() && contact.y.is_finite()) {
        return Err(MechanicsError::InvalidParameter {
            name: "contact",
            requirement: "finite",
            value: f64::NAN,
        });
    }
    if !alpha.is_finite() {
        return Err(MechanicsError::InvalidParameter {
            name: "edge angle",
            requirement: "finite",
            value: alpha,
        });
    }
    let u = angle::unit(alpha);
    let kc = u.dot(&contact);
    let scale = support.radius.max(contact.norm()).max(f64::MIN_POSITIVE);
    let rotation = rotation_of(alpha, kc, tol.length * scale);
    if rotation == Rotation::Translation {
        return Ok(CorSolution {
            rotation,
            cor: None,
            kind: CorKind::Translation,
            iterations: 0,
            energy: None,
        });
    }
    let e = if kc < 0.0 { -u } else { u };
    let k = kc.abs();
    let lever = |r: Vec2| k - e.dot(&r);
    let pts = &support.points;

    // Subgradient test at every support point; remember the best one as a start.
    let mut best: Option<(f64, usize, Vec2)> = None;
    for (i, wi) in pts.iter().enumerate() {
        let li = lever(*wi);
        if li <= 0.0 {
            continue;
        }
        let (gfull, si, en) = kink(support, i, k, e);
        if gfull.norm() <= si {
            return Ok(CorSolution {
                rotation,
                cor: Some(*wi),
                kind: CorKind::AtSupportPoint(i),
                iterations: 0,
                energy: Some(en),
            });
        }
        if best.is_none_or(|(b, _, _)| en < b) {
            best = Some((en, i, gfull));
        }
    }

    // Start: the given one if valid, else a step off the best support point along its
    // steepest descent, else the CM (always valid: L(0) = k > 0).
    let mut r = match start {
        Some(s) => {
            if !(s.x.is_finite() && s.y.is_finite()) {
                return Err(MechanicsError::InvalidParameter {
                    name: "start",
                    requirement: "finite",
                    value: f64::NAN,
                });
            }
            if lever(s) > 0.0 {
                s
            } else {
                Vec2::zeros()
            }
        }
        None => Vec2::zeros(),
    };
    if start.is_none() {
        if let Some((_, i, g)) = best {
            let cand = pts[i] - (0.25 * scale) * g / g.norm();
            if lever(cand) > 0.0 && energy(support, cand, k, e) < energy(support, r, k, e) {
                r = cand;
            }
        }
    }

    let step_tol = tol.solver * scale;
    let runaway = scale * 1e6 + scale * scale / (k * tol.length).max(f64::MIN_POSITIVE);
    let mut en = energy(support, r, k, e);
    let mut escapes = 0;
    let mut cur = local(support, r);
    for it in 1..=tol::MAX_NEWTON_ITERATIONS {
        let l = lever(r);
        let Local {
            d,
            g,
            hxx,
            hxy,
            hyy,
            nearest,
        } = cur;
        let il = 1.0 / l;
        let grad = g * il + e * (d * il * il);
        // Full Hessian.
        let c2 = 2.0 * d * il * il * il;
        let axx = hxx * il + 2.0 * g.x * e.x * il * il + c2 * e.x * e.x;
        let axy = hxy * il + (g.x * e.y + e.x * g.y) * il * il + c2 * e.x * e.y;
        let ayy = hyy * il + 2.0 * g.y * e.y * il * il + c2 * e.y * e.y;
        // Saddle-free Newton: the Hessian with its eigenvalues replaced by their absolute
        // values (floored), so the step is a descent direction scaled by the curvature even
        // where E is concave (far along the tip, E ≈ 1 − k/ρ).
        let m = 0.5 * (axx + ayy);
        let rr = (0.25 * (axx - ayy) * (axx - ayy) + axy * axy).sqrt();
        let (l1, l2) = (m + rr, m - rr);
        let floor = 1e-12 * (l1.abs() + l2.abs()) + f64::MIN_POSITIVE;
        let v1 = if (l1 - axx).abs() > (l1 - ayy).abs() {
            Vec2::new(axy, l1 - axx)
        } else {
            Vec2::new(l1 - ayy, axy)
        };
        let v1 = if v1.norm() > 0.0 {
            v1 / v1.norm()
        } else {
            Vec2::new(1.0, 0.0)
        };
        let v2 = Vec2::new(-v1.y, v1.x);
        let mut step = -(v1 * (v1.dot(&grad) / l1.abs().max(floor))
            + v2 * (v2.dot(&grad) / l2.abs().max(floor)));
        if step.dot(&grad).is_nan() || step.dot(&grad) >= 0.0 {
            step = -grad;
        }
        // Trust region: never more than the current scale of the problem in one step.
        let cap = 4.0 * (r.norm() + scale);
        let sn = step.norm();
        if sn > cap {
            step *= cap / sn;
        }
        // Backtracking line search, staying in L > 0.
        let slope = grad.dot(&step);
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            let cand = r + t * step;
            let lc = lever(cand);
            if lc > 0.0 {
                let lo = local(support, cand);
                let ec = lo.d / lc;
                if ec <= en + 1e-4 * t * slope {
                    r = cand;
                    en = ec;
                    cur = lo;
                    accepted = true;
                    break;
                }
            }
            t *= 0.5;
        }
        let moved = if accepted { t * step.norm() } else { 0.0 };
        let stationarity = (g + e * (d * il)).norm(); // |L ∇E|, dimensionless
        let near_kink = nearest.1 <= tol::COR_KINK_RADIUS * scale;
        if stationarity <= tol.solver && !near_kink {
            // Stationary to round-off (far CORs stall on round-off before the step does).
            return Ok(CorSolution {
                rotation,
                cor: Some(r),
                kind: CorKind::Smooth,
                iterations: it,
                energy: Some(en),
            });
        }
        if moved <= step_tol || near_kink {
            if stationarity <= tol::COR_STATIONARITY && !near_kink {
                return Ok(CorSolution {
                    rotation,
                    cor: Some(r),
                    kind: CorKind::Smooth,
                    iterations: it,
                    energy: Some(en),
                });
            }
            // Stuck at (or drawn into) the kink of a support point that the subgradient
            // test rejected: leave it along its steepest-descent direction.
            escapes += 1;
            if escapes > tol::MAX_NEWTON_ITERATIONS / 10 {
                return Err(MechanicsError::NoConvergence {
                    solver: "energy-minimizing COR (Newton)",
                    reason: format!(
                        "stalled at r = ({}, {}) with |L ∇E| = {stationarity:e}",
                        r.x, r.y
                    ),
                });
            }
            let j = nearest.0;
            let (gj, _, _) = kink(support, j, k, e);
            let dir = -gj / gj.norm().max(f64::MIN_POSITIVE);
            let mut h = 0.5 * scale;
            let mut found = false;
            for _ in 0..60 {
                let cand = pts[j] + h * dir;
                if lever(cand) > 0.0 {
                    let ec = energy(support, cand, k, e);
                    if ec < en {
                        r = cand;
                        en = ec;
                        cur = local(support, r);
                        found = true;
                        break;
                    }
                }
                h *= 0.5;
            }
            if !found {
                // Nothing along the descent ray beats the iterate: the minimum is within the
                // kink radius of support point j (the subgradient test failed by round-off).
                return Ok(CorSolution {
                    rotation,
                    cor: Some(r),
                    kind: CorKind::Smooth,
                    iterations: it,
                    energy: Some(en),
                });
            }
        }
        if r.norm() > runaway {
            return Err(MechanicsError::NoConvergence {
                solver: "energy-minimizing COR (Newton)",
                reason: "iterates run off to infinity (is the support degenerate?)".into(),
            });
        }
    }
    Err(MechanicsError::NoConvergence {
        solver: "energy-minimizing COR (Newton)",
        reason: format!("{} iterations", tol::MAX_NEWTON_ITERATIONS),
    })
}

/// At support point `i`: `(g_i + E e, S_i, E)` with `g_i` the gradient of the other points'
/// part of `d` and `S_i` the weight at `w_i` (coincident points merged).
fn kink(s: &Support, i: usize, k: f64, e: Vec2) -> (Vec2, f64, f64) {
    let wi = s.points[i];
    let mut d = 0.0;
    let mut g = Vec2::zeros();
    let mut si = 0.0;
    for (wj, sj) in s.points.iter().zip(&s.weights) {
        let dv = wi - wj;
        let n = dv.norm();
        if n > 0.0 {
            d += sj * n;
            g += *sj * dv / n;
        } else {
            si += sj;
        }
    }
    let en = d / (k - e.dot(&wi));
    (g + en * e, si, en)
}

/// `d`, `∇d`, `∇²d` and the nearest support point at one COR.
#[derive(Debug, Clone, Copy)]
struct Local {
    d: f64,
    g: Vec2,
    hxx: f64,
    hxy: f64,
    hyy: f64,
    nearest: (usize, f64),
}

fn local(s: &Support, r: Vec2) -> Local {
    let mut o = Local {
        d: 0.0,
        g: Vec2::zeros(),
        hxx: 0.0,
        hxy: 0.0,
        hyy: 0.0,
        nearest: (0, f64::INFINITY),
    };
    for (j, (wj, sj)) in s.points.iter().zip(&s.weights).enumerate() {
        let dv = r - wj;
        let n = (dv.x * dv.x + dv.y * dv.y).sqrt();
        if n < o.nearest.1 {
            o.nearest = (j, n);
        }
        if n > 0.0 {
            o.d += sj * n;
            let inv = 1.0 / n;
            let (ux, uy) = (dv.x * inv, dv.y * inv);
            o.g.x += sj * ux;
            o.g.y += sj * uy;
            let f = sj * inv;
            o.hxx += f * (1.0 - ux * ux);
            o.hxy -= f * ux * uy;
            o.hyy += f * (1.0 - uy * uy);
        }
    }
    o
}

/// `E(r) = d(r) / (k − e·r)`.
fn energy(s: &Support, r: Vec2, k: f64, e: Vec2) -> f64 {
    s.distance_moment(r) / (k - e.dot(&r))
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
            Region::Polygon(v) => point_in_polygon(p, v),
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

/// Even-odd point-in-polygon test.
fn point_in_polygon(p: Vec2, v: &[Vec2]) -> bool {
    let n = v.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (v[i], v[j]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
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
