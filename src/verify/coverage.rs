//! The first step of a plan against its start coverage: the function whose breakpoints a
//! first step is costed from ([`StartCoverage`]), one row of the distance-versus-coverage
//! curve ([`first_step_bound`]) and the margin `--coverage` picks ([`choose_start_margin`]).
//! The fraction itself, and why it is a lower bound, is [`super::start_coverage`]'s.

use super::covered::{margin_for_coverage, start_coverage};
use super::error::DistanceError;
use super::recompute::{recompute_steps, ToleranceSet};
use crate::action::branches::Branching;
use crate::action::kind::PlanKind;
use crate::action::robust::PartTolerances;
use crate::geometry::polygon::Part;
use crate::mechanics::StepFunction;
use crate::plan::error::PlanError;
use crate::tol::Tolerances;

/// The function whose breakpoints a first step of `kind` for `part` is costed from, and
/// how far they move within the part tolerances: what [`start_coverage`] counts.
#[derive(Debug, Clone, PartialEq)]
pub struct StartCoverage {
    /// The kind's step function, with every knife edge within the tolerances made a
    /// stable normal ([`Branching::function`]) when there are any.
    pub function: StepFunction,
    /// The kind's allowance within the tolerances (radians,
    /// [`PlanKind::angle_allowance`]); `0` without tolerances.
    pub allowance: f64,
    /// The function with branches, when the part has knife edges within the tolerances.
    pub branching: Option<Branching>,
}

impl StartCoverage {
    /// The first-step function of `kind` for `part` within `tols` (`None`: the exact part,
    /// as verification reads a file that states no tolerances).
    ///
    /// # Errors
    ///
    /// [`PlanError::Unorientable`] when the knife edges cannot be branched at (no plan
    /// exists then: [`crate::action::branches::Branching::new`]).
    pub fn new(
        part: &Part,
        kind: PlanKind,
        tols: Option<PartTolerances>,
        tol: &Tolerances,
    ) -> Result<Self, PlanError> {
        let branching = match tols {
            Some(t) => {
                Branching::new(part, kind, &t, tol).map_err(|e| PlanError::Unorientable {
                    reason: e.to_string(),
                })?
            }
            None => None,
        };
        let allowance = tols.map_or(0.0, |t| kind.angle_allowance(part, &t));
        let function = match &branching {
            Some(b) => b.function.clone(),
            None => kind.function(part, tol),
        };
        Ok(Self {
            function,
            allowance,
            branching,
        })
    }

    /// [`start_coverage`] at `start_margin` (radians).
    pub fn at(&self, start_margin: f64) -> f64 {
        start_coverage(&self.function, start_margin, self.allowance)
    }

    /// [`margin_for_coverage`] of `fraction`.
    pub fn margin_for(&self, fraction: f64) -> Option<f64> {
        margin_for_coverage(&self.function, self.allowance, fraction)
    }

    /// The widest step of the function (radians): a start margin must stay below half of
    /// it for the step to cover any start.
    pub fn widest_step(&self) -> f64 {
        self.function
            .steps
            .iter()
            .map(|s| s.to - s.from)
            .fold(0.0, f64::max)
    }
}

/// A first step's start margin, the fraction of starts it covers and its guaranteed
/// distance over those starts ([`first_step_bound`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FirstStep {
    /// The start margin (radians).
    pub start_margin: f64,
    /// The fraction of starts covered, a lower bound over the tolerances.
    pub coverage: f64,
    /// The guaranteed distance over every covered start and the whole tolerance set, as a
    /// plan states it (`+∞`: unbounded), or why it could not be computed.
    pub guaranteed_distance: Result<f64, DistanceError>,
}

/// The first step of any plan of `kind` for `part` at start margin `start_margin`
/// (radians), over the tolerance set of `tols` and `angle_tolerance` (radians): the
/// fraction of starts it covers and its distance, as a plan would state them (the first
/// step meets every start, so neither depends on the rest of the plan). One row of the
/// distance-versus-coverage curve.
///
/// # Errors
///
/// Those of [`StartCoverage::new`].
pub fn first_step_bound(
    part: &Part,
    kind: PlanKind,
    tols: Option<PartTolerances>,
    angle_tolerance: f64,
    start_margin: f64,
    tol: &Tolerances,
) -> Result<FirstStep, PlanError> {
    let sc = StartCoverage::new(part, kind, tols, tol)?;
    let set = ToleranceSet::of(kind, part, angle_tolerance, tols);
    let re = match &sc.branching {
        Some(b) => super::branches::verify_branching(b, part, &[0.0], start_margin, &set, tol)?.1,
        None => recompute_steps(kind, part, &sc.function, &[0.0], start_margin, &set, tol),
    };
    let guaranteed_distance = re
        .steps
        .into_iter()
        .next()
        .map_or(Ok(0.0), |s| s.guaranteed_distance);
    Ok(FirstStep {
        start_margin,
        coverage: re.start_coverage,
        guaranteed_distance,
    })
}

/// The start margin `--coverage` picks ([`choose_start_margin`]): the first step there, and
/// at the default margin for comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageChoice {
    /// The fraction asked for, in `(0, 1)`.
    pub wanted: f64,
    /// The first step at the largest margin whose coverage is at least `wanted`.
    pub chosen: FirstStep,
    /// The first step at [`crate::tol::DEFAULT_START_MARGIN`].
    pub default: FirstStep,
}

/// The largest start margin (radians) whose first step covers at least `fraction` of the
/// starts over the tolerance set of `tols` ([`StartCoverage::margin_for`]), kept below a
/// right angle and below half the widest step (where some start is left), with the first
/// step's distance there and at the default margin (what the coverage costs).
///
/// # Errors
///
/// - [`PlanError::InvalidPlan`] naming `coverage` for a fraction outside `(0, 1)`;
/// - [`PlanError::Unorientable`] when even the smallest margin allowed
///   ([`crate::tol::MIN_START_MARGIN`]) covers less than `fraction` (the reason states how
///   much it covers), or when the knife edges cannot be branched at;
/// - those of [`first_step_bound`].
pub fn choose_start_margin(
    part: &Part,
    kind: PlanKind,
    tols: Option<PartTolerances>,
    angle_tolerance: f64,
    fraction: f64,
    tol: &Tolerances,
) -> Result<CoverageChoice, PlanError> {
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(PlanError::InvalidPlan {
            field: "coverage".into(),
            reason: format!("must be a fraction strictly between 0 and 1, got {fraction}"),
        });
    }
    let sc = StartCoverage::new(part, kind, tols, tol)?;
    let floor = crate::tol::MIN_START_MARGIN;
    let margin = sc.margin_for(fraction).filter(|&m| m >= floor);
    let Some(margin) = margin else {
        return Err(PlanError::Unorientable {
            reason: format!(
                "no start margin covers {:.6} % of the starts: the {} function has {} unstable \
                 equilibria in a turn, and even the smallest margin allowed, {:.4e}°, covers \
                 {:.6} %",
                100.0 * fraction,
                kind.name(),
                sc.function.steps.len(),
                floor.to_degrees(),
                100.0 * sc.at(floor)
            ),
        });
    };
    let widest = sc.widest_step();
    let cap = (0.5 * widest).min(0.5 * std::f64::consts::PI) - tol.angle;
    let margin = margin.min(cap).max(floor);
    let step = |m: f64| first_step_bound(part, kind, tols, angle_tolerance, m, tol);
    Ok(CoverageChoice {
        wanted: fraction,
        chosen: step(margin)?,
        default: step(crate::tol::DEFAULT_START_MARGIN)?,
    })
}
