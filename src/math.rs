//! The ground of the crate's geometry: the 2-D vector type.

/// The 2-D vector type used throughout the crate.
pub type Vec2 = nalgebra::Vector2<f64>;
