//! The job of conveyor fence designs: [`FenceJob`]. It designs ([`FenceJob::plan`]: the
//! designer verifies each design by exact replay and a belt simulation before returning
//! it), writes the file's text ([`FenceJob::render`]), says whether a design file is current
//! ([`FenceJob::current`]) and checks a design file on its part ([`check_design_file`]).
//!
//! Fences are not a plan kind: a design needs a belt (width, fence angle limits, entry
//! lane; the module docs of [`crate::fences`] say why). A job has one belt for every part
//! (`pushplan batch --kinds fences`), or, for the catalog of `strategies/`, the catalog's
//! belt for each part ([`FenceJob::catalog`]).

use std::path::{Path, PathBuf};

use crate::action::kind::FileKind;
use crate::fences::catalog::{
    catalog_belt, CATALOG_SHALLOW_MIN_ANGLE_DEG, CATALOG_WIDE_MAX_ANGLE_DEG,
};
use crate::fences::file::{self, DesignFileError};
use crate::fences::{design, diameter, Belt, DesignOptions, FenceDesign, FenceError};
use crate::geometry::polygon::Part;
use crate::hash::stable_hash;
use crate::job::envelope::{same_envelope, states_fingerprint};
use crate::job::error::VerifyFileError;
use crate::job::part_path::find_part;
use crate::tol::{Tolerances, FENCE_ANGLE_LIMIT_SLACK_DEG};
use crate::verify::fences::DesignMismatch;

/// Fence designs: the belt and the designer's options.
#[derive(Debug, Clone, PartialEq)]
pub struct FenceJob {
    /// The belt every part is designed for (unused with `catalog_belt`).
    pub belt: Belt,
    /// The designer's options (build with `..DesignOptions::default()`).
    pub design: DesignOptions,
    /// The catalog's belt for each part instead ([`catalog_belt`]: its diameter times
    /// [`crate::fences::CATALOG_BELT_DIAMETERS`] wide), and, when that gives no design,
    /// fences of [`CATALOG_SHALLOW_MIN_ANGLE_DEG`]..[`CATALOG_WIDE_MAX_ANGLE_DEG`].
    pub catalog_belt: bool,
}

/// Why [`FenceJob::plan`] gives no design.
#[derive(Debug, thiserror::Error)]
pub enum DesignJobError {
    /// No design fits the belt (a normal outcome, like a part with no plan).
    #[error(
        "no fence design on a belt {width} wide{}: {reason}",
        shallow_min_angle_deg.map_or_else(String::new, |d| format!(" (nor with fences of {d}°..{CATALOG_WIDE_MAX_ANGLE_DEG}°)"))
    )]
    NoDesign {
        /// The belt's width.
        width: f64,
        /// The smallest fence angle tried again, degrees, when there was a second try.
        shallow_min_angle_deg: Option<f64>,
        /// The designer's reason (which says what would fit).
        reason: String,
    },
    /// The designer failed (the replay or the simulation refusing a design, a bad belt).
    #[error(transparent)]
    Design(FenceError),
}

impl DesignJobError {
    /// Whether this is the normal outcome "no design exists".
    pub fn is_no_design(&self) -> bool {
        matches!(self, DesignJobError::NoDesign { .. })
    }
}

impl FenceJob {
    /// A job on `belt` with the designer's default options.
    pub fn new(belt: Belt) -> Self {
        Self {
            belt,
            design: DesignOptions::default(),
            catalog_belt: false,
        }
    }

    /// The catalog's job (`strategies/`): each part on its catalog belt, default options.
    pub fn catalog() -> Self {
        Self {
            catalog_belt: true,
            ..Self::new(Belt::new(1.0))
        }
    }

    /// The tag of its files.
    pub fn file_kind(&self) -> FileKind {
        FileKind::Fences
    }

    /// The belt `part` is designed for.
    pub fn belt_for(&self, part: &Part) -> Belt {
        if self.catalog_belt {
            catalog_belt(diameter(part))
        } else {
            self.belt
        }
    }

    /// A fingerprint of everything that shapes a design file besides the part: the crate
    /// version, the belt, the designer's options and `loading` (the options the part files
    /// are read with, as text). A design file whose header states another is redone.
    pub fn fingerprint(&self, loading: &str) -> String {
        let text = format!(
            "pushplan {} fences {:?} {:?} {loading}",
            env!("CARGO_PKG_VERSION"),
            self.belt,
            self.design
        );
        format!("{:016x}", stable_hash(text.as_bytes()))
    }

    /// Designs the fences of `part` on its belt ([`FenceJob::belt_for`]).
    ///
    /// # Errors
    ///
    /// [`DesignJobError::NoDesign`] when no design fits (with the catalog's belt, on the
    /// shallow try too), [`DesignJobError::Design`] when the designer fails.
    pub fn plan(&self, part: &Part) -> Result<FenceDesign, DesignJobError> {
        let belt = self.belt_for(part);
        let reason = match design(part, &belt, &self.design) {
            Ok(d) => return Ok(d),
            Err(FenceError::Infeasible { reason }) => reason,
            Err(e) => return Err(DesignJobError::Design(e)),
        };
        if !self.catalog_belt {
            return Err(DesignJobError::NoDesign {
                width: belt.width,
                shallow_min_angle_deg: None,
                reason,
            });
        }
        let shallow = Belt {
            min_angle: CATALOG_SHALLOW_MIN_ANGLE_DEG.to_radians(),
            max_angle: CATALOG_WIDE_MAX_ANGLE_DEG.to_radians(),
            ..belt
        };
        match design(part, &shallow, &self.design) {
            Ok(d) => Ok(d),
            Err(FenceError::Infeasible { .. }) => Err(DesignJobError::NoDesign {
                width: belt.width,
                shallow_min_angle_deg: Some(CATALOG_SHALLOW_MIN_ANGLE_DEG),
                reason,
            }),
            Err(e) => Err(DesignJobError::Design(e)),
        }
    }

    /// The file's text: `header` as `// ` comments, then the RON ([`file::to_ron`]).
    ///
    /// # Errors
    ///
    /// [`DesignFileError::Serialize`] if RON fails.
    pub fn render(&self, design: &FenceDesign, header: &str) -> Result<String, DesignFileError> {
        file::to_ron(design, header)
    }

    /// The design of the file text `text` (read from `path`) when it is current for
    /// `part`: its header states `fingerprint`, and it is a design for the part's name and
    /// geometry hash on the job's belt (width, angle limits, lane).
    pub fn current(
        &self,
        text: &str,
        path: &Path,
        fingerprint: &str,
        part: &Part,
    ) -> Option<FenceDesign> {
        if !states_fingerprint(text, fingerprint) {
            return None;
        }
        let d = file::from_ron(text, &path.display().to_string()).ok()?;
        let belt = self.belt_for(part);
        let same_belt = d.belt_width == belt.width
            && d.entry == belt.lane(d.part_diameter)
            && (d.min_angle_deg - belt.min_angle.to_degrees()).abs() < FENCE_ANGLE_LIMIT_SLACK_DEG
            && (d.max_angle_deg - belt.max_angle.to_degrees()).abs() < FENCE_ANGLE_LIMIT_SLACK_DEG;
        let envelope = (d.kind, d.part.as_str(), d.geometry_hash.as_str());
        (same_envelope(envelope, FileKind::Fences, part) && same_belt).then_some(d)
    }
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
}

/// Reads the design file `path`, loads its part (`part`, else
/// [`part_path`](crate::job::part_path::part_path) of the design's part name; DXF with the
/// default options) and recomputes every stated field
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
/// use pushplan::job::fences::check_design_file;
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
    let design = file::read(path)?;
    let part_path = find_part(path, &design.part, part)?;
    let part = crate::io::load_part_with(&part_path, tol)?;
    if design.geometry_hash != part.geometry_hash() {
        return Err(VerifyFileError::GeometryMismatch {
            file: path.to_path_buf(),
            part: part_path,
            planned: design.geometry_hash.clone(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_design_file_is_current_only_with_its_fingerprint_part_and_belt() {
        let part = crate::io::load_part_with("parts/square.ron", &Tolerances::default()).unwrap();
        let job = FenceJob::new(Belt::new(12.0 * diameter(&part)));
        let d = job.plan(&part).unwrap();
        let text = job.render(&d, "h\noptions f1").unwrap();
        let path = Path::new("x.fences.ron");
        assert_eq!(job.current(&text, path, "f1", &part), Some(d.clone()));
        assert_eq!(job.current(&text, path, "f2", &part), None);
        let wider = FenceJob::new(Belt::new(13.0 * diameter(&part)));
        assert_eq!(wider.current(&text, path, "f1", &part), None);
        let other = text.replace(&part.geometry_hash(), "0000000000000000");
        assert_eq!(job.current(&other, path, "f1", &part), None);
    }

    #[test]
    fn a_belt_too_narrow_is_no_design_and_says_how_wide_it_was() {
        let part = crate::io::load_part_with("parts/square.ron", &Tolerances::default()).unwrap();
        let e = FenceJob::new(Belt::new(0.5 * diameter(&part)))
            .plan(&part)
            .unwrap_err();
        assert!(e.is_no_design(), "{e}");
        assert!(
            e.to_string().starts_with("no fence design on a belt "),
            "{e}"
        );
    }
}
