//! SVG pictures.

pub mod locus;
