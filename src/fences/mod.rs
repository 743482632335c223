//! Conveyor fence design: fixed fences over a moving belt that leave every part in one
//! orientation, each with a length that is guaranteed to be enough.
//!
//! # The belt model
//!
//! A belt of width `W` runs along `+y` between a left rail (`x = 0`) and a right rail
//! (`x = W`). A fence is a straight, frictionless segment fixed to a rail at `y = position`,
//! reaching into the belt downstream at angle `β` to the belt's motion, `β` within the
//! user's limits; consecutive fences sit on alternating rails. A left fence runs from
//! `(0, y)` along `t = (sin β, cos β)` to its tip at `(L sin β, y + L cos β)`; a right fence
//! is its mirror image, from `(W, y)` along `(−sin β, cos β)`.
//!
//! In the belt's frame (the frame the part rests in until it meets a fence) a fence is a
//! slanted fence moving along `−y`: the seed paper's section-6 geometry. With the project's
//! conventions ([`crate::mechanics::align`]: fence motion `φ`, face angle `α` from the line
//! of motion) a fence has `φ = 270°` and
//!
//! ```text
//! left rail:   α = 180° − β,   push angle φ_eq = 360° − β
//! right rail:  α = β,          push angle φ_eq = 180° + β
//! ```
//!
//! where the *equivalent push angle* `φ_eq` is the direction of the fence's normal into the
//! part: the stable edge the part reaches lies flush with the fence, its outward normal at
//! `φ_eq + 180°`, exactly as after a head-on push along `φ_eq` ([`crate::mechanics::push`]).
//! A frictionless fence turns the part by the torque of its normal force about the CM, so
//! which edge the part reaches depends only on that normal: a fence *is* a push at `φ_eq`
//! for the push function. Its guaranteed distance is not that of a head-on push: it is the
//! exact bound of [`crate::mechanics::align::guaranteed_advance`] for face angle `α` (belt
//! travel, equation 3 with the COR locus of the part's circumscribed disk, never the paper's
//! equation 45 + 48, which is not an upper bound for a slanted fence).
//!
//! A fence design is planned by [`crate::planners::plan`] on a [`FenceModel`]: the push
//! function with [`ActionFrame::Limited`] windows of push angles (one per rail, alternating).
//! It is not a [`crate::action::PlanKind`] of its own: `PlanKind::model(part, tol)` builds a
//! model from the part alone while a fence design needs a belt (width, angle limits, entry
//! lane), and its file states geometry (rails, positions, lengths, exit windows) that a
//! [`crate::plan::StrategyFile`] has no fields for. Its model reports
//! [`crate::action::PlanKind::Push`] (the step function is the push function), and its file
//! is a [`FenceDesign`] (`strategies/NAME.fences.ron`).
//!
//! # Leaving the tip: the exit turn
//!
//! Once flush, the part slides along the fence (in the world, at `cos β` per unit of belt
//! travel) until the leading end `B` of its flush edge passes the tip. While the CM's foot
//! `F` on that edge has not passed the tip, the force at the tip would turn the part's
//! trailing side into the fence, which holds it: the part stays flush. Once `F` has passed,
//! the tip alone pushes the edge, between `F` and the trailing end `A`, and the part turns
//! (left rail: counter-clockwise; right rail: clockwise) so that its edge turns from the
//! fence's direction towards the belt's direction of motion (Brokowski, Peshkin & Goldberg
//! 1995: the exit orientation is not unique).
//!
//! *Bound.* Pushed at a point of an edge at angle `α'` to the motion, the part turns at
//! `δθ/δx = sin α' / (α⃗'·(c − r))` (equation 3) with the lever `α⃗'·(c − r)` positive for
//! every COR `r` of the locus: at least `k (a + k)/(2a + k)`, from `r_min = a k/(2a + k)`
//! (section 5.1), `k` the tip's distance from `F` along the edge, which is positive while
//! the tip is between `F` and `A`. So the turn is monotone and its rate vanishes exactly
//! when the edge is parallel to the motion (`sin α' = 0`): quasi-statically the edge cannot
//! turn past the belt's direction, and the turn is less than the edge's starting angle to
//! the motion, `β`:
//!
//! ```text
//! exit turn < β.
//! ```
//!
//! The rate bound alone gives no tighter total: the fastest rate `sin α' (2a + k)/(k(a + k))`
//! grows without bound as the tip nears `F`, and the locus does not bound how far the belt
//! travels while the tip crosses the edge (the contact can stay put on the edge while the
//! part turns about a COR near the tip). So [`exit_turn_bound`] is `β` itself, and the
//! simulation ([`sim`]) measures how much of it real supports use (the module docs of
//! [`sim`] and the README give the numbers). When the tip reaches `A` the part is free if
//! the tip's motion relative to the part (`−y`) points out of the corner at `A`: that holds
//! for every turn `δ ≥ 0` when the hull's interior angle at `A` is below `180° − β`; the
//! planner refuses a fence that would catch the part on the next edge instead
//! ([`FenceDesign`] states the check).
//!
//! Each fence therefore hands the next an orientation *window* `[θ, θ + β]` (left) or
//! `[θ − β, θ]` (right), `θ` the flush orientation; the design is valid only when every
//! window lies strictly inside one capture interval of the next fence's push function
//! (the planner tracks each window's centre and asks for margins of half the largest `β`
//! plus the angle tolerance, [`FenceModel::new`]; [`crate::verify::fences`] replays the windows and reports the smallest
//! margin).
//!
//! # Geometry (every orientation, every entry point)
//!
//! Lengths are bounded with the part's circumscribed radius `a` about the CM and its
//! diameter `D` (largest distance between two hull vertices), so they hold for every
//! orientation:
//!
//! - *Entry.* Parts arrive upstream of the first fence, every point of the part within the
//!   lane `[x₀, x₁]` (`--entry`). The lane must be at least `D` wide.
//! - *First contact.* The contact is a point of the part, so on a left fence it is at most
//!   `x_hi / sin β` along the fence (`x_hi` the largest `x` of the part's points; right
//!   fence: `(W − x_lo) / sin β`).
//! - *Alignment.* During the alignment the CM moves, relative to the belt, by
//!   `∫ |r| |dθ|`, and `|r| ≤ a²/k ≤ k + a²/k` over the locus (the tip is its farthest
//!   point; for `k ≥ a` the locus lies in the disk), so by at most `X sin α` for a fence
//!   whose guaranteed belt travel is `X`; the belt adds `X cos β` along the fence. The
//!   contact is within `a` of the CM at both ends, so it stays within
//!   `s_first + 2a + X (cos β + sin β)` of the rail: that is the fence's length `L`.
//! - *Tip gap.* `W − L sin β ≥ D`: the part, within `D` of its contact, never reaches the
//!   other rail while on the fence, and passes the tip.
//! - *Hand-over.* Leaving the tip, every point of the part is within `D` of it, so the next
//!   fence (on the other rail) is fixed at `y_tip + D` and sees the part's points in
//!   `[x_tip − D, x_tip + D]`; the belt ends (`belt_length`) `D` after the last tip.
//!
//! These are conservative (a disk of radius `a`, not the part's outline, and the whole
//! guaranteed travel), never optimistic. The anchor rail is assumed not to touch the part
//! (the part moves away from it along the fence).
//!
//! # Planner
//!
//! Fewest fences, then shortest belt ([`design`]): for each largest fence angle `b` from
//! the limit down in steps of [`ANGLE_STEP_DEG`] the planner searches with windows
//! `[β_min, b]` and margins `b/2 + angle tolerance` (below 45°), lays out the fences and keeps
//! the best design whose geometry fits. Infeasible requests are [`FenceError::Infeasible`]
//! with the reason and what would make them fit (the smallest belt width, or the angle
//! range needed).

pub mod catalog;
pub mod exit;
pub mod file;
pub mod sim;

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::action::{Action, ActionFrame, ActionLimits, ActionModel, ActionWindow, PlanKind};
use crate::angle;
use crate::error::{MechanicsError, PlanError};
use crate::geometry::Part;
use crate::mechanics::align::guaranteed_advance;
use crate::mechanics::StepFunction;
use crate::planners::{PlanOptions, DEFAULT_ANGLE_TOLERANCE, DEFAULT_START_MARGIN};
use crate::Tolerances;

pub use exit::exit_turn_bound;

/// Default smallest fence angle to the belt's motion, degrees: 15°. Shallower fences push
/// the part with `sin β` of the belt's speed and need long travel (the bound grows as
/// `1/sin β`).
pub const DEFAULT_MIN_ANGLE_DEG: f64 = 15.0;

/// Default largest fence angle, degrees: 45°. A fence hands the next one a window as wide
/// as its angle (the exit turn), and the planner's margins stay below 45°; steeper fences
/// also stall parts on the belt in practice.
pub const DEFAULT_MAX_ANGLE_DEG: f64 = 45.0;

/// The step (degrees) of the largest fence angles the planner tries.
pub const ANGLE_STEP_DEG: f64 = 2.5;

/// The belt width the catalog (`strategies/`) uses: this many part diameters.
pub const CATALOG_BELT_DIAMETERS: f64 = 12.0;

/// The rail a fence is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// `x = 0`.
    Left,
    /// `x = W`.
    Right,
}

impl Side {
    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// The other rail.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// The equivalent push angle `φ_eq` (radians, `[0, 2π)`) of a fence at angle `beta`.
    pub fn push_angle(self, beta: f64) -> f64 {
        match self {
            Side::Left => angle::normalize(TAU - beta),
            Side::Right => angle::normalize(PI + beta),
        }
    }

    /// The face angle `α` of [`crate::mechanics::align`] (fence motion along `−y`).
    pub fn alpha(self, beta: f64) -> f64 {
        match self {
            Side::Left => PI - beta,
            Side::Right => beta,
        }
    }

    /// The sense of the exit turn: `+1` counter-clockwise (left), `−1` clockwise (right).
    pub fn exit_sense(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The rail and fence angle of an equivalent push angle, `None` when it belongs to no
    /// rail (a fence angle outside `(0°, 90°)`).
    pub fn of_push_angle(phi: f64) -> Option<(Side, f64)> {
        let phi = angle::normalize(phi);
        if phi > 1.5 * PI && phi < TAU {
            Some((Side::Left, TAU - phi))
        } else if phi > PI && phi < 1.5 * PI {
            Some((Side::Right, phi - PI))
        } else {
            None
        }
    }
}

/// The belt and the limits of its fences.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Belt {
    /// Width `W` between the rails (part units).
    pub width: f64,
    /// Smallest fence angle to the belt's motion (radians).
    pub min_angle: f64,
    /// Largest fence angle (radians).
    pub max_angle: f64,
    /// The lane `(x₀, x₁)` the parts arrive in: every point of every part within it.
    pub entry: (f64, f64),
}

impl Belt {
    /// A belt of width `width` with the default angle limits and entry lane
    /// ([`Belt::default_entry`]).
    pub fn new(width: f64) -> Self {
        Self {
            width,
            min_angle: DEFAULT_MIN_ANGLE_DEG.to_radians(),
            max_angle: DEFAULT_MAX_ANGLE_DEG.to_radians(),
            entry: Self::default_entry(width),
        }
    }

    /// The default lane: the left half of the belt, `(0, W/2)`. Not the whole belt: a fence
    /// leaves a gap at its tip for the part to pass, so no first fence catches a part that
    /// arrives in that gap; a feeder puts parts in a lane (a guide upstream).
    pub fn default_entry(width: f64) -> (f64, f64) {
        (0.0, 0.5 * width)
    }

    /// Checks the fields: finite positive width, `0 < min ≤ max < 90°`, a lane inside the
    /// belt with `x₀ < x₁`.
    ///
    /// # Errors
    ///
    /// [`FenceError::InvalidBelt`] naming the field.
    pub fn validate(&self) -> Result<(), FenceError> {
        let bad =
            |field: &'static str, reason: String| Err(FenceError::InvalidBelt { field, reason });
        if !(self.width.is_finite() && self.width > 0.0) {
            return bad(
                "belt width",
                format!("must be finite and positive, got {}", self.width),
            );
        }
        let (lo, hi) = (self.min_angle.to_degrees(), self.max_angle.to_degrees());
        if !(1.0..89.0).contains(&lo) {
            return bad(
                "min angle",
                format!("must be at least 1° and below 89°, got {lo}°"),
            );
        }
        if !(hi.is_finite() && hi >= lo && hi < 89.0) {
            return bad(
                "max angle",
                format!("must be at least the min angle ({lo}°) and below 89°, got {hi}°"),
            );
        }
        let (x0, x1) = self.entry;
        if !(x0.is_finite() && x1.is_finite() && 0.0 <= x0 && x0 < x1 && x1 <= self.width) {
            return bad(
                "entry",
                format!(
                    "must be X0,X1 with 0 ≤ X0 < X1 ≤ the belt width {}, got {x0},{x1}",
                    self.width
                ),
            );
        }
        Ok(())
    }
}

/// Errors of fence design.
#[derive(Debug, thiserror::Error)]
pub enum FenceError {
    /// A belt field is out of range.
    #[error("{field} {reason}")]
    InvalidBelt {
        /// The field (flag) name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// No design exists for this belt; the reason says what would make one fit.
    #[error("no fence design: {reason}")]
    Infeasible {
        /// Why, and what would fit.
        reason: String,
    },
    /// The planner failed for another reason.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The mechanics failed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
}

/// One fence of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fence {
    /// The rail.
    pub side: Side,
    /// Angle `β` to the belt's motion, degrees.
    pub angle_deg: f64,
    /// The equivalent push angle `φ_eq`, degrees (module docs): the stable edge's outward
    /// normal ends at `push_angle_deg + 180`.
    pub push_angle_deg: f64,
    /// Where the fence meets its rail, along the belt (`y`, part units; the first fence
    /// at 0).
    pub position: f64,
    /// Length from the rail to the tip.
    pub length: f64,
    /// Guaranteed belt travel for the alignment: the exact bound for face angle `α`, worst
    /// over the orientations that reach the fence (for the first fence, over every start at
    /// least the start margin from an unstable equilibrium).
    pub guaranteed_distance: f64,
    /// Bound on the exit turn at the tip, degrees (`β`, module docs).
    pub exit_turn_bound_deg: f64,
    /// The world orientations the part may have on leaving the tip, degrees, one window
    /// per final orientation of this fence (`from ≤ to`, unwrapped).
    pub exit_window_deg: Vec<(f64, f64)>,
    /// The smallest distance (degrees) from any orientation of the windows entering this
    /// fence to a breakpoint of its push function; `None` for the first fence.
    pub margin_deg: Option<f64>,
}

/// A fence design for a part on a belt (also the content of `*.fences.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FenceDesign {
    /// Always `"fences"`.
    pub kind: String,
    /// The part's name.
    pub part: String,
    /// The part's geometry hash ([`Part::geometry_hash`]).
    pub part_hash: String,
    /// The part's length unit.
    pub units: String,
    /// Belt width `W`.
    pub belt_width: f64,
    /// Fence angle limits, degrees.
    pub min_angle_deg: f64,
    /// Largest fence angle allowed, degrees.
    pub max_angle_deg: f64,
    /// The entry lane `(x₀, x₁)`.
    pub entry: (f64, f64),
    /// The error of a fence angle as set, degrees (kept on top of the exit windows).
    pub angle_tolerance_deg: f64,
    /// The first fence's distance covers starts at least this far from an unstable
    /// equilibrium, degrees.
    pub start_margin_deg: f64,
    /// The part's circumscribed radius `a` about its CM.
    pub part_radius: f64,
    /// The part's diameter `D`.
    pub part_diameter: f64,
    /// The fences, upstream first.
    pub fences: Vec<Fence>,
    /// From the first fence's anchor to `D` past the last tip.
    pub belt_length: f64,
    /// The final orientations after the last fence is flush, degrees, one per period.
    pub final_orientations_deg: Vec<f64>,
    /// The period of the push function, degrees.
    pub period_deg: f64,
    /// The evidence: exact replay and belt simulation.
    pub verification: FenceEvidence,
}

/// What the design was checked by.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FenceEvidence {
    /// The exact replay passed.
    pub replay_verified: bool,
    /// Initial orientation classes replayed.
    pub classes_checked: usize,
    /// The smallest window margin, degrees (`None` for one fence).
    pub min_margin_deg: Option<f64>,
    /// The belt simulation.
    pub simulation: sim::SimEvidence,
}

/// The model of a fence design: the push function of the part, push angles limited to the
/// two rails' windows (alternating), step distances the exact bound for each fence's face
/// angle.
pub struct FenceModel<'p> {
    part: &'p Part,
    function: StepFunction,
    limits: ActionLimits,
    shift: f64,
    tol: Tolerances,
}

impl<'p> FenceModel<'p> {
    /// The model of `part` with fence angles in `[min_angle, max_angle]` (radians).
    ///
    /// # Window centres
    ///
    /// A fence's exit window is one-sided: `[θ, θ + β]` after a left fence, `[θ − β, θ]`
    /// after a right one, inside `[θ, θ + b]` and `[θ − b, θ]` for `b = max_angle`. The
    /// planner keeps a symmetric margin about the orientation it tracks, so the model
    /// presents the left rail's push angles shifted by `+b/2` ([`FenceModel::push_angle`]
    /// undoes it): the planner then tracks the centre of every window (after a left fence
    /// `φ + b/2 + π − r = θ + b/2`; after a right fence `θ`, which the next, left, fence
    /// meets at `φ + b/2 + π − θ`, again the centre's `ψ` offset by the same `b/2`), and
    /// a margin of `b/2` plus the angle tolerance about it holds the whole window.
    pub fn new(part: &'p Part, min_angle: f64, max_angle: f64, tol: &Tolerances) -> Self {
        let shift = 0.5 * max_angle;
        let left = ActionWindow {
            from: TAU - max_angle + shift,
            to: TAU - min_angle + shift,
            group: 0,
        };
        let right = ActionWindow {
            from: PI + min_angle,
            to: PI + max_angle,
            group: 1,
        };
        Self {
            part,
            function: crate::mechanics::push::push_function(part, tol),
            limits: ActionLimits {
                windows: vec![left, right],
                alternate: true,
            },
            shift,
            tol: *tol,
        }
    }

    /// The rail and fence angle of a planner's action angle (module docs of
    /// [`FenceModel::new`]), `None` outside both windows.
    pub fn push_angle(&self, planner_angle: f64) -> Option<(Side, f64)> {
        let phi = angle::normalize(planner_angle);
        if (PI..1.5 * PI).contains(&phi) {
            Side::of_push_angle(phi)
        } else {
            Side::of_push_angle(phi - self.shift)
        }
    }

    /// The symmetric margin that holds every exit window: half the largest fence angle.
    pub fn window_half_width(&self) -> f64 {
        self.shift
    }
}

impl ActionModel for FenceModel<'_> {
    fn kind(&self) -> PlanKind {
        PlanKind::Push
    }

    fn function(&self) -> &StepFunction {
        &self.function
    }

    fn frame(&self) -> ActionFrame {
        ActionFrame::Limited(self.limits.clone())
    }

    /// # Guarantee
    ///
    /// The exact bound of [`guaranteed_advance`] for the fence's face angle: belt travel
    /// for every support distribution inside the part's circumscribed disk; checked by the
    /// belt simulation ([`sim`]).
    fn step_distance(
        &self,
        action: &Action,
        psi_start: f64,
        _result: f64,
    ) -> Result<f64, MechanicsError> {
        let (side, beta) =
            self.push_angle(action.angle)
                .ok_or(MechanicsError::InvalidParameter {
                    name: "fence push angle",
                    requirement: "on a rail (fence angle strictly between 0 and 90 degrees)",
                    value: action.angle,
                })?;
        Ok(guaranteed_advance(self.part, psi_start, side.alpha(beta), &self.tol)?.exact)
    }
}

/// The part's diameter: the largest distance between two hull vertices.
pub fn diameter(part: &Part) -> f64 {
    let h = part.hull();
    let mut d: f64 = 0.0;
    for (i, p) in h.iter().enumerate() {
        for q in &h[i + 1..] {
            d = d.max((p - q).norm());
        }
    }
    d
}

/// Options of [`design`].
#[derive(Debug, Clone, PartialEq)]
pub struct DesignOptions {
    /// Numerical tolerances.
    pub tolerances: Tolerances,
    /// The error of a fence angle as set (radians), default 0.5°.
    pub angle_tolerance: f64,
    /// Start margin of the first fence (radians), default 1°.
    pub start_margin: f64,
    /// Seed and number of passes of the belt simulation.
    pub sim_seed: u64,
    /// Simulated passes (each a random entry, support and orientation through the whole
    /// design).
    pub sim_passes: usize,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            angle_tolerance: DEFAULT_ANGLE_TOLERANCE,
            start_margin: DEFAULT_START_MARGIN,
            sim_seed: 1,
            sim_passes: sim::DEFAULT_PASSES,
        }
    }
}

/// One fence as planned, before its geometry.
#[derive(Debug, Clone, Copy)]
pub struct PlannedFence {
    /// The rail.
    pub side: Side,
    /// Fence angle (radians).
    pub beta: f64,
    /// Guaranteed belt travel.
    pub distance: f64,
}

/// The geometry of a sequence of fences on a belt (module docs, *Geometry*): positions,
/// lengths and the belt length, or why it does not fit.
///
/// # Errors
///
/// A reason (a string) when the lane is narrower than the part, a fence does not catch
/// what the previous one hands it, or a fence does not leave its tip gap.
pub fn layout(
    fences: &[PlannedFence],
    width: f64,
    entry: (f64, f64),
    a: f64,
    d: f64,
) -> Result<(Vec<(f64, f64)>, f64), String> {
    if entry.1 - entry.0 < d * (1.0 - 1e-12) {
        return Err(format!(
            "the part (diameter {d:.6}) does not fit the entry lane {:.6}..{:.6}",
            entry.0, entry.1
        ));
    }
    let (mut xl, mut xh) = entry;
    let mut y = 0.0;
    let mut out = Vec::with_capacity(fences.len());
    let mut last_tip_y = 0.0;
    for (i, f) in fences.iter().enumerate() {
        let (sb, cb) = f.beta.sin_cos();
        let s_first = match f.side {
            Side::Left => xh / sb,
            Side::Right => (width - xl) / sb,
        };
        let len = length_needed(s_first, a, f.distance, f.beta);
        let proj = len * sb;
        if proj + d > width {
            return Err(format!(
                "fence {} ({} rail, {:.3}°) needs {:.6} across the belt plus the tip gap {:.6} \
                 (the part's diameter), more than the width {:.6}",
                i + 1,
                f.side.name(),
                f.beta.to_degrees(),
                proj,
                d,
                width
            ));
        }
        let tip_x = match f.side {
            Side::Left => proj,
            Side::Right => width - proj,
        };
        let tip_y = y + len * cb;
        out.push((y, len));
        xl = (tip_x - d).max(0.0);
        xh = (tip_x + d).min(width);
        last_tip_y = tip_y;
        y = tip_y + d;
    }
    Ok((out, last_tip_y + d))
}

/// The length of a fence (module docs): `s_first + 2a + X (cos β + sin β)`, rounded up to a
/// multiple of `1e-9 a` (so that a file's rounded value still covers it).
pub fn length_needed(s_first: f64, a: f64, distance: f64, beta: f64) -> f64 {
    let l = s_first + 2.0 * a + distance * (beta.cos() + beta.sin());
    let q = 1e-9 * a;
    (l / q).ceil() * q
}

/// Whether the part leaves the tip of a fence at angle `beta` from its stable hull edge
/// `edge` without the tip catching the next edge (module docs: the hull's interior angle at
/// the trailing end `A` below `180° − β`), with `margin` radians to spare.
pub fn releases_cleanly(part: &Part, edge: usize, side: Side, beta: f64, margin: f64) -> bool {
    let h = part.hull();
    let m = h.len();
    // Left rail: the counter-clockwise edge runs from the leading end to the trailing end.
    let a_idx = match side {
        Side::Left => (edge + 1) % m,
        Side::Right => edge,
    };
    let prev = h[(a_idx + m - 1) % m];
    let next = h[(a_idx + 1) % m];
    let p = h[a_idx];
    let u = prev - p;
    let v = next - p;
    let interior = u.y.atan2(u.x) - v.y.atan2(v.x);
    let interior = angle::normalize(interior);
    interior < PI - beta - margin
}

/// The hull edge whose outward normal (part frame) is `normal`, if any.
pub fn edge_of_normal(part: &Part, normal: f64, tol: f64) -> Option<usize> {
    let h = part.hull();
    (0..h.len())
        .find(|&k| angle::diff(crate::geometry::hull::edge_normal(h, k), normal).abs() <= tol)
}

/// Designs the fences for `part` on `belt`: fewest fences, then shortest belt, verified by
/// exact replay and by the belt simulation before it is returned.
///
/// # Errors
///
/// [`FenceError::InvalidBelt`] for bad belt fields; [`FenceError::Infeasible`] with the
/// reason and what would fit (the smallest belt width, or the angle range needed);
/// [`FenceError::Plan`] when the replay or the simulation fails (a bug, reported rather than
/// written).
pub fn design(part: &Part, belt: &Belt, opts: &DesignOptions) -> Result<FenceDesign, FenceError> {
    belt.validate()?;
    let a = part.radius();
    let d = diameter(part);
    if belt.entry.1 - belt.entry.0 < d * (1.0 - 1e-12) {
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part's diameter {d:.6} is wider than the entry lane {}..{} (every \
                 orientation must fit): give a lane at least {d:.6} wide",
                belt.entry.0, belt.entry.1
            ),
        });
    }
    let knives = crate::action::robust::knife_edges(
        part,
        PlanKind::Push,
        &crate::action::robust::PartTolerances::default_for(part),
    );
    if !knives.is_empty() {
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part has {} knife edge(s): an edge whose stability against a fence flips \
                 within the default part tolerances (0.001 a for the CM), so the part may stop \
                 there or go on (see `pushplan part`)",
                knives.len()
            ),
        });
    }
    let Search {
        best,
        geometry_failures,
        plan_failure,
    } = search(part, belt, opts)?;
    let Some(mut design) = best else {
        // The smallest width over every plan that failed only for its geometry.
        let narrowest = geometry_failures
            .iter()
            .map(|(fences, reason)| (smallest_width(fences, belt, a, d), reason))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        if let Some((w, reason)) = narrowest {
            return Err(FenceError::Infeasible {
                reason: format!(
                    "{reason}; the smallest belt width that fits a design is {w:.6}{}",
                    if belt.entry == Belt::default_entry(belt.width) {
                        " (with the default lane, the left half of the belt)"
                    } else {
                        " (with the same entry lane)"
                    }
                ),
            });
        }
        return Err(FenceError::Infeasible {
            reason: format!(
                "no sequence of alternating fences with angles {:.1}°..{:.1}° orients the part: \
                 {}; {}",
                belt.min_angle.to_degrees(),
                belt.max_angle.to_degrees(),
                plan_failure.unwrap_or_else(|| "no plan".into()),
                wider_ranges(part, belt, opts)
            ),
        });
    };
    let evidence = sim::simulate_design(
        part,
        &design,
        opts.sim_seed,
        opts.sim_passes,
        &opts.tolerances,
    )?;
    if evidence.failures > 0
        || evidence.max_travel_ratio > 1.0
        || evidence.max_exit_turn_ratio > 1.0
    {
        return Err(FenceError::Plan(PlanError::Unorientable {
            reason: format!(
                "the belt simulation failed: {} failures, largest travel ratio {:.4}, largest exit \
                 turn ratio {:.4}{}",
                evidence.failures,
                evidence.max_travel_ratio,
                evidence.max_exit_turn_ratio,
                evidence
                    .first_failure
                    .as_ref()
                    .map(|s| format!(" (first: {s})"))
                    .unwrap_or_default()
            ),
        }));
    }
    design.verification.simulation = evidence;
    Ok(design)
}

/// The smallest belt width (entry lane scaled with it when it is the default) at which
/// `fences` fit, by bisection.
fn smallest_width(fences: &[PlannedFence], belt: &Belt, a: f64, d: f64) -> f64 {
    let fits = |w: f64| {
        let entry = if belt.entry == Belt::default_entry(belt.width) {
            Belt::default_entry(w)
        } else {
            belt.entry
        };
        entry.1 <= w && layout(fences, w, entry, a, d).is_ok()
    };
    let mut hi = belt.width.max(d);
    let mut n = 0;
    while !fits(hi) && n < 60 {
        hi *= 2.0;
        n += 1;
    }
    let mut lo = 0.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// A design with the fences' rails and angles and nothing else computed yet.
fn provisional_design(
    part: &Part,
    belt: &Belt,
    sides: &[(Side, f64)],
    opts: &DesignOptions,
) -> FenceDesign {
    FenceDesign {
        kind: "fences".into(),
        part: part.name().to_string(),
        part_hash: part.geometry_hash(),
        units: part.units().to_string(),
        belt_width: belt.width,
        min_angle_deg: belt.min_angle.to_degrees(),
        max_angle_deg: belt.max_angle.to_degrees(),
        entry: belt.entry,
        angle_tolerance_deg: opts.angle_tolerance.to_degrees(),
        start_margin_deg: opts.start_margin.to_degrees(),
        part_radius: part.radius(),
        part_diameter: diameter(part),
        fences: sides
            .iter()
            .map(|&(side, beta)| Fence {
                side,
                angle_deg: beta.to_degrees(),
                push_angle_deg: side.push_angle(beta).to_degrees(),
                position: 0.0,
                length: 0.0,
                guaranteed_distance: 0.0,
                exit_turn_bound_deg: exit_turn_bound(beta).to_degrees(),
                exit_window_deg: Vec::new(),
                margin_deg: None,
            })
            .collect(),
        belt_length: 0.0,
        final_orientations_deg: Vec::new(),
        period_deg: 0.0,
        verification: FenceEvidence {
            replay_verified: false,
            classes_checked: 0,
            min_margin_deg: None,
            simulation: sim::SimEvidence::default(),
        },
    }
}

/// Fills in the geometry and the replay's findings, or says why the geometry does not fit.
fn complete(
    part: &Part,
    belt: &Belt,
    mut design: FenceDesign,
    replay: &crate::verify::fences::FenceReplayReport,
    planned: &[PlannedFence],
) -> Result<FenceDesign, String> {
    let (geom, belt_length) = layout(
        planned,
        belt.width,
        belt.entry,
        part.radius(),
        diameter(part),
    )?;
    for ((f, r), (&(y, len), p)) in design
        .fences
        .iter_mut()
        .zip(&replay.fences)
        .zip(geom.iter().zip(planned))
    {
        f.position = y;
        f.length = len;
        f.guaranteed_distance = p.distance;
        f.exit_window_deg = r.exit_windows_deg.clone();
        f.margin_deg = r.margin_deg;
    }
    design.belt_length = belt_length;
    design.final_orientations_deg = replay.final_orientations_deg.clone();
    design.period_deg = replay.period_deg;
    design.verification.replay_verified = true;
    design.verification.classes_checked = replay.classes_checked;
    design.verification.min_margin_deg = replay.min_margin_deg;
    Ok(design)
}

/// What [`search`] found.
struct Search {
    best: Option<FenceDesign>,
    geometry_failures: Vec<(Vec<PlannedFence>, String)>,
    plan_failure: Option<String>,
}

/// The planner's loop over the largest fence angle (module docs, *Planner*): the best
/// design that fits (not yet simulated), the plans that failed only for their geometry, and
/// the reason of the widest windows' failure.
fn search(part: &Part, belt: &Belt, opts: &DesignOptions) -> Result<Search, FenceError> {
    let tol = opts.tolerances;
    let mut caps = Vec::new();
    let mut b = belt.max_angle;
    let step = ANGLE_STEP_DEG.to_radians();
    while b >= belt.min_angle - 1e-12 {
        caps.push(b);
        b -= step;
    }
    if caps.last().is_none_or(|&c| c > belt.min_angle + 1e-12) {
        caps.push(belt.min_angle);
    }
    let mut best: Option<FenceDesign> = None;
    let mut geometry_failures: Vec<(Vec<PlannedFence>, String)> = Vec::new();
    let mut plan_failure: Option<String> = None;
    for &cap in &caps {
        let margin = 0.5 * cap + opts.angle_tolerance;
        if margin >= 0.25 * PI {
            plan_failure.get_or_insert(format!(
                "fence angles up to {:.1}° hand on exit windows too wide to plan with (the \
                 margins must stay below 45°)",
                cap.to_degrees()
            ));
            continue;
        }
        let model = FenceModel::new(part, belt.min_angle, cap, &tol);
        let popts = PlanOptions {
            tolerances: tol,
            angle_tolerance: margin,
            start_margin: opts.start_margin,
            ..PlanOptions::default()
        };
        let plan = match crate::planners::plan(&model, &popts) {
            Ok(p) => p,
            Err(e @ (PlanError::Unorientable { .. } | PlanError::SearchLimit { .. })) => {
                // Keep the widest windows' reason.
                plan_failure.get_or_insert(format!(
                    "with fence angles up to {:.1}° every exit window is up to that wide and \
                     the next fence must hold it with {:.2}° to spare on each side of its \
                     centre: {e}",
                    cap.to_degrees(),
                    margin.to_degrees()
                ));
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        let sides: Vec<(Side, f64)> = plan
            .steps
            .iter()
            .map(|s| model.push_angle(s.angle).expect("a window's angle"))
            .collect();
        let provisional = provisional_design(part, belt, &sides, opts);
        let replay = crate::verify::fences::replay(part, &provisional, &tol);
        if !replay.verified {
            plan_failure = Some(format!(
                "the plan for fence angles up to {:.1}° does not replay: {}",
                cap.to_degrees(),
                replay.problems.join("; ")
            ));
            continue;
        }
        // Clean release at every tip, from every edge the fence leaves the part on.
        let mut release_ok = true;
        for ((side, beta), r) in sides.iter().zip(&replay.fences) {
            for w in &r.exit_windows_deg {
                let theta = w.0.to_radians() + if *side == Side::Left { 0.0 } else { *beta };
                let normal = angle::normalize(side.push_angle(*beta) + PI - theta);
                match edge_of_normal(part, normal, 1e-6) {
                    Some(e) if releases_cleanly(part, e, *side, *beta, tol.angle) => {}
                    _ => release_ok = false,
                }
            }
        }
        if !release_ok {
            plan_failure.get_or_insert(format!(
                "with fence angles up to {:.1}° the tip would catch the part on the next edge \
                 (a hull corner wider than 180° minus the fence angle)",
                cap.to_degrees()
            ));
            continue;
        }
        let planned: Vec<PlannedFence> = sides
            .iter()
            .zip(&replay.fences)
            .map(|(&(side, beta), r)| PlannedFence {
                side,
                beta,
                distance: r.distance,
            })
            .collect();
        match complete(part, belt, provisional, &replay, &planned) {
            Ok(design) => {
                let better = match &best {
                    None => true,
                    Some(b) => {
                        design.fences.len() < b.fences.len()
                            || (design.fences.len() == b.fences.len()
                                && design.belt_length < b.belt_length)
                    }
                };
                if better {
                    best = Some(design);
                }
            }
            Err(reason) => geometry_failures.push((planned, reason)),
        }
    }
    Ok(Search {
        best,
        geometry_failures,
        plan_failure,
    })
}

/// Which wider angle ranges would give a design (the belt's width aside), in words.
fn wider_ranges(part: &Part, belt: &Belt, opts: &DesignOptions) -> String {
    let lo0 = belt.min_angle.to_degrees();
    let hi0 = belt.max_angle.to_degrees();
    for (lo, hi) in [(5.0, 45.0), (5.0, 60.0), (2.0, 80.0)] {
        if lo >= lo0 - 1e-9 && hi <= hi0 + 1e-9 {
            continue;
        }
        let wider = Belt {
            min_angle: f64::min(lo, lo0).to_radians(),
            max_angle: f64::max(hi, hi0).to_radians(),
            ..*belt
        };
        if let Ok(s) = search(part, &wider, opts) {
            if s.best.is_some() || !s.geometry_failures.is_empty() {
                return format!(
                    "with fence angles {:.1}°..{:.1}° a sequence exists (--min-angle {} \
                     --max-angle {}; it may need a wider belt)",
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees(),
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees()
                );
            }
        }
    }
    "no wider range up to 2°..80° gives one either (the exit windows, each as wide as its \
     fence's angle, do not fit the part's capture intervals)"
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::align::{orientation_after, psi_facing_fence};

    /// The equivalent push angle gives the same facing normal and the same final
    /// orientation as the slanted fence of `mechanics::align` moving along −y.
    #[test]
    fn a_fence_is_a_push_along_its_normal() {
        for side in [Side::Left, Side::Right] {
            for beta in [10f64, 30.0, 55.0, 80.0] {
                let beta = beta.to_radians();
                let phi = side.push_angle(beta);
                assert_eq!(Side::of_push_angle(phi).map(|x| x.0), Some(side));
                assert!((Side::of_push_angle(phi).unwrap().1 - beta).abs() < 1e-12);
                for theta in [0.0, 1.0, 2.5, 4.0] {
                    let a = psi_facing_fence(theta, 1.5 * PI, side.alpha(beta));
                    let b = angle::normalize(phi + PI - theta);
                    assert!(angle::diff(a, b).abs() < 1e-12);
                    let r = 0.7;
                    let o1 = orientation_after(r, 1.5 * PI, side.alpha(beta));
                    let o2 = angle::normalize(phi + PI - r);
                    assert!(angle::diff(o1, o2).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn belt_fields_are_checked_by_name() {
        let mut b = Belt::new(100.0);
        assert!(b.validate().is_ok());
        b.entry = (60.0, 40.0);
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt { field: "entry", .. })
        ));
        let mut b = Belt::new(100.0);
        b.max_angle = 5f64.to_radians();
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt {
                field: "max angle",
                ..
            })
        ));
        let b = Belt::new(f64::NAN);
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt {
                field: "belt width",
                ..
            })
        ));
    }
}
