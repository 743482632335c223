//! Temporary files that a later run can tell live from dead, and the removal of the dead
//! ones ([`remove_dead_in`]).
//!
//! Every temporary file pushplan creates next to its outputs (the atomic write of a plan,
//! design or report, [`crate::fsutil::write_atomically`], and a batch's stream of records)
//! carries its writer's identity in its name and an advisory lock for its whole life:
//!
//! - **Names.** `.pushplan.PID@HOST.XXXXXX.tmp` (an output being written) and
//!   `.pushplan-records.PID@HOST.XXXXXX` (a batch's records), where `PID` is the writer's
//!   process id, `HOST` its host name (letters, digits and `-` only, at most 63 of them:
//!   every other character becomes `-`) and `XXXXXX` six random letters and digits. Only
//!   a regular file whose whole name has this form is ever taken for a temporary file: a
//!   user's `notes.tmp`, `.pushplan-records`, the unlocked names of earlier versions
//!   (`.pushplanAbC123.tmp`), a symbolic link or a folder are never touched.
//! - **Locks.** The writer holds an exclusive lock ([`std::fs::File::try_lock`]: `flock`
//!   on Unix) on the file from just after creating it until it is renamed into place or
//!   removed. The kernel drops the lock when the process ends, however it ends (`kill -9`,
//!   Ctrl-C, a crash), so a file whose lock can be taken has no live writer, and a file
//!   whose lock is held has one: two runs sharing a folder (two shards of a Slurm array)
//!   never take each other's files for dead, on one machine or, over NFS (where Linux
//!   maps these locks to the server's byte-range locks), on several. This needs no clock,
//!   no process table and no guess about process-id reuse.
//! - **Without locks.** Where the file system refuses locks altogether (an error other
//!   than "held"), the writer goes on without one, and a file is taken for dead only when
//!   its name states this host and a process id that no longer runs here (`/proc/PID`
//!   is missing); otherwise it is kept. A file system whose locks are private to each
//!   node (Lustre mounted with `localflock`, NFS with `nolock`) cannot tell a run on
//!   another node from a dead one: there a rerun must not share the folder with a live
//!   run on another node.
//!
//! A creator and a remover cannot race into a lost file: the remover takes a shared lock
//! and checks that the name still leads to the file it locked before removing it; a
//! creator that finds its new file locked by a remover, or no longer under its name,
//! starts again under another name.

use std::fs::{File, TryLockError};
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use tempfile::NamedTempFile;

/// The kinds of temporary file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Temporary {
    /// An output written atomically: `.pushplan.PID@HOST.XXXXXX.tmp`, created with the
    /// mode [`File::create`] would give it (so the renamed output has the same mode as
    /// every other output).
    Output,
    /// A batch's stream of records: `.pushplan-records.PID@HOST.XXXXXX`, owner-only.
    Records,
}

/// The random characters in a name.
const RANDOM_CHARS: usize = 6;
/// Attempts at a temporary file that keeps its lock and its name ([`create_in`]).
const ATTEMPTS: usize = 16;

/// The suffix a new temporary file has until its writer holds its lock: a name of that
/// form is not a temporary file's ([`Writer::of_name`] refuses it), so a remover never
/// sees a live writer's file unlocked. The locked file is then renamed to its own name
/// (the lock goes with the open file).
const STAGING: &str = ".new";

impl Temporary {
    /// The fixed start of the name.
    fn prefix(self) -> &'static str {
        match self {
            Temporary::Output => ".pushplan.",
            Temporary::Records => ".pushplan-records.",
        }
    }

    /// The fixed end of the name.
    fn suffix(self) -> &'static str {
        match self {
            Temporary::Output => ".tmp",
            Temporary::Records => "",
        }
    }
}

/// This host's name as it appears in temporary names: letters, digits and `-` (every other
/// character becomes `-`), at most 63 characters, `unknown-host` when none is found.
pub fn host_name() -> &'static str {
    static HOST: OnceLock<String> = OnceLock::new();
    HOST.get_or_init(|| {
        let raw = ["/proc/sys/kernel/hostname", "/etc/hostname"]
            .iter()
            .find_map(|p| std::fs::read_to_string(p).ok())
            .or_else(|| std::env::var("HOSTNAME").ok())
            .or_else(|| std::env::var("COMPUTERNAME").ok())
            .unwrap_or_default();
        let name = sanitized_host(raw.trim());
        if name.is_empty() {
            "unknown-host".into()
        } else {
            name
        }
    })
}

fn sanitized_host(raw: &str) -> String {
    raw.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .take(63)
        .collect()
}

fn is_host(s: &str) -> bool {
    !s.is_empty() && s.len() <= 63 && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
}

/// The writer of a temporary file, as its name states it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Writer {
    /// The kind of file.
    pub kind: Temporary,
    /// The writer's process id.
    pub pid: u32,
    /// The writer's host name ([`host_name`]).
    pub host: String,
}

impl Writer {
    /// The writer of the temporary file named `name`, `None` when `name` is not exactly
    /// the name of a temporary file of pushplan ([`Temporary`]).
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::temporary::{Temporary, Writer};
    /// let w = Writer::of_name(".pushplan.4242@node-17.aB3dE9.tmp").unwrap();
    /// assert_eq!((w.kind, w.pid, w.host.as_str()), (Temporary::Output, 4242, "node-17"));
    /// assert!(Writer::of_name(".pushplan-records.7@n1.000000").is_some());
    /// assert!(Writer::of_name(".pushplanAbC123.tmp").is_none());
    /// assert!(Writer::of_name(".pushplan.4242@node-17.aB3dE9.tmp.bak").is_none());
    /// ```
    pub fn of_name(name: &str) -> Option<Writer> {
        [Temporary::Output, Temporary::Records]
            .into_iter()
            .find_map(|kind| {
                let rest = name
                    .strip_prefix(kind.prefix())?
                    .strip_suffix(kind.suffix())?;
                let (pid, rest) = rest.split_once('@')?;
                let (host, random) = rest.rsplit_once('.')?;
                let pid_ok = !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit());
                let random_ok = random.len() == RANDOM_CHARS
                    && random.bytes().all(|b| b.is_ascii_alphanumeric());
                if !(pid_ok && random_ok && is_host(host)) {
                    return None;
                }
                Some(Writer {
                    kind,
                    pid: pid.parse().ok()?,
                    host: host.to_string(),
                })
            })
    }

    /// Whether this is the current process.
    fn is_this_process(&self) -> bool {
        self.pid == std::process::id() && self.host == host_name()
    }
}

/// Creates a temporary file of `kind` in `dir`, named with this process's identity and
/// locked for its life (see the module's documentation). The lock goes with the file: it
/// is released when the returned file (or the [`File`] that
/// [`NamedTempFile::persist`] returns) is dropped.
///
/// # Errors
///
/// The error of creating or renaming the file, or [`ErrorKind::WouldBlock`] if each of
/// several new files was taken by another process.
pub fn create_in(dir: &Path, kind: Temporary) -> std::io::Result<NamedTempFile> {
    let prefix = format!("{}{}@{}.", kind.prefix(), std::process::id(), host_name());
    for _ in 0..ATTEMPTS {
        let mut builder = tempfile::Builder::new();
        builder
            .prefix(&prefix)
            .suffix(kind.suffix())
            .rand_bytes(RANDOM_CHARS);
        #[cfg(unix)]
        if kind == Temporary::Output {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let staged_suffix = format!("{}{STAGING}", kind.suffix());
        builder.suffix(&staged_suffix);
        let tmp = builder.tempfile_in(dir)?;
        match tmp.as_file().try_lock() {
            Ok(()) => {}
            // Nothing else opens a staged file: another name.
            Err(TryLockError::WouldBlock) => continue,
            // No locks on this file system: the name alone identifies the writer.
            Err(TryLockError::Error(_)) => {}
        }
        let (file, path) = tmp.into_parts();
        let staged = path.keep().map_err(|e| e.error)?;
        let name = staged
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_suffix(STAGING))
            .map(str::to_owned);
        let Some(name) = name else {
            let _ = std::fs::remove_file(&staged);
            continue;
        };
        let own = staged.with_file_name(name);
        if std::fs::symlink_metadata(&own).is_ok() {
            let _ = std::fs::remove_file(&staged);
            continue;
        }
        if let Err(e) = std::fs::rename(&staged, &own) {
            let _ = std::fs::remove_file(&staged);
            return Err(e);
        }
        if names_file(&own, &file) {
            return Ok(NamedTempFile::from_parts(
                file,
                tempfile::TempPath::try_from_path(own)?,
            ));
        }
    }
    Err(std::io::Error::new(
        ErrorKind::WouldBlock,
        format!(
            "{}: every new temporary file was taken by another process",
            dir.display()
        ),
    ))
}

/// Whether `path` (not followed if a link) is the open file `file`.
fn names_file(path: &Path, file: &File) -> bool {
    let (Ok(named), Ok(open)) = (std::fs::symlink_metadata(path), file.metadata()) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        named.dev() == open.dev() && named.ino() == open.ino()
    }
    #[cfg(not(unix))]
    {
        named.is_file() && open.is_file() && named.len() == open.len()
    }
}

/// What the lock of a temporary file says about its writer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LockState {
    /// The lock could be taken: no process holds it.
    Free,
    /// Another process holds it.
    Held,
    /// The file system refused the lock.
    Unsupported,
}

/// Whether a temporary file's writer is dead: its lock is free, or, where locks are not
/// supported, its name states this host and a process that does not run
/// (`running_here`: `Some(false)`; `None` when this host cannot tell).
fn writer_is_dead(lock: LockState, this_host: bool, running_here: Option<bool>) -> bool {
    match lock {
        LockState::Free => true,
        LockState::Held => false,
        LockState::Unsupported => this_host && running_here == Some(false),
    }
}

/// Whether process `pid` runs on this host: `None` without `/proc`.
fn runs_here(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    proc.join("self")
        .exists()
        .then(|| proc.join(pid.to_string()).exists())
}

/// What [`remove_dead_in`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Cleanup {
    /// The temporary files of dead writers that were removed.
    pub removed: Vec<PathBuf>,
    /// The temporary files of dead writers that could not be removed, with the error.
    pub failed: Vec<(PathBuf, String)>,
}

/// Removes from the folder `dir` (not its sub-folders) the temporary files that pushplan
/// runs left when they died (killed, interrupted, crashed), and only those: regular files
/// named as [`Temporary`] names them whose writer is dead (see the module's
/// documentation). The files of live writers, those of this process, and every other
/// file are kept.
///
/// # Errors
///
/// The error of listing `dir`. A file that cannot be examined (opened, locked) is kept; one
/// of a dead writer that cannot be removed is listed in [`Cleanup::failed`].
pub fn remove_dead_in(dir: &Path) -> std::io::Result<Cleanup> {
    let mut cleanup = Cleanup::default();
    for entry in std::fs::read_dir(dir)? {
        let Ok(entry) = entry else { continue };
        let name = entry.file_name();
        let Some(writer) = name.to_str().and_then(Writer::of_name) else {
            continue;
        };
        if writer.is_this_process() || !entry.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        let path = entry.path();
        // Opened for reading only: a shared lock conflicts with the writer's exclusive one.
        let Ok(file) = File::open(&path) else {
            continue;
        };
        if !names_file(&path, &file) {
            continue;
        }
        let lock = match file.try_lock_shared() {
            Ok(()) => LockState::Free,
            Err(TryLockError::WouldBlock) => LockState::Held,
            Err(TryLockError::Error(_)) => LockState::Unsupported,
        };
        let this_host = writer.host == host_name();
        let running = if this_host {
            runs_here(writer.pid)
        } else {
            None
        };
        // Still the file locked, under the same name, when it is removed.
        if writer_is_dead(lock, this_host, running) && names_file(&path, &file) {
            match std::fs::remove_file(&path) {
                Ok(()) => cleanup.removed.push(path),
                Err(e) if e.kind() == ErrorKind::NotFound => {}
                Err(e) => cleanup.failed.push((path, e.to_string())),
            }
        }
    }
    cleanup.removed.sort();
    cleanup.failed.sort();
    Ok(cleanup)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_created_file_is_named_by_its_writer_and_locked() {
        let dir = tempfile::tempdir().unwrap();
        for kind in [Temporary::Output, Temporary::Records] {
            let tmp = create_in(dir.path(), kind).unwrap();
            let name = tmp.path().file_name().unwrap().to_str().unwrap();
            let w = Writer::of_name(name).unwrap_or_else(|| panic!("{name}"));
            assert_eq!(w.kind, kind);
            assert_eq!(w.pid, std::process::id());
            assert_eq!(w.host, host_name());
            // Another open file description cannot take the lock while it lives.
            let other = File::open(tmp.path()).unwrap();
            assert!(matches!(
                other.try_lock_shared(),
                Err(TryLockError::WouldBlock)
            ));
            // A staged name (before its writer holds the lock) is no temporary file's, so
            // a remover never takes a live writer's new file for a dead one's; none is left.
            assert!(Writer::of_name(&format!("{name}{STAGING}")).is_none());
            let left: Vec<_> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().into_string().unwrap())
                .filter(|n| n.ends_with(STAGING))
                .collect();
            assert!(left.is_empty(), "{left:?}");
            drop(tmp);
        }
    }

    #[test]
    fn names_that_only_look_like_temporary_files_are_not_parsed() {
        for name in [
            ".pushplan-records",
            ".pushplan-records.",
            ".pushplan-recordsAbC123",
            ".pushplanAbC123.tmp",
            ".pushplan.tmp",
            ".pushplan.12@host.abc12.tmp",
            ".pushplan.12@host.abc1234.tmp",
            ".pushplan.12@host.abc12!.tmp",
            ".pushplan.x12@host.abc123.tmp",
            ".pushplan.@host.abc123.tmp",
            ".pushplan.12@.abc123.tmp",
            ".pushplan.12@ho.st.abc123.tmp",
            ".pushplan.12@host.abc123.tmp.bak",
            ".pushplan.12@host.abc123",
            ".pushplan-records.12@host.abc123.tmp",
            "pushplan.12@host.abc123.tmp",
            "x.pushplan.12@host.abc123.tmp",
            ".pushplan.99999999999@host.abc123.tmp",
        ] {
            assert_eq!(Writer::of_name(name), None, "{name}");
        }
        assert_eq!(
            Writer::of_name(".pushplan-records.12@a-b.Z9y8X7"),
            Some(Writer {
                kind: Temporary::Records,
                pid: 12,
                host: "a-b".into()
            })
        );
    }

    #[test]
    fn host_names_keep_letters_digits_and_dashes_only() {
        assert_eq!(
            sanitized_host("node17.cluster.local"),
            "node17-cluster-local"
        );
        assert_eq!(sanitized_host("a_b@c"), "a-b-c");
        assert_eq!(sanitized_host(&"x".repeat(100)).len(), 63);
        assert!(is_host(host_name()));
    }

    #[test]
    fn a_free_lock_is_a_dead_writer_and_without_locks_only_a_gone_local_process() {
        use LockState::*;
        for host in [false, true] {
            for running in [None, Some(false), Some(true)] {
                assert!(writer_is_dead(Free, host, running));
                assert!(!writer_is_dead(Held, host, running));
                let dead = host && running == Some(false);
                assert_eq!(writer_is_dead(Unsupported, host, running), dead);
            }
        }
        assert_eq!(runs_here(std::process::id()), Some(true));
    }

    /// An unlocked file named for a process of this host that does not run (a writer that
    /// died) is removed; this process's own files, locked files, and files that are not
    /// regular are kept.
    #[test]
    fn only_dead_writers_files_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let host = host_name();
        let dead = dir.path().join(format!(".pushplan.1@{host}.abcDEF.tmp"));
        std::fs::write(&dead, "half a plan").unwrap();
        let own = create_in(dir.path(), Temporary::Output).unwrap();
        let own_unlocked = dir.path().join(format!(
            ".pushplan-records.{}@{host}.ghiJKL",
            std::process::id()
        ));
        std::fs::write(&own_unlocked, "").unwrap();
        let folder = dir.path().join(format!(".pushplan.1@{host}.folder.tmp"));
        std::fs::create_dir(&folder).unwrap();
        let user = dir.path().join(".pushplan-records");
        std::fs::write(&user, "mine").unwrap();
        let c = remove_dead_in(dir.path()).unwrap();
        assert_eq!(c.removed, vec![dead.clone()]);
        assert!(c.failed.is_empty());
        assert!(!dead.exists());
        for kept in [own.path(), &own_unlocked, &folder, &user] {
            assert!(kept.exists(), "{}", kept.display());
        }
    }
}
