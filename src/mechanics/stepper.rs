//! The quasi-static stepper: a part turned step by step about the energy-minimizing COR of
//! its support by a straight frictionless fence, in any frame ([`Frame`]).
//!
//! The stepper owns the control of a push: which vertex touches first (or whether a stable
//! edge already lies flush), the sense of rotation, the step clamped to the next flush edge,
//! the COR of the support for the current contact and face angle
//! ([`crate::mechanics::cor::cor_from`], warm-started, extrapolated to the middle of the step
//! from the previous step's COR: Adams–Bashforth 2, restarted at a contact switch), the
//! rotation about it, the switch to the next contact and the stop on a stable edge. The frame
//! owns the geometry: where the fence is, how the fence and part are brought back in touch
//! after a rotation (the paper frame advances the fence, [`crate::mechanics::simulate`]; the
//! belt frame of the fence simulation carries the part with the belt) and what is checked at
//! every step. Each frame keeps its own arithmetic for its geometry, so its results do not
//! depend on the other.

use std::f64::consts::TAU;

use crate::angle;
use crate::math::{rotate, rotate_sc, Vec2};
use crate::mechanics::cor::cor_from;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::support::Support;
use crate::tol::{self, Tolerances};

/// Why the stepper stopped without an outcome; a [`Frame`] turns it into its own error.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The start touches the fence at more than one vertex or flush edge.
    ManyContacts,
    /// The start is at an unstable equilibrium (the contact's torque vanishes).
    UnstableEquilibrium,
    /// The COR solver failed.
    Cor(MechanicsError),
    /// The contact's force has no torque about the CM at orientation `theta`.
    NoTorque {
        /// The orientation of the step.
        theta: f64,
    },
    /// No stable edge (or not the whole rotation asked for) within the step budget.
    NoConvergence {
        /// The steps taken.
        steps: usize,
    },
}

/// The geometry of a push in one frame: the fence's place, the catch-up after a rotation
/// step and the checks made at every step. Orientations `θ` are the frame's (the body frame
/// turned by `θ`), positions the CM's.
pub trait Frame {
    /// What a step's check or a [`StepFailure`] becomes.
    type Error;
    /// The contact candidates: the convex hull about the CM, counter-clockwise, body frame
    /// (a single point for the disk geometry).
    fn body(&self) -> &[Vec2];
    /// The fence's direction in the frame, in the convention of [`cor_from`] (the contact
    /// force is the direction turned by −90°): the body-frame angle at `θ` is this minus `θ`.
    fn face_angle(&self) -> f64;
    /// The height above the fence's line of every body vertex, CM at `p`, orientation `th`.
    fn heights(&self, p: Vec2, th: f64) -> Vec<f64>;
    /// A number whose sign is the sense (counter-clockwise positive) in which the fence's
    /// force on body vertex `j` turns the part at `th`.
    fn torque(&self, j: usize, th: f64) -> f64;
    /// The body-frame direction of the outward normal facing the fence at `th`.
    fn facing_normal(&self, th: f64) -> f64;
    /// The body-frame direction of the outward normal of body edge `e` (from vertex `e` to
    /// `e + 1`).
    fn edge_normal(&self, e: usize) -> f64;
    /// Brings the fence and the part back in touch after a rotation step that left the CM
    /// at `p`, orientation `th`; returns the step's advance (fence or belt travel).
    fn catch_up(&mut self, p: &mut Vec2, th: f64) -> f64;
    /// Called after every step: the contact vertex, the CM, the orientation, the rotation
    /// so far (positive) and the advance so far.
    ///
    /// # Errors
    ///
    /// The frame's check of the step failing ends the push with it.
    fn observe(
        &mut self,
        contact: usize,
        p: Vec2,
        th: f64,
        turned: f64,
        advance: f64,
    ) -> Result<(), Self::Error>;
    /// Called when the contact moves on to vertex `contact`.
    ///
    /// # Errors
    ///
    /// As [`Frame::observe`].
    fn switched(&mut self, contact: usize, p: Vec2, th: f64) -> Result<(), Self::Error>;
    /// The frame's error for a failure of the stepper.
    fn fail(&self, failure: StepFailure) -> Self::Error;
}

/// The outcome of a push.
#[derive(Debug, Clone, PartialEq)]
pub struct Stepped {
    /// The CM at the end.
    pub p: Vec2,
    /// The orientation at the end.
    pub theta: f64,
    /// The rotation, counter-clockwise positive (0 for a start already flush).
    pub rotation: f64,
    /// The advance (the sum of [`Frame::catch_up`]'s).
    pub advance: f64,
    /// The contact vertices in order (empty for a start already flush).
    pub contacts: Vec<usize>,
    /// The number of steps.
    pub steps: usize,
}

/// Pushes the part of `frame`, supported by `support` (body frame), from CM `p` and
/// orientation `th` (touching the fence), by steps of at most `max_step` radians, until a
/// stable edge lies flush or, when `total` is finite, after a rotation of `total` (module
/// docs).
///
/// # Errors
///
/// The frame's error for a [`StepFailure`] or for a failed check of a step.
pub fn push<F: Frame>(
    frame: &mut F,
    support: &Support,
    mut p: Vec2,
    mut th: f64,
    total: f64,
    max_step: f64,
    tol: &Tolerances,
) -> Result<Stepped, F::Error> {
    let body = frame.body();
    let m = body.len();
    let scale = body.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let eps = tol.length * scale;
    let sense_of = |frame: &F, j: usize, th: f64| -> f64 {
        let t = frame.torque(j, th);
        if t > 0.0 {
            1.0
        } else if t < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let mut out = Stepped {
        p,
        theta: th,
        rotation: 0.0,
        advance: 0.0,
        contacts: Vec::new(),
        steps: 0,
    };
    // First contact: the vertex (or flush edge) lowest above the fence.
    let heights = frame.heights(p, th);
    let dmin = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let close: Vec<usize> = (0..m).filter(|&j| heights[j] <= dmin + eps).collect();
    let mut i;
    let sense;
    match close[..] {
        [j] => {
            i = j;
            sense = sense_of(frame, j, th);
        }
        [j, l] if m >= 3 => {
            // An edge lies flush: order it along the hull (from `e` to `e + 1`).
            let (e, f) = if (j + 1) % m == l { (j, l) } else { (l, j) };
            let (se, sf) = (sense_of(frame, e, th), sense_of(frame, f, th));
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
        _ => return Err(frame.fail(StepFailure::ManyContacts)),
    }
    if sense == 0.0 {
        return Err(frame.fail(StepFailure::UnstableEquilibrium));
    }
    out.contacts.push(i);
    // Rotation left until the edge ahead of contact `i` lies flush.
    let to_flush = |frame: &F, i: usize, sense: f64, th: f64| -> f64 {
        if m < 3 {
            return f64::INFINITY;
        }
        let e = if sense < 0.0 { i } else { (i + m - 1) % m };
        let nu = frame.edge_normal(e);
        let psi = frame.facing_normal(th);
        if sense < 0.0 {
            angle::normalize(nu - psi)
        } else {
            angle::normalize(psi - nu)
        }
    };
    let mut left_flush = to_flush(frame, i, sense, th);
    let mut turned = 0.0;
    let mut prev: Option<(Vec2, f64)> = None; // previous COR (body) and its step
    let mut start: Option<Vec2> = None;
    let budget = ((total.min(TAU * 2.0) / max_step).ceil() as usize).saturating_mul(2) + 4 * m + 16;
    for _ in 0..budget {
        let left_total = total - turned;
        let hit = left_flush <= left_total;
        let left = if hit { left_flush } else { left_total };
        if left <= 0.0 && !hit {
            break;
        }
        let dth = max_step.min(left.max(0.0));
        let reached = dth >= left;
        if dth > 0.0 {
            let contact = frame.body()[i];
            let sol = cor_from(support, contact, frame.face_angle() - th, start, tol)
                .map_err(|e| frame.fail(StepFailure::Cor(e)))?;
            let Some(r) = sol.cor else {
                return Err(frame.fail(StepFailure::NoTorque { theta: th }));
            };
            start = Some(r);
            let r_use = match prev {
                Some((rp, hp)) => r + (r - rp) * (0.5 * dth / hp),
                None => r,
            };
            prev = Some((r, dth));
            let pc = p + rotate(r_use, th);
            let (ds, dc) = (sense * dth).sin_cos();
            p = pc + rotate_sc(p - pc, ds, dc);
            th += sense * dth;
            turned += dth;
            out.advance += frame.catch_up(&mut p, th);
            out.steps += 1;
            frame.observe(i, p, th, turned, out.advance)?;
        }
        if reached && hit {
            // The edge ahead is flush: move on or stop.
            let next = if sense < 0.0 {
                (i + 1) % m
            } else {
                (i + m - 1) % m
            };
            if sense_of(frame, next, th) * sense > 0.0 {
                i = next;
                out.contacts.push(i);
                frame.switched(i, p, th)?;
                left_flush = to_flush(frame, i, sense, th);
                prev = None;
                start = None;
                continue;
            }
            out.rotation = sense * turned;
            out.theta = th;
            out.p = p;
            return Ok(out);
        }
        if reached {
            break;
        }
        left_flush -= dth;
    }
    if turned < total * (1.0 - tol::SIMULATION_ROTATION_SHORTFALL) {
        return Err(frame.fail(StepFailure::NoConvergence { steps: out.steps }));
    }
    out.rotation = sense * turned;
    out.theta = th;
    out.p = p;
    Ok(out)
}
