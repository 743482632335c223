//! `pushplan verify FILE`: which kind of file it is ([`file_kind`], from the file's own
//! `kind` tag; [`is_design_file`]), where its part is ([`part_path`]), the checks of a
//! strategy file ([`check_plan_file`]) and of a fence design ([`check_design_file`]), and
//! the reports `--json` prints for them ([`PlanVerification`], [`DesignVerification`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::evidence::{Evidence, EvidenceCheck};
use crate::fences::file::DesignFileError;
use crate::fences::FenceDesign;
use crate::io::dxf::DxfOptions;
use crate::io::error::PartFileError;
use crate::plan::error::PlanError;
use crate::plan::{PlanKind, StrategyFile};
use crate::strategy::StrategyFileError;
use crate::tol::Tolerances;
use crate::verify::fences::DesignMismatch;
use crate::verify::{verify_strategy, FieldMismatch, StrategyCheck};

use super::JsonReport;

/// The `kind` tag of a fence design file ([`FenceDesign::kind`]).
pub const FENCES_KIND: &str = "fences";

/// What a file to verify holds, by its `kind` tag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A strategy file (`kind: push`, `squeeze`, `push_grasp`).
    Plan(PlanKind),
    /// A fence design (`kind: "fences"`).
    Fences,
}

/// The kind of the strategy file or fence design whose RON text is `text`, read from its
/// `kind` field alone (every other field is skipped); `None` when the text has no `kind`
/// field that names one.
///
/// # Examples
///
/// ```
/// use pushplan::plan::PlanKind;
/// use pushplan::report::verify::{file_kind, FileKind};
///
/// let plan = std::fs::read_to_string("strategies/rectangle.push.ron").unwrap();
/// assert_eq!(file_kind(&plan), Some(FileKind::Plan(PlanKind::Push)));
/// let design = std::fs::read_to_string("strategies/rectangle.fences.ron").unwrap();
/// assert_eq!(file_kind(&design), Some(FileKind::Fences));
/// assert_eq!(file_kind("(part: \"x\")"), None);
/// ```
pub fn file_kind(text: &str) -> Option<FileKind> {
    #[derive(Deserialize)]
    struct PlanTag {
        kind: PlanKind,
    }
    #[derive(Deserialize)]
    struct DesignTag {
        kind: String,
    }
    if let Ok(t) = ron::from_str::<PlanTag>(text) {
        return Some(FileKind::Plan(t.kind));
    }
    match ron::from_str::<DesignTag>(text) {
        Ok(t) if t.kind == FENCES_KIND => Some(FileKind::Fences),
        _ => None,
    }
}

/// Whether the field `part` of a file, `name`, is a part name: a file stem in `parts/`,
/// so that the default lookup `parts/<name>.ron` ([`part_path`]) stays in `parts/` — not
/// empty, `.` or `..`, not absolute, without a path separator.
///
/// # Examples
///
/// ```
/// use pushplan::report::verify::is_part_name;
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

/// Whether `file` is a fence design: by its `kind` tag ([`file_kind`]), or, when the tag
/// cannot be read (an unreadable or malformed file), by its name (`*.fences.ron`), so that
/// the reader of the kind it claims to be reports what is wrong with it.
pub fn is_design_file(file: &Path) -> bool {
    let tag = std::fs::read_to_string(file)
        .ok()
        .and_then(|text| file_kind(&text));
    match tag {
        Some(FileKind::Fences) => true,
        Some(FileKind::Plan(_)) => false,
        None => file
            .file_name()
            .is_some_and(|n| n.to_string_lossy().ends_with(".fences.ron")),
    }
}

/// Why a file could not be checked. (What a check finds — a plan that does not orient the
/// part, a stated field that differs — is its outcome, not an error.)
#[derive(Debug, thiserror::Error)]
pub enum VerifyFileError {
    /// The strategy file could not be read or is not one.
    #[error(transparent)]
    ReadPlan(#[from] StrategyFileError),
    /// The design file could not be read or is not one.
    #[error(transparent)]
    ReadDesign(#[from] DesignFileError),
    /// The strategy file does not state a valid plan.
    #[error("{}: {error}", file.display())]
    InvalidPlan {
        /// The strategy file.
        file: PathBuf,
        /// What is wrong with it.
        error: PlanError,
    },
    /// No part file was given and the file's field `part` is not a part name
    /// ([`is_part_name`]).
    #[error("{}: field `part`: {name:?} is not a part name", file.display())]
    NotAPartName {
        /// The strategy or design file.
        file: PathBuf,
        /// Its field `part`.
        name: String,
    },
    /// The part file could not be loaded.
    #[error(transparent)]
    Part(#[from] PartFileError),
    /// The part's geometry is not the one the file was made for.
    #[error(
        "{}: geometry hash differs: the file was made for geometry {planned} but {} has \
         {found}",
        file.display(),
        part.display()
    )]
    GeometryMismatch {
        /// The strategy or design file.
        file: PathBuf,
        /// The part file.
        part: PathBuf,
        /// The hash the file states.
        planned: String,
        /// The part's hash.
        found: String,
    },
    /// The replay failed.
    #[error("{}: {error}", file.display())]
    Replay {
        /// The strategy file.
        file: PathBuf,
        /// Why.
        error: PlanError,
    },
    /// The file's simulated evidence cannot be recomputed (it asks for too many runs).
    #[error("{}: {message}", file.display())]
    Evidence {
        /// The strategy file.
        file: PathBuf,
        /// Why, naming the field.
        message: String,
    },
}

/// The part file of `file`, whose field `part` is `name`: `part` when given, else
/// [`part_path`] of a valid part name.
fn find_part(file: &Path, name: &str, part: Option<&Path>) -> Result<PathBuf, VerifyFileError> {
    match part {
        Some(p) => Ok(p.to_path_buf()),
        None if is_part_name(name) => Ok(part_path(file, name)),
        None => Err(VerifyFileError::NotAPartName {
            file: file.to_path_buf(),
            name: name.to_string(),
        }),
    }
}

/// A strategy file replayed on its part: what `pushplan verify PLAN.ron` reports.
#[derive(Debug, Clone)]
pub struct PlanFileCheck {
    /// The strategy file, as read.
    pub file: StrategyFile,
    /// The part file it was replayed on.
    pub part_path: PathBuf,
    /// The replay and every stated field that differs.
    pub check: StrategyCheck,
    /// The file's simulated evidence against the one recomputed from its seed, when the
    /// file has evidence.
    pub evidence: Option<EvidenceCheck>,
}

impl PlanFileCheck {
    /// Whether the file verifies ([`verified`]).
    pub fn is_verified(&self) -> bool {
        verified(&self.check, self.evidence.as_ref())
    }

    /// The `--json` report, for the strategy file `plan` as it was given.
    pub fn report(&self, plan: &Path) -> PlanVerification {
        PlanVerification::new(
            plan,
            &self.part_path,
            &self.file,
            &self.check,
            self.evidence.as_ref(),
        )
    }
}

/// Reads the strategy file `path`, loads its part (`part`, else [`part_path`] of the
/// file's part name; DXF with `dxf`), replays it and recomputes every stated field
/// ([`verify_strategy`]) and its simulated evidence ([`crate::evidence::check`]).
///
/// # Errors
///
/// [`VerifyFileError`]: the file unreadable or not a plan, no usable part name, the part
/// unreadable or of another geometry, a replay or evidence that cannot be computed.
///
/// # Examples
///
/// ```
/// use pushplan::report::verify::check_plan_file;
///
/// let path = std::path::Path::new("strategies/rectangle.squeeze.ron");
/// let c = check_plan_file(path, None, &Default::default(), &Default::default()).unwrap();
/// assert!(c.is_verified());
/// assert!(c.part_path.ends_with("parts/rectangle.ron"));
/// ```
pub fn check_plan_file(
    path: &Path,
    part: Option<&Path>,
    dxf: &DxfOptions,
    tol: &Tolerances,
) -> Result<PlanFileCheck, VerifyFileError> {
    let file = crate::strategy::read(path)?;
    let plan = file
        .to_plan()
        .map_err(|error| VerifyFileError::InvalidPlan {
            file: path.to_path_buf(),
            error,
        })?;
    let part_path = find_part(path, &file.part, part)?;
    let part = crate::io::load_part_opts(&part_path, tol, dxf)?;
    let check = match verify_strategy(&file, &part, tol) {
        Ok(c) => c,
        Err(PlanError::GeometryMismatch { planned, found }) => {
            return Err(VerifyFileError::GeometryMismatch {
                file: path.to_path_buf(),
                part: part_path,
                planned,
                found,
            })
        }
        Err(error) => {
            return Err(VerifyFileError::Replay {
                file: path.to_path_buf(),
                error,
            })
        }
    };
    // The simulated evidence, recomputed from the file's seed and runs.
    let evidence = match &file.evidence {
        Some(stated) => Some(crate::evidence::check(stated, &part, &plan, tol).map_err(
            |message| VerifyFileError::Evidence {
                file: path.to_path_buf(),
                message,
            },
        )?),
        None => None,
    };
    Ok(PlanFileCheck {
        file,
        part_path,
        check,
        evidence,
    })
}

/// A fence design checked on its part: what `pushplan verify DESIGN.ron` reports.
#[derive(Debug, Clone)]
pub struct DesignFileCheck {
    /// The design, as read.
    pub design: FenceDesign,
    /// The part file it was checked on.
    pub part_path: PathBuf,
    /// Every stated field that differs from what the part gives.
    pub mismatches: Vec<DesignMismatch>,
}

impl DesignFileCheck {
    /// Whether nothing differs.
    pub fn is_verified(&self) -> bool {
        self.mismatches.is_empty()
    }

    /// The `--json` report, for the design file `file` as it was given.
    pub fn report(&self, file: &Path) -> DesignVerification {
        DesignVerification::new(
            file,
            &self.part_path,
            self.design.clone(),
            self.mismatches.clone(),
        )
    }
}

/// Reads the design file `path`, loads its part (`part`, else [`part_path`] of the
/// design's part name; DXF with the default options) and recomputes every stated field
/// ([`crate::verify::fences::verify_design`], the simulation rerun with its seed).
///
/// # Errors
///
/// [`VerifyFileError`]: the file unreadable or not a design, no usable part name, the part
/// unreadable or of another geometry.
///
/// # Examples
///
/// ```
/// use pushplan::report::verify::check_design_file;
///
/// let path = std::path::Path::new("strategies/square.fences.ron");
/// let c = check_design_file(path, None, &Default::default()).unwrap();
/// assert!(c.is_verified());
/// ```
pub fn check_design_file(
    path: &Path,
    part: Option<&Path>,
    tol: &Tolerances,
) -> Result<DesignFileCheck, VerifyFileError> {
    let design = crate::fences::file::read(path)?;
    let part_path = find_part(path, &design.part, part)?;
    let part = crate::io::load_part_with(&part_path, tol)?;
    if design.part_hash != part.geometry_hash() {
        return Err(VerifyFileError::GeometryMismatch {
            file: path.to_path_buf(),
            part: part_path,
            planned: design.part_hash.clone(),
            found: part.geometry_hash(),
        });
    }
    let mismatches = crate::verify::fences::verify_design(&part, &design, tol);
    Ok(DesignFileCheck {
        design,
        part_path,
        mismatches,
    })
}

/// What `pushplan verify PLAN.ron --json` prints: the exact replay of a strategy file,
/// every stated field that differs, and its simulated evidence recomputed. Keys sorted
/// ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct PlanVerification {
    /// The strategy file, as given.
    pub plan: String,
    /// The part file it was replayed on.
    pub part: String,
    /// The part's name, as the file states it.
    pub part_name: String,
    /// The plan kind.
    pub kind: PlanKind,
    /// The number of steps.
    pub steps: usize,
    /// Whether the plan orients the part, every stated field is what the part gives and
    /// the evidence (if any) matches and holds.
    pub verified: bool,
    /// Initial orientation classes replayed.
    pub classes_checked: usize,
    /// Initial world orientations at unstable equilibria, degrees.
    pub unstable_equilibria_deg: Vec<f64>,
    /// Distinct final orientations modulo the period, degrees.
    pub final_orientations_deg: Vec<f64>,
    /// The period of the function, degrees.
    pub period_deg: f64,
    /// The smallest distance to a breakpoint after the first step, degrees (`null` for a
    /// one-step plan).
    pub min_margin_deg: Option<f64>,
    /// The classes of initial orientations that meet a breakpoint.
    pub failures: Vec<FailedClass>,
    /// Every stated field that differs from what the part gives.
    pub mismatches: Vec<FieldMismatch>,
    /// The file's simulated evidence against the one recomputed from its seed (`null`:
    /// the file has none).
    pub evidence: Option<EvidenceComparison>,
}

impl JsonReport for PlanVerification {
    const SORTED_KEYS: bool = true;
}

/// A class of initial orientations that meets a breakpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FailedClass {
    /// Its initial world orientations `[from, to]`, degrees.
    pub initial_deg: [f64; 2],
    /// The step (from 0) whose action meets the breakpoint.
    pub step: usize,
}

/// A file's simulated evidence against the one recomputed from its seed and runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvidenceComparison {
    /// What the file states.
    pub stated: Evidence,
    /// What the simulator gives now.
    pub recomputed: Evidence,
    /// Whether the two are the same ([`EvidenceCheck::matches`]).
    pub matches: bool,
    /// Whether the recomputed evidence holds ([`Evidence::holds`]).
    pub holds: bool,
}

impl From<&EvidenceCheck> for EvidenceComparison {
    fn from(e: &EvidenceCheck) -> Self {
        Self {
            stated: e.stated.clone(),
            recomputed: e.recomputed.clone(),
            matches: e.matches(),
            holds: e.recomputed.holds(),
        }
    }
}

impl PlanVerification {
    /// The report of `check` (the replay of `file` on the part of `part_path`) for the
    /// strategy file `plan_path`, with the evidence comparison when the file has evidence.
    pub fn new(
        plan_path: &Path,
        part_path: &Path,
        file: &StrategyFile,
        check: &StrategyCheck,
        evidence: Option<&EvidenceCheck>,
    ) -> Self {
        let deg = |v: &[f64]| v.iter().map(|t| t.to_degrees()).collect::<Vec<_>>();
        let report = &check.report;
        Self {
            plan: plan_path.display().to_string(),
            part: part_path.display().to_string(),
            part_name: file.part.clone(),
            kind: file.kind,
            steps: file.steps.len(),
            verified: verified(check, evidence),
            classes_checked: report.classes_checked,
            unstable_equilibria_deg: deg(&report.unstable_equilibria),
            final_orientations_deg: deg(&report.final_orientations),
            period_deg: report.period.to_degrees(),
            min_margin_deg: report.min_margin.map(f64::to_degrees),
            failures: report
                .failures
                .iter()
                .map(|c| FailedClass {
                    initial_deg: [c.initial.0.to_degrees(), c.initial.1.to_degrees()],
                    step: c.step,
                })
                .collect(),
            mismatches: check.mismatches.clone(),
            evidence: evidence.map(EvidenceComparison::from),
        }
    }
}

/// Whether a strategy file verifies: the replay orients the part, every stated field is
/// what the part gives, and its evidence, if any, matches the file and holds.
pub fn verified(check: &StrategyCheck, evidence: Option<&EvidenceCheck>) -> bool {
    check.is_verified() && evidence.is_none_or(|e| e.matches() && e.recomputed.holds())
}

/// What `pushplan verify DESIGN.ron --json` prints for a fence design: every stated field
/// that differs from what the part gives (the simulation rerun with its seed). Keys sorted
/// ([`JsonReport::SORTED_KEYS`]).
#[derive(Debug, Clone, Serialize)]
pub struct DesignVerification {
    /// The design file, as given.
    pub file: String,
    /// The part file it was checked on.
    pub part: String,
    /// Always `"fences"`.
    pub kind: &'static str,
    /// Whether every stated field is what the part gives.
    pub verified: bool,
    /// The fields that differ.
    pub mismatches: Vec<DesignMismatch>,
    /// The design, as the file states it.
    pub design: FenceDesign,
}

impl JsonReport for DesignVerification {
    const SORTED_KEYS: bool = true;
}

impl DesignVerification {
    /// The report of the design `design` of the file `file`, checked on the part of
    /// `part` with `mismatches` ([`crate::verify::fences::verify_design`]).
    pub fn new(
        file: &Path,
        part: &Path,
        design: FenceDesign,
        mismatches: Vec<DesignMismatch>,
    ) -> Self {
        Self {
            file: file.display().to_string(),
            part: part.display().to_string(),
            kind: FENCES_KIND,
            verified: mismatches.is_empty(),
            mismatches,
            design,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            file_kind("(part: \"a\", kind: \"fences\", fences: [(side: left)])"),
            Some(FileKind::Fences)
        );
        assert_eq!(file_kind("(kind: \"grasp\")"), None);
        assert_eq!(file_kind("(kind: wobble)"), None);
        assert_eq!(file_kind("not ron"), None);
    }

    #[test]
    fn a_file_of_another_part_is_a_geometry_mismatch() {
        let tol = Tolerances::default();
        let plan = Path::new("strategies/rectangle.push.ron");
        let square = Path::new("parts/square.ron");
        let e = check_plan_file(plan, Some(square), &DxfOptions::default(), &tol).unwrap_err();
        assert!(
            matches!(&e, VerifyFileError::GeometryMismatch { part, .. } if part == square),
            "{e}"
        );
        let design = Path::new("strategies/rectangle.fences.ron");
        let e = check_design_file(design, Some(square), &tol).unwrap_err();
        assert!(matches!(e, VerifyFileError::GeometryMismatch { .. }), "{e}");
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
        let e = check_plan_file(&file, None, &DxfOptions::default(), &Tolerances::default())
            .unwrap_err();
        assert!(
            matches!(&e, VerifyFileError::NotAPartName { name, .. } if name == "../square"),
            "{e}"
        );
    }

    #[test]
    fn a_design_verifies_when_nothing_differs() {
        let design =
            crate::fences::file::read("strategies/square.fences.ron").expect("a design file");
        let r = DesignVerification::new(
            Path::new("d.ron"),
            Path::new("parts/square.ron"),
            design,
            Vec::new(),
        );
        assert!(r.verified);
        let v: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        assert_eq!(v["kind"], "fences");
        assert_eq!(v["design"]["part"], "square");
    }
}
