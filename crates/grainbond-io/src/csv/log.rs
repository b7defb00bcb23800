//! [`write_csv`]: CSV files whose columns mix integers, floats and text (event logs).

use std::io::Write;
use std::path::Path;

use super::field::{write_header, write_text_field};
use crate::IoError;
use crate::atomic::{Abort, write_atomically_with};
use crate::number::format_f64;

/// One field of a mixed-type CSV row; build it with `.into()` from integers, `f64`, `&str`
/// or `String`.
#[derive(Debug, Clone, PartialEq)]
pub enum CsvValue {
    /// A signed integer, written in decimal.
    Int(i64),
    /// An unsigned integer (ids, counts), written in decimal.
    UInt(u64),
    /// A float, written in shortest round-trip form; must be finite.
    Float(f64),
    /// Text, quoted when it contains separators. Text that reads as a non-finite number
    /// (`NaN`, `inf`, `-infinity`, ...) is rejected like a non-finite float.
    Text(String),
}

macro_rules! csv_value_from {
    ($($source:ty => $variant:ident as $target:ty),* $(,)?) => {
        $(
            impl From<$source> for CsvValue {
                fn from(value: $source) -> Self {
                    CsvValue::$variant(<$target>::from(value))
                }
            }
        )*
    };
}

csv_value_from!(
    i8 => Int as i64,
    i16 => Int as i64,
    i32 => Int as i64,
    i64 => Int as i64,
    u8 => UInt as u64,
    u16 => UInt as u64,
    u32 => UInt as u64,
    u64 => UInt as u64,
    f32 => Float as f64,
    f64 => Float as f64,
    String => Text as String,
    &str => Text as String,
);

impl From<usize> for CsvValue {
    fn from(value: usize) -> Self {
        // usize is at most 64 bits on every platform Rust supports.
        CsvValue::UInt(value as u64)
    }
}

/// Writes a CSV file with the given header and rows of mixed-type values, atomically.
///
/// Every row must have one value per header column. Rows are validated while they are
/// streamed; on the first bad row (wrong length, NaN or infinite float, or text spelling a
/// non-finite number) the write stops, the target is left unchanged, and the error names the
/// file, the column and the row index.
///
/// ```
/// use grainbond_io::{CsvValue, write_csv};
///
/// // A broken-bond log: step, time, bond id, failure mode.
/// let events = [(1200_u64, 1.2e-3, 17_u32, "tension"), (1350, 1.35e-3, 4, "shear")];
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("broken_bonds.csv");
/// write_csv(
///     &path,
///     &["step", "time_s", "bond", "mode"],
///     events.iter().map(|&(step, t, bond, mode)| -> Vec<CsvValue> {
///         vec![step.into(), t.into(), bond.into(), mode.into()]
///     }),
/// )
/// .unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// assert_eq!(text, "step,time_s,bond,mode\n1200,0.0012,17,tension\n1350,0.00135,4,shear\n");
/// ```
pub fn write_csv<I>(path: &Path, header: &[&str], rows: I) -> Result<(), IoError>
where
    I: IntoIterator,
    I::Item: AsRef<[CsvValue]>,
{
    if header.is_empty() {
        return Err(IoError::Invalid { path: path.to_path_buf(), reason: "the CSV header has no columns".to_owned() });
    }
    write_atomically_with(path, |w: &mut dyn Write| {
        write_header(w, header.iter().copied())?;
        for (row_index, row) in rows.into_iter().enumerate() {
            let row = row.as_ref();
            if row.len() != header.len() {
                return Err(Abort::Rejected(IoError::Length {
                    path: path.to_path_buf(),
                    what: format!("row {row_index}"),
                    expected: header.len(),
                    actual: row.len(),
                }));
            }
            for (i, (value, column)) in row.iter().zip(header).enumerate() {
                if i > 0 {
                    w.write_all(b",")?;
                }
                let non_finite = |value| {
                    Abort::Rejected(IoError::NonFinite {
                        path: path.to_path_buf(),
                        what: format!("column \"{column}\""),
                        index: row_index,
                        value,
                    })
                };
                match value {
                    CsvValue::Int(v) => write!(w, "{v}")?,
                    CsvValue::UInt(v) => write!(w, "{v}")?,
                    CsvValue::Float(v) if v.is_finite() => w.write_all(format_f64(*v).as_bytes())?,
                    CsvValue::Float(v) => return Err(non_finite(*v)),
                    CsvValue::Text(text) => match text.trim().parse::<f64>() {
                        Ok(v) if !v.is_finite() => return Err(non_finite(v)),
                        _ => write_text_field(w, text)?,
                    },
                }
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}
