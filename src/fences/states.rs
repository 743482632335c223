//! The states and moves of the fence planner ([`super::search`]): what the part may rest on
//! after a fence, the windows it hands on, the classes of the next fence's angle, and each
//! fence's distance and tail.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::Arc;

use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::fences::layout::{PlannedFence, Reach};
use crate::fences::options::DesignOptions;
use crate::fences::part::{edge_of_normal, fence_advance, releases_cleanly};
use crate::fences::tail::{design_tail, TailShape, TailSpec, TAIL_PIECES};
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::{StepFunction, StepOutcome};
use crate::tol::Tolerances;
use crate::tol::{
    FENCE_CANDIDATE_SPACING_DEG, FENCE_CELL_INSET_DEG, FENCE_CRITICAL_DEDUP, FENCE_NORMAL_MATCH,
    FENCE_ORIENTATION_DEDUP,
};

/// What the search needs to know.
#[derive(Debug, Clone, Copy)]
pub struct SearchParams {
    /// Smallest fence angle (radians).
    pub min_angle: f64,
    /// Largest fence angle (radians).
    pub max_angle: f64,
    /// Angle error of a fence as set (radians).
    pub angle_tolerance: f64,
    /// Angle allowance of the part tolerances (radians).
    pub allowance: f64,
    /// The first fence covers starts at least this far from an unstable equilibrium.
    pub start_margin: f64,
    /// Most fences tried.
    pub max_fences: usize,
    /// Most states of one layer.
    pub max_states: usize,
    /// How far (radians) a result of the push function may be from its hull edge's normal:
    /// a near-symmetric part's averaged function moves them by up to its symmetry slack.
    pub normal_match: f64,
    /// The tails' end angle `γ_end` (radians).
    pub tail_end: f64,
    /// The part tolerances the tails hold for.
    pub part_tolerances: PartTolerances,
}

impl SearchParams {
    /// The parameters of a search for `part` with design options `opts` over fence angles
    /// `min_angle..max_angle` (radians), every margin keeping `allowance` (the part
    /// tolerances' angle allowance, plus the symmetry slack of a part planned on its
    /// symmetrized function), results matched to edges within `slack` more than exactly.
    pub fn of(
        part: &Part,
        opts: &DesignOptions,
        (min_angle, max_angle): (f64, f64),
        allowance: f64,
        slack: f64,
    ) -> Self {
        Self {
            min_angle,
            max_angle,
            angle_tolerance: opts.angle_tolerance,
            allowance,
            start_margin: opts.start_margin,
            max_fences: opts.max_fences,
            max_states: opts.max_states,
            normal_match: FENCE_NORMAL_MATCH + slack,
            tail_end: opts.tail_end,
            part_tolerances: opts.part_tolerances_for(part),
        }
    }
}

/// The belt the layout is checked on.
#[derive(Debug, Clone, Copy)]
pub struct BeltGeometry {
    /// Belt width.
    pub width: f64,
    /// Entry lane.
    pub entry: (f64, f64),
    /// The part's reach and the fences' angle tolerance.
    pub reach: Reach,
}

/// A state: the rail of the last fence and its set of canonical results (sorted).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) struct Key {
    pub(super) side: Side,
    pub(super) results: Vec<u32>,
    /// Where the fence's tail ends: an index into [`Ctx::ends`] (`0`: the design's tail
    /// end; the others end early, handing on wider windows with more turn to the next fence).
    pub(super) end: u8,
}

impl Key {
    /// One result, and the design's tail end: the part leaves in one narrow window.
    pub(super) fn is_goal(&self) -> bool {
        self.results.len() == 1 && self.end == 0
    }
}

/// The angles (degrees) at which a fence before the last may end its tail early, besides
/// the design's tail end (`docs/fence-design.md`, *Planner*): each hands on a window that
/// wide (plus the angle tolerance), whose far end the next fence turns more.
pub(super) const EARLY_END_LADDER_DEG: [f64; 6] = [3.0, 8.0, 15.0, 25.0, 35.0, 50.0];

/// A class of fence angles between critical angles, on a rail, with its outcome.
#[derive(Debug, Clone, Copy)]
pub(super) struct Class {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

/// What makes a state's fence buildable: its tail, cut per angle from one designed for the
/// steepest fence.
type TailCache = HashMap<(Side, Vec<u32>), Option<TailShape>>;

pub(super) struct Ctx<'a> {
    pub(super) part: &'a Part,
    pub(super) f: &'a StepFunction,
    pub(super) tol: Tolerances,
    pub(super) p: SearchParams,
    /// Canonical result id of each step.
    pub(super) id_of_step: Vec<u32>,
    /// The result angle of each canonical id, in `[0, period)`.
    pub(super) results: Vec<f64>,
    /// The hull edge of each result.
    pub(super) edge_of: Vec<Option<usize>>,
    /// The tail ends a state may have: the design's, then [`EARLY_END_LADDER_DEG`] within
    /// the angle range (radians).
    pub(super) ends: Vec<f64>,
    /// Whether the part leaves each rail's tail cleanly from each result, for each end.
    pub(super) clean: [Vec<Vec<bool>>; 2],
    pub(super) tails: std::cell::RefCell<TailCache>,
    /// [`Ctx::fence`]'s tails: the same fence comes back at every width the bisection
    /// tries and in every way into a state.
    cut_tails: std::cell::RefCell<CutTailCache>,
    /// [`Ctx::fence`]'s distances.
    distances: std::cell::RefCell<DistanceCache>,
}

/// Tails cut for a fence, with their extent: by rail, results, tail end and angle (bits).
type CutTailCache = HashMap<(Side, Vec<u32>, u8, u64), Option<(Arc<TailShape>, (f64, f64))>>;

/// Guaranteed distances: by rail, angle (bits) and the windows before (bits; one
/// `u64::MAX` for the first fence).
type DistanceCache = HashMap<(Side, u64, Vec<u64>), f64>;

pub(super) fn side_index(s: Side) -> usize {
    match s {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// The exit window (world orientations, `lo ≤ hi`) of result `r` after a fence on `side`
/// whose part leaves at angle `gamma` (the fence's angle for a straight fence, the tail's
/// end angle for a tailed one), widened by `eps` at its flush end (module docs).
pub fn exit_window(side: Side, gamma: f64, r: f64, eps: f64) -> (f64, f64) {
    match side {
        Side::Left => (3.0 * PI - gamma - r - eps, 3.0 * PI - r),
        Side::Right => (2.0 * PI - r, 2.0 * PI + gamma - r + eps),
    }
}

/// Where the window `(lo, hi)` of world orientations meets the push function for a fence
/// of equivalent push angle `phi`: the step, and the smaller distance of the window's ends
/// from that step's breakpoints (radians, negative or `None` when the window leaves the
/// step). Also the window's `ψ` range, `(ψ_lo, ψ_hi)`.
pub fn meet(
    f: &StepFunction,
    phi: f64,
    window: (f64, f64),
    tol: f64,
) -> (Option<(usize, f64)>, (f64, f64)) {
    let psi_lo = phi + PI - window.1;
    let psi_hi = phi + PI - window.0;
    let mid = 0.5 * (psi_lo + psi_hi);
    let k = match f.locate(mid, tol) {
        StepOutcome::Inside(k) => k,
        StepOutcome::Breakpoint(_) => return (None, (psi_lo, psi_hi)),
    };
    let s = f.steps[k];
    let width = s.to - s.from;
    let d_lo = angle::normalize(psi_lo - s.from);
    let d_hi = d_lo + (psi_hi - psi_lo);
    if d_hi >= width {
        return (None, (psi_lo, psi_hi));
    }
    (Some((k, d_lo.min(width - d_hi))), (psi_lo, psi_hi))
}

impl<'a> Ctx<'a> {
    pub(super) fn new(
        part: &'a Part,
        f: &'a StepFunction,
        tol: &Tolerances,
        p: SearchParams,
    ) -> Self {
        let period = f.period;
        let mut results: Vec<f64> = Vec::new();
        let mut id_of_step = Vec::with_capacity(f.steps.len());
        for s in &f.steps {
            let r = s.result.rem_euclid(period);
            let id = results.iter().position(|&x| {
                let d = (x - r).abs();
                d <= FENCE_ORIENTATION_DEDUP || (period - d).abs() <= FENCE_ORIENTATION_DEDUP
            });
            let id = match id {
                Some(i) => i,
                None => {
                    results.push(r);
                    results.len() - 1
                }
            };
            id_of_step.push(id as u32);
        }
        let edge_of: Vec<Option<usize>> = results
            .iter()
            .map(|&r| edge_of_normal(part, r, p.normal_match))
            .collect();
        let margin = tol.angle + p.allowance;
        let mut ends = vec![p.tail_end];
        ends.extend(
            EARLY_END_LADDER_DEG
                .iter()
                .map(|d| d.to_radians())
                .filter(|&g| g > p.tail_end && g < p.max_angle),
        );
        let clean_for = |side: Side| -> Vec<Vec<bool>> {
            ends.iter()
                .map(|&g| {
                    edge_of
                        .iter()
                        .map(|e| {
                            e.is_some_and(|e| {
                                releases_cleanly(part, e, side, g + p.angle_tolerance, margin)
                            })
                        })
                        .collect()
                })
                .collect()
        };
        let clean = [clean_for(Side::Left), clean_for(Side::Right)];
        Self {
            part,
            f,
            tol: *tol,
            p,
            id_of_step,
            results,
            edge_of,
            ends,
            clean,
            tails: std::cell::RefCell::new(HashMap::new()),
            cut_tails: std::cell::RefCell::new(HashMap::new()),
            distances: std::cell::RefCell::new(HashMap::new()),
        }
    }

    fn phi(side: Side, beta: f64) -> f64 {
        side.push_angle(beta)
    }

    /// The tail (designed for the steepest fence) of a fence on `side` holding `results`,
    /// `None` when no tail holds them all.
    fn master_tail(&self, side: Side, results: &[u32]) -> Option<TailShape> {
        let key = (side, results.to_vec());
        if let Some(t) = self.tails.borrow().get(&key) {
            return t.clone();
        }
        let edges: Option<Vec<usize>> = results.iter().map(|&c| self.edge_of[c as usize]).collect();
        let t = edges.and_then(|edges| {
            let spec = TailSpec {
                beta: self.p.max_angle,
                end: self.p.tail_end,
                angle_tolerance: self.p.angle_tolerance,
                part_tolerances: self.p.part_tolerances,
                pieces: TAIL_PIECES,
            };
            design_tail(self.part, &edges, side, &spec, &self.tol).ok()
        });
        self.tails.borrow_mut().insert(key, t.clone());
        t
    }

    /// Whether a fence on `side` may hold `results`: a tail exists and the part leaves its
    /// end cleanly.
    pub(super) fn buildable(&self, side: Side, results: &[u32], end: u8) -> bool {
        results
            .iter()
            .all(|&c| self.clean[side_index(side)][end as usize][c as usize])
            && self.master_tail(side, results).is_some()
    }

    /// The tail of a fence on `side` at `beta` holding `results`.
    pub(super) fn tail(
        &self,
        side: Side,
        beta: f64,
        results: &[u32],
        end: u8,
    ) -> Option<TailShape> {
        let t = self.master_tail(side, results)?.cut(beta)?;
        match end {
            0 => Some(t),
            j => t.truncate(self.ends[j as usize]),
        }
    }

    /// The tailed fence `(side, beta)` holding `results` with tail end `end`, entered
    /// through `windows` (`None`: the first fence), with its guaranteed distance; `None`
    /// when no tail reaches that end (remembered, [`FenceCache`]).
    ///
    /// # Errors
    ///
    /// [`MechanicsError`] when the exact bound fails.
    pub(super) fn fence(
        &self,
        windows: Option<&[(f64, f64)]>,
        side: Side,
        beta: f64,
        results: &[u32],
        end: u8,
    ) -> Result<Option<PlannedFence>, MechanicsError> {
        let tkey = (side, results.to_vec(), end, beta.to_bits());
        let cached = self.cut_tails.borrow().get(&tkey).cloned();
        let tail = match cached {
            Some(t) => t,
            None => {
                let t = self.tail(side, beta, results, end).map(|t| {
                    let extent = t.extent();
                    (Arc::new(t), extent)
                });
                self.cut_tails.borrow_mut().insert(tkey, t.clone());
                t
            }
        };
        let Some((tail, extent)) = tail else {
            return Ok(None);
        };
        let bits = match windows {
            None => vec![u64::MAX],
            Some(ws) => ws
                .iter()
                .flat_map(|w| [w.0.to_bits(), w.1.to_bits()])
                .collect(),
        };
        let dkey = (side, beta.to_bits(), bits);
        let cached = self.distances.borrow().get(&dkey).copied();
        let distance = match cached {
            Some(d) => d,
            None => {
                let d = self.distance(windows, side, beta)?;
                self.distances.borrow_mut().insert(dkey, d);
                d
            }
        };
        Ok(Some(PlannedFence::shared(
            side, beta, distance, tail, extent,
        )))
    }

    /// Whether a class of angles has a fence steeper than tail end `end` among its
    /// candidates (its top one lies at least the inset below its end, [`Self::candidates`]).
    pub(super) fn admits(&self, class: Class, end: u8) -> bool {
        end == 0 || class.hi - FENCE_CELL_INSET_DEG.to_radians() > self.ends[end as usize]
    }

    /// The windows a state hands to the next fence.
    pub(super) fn windows(&self, key: &Key) -> Vec<(f64, f64)> {
        key.results
            .iter()
            .map(|&c| {
                exit_window(
                    key.side,
                    self.ends[key.end as usize],
                    self.results[c as usize],
                    self.p.angle_tolerance,
                )
            })
            .collect()
    }

    /// The next state's results for the fence `(side2, beta2)` after `windows`, `None`
    /// when a window meets a breakpoint within the margin.
    pub(super) fn outcome(
        &self,
        windows: &[(f64, f64)],
        side2: Side,
        beta2: f64,
    ) -> Option<Vec<u32>> {
        let phi2 = Self::phi(side2, beta2);
        let need = self.p.angle_tolerance + self.p.allowance;
        let mut out: Vec<u32> = Vec::with_capacity(windows.len());
        for &w in windows {
            match meet(self.f, phi2, w, self.tol.angle).0 {
                Some((k, m)) if m > need => out.push(self.id_of_step[k]),
                _ => return None,
            }
        }
        out.sort_unstable();
        out.dedup();
        Some(out)
    }

    /// The classes of fence angles on `side2` after `windows` (module docs), with each
    /// class's outcome.
    pub(super) fn classes(&self, windows: &[(f64, f64)], side2: Side) -> Vec<(Class, Vec<u32>)> {
        let (b0, b1) = (self.p.min_angle, self.p.max_angle);
        let m = self.p.angle_tolerance + self.p.allowance;
        let tau = 2.0 * PI;
        let mut crit = vec![b0, b1];
        let mut push = |v: f64| {
            let x = b0 + (v - b0).rem_euclid(tau);
            if x < b1 {
                crit.push(x);
            }
        };
        for &(lo, hi) in windows {
            for b in self.f.breakpoints() {
                match side2 {
                    Side::Left => {
                        push(3.0 * PI - hi - m - b);
                        push(3.0 * PI - lo + m - b);
                    }
                    Side::Right => {
                        push(b + hi + m);
                        push(b + lo - m);
                    }
                }
            }
        }
        crit.sort_by(f64::total_cmp);
        crit.dedup_by(|a, b| (*a - *b).abs() <= FENCE_CRITICAL_DEDUP);
        let mut out: Vec<(Class, Vec<u32>)> = Vec::new();
        for w in crit.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            if hi - lo <= FENCE_CRITICAL_DEDUP {
                continue;
            }
            let Some(r) = self.outcome(windows, side2, 0.5 * (lo + hi)) else {
                continue;
            };
            match out.last_mut() {
                Some((c, last)) if *last == r && (c.hi - lo).abs() <= FENCE_CRITICAL_DEDUP => {
                    c.hi = hi;
                }
                _ => out.push((Class { lo, hi }, r)),
            }
        }
        out
    }

    /// The angles of a class the layout tries: inset from critical ends (or a range end that
    /// bounds it, when the outcome holds there) and evenly between, at most
    /// [`FENCE_CANDIDATE_SPACING_DEG`] apart.
    pub(super) fn candidates(
        &self,
        c: Class,
        windows: Option<&[(f64, f64)]>,
        side: Side,
    ) -> Vec<f64> {
        let q = FENCE_CELL_INSET_DEG.to_radians().min(0.25 * (c.hi - c.lo));
        let n = ((c.hi - c.lo) / FENCE_CANDIDATE_SPACING_DEG.to_radians())
            .ceil()
            .max(2.0) as usize;
        let mut out: Vec<f64> = (1..n)
            .map(|j| c.lo + (c.hi - c.lo) * j as f64 / n as f64)
            .collect();
        for (end, inset) in [(c.lo, c.lo + q), (c.hi, c.hi - q)] {
            let at_range = (end - self.p.min_angle).abs() <= FENCE_CRITICAL_DEDUP
                || (end - self.p.max_angle).abs() <= FENCE_CRITICAL_DEDUP;
            let exact_ok = at_range
                && match windows {
                    None => true,
                    Some(w) => self.outcome(w, side, end).is_some(),
                };
            out.push(if exact_ok { end } else { inset });
        }
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= FENCE_CRITICAL_DEDUP);
        out
    }

    /// The guaranteed distance of a fence `(side, beta)` entered through `windows`
    /// (`None`: the first fence, every start at least the start margin from a breakpoint).
    pub(super) fn distance(
        &self,
        windows: Option<&[(f64, f64)]>,
        side: Side,
        beta: f64,
    ) -> Result<f64, MechanicsError> {
        let phi = Self::phi(side, beta);
        let eps = self.p.angle_tolerance;
        let mut worst: f64 = 0.0;
        let mut bound = |psi: f64| -> Result<(), MechanicsError> {
            worst = worst.max(fence_advance(
                self.part,
                psi,
                side,
                (beta, eps),
                &self.p.part_tolerances,
                &self.tol,
            )?);
            Ok(())
        };
        match windows {
            None => {
                // The start margin is against the fence as set.
                let sm = self.p.start_margin;
                for s in &self.f.steps {
                    bound(s.from + sm)?;
                    bound(s.to - sm)?;
                }
            }
            Some(ws) => {
                // The fence set off by up to `eps` meets each window that much further on.
                for &w in ws {
                    let (_, (lo, hi)) = meet(self.f, phi, w, self.tol.angle);
                    bound(lo - eps)?;
                    bound(hi + eps)?;
                }
            }
        }
        Ok(worst)
    }
}

/// A move into a state: the predecessor (in the layer before) and the class of angles.
#[derive(Debug, Clone, Copy)]
pub(super) struct Move {
    pub(super) pred: usize,
    pub(super) class: Class,
}
