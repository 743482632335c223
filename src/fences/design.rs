//! A fence design and its fences, as planned and as written to `*.fences.ron`:
//! [`FenceDesign`].

use serde::{Deserialize, Serialize};

use crate::action::kind::FileKind;
use crate::fences::belt::Side;
use crate::fences::sim::evidence::SimEvidence;
use crate::fences::tail::Tail;

/// One fence of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fence {
    /// The rail.
    pub side: Side,
    /// Angle `β` to the belt's motion, degrees.
    pub angle_deg: f64,
    /// The equivalent push angle `φ_eq`, degrees (`docs/fences.md`): the stable edge's outward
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
    /// Bound on the exit turn at the tip, degrees: the fence's angle `β` or its tail's end
    /// angle, plus the angle tolerance (the real fence may be set that far off; `docs/fences.md`).
    pub exit_turn_bound_deg: f64,
    /// The world orientations the part may have on leaving the tip, degrees, one window
    /// per final orientation of this fence (`from ≤ to`, unwrapped).
    pub exit_window_deg: Vec<(f64, f64)>,
    /// The smallest distance (degrees) from any orientation of the windows entering this
    /// fence to a breakpoint of its push function; `None` for the first fence.
    pub margin_deg: Option<f64>,
    /// The fence's curved tail after its straight section, `None` for a straight fence
    /// ([`crate::fences::tail`]).
    #[serde(default)]
    pub tail: Option<Tail>,
}

/// A fence design for a part on a belt (also the content of `*.fences.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FenceDesign {
    /// Always [`FileKind::Fences`] (`kind: fences`, the tag family of strategy files'
    /// `kind: push`; older files' string `"fences"` is read too).
    pub kind: FileKind,
    /// The part's name.
    pub part: String,
    /// The part's geometry hash ([`Part::geometry_hash`](crate::geometry::polygon::Part::geometry_hash)),
    /// the field of strategy files (`part_hash` in older files).
    #[serde(alias = "part_hash")]
    pub geometry_hash: String,
    /// The part's length unit.
    pub units: String,
    /// Belt width `W`.
    pub belt_width: f64,
    /// Fence angle limits, degrees.
    pub min_angle_deg: f64,
    /// Largest fence angle allowed, degrees.
    pub max_angle_deg: f64,
    /// The tails' end angle to the belt's motion, degrees (`None`: a design of straight
    /// fences only, from before tails).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tail_end_deg: Option<f64>,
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
    /// other, degrees ([`PlanKind::angle_allowance`](crate::action::PlanKind::angle_allowance)): kept on top of the angle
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
    /// From the first fence's anchor to `D` past the last fence's end (tip or tail end).
    pub belt_length: f64,
    /// The final orientations, degrees, one per period: the middle of the window the part
    /// leaves the last fence in.
    pub final_orientations_deg: Vec<f64>,
    /// The width of that window, degrees: the last fence's exit turn bound (its tail's end
    /// angle) plus the angle tolerance.
    #[serde(default)]
    pub final_window_deg: f64,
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
    pub simulation: SimEvidence,
}
