//! The input bytes that shards and fingerprints hash ([`crate::hash::stable_hash`]), and
//! the header line that states a fingerprint.

use std::ffi::OsStr;
use std::path::Path;

pub(crate) fn os_bytes(s: &OsStr) -> &[u8] {
    s.as_encoded_bytes()
}

/// The stem of an input file (its output NAME), as bytes.
pub(crate) fn stem_bytes(path: &Path) -> &[u8] {
    path.file_stem().map(os_bytes).unwrap_or_default()
}

/// Whether a generated file's `text` states `fingerprint` in its header: a line
/// `// options FINGERPRINT`.
pub(crate) fn states_fingerprint(text: &str, fingerprint: &str) -> bool {
    let want = format!("// options {fingerprint}");
    text.lines().any(|l| l.trim_end() == want)
}
