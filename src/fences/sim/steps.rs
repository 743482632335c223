//! The step sizes of the belt simulation: [`SimSteps`] (the [`crate::fences::sim`] docs, *Step sizes*).

/// Largest rotation per step of the alignment, radians (the [`crate::fences::sim`] docs, *Step sizes*).
pub const ALIGN_STEP: f64 = 1.0 / 100.0;

/// Largest rotation per step of the exit, radians.
pub const EXIT_STEP: f64 = 1.0 / 800.0;

/// Largest CM motion per step of the slide along a fence, in part radii `a`.
pub const SLIDE_STEP: f64 = 0.01;

/// Most steps of one slide at the default [`SLIDE_STEP`] (twice as many at half of it).
pub const MAX_SLIDE_STEPS: usize = 200;

/// How the fences' angles are set in a belt simulation (the [`crate::fences::sim`] docs,
/// *What is modelled*): each fence turned about its anchor by an angle error `e` (positive
/// `e` increases the fence's angle to the belt's motion, on either rail).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FenceAngles {
    /// Each pass draws every fence's error independently in `[−ε, ε]` (`ε` the design's
    /// fence angle tolerance, `angle_tolerance_deg`): `−ε`, `+ε` or uniform, each with probability 1/3.
    #[default]
    Drawn,
    /// Every fence at its stated angle, nothing drawn (the passes of a simulation without
    /// angle errors).
    Nominal,
    /// Every fence off by this error (radians), nothing drawn.
    Fixed(f64),
}

/// The step sizes of a belt simulation, and how its fences' angles are set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSteps {
    /// Largest rotation per alignment step, radians.
    pub align: f64,
    /// Largest rotation per exit step, radians.
    pub exit: f64,
    /// Largest CM motion per slide step, part radii.
    pub slide: f64,
    /// The fences' angle errors.
    pub fence_angles: FenceAngles,
}

impl Default for SimSteps {
    /// [`ALIGN_STEP`], [`EXIT_STEP`], [`SLIDE_STEP`], the errors drawn.
    fn default() -> Self {
        Self {
            align: ALIGN_STEP,
            exit: EXIT_STEP,
            slide: SLIDE_STEP,
            fence_angles: FenceAngles::Drawn,
        }
    }
}
