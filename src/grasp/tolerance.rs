//! A grasp's verdicts made to hold for a jaw set up to an angle off and for a part as made:
//! the guaranteed ranges eroded by the angle tolerance plus the breakpoints' movement
//! ([`erosion`]), a verdict inside the nominal ranges but not the eroded ones downgraded to
//! [`Doubt::Tolerance`], and a required range widened by the erosion at both ends.
//!
//! This is what `pushplan grasp` reports; [`TolerantGrasp`] gathers it so that every caller
//! applies the tolerances the same way.

use crate::action::kind::PlanKind;
use crate::action::robust::PartTolerances;
use crate::geometry::polygon::Part;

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
pub struct TolerantGrasp<'m, 'p> {
    /// The nominal model.
    pub model: &'m GraspModel<'p>,
    /// How far each range end moves in ([`erosion`]), radians.
    pub erosion: f64,
}

impl<'m, 'p> TolerantGrasp<'m, 'p> {
    /// The model `model` of a part, eroded for a jaw up to `angle_tolerance` (radians) off
    /// and a part within `tols`.
    pub fn new(model: &'m GraspModel<'p>, angle_tolerance: f64, tols: &PartTolerances) -> Self {
        Self {
            model,
            erosion: erosion(model.part(), angle_tolerance, tols),
        }
    }

    /// The guaranteed ranges for `opening` and closure ratio `kappa`, each eroded by
    /// [`Self::erosion`] at both ends (those that vanish left out, [`eroded`]).
    pub fn ranges(&self, opening: f64, kappa: f64) -> Vec<GuaranteedRange> {
        eroded(&self.model.ranges(opening, kappa), self.erosion)
    }

    /// The verdict for the world orientation `theta` (radians): the nominal one, but not
    /// guaranteed ([`Doubt::Tolerance`]) when `theta` lies outside the eroded `ranges`.
    pub fn verdict(
        &self,
        theta: f64,
        opening: f64,
        kappa: f64,
        ranges: &[GuaranteedRange],
    ) -> Verdict {
        let mut v = self.model.verdict(theta, opening, kappa);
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
        let g = TolerantGrasp::new(&m, 0.01, &EXACT);
        let ranges = g.ranges(80.0, 1.0);
        assert_eq!(ranges.len(), nominal.len());
        for (r, n) in ranges.iter().zip(&nominal) {
            approx::assert_relative_eq!(r.measure(), n.measure() - 0.02, epsilon = 1e-12);
        }
        let none = TolerantGrasp::new(&m, 0.0, &EXACT);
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
        let g = TolerantGrasp::new(&m, 0.01, &EXACT);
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
        let m = GraspModel::new(&p, FRAC_PI_2, &tol).unwrap();
        let g = TolerantGrasp::new(&m, 0.01, &EXACT);
        let (from, to) = (0.2, 0.6);
        let req = g.requirement(from, to - from, 80.0, 1.0);
        let wide = m.requirement(from - 0.01, to + 0.01, 80.0, 1.0);
        assert_eq!(req, wide);
    }
}
