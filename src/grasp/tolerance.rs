//! A grasp's verdicts made to hold for a jaw set up to an angle off and for a part as made:
//! the model's pushes and widths are bounds over the part tolerances
//! ([`GraspModel::over`]), the guaranteed ranges are eroded by the angle tolerance plus the
//! breakpoints' movement ([`erosion`]), a verdict is the worst of the starts the jaw's
//! angle interval gives (a start outside the eroded ranges downgraded to
//! [`Doubt::Tolerance`]), and a required range is widened by the erosion at both ends.
//!
//! This is what `pushplan grasp` reports; [`TolerantGrasp`] gathers it so that every caller
//! applies the tolerances the same way.

use crate::action::kind::PlanKind;
use crate::action::robust::PartTolerances;
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

use super::{contains, eroded, Doubt, GraspModel, GuaranteedRange, Requirement, Verdict};

/// How far (radians) each end of a guaranteed range moves in for a jaw up to
/// `angle_tolerance` (radians) off its nominal angle and a part within `tols` of its file:
/// the angle tolerance plus how far a push breakpoint or stable normal of `part` can move
/// ([`PlanKind::angle_allowance`] of the push function).
///
/// # Tolerances
///
/// The erosion is an angle: absolute radians, whatever the part's size.
///
/// # Examples
///
/// ```
/// use pushplan::action::robust::PartTolerances;
/// use pushplan::grasp::tolerance::erosion;
///
/// let part = pushplan::io::load_part_with("parts/rectangle.ron", &Default::default())?;
/// let exact = PartTolerances { cm: 0.0, vertex: 0.0 };
/// assert_eq!(erosion(&part, 0.01, &exact), 0.01);
/// assert!(erosion(&part, 0.01, &PartTolerances::default_for(&part)) > 0.01);
/// # Ok::<(), pushplan::io::PartFileError>(())
/// ```
pub fn erosion(part: &Part, angle_tolerance: f64, tols: &PartTolerances) -> f64 {
    angle_tolerance + PlanKind::Push.angle_allowance(part, tols)
}

/// A grasp model with its tolerances: the ranges, verdicts and requirements of
/// [`GraspModel`] that hold for a jaw up to the angle tolerance off and a part as made.
#[derive(Debug, Clone)]
pub struct TolerantGrasp<'p> {
    /// The model over the tolerance set ([`GraspModel::over`]).
    pub model: GraspModel<'p>,
    /// The jaw's angle tolerance (radians).
    pub angle_tolerance: f64,
    /// How far each range end moves in ([`erosion`]), radians.
    pub erosion: f64,
}

impl<'p> TolerantGrasp<'p> {
    /// The grasp of `part` by a jaw moving at `slant` (radians) to its face, set up to
    /// `angle_tolerance` (radians) off, the part within `tols` of its drawing.
    ///
    /// # Errors
    ///
    /// As [`GraspModel::new`].
    pub fn new(
        part: &'p Part,
        slant: f64,
        angle_tolerance: f64,
        tols: &PartTolerances,
        tol: &Tolerances,
    ) -> Result<Self, MechanicsError> {
        Ok(Self {
            model: GraspModel::over(part, slant, tols, angle_tolerance, tol)?,
            angle_tolerance,
            erosion: erosion(part, angle_tolerance, tols),
        })
    }

    /// The guaranteed ranges for `opening` and closure ratio `kappa`, each eroded by
    /// [`Self::erosion`] at both ends (those that vanish left out, [`eroded`]).
    pub fn ranges(&self, opening: f64, kappa: f64) -> Vec<GuaranteedRange> {
        eroded(&self.model.ranges(opening, kappa), self.erosion)
    }

    /// The verdict for the world orientation `theta` (radians): the model's at `theta`,
    /// with the push, swept width and closures the worst of the starts a jaw up to the
    /// angle tolerance off gives (`theta ± ε`, those that end on the same stable normal),
    /// not guaranteed ([`Doubt::Tolerance`]) when `theta` lies outside the eroded `ranges`
    /// or a jaw that far off may start it in another step.
    pub fn verdict(
        &self,
        theta: f64,
        opening: f64,
        kappa: f64,
        ranges: &[GuaranteedRange],
    ) -> Verdict {
        let mut v = self.model.verdict(theta, opening, kappa);
        let eps = self.angle_tolerance;
        if eps > 0.0 && v.psi_final.is_some() {
            for side in [-eps, eps] {
                let w = self.model.verdict(theta + side, opening, kappa);
                let same = w
                    .theta_final
                    .zip(v.theta_final)
                    .is_some_and(|(a, b)| crate::angle::diff(a, b).abs() <= 1e-9);
                if !same {
                    v.guaranteed = false;
                    v.guaranteed_distance = f64::INFINITY;
                    v.critical_closure = 0.0;
                    v.critical_convergence = None;
                    v.doubt.get_or_insert(Doubt::Tolerance);
                    continue;
                }
                if w.guaranteed_distance > v.guaranteed_distance {
                    v.guaranteed_distance = w.guaranteed_distance;
                }
                v.swept_width = v.swept_width.max(w.swept_width);
                v.available_push = v.available_push.min(w.available_push);
                if w.critical_closure < v.critical_closure {
                    v.critical_closure = w.critical_closure;
                    v.critical_convergence = w.critical_convergence;
                }
                if !w.guaranteed {
                    v.guaranteed = false;
                    v.doubt = v.doubt.or(w.doubt).or(Some(Doubt::Tolerance));
                }
            }
        }
        if v.guaranteed && !contains(ranges, v.theta) {
            v.guaranteed = false;
            v.doubt = Some(Doubt::Tolerance);
        }
        v
    }

    /// What guarantees every world orientation from `from` through `span` more
    /// (radians, counter-clockwise) within the tolerances: the nominal requirement of the
    /// range widened by [`Self::erosion`] at both ends.
    pub fn requirement(&self, from: f64, span: f64, opening: f64, kappa: f64) -> Requirement {
        let start = from - self.erosion;
        self.model
            .requirement(start, start + span + 2.0 * self.erosion, opening, kappa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;
    use crate::tol::Tolerances;
    use std::f64::consts::FRAC_PI_2;

    const EXACT: PartTolerances = PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    };

    #[test]
    fn an_exact_part_erodes_by_the_angle_tolerance_alone() {
        let p = rect();
        assert_eq!(erosion(&p, 0.02, &EXACT), 0.02);
        let loose = PartTolerances::default_for(&p);
        assert!(erosion(&p, 0.02, &loose) > 0.02);
    }

    #[test]
    fn the_ranges_shrink_by_the_erosion_at_each_end() {
        let p = rect();
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let nominal = m.ranges(80.0, 1.0);
        // The model over a jaw 0.01 rad off, before the erosion.
        let over = GraspModel::over(&p, FRAC_PI_2, &EXACT, 0.01, &tol).unwrap();
        let before = over.ranges(80.0, 1.0);
        let g = TolerantGrasp::new(&p, FRAC_PI_2, 0.01, &EXACT, &tol).unwrap();
        let ranges = g.ranges(80.0, 1.0);
        assert_eq!(ranges.len(), before.len());
        for (r, n) in ranges.iter().zip(&before) {
            approx::assert_relative_eq!(r.measure(), n.measure() - 0.02, epsilon = 1e-12);
        }
        // A jaw off pushes farther (its face is slanted to its motion): no range grows.
        for (b, n) in before.iter().zip(&nominal) {
            assert!(b.measure() <= n.measure() + 1e-12);
        }
        let none = TolerantGrasp::new(&p, FRAC_PI_2, 0.0, &EXACT, &tol).unwrap();
        assert_eq!(none.ranges(80.0, 1.0), nominal);
    }

    #[test]
    fn a_start_at_a_range_end_is_guaranteed_only_nominally() {
        let p = rect();
        let tol = Tolerances::default();
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let nominal = m.ranges(80.0, 1.0);
        let r = nominal[0];
        // Just inside the nominal range, within the erosion of its end.
        let theta = r.from + 0.005;
        assert!(m.verdict(theta, 80.0, 1.0).guaranteed);
        let g = TolerantGrasp::new(&p, FRAC_PI_2, 0.01, &EXACT, &tol).unwrap();
        let ranges = g.ranges(80.0, 1.0);
        let v = g.verdict(theta, 80.0, 1.0, &ranges);
        assert!(!v.guaranteed);
        assert_eq!(v.doubt, Some(Doubt::Tolerance));
        // The middle of the range keeps its guarantee.
        let mid = 0.5 * (r.from + r.to);
        assert!(g.verdict(mid, 80.0, 1.0, &ranges).guaranteed);
    }

    #[test]
    fn a_required_range_is_widened_by_the_erosion() {
        let p = rect();
        let tol = Tolerances::default();
        let g = TolerantGrasp::new(&p, FRAC_PI_2, 0.01, &EXACT, &tol).unwrap();
        let (from, to) = (0.2, 0.6);
        let req = g.requirement(from, to - from, 80.0, 1.0);
        let over = GraspModel::over(&p, FRAC_PI_2, &EXACT, 0.01, &tol).unwrap();
        let wide = over.requirement(from - 0.01, to + 0.01, 80.0, 1.0);
        assert_eq!(req, wide);
    }
}
