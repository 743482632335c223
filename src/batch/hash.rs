//! The input bytes that shards and fingerprints hash ([`crate::hash::stable_hash`]).

use std::ffi::OsStr;
use std::path::Path;

pub(crate) fn os_bytes(s: &OsStr) -> &[u8] {
    s.as_encoded_bytes()
}

/// The stem of an input file (its output NAME), as bytes.
pub(crate) fn stem_bytes(path: &Path) -> &[u8] {
    path.file_stem().map(os_bytes).unwrap_or_default()
}
