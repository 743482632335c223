//! The locus of centers of rotation (COR) of a pushed disk over every support distribution
//! (Peshkin & Sanderson 1985, sections 2 to 5).
//!
//! # Frame and conventions
//!
//! The CM of the part is the origin, the part lies in the disk of radius `a` about it, the
//! pusher moves along `+x`, `c` is the contact point and `α` the angle of the pushed edge (or
//! of the fence face) from the line of pushing, `α⃗ = (cos α, sin α)`. Contact is frictionless,
//! table friction Coulomb, motion quasi-static. For a COR `r` the part turns by
//! `δθ = δx · sin α / (α⃗·(c − r))` per push advance `δx` (equation 3).
//!
//! # Rotation sense and the mirror for counter-clockwise rotation
//!
//! Only the projection `k = α⃗·c` enters the locus. The paper assumes `α⃗·(c − r) > 0`,
//! which (for `0 < α < π`) is clockwise rotation. The edge line at angle `α` is the same line
//! as at angle `α + π`, and equation 3 is unchanged when `α⃗ → −α⃗` (both `sin α` and
//! `α⃗·(c − r)` change sign). So every computation here uses the **axis**
//! `e = sign(α⃗·c) α⃗` and `k = |α⃗·c| = e·c ≥ 0`: the counter-clockwise locus of `(α, c)` is
//! the clockwise construction for the edge orientation `α + π`, i.e. the reflection of the
//! locus of `(α, |α⃗·c|)` across the line through the CM perpendicular to `α⃗` (the locus is
//! symmetric about the axis `e`, so this reflection is also the rotation by π about the CM).
//! The sense itself is the sign of the torque of the contact force about the CM:
//! [`Rotation::Cw`] when `sin α · α⃗·c > 0`, [`Rotation::Ccw`] when it is negative, and
//! [`Rotation::Translation`] when `|α⃗·c| ≤ tol.length · a` (the whole locus is at infinity;
//! Mason 1985). For `0 < α < π` this is the paper's `α⃗·c > 0 ⇔ clockwise`.
//!
//! # Local polar coordinates
//!
//! A point of the locus is written `r = ρ (cos φ · (−e) + sin φ · e⊥)`, `e⊥ = e` turned by
//! +90°: `φ = 0` points to the tip (polar angle `π + α` in the paper's CW case), `φ = π`
//! towards the contact side. The paper's `η` (equation 24, `ε = π + α − η`) is `±φ`. The
//! locus is symmetric in `φ ↦ −φ`, and `α⃗·(c − r) = k + ρ cos φ` (in the mirrored sense).
//!
//! # Closed forms (section 5)
//!
//! * `r_min = a k / (2a + k)` at `φ = π` (equation 31);
//! * `r_tip = a² / k` at `φ = 0`, polar angle `π + α` (CW) (section 5.2.1);
//! * radius of curvature at `r_min`: `a k (k + 2a)² / (k³ + 4a k² + 8a² k + 4a³)` (eq. 34);
//! * radius of curvature at the tip: the paper's eq. 42 reads `r_tip / (1/2 + r_tip⁴/a⁴)`
//!   (the OCR drops the exponent, restored from `d²r/dε² = r_tip(1/2 − r_tip⁴/a⁴)` and the
//!   polar curvature formula `s = r / (1 − r''/r)` at an extremum). **This fails our test**:
//!   the computed boundary and, independently, the Newton CORs of diametral dipods near the
//!   tip have `s = a⁴ / (2 r_tip³) = (α·c)³ / (2a²)` to 1e-5 relative, i.e.
//!   `d²r/dε² = r_tip(1 − 2 r_tip⁴/a⁴)`, twice the printed value. Eq. 42 is too large by
//!   a factor tending to 2 for `r_tip ≫ a` (k = 0.2a: 0.00799 vs
//!   0.00400; k = 0.8a: 0.425 vs 0.256). The paper's approximation `s ≈ a⁴/r_tip³`
//!   (eq. 47) is therefore twice the truth too, which errs on the safe (long) side for the
//!   push distance of eq. 46 as the paper intends. [`PushGeometry::tip_radius_of_curvature`]
//!   returns the verified value, [`PushGeometry::tip_radius_of_curvature_eq42`] the printed
//!   one;
//! * the boundary crosses the disk at `cos φ = (√(k² + 4a²) − k) / (2a)` (eq. 32).
//!
//! # Quotient locus (section 4)
//!
//! `q_r = r² v_r / d_r`. For `|r| < a` its boundary is the circle of radius
//! `b = a r / (r + a)` centred at `−r² r̂ / (r + a)` (equation 20, dipods with one leg at the
//! COR and one at `−a r̂`). For `|r| > a` it is the curve of diametral dipods `±a ω⃗`
//! (equation 21). [`PushGeometry::quotient_boundary`] returns either, as vectors based at the
//! COR.
//!
//! # COR-locus boundary
//!
//! Inside the disk, equation 30 (derived again from eq. 29; the OCR is damaged):
//! `cos φ = (ρ √(k² + (ρ + a)²) − a k) / (ρ (ρ + a))`, for `r_min ≤ ρ ≤ a`. Outside, for each
//! diametral dipod angle `ω`, `φ` is the direction of `v_r` (equation 35) and `ρ` solves
//! equation 36, `ρ² = |q_r| (k + ρ cos φ)`, by a bracketed root search.
//!
//! ## Finding beyond the paper: the boundary follows the rim for `k > a/√2`
//!
//! Evaluating equation 36 at `ρ = a` gives, in closed form, `f = k/√2 − a(sin(ω/2) +
//! cos(ω/2))/2`, so the outer branch reaches the disk at `ω → 0` only when `k < a/√2`, and
//! there it meets the inner branch continuously at the eq. 32 angle (tested). For
//! `a/√2 ≤ k < a` the outer branch ends on the disk at `cos φ_o = k/a`, at a smaller `|φ|`
//! than the eq. 32 crossing: between the two the boundary runs **along the rim** `ρ = a`
//! (CORs at a support point on the rim; for `|r|` just above `a` no support point can sit at
//! the COR and the quotient locus shrinks discontinuously to a half disk). For `k ≥ a` the
//! outer branch is empty, `a²/k ≤ a` is not a boundary point, and the locus lies inside the
//! disk: its farthest points are on the rim. [`LocusShape`] names the three cases; random
//! tripods confirm them (tests/locus_sampling.rs).
//!
//! ## Do dipods generate the boundary? (paper, section 4, an empirical claim)
//!
//! Checked, not trusted (tests/locus_sampling.rs): the CORs of 131,072 random tripods,
//! k-point supports and rim-corner tripods over 32 random geometries (proptest), and of
//! supports in a non-convex polygon, never fall outside the boundary (beyond twice the
//! polyline's sagitta plus `1e-7 a`); the Newton CORs of diametral dipods lie on the outer
//! branch; rim-corner tripods reach the outer branch and the rim arc to 0.99 of its radius
//! in every direction bin; and the eq. 30 branch is exactly where the figure 4-5 dipod (one
//! leg at the COR, one at `−a r̂`) stops pinning the COR at its inner leg. So the claim holds
//! wherever we looked. Interior random tripods fill the locus but approach the eq. 30 branch
//! slowly (about 0.95 of it near the disk crossing, 0.93–0.97 of `r_min`, in 10⁵ samples).
//!
//! ## Is the tip the slowest rotation?
//!
//! The slowest rotation `sin α / (α⃗·(c − r))` comes from the COR maximizing `α⃗·(c − r)`,
//! i.e. from the support function of the locus in direction `−e`
//! ([`LocusBoundary::support`]). Numerically (tests/locus_closed_forms.rs) the maximizer is
//! the tip for every `k < a` we tried, within the solver tolerance, so the paper's claim
//! holds there; for `k ≥ a` the maximizer is the rim point `−a e` and the maximum is `k + a`.
//!
//! # Examples
//!
//! ```
//! use pushplan::mechanics::locus::{PushGeometry, Rotation};
//! use pushplan::{Tolerances, Vec2};
//! // Pushing +x on a vertical edge above the CM turns the part clockwise.
//! let g = PushGeometry::new(1.0, Vec2::new(0.0, 0.5), 90f64.to_radians()).unwrap();
//! let tol = Tolerances::default();
//! assert_eq!(g.rotation(&tol), Rotation::Cw);
//! assert!((g.r_tip(&tol).unwrap() - 2.0).abs() < 1e-12);
//! let b = g.boundary(256, &tol).unwrap();
//! assert_eq!(b.points().len(), 256);
//! ```

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

use crate::error::MechanicsError;
use crate::{angle, tol, Tolerances, Vec2};

/// The sense in which the pushed part turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Rotation {
    /// Clockwise: `sin α · α⃗·c > 0`.
    Cw,
    /// Counter-clockwise: `sin α · α⃗·c < 0`.
    Ccw,
    /// Pure translation: `|α⃗·c| ≤ tol.length · a`; the locus is at infinity.
    Translation,
}

impl Rotation {
    /// `"cw"`, `"ccw"` or `"translation"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Rotation::Cw => "cw",
            Rotation::Ccw => "ccw",
            Rotation::Translation => "translation",
        }
    }
}

/// Which pieces make up the COR-locus boundary (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocusShape {
    /// `k < a/√2`: tip branch outside the disk, meeting the eq. 30 branch on the rim.
    TipBranch,
    /// `a/√2 ≤ k < a`: tip branch, then an arc of the rim, then the eq. 30 branch.
    TipBranchAndRim,
    /// `k ≥ a`: an arc of the rim, then the eq. 30 branch; the locus is inside the disk.
    RimOnly,
}

/// The pushing problem of the paper: disk radius `a`, contact `c`, edge angle `α` (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushGeometry {
    a: f64,
    c: Vec2,
    alpha: f64,
}

/// A point of the half boundary in local polar coordinates.
#[derive(Debug, Clone, Copy)]
struct Polar {
    rho: f64,
    phi: f64,
}

impl PushGeometry {
    /// A validated pushing geometry. A contact outside the disk is allowed.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when `a` is not finite and positive, when `c` or
    /// `alpha` is not finite, or when `sin α = 0` within `Tolerances::default().angle` (an
    /// edge parallel to the push receives no force).
    pub fn new(a: f64, c: Vec2, alpha: f64) -> Result<Self, MechanicsError> {
        if !(a.is_finite() && a > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name: "radius a",
                requirement: "finite and positive",
                value: a,
            });
        }
        for (name, v) in [("contact x", c.x), ("contact y", c.y)] {
            if !v.is_finite() {
                return Err(MechanicsError::InvalidParameter {
                    name,
                    requirement: "finite",
                    value: v,
                });
            }
        }
        if !alpha.is_finite() {
            return Err(MechanicsError::InvalidParameter {
                name: "edge angle",
                requirement: "finite",
                value: alpha,
            });
        }
        if alpha.sin().abs() <= Tolerances::default().angle {
            return Err(MechanicsError::InvalidParameter {
                name: "edge angle",
                requirement: "not parallel to the line of pushing (sin α ≠ 0)",
                value: alpha,
            });
        }
        Ok(Self { a, c, alpha })
    }

    /// The disk radius `a`.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// The contact point `c`.
    pub fn c(&self) -> Vec2 {
        self.c
    }
    /// The edge angle `α` (radians).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `α⃗·c`, signed.
    pub fn alpha_dot_c(&self) -> f64 {
        angle::unit(self.alpha).dot(&self.c)
    }

    /// The rotation sense (module docs).
    pub fn rotation(&self, tol: &Tolerances) -> Rotation {
        rotation_of(self.alpha, self.alpha_dot_c(), tol.length * self.a)
    }

    /// The axis `e = sign(α⃗·c) α⃗` of the mirrored construction (module docs).
    pub fn axis(&self) -> Vec2 {
        let u = angle::unit(self.alpha);
        if u.dot(&self.c) < 0.0 {
            -u
        } else {
            u
        }
    }

    /// `k = |α⃗·c|`, `None` for translation.
    pub fn lever(&self, tol: &Tolerances) -> Option<f64> {
        match self.rotation(tol) {
            Rotation::Translation => None,
            _ => Some(self.alpha_dot_c().abs()),
        }
    }

    /// Which pieces make up the boundary; `None` for translation.
    pub fn shape(&self, tol: &Tolerances) -> Option<LocusShape> {
        let k = self.lever(tol)?;
        Some(if k < FRAC_1_SQRT_2 * self.a {
            LocusShape::TipBranch
        } else if k < self.a {
            LocusShape::TipBranchAndRim
        } else {
            LocusShape::RimOnly
        })
    }

    /// `r_min = a k / (2a + k)` (equation 31), the smallest distance from the CM to the
    /// boundary, at polar angle `α` (CW). `None` for translation.
    pub fn r_min(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(self.a * k / (2.0 * self.a + k))
    }

    /// `r_tip = a² / k` (section 5.2.1). `None` for translation. A boundary point only when
    /// `k < a` (module docs).
    pub fn r_tip(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(self.a * self.a / k)
    }

    /// The polar angle of the tip direction `−e` in `[0, 2π)`: `π + α` for CW (`0 < α < π`),
    /// `α` for CCW. `None` for translation.
    pub fn tip_angle(&self, tol: &Tolerances) -> Option<f64> {
        self.lever(tol)?;
        let e = self.axis();
        Some(angle::normalize((-e.y).atan2(-e.x)))
    }

    /// The tip point `−r_tip e`. `None` for translation.
    pub fn tip_point(&self, tol: &Tolerances) -> Option<Vec2> {
        Some(-self.r_tip(tol)? * self.axis())
    }

    /// The point of the boundary nearest the CM, `r_min e`. `None` for translation.
    pub fn r_min_point(&self, tol: &Tolerances) -> Option<Vec2> {
        Some(self.r_min(tol)? * self.axis())
    }

    /// Radius of curvature of the boundary at the tip, `a⁴ / (2 r_tip³) = k³ / (2a²)`: the
    /// value the computed boundary and the CORs of diametral dipods have (module docs; the
    /// paper's equation 42 is about twice this, see
    /// [`PushGeometry::tip_radius_of_curvature_eq42`]). `None` for translation; a boundary
    /// property only when `k < a`.
    pub fn tip_radius_of_curvature(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(k.powi(3) / (2.0 * self.a * self.a))
    }

    /// The paper's equation 42, `r_tip / (1/2 + r_tip⁴/a⁴)`, as printed (exponent restored).
    /// It disagrees with the boundary by a factor approaching 2 for `r_tip ≫ a` (module
    /// docs). `None` for translation.
    pub fn tip_radius_of_curvature_eq42(&self, tol: &Tolerances) -> Option<f64> {
        let rt = self.r_tip(tol)?;
        Some(rt / (0.5 + (rt / self.a).powi(4)))
    }

    /// Radius of curvature of the boundary at `r_min` (equation 34). `None` for translation.
    pub fn min_radius_of_curvature(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        let a = self.a;
        Some(
            a * k * (k + 2.0 * a).powi(2)
                / (k.powi(3) + 4.0 * a * k * k + 8.0 * a * a * k + 4.0 * a.powi(3)),
        )
    }

    /// `φ` of the eq. 32 disk crossing, in `(0, π/2)`: `cos φ = (√(k² + 4a²) − k)/(2a)`.
    pub fn disk_crossing_phi(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        let a = self.a;
        Some(
            (((k * k + 4.0 * a * a).sqrt() - k) / (2.0 * a))
                .clamp(-1.0, 1.0)
                .acos(),
        )
    }

    /// The two polar angles (in `[0, 2π)`) at which the eq. 30 branch crosses the disk
    /// (equation 32). `None` for translation.
    pub fn disk_crossing_angles(&self, tol: &Tolerances) -> Option<[f64; 2]> {
        let phi = self.disk_crossing_phi(tol)?;
        let t = self.tip_angle(tol)?;
        Some([angle::normalize(t + phi), angle::normalize(t - phi)])
    }

    /// The rotation per unit push advance `δθ/δx = sin α / (α⃗·(c − r))` (equation 3),
    /// positive clockwise in the paper's convention.
    pub fn rotation_rate(&self, r: Vec2) -> f64 {
        let u = angle::unit(self.alpha);
        self.alpha.sin() / u.dot(&(self.c - r))
    }

    /// Converts local polar `(ρ, φ)` to a point of the plane.
    fn world(&self, p: Polar) -> Vec2 {
        let e = self.axis();
        let ep = Vec2::new(-e.y, e.x);
        p.rho * (p.phi.cos() * (-e) + p.phi.sin() * ep)
    }

    /// Local polar coordinates `(ρ, φ ∈ (−π, π])` of a point.
    pub fn to_local_polar(&self, r: Vec2) -> (f64, f64) {
        let e = self.axis();
        let ep = Vec2::new(-e.y, e.x);
        let x = -(e.dot(&r));
        let y = ep.dot(&r);
        (r.norm(), y.atan2(x))
    }

    /// The boundary of the quotient locus `{q_r}` for the COR `r`, as `n` vectors `q` based
    /// at the COR: the eq. 20 circle for `|r| < a`, the eq. 21 diametral-dipod curve for
    /// `|r| ≥ a`.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] for `n < 3`, a non-finite `r` or `r = 0`.
    pub fn quotient_boundary(&self, r: Vec2, n: usize) -> Result<Vec<Vec2>, MechanicsError> {
        if n < 3 {
            return Err(MechanicsError::InvalidParameter {
                name: "points",
                requirement: "at least 3",
                value: n as f64,
            });
        }
        let rho = r.norm();
        if !rho.is_finite() || rho == 0.0 {
            return Err(MechanicsError::InvalidParameter {
                name: "COR distance |r|",
                requirement: "finite and positive",
                value: rho,
            });
        }
        let a = self.a;
        let rh = r / rho;
        let rp = Vec2::new(-rh.y, rh.x);
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let t = i as f64 / n as f64;
            if rho < a {
                let w = t * std::f64::consts::TAU;
                let b = a * rho / (rho + a);
                out.push(
                    -rho * rho / (rho + a) * rh
                        + b * angle::unit(w).x * rh
                        + b * angle::unit(w).y * rp,
                );
            } else {
                let w = t * PI;
                let (vpar, vperp, d) = dipod_moments(a, rho - a, w);
                out.push(rho * rho / d * (vpar * rh + vperp * rp));
            }
        }
        Ok(out)
    }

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
                    let hint = (0.5 * (pre[i].1.norm() + pre[i + 1].1.norm()), 1e-2);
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
                Some((pre[j - 1].1.norm() * (1.0 - f) + pre[j].1.norm() * f, 1e-4))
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

/// The rotation sense from `α` and `α⃗·c` with the translation threshold `eps` (a length).
pub(crate) fn rotation_of(alpha: f64, alpha_dot_c: f64, eps: f64) -> Rotation {
    if alpha_dot_c.abs() <= eps {
        Rotation::Translation
    } else if alpha.sin() * alpha_dot_c > 0.0 {
        Rotation::Cw
    } else {
        Rotation::Ccw
    }
}

/// The slowest rotation of a locus (see [`PushGeometry::slowest_rotation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowestRotation {
    /// The COR maximizing the lever arm.
    pub cor: Vec2,
    /// `|α⃗·(c − r)|` at that COR, the largest over the locus.
    pub lever_arm: f64,
    /// `|δθ/δx| = |sin α| / lever_arm`, the slowest rotation per unit push (radians per
    /// length).
    pub rate: f64,
}

/// The trigonometry of a diametral dipod at angle `ω`: `(sin ω, cos ω, sin²(ω/2))`.
#[derive(Debug, Clone, Copy)]
struct Trig {
    s: f64,
    c: f64,
    h2: f64,
}

impl Trig {
    fn new(w: f64) -> Self {
        let (s, c) = w.sin_cos();
        let h = (0.5 * w).sin();
        Self { s, c, h2: h * h }
    }
}

/// Diametral dipod `±a ω⃗` (angle `ω` from `r̂`) seen from a COR at distance `a + delta`:
/// `(v_∥, v_⊥, d)` in the frame `(r̂, r̂⊥)` (equation 21). Written in `delta = ρ − a` and
/// `sin²(ω/2)` so that the near leg's distance `d₊` keeps its relative precision when both
/// are small (the end of the tip branch on the rim, where `φ` depends on `delta/ω`).
fn dipod_moments(a: f64, delta: f64, w: f64) -> (f64, f64, f64) {
    moments(a, delta, Trig::new(w))
}

fn moments(a: f64, delta: f64, t: Trig) -> (f64, f64, f64) {
    let rho = a + delta;
    let dp = (delta * delta + 4.0 * a * rho * t.h2).sqrt();
    let dm = (rho * rho + a * a + 2.0 * a * rho * t.c).sqrt();
    let near = -(delta + 2.0 * a * t.h2); // a cos ω − ρ
    let vpar = 0.5 * (near / dp + (-a * t.c - rho) / dm);
    let vperp = 0.5 * a * t.s * (1.0 / dp - 1.0 / dm);
    (vpar, vperp, 0.5 * (dp + dm))
}

/// Equation 36 as `f = |v| k − ρ v_∥ − d` (zero on the boundary, increasing through it), at
/// `ρ = a + delta`.
fn eq36(a: f64, k: f64, delta: f64, t: Trig) -> f64 {
    let (vpar, vperp, d) = moments(a, delta, t);
    (vpar * vpar + vperp * vperp).sqrt() * k - (a + delta) * vpar - d
}

/// The direction `|φ|` of equation 35 at `ρ = a + delta` (the branch is symmetric; `ω < π/2`
/// gives `φ < 0` in the dipod's frame, we return the `φ ≥ 0` half).
fn eq35_phi(a: f64, delta: f64, t: Trig) -> f64 {
    let (vpar, vperp, _) = moments(a, delta, t);
    vperp.abs().atan2(-vpar)
}

/// Solves equation 36 for `ρ = a + δ > a` at dipod angle `ω` (bracketed Illinois regula
/// falsi on `δ`, to `tol.solver` relative in `δ`).
fn solve_outer(
    a: f64,
    k: f64,
    w: f64,
    hint: Option<(f64, f64)>,
    tol: &Tolerances,
) -> Result<Polar, MechanicsError> {
    let w = Trig::new(w);
    // A tight bracket `δ (1 ± width)` around a good guess (interpolated from neighbouring
    // solutions) when it holds.
    if let Some((h, width)) = hint.filter(|(h, _)| *h > 0.0) {
        let (lo, hi) = (h * (1.0 - width), h * (1.0 + width));
        let (flo, fhi) = (eq36(a, k, lo, w), eq36(a, k, hi, w));
        if flo < 0.0 && fhi > 0.0 {
            return illinois(a, k, w, lo, flo, hi, fhi, tol);
        }
    }
    let mut lo = 0.0;
    let mut flo = eq36(a, k, lo, w);
    if flo >= 0.0 {
        // At the end of the branch; the root is the rim itself.
        return Ok(Polar {
            rho: a,
            phi: eq35_phi(a, 0.0, w),
        });
    }
    let mut hi = ((a * a / k).max(a) * (1.0 + 1e-3) - a).max(a * 1e-3);
    let mut fhi = eq36(a, k, hi, w);
    let mut guard = 0;
    while fhi <= 0.0 {
        lo = hi;
        flo = fhi;
        hi *= 2.0;
        fhi = eq36(a, k, hi, w);
        guard += 1;
        if guard > 200 {
            return Err(MechanicsError::NoConvergence {
                solver: "equation 36 bracket",
                reason: format!("no sign change for sin ω = {}", w.s),
            });
        }
    }
    illinois(a, k, w, lo, flo, hi, fhi, tol)
}

/// Illinois regula falsi on `δ` within a bracket `f(lo) < 0 < f(hi)`.
#[allow(clippy::too_many_arguments)]
fn illinois(
    a: f64,
    k: f64,
    w: Trig,
    mut lo: f64,
    mut flo: f64,
    mut hi: f64,
    mut fhi: f64,
    tol: &Tolerances,
) -> Result<Polar, MechanicsError> {
    let mut side = 0i8;
    for _ in 0..tol::MAX_ROOT_ITERATIONS {
        let x = (lo * fhi - hi * flo) / (fhi - flo);
        let x = if x > lo && x < hi { x } else { 0.5 * (lo + hi) };
        let fx = eq36(a, k, x, w);
        if fx > 0.0 {
            hi = x;
            fhi = fx;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            lo = x;
            flo = fx;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        }
        if hi - lo <= tol.solver * hi || fx == 0.0 {
            let delta = if fx == 0.0 { x } else { 0.5 * (lo + hi) };
            return Ok(Polar {
                rho: a + delta,
                phi: eq35_phi(a, delta, w),
            });
        }
    }
    Err(MechanicsError::NoConvergence {
        solver: "equation 36 root search",
        reason: format!(
            "sin ω = {}: bracket [{lo}, {hi}] after {} steps",
            w.s,
            tol::MAX_ROOT_ITERATIONS
        ),
    })
}

/// Inner branch, equation 30: `cos φ` at radius `ρ`.
fn eq30_cos(a: f64, k: f64, rho: f64) -> f64 {
    (rho * (k * k + (rho + a).powi(2)).sqrt() - a * k) / (rho * (rho + a))
}

/// One piece of the half boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Seg {
    /// Equation 36, `ω` from π/2 (the tip) down to `omega_end`.
    Outer,
    /// The rim `ρ = a`, `φ` from `phi_rim0` to `phi_cross`.
    Rim,
    /// Equation 30, `ρ` from `a` down to `r_min` (`ρ = r_min + (a − r_min)(1 − t)²`, dense
    /// near `r_min` where `φ(ρ)` has infinite slope).
    Inner,
}

/// Parametrization of the half boundary `φ ∈ [0, π]` by `s ∈ [0, total]`, one unit interval
/// per piece.
#[derive(Debug, Clone, Copy)]
struct HalfParam {
    a: f64,
    k: f64,
    /// `ω` where the outer branch ends (0 when it reaches the rim continuously).
    omega_end: f64,
    /// `φ` where the outer branch meets the rim.
    phi_outer_end: f64,
    phi_rim0: f64,
    phi_cross: f64,
    r_min: f64,
    segs: [Seg; 3],
    nseg: usize,
}

impl HalfParam {
    fn new(g: &PushGeometry, tol: &Tolerances) -> Option<Self> {
        let k = g.lever(tol)?;
        let a = g.a;
        let phi_cross = g.disk_crossing_phi(tol)?;
        let (segs, nseg, omega_end, phi_outer_end, phi_rim0) = match g.shape(tol)? {
            LocusShape::TipBranch => (
                [Seg::Outer, Seg::Inner, Seg::Inner],
                2,
                0.0,
                phi_cross,
                phi_cross,
            ),
            LocusShape::TipBranchAndRim => {
                // sin(ω/2 + π/4) = k/a with ω/2 + π/4 ∈ [π/4, π/2]; there cos φ = k/a.
                let w = 2.0 * ((k / a).asin() - std::f64::consts::FRAC_PI_4);
                let phi0 = (k / a).acos();
                (
                    [Seg::Outer, Seg::Rim, Seg::Inner],
                    3,
                    w.max(0.0),
                    phi0,
                    phi0,
                )
            }
            LocusShape::RimOnly => ([Seg::Rim, Seg::Inner, Seg::Inner], 2, FRAC_PI_2, 0.0, 0.0),
        };
        Some(Self {
            a,
            k,
            omega_end,
            phi_outer_end,
            phi_rim0,
            phi_cross,
            r_min: g.r_min(tol)?,
            segs,
            nseg,
        })
    }

    fn total(&self) -> f64 {
        self.nseg as f64
    }

    /// The half-boundary point at `s`; `hint` is a guess `(ρ, relative width)` for the
    /// outer branch's root search.
    fn eval(
        &self,
        s: f64,
        hint: Option<(f64, f64)>,
        tol: &Tolerances,
    ) -> Result<Polar, MechanicsError> {
        let s = s.clamp(0.0, self.total());
        let i = (s.floor() as usize).min(self.nseg - 1);
        let t = s - i as f64;
        match self.segs[i] {
            Seg::Outer => {
                if t <= 0.0 {
                    Ok(Polar {
                        rho: self.a * self.a / self.k,
                        phi: 0.0,
                    })
                } else if t >= 1.0 {
                    Ok(Polar {
                        rho: self.a,
                        phi: self.phi_outer_end,
                    })
                } else {
                    let w = FRAC_PI_2 - t * (FRAC_PI_2 - self.omega_end);
                    solve_outer(self.a, self.k, w, hint.map(|(h, wd)| (h - self.a, wd)), tol)
                }
            }
            Seg::Rim => Ok(Polar {
                rho: self.a,
                phi: self.phi_rim0 + t * (self.phi_cross - self.phi_rim0),
            }),
            Seg::Inner => {
                let rho = self.r_min + (self.a - self.r_min) * (1.0 - t) * (1.0 - t);
                let phi = if t >= 1.0 {
                    PI
                } else if t <= 0.0 {
                    self.phi_cross
                } else {
                    eq30_cos(self.a, self.k, rho).clamp(-1.0, 1.0).acos()
                };
                Ok(Polar { rho, phi })
            }
        }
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
