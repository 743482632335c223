//! Where the part of a strategy file or design is, when none is given: [`part_path`] of
//! the file's part name, which must be a part name ([`is_part_name`]).

use std::path::{Path, PathBuf};

use crate::job::error::VerifyFileError;

/// Whether the field `part` of a file, `name`, is a part name: a file stem in `parts/`,
/// so that the default lookup `parts/<name>.ron` ([`part_path`]) stays in `parts/` — not
/// empty, `.` or `..`, not absolute, without a path separator.
///
/// # Examples
///
/// ```
/// use pushplan::job::part_path::is_part_name;
///
/// assert!(is_part_name("rectangle"));
/// for bad in ["", ".", "..", "/etc/passwd", "../x", "a/b", "a\\b"] {
///     assert!(!is_part_name(bad), "{bad:?}");
/// }
/// ```
pub fn is_part_name(name: &str) -> bool {
    use std::path::Component;
    let mut components = Path::new(name).components();
    let single = matches!(
        (components.next(), components.next()),
        (Some(Component::Normal(_)), None)
    );
    single && !name.contains(['/', '\\'])
}

/// The part file of a strategy file or design `file` made for the part `name`, when none
/// is given: `parts/<name>.ron` in the folder above the file's folder (the layout of
/// `parts/` beside `strategies/`, [`crate::verify::default_part_path`]), or, when that
/// does not exist, `parts/<name>.ron` in the current directory (a file written elsewhere,
/// e.g. `-o /tmp/design.ron`, from the folder holding `parts/`).
pub fn part_path(file: &Path, name: &str) -> PathBuf {
    let beside = crate::verify::default_part_path(file, name);
    if beside.exists() {
        return beside;
    }
    let here = Path::new("parts").join(format!("{name}.ron"));
    if here.is_file() {
        here
    } else {
        beside
    }
}

/// The part file of `file`, whose field `part` is `name`: `part` when given, else
/// [`part_path`] of a valid part name.
pub(crate) fn find_part(
    file: &Path,
    name: &str,
    part: Option<&Path>,
) -> Result<PathBuf, VerifyFileError> {
    match part {
        Some(p) => Ok(p.to_path_buf()),
        None if is_part_name(name) => Ok(part_path(file, name)),
        None => Err(VerifyFileError::NotAPartName {
            file: file.to_path_buf(),
            name: name.to_string(),
        }),
    }
}
