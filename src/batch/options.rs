//! What a batch plans and how, and the fingerprints that say whether a file is current.

use std::path::PathBuf;

use crate::batch::fences::job::KIND;
use crate::batch::shard::Shard;
use crate::catalog::CatalogOptions;
use crate::hash::stable_hash;
use crate::job::envelope::with_fingerprint;
use crate::job::fences::FenceJob;

/// What to plan and how ([`run_batch`](crate::batch::run_batch)).
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// The kinds, the planner's options and the files' header (the header gets the
    /// fingerprint line appended by [`run_batch`](crate::batch::run_batch)).
    pub catalog: CatalogOptions,
    /// The output folder.
    pub out_dir: PathBuf,
    /// This run's shard.
    pub shard: Shard,
    /// Whether to write the JSON report (`pushplan batch` always does, so that the
    /// shards of a run can be merged).
    pub write_report: bool,
    /// Conveyor fence designs for every part too (`NAME.fences.ron`), on this job's belt;
    /// `None` for none ([`crate::batch::fences`]).
    pub fences: Option<FenceJob>,
}

impl BatchOptions {
    /// A fingerprint of everything that shapes a plan file besides the part: the crate
    /// version and the planner's options (which include the evidence runs and seed). A file
    /// whose header states another fingerprint is planned again.
    pub fn fingerprint(&self) -> String {
        let text = format!(
            "pushplan {} {:?} evidence {} {:?}",
            env!("CARGO_PKG_VERSION"),
            self.catalog.plan,
            self.catalog.evidence_runs,
            self.catalog.dxf
        );
        format!("{:016x}", stable_hash(text.as_bytes()))
    }

    pub(crate) fn header(&self) -> String {
        with_fingerprint(&self.catalog.header, &self.fingerprint())
    }

    /// The fingerprint of the fence design files ([`FenceJob::fingerprint`], with
    /// the options the part files are read with), `None` without fences. Apart from
    /// [`BatchOptions::fingerprint`], so that adding fences to a run, or changing the belt,
    /// does not redo the plan files.
    pub fn fences_fingerprint(&self) -> Option<String> {
        self.fences.as_ref().map(|job| {
            job.fingerprint(&format!(
                "{:?} {:?}",
                self.catalog.plan.tolerances, self.catalog.dxf
            ))
        })
    }

    /// The fingerprint of the whole run, in the report ([`BatchReport::options`](crate::batch::BatchReport::options)): the plan
    /// files' fingerprint, and the fence files' when the run designs fences.
    pub fn run_fingerprint(&self) -> String {
        match self.fences_fingerprint() {
            None => self.fingerprint(),
            Some(f) => format!("{}+fences-{f}", self.fingerprint()),
        }
    }

    pub(crate) fn fences_header(&self) -> Option<(String, String)> {
        self.fences_fingerprint()
            .map(|f| (with_fingerprint(&self.catalog.header, &f), f))
    }

    /// The job names of the run, as in the report: the plan kinds, then `fences`.
    pub fn kind_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.catalog.kinds.iter().map(|k| k.name().into()).collect();
        if self.fences.is_some() {
            v.push(KIND.into());
        }
        v
    }
}
