//! The Monte-Carlo evidence record a strategy file carries (computed by [`crate::evidence`]).

use serde::{Deserialize, Serialize};

use crate::mechanics::simulate::STEP_TOLERANCE;

/// Decimal places of [`Evidence::max_ratio`] in files.
pub(crate) const RATIO_DECIMALS: i32 = 6;

/// The evidence stored with a plan: what [`crate::evidence::compute`] found (see
/// [`crate::evidence`] for how the runs are drawn).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evidence {
    /// Simulated runs of the whole plan.
    pub runs: usize,
    /// The seed of the runs' random streams.
    pub seed: u64,
    /// Random tripods (push runs).
    pub tripods: usize,
    /// Random k-point supports (push runs).
    pub k_point_supports: usize,
    /// Tripods and k-point supports on the polygon's corners (push runs).
    pub rim_supports: usize,
    /// Simulated steps (pushes or squeezes) in all.
    pub simulated_steps: usize,
    /// Runs that failed (must be 0).
    pub failures: usize,
    /// The largest simulated travel over the guaranteed one (must be at most 1), rounded to
    /// 6 decimals; 0 when no step has a finite guaranteed distance.
    pub max_ratio: f64,
    /// A digest of the starts the runs drew, in run order (16 hex digits,
    /// the crate's stable hash of their bits): another seed draws other starts, so a
    /// changed `seed` is caught even where the other figures would not show it (a squeeze
    /// plan's evidence draws no supports and its ratio is the same from every start).
    pub starts_digest: String,
    /// The first failed run's description, when any failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
}

impl Evidence {
    /// Whether the evidence supports the plan: no failure and no ratio above 1 (up to the
    /// simulator's step tolerance).
    pub fn holds(&self) -> bool {
        self.failures == 0 && self.max_ratio <= 1.0 + STEP_TOLERANCE
    }
}
