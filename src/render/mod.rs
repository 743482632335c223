//! SVG pictures.
pub mod part;
