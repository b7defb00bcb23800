//! All-or-nothing file replacement: write a temporary sibling, sync it, rename it over the target.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use crate::IoError;

/// Why a write closure stopped: an I/O failure, or data rejected while streaming.
pub(crate) enum Abort {
    /// Writing failed; reported as [`IoError::Io`] for the target path.
    Io(io::Error),
    /// The data turned out to be invalid part-way through; reported as is.
    Rejected(IoError),
}

impl From<io::Error> for Abort {
    fn from(error: io::Error) -> Self {
        Abort::Io(error)
    }
}

/// Writes `path` completely or not at all.
///
/// `write` receives a buffered writer on a fresh temporary file in the same directory as `path`
/// (named `.<file name>.<6 random letters or digits>.tmp`, [`TEMPORARY_TAG`] characters). When
/// it returns `Ok`, the data is flushed and synced
/// to disk and the temporary file is renamed over `path` in one step, so readers see either the
/// old file or the complete new one, never a truncated one. When `write` fails (or panics), or
/// any step fails, the temporary file is removed and `path` is left as it was.
///
/// ```
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("hello.txt");
/// grainbond_io::write_atomically(&path, |w| writeln!(w, "hello")).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello\n");
///
/// // A failing writer leaves the existing file untouched.
/// let failed = grainbond_io::write_atomically(&path, |w| {
///     write!(w, "partial")?;
///     Err(std::io::Error::other("simulated failure"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello\n");
/// ```
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), IoError> {
    write_atomically_with(path, |w| write(w).map_err(Abort::Io))
}

/// [`write_atomically`] for writers that may also reject their data while streaming it.
pub(crate) fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<(), Abort>,
) -> Result<(), IoError> {
    let io_error = |source| IoError::Io { path: path.to_path_buf(), source };
    let file_name = path.file_name().ok_or_else(|| IoError::Invalid {
        path: path.to_path_buf(),
        reason: "the path does not name a file".to_owned(),
    })?;
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };

    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(file_name);
    prefix.push(".");
    // The temporary file is removed when dropped, unless persisted: on every early return.
    let temp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .rand_bytes(TEMPORARY_TAG)
        .tempfile_in(directory)
        .map_err(io_error)?;
    let mut writer = BufWriter::new(temp);
    match write(&mut writer) {
        Ok(()) => {}
        Err(Abort::Io(source)) => return Err(io_error(source)),
        Err(Abort::Rejected(error)) => return Err(error),
    }
    let temp = writer.into_inner().map_err(|error| io_error(error.into_error()))?;
    temp.as_file().sync_all().map_err(io_error)?;
    temp.persist(path).map_err(|error| io_error(error.error))?;
    sync_directory(directory).map_err(io_error)
}

/// Random letters and digits in a temporary file's name: a run tells its own temporaries left by
/// a killed write by this tag.
pub const TEMPORARY_TAG: usize = 6;

/// Makes the rename itself durable (Unix: sync the directory entry).
#[cfg(unix)]
fn sync_directory(directory: &Path) -> io::Result<()> {
    File::open(directory)?.sync_all()
}

/// Directories cannot be opened for syncing on this platform; the rename is still atomic.
#[cfg(not(unix))]
fn sync_directory(_directory: &Path) -> io::Result<()> {
    Ok(())
}
