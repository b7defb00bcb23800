//! Errors of scene reading and checking.

use thiserror::Error;

/// A scene that cannot be read or run, with the file, the field and the reason.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The scene file.
        file: String,
        /// What the operating system said.
        reason: String,
    },
    /// The text is not a valid scene (syntax, unknown or missing field, wrong type).
    #[error("{file}:{line}:{column}: {reason}")]
    Parse {
        /// The scene file.
        file: String,
        /// Line of the error (1-based).
        line: usize,
        /// Column of the error (1-based).
        column: usize,
        /// The parser's message, naming the field.
        reason: String,
    },
    /// A field has a value the engine cannot use.
    #[error("{file}: `{field}`: {reason}")]
    Invalid {
        /// The scene file.
        file: String,
        /// The path of the field, e.g. `materials.glass.contact.k_n`.
        field: String,
        /// Why the value is refused.
        reason: String,
    },
}

impl SceneError {
    /// The error ron's parser gave reading `text` as `file`, quoting the text at its position
    /// (ron's messages, e.g. "Integer is out of bounds", name no field).
    pub fn parse(text: &str, file: &str, error: &ron::error::SpannedError) -> Self {
        crate::scene::parse_error(text, file, error)
    }
}
