//! The fence designs of a run added up: [`FenceTotals`].

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::batch::record::{PlanRecord, PlanState};

/// A part's name with a value (the largest belt, the smallest margin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartValue {
    /// The part's output name.
    pub part: String,
    /// The value.
    pub value: f64,
}

/// The fence designs of a run (or of merged shards), added up.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FenceTotals {
    /// Designs (written or current) by their number of fences.
    pub by_fence_count: BTreeMap<usize, usize>,
    /// The longest belt of a design, and its part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub longest_belt: Option<PartValue>,
    /// The smallest window margin of a design (degrees), and its part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smallest_margin: Option<PartValue>,
    /// Parts refused (no design fits the belt).
    pub refused: usize,
}

/// `a` or `b`, whichever `better` prefers; ties go to the smaller part name, so that the
/// result does not depend on the order the parts finished in.
fn pick(a: &mut Option<PartValue>, b: &PartValue, better: impl Fn(f64, f64) -> bool) {
    let replace = match a {
        None => true,
        Some(x) => better(b.value, x.value) || (b.value == x.value && b.part < x.part),
    };
    if replace {
        *a = Some(b.clone());
    }
}

impl FenceTotals {
    /// Adds one part's fence record.
    pub fn add(&mut self, part: &str, rec: &PlanRecord) {
        if rec.state == PlanState::NoPlan {
            self.refused += 1;
        }
        let Some(s) = &rec.design else { return };
        *self.by_fence_count.entry(s.fences).or_default() += 1;
        let belt = PartValue {
            part: part.to_string(),
            value: s.belt_length,
        };
        pick(&mut self.longest_belt, &belt, |x, y| x > y);
        if let Some(m) = s.min_margin_deg {
            let margin = PartValue {
                part: part.to_string(),
                value: m,
            };
            pick(&mut self.smallest_margin, &margin, |x, y| x < y);
        }
    }

    /// Merges another run's totals.
    pub fn merge(&mut self, o: &FenceTotals) {
        for (n, c) in &o.by_fence_count {
            *self.by_fence_count.entry(*n).or_default() += c;
        }
        if let Some(b) = &o.longest_belt {
            pick(&mut self.longest_belt, b, |x, y| x > y);
        }
        if let Some(m) = &o.smallest_margin {
            pick(&mut self.smallest_margin, m, |x, y| x < y);
        }
        self.refused += o.refused;
    }

    /// Designs counted.
    pub fn designed(&self) -> usize {
        self.by_fence_count.values().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::fences::job::record;
    use crate::batch::fences::stats::FenceStats;

    fn rec(state: PlanState, stats: Option<FenceStats>) -> PlanRecord {
        PlanRecord {
            design: stats,
            ..record("p", state)
        }
    }

    fn stats(fences: usize, belt_length: f64, margin: Option<f64>) -> Option<FenceStats> {
        Some(FenceStats {
            fences,
            belt_length,
            min_margin_deg: margin,
        })
    }

    #[test]
    fn totals_add_and_merge_in_any_order() {
        let records = [
            ("a", rec(PlanState::Written, stats(2, 300.0, Some(4.0)))),
            ("b", rec(PlanState::Current, stats(3, 500.0, Some(1.5)))),
            ("c", rec(PlanState::NoPlan, None)),
            ("d", rec(PlanState::Written, stats(1, 100.0, None))),
            ("e", rec(PlanState::Written, stats(3, 500.0, Some(2.0)))),
        ];
        let mut one = FenceTotals::default();
        for (p, r) in &records {
            one.add(p, r);
        }
        assert_eq!(one.designed(), 4);
        assert_eq!(one.refused, 1);
        assert_eq!(one.by_fence_count, BTreeMap::from([(1, 1), (2, 1), (3, 2)]));
        // The tie at 500 goes to the smaller name.
        assert_eq!(one.longest_belt.as_ref().unwrap().part, "b");
        assert_eq!(one.smallest_margin.as_ref().unwrap().value, 1.5);
        // Two halves, merged in either order, give the same totals.
        let (mut x, mut y) = (FenceTotals::default(), FenceTotals::default());
        for (i, (p, r)) in records.iter().enumerate().rev() {
            if i % 2 == 0 { &mut x } else { &mut y }.add(p, r);
        }
        let mut xy = x.clone();
        xy.merge(&y);
        let mut yx = y;
        yx.merge(&x);
        assert_eq!(xy, one);
        assert_eq!(yx, one);
    }
}
