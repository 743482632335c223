//! The fence designer's options: [`DesignOptions`].

use crate::action::robust::PartTolerances;
use crate::fences::error::FenceError;
use crate::fences::sim::evidence::DEFAULT_PASSES;
use crate::fences::tail::DEFAULT_TAIL_END_DEG;
use crate::geometry::polygon::Part;
use crate::tol::Tolerances;
use crate::tol::{DEFAULT_ANGLE_TOLERANCE, DEFAULT_START_MARGIN};

/// The most fences the planner tries before it gives up.
pub const MAX_FENCES: usize = 12;

/// How many more fences than the fewest that orient the part the planner tries when no
/// design of the fewest fits the belt (`docs/fence-design.md`, *Planner*).
pub const FIT_EXTRA_FENCES: usize = 3;

/// The most states of one layer of the planner's search.
pub const MAX_STATES: usize = 200_000;

/// Options of [`design`](crate::fences::design).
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
    /// The tails' end angle to the belt's motion (radians), default
    /// [`DEFAULT_TAIL_END_DEG`]: the design's final window is at most this plus the angle
    /// tolerance wide.
    pub tail_end: f64,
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
        let end = self.tail_end.to_degrees();
        if !(end.is_finite() && end > deg && end < 45.0) {
            return bad(
                "tail end",
                format!(
                    "must be above the angle tolerance ({deg}°) and below 45 degrees, got {end}°"
                ),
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
            sim_passes: DEFAULT_PASSES,
            tail_end: DEFAULT_TAIL_END_DEG.to_radians(),
            part_tolerances: None,
            max_fences: MAX_FENCES,
            max_states: MAX_STATES,
        }
    }
}
