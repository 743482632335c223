//! Parts from CAD: DXF outlines (read with the `dxf` crate).
//!
//! A DXF file holds one part, drawn in the XY plane of model space:
//!
//! - a closed `LWPOLYLINE` or `POLYLINE` (2D), or a loop of `LINE`, `ARC` and open
//!   polylines meeting end to end (within [`DxfOptions::join_tol`] times the drawing's
//!   size), or a `CIRCLE`;
//! - arcs and polyline bulges are flattened to chords no farther than
//!   [`DxfOptions::chord_tol`] from the arc (default [`DEFAULT_CHORD_TOL`] in the drawing's
//!   units), with at least 4 chords per arc and at most [`MAX_CHORDS_PER_ARC`]; a bulge
//!   below `1e-12` in magnitude is a straight segment, and a NaN or infinite bulge is an
//!   error naming the entity;
//! - several closed loops: the one of largest area is the part, the others must lie inside
//!   it and are **holes**: they move the area centroid (the default center of mass, which
//!   the part then states explicitly) but not the convex hull;
//! - units from the header's `$INSUNITS` (`mm`, `in`, ...; `unitless` when absent or 0, as
//!   in R12 files, which predate it); a value outside the AutoCAD table (an integer from 0
//!   to 24) is an error naming `$INSUNITS`;
//! - the part's name is the file's stem.
//!
//! Other entities (text, dimensions, hatches, blocks, splines, ellipses) are ignored: a
//! spline or ellipse in the outline leaves it open, which is an error naming the entity at
//! the gap. Every error names the file and the entity handle: an open contour, loops or
//! edges that cross, a branch (three ends meeting), a loop outside the part, a loop inside
//! a hole, non-finite numbers, a 3D polyline or mesh, an entity off the XY plane, and a
//! drawing with no closed loop. The outline then goes through the same validation as a
//! RON part file ([`crate::geometry::polygon::Part::new`]).

mod entities;
mod header;
mod load;
mod loops;
mod options;

pub use load::{load_dxf, load_dxf_with, parse_dxf};
pub use options::{DxfOptions, DEFAULT_CHORD_TOL, MAX_CHORDS_PER_ARC};
