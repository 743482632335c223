//! The walk over a catalog's inputs and the first pass that counts them.

use std::collections::{HashMap, HashSet};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use crate::batch::error::BatchError;
use crate::batch::hash::{os_bytes, stem_bytes};
use crate::batch::shard::Shard;
use crate::hash::stable_hash;

/// The extensions of part files, lowercase.
pub const PART_EXTENSIONS: [&str; 2] = ["ron", "dxf"];

/// An item of [`Walker`]: a part file, or a folder that could not be listed.
#[derive(Debug)]
pub enum WalkItem {
    /// A part file (`*.ron` or `*.dxf`, any case).
    Part(PathBuf),
    /// A folder (under an input) that could not be listed; the walk goes on.
    Unreadable {
        /// The folder.
        path: PathBuf,
        /// The I/O error, in words.
        message: String,
    },
}

/// The part files under some inputs, in a stable order, streamed: an input file is taken
/// as is; an input folder is walked depth first, each folder's entries sorted by name,
/// keeping `*.ron` and `*.dxf` files (any case) and not following symbolic links to
/// folders. Only one folder's listing is held at a time per level.
///
/// Each file is walked once, however often the inputs reach it (a folder given twice, a
/// file and its folder, a hard link: by [`crate::fsutil::file_id`]). The batch's output
/// folder is not walked ([`Walker::skipping`]), nor, inside a folder, the files the batch
/// writes: strategy files and fence designs (`*.push.ron`, `*.squeeze.ron`,
/// `*.push-grasp.ron`, `*.fences.ron`), so that a second run over a catalog holding its
/// own output does not plan its plans as parts.
#[derive(Debug)]
pub struct Walker {
    /// Pending entries, last first, with whether each was an input (given by name).
    stack: Vec<(PathBuf, bool)>,
    /// The files walked so far.
    seen: HashSet<crate::fsutil::FileId>,
    /// A folder not to walk (the output folder).
    skip: Option<crate::fsutil::FileId>,
}

/// Whether `path` is named as the batch names its outputs: `<stem>.<kind>.ron`.
fn is_output_name(path: &Path) -> bool {
    let Some(name) = path.file_name().and_then(OsStr::to_str) else {
        return false;
    };
    crate::action::FileKind::ALL
        .iter()
        .any(|k| name.ends_with(&format!(".{}.ron", k.name())))
}

fn is_part_file(path: &Path) -> bool {
    path.extension()
        .and_then(OsStr::to_str)
        .is_some_and(|x| PART_EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e)))
}

impl Walker {
    /// Checks the inputs and starts the walk.
    ///
    /// # Errors
    ///
    /// [`BatchError::Input`] if an input does not exist, or is a file that is not a part
    /// file.
    pub fn new(inputs: &[PathBuf]) -> Result<Walker, BatchError> {
        for p in inputs {
            let meta = std::fs::metadata(p).map_err(|e| BatchError::Input {
                path: p.clone(),
                message: format!("cannot read: {e}"),
            })?;
            if meta.is_file() && !is_part_file(p) {
                return Err(BatchError::Input {
                    path: p.clone(),
                    message: "not a part file (*.ron or *.dxf)".into(),
                });
            }
        }
        let mut stack: Vec<(PathBuf, bool)> = inputs.iter().map(|p| (p.clone(), true)).collect();
        stack.reverse();
        Ok(Walker {
            stack,
            seen: HashSet::new(),
            skip: None,
        })
    }

    /// The walk without the folder `out` (the batch's output folder), when it exists.
    pub fn skipping(mut self, out: &Path) -> Walker {
        self.skip = crate::fsutil::file_id(out);
        self
    }
}

impl Iterator for Walker {
    type Item = WalkItem;

    fn next(&mut self) -> Option<WalkItem> {
        while let Some((path, given)) = self.stack.pop() {
            let Ok(link) = std::fs::symlink_metadata(&path) else {
                continue; // vanished since listed
            };
            let is_dir = if link.file_type().is_symlink() {
                // A link to a file counts as the file; a link to a folder is not followed.
                match std::fs::metadata(&path) {
                    Ok(m) if m.is_file() => false,
                    _ => continue,
                }
            } else {
                link.is_dir()
            };
            if !is_dir {
                if is_part_file(&path) && (given || !is_output_name(&path)) {
                    let first = crate::fsutil::file_id(&path).is_none_or(|id| self.seen.insert(id));
                    if first {
                        return Some(WalkItem::Part(path));
                    }
                }
                continue;
            }
            if self.skip.is_some() && crate::fsutil::file_id(&path) == self.skip {
                continue;
            }
            match std::fs::read_dir(&path) {
                Ok(rd) => {
                    let mut names: Vec<PathBuf> =
                        rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
                    names.sort();
                    names.reverse();
                    self.stack.extend(names.into_iter().map(|p| (p, false)));
                }
                Err(e) => {
                    return Some(WalkItem::Unreadable {
                        path,
                        message: e.to_string(),
                    })
                }
            }
        }
        None
    }
}

/// What the first pass over a catalog found ([`scan`]).
#[derive(Debug, Clone, Default)]
pub struct CatalogScan {
    /// Part files in the whole catalog (all shards).
    pub files: usize,
    /// Part files in this shard.
    pub shard_files: usize,
    /// An order-independent digest of the input paths (the wrapping sum of their
    /// [`stable_hash`]es), the same in every shard of one catalog.
    pub digest: u64,
    /// Stem hashes shared by more than one input, with the walk index of the first one.
    pub clashes: HashMap<u64, usize>,
}

/// The first pass over the inputs: counts, digest and name clashes.
pub fn scan(walker: Walker, shard: Shard) -> CatalogScan {
    let mut first: HashMap<u64, usize> = HashMap::new();
    let mut out = CatalogScan::default();
    for item in walker {
        let WalkItem::Part(path) = item else { continue };
        let i = out.files;
        out.files += 1;
        out.digest = out
            .digest
            .wrapping_add(stable_hash(os_bytes(path.as_os_str())));
        if shard.contains(&path) {
            out.shard_files += 1;
        }
        let h = stable_hash(stem_bytes(&path));
        match first.entry(h) {
            std::collections::hash_map::Entry::Occupied(e) => {
                out.clashes.insert(h, *e.get());
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(i);
            }
        }
    }
    out
}
