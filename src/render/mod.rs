//! SVG pictures.

pub mod align;
pub mod grasp;
pub mod locus;
pub mod part;
