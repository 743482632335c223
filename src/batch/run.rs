//! The run of a batch: every part of a shard planned in parallel, streamed to the report.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::action::kind::FileKind;
use crate::batch::error::BatchError;
use crate::batch::fences::job::{design_part, record};
use crate::batch::hash::stem_bytes;
use crate::batch::options::BatchOptions;
use crate::batch::record::{reason_of, FailureReason, PartRecord, PlanRecord, PlanState};
use crate::batch::report::{BatchReport, BatchSummary, REPORT_FORMAT};
use crate::batch::walk::{scan, WalkItem, Walker};
use crate::fsutil::write_atomically;
use crate::geometry::polygon::Part;
use crate::hash::stable_hash;
use crate::job::envelope::{check_part_name, file_name};
use crate::job::plans::PlanJob;
use crate::job::run::{plan_job, Job};
use crate::job::sync::{sync_file, SyncMode, Wanted};
use crate::temporary::{create_in, remove_dead_in, Cleanup, Temporary};

/// Progress of [`run_batch`], once per part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchProgress {
    /// Parts done so far.
    pub done: usize,
    /// Parts in the shard.
    pub total: usize,
}

/// The outcome of [`run_batch`].
#[derive(Debug, Clone)]
pub struct BatchOutcome {
    /// The summary.
    pub summary: BatchSummary,
    /// The report's path, when written.
    pub report_path: Option<PathBuf>,
    /// The failed parts' records (for messages), in the order they finished.
    pub failures: Vec<PartRecord>,
    /// The temporary files that dead runs had left in the output folder, removed before
    /// this run started ([`remove_dead_in`]).
    pub leftovers: Cleanup,
}

/// The name clashes of a walk ([`CatalogScan::clashes`](crate::batch::walk::CatalogScan)),
/// followed part by part in walk order: the first input of each clashing stem is planned,
/// the later ones are refused naming it.
struct Clashes<'c> {
    /// Stem hash → the part index (counting parts only, as the scan does) of its first input.
    firsts: &'c HashMap<u64, usize>,
    /// The first input's path of each clash met so far.
    seen: HashMap<u64, PathBuf>,
    /// Parts met so far.
    parts: usize,
}

impl<'c> Clashes<'c> {
    fn new(firsts: &'c HashMap<u64, usize>) -> Self {
        Self {
            firsts,
            seen: HashMap::new(),
            parts: 0,
        }
    }

    /// The next part of the walk: `None` for a part that clashes with no earlier one, else
    /// the path of the first input of its stem.
    fn first_of(&mut self, path: &Path) -> Option<PathBuf> {
        let i = self.parts;
        self.parts += 1;
        let h = stable_hash(stem_bytes(path));
        match self.firsts.get(&h) {
            Some(&first) if first == i => {
                self.seen.insert(h, path.to_path_buf());
                None
            }
            Some(_) => self.seen.get(&h).cloned(),
            None => None,
        }
    }
}

/// Why a part name cannot name output files ([`check_name`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
enum BadName {
    #[error("the name is empty")]
    Empty,
    #[error("{0:?} contains a path separator or NUL")]
    Separator(String),
    #[error("{0:?} starts with `.`")]
    Hidden(String),
    #[error("the name is {0} bytes long (at most 200)")]
    TooLong(usize),
}

/// Checks that a part name is one file-name component that stays inside the output folder:
/// not empty, no `/`, `\` or NUL, not starting with `.`, at most 200 bytes.
fn check_name(name: &str) -> Result<(), BadName> {
    if name.is_empty() {
        return Err(BadName::Empty);
    }
    if name.contains(['/', '\\', '\0']) {
        return Err(BadName::Separator(name.to_string()));
    }
    if name.starts_with('.') {
        return Err(BadName::Hidden(name.to_string()));
    }
    if name.len() > 200 {
        return Err(BadName::TooLong(name.len()));
    }
    Ok(())
}

fn record_for(
    source: &Path,
    name: &str,
    opts: &BatchOptions,
    reason: FailureReason,
    message: String,
) -> PartRecord {
    let mut plans: Vec<PlanRecord> = opts
        .catalog
        .kinds
        .iter()
        .map(|k| PlanRecord {
            reason: Some(reason),
            message: Some(message.clone()),
            ..PlanRecord::new(
                k.name(),
                format!("{name}.{}.ron", k.name()),
                PlanState::Failed,
            )
        })
        .collect();
    if opts.fences.is_some() {
        let mut rec = record(name, PlanState::Failed);
        rec.reason = Some(reason);
        rec.message = Some(message);
        plans.push(rec);
    }
    PartRecord {
        source: source.display().to_string(),
        name: name.to_string(),
        geometry_hash: None,
        plans,
    }
}

/// Plans one input: loads it, skips current files, plans the rest through their jobs
/// ([`plan_job`]) and writes them.
fn plan_input(
    path: &Path,
    clash_with: Option<&Path>,
    opts: &BatchOptions,
    header: &str,
    fingerprint: &str,
    fences_header: Option<&(String, String)>,
) -> PartRecord {
    let kinds = &opts.catalog.kinds;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(first) = clash_with {
        let msg = format!(
            "{}: the name {name:?} is also the name of {} (an earlier input): its plans \
             would overwrite that one's; rename one of them",
            path.display(),
            first.display()
        );
        return record_for(path, &name, opts, FailureReason::NameClash, msg);
    }
    if let Err(m) = check_name(&name) {
        let msg = format!("{}: not usable as an output name: {m}", path.display());
        return record_for(path, &name, opts, FailureReason::BadName, msg);
    }
    let part =
        match crate::io::load_part_opts(path, &opts.catalog.plan.tolerances, &opts.catalog.dxf) {
            Ok(p) => p,
            Err(e) => {
                return record_for(path, &name, opts, FailureReason::BadPart, format!("{e:#}"));
            }
        };
    if let Err(e) = check_part_name(path, &part) {
        return record_for(path, &name, opts, FailureReason::BadName, e.field_message());
    }
    let hash = part.geometry_hash();
    let mut plans: Vec<PlanRecord> = kinds
        .iter()
        .map(|&k| {
            let job = PlanJob::new(k, opts.catalog.plan.clone(), opts.catalog.evidence_runs);
            plan_record(path, &part, &name, &job, opts, (header, fingerprint))
        })
        .collect();
    if let (Some(job), Some((fheader, ffingerprint))) = (&opts.fences, fences_header) {
        plans.push(design_part(
            path,
            &part,
            &name,
            job,
            &opts.out_dir,
            (fheader, ffingerprint),
        ));
    }
    PartRecord {
        source: path.display().to_string(),
        name,
        geometry_hash: Some(hash),
        plans,
    }
}

/// One plan kind of a loaded part: current (its file is not planned again), or planned
/// through its job and written, or retracted when no plan exists.
fn plan_record(
    source: &Path,
    part: &Part,
    name: &str,
    job: &PlanJob,
    opts: &BatchOptions,
    (header, fingerprint): (&str, &str),
) -> PlanRecord {
    let kind = job.kind;
    let file = file_name(name, FileKind::Plan(kind));
    let out = opts.out_dir.join(&file);
    let text = std::fs::read_to_string(&out).ok();
    if text.is_some_and(|t| job.is_current(&t, fingerprint, part)) {
        return PlanRecord::new(kind.name(), file, PlanState::Current);
    }
    let mut rec = PlanRecord::new(kind.name(), file, PlanState::Failed);
    match plan_job(source, part, &Job::Plan(job.clone()), header) {
        // The file is not current (read above): written whole, without reading it again.
        Ok(planned) => match write_atomically(&out, planned.text.as_bytes()) {
            Ok(_) => {
                rec.state = PlanState::Written;
                rec.steps = Some(planned.steps());
            }
            Err(e) => {
                rec.reason = Some(FailureReason::Write);
                rec.message = Some(format!("writing {}: {e}", out.display()));
            }
        },
        Err(f) if f.is_no_plan() => {
            rec.state = PlanState::NoPlan;
            rec.message = Some(f.to_string());
            // No file may claim a plan that does not exist.
            if let Err(e) = sync_file(&out, Wanted::NoPlan, SyncMode::Write) {
                rec.state = PlanState::Failed;
                rec.reason = Some(FailureReason::Write);
                rec.message = Some(format!("{f}; removing the stale {}: {e}", out.display()));
            }
        }
        Err(f) => {
            rec.reason = Some(reason_of(&f));
            rec.message = Some(f.to_string());
        }
    }
    rec
}

/// Plans the shard `opts.shard` of the catalog under `inputs`: a first pass ([`scan`]),
/// then every part of the shard in parallel, streamed (each part's record goes to a
/// temporary file as it finishes; memory does not grow with the catalog beyond the clash
/// check). `progress` is called once per part, from the planning threads.
///
/// # Errors
///
/// [`BatchError`] for a missing input, a catalog without part files, an output folder that
/// cannot be created, or a report that cannot be written. A part's own failure is in its
/// record.
pub fn run_batch(
    inputs: &[PathBuf],
    opts: &BatchOptions,
    progress: &(dyn Fn(BatchProgress) + Sync),
) -> Result<BatchOutcome, BatchError> {
    let start = Instant::now();
    let catalog = scan(Walker::new(inputs)?.skipping(&opts.out_dir), opts.shard);
    if catalog.files == 0 {
        return Err(BatchError::NoParts {
            paths: inputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let out_err = |path: &Path, e: std::io::Error| BatchError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| out_err(&opts.out_dir, e))?;
    if !opts.out_dir.is_dir() {
        return Err(BatchError::Output {
            path: opts.out_dir.clone(),
            message: "not a folder".into(),
        });
    }
    // What killed runs left (their records, their half-written outputs), and only that:
    // not the files of runs that still live (other shards sharing the folder).
    let leftovers = remove_dead_in(&opts.out_dir).map_err(|e| out_err(&opts.out_dir, e))?;
    let header = opts.header();
    let fingerprint = opts.fingerprint();
    let fences_header = opts.fences_header();
    // Records stream to a temporary file in the output folder, locked while this run lives
    // (removed when it ends; removed by a later run if this one is killed). Written and
    // read back through this one open file: the run does not need its name again.
    let records =
        create_in(&opts.out_dir, Temporary::Records).map_err(|e| out_err(&opts.out_dir, e))?;
    let sink = Mutex::new((
        std::io::BufWriter::new(records.as_file()),
        BatchSummary::default(),
        Vec::<PartRecord>::new(),
        None::<std::io::Error>,
    ));
    let unreadable = Mutex::new(Vec::<(String, String)>::new());
    let done = AtomicUsize::new(0);
    let mut clashes = Clashes::new(&catalog.clashes);
    let walker = Walker::new(inputs)?.skipping(&opts.out_dir);
    walker
        .filter_map(|item| match item {
            WalkItem::Part(path) => {
                let clash = clashes.first_of(&path);
                opts.shard.contains(&path).then_some((path, clash))
            }
            WalkItem::Unreadable { path, message } => {
                unreadable
                    .lock()
                    .expect("not poisoned")
                    .push((path.display().to_string(), message));
                None
            }
        })
        .par_bridge()
        .for_each(|(path, clash)| {
            let rec = plan_input(
                &path,
                clash.as_deref(),
                opts,
                &header,
                &fingerprint,
                fences_header.as_ref(),
            );
            let line = serde_json::to_string(&rec).expect("a record serializes");
            {
                let mut s = sink.lock().expect("not poisoned");
                s.1.add(&rec);
                if s.3.is_none() {
                    if let Err(e) = writeln!(s.0, "{line}") {
                        s.3 = Some(e);
                    }
                }
                if rec.failed() {
                    s.2.push(rec);
                }
            }
            progress(BatchProgress {
                done: done.fetch_add(1, Ordering::Relaxed) + 1,
                total: catalog.shard_files,
            });
        });
    let (mut writer, mut summary, failures, err) = sink.into_inner().expect("not poisoned");
    let unreadable = unreadable.into_inner().expect("not poisoned");
    if let Some(e) = err {
        return Err(out_err(records.path(), e));
    }
    writer.flush().map_err(|e| out_err(records.path(), e))?;
    drop(writer);
    summary.unreadable_folders = unreadable.len();
    summary.seconds = start.elapsed().as_secs_f64();
    let mut report_path = None;
    if opts.write_report {
        let path = opts.out_dir.join(opts.shard.report_name());
        let head = BatchReport {
            format: REPORT_FORMAT,
            version: env!("CARGO_PKG_VERSION").into(),
            shard: opts.shard,
            catalog_files: catalog.files,
            catalog_digest: format!("{:016x}", catalog.digest),
            options: opts.run_fingerprint(),
            kinds: opts.kind_names(),
            summary: summary.clone(),
            unreadable,
            parts: Vec::new(),
        };
        write_report(&path, &head, records.as_file()).map_err(|e| out_err(&path, e))?;
        report_path = Some(path);
    }
    Ok(BatchOutcome {
        summary,
        report_path,
        failures,
        leftovers,
    })
}

/// Writes `head` with its `parts` taken from the JSON lines of the file `records` (read
/// from its start), streamed, to `path` atomically.
fn write_report(path: &Path, head: &BatchReport, mut records: &File) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut tmp = crate::fsutil::output_temporary_in(dir)?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        let text = serde_json::to_string_pretty(head).map_err(std::io::Error::from)?;
        // `"parts": []` is the last field: open it and stream the records in.
        let cut = text
            .rfind("\"parts\": []")
            .ok_or_else(|| std::io::Error::other("report layout"))?;
        w.write_all(&text.as_bytes()[..cut])?;
        w.write_all(b"\"parts\": [")?;
        records.rewind()?;
        let r = std::io::BufReader::new(records);
        let mut first = true;
        for line in r.lines() {
            let line = line?;
            if line.is_empty() {
                continue;
            }
            w.write_all(if first { b"\n    " } else { b",\n    " })?;
            w.write_all(line.as_bytes())?;
            first = false;
        }
        w.write_all(b"\n  ]\n}\n")?;
        w.flush()?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::shard::Shard;

    /// Two inputs named `x` in a walk that also meets an unreadable folder before them:
    /// the clash indices count parts only (as [`scan`] does), so the first `x` is planned
    /// and the second is refused naming it, whatever else the walk meets in between. (A
    /// walk that counted the unreadable folder too found no first input and planned both,
    /// the second overwriting the first's files.)
    #[test]
    fn a_name_clash_is_found_whatever_else_the_walk_meets() {
        let dir = tempfile::tempdir().unwrap();
        for sub in ["a", "b"] {
            std::fs::create_dir(dir.path().join(sub)).unwrap();
            std::fs::write(dir.path().join(sub).join("x.ron"), "").unwrap();
        }
        let inputs = vec![dir.path().to_path_buf()];
        let catalog = scan(Walker::new(&inputs).unwrap(), Shard::ALL);
        assert_eq!(catalog.files, 2);
        let unreadable = || WalkItem::Unreadable {
            path: dir.path().join("locked"),
            message: "permission denied".into(),
        };
        let walk: Vec<WalkItem> = std::iter::once(unreadable())
            .chain(Walker::new(&inputs).unwrap())
            .chain(std::iter::once(unreadable()))
            .collect();
        let mut clashes = Clashes::new(&catalog.clashes);
        let found: Vec<(PathBuf, Option<PathBuf>)> = walk
            .into_iter()
            .filter_map(|item| match item {
                WalkItem::Part(p) => {
                    let c = clashes.first_of(&p);
                    Some((p, c))
                }
                WalkItem::Unreadable { .. } => None,
            })
            .collect();
        let (a, b) = (dir.path().join("a/x.ron"), dir.path().join("b/x.ron"));
        assert_eq!(found, vec![(a.clone(), None), (b, Some(a))]);
    }
}
