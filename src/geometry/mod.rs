//! Part geometry: polygons, hulls, the radius and diameter functions, stable edges.
//!
//! | concept | file |
//! | --- | --- |
//! | the part model ([`Part`]): vertices, area, CM, hull about the CM, radius `a` | `polygon.rs` |
//! | validation returning every problem ([`validate::validate`]) | `validate.rs` |
//! | convex hull (monotone chain, [`hull::convex_hull`]) | `hull.rs` |
//! | radius `ρ(ψ)` and diameter `w(ψ)` functions, exactly piecewise ([`radius`]) | `radius.rs` |
//! | push-stable edges and squeeze-stable orientations ([`stable`]) | `stable.rs` |
//! | rotational symmetry of hull + CM ([`symmetry::symmetry_order`]) | `symmetry.rs` |
//!
//! Angles: the *part frame* is the frame of the file's coordinates, translated to the CM.
//! `ψ` always names a part-frame direction of an outward normal (the one facing a fence or a
//! jaw); radians in `[0, 2π)` unless a type says it is unwrapped. How `ψ` relates to world
//! orientations and fence directions is in [`crate::mechanics::push`].
//!
//! Indices: vertex `i` is the `i`-th vertex of the list as given; edge `i` of a vertex list
//! runs from vertex `i` to vertex `(i + 1) % n`. Hull indices (`hull_index`) count the hull
//! vertices of [`Part::hull`]; [`Part::hull_indices`] maps them back to the given vertices.

pub mod hull;
pub mod polygon;
pub mod radius;
pub mod stable;
pub(crate) mod support_index;
pub mod symmetry;
pub mod validate;

pub use polygon::Part;
pub use radius::{CriticalPoint, Extremum, PiecewiseSinusoid, SinusoidPiece};
pub use stable::{SqueezeStable, StableEdge};

use thiserror::Error as ThisError;

/// Errors of part geometry. [`validate::validate`] returns every problem it finds;
/// [`Part::new`] wraps several in [`GeometryError::Several`].
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum GeometryError {
    /// Fewer than 3 vertices.
    #[error("a part needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// How many there were.
        count: usize,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFiniteVertex {
        /// The vertex index.
        vertex: usize,
    },
    /// The given center of mass has a NaN or infinite coordinate.
    #[error("center of mass has a non-finite coordinate")]
    NonFiniteCenterOfMass,
    /// Two vertices coincide (within the length tolerance).
    #[error("vertices {first} and {second} coincide")]
    RepeatedVertex {
        /// The smaller index.
        first: usize,
        /// The larger index.
        second: usize,
    },
    /// A vertex where the boundary doubles back on itself: its two edges are collinear and
    /// point in opposite directions (a zero-width spike).
    #[error("vertex {vertex} doubles back on its neighbours (collinear backtracking edges)")]
    Spike {
        /// The vertex index.
        vertex: usize,
    },
    /// Two non-adjacent edges touch or cross.
    #[error("edges {edge_a} and {edge_b} intersect")]
    SelfIntersection {
        /// The smaller edge index (edge `i` runs from vertex `i` to vertex `i + 1`).
        edge_a: usize,
        /// The larger edge index.
        edge_b: usize,
    },
    /// The polygon has zero or tiny area relative to its size.
    #[error("area {area} is zero or tiny for a part of size {scale}")]
    ZeroArea {
        /// The absolute area.
        area: f64,
        /// The bounding-box diagonal.
        scale: f64,
    },
    /// The center of mass lies outside the convex hull.
    #[error("center of mass lies outside the convex hull, {distance} beyond the edge from vertex {from_vertex} to vertex {to_vertex}")]
    CenterOfMassOutsideHull {
        /// Distance outside the farthest-violated hull edge's line.
        distance: f64,
        /// First vertex of that hull edge.
        from_vertex: usize,
        /// Second vertex of that hull edge.
        to_vertex: usize,
    },
    /// The center of mass lies on the convex hull's boundary (within the length tolerance).
    #[error("center of mass lies on the convex hull's edge from vertex {from_vertex} to vertex {to_vertex}")]
    CenterOfMassOnHullBoundary {
        /// First vertex of the hull edge.
        from_vertex: usize,
        /// Second vertex of the hull edge.
        to_vertex: usize,
    },
    /// The part's size (the diagonal of its vertices' bounding box) lies outside what the
    /// pipeline can compute with in f64: it squares lengths and multiplies them further.
    #[error("coordinates span {span:e}, outside the supported part sizes {min:e} to {max:e} (lengths are squared and multiplied in the file's units; rescale the part, e.g. to other units)")]
    SizeOutOfRange {
        /// The bounding-box diagonal (`f64::MAX` when it exceeds the largest f64).
        span: f64,
        /// The smallest supported size, [`crate::tol::MIN_PART_SIZE`].
        min: f64,
        /// The largest supported size, [`crate::tol::MAX_PART_SIZE`].
        max: f64,
    },
    /// Several problems at once (what [`Part::new`] returns when validation finds more
    /// than one).
    #[error("{}", join(problems))]
    Several {
        /// Every problem found.
        problems: Vec<GeometryError>,
    },
}

fn join(problems: &[GeometryError]) -> String {
    problems
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

impl GeometryError {
    /// The individual problems: the list of [`GeometryError::Several`], else `self`.
    pub fn problems(&self) -> Vec<&GeometryError> {
        match self {
            GeometryError::Several { problems } => problems.iter().collect(),
            other => vec![other],
        }
    }

    /// The part-file field the problem is about, for messages: `vertices`,
    /// `vertices[3]`, `center_of_mass`.
    pub fn field(&self) -> String {
        match self {
            GeometryError::TooFewVertices { .. }
            | GeometryError::ZeroArea { .. }
            | GeometryError::SizeOutOfRange { .. }
            | GeometryError::Several { .. } => "vertices".into(),
            GeometryError::NonFiniteVertex { vertex } | GeometryError::Spike { vertex } => {
                format!("vertices[{vertex}]")
            }
            GeometryError::RepeatedVertex { first, second } => {
                format!("vertices[{first}], vertices[{second}]")
            }
            GeometryError::SelfIntersection { .. } => "vertices".into(),
            GeometryError::NonFiniteCenterOfMass
            | GeometryError::CenterOfMassOutsideHull { .. }
            | GeometryError::CenterOfMassOnHullBoundary { .. } => "center_of_mass".into(),
        }
    }
}
