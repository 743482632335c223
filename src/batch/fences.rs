//! Conveyor fence designs in a batch: the `fences` job of [`crate::batch::run_batch`],
//! beside the plan kinds ([`crate::plan::PlanKind`]).
//!
//! Fences are not a plan kind: a fence design needs a belt (width, fence angle limits,
//! entry lane; the module docs of [`crate::fences`] say why), so a batch asks for them with
//! a [`FenceJob`] in [`crate::batch::BatchOptions::fences`]. For every part of the shard the
//! job runs [`crate::fences::design`] (which verifies each design by exact replay and a belt
//! simulation before returning it) and writes `OUTDIR/NAME.fences.ron` atomically, the
//! format of `strategies/` ([`crate::fences::file`]), headed by the batch header and the
//! line `options FINGERPRINT` ([`FenceJob::fingerprint`]).
//!
//! - *Current files.* A design file is not redone when it parses as a design, states the
//!   part's name and geometry hash, the same belt (width, angle limits, lane) and its header
//!   states the job's fingerprint (crate version, belt, designer options, part loading
//!   options). A changed belt width, angle limit, lane or simulation count redoes it.
//! - *Refused parts.* A part for which no design fits the belt ([`FenceError::Infeasible`]:
//!   belt too narrow, angles too limited, part wider than the lane, knife edges) is a normal
//!   outcome, like a part with no plan ([`crate::batch::PlanState::NoPlan`]): its record
//!   carries the designer's reason (which says what would fit), and a file that claimed a
//!   design for it is removed. Any other designer error (the replay or the simulation
//!   refusing a design) is a failure ([`crate::batch::FailureReason::Planner`]).
//! - *The report.* Each part's `fences` record carries, for a design (written or current),
//!   [`FenceStats`]: the number of fences, the belt length and the smallest window margin;
//!   the summary adds them up over the catalog ([`FenceTotals`], merged over shards).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::batch::{FailureReason, PlanRecord, PlanState};
use crate::fences::{design, file, Belt, DesignOptions, FenceDesign, FenceError};
use crate::geometry::Part;

/// The name of the fence job in `--kinds`, the report and the file names.
pub const KIND: &str = "fences";

/// Fence designs in a batch: the belt and the designer's options.
#[derive(Debug, Clone, PartialEq)]
pub struct FenceJob {
    /// The belt every part is designed for.
    pub belt: Belt,
    /// The designer's options (build with `..DesignOptions::default()`).
    pub design: DesignOptions,
}

impl FenceJob {
    /// A job on `belt` with the designer's default options.
    pub fn new(belt: Belt) -> Self {
        Self {
            belt,
            design: DesignOptions::default(),
        }
    }

    /// A fingerprint of everything that shapes a design file besides the part: the crate
    /// version, the belt, the designer's options and `loading` (the options the part files
    /// are read with, as text). A design file whose header states another is redone.
    pub fn fingerprint(&self, loading: &str) -> String {
        let text = format!(
            "pushplan {} fences {:?} {:?} {loading}",
            env!("CARGO_PKG_VERSION"),
            self.belt,
            self.design
        );
        format!("{:016x}", super::stable_hash(text.as_bytes()))
    }
}

/// A fence design in the report: what a user compares across a catalog.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FenceStats {
    /// The number of fences.
    pub fences: usize,
    /// The belt length the design takes (part units).
    pub belt_length: f64,
    /// The smallest window margin, degrees (`None` for a design of one fence, where no
    /// fence hands a window to another).
    pub min_margin_deg: Option<f64>,
}

impl FenceStats {
    /// The stats of a design.
    pub fn of(d: &FenceDesign) -> Self {
        Self {
            fences: d.fences.len(),
            belt_length: d.belt_length,
            min_margin_deg: d.verification.min_margin_deg,
        }
    }
}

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

/// The design file's name of part `name`: `NAME.fences.ron`.
pub fn file_name(name: &str) -> String {
    format!("{name}.{KIND}.ron")
}

/// A record of the fence job without a design (yet).
pub fn record(name: &str, state: PlanState) -> PlanRecord {
    PlanRecord::new(KIND, file_name(name), state)
}

/// The design in `path` if it is current: its header states `fingerprint` (a line
/// `// options FINGERPRINT`), and it is a design for part `name` with geometry hash `hash`
/// on `belt`.
fn current_design(
    path: &Path,
    fingerprint: &str,
    name: &str,
    hash: &str,
    belt: &Belt,
) -> Option<FenceDesign> {
    let text = std::fs::read_to_string(path).ok()?;
    if !crate::batch::states_fingerprint(&text, fingerprint) {
        return None;
    }
    let d = file::from_ron(&text, &path.display().to_string()).ok()?;
    let same_belt = d.belt_width == belt.width
        && d.entry == belt.lane(d.part_diameter)
        && (d.min_angle_deg - belt.min_angle.to_degrees()).abs() < 1e-9
        && (d.max_angle_deg - belt.max_angle.to_degrees()).abs() < 1e-9;
    (d.kind == KIND && d.part == name && d.part_hash == hash && same_belt).then_some(d)
}

/// Designs the fences of one loaded part (its output name `name`, geometry hash `hash`)
/// into `out_dir`, unless its file is current; `header` heads the file (its last line is
/// `options FINGERPRINT`).
pub fn design_part(
    part: &Part,
    name: &str,
    hash: &str,
    job: &FenceJob,
    out_dir: &Path,
    header: &str,
    fingerprint: &str,
) -> PlanRecord {
    let out = out_dir.join(file_name(name));
    if let Some(d) = current_design(&out, fingerprint, name, hash, &job.belt) {
        let mut rec = record(name, PlanState::Current);
        rec.design = Some(FenceStats::of(&d));
        return rec;
    }
    let mut rec = record(name, PlanState::Failed);
    match design(part, &job.belt, &job.design) {
        Ok(d) => {
            // The report states what the file states (its numbers as read back).
            let written = file::to_ron(&d, header)
                .map_err(|e| e.to_string())
                .and_then(|text| {
                    let stats = file::from_ron(&text, &out.display().to_string())
                        .map(|back| FenceStats::of(&back))
                        .map_err(|e| format!("reading the design back: {e}"))?;
                    crate::fsutil::write_atomically(&out, text.as_bytes())
                        .map_err(|e| format!("writing {}: {e}", out.display()))?;
                    Ok(stats)
                });
            match written {
                Ok(stats) => {
                    rec.state = PlanState::Written;
                    rec.steps = Some(d.fences.len());
                    rec.design = Some(stats);
                }
                Err(m) => {
                    rec.reason = Some(FailureReason::Write);
                    rec.message = Some(m);
                }
            }
        }
        Err(FenceError::Infeasible { reason }) => {
            rec.state = PlanState::NoPlan;
            let msg = format!(
                "{name}: no fence design on a belt {} wide: {reason}",
                job.belt.width
            );
            // No file may claim a design that does not exist.
            if out.is_file() {
                if let Err(e) = std::fs::remove_file(&out) {
                    rec.state = PlanState::Failed;
                    rec.reason = Some(FailureReason::Write);
                    rec.message = Some(format!("{msg}; removing the stale {}: {e}", out.display()));
                    return rec;
                }
            }
            rec.message = Some(msg);
        }
        Err(e) => {
            rec.reason = Some(FailureReason::Planner);
            rec.message = Some(format!("{name}: designing fences: {e}"));
        }
    }
    rec
}

#[cfg(test)]
mod tests {
    use super::*;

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
