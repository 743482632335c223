//! The fence planner: a breadth-first search over what a belt can know about the part after
//! each fence, with every fence's angle chosen among the classes its critical angles bound.
//!
//! # States
//!
//! Every fence of the search ends in a curved tail ([`super::tail`]), so the part leaves it
//! from the tail's end, its edge at `γ_end` to the belt's motion, turning by less than
//! `γ_end` towards the belt's direction: after a fence on rail `s` that left the part on
//! result `r` (an outward normal, part frame) the orientation lies in
//!
//! ```text
//! left rail:   [3π − γ_end − r − ε,  3π − r]
//! right rail:  [2π − r,               2π + γ_end − r + ε]
//! ```
//!
//! (`ε` the angle tolerance: the fence, tail included, may be set `ε` off). The window does
//! not depend on the fence's angle, so a state is `(s, R)`, `R` the set of results modulo
//! the push function's period. The first fence meets every orientation: its state holds
//! every result. A state with one result is a goal.
//!
//! # Moves: critical angles
//!
//! The next fence, on either rail `s'`, at angle `β'`, meets window `w` at
//! `ψ = φ'(β') + π − θ`, `φ'` its equivalent push angle, linear in `β'` (slope `−1` on the
//! left rail, `+1` on the right). The move is allowed when every window of `R` lies inside
//! one step of the push function with more than `ε + λ` to spare at both ends (`λ` the part
//! tolerances' angle allowance). Which step each window lands in, and whether it clears the
//! margin, changes only where an end of a window, widened by the margin, crosses a
//! breakpoint: the *critical angles* `β'` of the pair. Between consecutive critical angles
//! (and the range's ends) the outcome is constant, so one evaluation per class decides it:
//! the set of next states is exact, not sampled, and the breadth-first search finds the
//! fewest fences of the tailed model, or proves that no sequence within
//! [`SearchParams::max_fences`] exists (every reachable state expanded). A move also needs a
//! tail for its results on its rail ([`super::tail::design_tail`]) and a clean release at the
//! tail's end ([`super::releases_cleanly`] at `γ_end + ε`).
//!
//! # Cost
//!
//! Among the designs of the fewest fences, the planner keeps the shortest belt: a forward
//! pass over the moves that lead to a goal lays each fence out ([`super::Layout`]) at
//! angles of each class at most 2.5° apart (inset from its critical ends, or a range end
//! that bounds it), with its guaranteed distance (the worst exact bound over the windows that enter it)
//! and its tail, and keeps, for each state, the way into it with the least belt so far.
//! Each move also tries the way before it with its last fence straight (no tail), when the
//! part leaves that fence's tip cleanly and the wider window it hands on (as wide as the
//! fence's angle) still reaches the same results with the margin: each fence but the last
//! is tailed or straight, whichever gives the shorter belt. The layout of a fence depends
//! on where the previous one released the part, so this is the shortest belt among the
//! designs shortest into every state, not an exhaustive minimum.

use std::collections::HashMap;
use std::f64::consts::PI;

use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::fences::layout::PlannedFence;
use crate::fences::part::{edge_of_normal, release_limit, releases_cleanly};
use crate::fences::tail::{design_tail, TailShape, TailSpec, TAIL_PIECES};
use crate::geometry::polygon::Part;
use crate::mechanics::align::guaranteed_advance;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::{StepFunction, StepOutcome};
use crate::tol::Tolerances;
use crate::tol::{
    FENCE_CANDIDATE_SPACING_DEG, FENCE_CELL_INSET_DEG, FENCE_CRITICAL_DEDUP,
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
    /// the reason (the shortest for each rail of the first fence).
    pub misfits: Vec<(Vec<PlannedFence>, String)>,
    /// The fewest fences that orient the part, fitting or not.
    pub fewest: Option<usize>,
    /// Why no sequence orients the part, when none does.
    pub reason: Option<String>,
    /// States expanded in all.
    pub states: usize,
    /// Classes of fence angles evaluated in all.
    pub classes: usize,
    /// The tail's end catches the part on some edge on both rails.
    pub caught: bool,
    /// The fewest resting edges any sequence leaves the part on, with their outward
    /// normals (part frame, radians, one per class modulo the period) and the number of
    /// fences that reaches them.
    pub closest: Option<(Vec<f64>, usize)>,
}

/// A state: the rail of the last fence and its set of canonical results (sorted).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) struct Key {
    pub(super) side: Side,
    pub(super) results: Vec<u32>,
}

/// A class of fence angles between critical angles, on a rail, with its outcome.
#[derive(Debug, Clone, Copy)]
pub(super) struct Class {
    lo: f64,
    hi: f64,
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
    /// Whether the part leaves each rail's tail end cleanly from each result.
    pub(super) clean: [Vec<bool>; 2],
    pub(super) tails: std::cell::RefCell<TailCache>,
}

fn side_index(s: Side) -> usize {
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
    fn new(part: &'a Part, f: &'a StepFunction, tol: &Tolerances, p: SearchParams) -> Self {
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
        let clean_for = |side: Side| -> Vec<bool> {
            edge_of
                .iter()
                .map(|e| {
                    e.is_some_and(|e| {
                        releases_cleanly(part, e, side, p.tail_end + p.angle_tolerance, margin)
                    })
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
            clean,
            tails: std::cell::RefCell::new(HashMap::new()),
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
    fn buildable(&self, side: Side, results: &[u32]) -> bool {
        results
            .iter()
            .all(|&c| self.clean[side_index(side)][c as usize])
            && self.master_tail(side, results).is_some()
    }

    /// The tail of a fence on `side` at `beta` holding `results`.
    pub(super) fn tail(&self, side: Side, beta: f64, results: &[u32]) -> Option<TailShape> {
        self.master_tail(side, results)?.cut(beta)
    }

    /// The windows a state hands to the next fence.
    pub(super) fn windows(&self, key: &Key) -> Vec<(f64, f64)> {
        key.results
            .iter()
            .map(|&c| {
                exit_window(
                    key.side,
                    self.p.tail_end,
                    self.results[c as usize],
                    self.p.angle_tolerance,
                )
            })
            .collect()
    }

    /// The next state's results for the fence `(side2, beta2)` after `windows`, `None`
    /// when a window meets a breakpoint within the margin.
    pub(super) fn outcome(&self, windows: &[(f64, f64)], side2: Side, beta2: f64) -> Option<Vec<u32>> {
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
    pub(super) fn candidates(&self, c: Class, windows: Option<&[(f64, f64)]>, side: Side) -> Vec<f64> {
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
        let alpha = side.alpha(beta);
        let phi = Self::phi(side, beta);
        let mut worst: f64 = 0.0;
        let mut bound = |psi: f64| -> Result<(), MechanicsError> {
            let b = guaranteed_advance(self.part, angle::normalize(psi), alpha, &self.tol)?;
            worst = worst.max(b.exact);
            Ok(())
        };
        match windows {
            None => {
                let sm = self.p.start_margin;
                for s in &self.f.steps {
                    bound(s.from + sm)?;
                    bound(s.to - sm)?;
                }
            }
            Some(ws) => {
                for &w in ws {
                    let (_, (lo, hi)) = meet(self.f, phi, w, self.tol.angle);
                    bound(lo)?;
                    bound(hi)?;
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
    let whole = Class {
        lo: p.min_angle,
        hi: p.max_angle,
    };
    let mut layers: Vec<Vec<Key>> = Vec::new();
    let mut moves: Vec<Vec<Vec<Move>>> = Vec::new();
    let mut first = Vec::new();
    for side in [Side::Left, Side::Right] {
        if ctx.buildable(side, &all) {
            first.push(Key {
                side,
                results: all.clone(),
            });
        }
    }
    if first.is_empty() {
        found.reason = Some(first_fence_refusal(&ctx, &all));
        found.caught = [Side::Left, Side::Right]
            .iter()
            .all(|&s| all.iter().any(|&c| !ctx.clean[side_index(s)][c as usize]));
        return Ok(found);
    }
    moves.push(vec![
        vec![Move {
            pred: usize::MAX,
            class: whole,
        }];
        first.len()
    ]);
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
            match crate::fences::cost::cheapest(&ctx, &layers, &moves, &goals, belt)? {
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
        let mut next_moves: Vec<Vec<Move>> = Vec::new();
        for (i, key) in layers[l].iter().enumerate() {
            if key.results.len() == 1 {
                continue;
            }
            let windows = ctx.windows(key);
            for side2 in [Side::Left, Side::Right] {
                for (class, results) in ctx.classes(&windows, side2) {
                    found.classes += 1;
                    if !ctx.buildable(side2, &results) {
                        continue;
                    }
                    let k2 = Key {
                        side: side2,
                        results,
                    };
                    let mv = Move { pred: i, class };
                    match index.get(&k2) {
                        Some(&n) => next_moves[n].push(mv),
                        None => {
                            index.insert(k2.clone(), next.len());
                            next.push(k2);
                            next_moves.push(vec![mv]);
                        }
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
                    "after {} fence(s) no next fence on either rail within the angle range holds \
                     every exit window inside one capture interval with {:.2}° to spare and a \
                     tail for its edges",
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
        moves.push(next_moves);
    }
}

/// Why no first fence can be built: the tail's end catches the part, or no tail holds an
/// edge.
fn first_fence_refusal(ctx: &Ctx<'_>, all: &[u32]) -> String {
    let p = &ctx.p;
    let margin = ctx.tol.angle + p.allowance + p.angle_tolerance;
    let mut why = Vec::new();
    for side in [Side::Left, Side::Right] {
        let caught: Vec<f64> = all
            .iter()
            .filter(|&&c| !ctx.clean[side_index(side)][c as usize])
            .map(|&c| ctx.results[c as usize])
            .collect();
        if let Some(&r) = caught.first() {
            let limit = ctx.edge_of[ctx.results.iter().position(|&x| x == r).expect("a result")]
                .map(|e| release_limit(ctx.part, e, side))
                .unwrap_or(0.0);
            why.push(format!(
                "on the {} rail the tail's end ({:.2}° with the angle tolerance) would catch the \
                 part on the edge after the one with normal {:.3}° (its corner is {:.3}° from \
                 straight, and needs more than {:.3}° with the part tolerances)",
                side.name(),
                (p.tail_end + p.angle_tolerance).to_degrees(),
                r.to_degrees(),
                limit.to_degrees(),
                (p.tail_end + margin).to_degrees()
            ));
            continue;
        }
        let edges: Option<Vec<usize>> = all.iter().map(|&c| ctx.edge_of[c as usize]).collect();
        let reason = match edges {
            None => "a resting normal has no hull edge".to_string(),
            Some(edges) => {
                let spec = TailSpec {
                    beta: p.max_angle,
                    end: p.tail_end,
                    angle_tolerance: p.angle_tolerance,
                    part_tolerances: p.part_tolerances,
                    pieces: TAIL_PIECES,
                };
                match design_tail(ctx.part, &edges, side, &spec, &ctx.tol) {
                    Ok(_) => "no tail".to_string(),
                    Err(e) => e.to_string(),
                }
            }
        };
        why.push(format!("on the {} rail {reason}", side.name()));
    }
    format!("no first fence can be built: {}", why.join("; "))
}

