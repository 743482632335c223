//! The sampled boundary: a closed polyline spaced by turning and arc length
//! ([`PushGeometry::boundary`]), the radial inside/outside test against it, its sagitta, and
//! the support function refined on the exact boundary between its vertices.

use std::f64::consts::PI;

use super::boundary::HalfParam;
use super::push_geometry::{Polar, PushGeometry, SlowestRotation};
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::tol;
use crate::tol::Tolerances;

impl PushGeometry {
    /// The COR-locus boundary as a closed polyline of `n` points (rounded up to even),
    /// counter-clockwise in the local frame starting at the tip, denser where the curvature
    /// is high.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] for `n < 8` or translation (the locus is at
    /// infinity); [`MechanicsError::NoConvergence`] if a root search fails.
    ///
    /// # Tolerances
    ///
    /// Roots of equation 36 to `tol.solver` relative.
    pub fn boundary(&self, n: usize, tol: &Tolerances) -> Result<LocusBoundary, MechanicsError> {
        if n < 8 {
            return Err(MechanicsError::InvalidParameter {
                name: "points",
                requirement: "at least 8",
                value: n as f64,
            });
        }
        let param = HalfParam::new(self, tol).ok_or(MechanicsError::InvalidParameter {
            name: "α·c",
            requirement: "non-zero (pure translation has its locus at infinity)",
            value: self.alpha_dot_c(),
        })?;
        let half = n.div_ceil(2) + 1; // points on φ ∈ [0, π]

        // Preliminary pass: uniform in the parameter, then bisected where a vertex turns by
        // more than `tol::LOCUS_TURN` (the tip can be very sharp: its radius of curvature is
        // about a⁴/r_tip³), to measure turning + arc length.
        let total = param.total();
        let e = self.axis();
        let ep = Vec2::new(-e.y, e.x); // tangent at the tip, φ increasing
        let world = |p: Polar| p.rho * (p.phi.cos() * (-e) + p.phi.sin() * ep);
        let mut pre: Vec<(f64, Vec2)> = Vec::with_capacity(4 * half);
        for i in 0..half {
            let s = total * i as f64 / (half - 1) as f64;
            pre.push((s, world(param.eval(s, None, tol)?)));
        }
        let turn_at = |pre: &[(f64, Vec2)], i: usize| -> f64 {
            let t0 = if i == 0 { ep } else { pre[i].1 - pre[i - 1].1 };
            let t1 = pre[i + 1].1 - pre[i].1;
            t0.perp(&t1).atan2(t0.dot(&t1)).abs()
        };
        // Only vertices next to an insertion need their turning re-measured.
        let mut dirty = vec![true; pre.len()];
        for _ in 0..tol::LOCUS_REFINE_PASSES {
            let mut split = vec![false; pre.len() - 1];
            let mut any = false;
            for i in 0..pre.len() - 1 {
                if dirty[i] && turn_at(&pre, i) > tol::LOCUS_TURN {
                    if i > 0 {
                        split[i - 1] = true;
                    }
                    split[i] = true;
                    any = true;
                }
            }
            if !any || pre.len() > 4 * half {
                break;
            }
            let mut next = Vec::with_capacity(pre.len() * 2);
            let mut next_dirty = Vec::with_capacity(pre.len() * 2);
            for i in 0..pre.len() - 1 {
                next.push(pre[i]);
                next_dirty.push(split[i] || (i > 0 && split[i - 1]));
                if split[i] {
                    let s = 0.5 * (pre[i].0 + pre[i + 1].0);
                    let hint = (
                        0.5 * (pre[i].1.norm() + pre[i + 1].1.norm()),
                        tol::LOCUS_HINT_MIDPOINT,
                    );
                    next.push((s, world(param.eval(s, Some(hint), tol)?)));
                    next_dirty.push(true);
                }
            }
            next.push(pre[pre.len() - 1]);
            next_dirty.push(true);
            pre = next;
            dirty = next_dirty;
        }
        let m = pre.len();
        let mut len = 0.0;
        for w in pre.windows(2) {
            len += (w[1].1 - w[0].1).norm();
        }
        let scale = len / PI; // arc length per radian of turning, so both count alike
        let mut cum = vec![0.0; m];
        for i in 1..m {
            let ds = (pre[i].1 - pre[i - 1].1).norm() / scale;
            cum[i] = cum[i - 1] + ds + turn_at(&pre, i - 1);
        }
        let mut polar = Vec::with_capacity(half);
        let mut params = Vec::with_capacity(half);
        let mut j = 1;
        for i in 0..half {
            let target = cum[m - 1] * i as f64 / (half - 1) as f64;
            let s = if i == 0 {
                0.0
            } else if i == half - 1 {
                total
            } else {
                while j < m - 1 && cum[j] < target {
                    j += 1;
                }
                let (c0, c1) = (cum[j - 1], cum[j]);
                let f = if c1 > c0 {
                    (target - c0) / (c1 - c0)
                } else {
                    0.0
                };
                pre[j - 1].0 + f * (pre[j].0 - pre[j - 1].0)
            };
            params.push(s);
            let hint = if i == 0 || i == half - 1 {
                None
            } else {
                let (s0, s1) = (pre[j - 1].0, pre[j].0);
                let f = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
                Some((
                    pre[j - 1].1.norm() * (1.0 - f) + pre[j].1.norm() * f,
                    tol::LOCUS_HINT_RESAMPLE,
                ))
            };
            polar.push(param.eval(s, hint, tol)?);
        }
        let mut points = Vec::with_capacity(2 * half - 2);
        for p in &polar {
            points.push(world(*p));
        }
        for p in polar[1..half - 1].iter().rev() {
            points.push(world(Polar {
                rho: p.rho,
                phi: -p.phi,
            }));
        }
        let out = LocusBoundary {
            geometry: *self,
            param,
            points,
            half_rho: polar.iter().map(|p| p.rho).collect(),
            half_phi: polar.iter().map(|p| p.phi).collect(),
            half_params: params,
            max_sagitta: std::sync::OnceLock::new(),
            tol: *tol,
        };
        Ok(out)
    }

    /// The maximum of `u·r` over the COR locus (its support function) and a maximizing
    /// boundary point, refined on the exact boundary near the best vertex of a 256-point
    /// polyline. `None` for translation.
    ///
    /// # Errors
    ///
    /// As [`PushGeometry::boundary`].
    pub fn support_function(
        &self,
        u: Vec2,
        tol: &Tolerances,
    ) -> Result<Option<(f64, Vec2)>, MechanicsError> {
        if self.lever(tol).is_none() {
            return Ok(None);
        }
        Ok(Some(self.boundary(256, tol)?.support(u)?))
    }

    /// The slowest rotation: the COR of the locus maximizing the lever arm `α⃗·(c − r)`
    /// (mirrored sense, so positive), and the rate `sin α / (α⃗·(c − r))` there. `None` for
    /// translation.
    ///
    /// # Errors
    ///
    /// As [`PushGeometry::boundary`].
    pub fn slowest_rotation(
        &self,
        tol: &Tolerances,
    ) -> Result<Option<SlowestRotation>, MechanicsError> {
        if self.lever(tol).is_none() {
            return Ok(None);
        }
        self.boundary(256, tol)?.slowest_rotation().map(Some)
    }
}

/// A computed COR-locus boundary: the closed polyline and what is needed to evaluate the
/// exact boundary between its vertices.
#[derive(Debug, Clone)]
pub struct LocusBoundary {
    geometry: PushGeometry,
    param: HalfParam,
    points: Vec<Vec2>,
    half_rho: Vec<f64>,
    half_phi: Vec<f64>,
    half_params: Vec<f64>,
    max_sagitta: std::sync::OnceLock<f64>,
    tol: Tolerances,
}

/// Where a point lies relative to the locus boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Containment {
    /// `ρ − ρ_boundary(φ)` along the ray from the CM (negative inside).
    pub radial_excess: f64,
    /// The boundary radius in the point's direction (on the polyline).
    pub boundary_rho: f64,
}

impl LocusBoundary {
    /// The closed polyline (the first point is the tip direction `φ = 0`).
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// The geometry it was computed for.
    pub fn geometry(&self) -> &PushGeometry {
        &self.geometry
    }

    /// The largest radial distance (along the ray from the CM) between the polyline and the
    /// exact boundary, measured at the parameter midpoints: the polyline's approximation
    /// error as [`LocusBoundary::containment`] sees it.
    ///
    /// Computed on first use (one exact boundary evaluation per polyline interval) and cached;
    /// an interval whose exact point cannot be evaluated counts as infinite.
    pub fn max_sagitta(&self) -> f64 {
        *self.max_sagitta.get_or_init(|| {
            let mut m: f64 = 0.0;
            for i in 0..self.half_params.len() - 1 {
                let s = 0.5 * (self.half_params[i] + self.half_params[i + 1]);
                match self.param.eval(s, None, &self.tol) {
                    Ok(p) => {
                        let ex = self.containment(self.geometry.world(p)).radial_excess;
                        m = m.max(ex.abs());
                    }
                    Err(_) => return f64::INFINITY,
                }
            }
            m
        })
    }

    /// The polar angles `φ` (local frame, module docs) of the half polyline, from 0 to π.
    pub fn half_phis(&self) -> &[f64] {
        &self.half_phi
    }

    /// Radial position of `r` relative to the polyline: the locus is star-shaped about the
    /// CM (the half boundary's `φ` is increasing, checked in tests), so a point is inside
    /// when its distance from the CM is at most the boundary's in its direction.
    pub fn containment(&self, r: Vec2) -> Containment {
        let (rho, phi) = self.geometry.to_local_polar(r);
        let phi = phi.abs();
        let hp = &self.half_phi;
        let i = match hp.partition_point(|&p| p <= phi) {
            0 => 0,
            j if j >= hp.len() => hp.len() - 2,
            j => j - 1,
        };
        let p0 = self.to_xy(i);
        let p1 = self.to_xy(i + 1);
        // Ray from the origin at angle phi intersected with the chord p0–p1.
        let d = Vec2::new(phi.cos(), phi.sin());
        let e = p1 - p0;
        let den = d.perp(&e);
        let b = if den.abs() > 0.0 {
            p0.perp(&e) / den
        } else {
            self.half_rho[i].max(self.half_rho[i + 1])
        };
        Containment {
            radial_excess: rho - b,
            boundary_rho: b,
        }
    }

    fn to_xy(&self, i: usize) -> Vec2 {
        let (s, c) = self.half_phi[i].sin_cos();
        self.half_rho[i] * Vec2::new(c, s)
    }

    /// The exact boundary point at the full-loop parameter `τ ∈ [0, 2T)` (T the half
    /// length): `τ ≤ T` is the half with `φ ≥ 0`, the rest its mirror.
    fn point_at(&self, tau: f64) -> Result<Vec2, MechanicsError> {
        let t_half = self.param.total();
        let tau = tau.rem_euclid(2.0 * t_half);
        let (s, sign) = if tau <= t_half {
            (tau, 1.0)
        } else {
            (2.0 * t_half - tau, -1.0)
        };
        let p = self.param.eval(s, None, &self.tol)?;
        Ok(self.geometry.world(Polar {
            rho: p.rho,
            phi: sign * p.phi,
        }))
    }

    /// The full-loop parameter of polyline vertex `i`.
    fn tau_of_vertex(&self, i: usize) -> f64 {
        let h = self.half_params.len();
        if i < h {
            self.half_params[i]
        } else {
            2.0 * self.param.total() - self.half_params[2 * h - 2 - i]
        }
    }

    /// The support function `max u·r` over the locus and a maximizer, refined by a
    /// golden-section search on the exact boundary between the neighbours of the best
    /// polyline vertex (to `tol.solver` in the parameter).
    ///
    /// # Errors
    ///
    /// [`MechanicsError::NoConvergence`] if a boundary root search fails.
    pub fn support(&self, u: Vec2) -> Result<(f64, Vec2), MechanicsError> {
        let n = self.points.len();
        let (mut best, mut bv) = (0, f64::NEG_INFINITY);
        for (i, p) in self.points.iter().enumerate() {
            let v = u.dot(p);
            if v > bv {
                bv = v;
                best = i;
            }
        }
        let period = 2.0 * self.param.total();
        let t0 = self.tau_of_vertex((best + n - 1) % n);
        let tm = self.tau_of_vertex(best);
        let t1 = self.tau_of_vertex((best + 1) % n);
        // Unwrap around tm.
        let unwrap = |t: f64| {
            let mut d = t - tm;
            if d > 0.5 * period {
                d -= period;
            } else if d < -0.5 * period {
                d += period;
            }
            tm + d
        };
        let (mut lo, mut hi) = (unwrap(t0), unwrap(t1));
        if lo > hi {
            std::mem::swap(&mut lo, &mut hi);
        }
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let f = |t: f64| -> Result<f64, MechanicsError> { Ok(u.dot(&self.point_at(t)?)) };
        let mut x1 = hi - g * (hi - lo);
        let mut x2 = lo + g * (hi - lo);
        let mut f1 = f(x1)?;
        let mut f2 = f(x2)?;
        for _ in 0..tol::MAX_ROOT_ITERATIONS {
            if hi - lo <= self.tol.solver * period {
                break;
            }
            if f1 < f2 {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2)?;
            } else {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1)?;
            }
        }
        let tb = 0.5 * (lo + hi);
        let pb = self.point_at(tb)?;
        let vb = u.dot(&pb);
        if vb >= bv {
            Ok((vb, pb))
        } else {
            Ok((bv, self.points[best]))
        }
    }

    /// The COR maximizing `α⃗·(c − r)` (mirrored sense) and the slowest rotation rate.
    ///
    /// # Errors
    ///
    /// As [`LocusBoundary::support`].
    pub fn slowest_rotation(&self) -> Result<SlowestRotation, MechanicsError> {
        let e = self.geometry.axis();
        let k = e.dot(&self.geometry.c);
        let (h, cor) = self.support(-e)?;
        let lever_arm = k + h;
        Ok(SlowestRotation {
            cor,
            lever_arm,
            rate: self.geometry.alpha.sin().abs() / lever_arm,
        })
    }

    /// The largest distance from the CM to a polyline vertex.
    pub fn max_distance(&self) -> f64 {
        self.points.iter().map(|p| p.norm()).fold(0.0, f64::max)
    }
}
