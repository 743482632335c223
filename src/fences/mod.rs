//! Conveyor fence design: fixed fences over a moving belt that leave every part in one
//! orientation, each with a length that is guaranteed to be enough.
//!
//! A fence on a rail at angle `β` to the belt's motion is, for the push function, a push at
//! its *equivalent push angle* `φ_eq` ([`Side::push_angle`]); its guaranteed belt travel is
//! the exact bound of [`crate::mechanics::align::guaranteed_advance`] for its face angle.
//! Leaving the tip the part turns by less than `β` (the exit turn, [`exit_turn_bound`]), so
//! each fence hands the next an orientation window, which must lie inside one capture
//! interval of the next fence's push function with the angle tolerance and the part
//! tolerances' allowance to spare ([`replay`]). The designer ([`design`]) searches for the
//! fewest fences that fit the belt, then the shortest belt ([`search`]), lays them out with lengths that hold
//! for every orientation and entry point ([`layout`]), and checks the design by exact replay
//! and by a belt simulation ([`sim`]) before returning it. A design is not a
//! [`crate::action::kind::PlanKind`]: it needs a belt (width, angle limits, entry lane), and its
//! file is a [`FenceDesign`] (`strategies/NAME.fences.ron`, [`file`](mod@file)).
//!
//! The theory (the belt model, the exit turn and its bound, what alternating fences can
//! orient, the geometry of the layout, the planner) is in `docs/fences.md` of the
//! repository.
//!
//! Files: [`Side`] and [`Belt`] (`belt.rs`), [`FenceError`] (`error.rs`), the design's
//! types (`design.rs`), [`DesignOptions`] (`options.rs`), the layout (`layout.rs`), the part
//! against a fence (`part.rs`), the designer (`planner.rs`), and the public modules below.

pub mod catalog;
pub mod exit;
pub mod file;
pub mod replay;
pub mod search;
pub mod sim;
pub mod tail;

mod belt;
mod cost;
mod design;
mod error;
mod layout;
mod options;
mod part;
mod planner;
mod states;

pub use belt::{
    Belt, Side, DEFAULT_MAX_ANGLE_DEG, DEFAULT_MIN_ANGLE_DEG, RAIL_CLEARANCE_DIAMETERS,
};
pub use catalog::CATALOG_BELT_DIAMETERS;
pub use design::{Fence, FenceDesign, FenceEvidence};
pub use error::FenceError;
pub use exit::exit_turn_bound;
pub use layout::{layout, length_needed, upstream_room, Layout, LayoutError, PlannedFence, Reach};
pub use options::{DesignOptions, FIT_EXTRA_FENCES, MAX_FENCES, MAX_STATES};
pub use part::{diameter, edge_of_normal, fence_advance, release_limit, releases_cleanly};
pub use planner::{design, straight_end};
pub use tail::{Tail, DEFAULT_TAIL_END_DEG};
