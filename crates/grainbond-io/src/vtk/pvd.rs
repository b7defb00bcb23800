//! [`PvdCollection`]: a ParaView `.pvd` file listing (time, dataset file) entries, rewritten
//! atomically after every addition.

use std::io::Write;
use std::path::{Component, Path, PathBuf};

use crate::IoError;
use crate::atomic::write_atomically;
use crate::number::format_f64;
use crate::xml::{escape_attribute, forbidden_char};

/// One `<DataSet>` line of the collection.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    time: f64,
    /// Path relative to the `.pvd` file's directory, with `/` separators.
    file: String,
}

/// A ParaView time series collection (`.pvd`): open it in ParaView to step through the
/// frames of a run with their simulation times.
///
/// The file exists from [`create`](Self::create) on and is rewritten atomically by every
/// [`add`](Self::add), so a run killed at any point leaves a valid collection listing every
/// frame added so far.
///
/// ```
/// use grainbond_io::{DataValues, PvdCollection, VtuFile};
///
/// let dir = tempfile::tempdir().unwrap();
/// let mut collection = PvdCollection::create(dir.path().join("particles.pvd")).unwrap();
/// let centres = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
/// for (frame, time) in [0.0, 1e-4].into_iter().enumerate() {
///     let file = dir.path().join(format!("particles_{frame:04}.vtu"));
///     VtuFile::new(&centres).vertex_per_point().write(&file).unwrap();
///     collection.add(time, &file).unwrap();
/// }
/// let text = std::fs::read_to_string(collection.path()).unwrap();
/// assert!(text.contains(r#"timestep="0.0001""#));
/// assert!(text.contains(r#"file="particles_0001.vtu""#));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PvdCollection {
    path: PathBuf,
    entries: Vec<Entry>,
}

impl PvdCollection {
    /// Creates (or replaces) the collection file at `path` with no entries.
    pub fn create(path: impl Into<PathBuf>) -> Result<Self, IoError> {
        let collection = PvdCollection { path: path.into(), entries: Vec::new() };
        collection.write()?;
        Ok(collection)
    }

    /// The `.pvd` file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no entry has been added.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The entries so far: simulation time and file reference (relative to the `.pvd` file's
    /// directory, `/`-separated), in the order added.
    pub fn entries(&self) -> impl ExactSizeIterator<Item = (f64, &str)> {
        self.entries.iter().map(|e| (e.time, e.file.as_str()))
    }

    /// Adds the dataset `file` at simulation time `time` and rewrites the collection.
    ///
    /// `file` is either a path inside the `.pvd` file's directory as the program sees it (e.g.
    /// `out/run/frame_0003.vtu` for `out/run/run.pvd`), or a path already relative to that
    /// directory (`frame_0003.vtu`); it is stored relative to the directory so the output
    /// folder can be moved. Write the dataset first: fails with [`IoError::Invalid`] if it does
    /// not exist, and with [`IoError::NonFinite`] for a non-finite time. On any error the
    /// collection (in memory and on disk) is unchanged.
    pub fn add(&mut self, time: f64, file: &Path) -> Result<(), IoError> {
        if !time.is_finite() {
            return Err(IoError::NonFinite {
                path: self.path.clone(),
                what: "timestep".to_owned(),
                index: self.entries.len(),
                value: time,
            });
        }
        let file = self.reference(file)?;
        self.entries.push(Entry { time, file });
        if let Err(error) = self.write() {
            self.entries.pop();
            return Err(error);
        }
        Ok(())
    }

    fn directory(&self) -> &Path {
        match self.path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        }
    }

    /// The text of the `file` attribute for `dataset`.
    fn reference(&self, dataset: &Path) -> Result<String, IoError> {
        let invalid = |reason| IoError::Invalid { path: self.path.clone(), reason };
        let directory = self.directory();
        let relative = dataset.strip_prefix(directory).unwrap_or(dataset);
        let resolved = directory.join(relative);
        if !resolved.is_file() {
            return Err(invalid(format!(
                "dataset {} does not exist; write it before adding it to the collection",
                resolved.display()
            )));
        }
        let mut parts = Vec::new();
        for component in relative.components() {
            match component {
                Component::CurDir => {}
                Component::ParentDir => parts.push(".."),
                Component::Normal(part) => parts.push(
                    part.to_str()
                        .ok_or_else(|| invalid(format!("dataset {} is not valid UTF-8", dataset.display())))?,
                ),
                Component::RootDir | Component::Prefix(_) => {
                    // Outside the collection's directory: keep the absolute path as given.
                    return dataset
                        .to_str()
                        .map(str::to_owned)
                        .ok_or_else(|| invalid(format!("dataset {} is not valid UTF-8", dataset.display())));
                }
            }
        }
        let reference = parts.join("/");
        if let Some(c) = forbidden_char(&reference) {
            return Err(invalid(format!("dataset {} contains the control character {c:?}", dataset.display())));
        }
        Ok(reference)
    }

    fn write(&self) -> Result<(), IoError> {
        write_atomically(&self.path, |w: &mut dyn Write| {
            writeln!(w, r#"<?xml version="1.0"?>"#)?;
            writeln!(w, r#"<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">"#)?;
            writeln!(w, "  <Collection>")?;
            for entry in &self.entries {
                writeln!(
                    w,
                    r#"    <DataSet timestep="{}" group="" part="0" file="{}"/>"#,
                    format_f64(entry.time),
                    escape_attribute(&entry.file)
                )?;
            }
            writeln!(w, "  </Collection>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}
