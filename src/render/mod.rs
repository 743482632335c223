//! SVG pictures.

pub mod align;
pub mod fences;
pub mod grasp;
pub mod locus;
pub mod part;
