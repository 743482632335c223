//! Numeric tolerances: the only home of epsilons in the crate.
//!
//! Length tolerances are *relative*: multiply by a length scale of the problem (a part's
//! circumscribed radius, a disk radius `a`). Angle tolerances are absolute radians.

/// The tolerances every computation takes explicitly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative length tolerance (times the problem's length scale): two points closer than
    /// this are the same point. Default `1e-9`, well above f64 round-off on centroid-centred
    /// coordinates and far below any manufacturing tolerance.
    pub length: f64,
    /// Absolute angle tolerance in radians: two angles closer than this are the same angle.
    /// Default `1e-9`.
    pub angle: f64,
    /// Relative area tolerance (times the squared length scale) below which three points are
    /// collinear and a polygon has no area. Default `1e-12`.
    pub collinear_area: f64,
    /// Relative tolerance on the residual of iterative solvers (Newton, bisection),
    /// default `1e-12`.
    pub solver: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            length: 1e-9,
            angle: 1e-9,
            collinear_area: 1e-12,
            solver: 1e-12,
        }
    }
}

/// Smallest accepted ratio `area / scale²` of a part, where `scale` is the diagonal of the
/// vertices' bounding box. Below it a polygon is a sliver with no usable area (a 100 mm part
/// would need less than 10⁻⁴ mm² of area): its CM and stable edges are ill-conditioned, and
/// validation rejects it. Relative, so it does not depend on the part's units.
pub const MIN_AREA_RATIO: f64 = 1e-8;

/// Smallest depth of a potential well, relative to the part's circumscribed radius `a`: a
/// local minimum of the radius or width function that lies less than
/// `MIN_WELL_DEPTH_RATIO · a` below a neighbouring maximum is no stable orientation (the
/// pair is merged away). 10⁻⁶ · a is 30 nm on a 30 mm part, far below any real part's
/// flatness, and it keeps every remaining well at least about 10⁻³ rad wide (a well of
/// angular width `θ` is about `ρ θ²/2` deep), so the step functions carry no steps that
/// no physical push could resolve.
pub const MIN_WELL_DEPTH_RATIO: f64 = 1e-6;
