//! Errors of part geometry: every way a vertex list or a CM can fail to make a part.

use thiserror::Error as ThisError;

/// Errors of part geometry. [`validate::validate`](crate::geometry::validate::validate) returns every problem it finds;
/// [`Part::new`](crate::geometry::Part::new) wraps several in [`GeometryError::Several`].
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
    /// Several problems at once (what [`Part::new`](crate::geometry::Part::new) returns when validation finds more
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
