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
//! A fence design is planned by its own search ([`search`]) over sets of exit windows,
//! with every fence's own angle. It is not a [`crate::action::PlanKind`]: `PlanKind::model(part,
//! tol)` builds a model from the part alone while a fence design needs a belt (width, angle
//! limits, entry lane), its steps carry exit windows rather than points, and its file states
//! geometry (rails, positions, lengths, exit windows) that a [`crate::plan::StrategyFile`]
//! has no fields for. Its file is a [`FenceDesign`] (`strategies/NAME.fences.ron`), and
//! `pushplan batch` plans it beside the plan kinds when given a belt.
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
//! `[θ − β, θ]` (right), `θ` the flush orientation. Its far end, where the edge is parallel
//! to the belt, does not depend on the fence's angle; an error `e` of the angle as set
//! moves the flush end by `e`, so the planner and the replay widen each window by the angle
//! tolerance `ε` at its flush end. A design is valid only when every window lies inside one
//! capture interval of the next fence's push function with more than `ε` plus the part
//! tolerances' angle allowance `λ` ([`crate::action::robust::angle_allowance`]) to spare at
//! both ends ([`crate::verify::fences`] replays the windows and reports the smallest margin).
//!
//! # What alternating fences can orient
//!
//! In the part's frame, the fence after a left fence at `β` meets the part's normals
//! `r + 180° + [β', β' + β]` (`r` the edge the part rested on, `β'` the next fence's angle),
//! and the fence after a right fence meets `r + 180° − [β' + β, β']`: the next fence always
//! pushes the part from roughly the other side, within `β' + β` of straight across. Had the
//! part left each tip flush (no exit turn), the offset would be `β + β' − 180°`, anything in
//! `(−180°, 0°)` (the flush-exit model of Wiegley, Goldberg, Peshkin & Brokowski 1996, in
//! which every polygonal part has a fence design); the exit turn takes the previous fence's
//! angle out of the offset. A part
//! whose capture intervals are narrow relative to these windows, or whose opposite edges no
//! capture interval can join (two normals 180° apart never lie in one interval narrower
//! than 180°), is then refused: the refusal names the fewest edges any sequence leaves it
//! on. The exit-turn bound is not what is loose: the belt simulation turns parts by up to
//! 0.996 of it (module docs of [`sim`]). Symmetric parts (the rectangle, the square, the
//! triangle, the 24-tooth gear with fences below 15°) have designs.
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
//! Fewest fences, then shortest belt ([`design`], [`search`]): a breadth-first search over
//! states `(rail, angle, set of resting edges)`, fence angles on a grid of
//! [`ANGLE_STEP_DEG`] from the smallest to the largest allowed, each layer laid out on the
//! belt (the shortest way into each state is kept). The search stops at the first layer
//! with a design that fits, or when a layer reaches no new state (no longer sequence can
//! help), or at [`MAX_FENCES`]. Infeasible requests are [`FenceError::Infeasible`] with the
//! reason and what would make them fit (the smallest belt width, or the angle range
//! needed).

pub mod catalog;
pub mod exit;
pub mod file;
pub mod search;
pub mod sim;

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::action::robust::PartTolerances;
use crate::action::PlanKind;
use crate::angle;
use crate::error::{MechanicsError, PlanError};
use crate::geometry::Part;
use crate::mechanics::StepFunction;
use crate::planners::{DEFAULT_ANGLE_TOLERANCE, DEFAULT_START_MARGIN};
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

/// The default grid step (degrees) of the fence angles the planner tries: 0.5°, about the
/// precision a fence bracket is set to by hand (the angle tolerance covers the rest).
pub const ANGLE_STEP_DEG: f64 = 0.5;

/// How far (in part diameters) the first fence must catch the part from its anchor rail:
/// a part arriving against the rail meets the fence next to its anchor, in the corner
/// between rail and fence, and turning there can swing a corner through the rail (the belt
/// simulation found it, [`sim`]: about 0.15% of passes, corners up to 0.08 mm through,
/// with the lane starting at the rail). Every point of the part lies within `D` of its
/// contact with the fence, so with the contact starting `D` off the rail the part stays
/// clear as long as the contact does not slide back towards the anchor by more than its
/// turn brings it in; that is not proved here, it is checked: the belt simulation tests
/// every step of every pass against the rails, and found no rail contact with the lane a
/// radius or more off the rail.
pub const RAIL_CLEARANCE_DIAMETERS: f64 = 1.0;

/// The most fences the planner tries before it gives up.
pub const MAX_FENCES: usize = 12;

/// The most states of one layer of the planner's search.
pub const MAX_STATES: usize = 200_000;

/// The belt width the catalog (`strategies/`) uses: this many part diameters.
pub const CATALOG_BELT_DIAMETERS: f64 = 12.0;

/// The rail a fence is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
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
    /// `None`: the default lane for the part ([`Belt::default_entry`]).
    pub entry: Option<(f64, f64)>,
}

impl Belt {
    /// A belt of width `width` with the default angle limits and entry lane
    /// ([`Belt::default_entry`]).
    pub fn new(width: f64) -> Self {
        Self {
            width,
            min_angle: DEFAULT_MIN_ANGLE_DEG.to_radians(),
            max_angle: DEFAULT_MAX_ANGLE_DEG.to_radians(),
            entry: None,
        }
    }

    /// The default lane for a part of diameter `d`: from `d` off the left rail to the
    /// middle of the belt, `(D, W/2)`. Not the whole belt: a fence leaves a gap at its tip
    /// for the part to pass, so no first fence catches a part that arrives in that gap (a
    /// feeder puts parts in a lane, with a guide upstream); and not from the rail itself:
    /// the first fence must catch the part at least `D` from its anchor rail
    /// ([`RAIL_CLEARANCE_DIAMETERS`]).
    pub fn default_entry(width: f64, d: f64) -> (f64, f64) {
        (RAIL_CLEARANCE_DIAMETERS * d, 0.5 * width)
    }

    /// The lane for a part of diameter `d`: the given one or the default.
    pub fn lane(&self, d: f64) -> (f64, f64) {
        self.entry
            .unwrap_or_else(|| Self::default_entry(self.width, d))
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
        let Some((x0, x1)) = self.entry else {
            return Ok(());
        };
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
    /// The error of a fence angle as set, degrees: each exit window is widened by it at its
    /// flush end, and each window keeps more than it plus the angle allowance from every
    /// breakpoint of the next fence.
    pub angle_tolerance_deg: f64,
    /// The CM of a part as made lies within this distance of the drawing's.
    #[serde(default)]
    pub cm_tolerance: f64,
    /// Every vertex of a part as made lies within this distance of the drawing's.
    #[serde(default)]
    pub vertex_tolerance: f64,
    /// How far the part tolerances may turn a breakpoint and a stable normal towards each
    /// other, degrees ([`crate::action::robust::angle_allowance`]): kept on top of the angle
    /// tolerance by every window.
    #[serde(default)]
    pub angle_allowance_deg: f64,
    /// For a part symmetric only to within its tolerances, how far (degrees) its copies
    /// differ: the design orients it modulo that symmetry (`period_deg`), every margin
    /// keeping this difference too, and the final orientations are one to within it.
    /// `0` for a part with no such near symmetry.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub symmetry_slack_deg: f64,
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

fn is_zero(x: &f64) -> bool {
    *x == 0.0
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
    /// Grid step of the fence angles tried (radians), default [`ANGLE_STEP_DEG`].
    pub angle_step: f64,
    /// The part tolerances (`None`: [`PartTolerances::default_for`] the part).
    pub part_tolerances: Option<PartTolerances>,
    /// Most fences tried, default [`MAX_FENCES`].
    pub max_fences: usize,
    /// Most states of one layer of the search, default [`MAX_STATES`].
    pub max_states: usize,
}

impl DesignOptions {
    /// The part tolerances for `part`.
    pub fn part_tolerances_for(&self, part: &Part) -> PartTolerances {
        self.part_tolerances
            .unwrap_or_else(|| PartTolerances::default_for(part))
    }

    /// Checks the fields.
    ///
    /// # Errors
    ///
    /// [`FenceError::InvalidBelt`] naming the option.
    pub fn validate(&self) -> Result<(), FenceError> {
        let bad =
            |field: &'static str, reason: String| Err(FenceError::InvalidBelt { field, reason });
        let deg = self.angle_tolerance.to_degrees();
        if !(deg.is_finite() && (0.0..10.0).contains(&deg)) {
            return bad(
                "angle tolerance",
                format!("must be at least 0 and below 10 degrees, got {deg}"),
            );
        }
        let step = self.angle_step.to_degrees();
        if !(step.is_finite() && (0.01..=10.0).contains(&step)) {
            return bad(
                "angle step",
                format!("must be between 0.01 and 10 degrees, got {step}"),
            );
        }
        if let Some(pt) = self.part_tolerances {
            for (field, v) in [("cm tolerance", pt.cm), ("vertex tolerance", pt.vertex)] {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(field, format!("must be finite and at least 0, got {v}"));
                }
            }
        }
        if self.max_fences == 0 {
            return bad("max fences", "must be at least 1".into());
        }
        Ok(())
    }
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            angle_tolerance: DEFAULT_ANGLE_TOLERANCE,
            start_margin: DEFAULT_START_MARGIN,
            sim_seed: 1,
            sim_passes: sim::DEFAULT_PASSES,
            angle_step: ANGLE_STEP_DEG.to_radians(),
            part_tolerances: None,
            max_fences: MAX_FENCES,
            max_states: MAX_STATES,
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

/// Where the layout of a sequence of fences stands after some of them (module docs,
/// *Geometry*): the `x` range the next fence must catch, and where it may start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Lowest `x` of the part's points as it reaches the next fence.
    pub xl: f64,
    /// Highest `x`.
    pub xh: f64,
    /// Where the next fence meets its rail: `D` past the last tip (the belt's length once
    /// the last fence is placed).
    pub next_y: f64,
}

impl Layout {
    /// Before the first fence: the entry lane, and the first fence at `y = 0`.
    pub fn start(entry: (f64, f64)) -> Self {
        Self {
            xl: entry.0,
            xh: entry.1,
            next_y: 0.0,
        }
    }

    /// Places fence number `index` (0-based, for messages): the layout after it and the
    /// fence's `(position, length)`.
    ///
    /// # Errors
    ///
    /// The reason, when `check` is set and the fence does not leave its tip gap on a belt
    /// of `width`.
    pub fn place(
        &self,
        index: usize,
        f: &PlannedFence,
        width: f64,
        a: f64,
        d: f64,
        check: bool,
    ) -> Result<(Layout, (f64, f64)), String> {
        let (sb, cb) = f.beta.sin_cos();
        let s_first = match f.side {
            Side::Left => self.xh / sb,
            Side::Right => (width - self.xl) / sb,
        };
        let len = length_needed(s_first, a, f.distance, f.beta);
        let proj = len * sb;
        if check && proj + d > width {
            return Err(format!(
                "fence {} ({} rail, {:.3}°) needs {:.6} across the belt plus the tip gap {:.6} \
                 (the part's diameter), more than the width {:.6}",
                index + 1,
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
        let y = self.next_y;
        let tip_y = y + len * cb;
        Ok((
            Layout {
                xl: (tip_x - d).max(0.0),
                xh: (tip_x + d).min(width),
                next_y: tip_y + d,
            },
            (y, len),
        ))
    }
}

/// The geometry of a sequence of fences on a belt (module docs, *Geometry*): positions,
/// lengths and the belt length, or why it does not fit.
///
/// # Errors
///
/// A reason (a string) when the lane is narrower than the part or a fence does not leave
/// its tip gap.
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
    let mut at = Layout::start(entry);
    let mut out = Vec::with_capacity(fences.len());
    for (i, f) in fences.iter().enumerate() {
        let (next, placed) = at.place(i, f, width, a, d, true)?;
        out.push(placed);
        at = next;
    }
    Ok((out, at.next_y))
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
    beta + margin < release_limit(part, edge, side)
}

/// The fence angle (radians) below which the part leaves a fence on `side` from its hull
/// edge `edge` without the tip catching the next edge: `180°` minus the hull's interior
/// angle at the edge's trailing end ([`releases_cleanly`]).
pub fn release_limit(part: &Part, edge: usize, side: Side) -> f64 {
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
    PI - angle::normalize(interior)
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
    opts.validate()?;
    let d = diameter(part);
    let pt = opts.part_tolerances_for(part);
    let knives = PlanKind::Push.knife_edges(part, &pt);
    if !knives.is_empty() {
        let names: Vec<String> = knives
            .iter()
            .map(|k| format!("the edge with normal {:.3}°", k.normal.to_degrees()))
            .collect();
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part has {} knife edge(s), {}: an edge whose stability against a fence \
                 flips within the part tolerances (CM {:.6}, vertices {:.6}), so the part may \
                 stop there or go on, and no fence design can hold for both (see `pushplan \
                 part`; smaller --cm-tol / --vertex-tol may settle it)",
                knives.len(),
                names.join(", "),
                pt.cm,
                pt.vertex
            ),
        });
    }
    let tol = opts.tolerances;
    let allowance = PlanKind::Push.angle_allowance(part, &pt);
    let f = crate::mechanics::push::push_function(part, &tol);
    // A part symmetric only to within its tolerances is planned on its symmetrized push
    // function, every margin also keeping the difference ignored (as `plan` does,
    // [`crate::planners::part`]); the replay runs on the part's own function.
    let (f, slack) = match f.near_symmetry(opts.angle_tolerance + allowance) {
        Some((g, off)) if off > tol.angle => (g, off),
        _ => (f, 0.0),
    };
    let planner = Planner {
        part,
        diameter: d,
        f: &f,
        opts,
        allowance: allowance + slack,
        slack,
    };
    let lane = belt.lane(d);
    if lane.1 - lane.0 < d * (1.0 - 1e-12) {
        let what = if belt.entry.is_none() {
            // The default lane grows with the belt.
            match planner.smallest_width(belt)? {
                Some(w) => format!(
                    "the default lane runs from a part diameter off the left rail to the middle \
                     of the belt; the smallest belt width that fits a design is {w:.6}"
                ),
                None => "the default lane runs from a part diameter off the left rail to the \
                         middle of the belt, and no belt width up to 2²⁰ times this one fits a \
                         design"
                    .into(),
            }
        } else {
            format!("give a lane at least {d:.6} wide")
        };
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part's diameter {d:.6} is wider than the entry lane {}..{} (every \
                 orientation must fit): {what}",
                lane.0, lane.1
            ),
        });
    }
    let given = belt;
    let belt = &Belt {
        entry: Some(lane),
        ..*given
    };
    let found = planner.search(belt)?;
    let Some(planned) = found.best else {
        let lane = if given.entry.is_none() {
            " (with the default lane, from a part diameter off the left rail to the middle)"
        } else {
            " (with the same entry lane)"
        };
        if let Some((fences, reason)) = found.misfits.iter().min_by_key(|(f, _)| f.len()) {
            let what = match planner.smallest_width(given)? {
                Some(w) => format!("the smallest belt width that fits a design is {w:.6}{lane}"),
                None => format!(
                    "no belt width up to 2²⁰ times this one fits a design{lane}: a fence on the \
                     other rail must reach past the part where the previous one leaves it and \
                     still leave a gap as wide as the part at its tip; give a lane away from \
                     the rails (--entry) or other angles"
                ),
            };
            return Err(FenceError::Infeasible {
                reason: format!(
                    "{} fence(s) orient the part but no design fits the belt ({reason}); {what}",
                    fences.len()
                ),
            });
        }
        let closest = match &found.closest {
            Some((normals, n)) if normals.len() > 1 => {
                let list: Vec<String> = normals
                    .iter()
                    .map(|r| format!("{:.3}°", r.to_degrees()))
                    .collect();
                format!(
                    " (the fewest edges any sequence leaves the part on is {}, normals {}, \
                     after {n} fence(s))",
                    normals.len(),
                    list.join(", ")
                )
            }
            _ => String::new(),
        };
        return Err(FenceError::Infeasible {
            reason: format!(
                "no sequence of alternating fences with angles {:.1}°..{:.1}° orients the part: \
                 {}{closest}; {}",
                belt.min_angle.to_degrees(),
                belt.max_angle.to_degrees(),
                found.reason.unwrap_or_else(|| "no plan".into()),
                planner.wider_ranges(belt)
            ),
        });
    };
    let sides: Vec<(Side, f64)> = planned.iter().map(|p| (p.side, p.beta)).collect();
    let mut provisional = provisional_design(part, belt, &sides, opts, &pt, allowance);
    let replay = crate::verify::fences::replay(part, &provisional, &tol);
    provisional.symmetry_slack_deg = replay.symmetry_slack_deg;
    if !replay.verified {
        return Err(FenceError::Plan(PlanError::Unorientable {
            reason: format!(
                "the planned fences do not replay: {}",
                replay.problems.join("; ")
            ),
        }));
    }
    let replayed: Vec<PlannedFence> = sides
        .iter()
        .zip(&replay.fences)
        .map(|(&(side, beta), r)| PlannedFence {
            side,
            beta,
            distance: r.distance,
        })
        .collect();
    let mut design = complete(part, belt, provisional, &replay, &replayed).map_err(|reason| {
        FenceError::Plan(PlanError::Unorientable {
            reason: format!("the replayed distances do not fit the planned layout: {reason}"),
        })
    })?;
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

/// What the planner's searches for one part share: the push function planned on (the
/// part's own, or its symmetrized one for a near-symmetric part), the options, the angle
/// allowance every margin keeps and the symmetry slack.
struct Planner<'a> {
    part: &'a Part,
    /// The part's diameter ([`diameter`]), computed once.
    diameter: f64,
    f: &'a StepFunction,
    opts: &'a DesignOptions,
    allowance: f64,
    slack: f64,
}

impl Planner<'_> {
    /// The search ([`search`]) on `belt`.
    fn search(&self, belt: &Belt) -> Result<search::Found, FenceError> {
        let (part, opts) = (self.part, self.opts);
        let params = search::SearchParams {
            min_angle: belt.min_angle,
            max_angle: belt.max_angle,
            step: opts.angle_step,
            angle_tolerance: opts.angle_tolerance,
            allowance: self.allowance,
            start_margin: opts.start_margin,
            max_fences: opts.max_fences,
            max_states: opts.max_states,
            normal_match: 1e-6 + self.slack,
        };
        let geometry = search::BeltGeometry {
            width: belt.width,
            entry: belt.lane(self.diameter),
            a: part.radius(),
            d: self.diameter,
        };
        search::search(part, self.f, &opts.tolerances, params, geometry).map_err(|reason| {
            FenceError::Plan(PlanError::Unorientable {
                reason: format!("the exact bound failed: {reason}"),
            })
        })
    }

    /// The smallest belt width (the entry lane scaled with it when it is the default) at
    /// which the search finds a design that fits, by bisection between the belt's width (no
    /// design) and the first of its doublings that has one; `None` when no width up to
    /// `2²⁰` times the belt's has one.
    fn smallest_width(&self, belt: &Belt) -> Result<Option<f64>, FenceError> {
        let d = self.diameter;
        let fits = |w: f64| -> Result<bool, FenceError> {
            let b = Belt { width: w, ..*belt };
            let lane = b.lane(d);
            Ok(lane.1 <= w && lane.1 - lane.0 >= d && self.search(&b)?.best.is_some())
        };
        let mut lo = belt.width;
        let mut hi = 2.0 * belt.width;
        let mut n = 0;
        while !fits(hi)? {
            if n == 20 {
                return Ok(None);
            }
            lo = hi;
            hi *= 2.0;
            n += 1;
        }
        while hi - lo > 1e-7 * hi {
            let mid = 0.5 * (lo + hi);
            if fits(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(hi))
    }

    /// Which wider angle ranges would give a design (the belt's width aside), in words.
    fn wider_ranges(&self, belt: &Belt) -> String {
        let lo0 = belt.min_angle.to_degrees();
        let hi0 = belt.max_angle.to_degrees();
        let widest = Belt {
            min_angle: 2f64.to_radians(),
            max_angle: 80f64.to_radians(),
            ..*belt
        };
        // The search on the widest range, when the loop below makes it.
        let mut widest_found: Option<search::Found> = None;
        for (lo, hi) in [(5.0, 45.0), (5.0, 60.0), (2.0, 80.0)] {
            if lo >= lo0 - 1e-9 && hi <= hi0 + 1e-9 {
                continue;
            }
            let wider = Belt {
                min_angle: f64::min(lo, lo0).to_radians(),
                max_angle: f64::max(hi, hi0).to_radians(),
                ..*belt
            };
            let Ok(s) = self.search(&wider) else {
                continue;
            };
            if let Some(n) = s.fewest {
                return format!(
                    "with fence angles {:.1}°..{:.1}° a sequence of {n} fence(s) exists \
                     (--min-angle {} --max-angle {}; it may need a wider belt)",
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees(),
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees()
                );
            }
            if wider == widest {
                widest_found = Some(s);
            }
        }
        let caught = match widest_found {
            Some(s) => s.caught,
            None => self.search(&widest).is_ok_and(|s| s.caught),
        };
        if caught {
            "no wider range up to 2°..80° gives one either: at every such angle the tip would \
             catch the part"
                .into()
        } else {
            "no wider range up to 2°..80° gives one either: the exit windows (each as wide as \
             its fence's angle, since the part may leave the tip anywhere between flush and its \
             edge parallel to the belt) do not fit the part's capture intervals"
                .into()
        }
    }
}

/// A design with the fences' rails and angles and nothing else computed yet.
fn provisional_design(
    part: &Part,
    belt: &Belt,
    sides: &[(Side, f64)],
    opts: &DesignOptions,
    pt: &PartTolerances,
    allowance: f64,
) -> FenceDesign {
    FenceDesign {
        kind: "fences".into(),
        part: part.name().to_string(),
        part_hash: part.geometry_hash(),
        units: part.units().to_string(),
        belt_width: belt.width,
        min_angle_deg: belt.min_angle.to_degrees(),
        max_angle_deg: belt.max_angle.to_degrees(),
        entry: belt.lane(diameter(part)),
        angle_tolerance_deg: opts.angle_tolerance.to_degrees(),
        cm_tolerance: pt.cm,
        vertex_tolerance: pt.vertex,
        angle_allowance_deg: allowance.to_degrees(),
        symmetry_slack_deg: 0.0,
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
        belt.lane(diameter(part)),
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
        b.entry = Some((60.0, 40.0));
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
