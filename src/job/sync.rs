//! One output file kept in line with what its job gives now ([`sync_file`]): written
//! atomically when missing or different, compared only in [`SyncMode::Check`], and
//! *retracted* — removed — when no plan exists now, so that no file states a plan that is
//! not true; and the files of a folder that belong to no part ([`orphans`]).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::action::kind::FileKind;

/// Whether a sync writes the files or only compares them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyncMode {
    /// Write the files that differ (creating the folder).
    Write,
    /// Write nothing; report what would change.
    Check,
}

/// The state of an output file before a sync.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileState {
    /// There was no file.
    Missing,
    /// The file's text differed.
    Stale,
    /// The file's text was the planned text.
    UpToDate,
    /// The file claims a plan for a part and kind that has none now ("no plan exists"):
    /// removed with [`SyncMode::Write`], so that no file states a plan that is not true.
    Retracted,
}

impl FileState {
    /// `missing`, `stale`, `up to date`, or for a retracted file `stale: no plan exists
    /// now` (`stale: no design exists now` for a fence design).
    pub fn as_str(self, kind: FileKind) -> &'static str {
        match (self, kind) {
            (FileState::Missing, _) => "missing",
            (FileState::Stale, _) => "stale",
            (FileState::UpToDate, _) => "up to date",
            (FileState::Retracted, FileKind::Fences) => "stale: no design exists now",
            (FileState::Retracted, FileKind::Plan(_)) => "stale: no plan exists now",
        }
    }
}

/// What a job gives for one file now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wanted<'a> {
    /// This text.
    Text(&'a str),
    /// No plan exists: no file may claim one.
    NoPlan,
    /// The job failed: the file is left alone.
    Failed,
}

/// Brings the file `path` in line with `wanted`: its state before (`None`: a failed job,
/// or no plan and no file). With [`SyncMode::Write`] a missing or stale file is written
/// atomically ([`crate::fsutil::write_atomically`]) and a retracted one removed.
///
/// # Errors
///
/// The I/O error of a write or removal.
///
/// # Examples
///
/// ```
/// use pushplan::job::sync::{sync_file, FileState, SyncMode, Wanted};
///
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("a.push.ron");
/// assert_eq!(sync_file(&path, Wanted::Text("x"), SyncMode::Write)?, Some(FileState::Missing));
/// assert_eq!(sync_file(&path, Wanted::Text("x"), SyncMode::Check)?, Some(FileState::UpToDate));
/// assert_eq!(sync_file(&path, Wanted::NoPlan, SyncMode::Write)?, Some(FileState::Retracted));
/// assert!(!path.exists());
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn sync_file(
    path: &Path,
    wanted: Wanted<'_>,
    mode: SyncMode,
) -> std::io::Result<Option<FileState>> {
    match wanted {
        Wanted::Failed => Ok(None),
        Wanted::NoPlan => {
            if !path.is_file() {
                return Ok(None);
            }
            if mode == SyncMode::Write {
                std::fs::remove_file(path)?;
            }
            Ok(Some(FileState::Retracted))
        }
        Wanted::Text(text) => {
            let state = match std::fs::read_to_string(path) {
                Err(_) => FileState::Missing,
                Ok(c) if c != text => FileState::Stale,
                Ok(_) => FileState::UpToDate,
            };
            if state != FileState::UpToDate && mode == SyncMode::Write {
                crate::fsutil::write_atomically(path, text.as_bytes())?;
            }
            Ok(Some(state))
        }
    }
}

/// The files of `out_dir` named like an output file of one of `kinds` (`*.<kind>.ron`)
/// that are not in `expected` (file names), sorted; none when the folder cannot be read.
pub fn orphans(
    out_dir: &Path,
    kinds: &BTreeSet<FileKind>,
    expected: &BTreeSet<&str>,
) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(out_dir) else {
        return Vec::new();
    };
    let suffixes: Vec<String> = kinds.iter().map(|k| format!(".{}.ron", k.name())).collect();
    let mut names: Vec<String> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            suffixes.iter().any(|s| n.ends_with(s.as_str())) && !expected.contains(n.as_str())
        })
        .collect();
    names.sort();
    names.into_iter().map(|n| out_dir.join(n)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::PlanKind;

    #[test]
    fn check_mode_writes_nothing_and_a_failed_job_leaves_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.squeeze.ron");
        std::fs::write(&path, "old").unwrap();
        let check = sync_file(&path, Wanted::Text("new"), SyncMode::Check).unwrap();
        assert_eq!(check, Some(FileState::Stale));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        let retract = sync_file(&path, Wanted::NoPlan, SyncMode::Check).unwrap();
        assert_eq!(retract, Some(FileState::Retracted));
        assert!(path.exists());
        assert_eq!(
            sync_file(&path, Wanted::Failed, SyncMode::Write).unwrap(),
            None
        );
        assert!(path.exists());
        let none = dir.path().join("b.squeeze.ron");
        assert_eq!(
            sync_file(&none, Wanted::NoPlan, SyncMode::Write).unwrap(),
            None
        );
    }

    #[test]
    fn orphans_are_files_of_the_kinds_that_no_part_has() {
        let dir = tempfile::tempdir().unwrap();
        for n in [
            "a.push.ron",
            "b.push.ron",
            "b.fences.ron",
            "c.squeeze.ron",
            "x.ron",
        ] {
            std::fs::write(dir.path().join(n), "").unwrap();
        }
        let kinds = BTreeSet::from([FileKind::Plan(PlanKind::Push), FileKind::Fences]);
        let expected = BTreeSet::from(["a.push.ron"]);
        assert_eq!(
            orphans(dir.path(), &kinds, &expected),
            [
                dir.path().join("b.fences.ron"),
                dir.path().join("b.push.ron")
            ]
        );
        assert_eq!(
            FileState::Retracted.as_str(FileKind::Fences),
            "stale: no design exists now"
        );
    }
}
