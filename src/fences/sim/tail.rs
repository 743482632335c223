//! Following a curved fence tail ([`crate::fences::tail`]): a quasi-static simulation of a
//! part pushed flush along the tail, which checks the tail's rule (`R ≥ R*` keeps the edge)
//! without the rule's argument.
//!
//! # The model
//!
//! As the tip exit ([`crate::fences::exit::simulate_exit_observed`]), in the belt frame:
//! the tail (the [`TailShape`], from its start point, the end of the fence's straight
//! section) moves along `−y`. The part starts flush on hull edge `edge` at the tail's start
//! angle `β` with the CM's foot `F` exactly at the start point (lever `k = 0`). The contact
//! is the tail's point whose tangent angle equals the edge's angle `γ` to the belt's motion
//! ([`TailShape::point_at`], clamped to the tail's angles: at `γ ≥ β` the junction with the
//! straight section, below the end angle the tail's end point). Each step turns the part
//! by a small angle about the energy-minimizing COR of the support
//! ([`crate::mechanics::cor::cor_from`]) in the sense of the contact force's torque about
//! the CM (either sense: it reverses with the contact ahead of `F`), then advances the tail
//! along `−y` until it touches the edge's line again, at its point of the edge's new angle
//! (geometry only: no lever-arm or drift formula). With the contact through the CM (at `F`,
//! where the COR is at infinity) the part translates along the force instead, the contact
//! sliding towards `A`; so it does when a step would carry the contact back past `F`.
//!
//! The COR is that of the contact where the step ends (backward Euler, solved for by the
//! secant method): where the COR is far (small `k`, short edges `e ≪ a`, small `γ`) the
//! lever relaxes so fast that an explicit step (the COR where the step starts, as the exit
//! takes it) oscillates unless its turn is about `10⁻⁵` rad. Steps are halved while the tail
//! would move back or the contact would move along the edge by more than `4 max_step e`,
//! and end at every piece's end (where the lever peaks: the radius steps up there as `γ`
//! falls).
//!
//! It stops when
//!
//! * the contact reaches the edge's trailing end `A` (`k ≥ e = |FA|`, bisected to the turn
//!   at which it is at `A`): the part pivots on its corner and leaves the edge
//!   ([`TailSim::lost`]);
//! * the edge's angle reaches the tail's end angle: the part is flush at the end angle with
//!   the contact at the tail's end point, `k_end` behind `F`.
//!
//! # Continuing with the tip exit
//!
//! At the tail's end the part is the tip exit's start pose: flush at the end angle, the tip
//! (the tail's end point) at [`TailSim::exit_start`] `= k_end / e` of the way from `F` to
//! `A`. [`crate::fences::exit::simulate_exit`] with `beta` = the end angle and that `start`
//! starts from the same orientation and the same CM relative to the tip as the tail
//! simulation ends with ([`TailSim::orientation`], [`TailSim::cm_from_end`]: to 10⁻⁹ part
//! radii and 10⁻¹² rad, unit test `the_exit_starts_where_the_tail_ends`);
//! [`exit_after_tail`] makes that call.
//!
//! # Step sizes
//!
//! At most `max_step` radians of turn per step. The method is first order: at
//! [`super::EXIT_STEP`] (1/800 rad) the largest lever ratio is low by up to about
//! `1.5 · 10⁻³` against 1/12,800 rad on the shortest edges (a gear tooth top, `e = 0.6` at
//! `a = 23`, a diametral dipod: 0.9935 against 0.9948); halving the step changes it (and
//! `k_end / e`) by at most `4 · 10⁻⁴` on the rectangle's edges and `9 · 10⁻⁴` on the
//! 24-gon's (unit test `halving_the_step_changes_the_lever_ratio_little`). A simulation
//! takes about a thousand steps (`β = 40°` to 1°), a few COR solutions each.

use std::cell::Cell;

use crate::fences::exit::{simulate_exit, ExitSim};
use crate::fences::tail::TailShape;
use crate::math::{rotate, rotate_sc, Vec2};
use crate::mechanics::cor::cor_from;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::support::Support;
use crate::tol::Tolerances;
use crate::tol::{
    EXIT_BISECTION_RELATIVE, EXIT_MEET_DENOMINATOR, EXIT_MIN_STEP, EXIT_TORQUE_FACTOR,
    TAIL_COR_NUDGE, TAIL_IMPLICIT_ITERATIONS,
};

mod geometry;

use geometry::{Curve, EdgeGeometry};

/// Most steps of one tail simulation before it gives up.
const STEP_BUDGET: usize = 400_000;

/// The outcome of a simulated tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailSim {
    /// The contact reached the edge's trailing end `A`: the part left the edge on the tail
    /// (the simulation stopped there).
    pub lost: bool,
    /// The largest lever ratio `k / e` along the way (1 when lost).
    pub max_lever_ratio: f64,
    /// The lever `k` (from `F` towards `A`) at the tail's end (at `A`, `e`, when lost).
    pub k_end: f64,
    /// `k_end / e`: the `start` of the tip exit that continues from the tail's end.
    pub exit_start: f64,
    /// The part's turn, radians, positive in the rail's exit sense.
    pub turn: f64,
    /// Belt travel during the tail.
    pub travel: f64,
    /// The world orientation at the end.
    pub orientation: f64,
    /// The CM minus the tail's end point, at the end (belt frame; the world's, up to a
    /// translation along the belt, so the same vector).
    pub cm_from_end: Vec2,
    /// Steps taken.
    pub steps: usize,
}

/// A pose in the belt frame: the CM, the orientation, the tail's start point, the travel.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pose {
    p: Vec2,
    th: f64,
    s: Vec2,
    travel: f64,
}

/// One simulation's fixed data.
struct Run<'a> {
    shape: &'a TailShape,
    curve: Curve<'a>,
    support: &'a Support,
    tol: &'a Tolerances,
    g: EdgeGeometry,
    theta0: f64,
    /// The rail's exit sense (`+1` left, `−1` right).
    sense: f64,
    /// The part's size (largest hull vertex distance from the CM).
    scale: f64,
    /// The last [`COR_MEMO`] CORs solved for, keyed by the exact bits of their lever and
    /// warm start (a fresh solve gives the same bits): a step asks for the COR where it
    /// starts twice (whether the part turns, then the explicit turn), and again at every
    /// halving, with the same start.
    memo: Cell<([Option<CorMemo>; COR_MEMO], usize)>,
}

/// How many COR solutions a tail simulation remembers ([`Run::cor_at`]).
const COR_MEMO: usize = 4;

/// A COR solution ([`Run::cor_at`]) with the exact bits of the lever and warm start it was
/// solved for.
#[derive(Clone, Copy)]
struct CorMemo {
    k: u64,
    start: Option<(u64, u64)>,
    cor: Option<Vec2>,
}

fn down() -> Vec2 {
    Vec2::new(0.0, -1.0)
}

impl<'a> Run<'a> {
    fn new(
        hull: &[Vec2],
        support: &'a Support,
        edge: usize,
        shape: &'a TailShape,
        tol: &'a Tolerances,
    ) -> Result<Self, MechanicsError> {
        let n = shape.nodes.len();
        let ordered = shape.nodes.windows(2).all(|w| w[1] < w[0]);
        let angles_ok = n >= 2
            && shape.radii.len() + 1 == n
            && ordered
            && shape.end_angle() > 0.0
            && shape.start_angle() < 0.5 * std::f64::consts::PI
            && shape.radii.iter().all(|r| r.is_finite() && *r >= 0.0);
        if !angles_ok {
            return Err(MechanicsError::InvalidParameter {
                name: "tail shape",
                requirement: "decreasing tangent angles in (0, π/2), one finite radius per piece",
                value: n as f64,
            });
        }
        let sense = shape.side.exit_sense();
        let g = EdgeGeometry::new(hull, edge, sense > 0.0)?;
        let out_world = if sense > 0.0 {
            std::f64::consts::PI - shape.start_angle()
        } else {
            shape.start_angle()
        };
        Ok(Self {
            shape,
            curve: Curve::new(shape),
            support,
            tol,
            g,
            theta0: out_world - g.nu,
            sense,
            scale: hull.iter().map(|v| v.norm()).fold(0.0, f64::max),
            memo: Cell::new(([None; COR_MEMO], 0)),
        })
    }

    /// The flush start: `F` at the tail's start point (the origin).
    fn start(&self) -> Pose {
        Pose {
            p: -rotate(self.g.foot, self.theta0),
            th: self.theta0,
            s: Vec2::zeros(),
            travel: 0.0,
        }
    }

    /// The edge's angle to the belt's motion at orientation `th`.
    fn gamma(&self, th: f64) -> f64 {
        self.shape.start_angle() - self.sense * (th - self.theta0)
    }

    /// The contact: the tail's point of the edge's angle.
    fn contact(&self, q: &Pose) -> Vec2 {
        q.s + self.curve.at(self.gamma(q.th))
    }

    /// The lever `k`: the contact's distance from `F` towards `A`.
    fn lever(&self, q: &Pose) -> f64 {
        (rotate(self.contact(q) - q.p, -q.th) - self.g.foot).dot(&self.g.dir)
    }

    /// The COR for a contact `k` behind `F` (`None`: translation, the contact at `F`).
    fn cor_at(&self, k: f64, start: Option<Vec2>) -> Result<Option<Vec2>, MechanicsError> {
        if k.abs() <= self.tol.length * self.scale * EXIT_TORQUE_FACTOR {
            return Ok(None);
        }
        // Warm-started from the last COR; a far one can lead Newton astray, then from the CM;
        // a dipod whose COR lies on its own line stalls Newton (every support point
        // collinear with the iterate), then at a lever changed by a relative
        // `TAIL_COR_NUDGE`.
        let solve = |k: f64, start| {
            cor_from(
                self.support,
                self.g.foot + self.g.dir * k,
                self.g.alpha,
                start,
                self.tol,
            )
        };
        let bits = (k.to_bits(), start.map(|s| (s.x.to_bits(), s.y.to_bits())));
        let (mut memo, next) = self.memo.get();
        if let Some(m) = memo.iter().flatten().find(|m| (m.k, m.start) == bits) {
            return Ok(m.cor);
        }
        let sol = solve(k, start)
            .or_else(|_| solve(k, None))
            .or_else(|_| solve(k * (1.0 + TAIL_COR_NUDGE), None))
            .or_else(|_| solve(k * (1.0 - TAIL_COR_NUDGE), None));
        let cor = sol?.cor;
        memo[next] = Some(CorMemo {
            k: bits.0,
            start: bits.1,
            cor,
        });
        self.memo.set((memo, (next + 1) % COR_MEMO));
        Ok(cor)
    }

    /// The pose after turning by `dth` (counter-clockwise) about `r_w` (belt frame) and
    /// advancing the tail along `−y` until it touches the edge's line at its point of the
    /// edge's new angle; `None` when the edge is along the motion.
    fn turn(&self, q: &Pose, r_w: Vec2, dth: f64) -> Option<Pose> {
        self.turn_with_lever(q, r_w, dth).map(|(q1, _)| q1)
    }

    /// [`Self::turn`] and the lever where it ends ([`Self::lever`], from the same sine,
    /// cosine and tail point: the same bits, computed once).
    fn turn_with_lever(&self, q: &Pose, r_w: Vec2, dth: f64) -> Option<(Pose, f64)> {
        let p1 = r_w + rotate(q.p - r_w, dth);
        let th1 = q.th + dth;
        let (s1, c1) = th1.sin_cos();
        let n_w = rotate_sc(self.g.nu_v, s1, c1);
        let denom = n_w.dot(&down());
        if denom.abs() <= EXIT_MEET_DENOMINATOR {
            return None;
        }
        let at = self.curve.at(self.gamma(th1));
        let c0 = q.s + at;
        let x = -n_w.dot(&(c0 - (p1 + rotate_sc(self.g.p0, s1, c1)))) / denom;
        let q1 = Pose {
            p: p1,
            th: th1,
            s: q.s + down() * x,
            travel: q.travel + x,
        };
        // `rotate(v, −θ)`: sin is odd, cos even.
        let k = (rotate_sc(q1.s + at - q1.p, -s1, c1) - self.g.foot).dot(&self.g.dir);
        Some((q1, k))
    }

    /// The pose after the tail advances by `dx` with the part translating along the force
    /// (the contact slides along the edge, the angle is kept).
    fn translate(&self, q: &Pose, dx: f64) -> Pose {
        let n_in = rotate(-self.g.nu_v, q.th);
        Pose {
            p: q.p + n_in * (down().dot(&n_in) * dx),
            th: q.th,
            s: q.s + down() * dx,
            travel: q.travel + dx,
        }
    }
}

/// A turn's outcome: the pose, its lever and the COR turned about (part frame).
type Turned = (Pose, f64, Vec2);

/// What one step did.
enum Step {
    /// Moved on; `true` when at the tail's end angle.
    Moved(Pose, bool),
    /// The contact reached `A`, at this pose.
    Lost(Pose),
}

impl Run<'_> {
    /// One step from `q`, with `start` the previous COR; `max_step` the largest turn.
    ///
    /// A backward-Euler step: the turn by `dth` about the COR of the contact where the step
    /// ends ([`Self::implicit`]). It is halved while the tail would move back or the contact
    /// would move along the edge by more than `4 max_step e`.
    fn step(
        &self,
        q: &Pose,
        start: &mut Option<Vec2>,
        max_step: f64,
    ) -> Result<Step, MechanicsError> {
        let dk_max = 4.0 * max_step * self.g.e;
        let k0 = self.lever(q);
        if self.cor_at(k0, *start)?.is_none() {
            // At the foot: the part translates, the contact slides towards `A`.
            let dx = (max_step * self.scale).min(dk_max);
            return Ok(Step::Moved(self.translate(q, dx), false));
        }
        // The torque about the CM turns the part in the rail's sense behind `F`.
        let sense = self.sense * k0.signum();
        // The next piece's end below the edge's angle (a node within the angle tolerance
        // counts as reached): a step ends there, where the lever peaks (the radius steps
        // up at a node as `γ` falls).
        let g0 = self.gamma(q.th);
        let nodes = &self.shape.nodes;
        let next = nodes
            .partition_point(|&x| x > g0 - self.tol.angle)
            .min(nodes.len() - 1);
        let left_to_node = g0 - nodes[next];
        let mut step = max_step;
        while step >= EXIT_MIN_STEP {
            // A turn in the rail's sense ends at the next node exactly.
            let at_node = sense == self.sense && step >= left_to_node;
            let at_end = at_node && next == nodes.len() - 1;
            let dth = sense * if at_node { left_to_node } else { step };
            let tried = step;
            step *= 0.5;
            let Some((q1, k1, r)) = self.implicit(q, k0, dth, start)? else {
                continue;
            };
            if q1.travel < q.travel || (k1 - k0).abs() > dk_max {
                continue;
            }
            if k1 < 0.0 {
                // Back past the foot: there the COR is at infinity; translate.
                let dx = (tried * self.scale).min(dk_max);
                return Ok(Step::Moved(self.translate(q, dx), false));
            }
            *start = Some(r);
            if k1 >= self.g.e {
                return self.to_a(q, dth, start).map(Step::Lost);
            }
            return Ok(Step::Moved(q1, at_end));
        }
        Err(MechanicsError::NoConvergence {
            solver: "tail simulator",
            reason: format!(
                "no turn from γ = {:.6}° moves the tail downstream",
                self.gamma(q.th).to_degrees()
            ),
        })
    }

    /// The pose, lever and COR after turning from `q` by `dth` about `r_w(k)` (the COR of
    /// contact `k`, part frame, placed by `q`).
    fn turned_about(
        &self,
        q: &Pose,
        k: f64,
        dth: f64,
        start: &Option<Vec2>,
    ) -> Result<Option<Turned>, MechanicsError> {
        let Some(r) = self.cor_at(k, *start)? else {
            return Ok(None);
        };
        Ok(self
            .turn_with_lever(q, q.p + rotate(r, q.th), dth)
            .map(|(q1, k)| (q1, k, r)))
    }

    /// The backward-Euler turn by `dth` from `q` (lever `k0`): about the COR of the contact
    /// `k1` where the turn ends, solved for by the secant method safeguarded by bisection
    /// (the residual `k − K(k)`, `K` the lever a turn about the COR of `k` ends at, rises
    /// steeply where the COR is far: there the explicit step is unstable). `None` when no
    /// solution is found.
    fn implicit(
        &self,
        q: &Pose,
        k0: f64,
        dth: f64,
        start: &Option<Vec2>,
    ) -> Result<Option<Turned>, MechanicsError> {
        let floor = self.tol.length * self.scale * EXIT_TORQUE_FACTOR * 2.0;
        // Well above the round-off of a lever on a long tail, well below any lever change.
        let eps = self.tol.length * self.g.e;
        let eval = |k: f64| -> Result<Option<(f64, Turned)>, MechanicsError> {
            Ok(self
                .turned_about(q, k.max(floor), dth, start)?
                .map(|t| (k.max(floor) - t.1, t)))
        };
        // The explicit step first, K(k0), then the fixed-point step, K(K(k0)).
        let Some((fa, ta)) = eval(k0)? else {
            return Ok(None);
        };
        let mut a = k0.max(floor);
        let mut fa = fa;
        if fa.abs() <= eps {
            return Ok(Some(ta));
        }
        let mut b = ta.1.max(floor);
        let Some((mut fb, mut tb)) = eval(b)? else {
            return Ok(None);
        };
        for _ in 0..TAIL_IMPLICIT_ITERATIONS {
            if fb.abs() <= eps || (fa.signum() != fb.signum() && (b - a).abs() <= eps) {
                return Ok(Some(tb));
            }
            let bracket = fa.signum() != fb.signum();
            let secant = if fb != fa {
                b - fb * (b - a) / (fb - fa)
            } else {
                b
            };
            let x = if !bracket {
                secant.clamp(floor, 2.0 * self.g.e.max(b))
            } else if secant > a.min(b) && secant < a.max(b) {
                secant
            } else {
                0.5 * (a + b)
            };
            let Some((fx, tx)) = eval(x)? else {
                return Ok(None);
            };
            if !bracket || fx.signum() != fb.signum() {
                (a, fa) = (b, fb);
            } else {
                // Illinois: the end kept again has its residual halved.
                fa *= 0.5;
            }
            (b, fb, tb) = (x, fx, tx);
        }
        Ok(None)
    }

    /// The pose at which the contact is at `A` within the turn `dth` from `q`: the turn
    /// about the COR of the contact at `A` (backward Euler), bisected.
    fn to_a(&self, q: &Pose, dth: f64, start: &Option<Vec2>) -> Result<Pose, MechanicsError> {
        let Some(r) = self.cor_at(self.g.e, *start)? else {
            return Ok(*q);
        };
        Ok(self.bisect_to_a(q, q.p + rotate(r, q.th), dth))
    }

    /// The pose at which the contact is at `A` within the turn `dth` from `q` about `r_w`.
    fn bisect_to_a(&self, q: &Pose, r_w: Vec2, dth: f64) -> Pose {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            match self.turn_with_lever(q, r_w, dth * mid) {
                Some((_, k)) if k < self.g.e => lo = mid,
                _ => hi = mid,
            }
            if hi - lo <= EXIT_BISECTION_RELATIVE {
                break;
            }
        }
        self.turn(q, r_w, dth * hi)
            .or_else(|| self.turn(q, r_w, dth))
            .unwrap_or(*q)
    }
}

/// Simulates a part (hull about the CM, counter-clockwise, part frame) on support `support`
/// following the tail `shape` flush on hull edge `edge` (module docs), at most `max_step`
/// radians of turn per step.
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] for an edge whose foot is not strictly inside it, a
/// shape whose angles are not decreasing in `(0, π/2)` or a bad step; the COR solver's
/// errors; [`MechanicsError::NoConvergence`] if the tail stalls.
pub fn simulate_tail(
    hull: &[Vec2],
    support: &Support,
    edge: usize,
    shape: &TailShape,
    max_step: f64,
    tol: &Tolerances,
) -> Result<TailSim, MechanicsError> {
    simulate_tail_observed(hull, support, edge, shape, max_step, tol, &mut |_, _| {})
}

/// [`simulate_tail`], calling `observe(rotation, cm_from_start)` at the start and after
/// every step (the last one at the tail's end, or where the contact reached `A`): the part's rotation since the start (radians, counter-clockwise positive,
/// world; as [`crate::fences::exit::simulate_exit_observed`]) and the CM relative to the
/// tail's start point (the end of the fence's straight section). The tail moves with that
/// point in the belt frame and the world differs from the belt frame by a translation along
/// the belt only, so in the world, where the fence is fixed, the CM is at the tail's start
/// point plus `cm_from_start`, and the part's hull vertex `v` (part frame, about the CM) at
/// that plus `v` turned by the start orientation plus `rotation`. The start orientation is
/// `π − β − ν` on the left rail and `β − ν` on the right (`β` the tail's start angle, `ν`
/// the edge's outward normal), [`TailSim::orientation`] minus the total rotation.
///
/// # Errors
///
/// As [`simulate_tail`].
pub fn simulate_tail_observed(
    hull: &[Vec2],
    support: &Support,
    edge: usize,
    shape: &TailShape,
    max_step: f64,
    tol: &Tolerances,
    observe: &mut dyn FnMut(f64, Vec2),
) -> Result<TailSim, MechanicsError> {
    if !(max_step.is_finite() && max_step > 0.0) {
        return Err(MechanicsError::InvalidParameter {
            name: "step",
            requirement: "finite and positive",
            value: max_step,
        });
    }
    let run = Run::new(hull, support, edge, shape, tol)?;
    let mut q = run.start();
    observe(0.0, q.p - q.s);
    let mut cor_start = None;
    let mut max_ratio: f64 = 0.0;
    let mut lost = false;
    let mut steps = 0;
    loop {
        if steps >= STEP_BUDGET {
            return Err(MechanicsError::NoConvergence {
                solver: "tail simulator",
                reason: format!("the tail did not end after {steps} steps"),
            });
        }
        steps += 1;
        let done = match run.step(&q, &mut cor_start, max_step)? {
            Step::Moved(q1, at_end) => {
                q = q1;
                at_end
            }
            Step::Lost(q1) => {
                q = q1;
                lost = true;
                true
            }
        };
        max_ratio = max_ratio.max(run.lever(&q) / run.g.e);
        observe(q.th - run.theta0, q.p - q.s);
        if done {
            break;
        }
    }
    let k_end = if lost { run.g.e } else { run.lever(&q) };
    let end = shape.point_at(q.s, shape.end_angle());
    Ok(TailSim {
        lost,
        max_lever_ratio: if lost { 1.0 } else { max_ratio },
        k_end,
        exit_start: k_end / run.g.e,
        turn: (q.th - run.theta0) * run.sense,
        travel: q.travel,
        orientation: q.th,
        cm_from_end: q.p - end,
        steps,
    })
}

/// The tip exit that continues a tail simulation `sim` that kept the edge:
/// [`simulate_exit`] at the tail's end angle from `sim.exit_start` (module docs).
///
/// # Errors
///
/// [`MechanicsError::InvalidParameter`] when `sim` lost the edge; as [`simulate_exit`].
pub fn exit_after_tail(
    hull: &[Vec2],
    support: &Support,
    edge: usize,
    shape: &TailShape,
    sim: &TailSim,
    max_step: f64,
    tol: &Tolerances,
) -> Result<ExitSim, MechanicsError> {
    if sim.lost {
        return Err(MechanicsError::InvalidParameter {
            name: "tail simulation",
            requirement: "the edge kept to the tail's end",
            value: sim.max_lever_ratio,
        });
    }
    simulate_exit(
        hull,
        support,
        edge,
        shape.side,
        shape.end_angle(),
        sim.exit_start,
        max_step,
        tol,
    )
}

#[cfg(test)]
mod tests;
