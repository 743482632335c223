//! Part geometry: polygons, hulls, the radius and diameter functions, stable edges.

use thiserror::Error as ThisError;

/// Errors of part geometry.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum GeometryError {
    /// Placeholder until the part model lands.
    #[error("invalid geometry: {0}")]
    Invalid(String),
}
