//! The fence job of a batch: each part's design, unless its file is current.

use std::path::Path;

use crate::batch::fences::stats::FenceStats;
use crate::batch::hash::states_fingerprint;
use crate::batch::record::{FailureReason, PlanRecord, PlanState};
use crate::fences::{design, file, Belt, DesignOptions, FenceDesign, FenceError};
use crate::geometry::polygon::Part;
use crate::hash::stable_hash;
use crate::tol::FENCE_ANGLE_LIMIT_SLACK_DEG;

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
        format!("{:016x}", stable_hash(text.as_bytes()))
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
    if !states_fingerprint(&text, fingerprint) {
        return None;
    }
    let d = file::from_ron(&text, &path.display().to_string()).ok()?;
    let same_belt = d.belt_width == belt.width
        && d.entry == belt.lane(d.part_diameter)
        && (d.min_angle_deg - belt.min_angle.to_degrees()).abs() < FENCE_ANGLE_LIMIT_SLACK_DEG
        && (d.max_angle_deg - belt.max_angle.to_degrees()).abs() < FENCE_ANGLE_LIMIT_SLACK_DEG;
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
