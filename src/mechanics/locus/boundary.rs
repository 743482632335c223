//! The exact boundary outside the disk and its parametrization: the quotient locus of
//! section 4 (equations 20 and 21), the diametral-dipod branch (equations 35 and 36, solved
//! by bracketed regula falsi), and the half boundary as outer branch, rim arc and inner
//! branch (equation 30).

use std::f64::consts::{FRAC_PI_2, PI};

use super::closed_form::eq30_cos;
use super::push_geometry::{LocusShape, Polar, PushGeometry};
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;
use crate::{angle, tol};

impl PushGeometry {
    /// The boundary of the quotient locus `{q_r}` for the COR `r`, as `n` vectors `q` based
    /// at the COR: the equation 20 circle for `|r| < a`, the equation 21 diametral-dipod curve for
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
    let mut hi = ((a * a / k).max(a) * (1.0 + tol::LOCUS_BRACKET_MARGIN) - a)
        .max(a * tol::LOCUS_BRACKET_MARGIN);
    let mut fhi = eq36(a, k, hi, w);
    let mut guard = 0;
    while fhi <= 0.0 {
        lo = hi;
        flo = fhi;
        hi *= 2.0;
        fhi = eq36(a, k, hi, w);
        guard += 1;
        if guard > tol::MAX_ROOT_ITERATIONS {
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
pub(super) struct HalfParam {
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
    pub(super) fn new(g: &PushGeometry, tol: &Tolerances) -> Option<Self> {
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

    pub(super) fn total(&self) -> f64 {
        self.nseg as f64
    }

    /// The half-boundary point at `s`; `hint` is a guess `(ρ, relative width)` for the
    /// outer branch's root search.
    pub(super) fn eval(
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
