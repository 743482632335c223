//! Fence alignment of a part: the first contact, the rotation sense, the sequence of contact
//! vertices, the stable orientation reached, and the guaranteed fence advance (the seed
//! paper's section 6, generalized from one corner of a disk to a polygon).
//!
//! # Frames
//!
//! The *paper frame* is the world rotated by `−φ` (`φ` = push angle, the fence's world
//! direction of motion), so the fence moves along `+x`. Its face makes angle `α ∈ (0, π)` with
//! the line of motion (`α = π/2`: a head-on fence), face tangent `α⃗ = (cos α, sin α)`, normal
//! into the part `n⃗ = (sin α, −cos α)`. A part at world orientation `θ` has paper-frame
//! orientation `Θ = θ − φ`. The outward normal that faces the fence is `−n⃗`, at part-frame
//! angle
//!
//! ```text
//! ψ = α + π/2 − (θ − φ)                       ([`psi_facing_fence`])
//! θ' = φ + α + π/2 − ψ*                        ([`orientation_after`])
//! ```
//!
//! where `ψ*` is the push function's result (the stable edge's outward normal); for
//! `α = π/2` these are the project convention `ψ = φ + π − θ`, `θ' = φ + π − ψ*`
//! ([`crate::mechanics::push`]).
//!
//! # Contact sequence
//!
//! The contact is the hull vertex `h` of largest `h·u(ψ)` (the radius function's support
//! vertex; in the paper frame the vertex minimizing `n⃗·p`). In the paper frame the contact
//! is `c = R(Θ) h` and the part-frame direction of `α⃗` is `ψ − π/2`, so
//!
//! ```text
//! α⃗·c = h·u(ψ − π/2) = −ρ'(ψ),
//! ```
//!
//! the tangential offset of the contact from the CM's foot on the fence. `α⃗·c > 0` is a
//! clockwise turn (the paper's convention: the torque of the contact force `n⃗` about the CM is
//! `c × n⃗ = −α⃗·c`), which makes `ψ` *increase*; counter-clockwise makes it decrease. Either
//! way `ρ` decreases (Mason's rule). When `ψ` reaches the normal of the hull edge ahead of the
//! contact the edge lies flush; it is stable when the next vertex would turn the part the other
//! way (its `ρ'` has the opposite sign: the CM projects strictly inside the edge), else the
//! contact moves on to that vertex. The property tests check that this walk ends where the
//! push function says.
//!
//! # The exact bound (equation 3 with the COR locus of the circumscribed disk)
//!
//! Equation 3, `δθ/δx = sin α / (α⃗·(c − r))`, gives the advance per unit rotation
//! `α⃗·(c − r)/sin α` (see [`crate::mechanics::distance`] for the derivation). The part's
//! support lies in its own polygon, inside the disk of radius `a` (the part's circumscribed
//! radius about the CM), so its COR lies in that disk's COR locus, and the advance is at most
//!
//! ```text
//! X = (1/sin α) ∫ L(k(ψ)) |dψ|,   L(k) = max over the locus of α⃗·(c − r) = k + a²/k,
//! ```
//!
//! with `k = |α⃗·c| ≤ |c| ≤ a`. `L = k + r_tip` is the paper's claim that the tip of the locus
//! is its farthest point in the direction `−α⃗`: the locus engine's tests
//! (`slowest_rotation_is_at_the_tip_for_k_below_a_and_on_the_rim_above`) show it holds for
//! every `k < a`, and at `k = a` both the tip and the rim give `2a`. On the piece of contact
//! vertex `h = R u(γ)`, `k = R sin t` with `t = ψ − γ` (clockwise) or `t = γ − ψ`
//! (counter-clockwise), `t ∈ (0, π/2)`, so the integral is in closed form:
//!
//! ```text
//! ∫ (R sin t + a²/(R sin t)) dt = R (cos t₀ − cos t₁) + (a²/R) ln(tan(t₁/2) / tan(t₀/2)).
//! ```
//!
//! Its numerical error is round-off only; [`AdvanceBound::error`] states a bound
//! (`32 ε Σ|terms|`). [`exact_bound_by_locus`] computes the same integral independently, by
//! Gauss–Legendre quadrature of the locus engine's support function (the slowest COR of the
//! computed boundary), with the difference of an `n`- and a `2n`-point rule as its error
//! estimate; the tests check that the two agree. The bound diverges (logarithmically) as the
//! start approaches an unstable equilibrium, a vertex pointing straight at the fence: such a
//! start (within `tol.angle`) is an error.
//!
//! # The paper's closed forms
//!
//! Equations 45 and 45 + 48 ([`crate::mechanics::distance`]) hold when one vertex is the
//! contact for the whole rotation. In the paper's frame that contact is `c (−cos β, sin β)`
//! with `α⃗·c = −c cos(α + β) = c sin t`, so `β = π/2 + t − α` (clockwise); for a
//! counter-clockwise turn the geometry is mirrored across the line of motion (`α → π − α`,
//! `β = t − π/2 + α`). Otherwise they are `None`. With the eq-3 lever the exact bound for one
//! contact is [`crate::mechanics::distance::tip_lever_advance`]; equation 45 uses the
//! distance from the line of motion instead and is smaller for a slanted fence. The
//! simulator ([`crate::mechanics::simulate`]) settles it: for the paper's example it exceeds
//! equations 45 and 45 + 48 by about 3 % and stays under the exact bound (0.991 of it), so
//! equation 3's lever arm is the right one and the paper's closed forms are not upper bounds
//! for a slanted fence (they are for a head-on one, where they equal the exact bound).
//!
//! # Examples
//!
//! ```
//! use pushplan::mechanics::align::{align, guaranteed_advance};
//! use pushplan::{geometry::Part, Tolerances, Vec2};
//! let tol = Tolerances::default();
//! let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
//! let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
//! // The bottom edge's normal (270°) 10° away from the fence, head-on fence: one contact.
//! let al = align(&p, 280f64.to_radians(), 90f64.to_radians(), &tol).unwrap();
//! assert!((al.psi_final - 270f64.to_radians()).abs() < 1e-12);
//! assert_eq!(al.contacts.len(), 1);
//! let b = guaranteed_advance(&p, 280f64.to_radians(), 90f64.to_radians(), &tol).unwrap();
//! assert!(b.exact > 0.0 && b.paper_eq45.is_some());
//! ```

use std::f64::consts::{FRAC_PI_2, PI};

mod table;
pub use table::AdvanceTable;

use crate::error::MechanicsError;
use crate::geometry::Part;
use crate::mechanics::distance::{paper_eq45, paper_eq48, DiskFence};
use crate::mechanics::locus::{PushGeometry, Rotation};
use crate::{angle, tol, Tolerances, Vec2};

/// `ψ = α + π/2 − (θ − φ)`, normalized: the part-frame outward normal facing the fence for a
/// part at world orientation `theta`, fence moving along world direction `phi`, face at
/// `alpha` from the line of motion (module docs).
pub fn psi_facing_fence(theta: f64, phi: f64, alpha: f64) -> f64 {
    angle::normalize(alpha + FRAC_PI_2 - (theta - phi))
}

/// `θ' = φ + α + π/2 − ψ*`, normalized: the world orientation in which the part's edge with
/// outward normal `psi_final` lies flush against the fence.
pub fn orientation_after(psi_final: f64, phi: f64, alpha: f64) -> f64 {
    angle::normalize(phi + alpha + FRAC_PI_2 - psi_final)
}

/// One contact vertex and the range of `ψ` over which it touches the fence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPiece {
    /// Index into [`Part::hull`].
    pub hull_vertex: usize,
    /// Index into [`Part::vertices`].
    pub vertex: usize,
    /// `ψ` where the piece starts (unwrapped: `psi_to − psi_from` is the signed change).
    pub psi_from: f64,
    /// `ψ` where it ends.
    pub psi_to: f64,
}

/// Guaranteed fence advances for one push (lengths in the part's units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AdvanceBound {
    /// The exact bound: equation 3 with the COR locus of the circumscribed disk, integrated
    /// over the rotation contact vertex by contact vertex (module docs).
    pub exact: f64,
    /// A bound on the numerical error of `exact` (round-off of the closed form).
    pub error: f64,
    /// The paper's equation 45, when one vertex is the contact throughout; else `None`.
    pub paper_eq45: Option<f64>,
    /// Equation 45 plus the curvature correction of equation 48, same condition.
    pub paper_eq45_48: Option<f64>,
}

/// How a part aligns against a fence.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// The fence face angle `α` (radians).
    pub alpha: f64,
    /// The start `ψ`, normalized to `[0, 2π)`.
    pub psi_start: f64,
    /// The stable edge's outward normal, unwrapped so that `psi_final − psi_start` is the
    /// signed change of `ψ` (normalize it to compare with the push function).
    pub psi_final: f64,
    /// The rotation sense: [`Rotation::Cw`] (`ψ` increases), [`Rotation::Ccw`], or
    /// [`Rotation::Translation`] when an edge already lies flush (the part only translates).
    pub sense: Rotation,
    /// The part's rotation, radians, counter-clockwise positive: `−(psi_final − psi_start)`.
    pub rotation: f64,
    /// The contact vertices in order (empty when no rotation is needed).
    pub contacts: Vec<ContactPiece>,
    /// The stable hull edge reached (from `hull()[k]` to `hull()[k + 1]`).
    pub stable_edge: usize,
    /// The guaranteed advances.
    pub bound: AdvanceBound,
}

impl Alignment {
    /// The exact bound as a function of the rotation so far: `n + 1` points
    /// `(|rotation|, advance)` from the start to the stable edge (for plots), from the same
    /// closed form as [`AdvanceBound::exact`] on partial ranges.
    pub fn bound_trace(&self, part: &Part, n: usize) -> Vec<(f64, f64)> {
        let h = part.hull();
        let a = part.radius();
        let total = self.rotation.abs();
        let n = n.max(1);
        let mut out = Vec::with_capacity(n + 1);
        for j in 0..=n {
            let target = total * j as f64 / n as f64;
            let (mut done, mut x) = (0.0, 0.0);
            for p in &self.contacts {
                let len = (p.psi_to - p.psi_from).abs();
                let take = len.min(target - done);
                if take <= 0.0 {
                    break;
                }
                let t0 = t_of(h[p.hull_vertex], p.psi_from, self.sense);
                x += piece_integral(h[p.hull_vertex].norm(), a, t0, t0 + take).0;
                done += len;
            }
            out.push((target, x / self.alpha.sin()));
        }
        out
    }
}

/// The exact bound of the disk geometry as a function of the rotation, `n + 1` points
/// `(β − β₀, advance)` (see [`disk_exact_bound`]).
pub fn disk_bound_trace(g: &DiskFence, beta_from: f64, beta_to: f64, n: usize) -> Vec<(f64, f64)> {
    let n = n.max(1);
    let t0 = g.alpha + beta_from - FRAC_PI_2;
    (0..=n)
        .map(|j| {
            let d = (beta_to - beta_from) * j as f64 / n as f64;
            (d, piece_integral(g.c, g.a, t0, t0 + d).0 / g.alpha.sin())
        })
        .collect()
}

fn check_alpha(alpha: f64, tol: &Tolerances) -> Result<(), MechanicsError> {
    if !(alpha.is_finite() && alpha > tol.angle && alpha < PI - tol.angle) {
        return Err(MechanicsError::InvalidParameter {
            name: "fence angle",
            requirement: "strictly between 0 and 180 degrees",
            value: alpha,
        });
    }
    Ok(())
}

fn unstable_start(psi: f64) -> MechanicsError {
    MechanicsError::InvalidParameter {
        name: "orientation",
        requirement:
            "not at an unstable equilibrium (a hull vertex pointing straight at the fence)",
        value: psi,
    }
}

use crate::geometry::hull::edge_normal;

/// `ρ'` of vertex `v` at `ψ`: `v·u⊥(ψ)`.
fn slope(v: Vec2, psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    -v.x * s + v.y * c
}

/// The walk of the module docs on a counter-clockwise hull about the CM.
struct Walk {
    psi_start: f64,
    psi_final: f64,
    sense: Rotation,
    /// `(hull vertex, psi_from, psi_to)`.
    pieces: Vec<(usize, f64, f64)>,
    stable_edge: usize,
}

fn walk(h: &[Vec2], psi: f64, tol: &Tolerances) -> Result<Walk, MechanicsError> {
    let m = h.len();
    let psi = angle::normalize(psi);
    let u = angle::unit(psi);
    let i = (0..m)
        .max_by(|&p, &q| h[p].dot(&u).total_cmp(&h[q].dot(&u)))
        .expect("a hull has vertices");
    let prev = (i + m - 1) % m;
    // Start: (vertex, ψ, sense), or a flush stable edge.
    let flush =
        |e: usize, nu: f64| -> Result<Result<(usize, f64, Rotation), usize>, MechanicsError> {
            let (l, r) = (h[e], h[(e + 1) % m]);
            let (sl, sr) = (slope(l, nu), slope(r, nu));
            let eps = tol.angle * l.norm().max(r.norm());
            if sl < 0.0 && sr > 0.0 {
                Ok(Err(e))
            } else if sr < -eps {
                Ok(Ok(((e + 1) % m, nu, Rotation::Cw)))
            } else if sl > eps {
                Ok(Ok((e, nu, Rotation::Ccw)))
            } else {
                Err(unstable_start(psi))
            }
        };
    let nu_i = edge_normal(h, i);
    let nu_p = edge_normal(h, prev);
    let start = if angle::diff(psi, nu_i).abs() <= tol.angle {
        flush(i, nu_i)?
    } else if angle::diff(psi, nu_p).abs() <= tol.angle {
        flush(prev, nu_p)?
    } else {
        let gamma = h[i].y.atan2(h[i].x);
        if angle::diff(psi, gamma).abs() <= tol.angle {
            return Err(unstable_start(psi));
        }
        let s = slope(h[i], psi);
        Ok((i, psi, if s < 0.0 { Rotation::Cw } else { Rotation::Ccw }))
    };
    let (mut v, psi0, sense) = match start {
        Err(edge) => {
            return Ok(Walk {
                psi_start: psi,
                psi_final: psi,
                sense: Rotation::Translation,
                pieces: Vec::new(),
                stable_edge: edge,
            })
        }
        Ok(s) => s,
    };
    // Unwrap ψ0 next to psi (a flush start may have snapped across 0).
    let psi0 = psi + angle::diff(psi0, psi);
    let mut cur = psi0;
    let mut pieces = Vec::new();
    for _ in 0..=m {
        if sense == Rotation::Cw {
            let nu = edge_normal(h, v);
            let to = cur + angle::normalize(nu - cur);
            pieces.push((v, cur, to));
            let next = (v + 1) % m;
            if slope(h[next], nu) > 0.0 {
                return Ok(Walk {
                    psi_start: psi,
                    psi_final: to,
                    sense,
                    pieces,
                    stable_edge: v,
                });
            }
            v = next;
            cur = to;
        } else {
            let e = (v + m - 1) % m;
            let nu = edge_normal(h, e);
            let to = cur - angle::normalize(cur - nu);
            pieces.push((v, cur, to));
            if slope(h[e], nu) < 0.0 {
                return Ok(Walk {
                    psi_start: psi,
                    psi_final: to,
                    sense,
                    pieces,
                    stable_edge: e,
                });
            }
            v = e;
            cur = to;
        }
    }
    Err(MechanicsError::NoConvergence {
        solver: "contact walk",
        reason: "no stable edge after a full turn".into(),
    })
}

/// `t` of the module docs: the angle of the contact from the fence normal, in `(0, π/2)`
/// on a piece (clockwise: `ψ − γ`; counter-clockwise: `γ − ψ`).
fn t_of(v: Vec2, psi: f64, sense: Rotation) -> f64 {
    let gamma = v.y.atan2(v.x);
    let t = match sense {
        Rotation::Ccw => gamma - psi,
        _ => psi - gamma,
    };
    angle::normalize_signed(t)
}

/// `∫ (R sin t + a²/(R sin t)) dt` from `t0` to `t1` and the sum of the terms' magnitudes.
fn piece_integral(r: f64, a: f64, t0: f64, t1: f64) -> (f64, f64) {
    let lin = r * (t0.cos() - t1.cos());
    let log = a * a / r * ((0.5 * t1).tan() / (0.5 * t0).tan()).ln();
    (lin + log, lin.abs() + log.abs() + r + a * a / r)
}

/// The exact bound of a walk and its round-off estimate: `(exact, error)`.
fn exact_of(h: &[Vec2], a: f64, alpha: f64, w: &Walk) -> (f64, f64) {
    let sa = alpha.sin();
    let (mut total, mut mag) = (0.0, 0.0);
    for &(v, from, to) in &w.pieces {
        let t0 = t_of(h[v], from, w.sense);
        let t1 = t0 + (to - from).abs();
        let (x, m) = piece_integral(h[v].norm(), a, t0, t1);
        total += x;
        mag += m;
    }
    (total / sa, tol::ADVANCE_ROUND_OFF * mag / sa)
}

fn bound_of(h: &[Vec2], a: f64, alpha: f64, w: &Walk) -> Result<AdvanceBound, MechanicsError> {
    let (exact, error) = exact_of(h, a, alpha, w);
    let (mut eq45, mut eq45_48) = (None, None);
    if let [(v, from, to)] = w.pieces[..] {
        let t0 = t_of(h[v], from, w.sense);
        let t1 = t0 + (to - from).abs();
        let (alpha_p, shift) = match w.sense {
            Rotation::Ccw => (PI - alpha, alpha - FRAC_PI_2),
            _ => (alpha, FRAC_PI_2 - alpha),
        };
        let g = DiskFence::new(a, h[v].norm(), alpha_p)?;
        let e45 = paper_eq45(&g, t0 + shift, t1 + shift)?;
        let e48 = paper_eq48(&g, t0 + shift, t1 + shift)?;
        eq45 = Some(e45);
        eq45_48 = Some(e45 + e48);
    }
    Ok(AdvanceBound {
        exact,
        error,
        paper_eq45: eq45,
        paper_eq45_48: eq45_48,
    })
}

/// The alignment of `part` whose part-frame outward normal `psi_start` faces a fence with face
/// angle `alpha` (module docs).
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] when `alpha ∉ (0, π)`, `psi_start` is not finite, or
/// the start is an unstable equilibrium (within `tol.angle` of a vertex pointing straight at
/// the fence, where the push function is undefined and the bound infinite).
pub fn align(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<Alignment, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    let bound = bound_of(h, part.radius(), alpha, &w)?;
    let idx = part.hull_indices();
    Ok(Alignment {
        alpha,
        psi_start: w.psi_start,
        psi_final: w.psi_final,
        sense: w.sense,
        rotation: -(w.psi_final - w.psi_start),
        contacts: w
            .pieces
            .iter()
            .map(|&(v, from, to)| ContactPiece {
                hull_vertex: v,
                vertex: idx[v],
                psi_from: from,
                psi_to: to,
            })
            .collect(),
        stable_edge: w.stable_edge,
        bound,
    })
}

/// Checks the fence angle and the start, then walks the contacts.
fn checked_walk(
    h: &[Vec2],
    psi: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<Walk, MechanicsError> {
    check_alpha(alpha, tol)?;
    check_psi(psi)?;
    walk(h, psi, tol)
}

fn check_psi(psi: f64) -> Result<(), MechanicsError> {
    if !psi.is_finite() {
        return Err(MechanicsError::InvalidParameter {
            name: "orientation",
            requirement: "finite",
            value: psi,
        });
    }
    Ok(())
}

/// The guaranteed fence advance for one push: `psi_start` is the part-frame direction of the
/// outward normal facing the fence (the push function's argument; [`psi_facing_fence`] for a
/// world pose), `alpha` the fence face angle from its line of motion (`π/2`: head-on). Cheap
/// (no allocation beyond the contact list; a few microseconds): meant for planners, which call
/// it for every step. For a whole capture interval of starts use [`worst_advance_over`].
///
/// # Errors
///
/// As [`align`].
pub fn guaranteed_advance(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<AdvanceBound, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    bound_of(h, part.radius(), alpha, &w)
}

/// The exact bound alone, and where the push ends: `(bound.exact, ψ_final)` of [`align`]
/// (`ψ_final` unwrapped as in [`Alignment::psi_final`]), without the paper's closed forms or
/// the contact list. The planners call it for every orientation of every candidate step.
///
/// # Errors
///
/// As [`align`].
pub fn exact_advance(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<(f64, f64), MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    Ok((exact_of(h, part.radius(), alpha, &w).0, w.psi_final))
}

/// The exact bound of the part of the push from `psi_start` until the normal `until` faces
/// the fence (radians, any unwrapping), or `None` when the contact walk stops at a stable
/// edge (or turns past its start) before it gets there.
///
/// The bound of a push onto a *knife edge* (see [`crate::action::robust`]): an edge that
/// may be stable on the part as made, or not (a CM over its end vertex, a well too shallow
/// to count). [`exact_advance`] walks past such an edge when its nominal well is missing,
/// and the part as made may stop there instead; the travel that guarantees it has reached
/// the edge (or gone past it) is this partial walk's.
///
/// # Errors
///
/// As [`align`].
pub fn exact_advance_until(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    until: f64,
    tol: &Tolerances,
) -> Result<Option<f64>, MechanicsError> {
    let h = part.hull();
    let w = checked_walk(h, psi_start, alpha, tol)?;
    let near = |x: f64| angle::diff(x, until).abs() <= 64.0 * tol.angle;
    if near(w.psi_start) && w.pieces.is_empty() {
        return Ok(Some(0.0));
    }
    for (k, &(_, from, to)) in w.pieces.iter().enumerate() {
        let lo = from.min(to);
        let hi = from.max(to);
        // `until` unwrapped next to the piece.
        let u = from + angle::diff(until, from);
        let inside = u >= lo - 64.0 * tol.angle && u <= hi + 64.0 * tol.angle;
        if inside {
            let mut pieces = w.pieces[..k].to_vec();
            let (v, from, _) = w.pieces[k];
            if (u - from).abs() > 0.0 {
                pieces.push((v, from, u));
            }
            let partial = Walk {
                psi_start: w.psi_start,
                psi_final: u,
                sense: w.sense,
                pieces,
                stable_edge: w.stable_edge,
            };
            return Ok(Some(exact_of(h, part.radius(), alpha, &partial).0));
        }
    }
    Ok(None)
}

/// The largest exact bound over every start `ψ ∈ [psi_lo, psi_hi]` (one push-function step:
/// both ends must settle on the same stable edge). The advance grows with the distance from
/// the stable edge on either side, so the largest is at one of the two ends; it is infinite
/// at a step's breakpoints, so pass an interval strictly inside the step.
///
/// # Errors
///
/// As [`align`], and [`MechanicsError::InvalidParameter`] when the ends settle on different
/// stable edges.
pub fn worst_advance_over(
    part: &Part,
    psi_lo: f64,
    psi_hi: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<f64, MechanicsError> {
    let lo = align(part, psi_lo, alpha, tol)?;
    let hi = align(part, psi_hi, alpha, tol)?;
    if lo.stable_edge != hi.stable_edge {
        return Err(MechanicsError::InvalidParameter {
            name: "orientation interval",
            requirement: "inside one push-function step (both ends reach one stable edge)",
            value: psi_hi,
        });
    }
    Ok(lo.bound.exact.max(hi.bound.exact))
}

/// The exact bound for the paper's disk geometry ([`DiskFence`], one corner at distance `c`,
/// `β` from `beta_from` to `beta_to`, clockwise): `(1/sin α) ∫ (k + a²/k) dβ` with
/// `k = −c cos(α + β)` when `k ≤ a` (the tip), `k + a` beyond (the rim), in closed form.
///
/// # Errors
///
/// As [`paper_eq45`], and [`MechanicsError::InvalidParameter`] when `c > a`.
pub fn disk_exact_bound(
    g: &DiskFence,
    beta_from: f64,
    beta_to: f64,
) -> Result<AdvanceBound, MechanicsError> {
    let e45 = paper_eq45(g, beta_from, beta_to)?;
    let e48 = paper_eq48(g, beta_from, beta_to)?;
    if g.c > g.a {
        return Err(MechanicsError::InvalidParameter {
            name: "contact distance",
            requirement: "at most the radius (the contact lies in the circumscribed disk)",
            value: g.c,
        });
    }
    // k = c sin t with t = α + β − π/2 ∈ (0, π).
    let t0 = g.alpha + beta_from - FRAC_PI_2;
    let t1 = g.alpha + beta_to - FRAC_PI_2;
    let (x, m) = piece_integral(g.c, g.a, t0, t1);
    let sa = g.alpha.sin();
    Ok(AdvanceBound {
        exact: x / sa,
        error: tol::ADVANCE_ROUND_OFF * m / sa,
        paper_eq45: Some(e45),
        paper_eq45_48: Some(e45 + e48),
    })
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n <= 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < tol::GAUSS_LEGENDRE_NODE {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// The exact bound integrated independently of the closed form: Gauss–Legendre quadrature
/// (`nodes` and `2·nodes` points per contact piece) of the locus engine's largest lever arm
/// ([`PushGeometry::slowest_rotation`], the support function of the computed boundary), with
/// the contact and `α` in the paper frame at every node. Returns `(value, error estimate)`,
/// the estimate being the difference of the two rules. Slow (a boundary per node): for tests
/// and checks.
///
/// # Errors
///
/// As [`align`], and the locus engine's errors.
pub fn exact_bound_by_locus(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    nodes: usize,
    tol: &Tolerances,
) -> Result<(f64, f64), MechanicsError> {
    let al = align(part, psi_start, alpha, tol)?;
    let h = part.hull();
    let a = part.radius();
    let lever = |v: Vec2, psi: f64| -> Result<f64, MechanicsError> {
        // Paper frame: Θ = α + π/2 − ψ, contact R(Θ) v.
        let th = alpha + FRAC_PI_2 - psi;
        let (s, c) = th.sin_cos();
        let cp = Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y);
        let g = PushGeometry::new(a, cp, alpha)?;
        Ok(g.slowest_rotation(tol)?
            .map_or(f64::INFINITY, |s| s.lever_arm))
    };
    let rule = |n: usize| -> Result<f64, MechanicsError> {
        let gl = gauss_legendre(n);
        let mut total = 0.0;
        for p in &al.contacts {
            let (mid, half) = (
                0.5 * (p.psi_from + p.psi_to),
                0.5 * (p.psi_to - p.psi_from).abs(),
            );
            let sign = (p.psi_to - p.psi_from).signum();
            for &(x, wt) in &gl {
                total += wt * half * lever(h[p.hull_vertex], mid + sign * half * x)?;
            }
        }
        Ok(total / alpha.sin())
    };
    let coarse = rule(nodes)?;
    let fine = rule(2 * nodes)?;
    Ok((fine, (fine - coarse).abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::distance::tip_lever_advance;
    use crate::mechanics::push::push_function;
    use approx::assert_relative_eq;
    use std::f64::consts::TAU;

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    fn rect() -> Part {
        part(&[(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)])
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1, 2, 5, 8] {
            let gl = gauss_legendre(n);
            let s: f64 = gl.iter().map(|(_, w)| w).sum();
            assert_relative_eq!(s, 2.0, epsilon = 1e-13);
            let deg = 2 * n - 1;
            let v: f64 = gl.iter().map(|(x, w)| w * x.powi(deg as i32 - 1)).sum();
            // ∫ x^(deg−1) over [−1, 1] (deg−1 even).
            assert_relative_eq!(v, 2.0 / deg as f64, epsilon = 1e-13);
        }
    }

    #[test]
    fn rectangle_settles_on_the_nearest_long_edge_clockwise_when_psi_is_past_its_normal() {
        let tol = Tolerances::default();
        let p = rect();
        // ψ = 260°: 10° before the bottom normal: ψ must increase: clockwise.
        let al = align(&p, 260f64.to_radians(), FRAC_PI_2, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Cw);
        assert_relative_eq!(al.psi_final, 270f64.to_radians(), epsilon = 1e-12);
        assert_relative_eq!(al.rotation, -10f64.to_radians(), epsilon = 1e-12);
        let al = align(&p, 280f64.to_radians(), FRAC_PI_2, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Ccw);
        assert_relative_eq!(al.rotation, 10f64.to_radians(), epsilon = 1e-12);
        // Already flush: no rotation, zero advance.
        let al = align(&p, 270f64.to_radians(), 1.0, &tol).unwrap();
        assert_eq!(al.sense, Rotation::Translation);
        assert_eq!(al.bound.exact, 0.0);
        // At the corner's direction: unstable, an error.
        let corner = (-10.0f64).atan2(20.0);
        assert!(align(&p, corner, FRAC_PI_2, &tol).is_err());
        assert!(align(&p, 1.0, 0.0, &tol).is_err());
        assert!(align(&p, f64::NAN, 1.0, &tol).is_err());
    }

    #[test]
    fn contact_in_the_paper_frame_is_c_minus_cos_beta_sin_beta() {
        // The β mapping used for equation 45, against the paper-frame contact R(Θ) h.
        let tol = Tolerances::default();
        let p = rect();
        for (psi_deg, alpha_deg) in [(262.0, 90.0), (262.0, 70.0), (278.0, 70.0), (275.0, 120.0)] {
            let psi: f64 = f64::to_radians(psi_deg);
            let alpha = f64::to_radians(alpha_deg);
            let w = walk(p.hull(), psi, &tol).unwrap();
            let (v, from, _) = w.pieces[0];
            let h = p.hull()[v];
            let th = alpha + FRAC_PI_2 - from;
            let mut c = Vec2::new(
                th.cos() * h.x - th.sin() * h.y,
                th.sin() * h.x + th.cos() * h.y,
            );
            let mut al = alpha;
            if w.sense == Rotation::Ccw {
                c.y = -c.y;
                al = PI - alpha;
            }
            // The contact is the paper frame's min of n·p: check the facing normal.
            let t = t_of(h, from, w.sense);
            let beta = match w.sense {
                Rotation::Ccw => t + alpha - FRAC_PI_2,
                _ => t + FRAC_PI_2 - alpha,
            };
            let r = h.norm();
            assert_relative_eq!(c.x, -r * beta.cos(), epsilon = 1e-9);
            assert_relative_eq!(c.y, r * beta.sin(), epsilon = 1e-9);
            assert!(angle::unit(al).dot(&c) > 0.0);
        }
    }

    #[test]
    fn one_contact_bound_is_the_tip_lever_closed_form_of_distance_rs() {
        let tol = Tolerances::default();
        let p = rect();
        for alpha_deg in [50.0f64, 70.0, 90.0, 130.0] {
            let alpha = alpha_deg.to_radians();
            for psi_deg in [255.0f64, 265.0, 275.0, 290.0] {
                let al = align(&p, psi_deg.to_radians(), alpha, &tol).unwrap();
                assert_eq!(al.contacts.len(), 1);
                let v = p.hull()[al.contacts[0].hull_vertex];
                let t0 = t_of(v, al.contacts[0].psi_from, al.sense);
                let t1 = t0 + al.rotation.abs();
                let (ap, shift) = match al.sense {
                    Rotation::Ccw => (PI - alpha, alpha - FRAC_PI_2),
                    _ => (alpha, FRAC_PI_2 - alpha),
                };
                let g = DiskFence::new(p.radius(), v.norm(), ap).unwrap();
                let tip = tip_lever_advance(&g, t0 + shift, t1 + shift).unwrap();
                assert_relative_eq!(al.bound.exact, tip, max_relative = 1e-10);
                if alpha_deg == 90.0 {
                    assert_relative_eq!(
                        al.bound.paper_eq45.unwrap(),
                        al.bound.exact,
                        max_relative = 1e-10
                    );
                }
                assert!(al.bound.error < 1e-12 * al.bound.exact.max(1.0));
            }
        }
    }

    #[test]
    fn closed_form_matches_gauss_quadrature_of_the_locus_engine() {
        let tol = Tolerances::default();
        let p = part(&[
            (0.0, 0.0),
            (50.0, 0.0),
            (60.0, 15.0),
            (20.0, 30.0),
            (-5.0, 12.0),
        ]);
        for (psi, alpha) in [(0.3, 1.2), (2.0, FRAC_PI_2), (4.0, 2.2), (5.5, 0.8)] {
            let al = align(&p, psi, alpha, &tol).unwrap();
            if al.sense == Rotation::Translation {
                continue;
            }
            let (q, err) = exact_bound_by_locus(&p, psi, alpha, 6, &tol).unwrap();
            assert!(
                (q - al.bound.exact).abs() <= 10.0 * err + 1e-6 * al.bound.exact,
                "ψ {psi} α {alpha}: closed {} vs quadrature {q} ± {err}",
                al.bound.exact
            );
        }
    }

    #[test]
    fn walk_ends_where_the_push_function_says() {
        let tol = Tolerances::default();
        let p = part(&[
            (0.0, 0.0),
            (50.0, 0.0),
            (60.0, 15.0),
            (20.0, 30.0),
            (-5.0, 12.0),
        ]);
        let f = push_function(&p, &tol);
        for i in 0..720 {
            let psi = (i as f64 + 0.37) * TAU / 720.0;
            let (Ok(al), Some(r)) = (align(&p, psi, 1.0, &tol), f.eval(psi, tol.angle)) else {
                continue;
            };
            assert!(
                angle::diff(al.psi_final, r).abs() < 1e-9,
                "ψ {psi}: walk {} vs push {r}",
                al.psi_final
            );
        }
    }
}
