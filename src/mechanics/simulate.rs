//! A quasi-static simulator of a part pushed by a straight frictionless fence, independent of
//! the lever-arm formulas: it settles equation 3 against equations 44–48.
//!
//! # The model
//!
//! Paper frame ([`crate::mechanics::align`]): the fence moves along `+x`, its face at angle
//! `α`, normal into the part `n⃗ = (sin α, −cos α)`; the fence is the line `n⃗·q = d`, and an
//! advance `X` of the fence raises `d` by `X sin α`. State: the part's CM position `P`, its
//! orientation `Θ`, the fence offset `d` and the contact vertex. Each step:
//!
//! 1. the COR of the support for the current contact and face (the energy minimum of
//!    equation 8, [`crate::mechanics::cor::cor_from`], warm-started), computed in the
//!    body frame (edge angle `α − Θ`; the energy is rotation invariant) and extrapolated to the
//!    middle of the step from the previous step's COR (Adams–Bashforth 2; a contact switch
//!    restarts it), which makes the scheme second order in the step;
//! 2. the part is rotated by `dθ` about that COR, in the sense of the contact force's torque
//!    (clockwise when `α⃗·c > 0`), the sense in which the contact moves away from the fence;
//! 3. the fence is advanced geometrically just enough to touch the part again,
//!    `d' = min over hull vertices of n⃗·p`; the advance accumulates `(d' − d)/sin α`.
//!
//! No lever arm appears: the advance is the fence's geometric catch-up. A step is clamped so
//! that it ends exactly when the hull edge ahead of the contact lies flush; if the next vertex
//! turns the part the same way the contact moves on to it, else the edge is stable and the
//! simulation ends. The paper's disk geometry ([`simulate_disk`]) has a single contact point
//! and ends after a given rotation.
//!
//! # Step-size tolerance
//!
//! The scheme is second order: halving the step changes the advance by about a quarter of the
//! remaining error. The tests check that halving a step of 1/200 of the rotation changes the
//! advance by less than `1e-4` relative ([`STEP_TOLERANCE`]), and the default step
//! ([`SimOptions::default`], 1/400 of a radian at most) is well inside it.
//!
//! # Outcome for the paper's example (tests/it/align_sim.rs)
//!
//! `α = 70°`, `c = 0.8125a`, `β` from 40° to 60°: equation 45 gives `1.0543a` (the paper's
//! 1.054a), 45 + 48 `1.0559a`, equation 3 with the tip of the disk's locus (pushplan's
//! `bound.exact`) `1.0994a`. Simulated with 2,000 random tripods and 2,000 rim tripods in the
//! disk, the largest advance is `1.0892a`; with 720 diametral dipods `1.0898a`. So:
//!
//! - **the paper's "upper bound" does not hold for a slanted fence**: the simulation exceeds
//!   equation 45 (by 3.4 %) and equation 45 + 48 (by 3.2 %);
//! - the simulation stays under `bound.exact`, and the worst dipod reaches 0.991 of it:
//!   **the simulation confirms equation 3's lever arm `α⃗·(c − r)/sin α`**, not the distance
//!   of the COR from the line of motion that equations 44–48 use (the two agree head-on).
//!
//! # Tightness
//!
//! The bound is reached only by a support whose COR sits at the locus tip for the whole
//! rotation; a fixed support can do that at one instant. Disk, head-on, `c = 0.6a`, `β` from
//! 0.2 to 0.9 rad (40° of rotation): the worst of 720 diametral dipods reaches 0.964 of the
//! bound; the paper's example (20°): 0.991. For random convex parts (3–8 vertices, random
//! orientation, push and fence angles, supports inside the part's own polygon: its corner
//! tripods, random tripods and corner 4-point supports, 1,000 a case) the simulated maximum
//! over the bound ranges from about 0.44 to 0.78 (median about 0.70, printed by the test):
//! the disk bounds the polygon's locus with room to spare. The rectangle at 20° from flush,
//! whose corners lie on the circumscribed disk, reaches 0.966 with corner supports.

use crate::math::Vec2;
use crate::mechanics::cor::cor_from;
use crate::mechanics::distance::DiskFence;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::step::StepFunction;
use crate::mechanics::support::Support;
use crate::tol::Tolerances;
use crate::{angle, tol};
use std::f64::consts::{FRAC_PI_2, PI};

/// Relative change of the advance allowed when the step is halved (from 1/200 of the
/// rotation), checked by the tests ([`tol::SIMULATION_STEP`]).
pub const STEP_TOLERANCE: f64 = tol::SIMULATION_STEP;

/// Simulation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Largest rotation per step (radians).
    pub max_step: f64,
    /// Record `(|rotation|, advance)` after every step.
    pub record: bool,
}

impl Default for SimOptions {
    /// `max_step = 1/400` rad, no trace.
    fn default() -> Self {
        Self {
            max_step: 1.0 / 400.0,
            record: false,
        }
    }
}

/// When a simulation ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// When a stable edge lies flush (a part).
    StableEdge,
    /// After this much rotation (radians, > 0; the disk geometry).
    Rotation(f64),
}

/// The outcome of a simulated push.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The fence advance (length).
    pub advance: f64,
    /// The part's rotation, radians, counter-clockwise positive.
    pub rotation: f64,
    /// The final paper-frame orientation `Θ` (unwrapped: start + rotation).
    pub final_orientation: f64,
    /// The CM's final position, paper frame, relative to its start.
    pub final_position: Vec2,
    /// The contact vertices in order (indices into the body's vertices).
    pub contacts: Vec<usize>,
    /// The number of steps.
    pub steps: usize,
    /// `(|rotation|, advance)` after every step, when recorded (starts with `(0, 0)`).
    pub trace: Vec<(f64, f64)>,
}

fn rot(v: Vec2, c: f64, s: f64) -> Vec2 {
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn bad(name: &'static str, requirement: &'static str, value: f64) -> MechanicsError {
    MechanicsError::InvalidParameter {
        name,
        requirement,
        value,
    }
}

/// Simulates a push of a body whose contact candidates are `body` (the convex hull about the
/// CM, counter-clockwise, in the body frame; a single point for the disk geometry), supported
/// by `support` (body frame), starting at paper-frame orientation `theta0` against a fence at
/// face angle `alpha`. The fence starts touching the body.
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] for a bad angle or step, an empty body, a stop by
/// stable edge with fewer than 3 vertices, a start at an unstable equilibrium (the contact's
/// torque vanishes); the COR solver's errors; [`MechanicsError::NoConvergence`] if the
/// stable edge is not reached within the step budget.
pub fn simulate(
    body: &[Vec2],
    support: &Support,
    theta0: f64,
    alpha: f64,
    stop: Stop,
    opts: &SimOptions,
    tol: &Tolerances,
) -> Result<Simulation, MechanicsError> {
    if !(alpha.is_finite() && alpha > 0.0 && alpha < std::f64::consts::PI) {
        return Err(bad(
            "fence angle",
            "strictly between 0 and 180 degrees",
            alpha,
        ));
    }
    if !(opts.max_step.is_finite() && opts.max_step > 0.0) {
        return Err(bad("step", "finite and positive", opts.max_step));
    }
    if !theta0.is_finite() {
        return Err(bad("orientation", "finite", theta0));
    }
    let m = body.len();
    if m == 0 || (stop == Stop::StableEdge && m < 3) {
        return Err(bad(
            "body vertices",
            "at least 3 to stop on a stable edge",
            m as f64,
        ));
    }
    let total = match stop {
        Stop::Rotation(r) if !(r.is_finite() && r >= 0.0) => {
            return Err(bad("rotation", "finite and non-negative", r))
        }
        Stop::Rotation(r) => r,
        Stop::StableEdge => f64::INFINITY,
    };
    let scale = body.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let eps = tol.length * scale;
    let n = Vec2::new(alpha.sin(), -alpha.cos());
    // Paper-frame α⃗·c of body vertex j at orientation Θ: u(α − Θ)·h_j.
    let adc = |j: usize, th: f64| angle::unit(alpha - th).dot(&body[j]);
    let touch = |p: Vec2, th: f64| -> f64 {
        let (s, c) = th.sin_cos();
        body.iter()
            .map(|v| n.dot(&(p + rot(*v, c, s))))
            .fold(f64::INFINITY, f64::min)
    };
    let mut th = theta0;
    let mut p = Vec2::zeros();
    let mut d = touch(p, th);
    // First contact: the vertex (or flush edge) minimizing n·p.
    let (s0, c0) = th.sin_cos();
    let heights: Vec<f64> = body.iter().map(|v| n.dot(&rot(*v, c0, s0))).collect();
    let close: Vec<usize> = (0..m).filter(|&j| heights[j] <= d + eps).collect();
    let sense_of = |j: usize, th: f64| -> f64 {
        let k = adc(j, th);
        if k > 0.0 {
            -1.0
        } else if k < 0.0 {
            1.0
        } else {
            0.0
        }
    };
    let mut i;
    let sense;
    let mut out = Simulation {
        advance: 0.0,
        rotation: 0.0,
        final_orientation: th,
        final_position: Vec2::zeros(),
        contacts: Vec::new(),
        steps: 0,
        trace: Vec::new(),
    };
    if opts.record {
        out.trace.push((0.0, 0.0));
    }
    match close[..] {
        [j] => {
            i = j;
            sense = sense_of(j, th);
        }
        [j, l] if m >= 3 => {
            // An edge lies flush: order it along the hull (from `e` to `e + 1`).
            let (e, f) = if (j + 1) % m == l { (j, l) } else { (l, j) };
            let (se, sf) = (sense_of(e, th), sense_of(f, th));
            if se * sf < 0.0 {
                // The two ends turn the part opposite ways: the CM projects inside the edge,
                // a stable edge already flush (either order along the hull).
                return Ok(out);
            }
            if sf < 0.0 || (se < 0.0 && sf <= 0.0) {
                i = f;
                sense = -1.0;
            } else {
                i = e;
                sense = 1.0;
            }
        }
        _ => {
            return Err(bad(
                "orientation",
                "a start with one contact vertex or one flush edge",
                theta0,
            ))
        }
    }
    if sense == 0.0 {
        return Err(bad(
            "orientation",
            "not at an unstable equilibrium (a vertex pointing straight at the fence)",
            theta0,
        ));
    }
    out.contacts.push(i);
    // Rotation left until the edge ahead of contact `i` lies flush.
    let to_flush = |i: usize, sense: f64, th: f64| -> f64 {
        if m < 3 {
            return f64::INFINITY;
        }
        let e = if sense < 0.0 { i } else { (i + m - 1) % m };
        let dv = body[(e + 1) % m] - body[e];
        let nu = dv.y.atan2(dv.x) - FRAC_PI_2;
        let psi = alpha + FRAC_PI_2 - th;
        if sense < 0.0 {
            angle::normalize(nu - psi)
        } else {
            angle::normalize(psi - nu)
        }
    };
    let mut left_flush = to_flush(i, sense, th);
    let mut turned = 0.0;
    let mut prev: Option<(Vec2, f64)> = None; // previous COR (body) and its step
    let mut start: Option<Vec2> = None;
    let budget = ((total.min(std::f64::consts::TAU * 2.0) / opts.max_step).ceil() as usize)
        .saturating_mul(2)
        + 4 * m
        + 16;
    for _ in 0..budget {
        let left_total = total - turned;
        let hit = left_flush <= left_total;
        let left = if hit { left_flush } else { left_total };
        if left <= 0.0 && !hit {
            break;
        }
        let dth = opts.max_step.min(left.max(0.0));
        let reached = dth >= left;
        if dth > 0.0 {
            let sol = cor_from(support, body[i], alpha - th, start, tol)?;
            let Some(r) = sol.cor else {
                return Err(bad(
                    "orientation",
                    "a contact whose force has a torque about the CM",
                    th,
                ));
            };
            start = Some(r);
            let r_use = match prev {
                Some((rp, hp)) => r + (r - rp) * (0.5 * dth / hp),
                None => r,
            };
            prev = Some((r, dth));
            let (s, c) = th.sin_cos();
            let pc = p + rot(r_use, c, s);
            let (ds, dc) = (sense * dth).sin_cos();
            p = pc + rot(p - pc, dc, ds);
            th += sense * dth;
            turned += dth;
            let d1 = touch(p, th);
            out.advance += (d1 - d) / alpha.sin();
            d = d1;
            out.steps += 1;
            if opts.record {
                out.trace.push((turned, out.advance));
            }
        }
        if reached && hit {
            // The edge ahead is flush: move on or stop.
            let next = if sense < 0.0 {
                (i + 1) % m
            } else {
                (i + m - 1) % m
            };
            if sense_of(next, th) * sense > 0.0 {
                i = next;
                out.contacts.push(i);
                left_flush = to_flush(i, sense, th);
                prev = None;
                start = None;
                continue;
            }
            out.rotation = sense * turned;
            out.final_orientation = th;
            out.final_position = p;
            return Ok(out);
        }
        if reached {
            break;
        }
        left_flush -= dth;
    }
    if stop == Stop::StableEdge || turned < total * (1.0 - tol::SIMULATION_ROTATION_SHORTFALL) {
        return Err(MechanicsError::NoConvergence {
            solver: "alignment simulator",
            reason: format!("no stable edge after {} steps", out.steps),
        });
    }
    out.rotation = sense * turned;
    out.final_orientation = th;
    out.final_position = p;
    Ok(out)
}

/// Simulates the push of a part (hull about the CM, counter-clockwise, part frame) whose
/// outward normal `psi_start` faces a fence with face angle `alpha`, until its stable edge is
/// flush (`Θ₀ = α + π/2 − ψ`).
///
/// # Errors
///
/// As [`simulate`].
pub fn simulate_part(
    hull: &[Vec2],
    support: &Support,
    psi_start: f64,
    alpha: f64,
    opts: &SimOptions,
    tol: &Tolerances,
) -> Result<Simulation, MechanicsError> {
    simulate(
        hull,
        support,
        alpha + FRAC_PI_2 - psi_start,
        alpha,
        Stop::StableEdge,
        opts,
        tol,
    )
}

/// Simulates the paper's disk geometry: one corner at distance `c` in the paper frame at
/// `c (−cos β, sin β)`, `β` from `beta_from` to `beta_to` (clockwise), support in the body
/// frame (the paper frame at the start).
///
/// # Errors
///
/// As [`simulate`], and [`MechanicsError::InvalidParameter`] for a reversed range or one
/// that does not turn clockwise throughout.
pub fn simulate_disk(
    g: &DiskFence,
    beta_from: f64,
    beta_to: f64,
    support: &Support,
    opts: &SimOptions,
    tol: &Tolerances,
) -> Result<Simulation, MechanicsError> {
    // Reuse the range check of the closed forms.
    crate::mechanics::distance::paper_eq45(g, beta_from, beta_to)?;
    let c = g.c * Vec2::new(-beta_from.cos(), beta_from.sin());
    simulate(
        &[c],
        support,
        0.0,
        g.alpha,
        Stop::Rotation(beta_to - beta_from),
        opts,
        tol,
    )
}

/// The smallest simulator step near a breakpoint (radians; see [`crate::evidence`]), which bounds the cost of
/// a push from a start within round-off of a breakpoint.
pub const MIN_SIM_STEP: f64 = 2e-6;

/// The simulator's options for a push from `psi`: the default step (1/400 rad), or half
/// the distance from `psi` to the nearest breakpoint when that is smaller, down to
/// [`MIN_SIM_STEP`]. Near an unstable equilibrium the rotation starts arbitrarily slowly and
/// a fixed step overshoots the advance badly: a 60 × 25 rectangle pushed from 6·10⁻⁶ rad
/// off its diagonal advances 256 mm with steps of 1/400 rad, 52.9 with 1/4000, 37.2 with
/// 1/40000 and 36.7 with 1/400000 (the converged figure, far under the bound of 385 mm).
pub fn push_step_options(function: &StepFunction, psi: f64) -> SimOptions {
    let delta = function
        .breakpoints()
        .map(|b| {
            let d = (psi - b).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        })
        .fold(f64::INFINITY, f64::min);
    let default = SimOptions::default();
    SimOptions {
        max_step: (0.5 * delta).clamp(MIN_SIM_STEP, default.max_step),
        ..default
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::support::diametral_dipod;
    use approx::assert_relative_eq;

    /// Regression: a start with a stable edge already flush must not turn the part, in
    /// either order of the edge's ends along the hull (one order used to rotate it away).
    #[test]
    fn a_flush_stable_edge_does_not_move() {
        let tol = Tolerances::default();
        let hull = [
            Vec2::new(-30.0, -12.5),
            Vec2::new(30.0, -12.5),
            Vec2::new(30.0, 12.5),
            Vec2::new(-30.0, 12.5),
        ];
        let support = Support::new(vec![Vec2::zeros()], vec![1.0], &tol).unwrap();
        for normal_deg in [0.0f64, 90.0, 180.0, 270.0] {
            let s = simulate_part(
                &hull,
                &support,
                normal_deg.to_radians(),
                std::f64::consts::FRAC_PI_2,
                &SimOptions::default(),
                &tol,
            )
            .unwrap();
            assert_eq!(s.advance, 0.0, "edge normal {normal_deg}°");
            assert_eq!(s.rotation, 0.0, "edge normal {normal_deg}°");
        }
    }

    #[test]
    fn support_at_the_cm_turns_about_the_cm_and_the_fence_follows_the_contact() {
        // All weight at the CM: the part turns about it; for one corner the advance is the
        // change of n·c over sin α, i.e. ∫ α⃗·c dβ / sin α in closed form.
        let tol = Tolerances::default();
        let s = Support::new(vec![Vec2::zeros()], vec![1.0], &tol).unwrap();
        let g = DiskFence::new(1.0, 0.8, 1.2).unwrap();
        let (b0, b1) = (0.6, 1.1);
        let sim = simulate_disk(&g, b0, b1, &s, &SimOptions::default(), &tol).unwrap();
        // n·c with c = c(−cos β, sin β): −c(sin α cos β + cos α sin β) = −c sin(α + β).
        let expect = (-(g.alpha + b1).sin() + (g.alpha + b0).sin()) * g.c / g.alpha.sin();
        assert_relative_eq!(sim.advance, expect, max_relative = 1e-10);
        assert_relative_eq!(sim.rotation, -(b1 - b0), epsilon = 1e-12);
    }

    #[test]
    fn halving_the_step_changes_the_advance_by_less_than_the_tolerance() {
        let tol = Tolerances::default();
        let g = DiskFence::new(1.0, 0.8125, 70f64.to_radians()).unwrap();
        let (b0, b1) = (40f64.to_radians(), 60f64.to_radians());
        for w in [0.1, 0.9, 2.0] {
            let s = diametral_dipod(1.0, w);
            let run = |h: f64| {
                let o = SimOptions {
                    max_step: h,
                    record: false,
                };
                simulate_disk(&g, b0, b1, &s, &o, &tol).unwrap().advance
            };
            let h = (b1 - b0) / 200.0;
            let (x1, x2) = (run(h), run(h / 2.0));
            assert!(
                (x1 - x2).abs() <= STEP_TOLERANCE * x2,
                "ω {w}: {x1} vs {x2}"
            );
        }
    }
}
