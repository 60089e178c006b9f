//! The renderer's error type. Every message names the file or capability
//! at fault and the cause, so the CLI can print it as one line.

use std::path::PathBuf;

/// Anything that can go wrong in the renderer.
#[derive(Debug, thiserror::Error)]
pub enum RendererError {
    /// A model, material library or scene file could not be loaded.
    #[error("{path}: {reason}")]
    Load { path: PathBuf, reason: String },
    /// A texture could not be decoded or is unacceptable.
    #[error("{path}: {reason}")]
    Texture { path: String, reason: String },
    /// No adapter, or the adapter lacks something the renderer needs.
    #[error("GPU: {0}")]
    Gpu(String),
    /// The adapter misses a capability the renderer needs.
    #[error("unsupported GPU: {0}")]
    MissingCapability(String),
    /// A parameter value is out of its domain.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The load was cancelled ([`crate::loading::LoadProgress::cancel`]).
    #[error("cancelled")]
    Cancelled,
    /// Writing an output file failed.
    #[error("{path}: {reason}")]
    Output { path: PathBuf, reason: String },
}

/// Shorthand result type of the renderer.
pub type Result<T, E = RendererError> = std::result::Result<T, E>;

impl RendererError {
    /// A [`RendererError::Load`] for `path`. Control characters of the
    /// reason (a NUL or an escape sequence from a hostile file's names, a
    /// newline) become U+FFFD, so the message stays one printable line.
    pub fn load(path: impl Into<PathBuf>, reason: impl std::fmt::Display) -> Self {
        RendererError::Load {
            path: path.into(),
            reason: printable(&reason.to_string()),
        }
    }
}

/// `text` with every control character replaced by U+FFFD.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { '\u{FFFD}' } else { c })
        .collect()
}
