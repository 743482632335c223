//! Fence designs in a catalog: one `NAME.fences.ron` per part of a folder, on a belt
//! [`CATALOG_BELT_DIAMETERS`] part diameters wide with the default angle limits and lane
//! (or, when those give no design, fences of [`CATALOG_SHALLOW_MIN_ANGLE_DEG`]..[`CATALOG_WIDE_MAX_ANGLE_DEG`]; each
//! file states the limits it used), kept current by `pushplan strategies` (and `--check`)
//! through the catalog's fence job (`crate::job::fences::FenceJob::catalog`).

use crate::fences::belt::Belt;

/// The belt width the catalog (`strategies/`) uses: this many part diameters.
pub const CATALOG_BELT_DIAMETERS: f64 = 12.0;

/// The smallest fence angle the catalog tries, degrees, when the default limits give no
/// design (with [`CATALOG_WIDE_MAX_ANGLE_DEG`]: the widest range a refusal suggests).
pub const CATALOG_SHALLOW_MIN_ANGLE_DEG: f64 = 2.0;

/// The largest fence angle the catalog tries, degrees, when the default limits give no
/// design (a part whose resting edges only a turn the default range does not give can
/// join, such as the T-part's two opposite edges).
pub const CATALOG_WIDE_MAX_ANGLE_DEG: f64 = 80.0;

/// The catalog's belt for a part of diameter `d`: `CATALOG_BELT_DIAMETERS · d` wide,
/// default limits and lane ([`Belt::default_entry`]: from a part diameter off the left rail
/// to the middle).
pub fn catalog_belt(d: f64) -> Belt {
    Belt::new(CATALOG_BELT_DIAMETERS * d)
}
