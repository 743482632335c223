//! Shards of a catalog: a stable subset of the inputs by a hash of their stems.

use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error as ThisError;

use crate::batch::hash::stem_bytes;
use crate::hash::stable_hash;

/// One shard `index` of `count` (0-based): the inputs whose stem hashes to `index` modulo
/// `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// The number of shards, `≥ 1`.
    pub count: usize,
}

/// Errors of a `--shard` value or of the Slurm variables.
#[derive(Debug, Clone, PartialEq, Eq, ThisError)]
#[error("{source_name}: {message}")]
pub struct ShardError {
    /// Where the value came from: `--shard`, or the environment variables.
    pub source_name: String,
    /// What is wrong.
    pub message: String,
}

impl Shard {
    /// The whole catalog.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (`0 ≤ I < N`).
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming `--shard` when the text is not two integers `I/N` with
    /// `0 ≤ I < N`.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("4/4").is_err());
    /// assert!(Shard::parse("1").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let err = |message: String| ShardError {
            source_name: "--shard".into(),
            message,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| err(format!("{text:?} is not I/N (e.g. 0/4)")))?;
        let parse = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| err(format!("{what} {s:?} is not a whole number")))
        };
        Shard::new(parse(i, "I")?, parse(n, "N")?).map_err(|m| err(m.message))
    }

    /// The shard `index` of `count`.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] unless `0 ≤ index < count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index >= count {
            return Err(ShardError {
                source_name: "shard".into(),
                message: format!("{index}/{count}: need 0 <= I < N"),
            });
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm array task, from `SLURM_ARRAY_TASK_ID` and
    /// `SLURM_ARRAY_TASK_COUNT` as given by `var` (`std::env::var` in the command line);
    /// `None` outside an array job (neither set). The index is the task id less
    /// `SLURM_ARRAY_TASK_MIN` (0 when unset): submit the array as `--array=0-(N-1)` or
    /// `--array=1-N`, with step 1 and no gaps.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming the variables when only one is set, either is not a number,
    /// or the id is not below the count.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// let env = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("3".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::from_slurm(env).unwrap(), Some(Shard { index: 3, count: 4 }));
    /// assert_eq!(Shard::from_slurm(|_| None).unwrap(), None);
    /// ```
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, ShardError> {
        let name = "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT";
        let err = |message: String| ShardError {
            source_name: name.into(),
            message,
        };
        let (id, count) = match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
            (None, None) => return Ok(None),
            (Some(id), Some(count)) => (id, count),
            _ => return Err(err("only one of the two is set".into())),
        };
        let num = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| err(format!("{s:?} is not a whole number")))
        };
        let (id, count) = (num(&id)?, num(&count)?);
        // An array submitted as --array=1-N counts from its minimum.
        let min = match var("SLURM_ARRAY_TASK_MIN") {
            Some(m) => num(&m)?,
            None => 0,
        };
        let index = id
            .checked_sub(min)
            .ok_or_else(|| err(format!("task id {id} is below SLURM_ARRAY_TASK_MIN {min}")))?;
        Shard::new(index, count)
            .map(Some)
            .map_err(|e| err(e.message))
    }

    /// Whether the input `path` belongs to this shard (by the hash of its stem).
    pub fn contains(&self, path: &Path) -> bool {
        self.count <= 1 || stable_hash(stem_bytes(path)) % self.count as u64 == self.index as u64
    }

    /// The report's file name: `report.json`, or `report.I-of-N.json`.
    pub fn report_name(&self) -> String {
        if self.count <= 1 {
            "report.json".into()
        } else {
            format!("report.{}-of-{}.json", self.index, self.count)
        }
    }
}
