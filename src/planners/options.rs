//! The planners' options, their defaults and their ranges.

use std::f64::consts::PI;

use crate::plan::error::PlanError;
use crate::tol::Tolerances;

/// Default for [`PlanOptions::max_states`].
pub const DEFAULT_MAX_STATES: usize = 200_000;

/// Default for [`PlanOptions::beam_width`].
pub const DEFAULT_BEAM_WIDTH: usize = 8;

/// What a caller asks of a plan, and how to search.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Tolerances; `angle` is the smallest margin to a breakpoint an action may have.
    pub tolerances: Tolerances,
    /// The wanted final world orientation (radians, modulo the period). `None`: the first
    /// action is at world angle 0.
    pub final_orientation: Option<f64>,
    /// The part-frame normal (radians) that must face the last fence or jaw at the end;
    /// it must be a stable normal of the function. `None`: any.
    pub final_normal: Option<f64>,
    /// Ask for one final orientation modulo a full turn. A function whose period is less
    /// than 2π (a symmetric part, every squeeze function) cannot give that.
    pub unique_modulo_full_turn: bool,
    /// Prune the search with Goldberg's remaining-length bound (fast, default). When
    /// `false`, search breadth-first without it.
    pub interval_pruning: bool,
    /// Stop with [`PlanError::SearchLimit`] after this many states.
    pub max_states: usize,
    /// With `interval_pruning`, the most states expanded per layer (the cheapest so far).
    /// Plans stay shortest; the total distance is exactly least only when no layer holds
    /// more states than this (`usize::MAX`: always exact, may be slow for functions with
    /// many steps).
    pub beam_width: usize,
    /// How far (radians) from an unstable equilibrium an initial orientation must be for the
    /// first action's guaranteed distance to cover it. A part balanced on a breakpoint (a
    /// vertex pointing straight at the fence) may take arbitrarily long to leave it: the
    /// COR-locus bound grows without limit there, so the first step's distance is the worst
    /// over the starts at least this far from every breakpoint. Default
    /// [`DEFAULT_START_MARGIN`].
    pub start_margin: f64,
    /// The error (radians) of a fence or jaw angle as set on the machine: every action after
    /// the first keeps every orientation that enters it farther than this from a
    /// breakpoint of the function, so an action set up to this far off acts the same.
    /// Default [`DEFAULT_ANGLE_TOLERANCE`]; `0` asks only for the numerical angle
    /// tolerance ([`Tolerances::angle`]).
    pub angle_tolerance: f64,
    /// How far the part as made may differ from its file (CM and vertices), for
    /// [`plan_part`](crate::planners::part::plan_part): the plan must hold for every part within these, or the part is
    /// refused (see [`crate::action::robust`]). `None`: the default for the part,
    /// [`crate::action::robust::PartTolerances::default_for`].
    pub part_tolerances: Option<crate::action::robust::PartTolerances>,
}

pub use crate::tol::{DEFAULT_ANGLE_TOLERANCE, DEFAULT_START_MARGIN};

impl PlanOptions {
    /// The defaults with no tolerance but the numerical one: exact fence or jaw angles
    /// (`angle_tolerance` 0) and an exact part (CM and vertex tolerances 0). Plans are then
    /// those of the ideal mechanics, as combinatorial results (shortest plans, Goldberg's
    /// length) are stated; knife edges too shallow to count are still refused.
    pub fn exact() -> Self {
        Self {
            angle_tolerance: 0.0,
            part_tolerances: Some(crate::action::robust::PartTolerances {
                cm: 0.0,
                vertex: 0.0,
            }),
            ..Self::default()
        }
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            final_orientation: None,
            final_normal: None,
            unique_modulo_full_turn: false,
            interval_pruning: true,
            max_states: DEFAULT_MAX_STATES,
            beam_width: DEFAULT_BEAM_WIDTH,
            start_margin: DEFAULT_START_MARGIN,
            angle_tolerance: DEFAULT_ANGLE_TOLERANCE,
            part_tolerances: None,
        }
    }
}

/// Refuses options out of their ranges: a start margin below
/// [`crate::tol::MIN_START_MARGIN`] or from a right angle on, an angle tolerance that is
/// negative, not finite or from 45° on.
pub(crate) fn check_options(opts: &PlanOptions) -> Result<(), PlanError> {
    let m = opts.start_margin;
    if !(crate::tol::MIN_START_MARGIN..0.5 * PI).contains(&m) {
        return Err(PlanError::InvalidOption {
            option: "start_margin",
            reason: format!(
                "must be at least {:.1e}° (below it the first step's distance grows without \
                 bound and f64 cannot tell the covered starts from the breakpoint) and below \
                 90°, got {}°",
                crate::tol::MIN_START_MARGIN.to_degrees(),
                m.to_degrees()
            ),
        });
    }
    let a = opts.angle_tolerance;
    if !(0.0..0.25 * PI).contains(&a) {
        return Err(PlanError::InvalidOption {
            option: "angle_tolerance",
            reason: format!("must be at least 0° and below 45°, got {}°", a.to_degrees()),
        });
    }
    Ok(())
}
