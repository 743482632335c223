//! The crate's umbrella error: the error of every area, for a caller that wants one type.
//!
//! Each area defines its own error beside its code ([`MechanicsError`] in
//! [`crate::mechanics::error`], [`PlanError`] in [`crate::plan::error`], …); this module
//! only gathers them at the crate's face. Nothing inside the crate imports it.

use thiserror::Error as ThisError;

pub use crate::mechanics::error::MechanicsError;
pub use crate::plan::error::PlanError;

/// Any error of the crate.
#[derive(Debug, ThisError)]
pub enum Error {
    /// Invalid geometry or arguments of the mechanics.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// Simulating a fence alignment failed.
    #[error(transparent)]
    AlignSim(#[from] crate::mechanics::align_stats::AlignSimError),
    /// Invalid part geometry.
    #[error(transparent)]
    Geometry(#[from] crate::geometry::error::GeometryError),
    /// A bad part file.
    #[error(transparent)]
    PartFile(#[from] crate::io::error::PartFileError),
    /// Planning or verification failed, or no plan exists.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A strategy file could not be read, parsed, serialized or written.
    #[error(transparent)]
    StrategyFile(#[from] crate::strategy::StrategyFileError),
    /// A catalog's folders could not be read or written.
    #[error(transparent)]
    Catalog(#[from] crate::catalog::CatalogError),
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
