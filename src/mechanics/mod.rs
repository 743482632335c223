//! Mechanics of pushing: the COR locus of a disk (Peshkin & Sanderson 1985), support
//! distributions and their energy-minimizing COR, push and squeeze functions.

pub mod cor;
pub mod locus;
pub mod sample;
pub mod simulate;
pub mod step;
pub mod support;

pub use step::{Step, StepFunction, StepOutcome};
pub mod align;
pub mod distance;
pub mod push;
pub mod squeeze;
