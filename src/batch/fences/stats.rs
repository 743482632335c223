//! One fence design in the report: [`FenceStats`].

use serde::{Deserialize, Serialize};

use crate::fences::FenceDesign;

/// A fence design in the report: what a user compares across a catalog.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FenceStats {
    /// The number of fences.
    pub fences: usize,
    /// The belt length the design takes (part units).
    pub belt_length: f64,
    /// The smallest window margin, degrees (`None` for a design of one fence, where no
    /// fence hands a window to another).
    pub min_margin_deg: Option<f64>,
}

impl FenceStats {
    /// The stats of a design.
    pub fn of(d: &FenceDesign) -> Self {
        Self {
            fences: d.fences.len(),
            belt_length: d.belt_length,
            min_margin_deg: d.verification.min_margin_deg,
        }
    }
}
