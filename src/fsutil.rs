//! File-system helpers: reading an input file (a regular file, up to a size limit), atomic
//! writes, and writes to an output path that may be a device, a FIFO or a symlink.

use std::io::{Read, Write};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// The default limit on the size of an input file (part, DXF, strategy, design, report):
/// 64 MiB, far above any part or plan (the 1,000-vertex blob's part file is 40 kB), and
/// small enough that a wrong path is refused before it fills the memory.
pub const DEFAULT_INPUT_LIMIT: u64 = 64 << 20;

static INPUT_LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_INPUT_LIMIT);

/// Sets the size limit of [`read_input`] for the process (the command line's
/// `--max-input-size`).
pub fn set_input_limit(bytes: u64) {
    INPUT_LIMIT.store(bytes, Ordering::Relaxed);
}

/// The size limit of [`read_input`] (bytes).
pub fn input_limit() -> u64 {
    INPUT_LIMIT.load(Ordering::Relaxed)
}

/// Reads an input file: only a regular file (a symlink to one is followed), of at most
/// [`input_limit`] bytes.
///
/// # Errors
///
/// An [`std::io::Error`] of kind [`std::io::ErrorKind::InvalidInput`] for a FIFO, a device,
/// a socket or a directory (a FIFO would block the reader for ever, `/dev/zero` fill the
/// memory), of kind [`std::io::ErrorKind::FileTooLarge`] for a file above the limit (or one
/// that grows past it while read), or the error of opening or reading it.
///
/// # Examples
///
/// ```
/// let text = pushplan::fsutil::read_input("parts/square.ron".as_ref())?;
/// assert!(text.starts_with(b"//"));
/// let dir = pushplan::fsutil::read_input("parts".as_ref()).unwrap_err();
/// assert_eq!(dir.kind(), std::io::ErrorKind::InvalidInput);
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    let limit = input_limit();
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, a device or a socket)"
        };
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, what));
    }
    let too_large = |n: u64| {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!(
                "{n} bytes or more, above the input limit of {limit} bytes (raise it with \
                 --max-input-size)"
            ),
        )
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read_input`] as UTF-8 text.
///
/// # Errors
///
/// As [`read_input`], and [`std::io::ErrorKind::InvalidData`] for a file that is not UTF-8.
pub fn read_input_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_input(path)?)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}

/// Whether `a` and `b` name the same existing file (through links, other spellings and hard
/// links: the same device and inode on Unix, the same canonical path elsewhere). `false`
/// when either does not exist.
///
/// # Examples
///
/// ```
/// use std::path::Path;
/// use pushplan::fsutil::same_file;
/// assert!(same_file(Path::new("parts/square.ron"), Path::new("parts/../parts/square.ron")));
/// assert!(!same_file(Path::new("parts/square.ron"), Path::new("parts/rectangle.ron")));
/// assert!(!same_file(Path::new("parts/square.ron"), Path::new("no/such/file")));
/// ```
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (file_id(a), file_id(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

/// The identity of an existing file or folder: its device and inode on Unix, its canonical
/// path elsewhere; `None` when it does not exist.
pub fn file_id(path: &Path) -> Option<FileId> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path)
            .ok()
            .map(|m| FileId::Inode(m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(path).ok().map(FileId::Path)
    }
}

/// What [`file_id`] returns.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum FileId {
    /// Device and inode.
    Inode(u64, u64),
    /// Canonical path.
    Path(std::path::PathBuf),
}

/// The temporary file an output is written to in `dir` before it is renamed into place:
/// `.pushplan.PID@HOST.XXXXXX.tmp`, locked while it lives, so that a later batch can tell
/// a dead writer's file from a live one's ([`crate::temporary`]), with the permissions
/// [`std::fs::File::create`] would give the file (read-write for everyone, less the
/// umask), not a temporary file's owner-only ones, so that every output of a run (plans,
/// designs, reports) gets the same mode.
///
/// # Errors
///
/// The error of [`crate::temporary::create_in`].
pub fn output_temporary_in(dir: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    crate::temporary::create_in(dir, crate::temporary::Temporary::Output)
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same folder, synced,
/// then renamed into place, so that `path` is never left half-written and a reader sees
/// either the old content or the new.
///
/// A new file gets the permissions [`std::fs::File::create`] would give it (read-write for
/// everyone, less the process's umask), not the owner-only ones of a temporary file.
///
/// # Errors
///
/// An [`std::io::Error`] of kind [`std::io::ErrorKind::InvalidInput`] if `path` has no file
/// name (`..`, `/`), or the error of creating, writing, syncing or renaming the temporary
/// file, which is then removed.
///
/// # Examples
///
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("out.txt");
/// pushplan::fsutil::write_atomically(&path, b"first")?;
/// pushplan::fsutil::write_atomically(&path, b"second")?;
/// assert_eq!(std::fs::read_to_string(&path)?, "second");
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if path.file_name().is_none() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{} is not a file name", path.display()),
        ));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = output_temporary_in(dir).map_err(without_temporary_path)?;
    // Through the `File`: `NamedTempFile`'s own `Write` names the temporary file in errors.
    tmp.as_file_mut().write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Writes `bytes` to the output path `path` without ever replacing what is not a regular
/// file:
///
/// - a missing path or a regular file is written atomically ([`write_atomically`]);
/// - a symlink, a character device (`/dev/null`, `/dev/stdout`), a FIFO or a socket is
///   opened for writing and written *through*: a symlink stays a symlink and its target
///   gets the content, a device stays a device;
/// - a directory (or a symlink to one) is an error.
///
/// # Errors
///
/// An [`std::io::Error`] of kind [`std::io::ErrorKind::InvalidInput`] if `path` is a
/// directory or has no file name; otherwise the error of [`write_atomically`], or of
/// opening and writing the existing path.
///
/// # Examples
///
/// ```
/// let dir = tempfile::tempdir()?;
/// let target = dir.path().join("target.txt");
/// # #[cfg(unix)]
/// # {
/// let link = dir.path().join("link.txt");
/// std::os::unix::fs::symlink(&target, &link)?;
/// pushplan::fsutil::write_output(&link, b"through")?;
/// assert!(std::fs::symlink_metadata(&link)?.file_type().is_symlink());
/// assert_eq!(std::fs::read_to_string(&target)?, "through");
/// # }
/// pushplan::fsutil::write_output(std::path::Path::new("/dev/null"), b"nothing")?;
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_output(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let meta = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return write_atomically(path, bytes),
        Err(e) => return Err(e),
        Ok(m) => m,
    };
    if meta.is_file() {
        return write_atomically(path, bytes);
    }
    // Follow a symlink to see whether it ends at a folder (a dangling one is created).
    let is_dir = match std::fs::metadata(path) {
        Ok(m) => m.is_dir(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
        Err(e) => return Err(e),
    };
    if is_dir {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{} is a directory, not a file", path.display()),
        ));
    }
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .open(path)?;
    file.write_all(bytes)?;
    file.flush()
}

/// `e` without the " at path ..." that `tempfile` appends to an error of creating the
/// temporary file: its random name means nothing to the caller, who names `path` instead
/// (as for an error of [`std::fs::File::create`]).
fn without_temporary_path(e: std::io::Error) -> std::io::Error {
    let text = e.to_string();
    match (e.get_ref(), text.rsplit_once(" at path ")) {
        (Some(_), Some((message, _))) => std::io::Error::new(e.kind(), message.to_string()),
        _ => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.ron");
        write_atomically(&path, b"old").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.ron")]);
    }

    #[test]
    fn a_path_without_file_name_is_invalid_input() {
        let e = write_atomically(Path::new("/"), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        assert_eq!(e.to_string(), "/ is not a file name");
    }

    #[test]
    fn an_error_names_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomically(&dir.path().join("missing/a.ron"), b"x").unwrap_err();
        let plain = std::fs::File::create(dir.path().join("missing/b.ron")).unwrap_err();
        assert_eq!(e.kind(), plain.kind());
        assert_eq!(e.to_string(), plain.to_string());
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_is_readable_by_others_as_with_file_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let created = dir.path().join("created");
        std::fs::File::create(&created).unwrap();
        let written = dir.path().join("written");
        write_atomically(&written, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&written), mode(&created));
    }

    #[test]
    fn write_output_replaces_a_regular_file_atomically() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.ron");
        write_output(&path, b"old").unwrap();
        write_output(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
    }

    #[test]
    fn write_output_refuses_a_directory() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_output(dir.path(), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        assert!(e.to_string().ends_with("is a directory, not a file"), "{e}");
        assert!(dir.path().is_dir());
    }

    #[cfg(unix)]
    #[test]
    fn write_output_writes_through_a_symlink() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target");
        std::fs::write(&target, b"old content that is longer").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_output(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
    }

    #[cfg(unix)]
    #[test]
    fn write_output_keeps_a_character_device() {
        use std::os::unix::fs::FileTypeExt;
        write_output(Path::new("/dev/null"), b"x").unwrap();
        let meta = std::fs::symlink_metadata("/dev/null").unwrap();
        assert!(meta.file_type().is_char_device());
    }
}
