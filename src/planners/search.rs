//! Graph search over orientation states with petgraph.
//!
//! Nodes are states (sorted step indices; the empty list stands for the whole circle
//! before the first action), edges are action classes, weighted by
//! `Cost`` { steps: 1, distance }`. The graph is generated breadth-first from the
//! whole circle; between two states only the cheapest class is kept (ties: the larger
//! margin, then the first in angle order). [`petgraph::algo::astar()`] then finds the path
//! of least cost in lexicographic order: fewest actions, then least total guaranteed
//! distance.
//!
//! With [`super::options::PlanOptions::interval_pruning`], a state is generated only when its depth
//! plus the exact remaining length from Goldberg's widths does not exceed the bound (the
//! optimal length, one more when a final normal is asked for and the bound fails), and the
//! remaining length is the A* estimate. The bound is exact, so every generated state lies
//! on a shortest plan and the graph is layered by depth; when a layer holds more than
//! [`super::options::PlanOptions::beam_width`] states, only the cheapest (least distance so far)
//! are expanded. The plan is then still shortest, and least-distance among the expanded
//! states (exactly least-distance when no layer was cut). Without pruning, generation stops after the first
//! layer holding a goal, and the estimate is zero.
//!
//! Distances are computed per layer, after its images: every move into a goal, into an
//! older state, or into a new state that may be among the beam's cheapest is costed
//! exactly (the cheapest class per pair of states, ties to the larger margin, as one class
//! after the other would give it). A new state whose every incoming move has a lower bound
//! (the distance of one orientation, nearest a breakpoint) above the beam's last exact cost
//! cannot be kept; it stays in the graph as a dead end without moves: it is never expanded,
//! so no plan passes through it.

use rustc_hash::FxHashMap;
use std::ops::Add;

use petgraph::graph::{DiGraph, NodeIndex};

use super::goldberg::{remaining, widths, Interval};
use super::{
    classes::Scratch, costs::StepCosts, options::PlanOptions, table::Move, table::StepTable,
};
use crate::action::model::Action;
use crate::plan::error::PlanError;

/// Lexicographic cost of a path: fewest actions first, then fewest steps without a finite
/// guaranteed distance, then least total finite distance.
#[derive(Debug, Clone, Copy, Default, PartialEq, PartialOrd)]
pub(crate) struct Cost {
    /// Number of actions.
    pub steps: u32,
    /// Number of actions whose guaranteed distance is unbounded (+∞).
    pub unbounded: u32,
    /// Total of the finite guaranteed distances.
    pub distance: f64,
}

impl Cost {
    /// The cost of `steps` actions with total guaranteed distance `d` (+∞ counts as one
    /// unbounded action).
    fn of(steps: u32, d: f64) -> Cost {
        if d.is_finite() {
            Cost {
                steps,
                unbounded: 0,
                distance: d,
            }
        } else {
            Cost {
                steps,
                unbounded: 1,
                distance: 0.0,
            }
        }
    }

    /// Orders costs, NaN-free by construction.
    fn cmp_total(&self, o: &Cost) -> std::cmp::Ordering {
        (self.steps, self.unbounded)
            .cmp(&(o.steps, o.unbounded))
            .then(self.distance.total_cmp(&o.distance))
    }
}

impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost {
            steps: self.steps + o.steps,
            unbounded: self.unbounded + o.unbounded,
            distance: self.distance + o.distance,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    mv: Move,
}

/// The classes from one state to one image, and the move chosen among them.
struct Group {
    u: NodeIndex,
    v: NodeIndex,
    /// `(δ, margin, offset of the orientations' steps in the layer's arena)` of each
    /// class, in sweep order.
    classes: Vec<(f64, f64, usize)>,
    /// The cheapest class (ties: the larger margin, then the first), once costed.
    chosen: Option<Move>,
}

/// Runs the search; returns the moves and the index of the final normal.
pub(crate) fn search(
    t: &StepTable,
    costs: &StepCosts,
    opts: &PlanOptions,
    target: Option<usize>,
) -> Result<(Vec<Move>, usize), PlanError> {
    if opts.interval_pruning {
        let ws = widths(t)?;
        let base = ws.len();
        for bound in [base, base + 1] {
            if let Some(found) = run(t, costs, opts, target, Some((&ws, bound)))? {
                return Ok(found);
            }
            if target.is_none() {
                break;
            }
        }
        Err(PlanError::Unorientable {
            reason: format!(
                "no plan of at most {} actions reaches the requested normal",
                base + 1
            ),
        })
    } else {
        run(t, costs, opts, target, None)?.ok_or_else(|| PlanError::Unorientable {
            reason: "the search exhausted every state without orienting the part".into(),
        })
    }
}

/// The graph being generated, with what the layers need of every node.
struct Search<'a> {
    t: &'a StepTable,
    costs: &'a StepCosts<'a>,
    opts: &'a PlanOptions,
    target: Option<usize>,
    prune: Option<(&'a [Interval], usize)>,
    /// The bound on the plan's length (`usize::MAX` without pruning).
    bound: usize,
    g: DiGraph<Vec<usize>, Edge>,
    /// States by their bitset of steps.
    ids: FxHashMap<Vec<u64>, NodeIndex>,
    /// The remaining length of each node (the A* estimate).
    heur: Vec<usize>,
    /// Best cost so far of each node (the graph is layered under exact pruning).
    best: Vec<Cost>,
    /// Whether a goal state has been generated.
    goal_seen: bool,
    scratch: Scratch,
}

/// The moves generated from one layer, before their distances.
struct Layer {
    /// Nodes from this index on are new in this layer.
    first: usize,
    /// The new states, in generation order.
    next: Vec<NodeIndex>,
    /// The classes from each frontier state to each image, in sweep order; their distances
    /// are computed afterwards, and only where they can matter.
    groups: Vec<Group>,
    /// The classes' orientation steps, one after the other (a class of a state with `n`
    /// orientations holds `n` entries from its offset).
    arena: Vec<usize>,
}

fn run(
    t: &StepTable,
    costs: &StepCosts,
    opts: &PlanOptions,
    target: Option<usize>,
    prune: Option<(&[Interval], usize)>,
) -> Result<Option<(Vec<Move>, usize)>, PlanError> {
    let Some((mut search, n1)) = Search::start(t, costs, opts, target, prune)? else {
        return Ok(None);
    };
    let mut frontier = vec![n1];
    let mut depth = 1usize;
    while !frontier.is_empty() && depth < search.bound && !(prune.is_none() && search.goal_seen) {
        let mut layer = search.generate(&frontier, depth)?;
        search.cost_layer(&mut layer, depth)?;
        frontier = search.keep(layer);
        depth += 1;
    }
    Ok(search.path())
}

impl<'a> Search<'a> {
    fn is_goal(&self, s: &[usize]) -> bool {
        s.len() == 1 && self.target.is_none_or(|g| s[0] == g)
    }

    /// The remaining length of a state given as a bitset.
    fn h_bits(&self, bits: &[u64]) -> usize {
        match self.prune {
            Some((ws, _)) => {
                let n = bits.iter().map(|w| w.count_ones() as usize).sum();
                remaining(ws, self.t.min_margin, n, self.t.extent_of_bits(bits))
            }
            None => 0,
        }
    }

    /// The graph of the first action (the whole circle onto every stable normal), and the
    /// node it reaches; `None` when the bound excludes every plan.
    fn start(
        t: &'a StepTable,
        costs: &'a StepCosts<'a>,
        opts: &'a PlanOptions,
        target: Option<usize>,
        prune: Option<(&'a [Interval], usize)>,
    ) -> Result<Option<(Self, NodeIndex)>, PlanError> {
        let mut search = Search {
            t,
            costs,
            opts,
            target,
            prune,
            bound: prune.map_or(usize::MAX, |(_, b)| b),
            g: DiGraph::new(),
            ids: FxHashMap::default(),
            heur: Vec::new(),
            best: Vec::new(),
            goal_seen: false,
            scratch: Scratch::default(),
        };
        let start = search.g.add_node(Vec::new());
        let all: Vec<usize> = (0..t.per_period).collect();
        let mut all_bits = vec![0u64; t.per_period.div_ceil(64)];
        for &i in &all {
            all_bits[i / 64] |= 1 << (i % 64);
        }
        let h_all = search.h_bits(&all_bits);
        search.heur.push(h_all + 1);
        search.best.push(Cost::default());
        search.goal_seen = search.is_goal(&all);
        let n1 = search.g.add_node(all);
        search.heur.push(h_all);
        search.ids.insert(all_bits, n1);
        let first = t.first_cost(&StepTable::FIRST, costs, opts.start_margin)?;
        search.best.push(Cost::of(0, first));
        search.g.add_edge(
            start,
            n1,
            Edge {
                mv: Move {
                    delta: 0.0,
                    margin: None,
                    cost: first,
                },
            },
        );
        if 1 + search.heur[n1.index()] > search.bound {
            return Ok(None);
        }
        Ok(Some((search, n1)))
    }

    /// The classes from every state of `frontier` (at `depth`) and the states they reach,
    /// new ones added to the graph, without distances.
    fn generate(&mut self, frontier: &[NodeIndex], depth: usize) -> Result<Layer, PlanError> {
        let t = self.t;
        let bound = self.bound;
        let mut layer = Layer {
            first: self.g.node_count(),
            next: Vec::new(),
            groups: Vec::new(),
            arena: Vec::new(),
        };
        let mut group_of: FxHashMap<(NodeIndex, NodeIndex), usize> = FxHashMap::default();
        let mut scratch = std::mem::take(&mut self.scratch);
        for &u in frontier {
            let s = self.g[u].clone();
            if self.is_goal(&s) {
                continue;
            }
            // The image and its bound first (one sweep; consecutive classes often share an
            // image), pruned by the remaining-length bound before the guaranteed distance
            // (the expensive part) is computed.
            // An image passes the bound when it needs at most `budget` more actions, which
            // (Goldberg's widths increase) is an extent below one width: `limit`, or no
            // test at all when the budget covers every remaining length.
            let budget = bound - depth - 1;
            let limit = match self.prune {
                Some((ws, _)) if budget < ws.len() => Some(match budget {
                    0 => f64::NEG_INFINITY,
                    b => ws[b - 1].width - 2.0 * t.min_margin,
                }),
                _ => None,
            };
            // (passes the bound, the state if known, its remaining length) of the last image.
            let mut seen: (bool, Option<NodeIndex>, usize) = (false, None, 0);
            t.sweep_classes(&s, limit, &mut scratch, |c| {
                if c.changed {
                    // A known state's estimate is this same bound, so the bound is checked
                    // first (by the sweep) and only an image that passes is looked up.
                    let pass = c.fits;
                    let (known, hv) = if pass {
                        let known = self.ids.get(c.image).copied();
                        let hv =
                            known.map_or_else(|| self.h_bits(c.image), |v| self.heur[v.index()]);
                        debug_assert!(depth + 1 + hv <= bound, "{depth} + 1 + {hv} > {bound}");
                        (known, hv)
                    } else {
                        (None, 0)
                    };
                    seen = (pass, known, hv);
                }
                let (pass, known, hv) = seen;
                if !pass || known == Some(u) {
                    return Ok(());
                }
                let v = match known {
                    Some(v) => v,
                    None => {
                        let v = self.add_state(c.image, hv)?;
                        layer.next.push(v);
                        seen = (true, Some(v), hv);
                        v
                    }
                };
                let gi = *group_of.entry((u, v)).or_insert_with(|| {
                    layer.groups.push(Group {
                        u,
                        v,
                        classes: Vec::with_capacity(2),
                        chosen: None,
                    });
                    layer.groups.len() - 1
                });
                layer.groups[gi].classes.push((
                    0.5 * (c.lo + c.hi),
                    0.5 * (c.hi - c.lo),
                    layer.arena.len(),
                ));
                layer.arena.extend_from_slice(c.steps);
                Ok(())
            })?;
        }
        self.scratch = scratch;
        Ok(layer)
    }

    /// Adds the state of bitset `bits` with remaining length `hv`.
    fn add_state(&mut self, bits: &[u64], hv: usize) -> Result<NodeIndex, PlanError> {
        if self.g.node_count() >= self.opts.max_states {
            return Err(PlanError::SearchLimit {
                states: self.g.node_count(),
                limit: self.opts.max_states,
            });
        }
        let img = self.t.members(bits);
        self.goal_seen |= self.is_goal(&img);
        let v = self.g.add_node(img);
        self.heur.push(hv);
        self.best.push(Cost {
            steps: u32::MAX,
            ..Cost::default()
        });
        self.ids.insert(bits.to_vec(), v);
        Ok(v)
    }

    /// The cheapest class of group `gr` (ties: the larger margin, then the first), and the
    /// best cost of its end state through it.
    fn resolve(&mut self, gr: &mut Group, arena: &[usize], depth: usize) -> Result<(), PlanError> {
        let s = &self.g[gr.u];
        for &(delta, margin, at) in &gr.classes {
            let steps = &arena[at..at + s.len()];
            // A class costlier than the move already found between the same states can
            // change nothing (neither the move nor the best cost of its end).
            let limit = gr.chosen.map_or(f64::INFINITY, |o: Move| o.cost);
            let Some(cost) =
                self.t
                    .cost_in_class(s, steps, &layer_action(depth, delta), limit, self.costs)?
            else {
                continue;
            };
            let mv = Move {
                delta,
                margin: Some(margin),
                cost,
            };
            gr.chosen = Some(match gr.chosen {
                None => mv,
                Some(old)
                    if cost < old.cost
                        || (cost == old.cost && margin > old.margin.unwrap_or(0.0))
                        || (old.cost.is_infinite() && cost.is_finite()) =>
                {
                    mv
                }
                Some(old) => old,
            });
        }
        let cost = gr.chosen.expect("a first class always has a cost").cost;
        let through = self.best[gr.u.index()] + Cost::of(0, cost);
        if through.cmp_total(&self.best[gr.v.index()]).is_lt() {
            self.best[gr.v.index()] = through;
        }
        Ok(())
    }

    /// The distances of the layer's moves. Every move into a state that may be kept for
    /// the next layer (or is a goal, or is older than this layer) is costed exactly, as one
    /// class after the other would be; a new state that cannot be among the beam's
    /// cheapest, because a lower bound on every move into it (the distance of one
    /// orientation) exceeds the beam's last exact cost, stays a dead end without moves: it
    /// is never expanded, so no plan passes through it.
    fn cost_layer(&mut self, layer: &mut Layer, depth: usize) -> Result<(), PlanError> {
        // Distances. Every move into a state that may be kept for the next layer (or is
        // a goal, or is older than this layer) is costed exactly, as one class after the
        // other would be; a new state that cannot be among the beam's cheapest, because a
        // lower bound on every move into it (the distance of one orientation) exceeds the
        // beam's last exact cost, stays a dead end without moves: it is never expanded, so
        // no plan passes through it.
        // The groups into each new state, in creation order: `into_order[into_at[k]..
        // into_at[k + 1]]` for new state `k` (a counting sort, no list per state).
        let news = self.g.node_count() - layer.first;
        let mut into_at = vec![0usize; news + 1];
        for gr in &layer.groups {
            if gr.v.index() >= layer.first {
                into_at[gr.v.index() - layer.first + 1] += 1;
            }
        }
        for k in 0..news {
            into_at[k + 1] += into_at[k];
        }
        let mut into_order = vec![0usize; into_at[news]];
        let mut fill = into_at.clone();
        for (gi, gr) in layer.groups.iter().enumerate() {
            if gr.v.index() >= layer.first {
                let k = gr.v.index() - layer.first;
                into_order[fill[k]] = gi;
                fill[k] += 1;
            }
        }
        let into = |k: usize| &into_order[into_at[k]..into_at[k + 1]];
        // Older states, goals, and every state when nothing is cut: exactly.
        let lazy = self.prune.is_some() && layer.next.len() > self.opts.beam_width;
        let mut groups = std::mem::take(&mut layer.groups);
        for gr in groups.iter_mut() {
            let new = gr.v.index() >= layer.first;
            if !new || !lazy || self.is_goal(&self.g[gr.v]) {
                self.resolve(gr, &layer.arena, depth)?;
            }
        }
        if lazy {
            // Lower bounds of the other new states, cheapest first (ties: generation order).
            let mut order: Vec<(Cost, usize)> = Vec::new();
            for k in 0..news {
                let gis = into(k);
                let v = NodeIndex::new(layer.first + k);
                if self.is_goal(&self.g[v]) {
                    continue;
                }
                let mut lb: Option<Cost> = None;
                for &gi in gis {
                    let gr = &groups[gi];
                    let s = &self.g[gr.u];
                    for &(delta, _, at) in &gr.classes {
                        let steps = &layer.arena[at..at + s.len()];
                        let d = self.t.cost_lower_bound(
                            s,
                            steps,
                            &layer_action(depth, delta),
                            self.costs,
                        )?;
                        let c = self.best[gr.u.index()] + Cost::of(0, d);
                        if lb.is_none_or(|l| c.cmp_total(&l).is_lt()) {
                            lb = Some(c);
                        }
                    }
                }
                order.push((lb.expect("a new state has a move into it"), k));
            }
            order.sort_by(|a, b| a.0.cmp_total(&b.0));
            let mut exact: Vec<Cost> = Vec::new();
            for (lb, k) in order {
                if exact.len() >= self.opts.beam_width
                    && lb.cmp_total(&exact[self.opts.beam_width - 1]).is_gt()
                {
                    break;
                }
                for &gi in into(k) {
                    self.resolve(&mut groups[gi], &layer.arena, depth)?;
                }
                let c = self.best[layer.first + k];
                let at = exact.partition_point(|e| e.cmp_total(&c).is_le());
                exact.insert(at, c);
            }
        }
        layer.groups = groups;
        Ok(())
    }

    /// Adds the layer's chosen moves to the graph and returns the next frontier: the new
    /// states, only the beam's cheapest when pruning cuts (stable: ties keep generation
    /// order).
    fn keep(&mut self, layer: Layer) -> Vec<NodeIndex> {
        let mut next = layer.next;
        // The moves, in the order the classes first reached each state.
        for gr in &layer.groups {
            if let Some(mv) = gr.chosen {
                self.g.add_edge(gr.u, gr.v, Edge { mv });
            }
        }
        if self.prune.is_some() && next.len() > self.opts.beam_width {
            // Keep the cheapest states (stable: ties keep generation order).
            next.sort_by(|a, b| self.best[a.index()].cmp_total(&self.best[b.index()]));
            next.truncate(self.opts.beam_width);
        }
        next
    }

    /// The path of least cost in the graph to a goal (A*), as moves and the final normal.
    fn path(&self) -> Option<(Vec<Move>, usize)> {
        let g = &self.g;
        let found = petgraph::algo::astar(
            g,
            NodeIndex::new(0),
            |n| self.is_goal(&g[n]),
            |e| Cost::of(1, e.weight().mv.cost),
            |n| Cost {
                steps: self.heur[n.index()] as u32,
                ..Cost::default()
            },
        );
        let (_, path) = found?;
        let moves = path
            .windows(2)
            .map(|w| {
                let e = g.find_edge(w[0], w[1]).expect("path edges exist");
                g[e].mv
            })
            .collect();
        let last = *path.last().expect("non-empty path");
        Some((moves, g[last][0]))
    }
}

/// The action of layer `depth` at relative angle `delta` (a free frame: the distances
/// depend on the orientations only).
fn layer_action(depth: usize, delta: f64) -> Action {
    Action {
        index: depth,
        angle: delta,
        window: None,
    }
}
