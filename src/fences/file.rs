//! Fence design files (`strategies/NAME.fences.ron`): RON text, read with errors naming the
//! file and the field, written atomically.

use std::path::Path;

use crate::fences::design::FenceDesign;

/// Errors of design files.
#[derive(Debug, thiserror::Error)]
pub enum DesignFileError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The RON text is malformed or a field is missing, unknown or of the wrong type.
    #[error("{path}: {reason}")]
    Parse {
        /// The file.
        path: String,
        /// What is wrong, with line and column.
        reason: String,
    },
    /// The design could not be serialized.
    #[error("serializing the design: {0}")]
    Serialize(String),
}

/// The RON text of `design`, after a `// ` comment `header`.
///
/// # Errors
///
/// [`DesignFileError::Serialize`] if RON fails.
pub fn to_ron(design: &FenceDesign, header: &str) -> Result<String, DesignFileError> {
    let body = ron::ser::to_string_pretty(design, ron::ser::PrettyConfig::default())
        .map_err(|e| DesignFileError::Serialize(e.to_string()))?;
    let mut s = String::new();
    for line in header.lines() {
        s.push_str("// ");
        s.push_str(line);
        s.push('\n');
    }
    s.push_str(&body);
    s.push('\n');
    Ok(s)
}

/// Parses design RON text; `path` names it in errors. A design of an older version, whose
/// `kind` tag is the string `"fences"` (and whose hash is `part_hash`, an alias of
/// `geometry_hash`), is read too.
///
/// # Errors
///
/// [`DesignFileError::Parse`] naming the position and field.
///
/// # Examples
///
/// ```
/// let text = std::fs::read_to_string("strategies/square.fences.ron").unwrap();
/// let old = text
///     .replace("kind: fences", "kind: \"fences\"")
///     .replace("geometry_hash:", "part_hash:");
/// let new = pushplan::fences::file::from_ron(&text, "new").unwrap();
/// assert_eq!(pushplan::fences::file::from_ron(&old, "old").unwrap(), new);
/// ```
pub fn from_ron(text: &str, path: &str) -> Result<FenceDesign, DesignFileError> {
    ron::from_str(text).or_else(|e| {
        legacy_tag(text)
            .and_then(|upgraded| ron::from_str(&upgraded).ok())
            .ok_or_else(|| DesignFileError::Parse {
                path: path.to_string(),
                reason: e.to_string(),
            })
    })
}

/// `text` with an older design's string tag `kind: "fences"` made the identifier
/// `kind: fences`; `None` when it has no such tag.
fn legacy_tag(text: &str) -> Option<String> {
    const OLD: &str = "\"fences\"";
    let mut from = 0;
    while let Some(i) = text[from..].find(OLD).map(|i| i + from) {
        let before = text[..i].trim_end();
        if let Some(field) = before.strip_suffix(':') {
            if field.trim_end().ends_with("kind") {
                return Some(format!("{}fences{}", &text[..i], &text[i + OLD.len()..]));
            }
        }
        from = i + OLD.len();
    }
    None
}

/// Reads a design file.
///
/// # Errors
///
/// [`DesignFileError::Io`] or [`DesignFileError::Parse`].
pub fn read(path: impl AsRef<Path>) -> Result<FenceDesign, DesignFileError> {
    let path = path.as_ref();
    let text = crate::fsutil::read_input_text(path).map_err(|source| DesignFileError::Io {
        path: path.display().to_string(),
        source,
    })?;
    from_ron(&text, &path.display().to_string())
}

/// Writes a design file atomically ([`crate::fsutil::write_output`]).
///
/// # Errors
///
/// [`DesignFileError::Io`] or [`DesignFileError::Serialize`].
pub fn write(
    path: impl AsRef<Path>,
    design: &FenceDesign,
    header: &str,
) -> Result<(), DesignFileError> {
    let path = path.as_ref();
    let text = to_ron(design, header)?;
    crate::fsutil::write_output(path, text.as_bytes()).map_err(|source| DesignFileError::Io {
        path: path.display().to_string(),
        source,
    })
}
