//! The push function of a part: exact, as a monotone step function.
//!
//! # Convention (every planner relies on it)
//!
//! The argument `ψ` is the **part-frame direction of the outward normal that faces the
//! fence**. A frictionless fence touches the part at its support point in direction `ψ`, at
//! distance `ρ(ψ)` from the CM, and the contact force's torque about the CM turns the part
//! the way that **lowers `ρ`** (quasi-static, Mason's rule), until a hull edge lies flush.
//! So the breakpoints of the push function are the local maxima of `ρ` (a vertex pointing
//! straight at the fence: unstable), and each step's `result` is the local minimum it
//! descends to: the part-frame outward normal of a push-stable edge
//! ([`crate::geometry::stable`]). Steps are built by `steps_from_critical` from
//! [`crate::geometry::radius::PiecewiseSinusoid::critical_points`], so no sampling is involved.
//!
//! In the world, a part at orientation `θ` (counter-clockwise rotation of the part frame)
//! pushed by a fence moving along world direction `φ` has
//!
//! ```text
//! ψ = φ + π − θ          (part-frame normal facing the fence)
//! θ' = φ + π − result    (orientation after the push: the stable edge's normal is at φ + π)
//! ```
//!
//! ([`world_result`] applies this.)
//!
//! # Period
//!
//! [`detect_period`] finds the smallest `2π/k` such that shifting the steps by `m/k`
//! places maps every breakpoint and result onto one `2π/k` further, within the angle
//! tolerance: an exact check on the structure, not a sampling.
//!
//! # Properties
//!
//! - the push function maps each stable orientation to itself;
//! - it is unchanged by translation, winding reversal and cyclic shifts of the vertex
//!   list, and a rotation by `β` shifts it by `β`;
//! - it agrees with a numerical descent of the brute-force `ρ`.

use std::f64::consts::{PI, TAU};

use crate::angle;
use crate::geometry::stable::push_critical_points;
use crate::geometry::{polygon::Part, radius::CriticalPoint, radius::Extremum};
use crate::mechanics::step::{Step, StepFunction};
use crate::tol::Tolerances;

/// The push function of `part` (see the module docs for the convention).
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::Part, mechanics::push::push_function, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let f = push_function(&p, &tol);
/// assert_eq!(f.steps.len(), 4);
/// // Facing the fence at 10° from the bottom edge's normal (270°): settles on it.
/// let r = f.eval(280f64.to_radians(), tol.angle).unwrap();
/// assert!((r - 270f64.to_radians()).abs() < 1e-9);
/// ```
pub fn push_function(part: &Part, tol: &Tolerances) -> StepFunction {
    let crit = push_critical_points(part, &part.radius_function(), tol);
    steps_from_critical(&crit, tol)
}

/// `θ' = φ + π − result` for a part at world orientation `theta` pushed along world
/// direction `phi` (radians), normalized; `None` at a breakpoint.
pub fn world_result(f: &StepFunction, theta: f64, phi: f64, tol: &Tolerances) -> Option<f64> {
    let psi = phi + PI - theta;
    f.eval(psi, tol.angle)
        .map(|r| angle::normalize(phi + PI - r))
}

/// Builds the step function whose breakpoints are the maxima of `crit` and whose results
/// are the minima (`crit` alternating, in angle order, as
/// [`crate::geometry::radius::PiecewiseSinusoid::critical_points`] returns), with the period from
/// [`detect_period`].
pub(crate) fn steps_from_critical(crit: &[CriticalPoint], tol: &Tolerances) -> StepFunction {
    let n = crit.len();
    let maxima: Vec<usize> = (0..n).filter(|&i| crit[i].kind == Extremum::Max).collect();
    if maxima.is_empty() || n < 2 {
        // No structure (cannot happen for a valid part): one step to its start.
        let s = crit.first().map_or(0.0, |c| angle::normalize(c.angle));
        return StepFunction {
            steps: vec![Step {
                from: s,
                to: s + TAU,
                result: s,
            }],
            period: TAU,
        };
    }
    let mut steps: Vec<Step> = Vec::with_capacity(maxima.len());
    for (k, &i) in maxima.iter().enumerate() {
        let from = crit[i].angle;
        let mut to = maxima
            .get(k + 1)
            .map_or(crit[maxima[0]].angle + TAU, |&j| crit[j].angle);
        if to <= from {
            to += TAU;
        }
        let mi = (i + 1) % n;
        let mut result = crit[mi].angle;
        while result < from {
            result += TAU;
        }
        steps.push(Step { from, to, result });
    }
    // Rotate so that the first step starts at the smallest normalized breakpoint.
    let first = (0..steps.len())
        .min_by(|&a, &b| {
            angle::normalize(steps[a].from).total_cmp(&angle::normalize(steps[b].from))
        })
        .expect("non-empty");
    steps.rotate_left(first);
    let shift = angle::normalize(steps[0].from) - steps[0].from;
    let mut prev = f64::NEG_INFINITY;
    for s in &mut steps {
        s.from += shift;
        s.to += shift;
        s.result += shift;
        while s.from < prev - tol.angle {
            s.from += TAU;
            s.to += TAU;
            s.result += TAU;
        }
        prev = s.from;
    }
    let start = steps[0].from;
    let m = steps.len();
    // Exact contiguity: each step ends where the next starts, the last one turn later.
    for k in 0..m {
        steps[k].to = if k + 1 == m {
            start + TAU
        } else {
            steps[k + 1].from
        };
    }
    let period = detect_period(&steps, tol.angle);
    StepFunction { steps, period }
}

/// The smallest period `2π/k` of contiguous `steps` covering one turn: the largest `k`
/// dividing the step count such that step `i + m/k` is step `i` turned by `2π/k` (its
/// breakpoint and its result, within `angle_tol`).
pub fn detect_period(steps: &[Step], angle_tol: f64) -> f64 {
    let m = steps.len();
    for k in (2..=m).rev() {
        if m % k != 0 {
            continue;
        }
        let shift = m / k;
        let turn = TAU / k as f64;
        let ok = (0..m).all(|i| {
            let (a, b) = (steps[i], steps[(i + shift) % m]);
            angle::diff(b.from, a.from + turn).abs() <= angle_tol
                && angle::diff(b.result, a.result + turn).abs() <= angle_tol
        });
        if ok {
            return turn;
        }
    }
    TAU
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_triangle_push_function_by_hand() {
        // 3-4-5 triangle: legs on the axes, CM (4/3, 1). All three edges are stable:
        // normals 270° (bottom leg), 180° (left leg), atan2(4, 3) (hypotenuse).
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)];
        let p = crate::geometry::polygon::test_part("t", &v, &tol);
        let f = push_function(&p, &tol);
        f.check_invariants(tol.angle).unwrap();
        assert_eq!(f.steps.len(), 3);
        assert_eq!(f.period, TAU);
        let mut results: Vec<f64> = f.steps.iter().map(|s| angle::normalize(s.result)).collect();
        results.sort_by(f64::total_cmp);
        let hyp = 4f64.atan2(3.0);
        assert!((results[0] - hyp).abs() < 1e-12);
        assert!((results[1] - PI).abs() < 1e-12);
        assert!((results[2] - 1.5 * PI).abs() < 1e-12);
        // Breakpoints: the directions to the vertices from the CM.
        let to_vertex = |x: f64, y: f64| angle::normalize((y - 1.0).atan2(x - 4.0 / 3.0));
        for want in [
            to_vertex(0.0, 0.0),
            to_vertex(4.0, 0.0),
            to_vertex(0.0, 3.0),
        ] {
            assert!(f.breakpoints().any(|b| angle::diff(b, want).abs() < 1e-12));
        }
    }

    #[test]
    fn world_convention_puts_the_edge_normal_against_the_fence() {
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
        let p = crate::geometry::polygon::test_part("r", &v, &tol);
        let f = push_function(&p, &tol);
        // Fence moving along +y (φ = 90°) against a part turned by 5°: the bottom edge
        // (part normal 270°) faces the fence at world 275°; it ends with θ' = 0.
        let t = world_result(&f, 5f64.to_radians(), PI / 2.0, &tol).unwrap();
        assert!(angle::diff(t, 0.0).abs() < 1e-12);
    }

    #[test]
    fn cm_over_a_hull_vertex_gives_no_stable_edge_there() {
        // Triangle (0,0), (3,0), (-3,3): CM (0, 1) projects onto vertex (0, 0), the end of
        // the bottom edge, so the bottom edge (normal 270°) is not stable: ρ only inflects.
        let tol = Tolerances::default();
        let v = [(0.0, 0.0), (3.0, 0.0), (-3.0, 3.0)];
        let p = crate::geometry::polygon::test_part("t", &v, &tol);
        let f = push_function(&p, &tol);
        f.check_invariants(tol.angle).unwrap();
        assert!(f
            .steps
            .iter()
            .all(|s| angle::diff(s.result, 1.5 * PI).abs() > 1e-6));
        // Just left and right of 270° the part goes to the same place, and the brute-force
        // radius there is monotone (it increases through 270°).
        let rho = |psi: f64| {
            p.hull()
                .iter()
                .map(|v| v.dot(&angle::unit(psi)))
                .fold(f64::MIN, f64::max)
        };
        assert!(rho(1.5 * PI - 1e-3) < rho(1.5 * PI) && rho(1.5 * PI) < rho(1.5 * PI + 1e-3));
        let l = f.eval(1.5 * PI - 1e-3, tol.angle).unwrap();
        let r = f.eval(1.5 * PI + 1e-3, tol.angle).unwrap();
        assert!(angle::diff(l, r).abs() < 1e-12);
    }
}
