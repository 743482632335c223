//! SVG pictures.

pub mod locus;
pub mod part;
