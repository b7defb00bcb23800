//! [`SeriesTable`]: named f64 columns, rows appended during a run, written as CSV.

use std::io::Write;
use std::path::Path;

use super::field::write_header;
use crate::IoError;
use crate::atomic::write_atomically;
use crate::number::format_f64;

/// A numeric time series: named columns, rows of `f64` kept in memory, written as one CSV file.
///
/// Rows are checked when they are pushed (length and finiteness), so a table can always be
/// written. Write it as often as you like (e.g. every N steps): each [`write`](Self::write)
/// replaces the file atomically with the complete table so far.
///
/// ```
/// use grainbond_io::SeriesTable;
///
/// let mut table = SeriesTable::new(["time_s", "force_n"]);
/// table.push_row(&[0.0, 0.0]).unwrap();
/// table.push_row(&[1e-6, 0.125]).unwrap();
/// assert!(table.push_row(&[2e-6]).is_err()); // wrong length
/// assert!(table.push_row(&[2e-6, f64::NAN]).is_err()); // not finite
/// assert_eq!(table.len(), 2);
///
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("force.csv");
/// table.write(&path).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "time_s,force_n\n0,0\n1e-6,0.125\n");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesTable {
    columns: Vec<String>,
    /// Row-major values; its length is always a multiple of `columns.len()`.
    values: Vec<f64>,
}

impl SeriesTable {
    /// An empty table with the given column names (they become the header line; include the
    /// units, e.g. `"force_n"` or `"time [s]"`).
    pub fn new<S: Into<String>>(columns: impl IntoIterator<Item = S>) -> Self {
        SeriesTable { columns: columns.into_iter().map(Into::into).collect(), values: Vec::new() }
    }

    /// The column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows pushed so far.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.columns.len()).unwrap_or(0)
    }

    /// Whether no row has been pushed yet.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Appends one row.
    ///
    /// Fails with [`IoError::Rejected`] (and leaves the table unchanged) when the table has no
    /// columns, when `row` does not have one value per column, or when a value is NaN or
    /// infinite; the message names the row index and the column.
    pub fn push_row(&mut self, row: &[f64]) -> Result<(), IoError> {
        let what = || format!("row {} of the series table", self.len());
        if self.columns.is_empty() {
            return Err(IoError::Rejected { what: what(), reason: "the table has no columns".to_owned() });
        }
        if row.len() != self.columns.len() {
            return Err(IoError::Rejected {
                what: what(),
                reason: format!("it has {} values but the table has {} columns", row.len(), self.columns.len()),
            });
        }
        if let Some((column, value)) = self.columns.iter().zip(row).find(|(_, v)| !v.is_finite()) {
            return Err(IoError::Rejected {
                what: what(),
                reason: format!("column \"{column}\" has non-finite value {value}"),
            });
        }
        self.values.extend_from_slice(row);
        Ok(())
    }

    /// Row `index`, if it exists.
    pub fn row(&self, index: usize) -> Option<&[f64]> {
        self.rows().nth(index)
    }

    /// All rows, in the order they were pushed.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = &[f64]> {
        // With no columns there are no values; `max(1)` only avoids a zero chunk size.
        self.values.chunks_exact(self.columns.len().max(1))
    }

    /// Writes the header and all rows to `path`, atomically.
    ///
    /// Fails with [`IoError::Invalid`] for a table without columns, and with [`IoError::Io`]
    /// when the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), IoError> {
        if self.columns.is_empty() {
            return Err(IoError::Invalid {
                path: path.to_path_buf(),
                reason: "the series table has no columns".to_owned(),
            });
        }
        write_atomically(path, |w: &mut dyn Write| {
            write_header(w, self.columns.iter().map(String::as_str))?;
            for row in self.rows() {
                for (i, value) in row.iter().enumerate() {
                    if i > 0 {
                        w.write_all(b",")?;
                    }
                    w.write_all(format_f64(*value).as_bytes())?;
                }
                w.write_all(b"\n")?;
            }
            Ok(())
        })
    }
}
