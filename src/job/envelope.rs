//! The envelope every output file shares: its name `<stem>.<kind>.ron`, its header comment
//! (ending, in a batch, with the options fingerprint line `// options FINGERPRINT`), its
//! `kind` tag ([`FileKind`]), part name and geometry hash; and the check that a part's name
//! is its file's stem.

use std::path::{Path, PathBuf};

use crate::action::kind::FileKind;
use crate::geometry::polygon::Part;

/// The output file's name of the part file stem `stem` and `kind`: `<stem>.<kind>.ron`.
///
/// # Examples
///
/// ```
/// use pushplan::action::{FileKind, PlanKind};
/// use pushplan::job::envelope::file_name;
///
/// assert_eq!(file_name("gear", FileKind::Plan(PlanKind::PushGrasp)), "gear.push-grasp.ron");
/// assert_eq!(file_name("gear", FileKind::Fences), "gear.fences.ron");
/// ```
pub fn file_name(stem: &str, kind: FileKind) -> String {
    format!("{stem}.{}.ron", kind.name())
}

/// The stem of a part file (its output name).
pub fn stem(part_file: &Path) -> String {
    part_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The header of a file whose header text is `header`, with the options line
/// `options FINGERPRINT` appended (each line becomes a `// ` comment when written).
pub fn with_fingerprint(header: &str, fingerprint: &str) -> String {
    format!("{}\noptions {fingerprint}", header.trim_end())
}

/// Whether a generated file's `text` states `fingerprint` in its header: a line
/// `// options FINGERPRINT`.
///
/// # Examples
///
/// ```
/// use pushplan::job::envelope::states_fingerprint;
///
/// assert!(states_fingerprint("// made\n// options 00ff\n(kind: push)", "00ff"));
/// assert!(!states_fingerprint("// options 00fe\n", "00ff"));
/// ```
pub fn states_fingerprint(text: &str, fingerprint: &str) -> bool {
    let want = format!("// options {fingerprint}");
    text.lines().any(|l| l.trim_end() == want)
}

/// Whether a file's stated envelope is the one `part` gives for `kind`: the same kind tag,
/// part name and geometry hash.
pub fn same_envelope(
    (kind, name, hash): (FileKind, &str, &str),
    want: FileKind,
    part: &Part,
) -> bool {
    kind == want && name == part.name() && hash == part.geometry_hash()
}

/// A part whose name differs from its file's stem (which names its output files, and
/// which `pushplan verify` looks the part up by).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: the part's name {name:?} differs from the file name {stem:?}", path = path.display())]
pub struct NameMismatch {
    /// The part file.
    pub path: PathBuf,
    /// The part's name.
    pub name: String,
    /// The file's stem.
    pub stem: String,
}

impl NameMismatch {
    /// The message naming the part file's field: `PATH: field `name`: …`.
    pub fn field_message(&self) -> String {
        format!(
            "{}: field `name`: the part's name {:?} differs from the file name {:?}",
            self.path.display(),
            self.name,
            self.stem
        )
    }
}

/// Checks that `part`, read from `path`, is named like the file's stem.
///
/// # Errors
///
/// [`NameMismatch`] when it is not.
pub fn check_part_name(path: &Path, part: &Part) -> Result<(), NameMismatch> {
    let stem = stem(path);
    if part.name() == stem {
        return Ok(());
    }
    Err(NameMismatch {
        path: path.to_path_buf(),
        name: part.name().to_string(),
        stem,
    })
}
