//! File-system helpers: atomic writes.

use std::io::Write;
use std::path::Path;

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
    let mut builder = tempfile::Builder::new();
    builder.prefix(".pushplan").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(without_temporary_path)?;
    // Through the `File`: `NamedTempFile`'s own `Write` names the temporary file in errors.
    tmp.as_file_mut().write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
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
}
