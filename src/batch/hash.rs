//! The stable hash of shards and fingerprints, the input bytes it hashes, and the header
//! line that states a fingerprint.

use std::ffi::OsStr;
use std::path::Path;

/// 64-bit FNV-1a: a hash that is the same on every machine and in every build, for shards
/// and fingerprints (not for security).
pub fn stable_hash(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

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
