//! The critical-value classes of a state: the relative angles that act alike, swept in
//! order with their images ([`StepTable::sweep_classes`]).

use crate::plan::error::PlanError;

use super::table::{rem_period, StepTable};

/// One action class met by [`StepTable::sweep_classes`].
#[derive(Debug)]
pub(crate) struct ClassView<'a> {
    /// The class is the open interval `(lo, hi)` of relative angles.
    pub lo: f64,
    pub hi: f64,
    /// The image: bit `j` set when some orientation ends in step `j`.
    pub image: &'a [u64],
    /// Whether the image differs from the previous class's (always true for the first).
    pub changed: bool,
    /// Whether the image has at most one normal or an extent below the sweep's limit
    /// (always true without one), kept up to date crossing by crossing.
    pub fits: bool,
    /// The step of each orientation of the state, in the state's order.
    pub steps: &'a [usize],
}

impl StepTable {
    /// The action classes of state `s`: open intervals `(lo, hi)` of `δ` (in `[0, 2p)`,
    /// `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i` modulo `p`. The
    /// reference that the tests hold [`StepTable::class_images`] to.
    #[cfg(test)]
    pub fn classes(&self, s: &[usize]) -> Vec<(f64, f64)> {
        let xs: Vec<f64> = s.iter().map(|&si| self.results[si]).collect();
        self.classes_of(&xs)
    }

    /// The action classes of the orientations `xs` (any angles): the open intervals
    /// `(lo, hi)` of `δ` (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive critical
    /// values `b_j − x` modulo `p`, in increasing order.
    pub fn classes_of(&self, xs: &[f64]) -> Vec<(f64, f64)> {
        let mut c: Vec<f64> = Vec::with_capacity(xs.len() * self.per_period);
        for &x in xs {
            for &bj in &self.breakpoints {
                c.push((bj - x).rem_euclid(self.period));
            }
        }
        c.sort_by(f64::total_cmp);
        let mut out = Vec::with_capacity(c.len());
        for w in 0..c.len() {
            let lo = c[w];
            let hi = if w + 1 < c.len() {
                c[w + 1]
            } else {
                c[0] + self.period
            };
            if hi - lo > 2.0 * self.min_margin {
                out.push((lo, hi));
            }
        }
        out
    }

    /// Every action class of state `s` with its image: the open intervals `(lo, hi)` of `δ`
    /// (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive critical values `b_j − s_i`
    /// modulo `p`, in increasing order, each with the image [`StepTable::image`] gives at its
    /// middle.
    #[cfg(test)]
    pub fn class_images(&self, s: &[usize]) -> Vec<(f64, f64, Vec<usize>)> {
        let mut out = Vec::new();
        self.sweep_classes(s, None, &mut Scratch::default(), |c| {
            out.push((c.lo, c.hi, self.members(c.image)));
            Ok(())
        })
        .expect("the callback does not fail");
        out
    }

    /// Calls `visit` for every action class of state `s`, in increasing order of `δ`: the
    /// open intervals `(lo, hi)` (in `[0, 2p)`, `hi − lo > 2 tol`) between consecutive
    /// critical values `b_j − s_i` modulo `p`, each with its image as a bitset of steps and
    /// the step of every orientation of `s` (what [`StepTable::locate`] gives at the class's
    /// middle). Stops at the first error of `visit`.
    ///
    /// One sweep over the sorted critical values instead of locating every orientation in
    /// every class: crossing `b_j − s_i` moves orientation `s_i` into step `j`, so the
    /// sweep updates one orientation per critical value. `O(|s|·m·log |s|)` for the sort
    /// (each orientation's critical values come in two sorted runs), then `O(1)` per
    /// crossing.
    pub fn sweep_classes(
        &self,
        s: &[usize],
        limit: Option<f64>,
        scratch: &mut Scratch,
        mut visit: impl FnMut(&ClassView) -> Result<(), PlanError>,
    ) -> Result<(), PlanError> {
        // (critical value, position in s, step entered), sorted by value; the order among
        // equal values does not matter (the zero-width classes between them are skipped).
        let Scratch {
            entries,
            sorted,
            starts,
            fill,
            step,
            count,
            bits,
            pair_good,
        } = scratch;
        entries.clear();
        for (pos, &si) in s.iter().enumerate() {
            for (j, &bj) in self.breakpoints.iter().enumerate() {
                entries.push((
                    rem_period(bj - self.results[si], self.period),
                    pos as u32,
                    j as u32,
                ));
            }
        }
        bucket_sort(entries, self.period, sorted, starts, fill);
        let crit = &sorted[..];
        // Just above δ = 0 every orientation is still in its own step.
        step.clear();
        step.extend_from_slice(s);
        count.clear();
        count.resize(self.per_period, 0);
        bits.clear();
        bits.resize(self.per_period.div_ceil(64), 0);
        for &si in s {
            count[si] += 1;
            bits[si / 64] |= 1 << (si % 64);
        }
        let mut changed = true;
        let mut size = s.len();
        // With a limit, whether the image fits (see `ClassView::fits`): the occupied steps
        // in cyclic order are the orientations' steps in the state's order, so the gaps
        // between consecutive occupied steps are those between consecutive orientations
        // (pair k: orientation k and the next), and a crossing changes two of them.
        let n = s.len();
        let good = |step: &[usize], k: usize| -> bool {
            let Some(limit) = limit else { return false };
            let (a, b) = (step[k], step[if k + 1 == n { 0 } else { k + 1 }]);
            // The same comparisons, rounding included, as `StepTable::fits`.
            if b > a {
                self.period - (self.results[b] - self.results[a]) < limit
            } else if b < a {
                self.period - (self.results[b] + self.period - self.results[a]) < limit
            } else {
                false
            }
        };
        pair_good.clear();
        pair_good.extend((0..n).map(|k| good(step, k)));
        // Plain slices from here on, so the loop keeps their addresses in registers.
        let (step, count, bits, pair_good) = (
            &mut step[..],
            &mut count[..],
            &mut bits[..],
            &mut pair_good[..],
        );
        let mut n_good = pair_good.iter().filter(|&&g| g).count();
        for w in 0..crit.len() {
            let (lo, pos, j) = crit[w];
            let (pos, j) = (pos as usize, j as usize);
            let old = step[pos];
            count[old] -= 1;
            if count[old] == 0 {
                bits[old / 64] &= !(1 << (old % 64));
                changed = true;
                size -= 1;
            }
            step[pos] = j;
            if limit.is_some() {
                for k in [if pos == 0 { n - 1 } else { pos - 1 }, pos] {
                    let now = good(step, k);
                    if now != pair_good[k] {
                        pair_good[k] = now;
                        if now {
                            n_good += 1;
                        } else {
                            n_good -= 1;
                        }
                    }
                }
            }
            count[j] += 1;
            if count[j] == 1 {
                bits[j / 64] |= 1 << (j % 64);
                changed = true;
                size += 1;
            }
            let hi = if w + 1 < crit.len() {
                crit[w + 1].0
            } else {
                crit[0].0 + self.period
            };
            if hi - lo > 2.0 * self.min_margin {
                visit(&ClassView {
                    lo,
                    hi,
                    image: bits,
                    changed,
                    fits: limit.is_none() || size <= 1 || n_good > 0,
                    steps: step,
                })?;
                changed = false;
            }
        }
        Ok(())
    }
}

/// Buffers that [`StepTable::sweep_classes`] reuses from one call to the next.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    entries: Vec<(f64, u32, u32)>,
    sorted: Vec<(f64, u32, u32)>,
    starts: Vec<u32>,
    fill: Vec<u32>,
    step: Vec<usize>,
    count: Vec<u32>,
    bits: Vec<u64>,
    pair_good: Vec<bool>,
}

/// Sorts `(value, _, _)` entries with values in `[0, p)` by value into `out`: a counting
/// pass into as many buckets as entries (the bucket of a value, `⌊value · n / p⌋`, never
/// decreases with the value), then insertion sort inside each bucket. `O(n)` expected for
/// values spread over the period, as critical values are.
pub(super) fn bucket_sort(
    v: &[(f64, u32, u32)],
    p: f64,
    out: &mut Vec<(f64, u32, u32)>,
    start: &mut Vec<u32>,
    fill: &mut Vec<u32>,
) {
    let n = v.len();
    out.clear();
    if n < 2 {
        out.extend_from_slice(v);
        return;
    }
    let scale = n as f64 / p;
    let bucket = |x: f64| ((x * scale) as usize).min(n - 1);
    start.clear();
    start.resize(n + 1, 0);
    let start = &mut start[..];
    for e in v {
        start[bucket(e.0) + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    fill.clear();
    fill.extend_from_slice(start);
    out.resize(n, (0.0, 0, 0));
    let (fill, out) = (&mut fill[..], &mut out[..]);
    for &e in v {
        let b = bucket(e.0);
        out[fill[b] as usize] = e;
        fill[b] += 1;
    }
    for k in 0..n {
        let (lo, hi) = (start[k] as usize, start[k + 1] as usize);
        for i in lo + 1..hi {
            let mut j = i;
            while j > lo && out[j - 1].0 > out[j].0 {
                out.swap(j - 1, j);
                j -= 1;
            }
        }
    }
}
