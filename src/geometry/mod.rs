//! Part geometry: polygons, hulls, the radius and diameter functions, stable edges.
//!
//! | concept | file |
//! | --- | --- |
//! | the part model ([`Part`]): vertices, area, CM, hull about the CM, radius `a` | `polygon.rs` |
//! | validation returning every problem ([`validate::validate`]) | `validate.rs` |
//! | convex hull (monotone chain, [`hull::convex_hull`]), support height and width `w(ψ)` of a hull ([`hull::width`]) | `hull.rs` |
//! | point in polygon, three-way ([`contains::locate_point`]) | `contains.rs` |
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

pub mod area;
pub mod contains;
pub mod error;
pub mod hull;
pub mod polygon;
pub mod radius;
pub mod stable;
pub(crate) mod support_index;
pub mod symmetry;
pub mod validate;

pub use error::GeometryError;
pub use polygon::Part;
pub use radius::{CriticalPoint, Extremum, PiecewiseSinusoid, SinusoidPiece};
pub use stable::{SqueezeStable, StableEdge};
