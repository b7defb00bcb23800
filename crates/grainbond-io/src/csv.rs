//! CSV files for spreadsheets and scripts: numeric time series ([`SeriesTable`]) and
//! mixed-type logs ([`write_csv`]).
//!
//! Both write a header line, comma-separated fields, `\n` line endings, and quote a field
//! (RFC 4180) only when it contains a comma, a quote, a line break or surrounding spaces.
//! Numbers are written in their shortest round-trip form, so parsing them gives back the same
//! bits.

mod field;
mod log;
mod series_table;

pub use log::{CsvValue, write_csv};
pub use series_table::SeriesTable;
