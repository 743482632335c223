//! Simulated fence advances for [`crate::mechanics::align`]: the supports to simulate
//! (corner tripods, random tripods and corner supports, diametral dipods for the disk), the
//! simulation step, and statistics of the advances against the guaranteed bound.
//!
//! This is the computation behind `pushplan align`'s "simulated" row: every support is
//! pushed with [`crate::mechanics::simulate`] (in parallel), and [`AdvanceStats`] says how
//! the advances compare with the exact bound. The supports are deterministic for a seed
//! (one random stream per support, [`chunk_rng`]), so the statistics are too.

use std::f64::consts::PI;

use rayon::prelude::*;
use thiserror::Error as ThisError;

use crate::math::Vec2;
use crate::mechanics::distance::DiskFence;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::simulate::{simulate_disk, simulate_part, SimOptions, Simulation};
use crate::mechanics::support::{corner_tripods, diametral_dipod, Support, SupportSampler};
use crate::tol::Tolerances;

/// Simulation steps per radian of rotation at most, and per rotation at least: the step is
/// `min(rotation, 1) / 400` (see [`simulation_step`]).
pub const STEPS: f64 = 400.0;

/// Errors of simulating an alignment.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum AlignSimError {
    /// The support region is invalid (no sampler for it).
    #[error(transparent)]
    Sampler(MechanicsError),
    /// A random support could not be drawn.
    #[error("drawing random supports")]
    Draw(#[source] MechanicsError),
}

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimRequest {
    /// The number of supports; 0 simulates nothing.
    pub samples: usize,
    /// The seed of the random supports.
    pub seed: u64,
    /// Record each simulation's `(|rotation|, advance)` curve.
    pub record: bool,
}

/// The largest simulation step (radians) for a rotation of `rotation` radians:
/// `min(|rotation|, 1) / 400`, or `1/400` for no rotation.
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::align_stats::simulation_step;
///
/// assert_eq!(simulation_step(0.5), 0.5 / 400.0);
/// assert_eq!(simulation_step(2.0), 1.0 / 400.0);
/// assert_eq!(simulation_step(0.0), 1.0 / 400.0);
/// ```
pub fn simulation_step(rotation: f64) -> f64 {
    if rotation > 0.0 {
        (rotation / STEPS).min(1.0 / STEPS)
    } else {
        1.0 / STEPS
    }
}

/// `n` supports: every corner tripod of `corners` (polygon vertices whose triangle holds
/// the CM, at most `n/4`), then alternately random tripods and random corner 4-point
/// supports, falling back to a random tripod where no corner support exists. Support `i`
/// is drawn from its own stream `chunk_rng(seed, i)`, so the result does not depend on the
/// number of threads.
///
/// # Errors
///
/// The sampler's [`MechanicsError::NoConvergence`] if a random tripod cannot be drawn.
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::align_stats::fence_supports;
/// use pushplan::mechanics::support::SupportSampler;
///
/// let sampler = SupportSampler::disk(1.0)?;
/// let a = fence_supports(&sampler, &[], 8, 7)?;
/// assert_eq!(a.len(), 8);
/// assert_eq!(a, fence_supports(&sampler, &[], 8, 7)?);
/// # Ok::<(), pushplan::error::MechanicsError>(())
/// ```
pub fn fence_supports(
    sampler: &SupportSampler,
    corners: &[Vec2],
    n: usize,
    seed: u64,
) -> Result<Vec<Support>, MechanicsError> {
    let mut out = if corners.is_empty() {
        Vec::new()
    } else {
        corner_tripods(corners, n / 4)
    };
    let start = out.len();
    let rest: Vec<Support> = (start..n)
        .into_par_iter()
        .map(|i| {
            let mut rng = chunk_rng(seed, i);
            if i % 2 == 0 {
                sampler.tripod(&mut rng)
            } else {
                sampler
                    .corner_k_point(&mut rng, 4)
                    .or_else(|_| sampler.tripod(&mut rng))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    out.extend(rest);
    Ok(out)
}

/// Statistics of simulated fence advances against a bound.
#[derive(Debug, Clone, PartialEq)]
pub struct AdvanceStats {
    /// Simulations that succeeded.
    pub count: usize,
    /// Simulations that failed.
    pub failed: usize,
    /// The first failure's message, in support order.
    pub first_error: Option<String>,
    /// The largest advance.
    pub max: Option<f64>,
    /// The smallest advance.
    pub min: Option<f64>,
    /// The mean advance.
    pub mean: Option<f64>,
    /// `max / bound` (`None` without a maximum or for a bound that is not positive).
    pub max_over_bound: Option<f64>,
    /// The number of advances above the bound.
    pub exceeding_bound: usize,
    /// The seed of the supports.
    pub seed: u64,
    /// The largest simulation step, radians.
    pub step: f64,
    /// Each successful simulation's `(|rotation|, advance)` curve, when recorded (else
    /// empty curves), in support order.
    pub curves: Vec<Vec<(f64, f64)>>,
}

impl AdvanceStats {
    /// The statistics of `sims` (in support order) against `bound`, for supports of `seed`
    /// simulated with step `step`.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::mechanics::align_stats::AdvanceStats;
    ///
    /// let s = AdvanceStats::from_simulations(Vec::new(), 1.0, 0.01, 1);
    /// assert_eq!((s.count, s.failed, s.max, s.mean), (0, 0, None, None));
    /// ```
    pub fn from_simulations(
        sims: Vec<Result<Simulation, MechanicsError>>,
        bound: f64,
        step: f64,
        seed: u64,
    ) -> Self {
        let mut ok = Vec::new();
        let mut failed = 0;
        let mut first_error = None;
        for s in sims {
            match s {
                Ok(s) => ok.push(s),
                Err(e) => {
                    failed += 1;
                    first_error.get_or_insert_with(|| e.to_string());
                }
            }
        }
        let adv: Vec<f64> = ok.iter().map(|s| s.advance).collect();
        let max = adv
            .iter()
            .copied()
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        let min = adv
            .iter()
            .copied()
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.min(x))));
        let mean = if adv.is_empty() {
            None
        } else {
            Some(adv.iter().sum::<f64>() / adv.len() as f64)
        };
        AdvanceStats {
            count: ok.len(),
            failed,
            first_error,
            max,
            min,
            mean,
            max_over_bound: max.filter(|_| bound > 0.0).map(|m| m / bound),
            exceeding_bound: adv.iter().filter(|&&x| x > bound).count(),
            seed,
            step,
            curves: ok.into_iter().map(|s| s.trace).collect(),
        }
    }
}

/// Runs `simulate` on every support in parallel with step `step`, in support order.
fn simulate_each(
    supports: &[Support],
    step: f64,
    record: bool,
    simulate: impl Fn(&Support, &SimOptions) -> Result<Simulation, MechanicsError> + Sync,
) -> Vec<Result<Simulation, MechanicsError>> {
    let opts = SimOptions {
        max_step: step,
        record,
    };
    supports.par_iter().map(|s| simulate(s, &opts)).collect()
}

/// Simulates `req.samples` supports of a part (hull `hull`, CM at the origin) pushed from
/// facing normal `psi` by a fence with face angle `alpha` through a rotation of `rotation`
/// radians (which sets the step, [`simulation_step`]), and compares the advances with
/// `bound`. The supports are [`fence_supports`] of the hull.
///
/// # Errors
///
/// [`AlignSimError::Sampler`] if the hull is no support region, [`AlignSimError::Draw`] if
/// a support cannot be drawn. A failed simulation is counted in [`AdvanceStats::failed`].
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::align_stats::{simulate_part_advances, SimRequest};
/// use pushplan::{Tolerances, Vec2};
///
/// let square = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(x, y)| Vec2::new(x, y));
/// let req = SimRequest { samples: 8, seed: 1, record: false };
/// let rotation = 0.3;
/// let psi = std::f64::consts::FRAC_PI_4 - rotation;
/// let alpha = std::f64::consts::FRAC_PI_2;
/// let s = simulate_part_advances(&square, psi, alpha, rotation, 10.0, &req, &Tolerances::default())?;
/// assert_eq!(s.count + s.failed, 8);
/// # Ok::<(), pushplan::mechanics::align_stats::AlignSimError>(())
/// ```
pub fn simulate_part_advances(
    hull: &[Vec2],
    psi: f64,
    alpha: f64,
    rotation: f64,
    bound: f64,
    req: &SimRequest,
    tol: &Tolerances,
) -> Result<AdvanceStats, AlignSimError> {
    let step = simulation_step(rotation);
    let sims = if req.samples > 0 {
        let sampler = SupportSampler::polygon(hull, tol).map_err(AlignSimError::Sampler)?;
        let sup =
            fence_supports(&sampler, hull, req.samples, req.seed).map_err(AlignSimError::Draw)?;
        simulate_each(&sup, step, req.record, |s, opts| {
            simulate_part(hull, s, psi, alpha, opts, tol)
        })
    } else {
        Vec::new()
    };
    Ok(AdvanceStats::from_simulations(sims, bound, step, req.seed))
}

/// Simulates `req.samples` supports of the paper's disk geometry `g` turning from
/// `beta_from` to `beta_to` (radians), and compares the advances with `bound`: a quarter of
/// the supports are diametral dipods at evenly spaced angles, the rest [`fence_supports`]
/// of the disk.
///
/// # Errors
///
/// [`AlignSimError::Sampler`] for a radius that is no support region,
/// [`AlignSimError::Draw`] if a support cannot be drawn. A failed simulation is counted in
/// [`AdvanceStats::failed`].
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::align::disk_exact_bound;
/// use pushplan::mechanics::align_stats::{simulate_disk_advances, SimRequest};
/// use pushplan::mechanics::distance::DiskFence;
/// use pushplan::Tolerances;
///
/// let g = DiskFence::new(1.0, 0.6, std::f64::consts::FRAC_PI_2).unwrap();
/// let (b0, b1) = (0.2, 0.9);
/// let bound = disk_exact_bound(&g, b0, b1).unwrap().exact;
/// let req = SimRequest { samples: 40, seed: 1, record: true };
/// let s = simulate_disk_advances(&g, b0, b1, bound, &req, &Tolerances::default())?;
/// assert_eq!(s.count + s.failed, 40);
/// assert_eq!(s.curves.len(), s.count);
/// # Ok::<(), pushplan::mechanics::align_stats::AlignSimError>(())
/// ```
pub fn simulate_disk_advances(
    g: &DiskFence,
    beta_from: f64,
    beta_to: f64,
    bound: f64,
    req: &SimRequest,
    tol: &Tolerances,
) -> Result<AdvanceStats, AlignSimError> {
    let step = simulation_step(beta_to - beta_from);
    let sims = if req.samples > 0 {
        let sampler = SupportSampler::disk(g.a).map_err(AlignSimError::Sampler)?;
        let n_dipods = req.samples / 4;
        let mut sup = fence_supports(&sampler, &[], req.samples - n_dipods, req.seed)
            .map_err(AlignSimError::Draw)?;
        sup.extend((0..n_dipods).map(|i| diametral_dipod(g.a, PI * i as f64 / n_dipods as f64)));
        simulate_each(&sup, step, req.record, |s, opts| {
            simulate_disk(g, beta_from, beta_to, s, opts, tol)
        })
    } else {
        Vec::new()
    };
    Ok(AdvanceStats::from_simulations(sims, bound, step, req.seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sim(advance: f64) -> Simulation {
        Simulation {
            advance,
            rotation: 0.0,
            final_orientation: 0.0,
            final_position: Vec2::zeros(),
            contacts: Vec::new(),
            steps: 1,
            trace: vec![(0.0, 0.0), (1.0, advance)],
        }
    }

    #[test]
    fn statistics_of_three_advances_and_a_failure() {
        let fail = |why: &str| MechanicsError::NoConvergence {
            solver: "test",
            reason: why.to_string(),
        };
        let sims = vec![
            Ok(sim(1.0)),
            Err(fail("first")),
            Ok(sim(3.0)),
            Err(fail("second")),
            Ok(sim(2.0)),
        ];
        let s = AdvanceStats::from_simulations(sims, 2.5, 0.01, 9);
        assert_eq!((s.count, s.failed), (3, 2));
        assert_eq!(
            s.first_error.as_deref(),
            Some("test did not converge: first")
        );
        assert_eq!((s.max, s.min, s.mean), (Some(3.0), Some(1.0), Some(2.0)));
        assert_eq!(s.max_over_bound, Some(1.2));
        assert_eq!(s.exceeding_bound, 1);
        assert_eq!((s.seed, s.step), (9, 0.01));
        assert_eq!(s.curves.len(), 3);
        assert_eq!(s.curves[1], vec![(0.0, 0.0), (1.0, 3.0)]);
    }

    #[test]
    fn a_bound_that_is_not_positive_has_no_ratio() {
        let s = AdvanceStats::from_simulations(vec![Ok(sim(1.0))], 0.0, 0.01, 1);
        assert_eq!(s.max_over_bound, None);
        assert_eq!(s.exceeding_bound, 1);
    }

    #[test]
    fn no_samples_simulate_nothing_even_for_an_invalid_disk() {
        let g = DiskFence {
            a: 1.0,
            c: 1.0,
            alpha: 1.0,
        };
        let req = SimRequest {
            samples: 0,
            seed: 1,
            record: false,
        };
        let s = simulate_disk_advances(&g, 0.1, 0.2, 1.0, &req, &Tolerances::default()).unwrap();
        assert_eq!((s.count, s.failed), (0, 0));
        assert_eq!(s.step, 0.1 / STEPS);
    }

    #[test]
    fn corner_tripods_come_first_and_take_at_most_a_quarter() {
        let hexagon: Vec<Vec2> = (0..6)
            .map(|i| crate::angle::unit(i as f64 * PI / 3.0))
            .collect();
        let sampler = SupportSampler::polygon(&hexagon, &Tolerances::default()).unwrap();
        let sup = fence_supports(&sampler, &hexagon, 8, 3).unwrap();
        assert_eq!(sup.len(), 8);
        let corners = corner_tripods(&hexagon, 2);
        assert_eq!(corners.len(), 2);
        assert_eq!(sup[..2], corners[..]);
    }
}
