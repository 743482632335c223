//! Fixtures of the crate's unit tests (compiled only for them; the integration tests have
//! theirs in `tests/it/common/`).

use crate::geometry::polygon::{test_part, Part};
use crate::tol::Tolerances;

/// The 60 × 25 rectangle of the unit tests, named `rect`, corner at the origin.
pub(crate) fn rect() -> Part {
    let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
    test_part("rect", &v, &Tolerances::default())
}

/// The 30 × 30 square of the unit tests, named `square`, corner at the origin.
pub(crate) fn square() -> Part {
    let v = [(0.0, 0.0), (30.0, 0.0), (30.0, 30.0), (0.0, 30.0)];
    test_part("square", &v, &Tolerances::default())
}
