//! How DXF outlines are read: [`DxfOptions`].

/// The default chord tolerance, in the drawing's units (0.01 mm in a millimetre drawing).
pub const DEFAULT_CHORD_TOL: f64 = 0.01;

/// The most chords one arc or bulge is cut into (a guard against a huge radius with a tiny
/// tolerance).
pub const MAX_CHORDS_PER_ARC: usize = 4096;

/// Options of the DXF loader.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DxfOptions {
    /// The largest distance from a chord to its arc, in the drawing's units.
    pub chord_tol: f64,
    /// Ends closer than this fraction of the drawing's size (the larger side of its
    /// bounding box) are one point when loops are joined: `1e-9`.
    pub join_tol: f64,
}

impl Default for DxfOptions {
    fn default() -> Self {
        Self {
            chord_tol: DEFAULT_CHORD_TOL,
            join_tol: 1e-9,
        }
    }
}
