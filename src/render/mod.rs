//! SVG pictures.

pub mod align;
mod escape;
mod fence_pose;
pub mod fences;
pub mod grasp;
pub mod locus;
pub mod part;
