//! Fence designs in a catalog: one `NAME.fences.ron` per part of a folder, on a belt
//! [`CATALOG_BELT_DIAMETERS`] part diameters wide with the default angle limits and lane
//! (or, when those give no design, fences down to [`CATALOG_SHALLOW_MIN_ANGLE_DEG`]; each
//! file states the limits it used), kept current by `pushplan strategies` (and `--check`).

use std::path::{Path, PathBuf};

use crate::fences::belt::Belt;
use crate::fences::error::FenceError;
use crate::fences::file;
use crate::fences::options::DesignOptions;
use crate::fences::part::diameter;
use crate::fences::planner::design;
use crate::tol::Tolerances;

/// What became of one part.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FenceFileState {
    /// The file is what the part gives.
    UpToDate,
    /// The file was missing (written, or to write).
    Missing,
    /// The file differed (written, or to write).
    Stale,
    /// No design exists now and a file claimed one (removed, or to remove).
    Retracted,
    /// No design exists; no file.
    NoDesign,
    /// The part or the design failed (an error, not "no design").
    Failed,
}

/// One part's fence file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FenceFile {
    /// The part file.
    pub part_file: PathBuf,
    /// The design file.
    pub path: PathBuf,
    /// Its state before the sync.
    pub state: FenceFileState,
    /// Why there is no design, or what failed.
    pub reason: Option<String>,
}

/// The belt width the catalog (`strategies/`) uses: this many part diameters.
pub const CATALOG_BELT_DIAMETERS: f64 = 12.0;

/// The smallest fence angle the catalog tries, degrees, when the default limits give no
/// design (a part whose hull corners only shallow fences release, such as a gear).
pub const CATALOG_SHALLOW_MIN_ANGLE_DEG: f64 = 2.0;

/// The file name of a part's design: `NAME.fences.ron` for part file `NAME.ron`.
pub fn design_file_name(part_file: &Path) -> String {
    let stem = part_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!("{stem}.fences.ron")
}

/// The catalog's belt for a part of diameter `d`: `CATALOG_BELT_DIAMETERS · d` wide,
/// default limits and lane ([`Belt::default_entry`]: from a part diameter off the left rail
/// to the middle).
pub fn catalog_belt(d: f64) -> Belt {
    Belt::new(CATALOG_BELT_DIAMETERS * d)
}

/// Designs the fences of every part file (in order) and brings `out_dir` in line: with
/// `write`, each missing or stale file is written atomically and a file whose part has no
/// design now is removed; without, nothing is written. The header heads every file.
///
/// # Errors
///
/// The I/O error of a write or removal, with its path.
pub fn sync_fence_designs(
    parts: &[PathBuf],
    out_dir: &Path,
    write: bool,
    header: &str,
) -> Result<Vec<FenceFile>, (PathBuf, std::io::Error)> {
    let tol = Tolerances::default();
    let mut out = Vec::new();
    for part_file in parts {
        let path = out_dir.join(design_file_name(part_file));
        let planned = crate::io::load_part_with(part_file, &tol)
            .map_err(|e| (false, e.to_string()))
            .and_then(|part| {
                let stem = part_file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                if part.name() != stem {
                    return Err((
                        false,
                        format!(
                            "{}: the part's name {:?} differs from the file name {stem:?}",
                            part_file.display(),
                            part.name()
                        ),
                    ));
                }
                let belt = catalog_belt(diameter(&part));
                let opts = DesignOptions::default();
                let shallow = Belt {
                    min_angle: CATALOG_SHALLOW_MIN_ANGLE_DEG.to_radians(),
                    ..belt
                };
                match design(&part, &belt, &opts) {
                    Ok(d) => Ok(d),
                    Err(FenceError::Infeasible { reason }) => {
                        match design(&part, &shallow, &opts) {
                            Ok(d) => Ok(d),
                            Err(FenceError::Infeasible { .. }) => Err((
                                true,
                                format!(
                                    "no fence design on a belt {} wide (nor with fences down to \
                                 {CATALOG_SHALLOW_MIN_ANGLE_DEG}°): {reason}",
                                    belt.width
                                ),
                            )),
                            Err(e) => Err((false, e.to_string())),
                        }
                    }
                    Err(e) => Err((false, e.to_string())),
                }
                .and_then(|d| file::to_ron(&d, header).map_err(|e| (false, e.to_string())))
            });
        let existing = std::fs::read_to_string(&path).ok();
        let (state, reason) = match (&planned, &existing) {
            (Ok(text), Some(old)) if old == text => (FenceFileState::UpToDate, None),
            (Ok(_), Some(_)) => (FenceFileState::Stale, None),
            (Ok(_), None) => (FenceFileState::Missing, None),
            (Err((true, r)), Some(_)) => (FenceFileState::Retracted, Some(r.clone())),
            (Err((true, r)), None) => (FenceFileState::NoDesign, Some(r.clone())),
            (Err((false, r)), _) => (FenceFileState::Failed, Some(r.clone())),
        };
        if write {
            match (&state, &planned) {
                (FenceFileState::Missing | FenceFileState::Stale, Ok(text)) => {
                    std::fs::create_dir_all(out_dir).map_err(|e| (out_dir.to_path_buf(), e))?;
                    crate::fsutil::write_atomically(&path, text.as_bytes())
                        .map_err(|e| (path.clone(), e))?;
                }
                (FenceFileState::Retracted, _) => {
                    std::fs::remove_file(&path).map_err(|e| (path.clone(), e))?;
                }
                _ => {}
            }
        }
        out.push(FenceFile {
            part_file: part_file.clone(),
            path,
            state,
            reason,
        });
    }
    Ok(out)
}
