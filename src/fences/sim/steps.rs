//! The step sizes of the belt simulation: [`SimSteps`] (the [`crate::fences::sim`] docs, *Step sizes*).

/// Largest rotation per step of the alignment, radians (the [`crate::fences::sim`] docs, *Step sizes*).
pub const ALIGN_STEP: f64 = 1.0 / 100.0;

/// Largest rotation per step of the exit, radians.
pub const EXIT_STEP: f64 = 1.0 / 800.0;

/// Largest CM motion per step of the slide along a fence, in part radii `a`.
pub const SLIDE_STEP: f64 = 0.01;

/// Most steps of one slide at the default [`SLIDE_STEP`] (twice as many at half of it).
pub const MAX_SLIDE_STEPS: usize = 200;

/// The step sizes of a belt simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSteps {
    /// Largest rotation per alignment step, radians.
    pub align: f64,
    /// Largest rotation per exit step, radians.
    pub exit: f64,
    /// Largest CM motion per slide step, part radii.
    pub slide: f64,
}

impl Default for SimSteps {
    /// [`ALIGN_STEP`], [`EXIT_STEP`], [`SLIDE_STEP`].
    fn default() -> Self {
        Self {
            align: ALIGN_STEP,
            exit: EXIT_STEP,
            slide: SLIDE_STEP,
        }
    }
}
