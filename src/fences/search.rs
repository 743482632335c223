//! The fence planner: a layered search over what a belt can know about the part after each
//! fence, with every fence's own angle.
//!
//! # States
//!
//! Fences have absolute angles, so the search works in the world frame. After a fence
//! (rail `s`, angle `β`) the part has left the tip at an orientation in one of the fence's
//! exit windows, one per push-function result `r` that fence can end on:
//!
//! ```text
//! left rail:   [3π − β − r − ε,  3π − r]        (flush at 3π − β − r, turning up to β)
//! right rail:  [2π − r,          2π + β − r + ε]
//! ```
//!
//! The end `3π − r` (left) or `2π − r` (right) is the orientation whose edge `r` is parallel
//! to the belt's motion, where the exit turn stops ([`super::exit`]): it does not depend on
//! the fence's angle, so an error of the fence's angle moves only the flush end, by at most
//! `ε` (the angle tolerance), and the window is widened there. A state is `(s, β, R)`, `R`
//! the set of results modulo the push function's period (a symmetric part's congruent edges
//! are one result).
//!
//! # Moves
//!
//! The next fence is on the other rail, at an angle `β'` of the grid
//! `β_min, β_min + h, …, β_max` (`h` = [`DesignOptions::angle_step`](super::DesignOptions),
//! `β_max` always included). It meets a window at `ψ = φ' + π − θ` (`φ'` its equivalent push
//! angle); the move is allowed only when every window of `R` lies inside one step of the
//! push function with more than `ε + λ` to spare at both ends (`ε` the next fence's own
//! angle error, `λ` the part tolerances' angle allowance,
//! [`PlanKind::angle_allowance`](crate::action::PlanKind::angle_allowance)), and when the part leaves the new fence's tip
//! cleanly from each of its results ([`super::releases_cleanly`] at `β' + ε`). The new state
//! holds those steps' results. The first fence meets every orientation: its state holds
//! every result. A state with one result is a goal.
//!
//! # Cost
//!
//! The search is breadth-first, so the first layer with a goal has the fewest fences
//! possible on the grid. Among that layer's designs the planner keeps the shortest belt:
//! a forward pass over the moves that lead to a goal lays each fence out
//! ([`super::Layout`]) with its guaranteed distance (the worst exact bound over the windows
//! that enter it) and keeps, for each state, the way into it with the least belt so far. The
//! layout of a fence depends on where the previous tip is, so this is the shortest belt
//! among the designs that are shortest into every state, not an exhaustive minimum; when
//! no design of that layer fits the belt, the next layer is tried.

use std::collections::HashMap;
use std::f64::consts::PI;

use crate::angle;
use crate::geometry::polygon::Part;
use crate::mechanics::align::guaranteed_advance;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::{StepFunction, StepOutcome};
use crate::tol::Tolerances;

use crate::fences::belt::Side;
use crate::fences::layout::{layout, Layout, PlannedFence};
use crate::fences::part::{edge_of_normal, release_limit, releases_cleanly};
use crate::tol::{FENCE_ANGLE_GRID_END, FENCE_ORIENTATION_DEDUP};

/// What the search needs to know.
#[derive(Debug, Clone, Copy)]
pub struct SearchParams {
    /// Smallest fence angle (radians).
    pub min_angle: f64,
    /// Largest fence angle (radians).
    pub max_angle: f64,
    /// Grid step of fence angles (radians).
    pub step: f64,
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
}

/// The belt the layout is checked on.
#[derive(Debug, Clone, Copy)]
pub struct BeltGeometry {
    /// Belt width.
    pub width: f64,
    /// Entry lane.
    pub entry: (f64, f64),
    /// Part radius `a`.
    pub a: f64,
    /// Part diameter `D`.
    pub d: f64,
}

/// What the search found.
#[derive(Debug, Clone, Default)]
pub struct Found {
    /// The fences of the shortest design that fits, upstream first.
    pub best: Option<Vec<PlannedFence>>,
    /// Designs of the fewest fences that orient the part but do not fit the belt, with
    /// the reason (the shortest of each layer tried).
    pub misfits: Vec<(Vec<PlannedFence>, String)>,
    /// The fewest fences that orient the part on this grid, fitting or not.
    pub fewest: Option<usize>,
    /// Why no sequence orients the part, when none does.
    pub reason: Option<String>,
    /// States expanded in all.
    pub states: usize,
    /// At every fence angle of the range the tip would catch the part on some edge.
    pub caught: bool,
    /// The fewest resting edges any sequence leaves the part on, with their outward
    /// normals (part frame, radians, one per class modulo the period) and the number of
    /// fences that reaches them.
    pub closest: Option<(Vec<f64>, usize)>,
}

/// A state: rail, grid index of the angle, set of canonical results (sorted).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct Key {
    side: Side,
    j: usize,
    results: Vec<u32>,
}

struct Ctx<'a> {
    part: &'a Part,
    f: &'a StepFunction,
    tol: Tolerances,
    p: SearchParams,
    betas: Vec<f64>,
    /// Canonical result id of each step.
    id_of_step: Vec<u32>,
    /// The result angle of each canonical id, in `[0, period)`.
    results: Vec<f64>,
    /// Whether the part leaves each rail's fence of each angle cleanly from each result:
    /// `[side][j][id]`.
    clean: [Vec<Vec<bool>>; 2],
}

fn side_index(s: Side) -> usize {
    match s {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// The exit window (world orientations, `lo ≤ hi`) of result `r` after a fence on `side`
/// at angle `beta`, widened by `eps` at its flush end (module docs).
pub fn exit_window(side: Side, beta: f64, r: f64, eps: f64) -> (f64, f64) {
    match side {
        Side::Left => (3.0 * PI - beta - r - eps, 3.0 * PI - r),
        Side::Right => (2.0 * PI - r, 2.0 * PI + beta - r + eps),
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
    fn new(part: &'a Part, f: &'a StepFunction, tol: &Tolerances, p: SearchParams) -> Self {
        let mut betas = Vec::new();
        let n = ((p.max_angle - p.min_angle) / p.step).floor().max(0.0) as usize;
        for j in 0..=n {
            betas.push(p.min_angle + j as f64 * p.step);
        }
        if betas
            .last()
            .is_none_or(|&b| b < p.max_angle - FENCE_ANGLE_GRID_END)
        {
            betas.push(p.max_angle);
        }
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
        let margin = tol.angle + p.allowance;
        let clean_for = |side: Side| -> Vec<Vec<bool>> {
            betas
                .iter()
                .map(|&b| {
                    results
                        .iter()
                        .map(|&r| match edge_of_normal(part, r, p.normal_match) {
                            Some(e) => {
                                releases_cleanly(part, e, side, b + p.angle_tolerance, margin)
                            }
                            None => false,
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
            betas,
            id_of_step,
            results,
            clean,
        }
    }

    fn is_clean(&self, side: Side, j: usize, results: &[u32]) -> bool {
        results
            .iter()
            .all(|&c| self.clean[side_index(side)][j][c as usize])
    }

    /// The state after the next fence `(side', j')` from state `key`, or `None` when a
    /// window meets a breakpoint within the margin or the tip catches the part.
    fn step(&self, key: &Key, j2: usize) -> Option<Key> {
        let side2 = key.side.other();
        let beta = self.betas[key.j];
        let beta2 = self.betas[j2];
        let phi2 = side2.push_angle(beta2);
        let need = self.p.angle_tolerance + self.p.allowance;
        let mut out: Vec<u32> = Vec::with_capacity(key.results.len());
        for &c in &key.results {
            let w = exit_window(
                key.side,
                beta,
                self.results[c as usize],
                self.p.angle_tolerance,
            );
            match meet(self.f, phi2, w, self.tol.angle).0 {
                Some((k, m)) if m > need => out.push(self.id_of_step[k]),
                _ => return None,
            }
        }
        out.sort_unstable();
        out.dedup();
        if !self.is_clean(side2, j2, &out) {
            return None;
        }
        Some(Key {
            side: side2,
            j: j2,
            results: out,
        })
    }

    /// The guaranteed distance of the fence of state `to` when it is entered from `from`
    /// (`None`: the first fence).
    fn distance(&self, from: Option<&Key>, to: &Key) -> Result<f64, MechanicsError> {
        let beta2 = self.betas[to.j];
        let alpha = to.side.alpha(beta2);
        let phi2 = to.side.push_angle(beta2);
        let mut worst: f64 = 0.0;
        let mut bound = |psi: f64| -> Result<(), MechanicsError> {
            let b = guaranteed_advance(self.part, angle::normalize(psi), alpha, &self.tol)?;
            worst = worst.max(b.exact);
            Ok(())
        };
        match from {
            None => {
                let sm = self.p.start_margin;
                for s in &self.f.steps {
                    bound(s.from + sm)?;
                    bound(s.to - sm)?;
                }
            }
            Some(k) => {
                let beta = self.betas[k.j];
                for &c in &k.results {
                    let w = exit_window(
                        k.side,
                        beta,
                        self.results[c as usize],
                        self.p.angle_tolerance,
                    );
                    let (_, (lo, hi)) = meet(self.f, phi2, w, self.tol.angle);
                    bound(lo)?;
                    bound(hi)?;
                }
            }
        }
        Ok(worst)
    }
}

/// Searches fence sequences for `part` (module docs).
///
/// # Errors
///
/// [`MechanicsError`] when the exact bound fails.
pub fn search(
    part: &Part,
    f: &StepFunction,
    tol: &Tolerances,
    p: SearchParams,
    belt: BeltGeometry,
) -> Result<Found, MechanicsError> {
    let ctx = Ctx::new(part, f, tol, p);
    let all: Vec<u32> = (0..ctx.results.len() as u32).collect();
    let mut found = Found::default();
    // Layers of states; for each state of a layer, the indices of its predecessors in the
    // layer before.
    let mut layers: Vec<Vec<Key>> = Vec::new();
    let mut preds: Vec<Vec<Vec<usize>>> = Vec::new();
    let mut first = Vec::new();
    for side in [Side::Left, Side::Right] {
        for j in 0..ctx.betas.len() {
            if ctx.is_clean(side, j, &all) {
                first.push(Key {
                    side,
                    j,
                    results: all.clone(),
                });
            }
        }
    }
    if first.is_empty() {
        // The steepest fence that releases the part from every edge it may rest on.
        let margin = tol.angle + p.allowance + p.angle_tolerance;
        let steepest = ctx
            .results
            .iter()
            .filter_map(|&r| edge_of_normal(part, r, p.normal_match))
            .flat_map(|e| [Side::Left, Side::Right].map(|side| release_limit(part, e, side)))
            .fold(f64::INFINITY, f64::min)
            - margin;
        found.caught = true;
        found.reason = Some(if steepest > 0.0 {
            format!(
                "at every fence angle of the range the tip would catch the part on the next \
                 edge (a hull corner wider than 180° minus the fence angle): only fences below \
                 {:.2}° release it from every edge, with the angle tolerance and the part \
                 tolerances",
                steepest.to_degrees()
            )
        } else {
            format!(
                "no fence angle releases the part from every edge: a hull corner next to a \
                 resting edge is within {:.3}° of straight, less than the angle tolerance and \
                 the part tolerances ({:.3}°), so the tip would catch the next edge",
                (steepest + margin).to_degrees(),
                margin.to_degrees()
            )
        });
        return Ok(found);
    }
    preds.push(vec![Vec::new(); first.len()]);
    let mut seen: std::collections::HashSet<Key> = first.iter().cloned().collect();
    layers.push(first);
    loop {
        let l = layers.len() - 1;
        found.states += layers[l].len();
        if let Some(k) = layers[l].iter().min_by_key(|k| k.results.len()) {
            if found
                .closest
                .as_ref()
                .is_none_or(|(r, _)| k.results.len() < r.len())
            {
                let normals = k.results.iter().map(|&c| ctx.results[c as usize]).collect();
                found.closest = Some((normals, l + 1));
            }
        }
        let goals: Vec<usize> = (0..layers[l].len())
            .filter(|&i| layers[l][i].results.len() == 1)
            .collect();
        if !goals.is_empty() {
            found.fewest.get_or_insert(l + 1);
            match cheapest(&ctx, &layers, &preds, &goals, belt)? {
                (Some(best), _) => {
                    found.best = Some(best);
                    return Ok(found);
                }
                (None, misfits) => found.misfits.extend(misfits),
            }
        }
        if layers.len() >= p.max_fences {
            if found.fewest.is_none() {
                found.reason = Some(format!(
                    "no sequence of up to {} fences orients the part",
                    p.max_fences
                ));
            }
            return Ok(found);
        }
        let mut index: HashMap<Key, usize> = HashMap::new();
        let mut next: Vec<Key> = Vec::new();
        let mut next_preds: Vec<Vec<usize>> = Vec::new();
        for (i, key) in layers[l].iter().enumerate() {
            if key.results.len() == 1 {
                continue;
            }
            for j2 in 0..ctx.betas.len() {
                let Some(k2) = ctx.step(key, j2) else {
                    continue;
                };
                match index.get(&k2) {
                    Some(&n) => next_preds[n].push(i),
                    None => {
                        index.insert(k2.clone(), next.len());
                        next.push(k2);
                        next_preds.push(vec![i]);
                    }
                }
            }
            if next.len() > p.max_states {
                found.reason = Some(format!(
                    "the search stopped at {} states after {} fences",
                    next.len(),
                    l + 1
                ));
                return Ok(found);
            }
        }
        if next.is_empty() {
            if found.fewest.is_none() {
                found.reason = Some(format!(
                    "after {} fence(s) no next fence within the angle range holds every exit \
                     window inside one capture interval with {:.2}° to spare",
                    l + 1,
                    (p.angle_tolerance + p.allowance).to_degrees()
                ));
            }
            return Ok(found);
        }
        // States reached before lead to states reached before: when the layer brings no
        // new state, no longer sequence reaches a goal.
        let new = next.iter().filter(|k| !seen.contains(*k)).count();
        if new == 0 {
            if found.fewest.is_none() {
                found.reason = Some(format!(
                    "fences after the first {} reach only states already reached, none of them \
                     one orientation, so no longer sequence helps",
                    l + 1
                ));
            }
            return Ok(found);
        }
        seen.extend(next.iter().cloned());
        layers.push(next);
        preds.push(next_preds);
    }
}

/// A way into a state: the belt laid out so far and the fences.
#[derive(Clone)]
struct Way {
    layout: Layout,
    fences: Vec<PlannedFence>,
}

/// The shortest design that fits among the ways into `goals` (module docs, *Cost*), and
/// when none fits, the shortest ignoring the belt's width for each rail of the first fence.
#[allow(clippy::type_complexity)]
fn cheapest(
    ctx: &Ctx<'_>,
    layers: &[Vec<Key>],
    preds: &[Vec<Vec<usize>>],
    goals: &[usize],
    belt: BeltGeometry,
) -> Result<(Option<Vec<PlannedFence>>, Vec<(Vec<PlannedFence>, String)>), MechanicsError> {
    let last = layers.len() - 1;
    // States that lead to a goal, layer by layer backwards.
    let mut useful: Vec<Vec<bool>> = layers.iter().map(|l| vec![false; l.len()]).collect();
    for &g in goals {
        useful[last][g] = true;
    }
    for l in (1..=last).rev() {
        for i in 0..layers[l].len() {
            if useful[l][i] {
                for &p in &preds[l][i] {
                    useful[l - 1][p] = true;
                }
            }
        }
    }
    // The guaranteed distance of every useful move, once.
    let mut first_dist: Vec<f64> = vec![0.0; layers[0].len()];
    for (i, key) in layers[0].iter().enumerate() {
        if useful[0][i] {
            first_dist[i] = ctx.distance(None, key)?;
        }
    }
    let mut dist: Vec<Vec<Vec<f64>>> = vec![Vec::new()];
    for l in 1..=last {
        let mut dl = Vec::with_capacity(layers[l].len());
        for (i, key) in layers[l].iter().enumerate() {
            let mut di = Vec::with_capacity(preds[l][i].len());
            for &p in &preds[l][i] {
                di.push(if useful[l][i] {
                    ctx.distance(Some(&layers[l - 1][p]), key)?
                } else {
                    f64::NAN
                });
            }
            dl.push(di);
        }
        dist.push(dl);
    }
    let planned = |key: &Key, distance: f64| PlannedFence {
        side: key.side,
        beta: ctx.betas[key.j],
        distance,
    };
    // Forward: the best way into each useful state, fitting the belt (`check`) or not
    // (for the smallest-width report, once for each rail of the first fence, since which
    // rail starts decides whether any width fits).
    let forward = |check: bool, first_side: Option<Side>| -> Vec<Option<Way>> {
        let start = Layout::start(belt.entry);
        let mut ways: Vec<Option<Way>> = layers[0]
            .iter()
            .enumerate()
            .map(|(i, key)| {
                if !useful[0][i] || first_side.is_some_and(|s| s != key.side) {
                    return None;
                }
                let pf = planned(key, first_dist[i]);
                start
                    .place(0, &pf, belt.width, belt.a, belt.d, check)
                    .ok()
                    .map(|(layout, _)| Way {
                        layout,
                        fences: vec![pf],
                    })
            })
            .collect();
        for l in 1..=last {
            let mut next: Vec<Option<Way>> = vec![None; layers[l].len()];
            for (i, key) in layers[l].iter().enumerate() {
                if !useful[l][i] {
                    continue;
                }
                for (n, &p) in preds[l][i].iter().enumerate() {
                    let Some(w) = &ways[p] else { continue };
                    let pf = planned(key, dist[l][i][n]);
                    let Ok((layout, _)) = w.layout.place(l, &pf, belt.width, belt.a, belt.d, check)
                    else {
                        continue;
                    };
                    if next[i]
                        .as_ref()
                        .is_none_or(|b| layout.next_y < b.layout.next_y)
                    {
                        let mut fences = w.fences.clone();
                        fences.push(pf);
                        next[i] = Some(Way { layout, fences });
                    }
                }
            }
            ways = next;
        }
        ways
    };
    let fit = forward(true, None);
    let best_of = |ways: &[Option<Way>]| {
        goals
            .iter()
            .filter_map(|&g| ways[g].as_ref())
            .min_by(|x, y| x.layout.next_y.total_cmp(&y.layout.next_y))
            .cloned()
    };
    if let Some(w) = best_of(&fit) {
        return Ok((Some(w.fences), Vec::new()));
    }
    let misfits = [Side::Left, Side::Right]
        .into_iter()
        .filter_map(|side| best_of(&forward(false, Some(side))))
        .map(|w| {
            let reason = layout(&w.fences, belt.width, belt.entry, belt.a, belt.d)
                .err()
                .map_or_else(
                    || "the design does not fit the belt".into(),
                    |e| e.to_string(),
                );
            (w.fences, reason)
        })
        .collect();
    Ok((None, misfits))
}
