//! SVG pictures.

pub mod align;
mod escape;
pub mod fences;
pub mod grasp;
pub mod locus;
pub mod part;
