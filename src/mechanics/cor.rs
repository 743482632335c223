//! The energy-minimizing COR of a support distribution (Peshkin & Sanderson 1985, section
//! 3): the instantaneous center of rotation of a part pushed quasi-statically on that
//! support.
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
//! subgradient test rejected) leave along that point's steepest-descent direction. It stops
//! when the step is below `tol.solver · scale` (scale: the support's radius, at least `|c|`).
//!
//! [`cor_from`] runs these phases in turn: the subgradient test at every support point, the
//! choice of a start, then Newton iterations, each a saddle-free step, a line search, the
//! convergence test and, when the iterate stalls at a kink, the escape from it.

use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::{rotation_of, Rotation};
use crate::mechanics::support::Support;
use crate::tol::Tolerances;
use crate::{angle, tol};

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
/// use pushplan::mechanics::cor::{cor, CorKind};
/// use pushplan::mechanics::support::Support;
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
    check_finite("contact", contact)?;
    if !alpha.is_finite() {
        return Err(MechanicsError::InvalidParameter {
            name: "edge angle",
            requirement: "finite",
            value: alpha,
        });
    }
    let u = angle::unit(alpha);
    let kc = u.dot(&contact);
    let scale = support.radius().max(contact.norm()).max(f64::MIN_POSITIVE);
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
    let problem = Problem {
        support,
        e: if kc < 0.0 { -u } else { u },
        k: kc.abs(),
        scale,
        rotation,
    };
    let best = match problem.subgradient_test() {
        KinkTest::Minimum(solution) => return Ok(solution),
        KinkTest::Rejected(best) => best,
    };
    let r = problem.start_point(start, best)?;
    problem.newton(r, tol)
}

/// `Err` unless both coordinates of `p` are finite.
fn check_finite(name: &'static str, p: Vec2) -> Result<(), MechanicsError> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(MechanicsError::InvalidParameter {
            name,
            requirement: "finite",
            value: f64::NAN,
        })
    }
}

/// The minimization of `E(r) = d(r) / L(r)` for one push: the support, the axis `e` and
/// lever `k = e·c` of the mirrored construction, the length scale and the rotation sense.
struct Problem<'a> {
    support: &'a Support,
    e: Vec2,
    k: f64,
    scale: f64,
    rotation: Rotation,
}

/// The outcome of the subgradient test at every support point.
enum KinkTest {
    /// A support point passed: it is the COR.
    Minimum(CorSolution),
    /// None passed; the lowest-energy valid one as `(E, i, g_i + E e)`, if any.
    Rejected(Option<(f64, usize, Vec2)>),
}

/// Where one Newton iteration leaves the iterate.
enum Convergence {
    /// Stationary: the iterate is the smooth minimum.
    Converged,
    /// The step stalled (or the iterate is at a kink) without stationarity.
    Stalled,
    /// Neither: iterate again.
    Progressing,
}

impl Problem<'_> {
    /// `L(r) = k − e·r`, positive on the valid half-plane.
    fn lever(&self, r: Vec2) -> f64 {
        self.k - self.e.dot(&r)
    }

    fn energy(&self, r: Vec2) -> f64 {
        energy(self.support, r, self.k, self.e)
    }

    /// A smooth minimum at `r` after `iterations` Newton steps.
    fn smooth(&self, r: Vec2, iterations: usize, en: f64) -> CorSolution {
        CorSolution {
            rotation: self.rotation,
            cor: Some(r),
            kind: CorKind::Smooth,
            iterations,
            energy: Some(en),
        }
    }

    /// Subgradient test at every support point; remembers the best rejected one as a start.
    fn subgradient_test(&self) -> KinkTest {
        let mut best: Option<(f64, usize, Vec2)> = None;
        for (i, wi) in self.support.points().iter().enumerate() {
            let li = self.lever(*wi);
            if li <= 0.0 {
                continue;
            }
            let (gfull, si, en) = kink(self.support, i, self.k, self.e);
            if gfull.norm() <= si {
                return KinkTest::Minimum(CorSolution {
                    rotation: self.rotation,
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
        KinkTest::Rejected(best)
    }

    /// Start: the given one if valid, else a step off the best support point along its
    /// steepest descent, else the CM (always valid: L(0) = k > 0).
    fn start_point(
        &self,
        start: Option<Vec2>,
        best: Option<(f64, usize, Vec2)>,
    ) -> Result<Vec2, MechanicsError> {
        let mut r = match start {
            Some(s) => {
                check_finite("start", s)?;
                if self.lever(s) > 0.0 {
                    s
                } else {
                    Vec2::zeros()
                }
            }
            None => Vec2::zeros(),
        };
        if start.is_none() {
            if let Some((_, i, g)) = best {
                let cand = self.support.points()[i] - (0.25 * self.scale) * g / g.norm();
                if self.lever(cand) > 0.0 && self.energy(cand) < self.energy(r) {
                    r = cand;
                }
            }
        }
        Ok(r)
    }

    /// Safeguarded Newton from `r` (module docs).
    fn newton(&self, mut r: Vec2, tol: &Tolerances) -> Result<CorSolution, MechanicsError> {
        let step_tol = tol.solver * self.scale;
        let runaway = self.scale * tol::COR_RUNAWAY_RATIO
            + self.scale * self.scale / (self.k * tol.length).max(f64::MIN_POSITIVE);
        let mut en = self.energy(r);
        let mut escapes = 0;
        let mut cur = local(self.support, r);
        for it in 1..=tol::MAX_NEWTON_ITERATIONS {
            let il = 1.0 / self.lever(r);
            let (grad, step) = self.newton_step(&cur, r, il);
            let stationarity = (cur.g + self.e * (cur.d * il)).norm(); // |L ∇E|, dimensionless
            let near_kink = cur.nearest.1 <= tol::COR_KINK_RADIUS * self.scale;
            let nearest = cur.nearest.0;
            let moved = match self.line_search(r, step, grad, en) {
                Some((t, cand, ec, lo)) => {
                    r = cand;
                    en = ec;
                    cur = lo;
                    t * step.norm()
                }
                None => 0.0,
            };
            match convergence(stationarity, near_kink, moved, step_tol, tol) {
                Convergence::Converged => return Ok(self.smooth(r, it, en)),
                Convergence::Stalled => {
                    // Stuck at (or drawn into) the kink of a support point that the
                    // subgradient test rejected: leave it along its steepest-descent direction.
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
                    match self.escape_kink(nearest, en) {
                        Some((cand, ec)) => {
                            r = cand;
                            en = ec;
                            cur = local(self.support, r);
                        }
                        // Nothing along the descent ray beats the iterate: the minimum is
                        // within the kink radius of support point `nearest` (the subgradient
                        // test failed by round-off).
                        None => return Ok(self.smooth(r, it, en)),
                    }
                }
                Convergence::Progressing => {}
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

    /// The gradient of `E` at `r` (with `il = 1/L(r)`) and the saddle-free Newton step,
    /// capped by the trust region.
    fn newton_step(&self, cur: &Local, r: Vec2, il: f64) -> (Vec2, Vec2) {
        let Local {
            d,
            g,
            hxx,
            hxy,
            hyy,
            ..
        } = *cur;
        let e = self.e;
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
        let floor = tol::COR_EIGENVALUE_FLOOR * (l1.abs() + l2.abs()) + f64::MIN_POSITIVE;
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
        let cap = 4.0 * (r.norm() + self.scale);
        let sn = step.norm();
        if sn > cap {
            step *= cap / sn;
        }
        (grad, step)
    }

    /// Backtracking (Armijo) line search along `step` from `r` (energy `en`), staying in
    /// `L > 0`: the accepted fraction `t`, point, energy and local data, or `None`.
    fn line_search(
        &self,
        r: Vec2,
        step: Vec2,
        grad: Vec2,
        en: f64,
    ) -> Option<(f64, Vec2, f64, Local)> {
        let slope = grad.dot(&step);
        let mut t = 1.0;
        for _ in 0..tol::HALVING_STEPS {
            let cand = r + t * step;
            let lc = self.lever(cand);
            if lc > 0.0 {
                let lo = local(self.support, cand);
                let ec = lo.d / lc;
                if ec <= en + tol::ARMIJO_DECREASE * t * slope {
                    return Some((t, cand, ec, lo));
                }
            }
            t *= 0.5;
        }
        None
    }

    /// Leaves the kink of support point `j` along its steepest-descent direction: the first
    /// point of the halving ray that beats the energy `en`, with its energy, or `None`.
    fn escape_kink(&self, j: usize, en: f64) -> Option<(Vec2, f64)> {
        let (gj, _, _) = kink(self.support, j, self.k, self.e);
        let dir = -gj / gj.norm().max(f64::MIN_POSITIVE);
        let mut h = 0.5 * self.scale;
        for _ in 0..tol::HALVING_STEPS {
            let cand = self.support.points()[j] + h * dir;
            if self.lever(cand) > 0.0 {
                let ec = self.energy(cand);
                if ec < en {
                    return Some((cand, ec));
                }
            }
            h *= 0.5;
        }
        None
    }
}

/// The convergence test of one Newton iteration from the stationarity `|L ∇E|` before it,
/// whether the iterate was at a kink, and how far it moved.
fn convergence(
    stationarity: f64,
    near_kink: bool,
    moved: f64,
    step_tol: f64,
    tol: &Tolerances,
) -> Convergence {
    if stationarity <= tol.solver && !near_kink {
        // Stationary to round-off (far CORs stall on round-off before the step does).
        Convergence::Converged
    } else if moved <= step_tol || near_kink {
        if stationarity <= tol::COR_STATIONARITY && !near_kink {
            Convergence::Converged
        } else {
            Convergence::Stalled
        }
    } else {
        Convergence::Progressing
    }
}

/// At support point `i`: `(g_i + E e, S_i, E)` with `g_i` the gradient of the other points'
/// part of `d` and `S_i` the weight at `w_i` (coincident points merged).
fn kink(s: &Support, i: usize, k: f64, e: Vec2) -> (Vec2, f64, f64) {
    let wi = s.points()[i];
    let mut d = 0.0;
    let mut g = Vec2::zeros();
    let mut si = 0.0;
    for (wj, sj) in s.points().iter().zip(s.weights()) {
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
    for (j, (wj, sj)) in s.points().iter().zip(s.weights()).enumerate() {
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
