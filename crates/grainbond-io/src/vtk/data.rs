//! [`DataValues`]: the values of one VTK data array, written as text or as little-endian bytes.

use std::io::{self, Write};
use std::path::Path;

use crate::IoError;
use crate::number::{check_finite, format_f64};

/// The values of one named data array: one entry per point (point data) or per cell (cell
/// data).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DataValues<'a> {
    /// Scalars written as `Float64` (radius, force, damage, ...); must be finite.
    F64(&'a [f64]),
    /// Scalars written as `Int32` (signed flags, ...).
    I32(&'a [i32]),
    /// Scalars written as `UInt32` (group ids, counts, ...).
    U32(&'a [u32]),
    /// Scalars written as `Int64` (indices, ...).
    I64(&'a [i64]),
    /// Scalars written as `UInt8` (small codes, ...).
    U8(&'a [u8]),
    /// 3-vectors written as `Float64` with three components (velocity, force vector, ...);
    /// must be finite.
    Vec3(&'a [[f64; 3]]),
}

impl DataValues<'_> {
    /// Number of entries (tuples), i.e. the point or cell count the array must match.
    pub fn len(&self) -> usize {
        match self {
            DataValues::F64(v) => v.len(),
            DataValues::I32(v) => v.len(),
            DataValues::U32(v) => v.len(),
            DataValues::I64(v) => v.len(),
            DataValues::U8(v) => v.len(),
            DataValues::Vec3(v) => v.len(),
        }
    }

    /// Whether the array has no entries.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The VTK type name of one component.
    pub(super) fn vtk_type(&self) -> &'static str {
        match self {
            DataValues::F64(_) | DataValues::Vec3(_) => "Float64",
            DataValues::I32(_) => "Int32",
            DataValues::U32(_) => "UInt32",
            DataValues::I64(_) => "Int64",
            DataValues::U8(_) => "UInt8",
        }
    }

    /// Components a tuple: 3 for vectors, 1 for scalars.
    pub(super) fn components(&self) -> usize {
        match self {
            DataValues::Vec3(_) => 3,
            _ => 1,
        }
    }

    /// Bytes of the values in binary form.
    pub(super) fn byte_len(&self) -> usize {
        let component = match self {
            DataValues::F64(_) | DataValues::Vec3(_) | DataValues::I64(_) => 8,
            DataValues::I32(_) | DataValues::U32(_) => 4,
            DataValues::U8(_) => 1,
        };
        self.len() * self.components() * component
    }

    /// Checks that float arrays hold only finite values; `what` names the array.
    pub(super) fn check_finite(&self, path: &Path, what: impl FnOnce() -> String) -> Result<(), IoError> {
        match self {
            DataValues::F64(v) => check_finite(path, what, v.iter().copied()),
            DataValues::Vec3(v) => check_vec3_finite(path, what, v),
            DataValues::I32(_) | DataValues::U32(_) | DataValues::I64(_) | DataValues::U8(_) => Ok(()),
        }
    }

    /// The values as text: scalars eight to a line, vectors a tuple a line, floats in their
    /// shortest round-trip form.
    pub(super) fn write_ascii(&self, w: &mut dyn Write) -> io::Result<()> {
        match self {
            DataValues::F64(v) => write_scalars(w, v.iter().map(|x| format_f64(*x))),
            DataValues::I32(v) => write_scalars(w, v.iter()),
            DataValues::U32(v) => write_scalars(w, v.iter()),
            DataValues::I64(v) => write_scalars(w, v.iter()),
            DataValues::U8(v) => write_scalars(w, v.iter()),
            DataValues::Vec3(v) => {
                for [x, y, z] in v.iter() {
                    writeln!(w, "          {} {} {}", format_f64(*x), format_f64(*y), format_f64(*z))?;
                }
                Ok(())
            }
        }
    }

    /// Appends the values' little-endian bytes to `out`, vectors component by component.
    pub(super) fn extend_bytes(&self, out: &mut Vec<u8>) {
        out.reserve(self.byte_len());
        match self {
            DataValues::F64(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            DataValues::I32(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            DataValues::U32(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            DataValues::I64(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            DataValues::U8(v) => out.extend_from_slice(v),
            DataValues::Vec3(v) => v.iter().flatten().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        }
    }
}

/// Checks 3-vectors for finiteness; the error index is the tuple (point/cell) index.
pub(super) fn check_vec3_finite(
    path: &Path,
    what: impl FnOnce() -> String,
    values: &[[f64; 3]],
) -> Result<(), IoError> {
    match values.iter().enumerate().find_map(|(i, v)| v.iter().find(|x| !x.is_finite()).map(|&x| (i, x))) {
        None => Ok(()),
        Some((index, value)) => Err(IoError::NonFinite { path: path.to_path_buf(), what: what(), index, value }),
    }
}

/// Scalars, space-separated, eight to a line.
fn write_scalars<T: std::fmt::Display>(w: &mut dyn Write, values: impl IntoIterator<Item = T>) -> io::Result<()> {
    for (i, value) in values.into_iter().enumerate() {
        let separator = if i % 8 == 0 { "          " } else { " " };
        if i > 0 && i % 8 == 0 {
            writeln!(w)?;
        }
        write!(w, "{separator}{value}")?;
    }
    writeln!(w)
}
