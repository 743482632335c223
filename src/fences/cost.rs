//! The cost pass of the fence planner ([`super::search`], *Cost*): among the designs of
//! the fewest fences, the shortest belt that fits, each fence tailed, ended early or straight.

use std::collections::HashMap;

use crate::fences::belt::Side;
use crate::fences::layout::{layout, Layout, PlannedFence};
use crate::fences::part::releases_cleanly;
use crate::fences::states::{exit_window, BeltGeometry, Ctx, Key, Move};
use crate::fences::tail::TailShape;
use crate::mechanics::error::MechanicsError;

/// Every move into each state (by layer, by state: `None` until needed) at each of its
/// candidate angles, as `(predecessor, fence)`: what the cost pass lays out, kept by the
/// search across the belts it is asked about.
pub(super) type Options = Vec<Vec<Option<Vec<(usize, PlannedFence)>>>>;

/// A way into a state: the belt laid out so far and the fences, with the layout before
/// the last fence (so that the next move may end it early or make it straight).
#[derive(Clone)]
struct Way {
    layout: Layout,
    before_last: Layout,
    fences: Vec<PlannedFence>,
    keys: Vec<Key>,
}

/// The shortest design that fits among the ways into `goals` (module docs, *Cost*), and
/// when none fits, the shortest ignoring the belt's width for each rail of the first fence.
#[allow(clippy::type_complexity)]
pub(super) fn cheapest(
    ctx: &Ctx<'_>,
    layers: &[Vec<Key>],
    moves: &[Vec<Vec<Move>>],
    goals: &[usize],
    belt: BeltGeometry,
    want_misfits: bool,
    options: &mut Options,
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
                for mv in &moves[l][i] {
                    useful[l - 1][mv.pred] = true;
                }
            }
        }
    }
    // Every useful move at each of its candidate angles, with the fence's distance (after
    // a tailed predecessor) and tail, once for every belt (`options`: they do not depend on
    // the belt).
    if options.len() <= last {
        options.resize_with(last + 1, Vec::new);
    }
    for l in 0..=last {
        options[l].resize_with(layers[l].len(), || None);
        for (i, key) in layers[l].iter().enumerate() {
            if !useful[l][i] || options[l][i].is_some() {
                continue;
            }
            let mut oi = Vec::new();
            for mv in &moves[l][i] {
                let windows = (l > 0).then(|| ctx.windows(&layers[l - 1][mv.pred]));
                for beta in ctx.candidates(mv.class, windows.as_deref(), key.side) {
                    let Some(pf) =
                        ctx.fence(windows.as_deref(), key.side, beta, &key.results, key.end)?
                    else {
                        continue;
                    };
                    oi.push((mv.pred, pf));
                }
            }
            options[l][i] = Some(oi);
        }
    }
    let options = &*options;
    let index: Vec<HashMap<Key, usize>> = layers
        .iter()
        .map(|l| l.iter().cloned().enumerate().map(|(i, k)| (k, i)).collect())
        .collect();
    let margin = ctx.tol.angle + ctx.p.allowance;
    // The early-ended versions of a way's last fence (module docs of `search`, *Cost*):
    // straight (its tail dropped) and its tail cut at [`EARLY_TAIL_ENDS`] angles between the
    // tail's end and the fence's, when the part leaves that end cleanly: the shape and the
    // windows each hands on.
    let early_variants = |w: &Way| -> Vec<(Option<TailShape>, Vec<(f64, f64)>)> {
        let (Some(f), Some(key)) = (w.fences.last(), w.keys.last()) else {
            return Vec::new();
        };
        let Some(tail) = &f.tail else {
            return Vec::new();
        };
        let end = tail.end_angle();
        let mut ends: Vec<(f64, Option<TailShape>)> = vec![(f.beta, None)];
        for k in 1..=EARLY_TAIL_ENDS {
            let gamma = end * (f.beta / end).powf(k as f64 / (EARLY_TAIL_ENDS + 1) as f64);
            if let Some(t) = tail.truncate(gamma) {
                ends.push((gamma, Some(t)));
            }
        }
        ends.into_iter()
            .filter(|(gamma, _)| {
                key.results.iter().all(|&c| {
                    ctx.edge_of[c as usize].is_some_and(|e| {
                        releases_cleanly(ctx.part, e, f.side, gamma + ctx.p.angle_tolerance, margin)
                    })
                })
            })
            .map(|(gamma, t)| {
                let windows = key
                    .results
                    .iter()
                    .map(|&c| {
                        exit_window(
                            f.side,
                            gamma,
                            ctx.results[c as usize],
                            ctx.p.angle_tolerance,
                        )
                    })
                    .collect();
                (t, windows)
            })
            .collect()
    };
    // Forward: the best ways into each useful state (the Pareto set of belt so far and the
    // lane the next fence must catch), fitting the belt (`check`) or not (for the
    // smallest-width report, once for each rail of the first fence, since which rail starts
    // decides whether any width fits).
    let forward = |check: bool,
                   first_side: Option<Side>|
     -> Result<Vec<Vec<Way>>, MechanicsError> {
        let start = Layout::start(belt.entry);
        let mut ways: Vec<Vec<Way>> = vec![Vec::new(); layers[0].len()];
        for (i, key) in layers[0].iter().enumerate() {
            if first_side.is_some_and(|s| s != key.side) {
                continue;
            }
            if !useful[0][i] {
                continue;
            }
            for (_, pf) in options[0][i].iter().flatten() {
                let Ok((layout, _)) = start.place(0, pf, belt.width, &belt.reach, check) else {
                    continue;
                };
                offer(&mut ways[i], Head::of(layout, start, Some(pf)), || Way {
                    layout,
                    before_last: start,
                    fences: vec![pf.clone()],
                    keys: vec![key.clone()],
                });
            }
        }
        for l in 1..=last {
            let mut next: Vec<Vec<Way>> = vec![Vec::new(); layers[l].len()];
            // The early-ended variants of each way of the layer before, once.
            let variants: Vec<Vec<(Way, Vec<(f64, f64)>)>> = ways
                .iter()
                .map(|set| {
                    set.iter()
                        .flat_map(|w| {
                            early_variants(w).into_iter().filter_map(|(tail, windows)| {
                                let mut fences = w.fences.clone();
                                let f = fences.last_mut()?;
                                *f = f.with_tail(tail);
                                let (layout, _) = w
                                    .before_last
                                    .place(l - 1, f, belt.width, &belt.reach, check)
                                    .ok()?;
                                Some((
                                    Way {
                                        layout,
                                        before_last: w.before_last,
                                        fences,
                                        keys: w.keys.clone(),
                                    },
                                    windows,
                                ))
                            })
                        })
                        .collect()
                })
                .collect();
            for (i, opts) in options[l].iter().enumerate() {
                if !useful[l][i] {
                    continue;
                }
                for (pred, pf) in opts.iter().flatten() {
                    let mut consider = |w: &Way, pf: &PlannedFence| {
                        let Ok((layout, _)) = w.layout.place(l, pf, belt.width, &belt.reach, check)
                        else {
                            return;
                        };
                        offer(&mut next[i], Head::of(layout, w.layout, Some(pf)), || {
                            w.then(pf.clone(), layers[l][i].clone(), layout)
                        });
                    };
                    for w in &ways[*pred] {
                        consider(w, pf);
                    }
                }
            }
            // The early-ended variants, at the classes of angles their wider windows allow.
            for (p, set) in variants.iter().enumerate() {
                for (w, windows) in set {
                    for side2 in [Side::Left, Side::Right] {
                        for (class, results) in ctx.classes(windows, side2) {
                            for end in 0..ctx.ends.len() as u8 {
                                let key = Key {
                                    side: side2,
                                    results: results.clone(),
                                    end,
                                };
                                let Some(&i) = index[l].get(&key) else {
                                    continue;
                                };
                                if !useful[l][i] || !moves[l][i].iter().any(|m| m.pred == p) {
                                    continue;
                                }
                                for beta in ctx.candidates(class, Some(windows), side2) {
                                    let Some(pf) =
                                        ctx.fence(Some(windows), side2, beta, &key.results, end)?
                                    else {
                                        continue;
                                    };
                                    let Ok((layout, _)) =
                                        w.layout.place(l, &pf, belt.width, &belt.reach, check)
                                    else {
                                        continue;
                                    };
                                    offer(
                                        &mut next[i],
                                        Head::of(layout, w.layout, Some(&pf)),
                                        || w.then(pf, key.clone(), layout),
                                    );
                                }
                            }
                        }
                    }
                }
            }
            ways = next;
        }
        Ok(ways)
    };
    let fit = forward(true, None)?;
    let best_of = |ways: &[Vec<Way>]| {
        goals
            .iter()
            .flat_map(|&g| ways[g].iter())
            .min_by(|x, y| x.layout.next_y.total_cmp(&y.layout.next_y))
            .cloned()
    };
    if let Some(w) = best_of(&fit) {
        return Ok((Some(w.fences), Vec::new()));
    }
    let mut misfits = Vec::new();
    if !want_misfits {
        return Ok((None, misfits));
    }
    for side in [Side::Left, Side::Right] {
        let Some(w) = best_of(&forward(false, Some(side))?) else {
            continue;
        };
        let reason = layout(&w.fences, belt.width, belt.entry, &belt.reach)
            .err()
            .map_or_else(
                || "the design does not fit the belt".into(),
                |e| e.to_string(),
            );
        misfits.push((w.fences, reason));
    }
    Ok((None, misfits))
}

impl Way {
    /// This way followed by fence `pf` into state `key`, laid out as `layout`.
    fn then(&self, pf: PlannedFence, key: Key, layout: Layout) -> Way {
        let mut fences = self.fences.clone();
        fences.push(pf);
        let mut keys = self.keys.clone();
        keys.push(key);
        Way {
            layout,
            before_last: self.layout,
            fences,
            keys,
        }
    }
}

/// What decides whether one way is as good as another ([`offer`]): its layout, the layout
/// before its last fence, and that fence's rail, angle and whether it is straight.
#[derive(Clone, Copy)]
struct Head {
    layout: Layout,
    before_last: Layout,
    last: Option<(Side, u64, bool)>,
}

impl Head {
    /// The head of a way whose last fence is `last`.
    fn of(layout: Layout, before_last: Layout, last: Option<&PlannedFence>) -> Self {
        Self {
            layout,
            before_last,
            last: last.map(|f| (f.side, f.beta.to_bits(), f.tail.is_none())),
        }
    }
}

impl Way {
    fn head(&self) -> Head {
        Head::of(self.layout, self.before_last, self.fences.last())
    }
}

/// Adds the way `make` builds (whose head is `h`) to a state's set of ways unless one there
/// is at least as good in belt so far and in the lane it hands on (`x` range the next fence
/// must catch), and before its last fence when that fence may still end early, dropping
/// those it beats; at most [`WAYS_PER_STATE`] kept, taken in turn as the shortest, the
/// lowest lane and the highest. The way is built only when it is kept.
fn offer(set: &mut Vec<Way>, h: Head, make: impl FnOnce() -> Way) {
    let le = |a: &Layout, b: &Layout| a.next_y <= b.next_y && a.xh <= b.xh && a.xl >= b.xl;
    // `a` is as good as `b` for every way on: its layout, and the layout before its last
    // fence with the same last fence (which the next move may end early).
    let dominates = |a: &Head, b: &Head| {
        le(&a.layout, &b.layout)
            && (le(&a.before_last, &b.before_last)
                && a.last.map(|(s, b, _)| (s, b)) == b.last.map(|(s, b, _)| (s, b))
                || b.last.is_none_or(|(_, _, straight)| straight))
    };
    if set.iter().any(|b| dominates(&b.head(), &h)) {
        return;
    }
    set.retain(|b| !dominates(&h, &b.head()));
    set.push(make());
    if set.len() > WAYS_PER_STATE {
        // Keep the shortest, the one that hands on the lowest lane (best for a next fence
        // on the left rail) and the highest (the right rail), in turn.
        let mut keep: Vec<Way> = Vec::with_capacity(WAYS_PER_STATE);
        let mut rest = std::mem::take(set);
        let keys: [fn(&Layout) -> f64; 3] = [|l| l.next_y, |l| l.xh, |l| -l.xl];
        let mut k = 0;
        while keep.len() < WAYS_PER_STATE && !rest.is_empty() {
            let key = keys[k % 3];
            let i = (0..rest.len())
                .min_by(|&i, &j| key(&rest[i].layout).total_cmp(&key(&rest[j].layout)))
                .expect("not empty");
            keep.push(rest.swap_remove(i));
            k += 1;
        }
        *set = keep;
    }
}

/// How many angles between a tail's end and its fence's angle the cost pass tries as an
/// early end of a fence before the last (geometric steps; the fence's angle itself is the
/// straight variant).
const EARLY_TAIL_ENDS: usize = 3;

/// How many ways into each state the layout keeps (module docs, *Cost*).
const WAYS_PER_STATE: usize = 12;
