//! Parallel Monte-Carlo sampling of energy-minimizing CORs over random supports (the paper's
//! figure 2-3), reproducible from a seed whatever the number of threads.
//!
//! The `m` samples are cut into chunks of [`CHUNK`]; chunk `i` draws from
//! `ChaCha8Rng::seed_from_u64(seed)` on stream `i`. Newton starts cold (from the best support
//! point's descent direction, see [`cor_from`]): for independent random supports the previous
//! COR is a worse start (8.1 against 6.4 iterations on average for the paper's fence
//! geometry); a simulation that moves the part a little per step should pass its previous COR. Chunks run in parallel with rayon and their statistics are
//! combined in chunk order, so the result depends only on `seed` and `m`.
//!
//! A sampled COR counts as **outside** when its distance from the CM exceeds the boundary
//! polyline's in the same direction by more than
//! `2 · max_sagitta + tol::LOCUS_OUTSIDE_SLACK · a`
//! ([`SampleStats::tolerance`]).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::math::Vec2;
use crate::mechanics::cor::{cor_from, CorKind};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::{LocusBoundary, PushGeometry};
use crate::mechanics::support::{Support, SupportSampler};
use crate::tol;
use crate::tol::Tolerances;

/// Samples per chunk (one RNG stream each).
pub const CHUNK: usize = 4096;

/// Which random supports to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportKind {
    /// Section 3.3 tripods.
    Tripod,
    /// k-point supports.
    KPoint(usize),
    /// Tripods on the region's corners (rim points for a disk).
    CornerTripod,
}

impl SupportKind {
    fn draw(&self, s: &SupportSampler, rng: &mut ChaCha8Rng) -> Result<Support, MechanicsError> {
        match *self {
            SupportKind::Tripod => s.tripod(rng),
            SupportKind::KPoint(k) => s.k_point(rng, k),
            SupportKind::CornerTripod => s.corner_tripod(rng),
        }
    }
}

/// Statistics of a sampling run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleStats {
    /// CORs computed (translation: none).
    pub count: usize,
    /// CORs outside the boundary beyond [`Self::tolerance`].
    pub outside: usize,
    /// The tolerance used for `outside` (a length).
    pub tolerance: f64,
    /// The largest radial excess over the boundary (negative when all are inside).
    pub max_excess: f64,
    /// The farthest sampled COR from the CM.
    pub farthest: Vec2,
    /// `|farthest|`.
    pub max_distance: f64,
    /// The largest `e·r` over the samples: how far the CORs reach towards the contact side,
    /// the sampled approach to `r_min`.
    pub max_toward_contact: f64,
    /// The largest lever arm `e·(c − r)` over the samples (the slowest sampled rotation).
    pub max_lever_arm: f64,
    /// How many CORs fell exactly on a support point.
    pub at_support_point: usize,
}

impl SampleStats {
    fn empty(tolerance: f64) -> Self {
        Self {
            count: 0,
            outside: 0,
            tolerance,
            max_excess: f64::NEG_INFINITY,
            farthest: Vec2::zeros(),
            max_distance: 0.0,
            max_toward_contact: f64::NEG_INFINITY,
            max_lever_arm: f64::NEG_INFINITY,
            at_support_point: 0,
        }
    }

    fn merge(mut self, o: &Self) -> Self {
        self.count += o.count;
        self.outside += o.outside;
        self.max_excess = self.max_excess.max(o.max_excess);
        if o.max_distance > self.max_distance {
            self.max_distance = o.max_distance;
            self.farthest = o.farthest;
        }
        self.max_toward_contact = self.max_toward_contact.max(o.max_toward_contact);
        self.max_lever_arm = self.max_lever_arm.max(o.max_lever_arm);
        self.at_support_point += o.at_support_point;
        self
    }
}

/// Samples `m` random supports of `kind` from `sampler`, computes each energy-minimizing COR
/// for `geometry` and compares it with `boundary` (module docs).
///
/// # Errors
///
/// Errors of the sampler or of [`cor_from`] (the first one in chunk order).
pub fn sample_cors(
    geometry: &PushGeometry,
    boundary: &LocusBoundary,
    sampler: &SupportSampler,
    kind: SupportKind,
    m: usize,
    seed: u64,
    tol: &Tolerances,
) -> Result<SampleStats, MechanicsError> {
    let tolerance = 2.0 * boundary.max_sagitta() + tol::LOCUS_OUTSIDE_SLACK * geometry.a();
    let nchunks = m.div_ceil(CHUNK);
    let per: Vec<Result<SampleStats, MechanicsError>> = (0..nchunks)
        .into_par_iter()
        .map(|ci| {
            let n = CHUNK.min(m - ci * CHUNK);
            let mut rng = chunk_rng(seed, ci);
            let mut st = SampleStats::empty(tolerance);
            let e = geometry.axis();
            let c = geometry.c();
            for _ in 0..n {
                let s = kind.draw(sampler, &mut rng)?;
                let sol = cor_from(&s, c, geometry.alpha(), None, tol)?;
                let Some(r) = sol.cor else { continue };
                st.count += 1;
                if matches!(sol.kind, CorKind::AtSupportPoint(_)) {
                    st.at_support_point += 1;
                }
                let ex = boundary.containment(r).radial_excess;
                st.max_excess = st.max_excess.max(ex);
                if ex > tolerance {
                    st.outside += 1;
                }
                let dist = r.norm();
                if dist > st.max_distance {
                    st.max_distance = dist;
                    st.farthest = r;
                }
                st.max_toward_contact = st.max_toward_contact.max(e.dot(&r));
                st.max_lever_arm = st.max_lever_arm.max(e.dot(&(c - r)));
            }
            Ok(st)
        })
        .collect();
    let mut total = SampleStats::empty(tolerance);
    for r in per {
        total = total.merge(&r?);
    }
    Ok(total)
}

/// Up to `m` sampled CORs themselves (for pictures), same streams as [`sample_cors`].
///
/// # Errors
///
/// As [`sample_cors`].
pub fn sample_cor_points(
    geometry: &PushGeometry,
    sampler: &SupportSampler,
    kind: SupportKind,
    m: usize,
    seed: u64,
    tol: &Tolerances,
) -> Result<Vec<Vec2>, MechanicsError> {
    let nchunks = m.div_ceil(CHUNK);
    let per: Vec<Result<Vec<Vec2>, MechanicsError>> = (0..nchunks)
        .into_par_iter()
        .map(|ci| {
            let n = CHUNK.min(m - ci * CHUNK);
            let mut rng = chunk_rng(seed, ci);
            let mut out = Vec::with_capacity(n);
            for _ in 0..n {
                let s = kind.draw(sampler, &mut rng)?;
                let sol = cor_from(&s, geometry.c(), geometry.alpha(), None, tol)?;
                if let Some(r) = sol.cor {
                    out.push(r);
                }
            }
            Ok(out)
        })
        .collect();
    let mut all = Vec::with_capacity(m);
    for r in per {
        all.extend(r?);
    }
    Ok(all)
}

/// The RNG of chunk `i`: stream `i` of the seed.
pub fn chunk_rng(seed: u64, i: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i as u64);
    rng
}
