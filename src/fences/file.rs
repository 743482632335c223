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

/// Parses design RON text; `path` names it in errors.
///
/// # Errors
///
/// [`DesignFileError::Parse`] naming the position and field.
pub fn from_ron(text: &str, path: &str) -> Result<FenceDesign, DesignFileError> {
    ron::from_str(text).map_err(|e| DesignFileError::Parse {
        path: path.to_string(),
        reason: e.to_string(),
    })
}

/// Reads a design file.
///
/// # Errors
///
/// [`DesignFileError::Io`] or [`DesignFileError::Parse`].
pub fn read(path: impl AsRef<Path>) -> Result<FenceDesign, DesignFileError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| DesignFileError::Io {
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
