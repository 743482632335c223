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

use crate::math::{rotate_sc, Vec2};
use crate::mechanics::distance::DiskFence;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::step::StepFunction;
use crate::mechanics::stepper::{self, Frame, StepFailure};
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

fn bad(name: &'static str, requirement: &'static str, value: f64) -> MechanicsError {
    MechanicsError::InvalidParameter {
        name,
        requirement,
        value,
    }
}

/// The paper frame of the stepper: the fence `n⃗·q = d` advances, the part's CM starts at
/// the origin; records the trace when asked.
struct PaperFrame<'a> {
    body: &'a [Vec2],
    alpha: f64,
    n: Vec2,
    /// The fence offset.
    d: f64,
    theta0: f64,
    trace: Option<Vec<(f64, f64)>>,
}

impl PaperFrame<'_> {
    /// The fence offset touching the body: `min over vertices of n⃗·p`.
    fn touch(&self, p: Vec2, th: f64) -> f64 {
        let (s, c) = th.sin_cos();
        self.body
            .iter()
            .map(|v| self.n.dot(&(p + rotate_sc(*v, s, c))))
            .fold(f64::INFINITY, f64::min)
    }
}

impl Frame for PaperFrame<'_> {
    type Error = MechanicsError;
    fn body(&self) -> &[Vec2] {
        self.body
    }
    fn face_angle(&self) -> f64 {
        self.alpha
    }
    fn heights(&self, p: Vec2, th: f64) -> Vec<f64> {
        let (s, c) = th.sin_cos();
        self.body
            .iter()
            .map(|v| self.n.dot(&(p + rotate_sc(*v, s, c))))
            .collect()
    }
    fn torque(&self, j: usize, th: f64) -> f64 {
        // Paper-frame α⃗·c of body vertex j at orientation Θ, u(α − Θ)·h_j: the part turns
        // clockwise when it is positive.
        -angle::unit(self.alpha - th).dot(&self.body[j])
    }
    fn facing_normal(&self, th: f64) -> f64 {
        self.alpha + FRAC_PI_2 - th
    }
    fn edge_normal(&self, e: usize) -> f64 {
        let m = self.body.len();
        let dv = self.body[(e + 1) % m] - self.body[e];
        dv.y.atan2(dv.x) - FRAC_PI_2
    }
    fn catch_up(&mut self, p: &mut Vec2, th: f64) -> f64 {
        let d1 = self.touch(*p, th);
        let advance = (d1 - self.d) / self.alpha.sin();
        self.d = d1;
        advance
    }
    fn observe(
        &mut self,
        _: usize,
        _: Vec2,
        _: f64,
        turned: f64,
        advance: f64,
    ) -> Result<(), MechanicsError> {
        if let Some(t) = &mut self.trace {
            t.push((turned, advance));
        }
        Ok(())
    }
    fn switched(&mut self, _: usize, _: Vec2, _: f64) -> Result<(), MechanicsError> {
        Ok(())
    }
    fn fail(&self, failure: StepFailure) -> MechanicsError {
        match failure {
            StepFailure::ManyContacts => bad(
                "orientation",
                "a start with one contact vertex or one flush edge",
                self.theta0,
            ),
            StepFailure::UnstableEquilibrium => bad(
                "orientation",
                "not at an unstable equilibrium (a vertex pointing straight at the fence)",
                self.theta0,
            ),
            StepFailure::Cor(e) => e,
            StepFailure::NoTorque { theta } => bad(
                "orientation",
                "a contact whose force has a torque about the CM",
                theta,
            ),
            StepFailure::NoConvergence { steps } => MechanicsError::NoConvergence {
                solver: "alignment simulator",
                reason: format!("no stable edge after {steps} steps"),
            },
        }
    }
}

/// Simulates a push of a body whose contact candidates are `body` (the convex hull about the
/// CM, counter-clockwise, in the body frame; a single point for the disk geometry), supported
/// by `support` (body frame), starting at paper-frame orientation `theta0` against a fence at
/// face angle `alpha`. The fence starts touching the body. The steps are the stepper's
/// ([`crate::mechanics::stepper::push`]) in the paper frame.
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
    let mut frame = PaperFrame {
        body,
        alpha,
        n: Vec2::new(alpha.sin(), -alpha.cos()),
        d: 0.0,
        theta0,
        trace: opts.record.then(|| vec![(0.0, 0.0)]),
    };
    frame.d = frame.touch(Vec2::zeros(), theta0);
    let s = stepper::push(
        &mut frame,
        support,
        Vec2::zeros(),
        theta0,
        total,
        opts.max_step,
        tol,
    )?;
    Ok(Simulation {
        advance: s.advance,
        rotation: s.rotation,
        final_orientation: s.theta,
        final_position: s.p,
        contacts: s.contacts,
        steps: s.steps,
        trace: frame.trace.unwrap_or_default(),
    })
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
        .map(|b| crate::angle::dist_mod(psi, b, 2.0 * PI))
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
