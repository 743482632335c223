//! SVG pictures.

pub mod align;
pub mod locus;
pub mod part;
