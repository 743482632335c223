//! `pushplan verify FILE` through the jobs: the file's kind from its own `kind` tag
//! ([`file_kind`]), then the check of that kind's job ([`check_file`]:
//! [`check_plan_file`] or [`check_design_file`]).

use std::path::Path;

use serde::Deserialize;

use crate::action::kind::FileKind;
use crate::io::dxf::DxfOptions;
use crate::job::error::VerifyFileError;
use crate::job::fences::{check_design_file, DesignFileCheck};
use crate::job::plans::{check_plan_file, PlanFileCheck};
use crate::tol::Tolerances;

/// The kind of the output file whose RON text is `text`, read from its `kind` field alone
/// (every other field is skipped; an older design's string tag `"fences"` too); `None`
/// when the text has no `kind` field that names one.
///
/// # Examples
///
/// ```
/// use pushplan::action::FileKind;
/// use pushplan::job::verify::file_kind;
/// use pushplan::plan::PlanKind;
///
/// let plan = std::fs::read_to_string("strategies/rectangle.push.ron").unwrap();
/// assert_eq!(file_kind(&plan), Some(FileKind::Plan(PlanKind::Push)));
/// let design = std::fs::read_to_string("strategies/rectangle.fences.ron").unwrap();
/// assert_eq!(file_kind(&design), Some(FileKind::Fences));
/// assert_eq!(file_kind("(part: \"x\")"), None);
/// ```
pub fn file_kind(text: &str) -> Option<FileKind> {
    #[derive(Deserialize)]
    struct Tag {
        kind: FileKind,
    }
    #[derive(Deserialize)]
    struct OldDesignTag {
        kind: String,
    }
    if let Ok(t) = ron::from_str::<Tag>(text) {
        return Some(t.kind);
    }
    match ron::from_str::<OldDesignTag>(text) {
        Ok(t) if t.kind == FileKind::Fences.tag() => Some(FileKind::Fences),
        _ => None,
    }
}

/// The kind of the file `file`: by its `kind` tag ([`file_kind`]), or, when the tag cannot
/// be read (an unreadable or malformed file), by its name (`*.KIND.ron`, a strategy file
/// when none matches), so that the reader of the kind it claims to be reports what is
/// wrong with it.
pub fn kind_of_file(file: &Path) -> FileKind {
    let tag = crate::fsutil::read_input_text(file)
        .ok()
        .and_then(|text| file_kind(&text));
    tag.unwrap_or_else(|| {
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        FileKind::ALL
            .into_iter()
            .find(|k| name.ends_with(&format!(".{}.ron", k.name())))
            .unwrap_or(FileKind::Plan(crate::plan::PlanKind::Push))
    })
}

/// A file checked on its part by its kind's job.
#[derive(Debug, Clone)]
pub enum FileCheck {
    /// A strategy file replayed ([`check_plan_file`]).
    Plan(Box<PlanFileCheck>),
    /// A fence design recomputed ([`check_design_file`]).
    Design(Box<DesignFileCheck>),
}

impl FileCheck {
    /// Whether the file verifies.
    pub fn is_verified(&self) -> bool {
        match self {
            FileCheck::Plan(c) => c.is_verified(),
            FileCheck::Design(c) => c.is_verified(),
        }
    }
}

/// Checks the file `path` with the job of its kind ([`kind_of_file`]): a strategy file
/// with [`check_plan_file`] (`dxf` for a DXF part), a fence design with
/// [`check_design_file`]. `part` is the part file, else
/// [`part_path`](crate::job::part_path::part_path) of the file's part name.
///
/// # Errors
///
/// [`VerifyFileError`] of that check.
///
/// # Examples
///
/// ```
/// use pushplan::job::verify::{check_file, FileCheck};
///
/// let c = check_file("strategies/square.fences.ron".as_ref(), None, &Default::default(), &Default::default()).unwrap();
/// assert!(matches!(c, FileCheck::Design(_)) && c.is_verified());
/// ```
pub fn check_file(
    path: &Path,
    part: Option<&Path>,
    dxf: &DxfOptions,
    tol: &Tolerances,
) -> Result<FileCheck, VerifyFileError> {
    check_as(kind_of_file(path), path, part, dxf, tol)
}

/// [`check_file`] for a caller that has read the file's kind already ([`kind_of_file`]),
/// so the file is not read for it again.
///
/// # Errors
///
/// [`VerifyFileError`] of that kind's check.
pub fn check_as(
    kind: FileKind,
    path: &Path,
    part: Option<&Path>,
    dxf: &DxfOptions,
    tol: &Tolerances,
) -> Result<FileCheck, VerifyFileError> {
    match kind {
        FileKind::Plan(_) => {
            check_plan_file(path, part, dxf, tol).map(|c| FileCheck::Plan(Box::new(c)))
        }
        FileKind::Fences => {
            check_design_file(path, part, tol).map(|c| FileCheck::Design(Box::new(c)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::PlanKind;

    #[test]
    fn the_kind_tag_names_the_file_kind_wherever_it_stands() {
        assert_eq!(
            file_kind("// c\n(part: \"a\", kind: squeeze, steps: [])"),
            Some(FileKind::Plan(PlanKind::Squeeze))
        );
        assert_eq!(
            file_kind("(kind: push_grasp)"),
            Some(FileKind::Plan(PlanKind::PushGrasp))
        );
        assert_eq!(
            file_kind("(part: \"a\", kind: fences, fences: [(side: left)])"),
            Some(FileKind::Fences)
        );
        assert_eq!(
            file_kind("(part: \"a\", kind: \"fences\", fences: [(side: left)])"),
            Some(FileKind::Fences)
        );
        assert_eq!(file_kind("(kind: \"grasp\")"), None);
        assert_eq!(file_kind("(kind: wobble)"), None);
        assert_eq!(file_kind("not ron"), None);
    }

    #[test]
    fn an_untagged_file_is_of_the_kind_its_name_says() {
        let dir = tempfile::tempdir().unwrap();
        let design = dir.path().join("x.fences.ron");
        std::fs::write(&design, "(").unwrap();
        assert_eq!(kind_of_file(&design), FileKind::Fences);
        let grasp = dir.path().join("x.push-grasp.ron");
        assert_eq!(kind_of_file(&grasp), FileKind::Plan(PlanKind::PushGrasp));
        assert_eq!(
            kind_of_file(&dir.path().join("x.ron")),
            FileKind::Plan(PlanKind::Push)
        );
    }

    #[test]
    fn a_file_of_another_part_is_a_geometry_mismatch() {
        let tol = Tolerances::default();
        let square = Path::new("parts/square.ron");
        for file in [
            "strategies/rectangle.push.ron",
            "strategies/rectangle.fences.ron",
        ] {
            let e = check_file(Path::new(file), Some(square), &DxfOptions::default(), &tol)
                .unwrap_err();
            assert!(
                matches!(&e, VerifyFileError::GeometryMismatch { part, .. } if part == square),
                "{e}"
            );
        }
    }

    #[test]
    fn a_path_for_a_part_name_is_no_part_name() {
        let dir = tempfile::tempdir().unwrap();
        let text = std::fs::read_to_string("strategies/square.push.ron").unwrap();
        let file = dir.path().join("x.push.ron");
        std::fs::write(
            &file,
            text.replace("part: \"square\"", "part: \"../square\""),
        )
        .unwrap();
        let e =
            check_file(&file, None, &DxfOptions::default(), &Tolerances::default()).unwrap_err();
        assert!(
            matches!(&e, VerifyFileError::NotAPartName { name, .. } if name == "../square"),
            "{e}"
        );
    }
}
