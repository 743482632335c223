//! The fence job of a batch: each part's design through its job
//! ([`crate::job::fences::FenceJob`]), unless its file is current, and its record.

use std::path::Path;

use crate::action::kind::FileKind;
use crate::batch::fences::stats::FenceStats;
use crate::batch::record::{FailureReason, PlanRecord, PlanState};
use crate::fences::file;
use crate::fsutil::write_atomically;
use crate::geometry::polygon::Part;
use crate::job::envelope;
use crate::job::fences::FenceJob;
use crate::job::run::{plan_job, Job, JobFailure, Planned};
use crate::job::sync::{sync_file, SyncMode, Wanted};

/// The name of the fence job in `--kinds`, the report and the file names
/// ([`FileKind::Fences`]'s name).
pub const KIND: &str = "fences";

/// The design file's name of part `name`: `NAME.fences.ron`.
pub fn file_name(name: &str) -> String {
    envelope::file_name(name, FileKind::Fences)
}

/// A record of the fence job without a design (yet).
pub fn record(name: &str, state: PlanState) -> PlanRecord {
    PlanRecord::new(KIND, file_name(name), state)
}

/// Designs the fences of one loaded part (read from `source`, its output name `name`)
/// into `out_dir`, unless its file is current for `fingerprint`
/// ([`FenceJob::current`]); `header` heads the file (its last line is
/// `options FINGERPRINT`). A part with no design retracts the file that claimed one.
pub fn design_part(
    source: &Path,
    part: &Part,
    name: &str,
    job: &FenceJob,
    out_dir: &Path,
    (header, fingerprint): (&str, &str),
) -> PlanRecord {
    let out = out_dir.join(file_name(name));
    let text = std::fs::read_to_string(&out).ok();
    if let Some(d) = text.and_then(|t| job.current(&t, &out, fingerprint, part)) {
        let mut rec = record(name, PlanState::Current);
        rec.design = Some(FenceStats::of(&d));
        return rec;
    }
    let mut rec = record(name, PlanState::Failed);
    match plan_job(source, part, &Job::Fences(job.clone()), header) {
        Ok(planned) => {
            // The report states what the file states (its numbers as read back).
            let written = file::from_ron(&planned.text, &out.display().to_string())
                .map(|back| FenceStats::of(&back))
                .map_err(|e| format!("reading the design back: {e}"))
                .and_then(|stats| {
                    // Not current (read above): written whole, not read again.
                    write_atomically(&out, planned.text.as_bytes())
                        .map_err(|e| format!("writing {}: {e}", out.display()))?;
                    Ok(stats)
                });
            match written {
                Ok(stats) => {
                    rec.state = PlanState::Written;
                    if let Planned::Design(d) = &planned.planned {
                        rec.steps = Some(d.fences.len());
                    }
                    rec.design = Some(stats);
                }
                Err(m) => {
                    rec.reason = Some(FailureReason::Write);
                    rec.message = Some(m);
                }
            }
        }
        Err(JobFailure::NoDesign { message }) => {
            rec.state = PlanState::NoPlan;
            let msg = format!("{name}: {message}");
            // No file may claim a design that does not exist.
            if let Err(e) = sync_file(&out, Wanted::NoPlan, SyncMode::Write) {
                rec.state = PlanState::Failed;
                rec.reason = Some(FailureReason::Write);
                rec.message = Some(format!("{msg}; removing the stale {}: {e}", out.display()));
                return rec;
            }
            rec.message = Some(msg);
        }
        Err(JobFailure::Design { message }) => {
            rec.reason = Some(FailureReason::Planner);
            rec.message = Some(format!("{name}: designing fences: {message}"));
        }
        Err(f) => {
            rec.reason = Some(crate::batch::record::reason_of(&f));
            rec.message = Some(f.to_string());
        }
    }
    rec
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_job_name_is_the_file_kind_name() {
        assert_eq!(KIND, FileKind::Fences.name());
        assert_eq!(file_name("gear"), "gear.fences.ron");
    }
}
