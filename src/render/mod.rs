//! SVG pictures.

pub mod align;
pub mod fences;
pub mod locus;
pub mod part;
