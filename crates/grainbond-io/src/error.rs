//! The single error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong while producing an output file.
///
/// Every variant that concerns a file names its path; the validation variants also name the
/// array or column and the index of the offending value, so a message such as
/// `refusing to write out/frame_0003.vtu: point data "radius" has non-finite value NaN at index 17`
/// is enough to find the problem. When an error is returned, the target file is unchanged
/// (see [`write_atomically`](crate::write_atomically)).
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused an operation (create, write, sync, rename, ...).
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },

    /// A value is NaN or infinite; nothing was written.
    #[error("refusing to write {}: {what} has non-finite value {value} at index {index}", path.display())]
    NonFinite {
        /// The file that would have been written.
        path: PathBuf,
        /// The array, column or field holding the value, e.g. `point data "radius"`.
        what: String,
        /// Index of the value within `what` (row, point, cell or element index).
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// An array has the wrong number of entries; nothing was written.
    #[error("refusing to write {}: {what} has {actual} entries, expected {expected}", path.display())]
    Length {
        /// The file that would have been written.
        path: PathBuf,
        /// The array or row whose length is wrong.
        what: String,
        /// The length required (point count, cell count, column count, ...).
        expected: usize,
        /// The length given.
        actual: usize,
    },

    /// The data cannot be represented in the file (bad index, bad name, value outside a log
    /// axis, ...); nothing was written.
    #[error("refusing to write {}: {reason}", path.display())]
    Invalid {
        /// The file that would have been written.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// `serde_json` could not serialise the value (e.g. a map with non-string keys).
    #[error("cannot serialise JSON for {}: {source}", path.display())]
    Json {
        /// The file that would have been written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },

    /// The chart could not be drawn or encoded.
    #[error("cannot render chart {}: {reason}", path.display())]
    Render {
        /// The file that would have been written.
        path: PathBuf,
        /// What went wrong while drawing or encoding.
        reason: String,
    },

    /// In-memory data was rejected before any file was involved (e.g. a NaN pushed into a
    /// [`SeriesTable`](crate::SeriesTable)).
    #[error("rejected {what}: {reason}")]
    Rejected {
        /// What was being added, e.g. `row 12 of the series table`.
        what: String,
        /// Why it was rejected.
        reason: String,
    },
}
