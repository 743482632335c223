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
//! not depend on the fence's angle, so a state is `(s, R, e)`, `R` the set of results modulo
//! the push function's period and `e` where the tail ends: `γ_end`, or for a fence before
//! the last one of the early ends of the ladder 3°, 8°, 15°, 25°, 35°, 50° (`states.rs`) below the
//! fence's angle (the tail's first part, handing on a window that wide). The first fence
//! meets every orientation: its state holds every result. A state with one result and a
//! tail to `γ_end` is a goal.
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
//! Among the designs of the fewest fences that fit the belt, the planner keeps the shortest
//! belt. When a goal is reached but no design of that many fences fits, the search goes on
//! to sequences of up to [`FIT_EXTRA_FENCES`] more fences (through states already reached
//! too: more fences of smaller turns need shorter fences, and a narrower belt). For each
//! number of fences, a forward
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

use crate::fences::belt::Side;
use crate::fences::layout::PlannedFence;
use crate::fences::options::FIT_EXTRA_FENCES;
use crate::fences::part::release_limit;
use crate::fences::states::{side_index, Class, Ctx, Key, Move};
use crate::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
use crate::geometry::polygon::Part;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::StepFunction;
use crate::tol::Tolerances;

pub use crate::fences::states::{exit_window, meet, BeltGeometry, SearchParams};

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

/// Searches fence sequences for `part` (module docs) on one belt.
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
    Search::new(part, f, tol, p).at(belt, true)
}

/// The search's states, layer by layer, kept across belts: which sequences orient the part
/// does not depend on the belt, only their layout does, so the smallest width's bisection
/// explores once and lays out at every width it tries ([`Search::at`]).
pub struct Search<'a> {
    ctx: Ctx<'a>,
    layers: Vec<Vec<Key>>,
    moves: Vec<Vec<Vec<Move>>>,
    seen: std::collections::HashSet<Key>,
    /// What exploring found: counts, the reason it ended, the closest, the fewest.
    explored: Found,
    /// The cost pass's moves at their candidate angles, computed once for every belt.
    options: crate::fences::cost::Options,
    /// No layer comes after the last one.
    ended: bool,
}

impl<'a> Search<'a> {
    /// The search's first layer: a first fence on each rail that can be built.
    pub fn new(part: &'a Part, f: &'a StepFunction, tol: &Tolerances, p: SearchParams) -> Self {
        let ctx = Ctx::new(part, f, tol, p);
        let all: Vec<u32> = (0..ctx.results.len() as u32).collect();
        let whole = Class {
            lo: p.min_angle,
            hi: p.max_angle,
        };
        let mut first = Vec::new();
        for side in [Side::Left, Side::Right] {
            for end in 0..ctx.ends.len() as u8 {
                if ctx.buildable(side, &all, end) && ctx.admits(whole, end) {
                    first.push(Key {
                        side,
                        results: all.clone(),
                        end,
                    });
                }
            }
        }
        let mut search = Search {
            layers: Vec::new(),
            moves: Vec::new(),
            seen: first.iter().cloned().collect(),
            explored: Found::default(),
            options: Vec::new(),
            ended: false,
            ctx,
        };
        if first.is_empty() {
            search.explored.reason = Some(first_fence_refusal(&search.ctx, &all));
            search.explored.caught = [Side::Left, Side::Right].iter().all(|&s| {
                all.iter()
                    .any(|&c| !search.ctx.clean[side_index(s)][0][c as usize])
            });
            search.ended = true;
            return search;
        }
        search.moves.push(vec![
            vec![Move {
                pred: usize::MAX,
                class: whole,
            }];
            first.len()
        ]);
        search.push_layer(first);
        search
    }

    /// Adds a layer, with its counts, the closest it comes and whether it has a goal.
    fn push_layer(&mut self, layer: Vec<Key>) {
        let ctx = &self.ctx;
        let found = &mut self.explored;
        found.states += layer.len();
        if let Some(k) = layer.iter().min_by_key(|k| k.results.len()) {
            if found
                .closest
                .as_ref()
                .is_none_or(|(r, _)| k.results.len() < r.len())
            {
                let normals = k.results.iter().map(|&c| ctx.results[c as usize]).collect();
                found.closest = Some((normals, self.layers.len() + 1));
            }
        }
        if found.fewest.is_none() && layer.iter().any(Key::is_goal) {
            found.fewest = Some(self.layers.len() + 1);
        }
        self.layers.push(layer);
    }

    /// Expands the last layer into the next one; `false` (with the reason when no goal was
    /// reached) when the search ends there.
    fn grow(&mut self) -> bool {
        if self.ended {
            return false;
        }
        let p = self.ctx.p;
        let found = &mut self.explored;
        let l = self.layers.len() - 1;
        if self.layers.len() >= p.max_fences
            || found
                .fewest
                .is_some_and(|k| self.layers.len() >= k + FIT_EXTRA_FENCES)
        {
            if found.fewest.is_none() {
                found.reason = Some(format!(
                    "no sequence of up to {} fences orients the part",
                    p.max_fences
                ));
            }
            self.ended = true;
            return false;
        }
        let ctx = &self.ctx;
        let mut index: HashMap<Key, usize> = HashMap::new();
        let mut next: Vec<Key> = Vec::new();
        let mut next_moves: Vec<Vec<Move>> = Vec::new();
        for (i, key) in self.layers[l].iter().enumerate() {
            if key.is_goal() {
                continue;
            }
            let windows = ctx.windows(key);
            for side2 in [Side::Left, Side::Right] {
                for (class, results) in ctx.classes(&windows, side2) {
                    found.classes += 1;
                    for end in 0..ctx.ends.len() as u8 {
                        if !ctx.buildable(side2, &results, end) || !ctx.admits(class, end) {
                            continue;
                        }
                        let k2 = Key {
                            side: side2,
                            results: results.clone(),
                            end,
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
            }
            if next.len() > p.max_states {
                found.reason = Some(format!(
                    "the search stopped at {} states after {} fences",
                    next.len(),
                    l + 1
                ));
                self.ended = true;
                return false;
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
            self.ended = true;
            return false;
        }
        // States reached before lead to states reached before: when the layer brings no
        // new state, no longer sequence reaches a goal. Once a goal is reached but no design
        // of that many fences fits, longer sequences through the same states may (shorter
        // fences, each turning the part less), so the search goes on regardless.
        let new = next.iter().filter(|k| !self.seen.contains(*k)).count();
        if new == 0 && found.fewest.is_none() {
            found.reason = Some(format!(
                "fences after the first {} reach only states already reached, none of them \
                 one orientation, so no longer sequence helps",
                l + 1
            ));
            self.ended = true;
            return false;
        }
        self.seen.extend(next.iter().cloned());
        self.moves.push(next_moves);
        self.push_layer(next);
        true
    }

    /// What exploring finds without laying anything out: grows layers until one holds a
    /// goal or the search ends (the fewest fences that orient the part, or why none do,
    /// whatever the belt's width). [`Found::best`] and [`Found::misfits`] stay empty.
    pub fn explore(&mut self) -> Found {
        while self.explored.fewest.is_none() && self.grow() {}
        self.explored.clone()
    }

    /// The shortest design of the fewest fences that fits `belt` (module docs, *Cost*),
    /// exploring further layers as needed; with `misfits`, the designs that orient the part
    /// but do not fit, for the report.
    ///
    /// # Errors
    ///
    /// [`MechanicsError`] when the exact bound fails.
    pub fn at(&mut self, belt: BeltGeometry, misfits: bool) -> Result<Found, MechanicsError> {
        let (mut best, mut misfits_found) = (None, Vec::new());
        let mut l = 0;
        while l < self.layers.len() || self.grow() {
            let goals: Vec<usize> = (0..self.layers[l].len())
                .filter(|&i| self.layers[l][i].is_goal())
                .collect();
            if !goals.is_empty() {
                let layers = &self.layers[..=l];
                let moves = &self.moves[..=l];
                match crate::fences::cost::cheapest(
                    &self.ctx,
                    layers,
                    moves,
                    &goals,
                    belt,
                    misfits,
                    &mut self.options,
                )? {
                    (Some(b), _) => {
                        best = Some(b);
                        break;
                    }
                    (None, m) => misfits_found.extend(m),
                }
            }
            l += 1;
        }
        // What exploring found, with what this belt's layout found.
        Ok(Found {
            best,
            misfits: misfits_found,
            ..self.explored.clone()
        })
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
            .filter(|&&c| !ctx.clean[side_index(side)][0][c as usize])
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::kind::PlanKind;
    use crate::fences::layout::Reach;
    use crate::fences::options::DesignOptions;

    fn t_part() -> Part {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/parts/t-part.ron");
        crate::io::load_part_with(path, &Tolerances::default()).expect("t-part")
    }

    fn params(part: &Part, lo_deg: f64, hi_deg: f64) -> SearchParams {
        let opts = DesignOptions::default();
        let pt = opts.part_tolerances_for(part);
        let allowance = PlanKind::Push.angle_allowance(part, &pt);
        let range = (lo_deg.to_radians(), hi_deg.to_radians());
        SearchParams::of(part, &opts, range, allowance, 0.0)
    }

    /// Exploring alone finds what the whole search finds of whether a sequence exists: the
    /// same fewest fences, or none with the same reason, and lays nothing out.
    #[test]
    fn exploring_finds_the_fewest_fences_the_search_finds() {
        let part = t_part();
        let tol = Tolerances::default();
        let f = crate::mechanics::push::push_function(&part, &tol);
        let opts = DesignOptions::default();
        let pt = opts.part_tolerances_for(&part);
        let d = crate::fences::part::diameter(&part);
        for (lo, hi, fewest) in [(5.0, 60.0, None), (2.0, 80.0, Some(4))] {
            let p = params(&part, lo, hi);
            let explored = Search::new(&part, &f, &tol, p).explore();
            let belt = BeltGeometry {
                width: 12.0 * d,
                entry: (d, 6.0 * d),
                reach: Reach::of(&part, &pt, opts.angle_tolerance),
            };
            let searched = search(&part, &f, &tol, p, belt).expect("search");
            assert_eq!(explored.fewest, fewest, "{lo}..{hi}");
            assert_eq!(explored.fewest, searched.fewest, "{lo}..{hi}");
            assert_eq!(explored.reason, searched.reason, "{lo}..{hi}");
            assert!(explored.best.is_none() && explored.misfits.is_empty());
        }
    }
}
