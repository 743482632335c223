//! Mechanics of pushing: the COR locus of a disk (Peshkin & Sanderson 1985), support
//! distributions and their energy-minimizing COR, push and squeeze functions.

pub mod step;

pub use step::{Step, StepFunction, StepOutcome};
pub mod push;
pub mod squeeze;
