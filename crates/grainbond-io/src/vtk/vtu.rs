//! [`VtuFile`]: a VTK XML unstructured grid (`.vtu`) of points, vertex/line cells and named
//! data arrays.

use std::collections::HashSet;
use std::io::{self, Write};
use std::path::Path;

use crate::IoError;
use crate::atomic::write_atomically;
use crate::number::{check_finite, format_f64};
use crate::xml::{escape_attribute, forbidden_char};

/// VTK cell type id of a single-point cell.
const VTK_VERTEX: u8 = 1;
/// VTK cell type id of a two-point line segment.
const VTK_LINE: u8 = 3;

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
            DataValues::Vec3(v) => v.len(),
        }
    }

    /// Whether the array has no entries.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn vtk_type(&self) -> &'static str {
        match self {
            DataValues::F64(_) | DataValues::Vec3(_) => "Float64",
            DataValues::I32(_) => "Int32",
            DataValues::U32(_) => "UInt32",
        }
    }

    /// Checks that float arrays hold only finite values; `what` names the array.
    fn check_finite(&self, path: &Path, what: impl FnOnce() -> String) -> Result<(), IoError> {
        match self {
            DataValues::F64(v) => check_finite(path, what, v.iter().copied()),
            DataValues::Vec3(v) => check_vec3_finite(path, what, v),
            DataValues::I32(_) | DataValues::U32(_) => Ok(()),
        }
    }

    fn write_values(&self, w: &mut dyn Write) -> io::Result<()> {
        match self {
            DataValues::F64(v) => write_scalars(w, v.iter().map(|x| format_f64(*x))),
            DataValues::I32(v) => write_scalars(w, v.iter()),
            DataValues::U32(v) => write_scalars(w, v.iter()),
            DataValues::Vec3(v) => write_vec3(w, v),
        }
    }
}

/// A named array as stored in the grid.
#[derive(Debug, Clone, PartialEq)]
struct NamedArray<'a> {
    name: String,
    values: DataValues<'a>,
}

/// A VTK XML unstructured grid (`.vtu`), borrowing the caller's slices until it is written.
///
/// Cells are numbered vertices first (when [`vertex_per_point`](Self::vertex_per_point) is
/// set, cell `i` is the vertex at point `i`), then the line cells in the order given to
/// [`lines`](Self::lines). Cell data arrays need one value per cell in that order.
///
/// Nothing is checked until [`write`](Self::write), which validates everything first (finite
/// coordinates and float values, line indices within the point count, each array's length
/// equal to the point or cell count, unique non-empty names) and writes nothing when any check
/// fails.
///
/// ```
/// use grainbond_io::{DataValues, VtuFile};
///
/// let centres = [[0.0, 0.0, 0.0], [2e-3, 0.0, 0.0], [1e-3, 1.7e-3, 0.0]];
/// let radius = [1e-3, 1e-3, 1e-3];
/// let velocity = [[0.0, 0.0, -0.1]; 3];
/// let group = [0_u32, 0, 1];
/// let bonds = [[0_u32, 1], [1, 2]];
/// let normal_force = [12.5, -3.0];
///
/// let dir = tempfile::tempdir().unwrap();
/// // Particles: one vertex cell per centre, with point data.
/// VtuFile::new(&centres)
///     .vertex_per_point()
///     .point_data("radius", DataValues::F64(&radius))
///     .point_data("velocity", DataValues::Vec3(&velocity))
///     .point_data("group", DataValues::U32(&group))
///     .write(&dir.path().join("particles_0000.vtu"))
///     .unwrap();
/// // Bonds: line cells over the same points, with cell data.
/// VtuFile::new(&centres)
///     .lines(&bonds)
///     .cell_data("normal_force_n", DataValues::F64(&normal_force))
///     .write(&dir.path().join("bonds_0000.vtu"))
///     .unwrap();
///
/// // One value per bond is required:
/// let err = VtuFile::new(&centres)
///     .lines(&bonds)
///     .cell_data("normal_force_n", DataValues::F64(&normal_force[..1]))
///     .write(&dir.path().join("bad.vtu"))
///     .unwrap_err();
/// assert!(err.to_string().contains("normal_force_n"));
/// assert!(!dir.path().join("bad.vtu").exists());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VtuFile<'a> {
    points: &'a [[f64; 3]],
    vertex_per_point: bool,
    lines: &'a [[u32; 2]],
    point_data: Vec<NamedArray<'a>>,
    cell_data: Vec<NamedArray<'a>>,
}

impl<'a> VtuFile<'a> {
    /// A grid over `points` (x, y, z), with no cells and no data yet.
    pub fn new(points: &'a [[f64; 3]]) -> Self {
        VtuFile { points, vertex_per_point: false, lines: &[], point_data: Vec::new(), cell_data: Vec::new() }
    }

    /// Adds one vertex cell (`VTK_VERTEX`) per point, so ParaView renders the points (e.g.
    /// with the Point Gaussian representation scaled by a radius array).
    pub fn vertex_per_point(&mut self) -> &mut Self {
        self.vertex_per_point = true;
        self
    }

    /// Sets the line cells (`VTK_LINE`), each joining two point indices (e.g. bonds).
    pub fn lines(&mut self, lines: &'a [[u32; 2]]) -> &mut Self {
        self.lines = lines;
        self
    }

    /// Adds a named point data array (one entry per point).
    pub fn point_data(&mut self, name: impl Into<String>, values: DataValues<'a>) -> &mut Self {
        self.point_data.push(NamedArray { name: name.into(), values });
        self
    }

    /// Adds a named cell data array (one entry per cell: vertices first, then lines).
    pub fn cell_data(&mut self, name: impl Into<String>, values: DataValues<'a>) -> &mut Self {
        self.cell_data.push(NamedArray { name: name.into(), values });
        self
    }

    /// Number of points.
    pub fn number_of_points(&self) -> usize {
        self.points.len()
    }

    /// Number of cells: the vertex cells (if any) plus the line cells.
    pub fn number_of_cells(&self) -> usize {
        self.vertex_count() + self.lines.len()
    }

    fn vertex_count(&self) -> usize {
        if self.vertex_per_point { self.points.len() } else { 0 }
    }

    /// Validates the grid and writes it to `path` atomically; see the type's documentation
    /// for the checks.
    pub fn write(&self, path: &Path) -> Result<(), IoError> {
        self.validate(path)?;
        write_atomically(path, |w| self.write_xml(w))
    }

    fn validate(&self, path: &Path) -> Result<(), IoError> {
        let invalid = |reason| IoError::Invalid { path: path.to_path_buf(), reason };
        check_vec3_finite(path, || "points".to_owned(), self.points)?;
        let n_points = self.points.len();
        if let Some((line, point)) = self.lines.iter().enumerate().find_map(|(i, pair)| {
            pair.iter().find(|&&p| usize::try_from(p).map_or(true, |p| p >= n_points)).map(|&p| (i, p))
        }) {
            return Err(invalid(format!("line {line} refers to point {point}, but there are only {n_points} points")));
        }
        for (section, arrays, expected) in
            [("point data", &self.point_data, n_points), ("cell data", &self.cell_data, self.number_of_cells())]
        {
            let mut names = HashSet::new();
            for array in arrays {
                let what = || format!("{section} \"{}\"", array.name);
                if array.name.trim().is_empty() {
                    return Err(invalid(format!("{section} array with an empty name")));
                }
                if let Some(c) = forbidden_char(&array.name) {
                    return Err(invalid(format!("{} has a name containing the control character {c:?}", what())));
                }
                if !names.insert(array.name.as_str()) {
                    return Err(invalid(format!("{} appears more than once", what())));
                }
                if array.values.len() != expected {
                    return Err(IoError::Length {
                        path: path.to_path_buf(),
                        what: what(),
                        expected,
                        actual: array.values.len(),
                    });
                }
                array.values.check_finite(path, what)?;
            }
        }
        Ok(())
    }

    fn write_xml(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(w, r#"<?xml version="1.0"?>"#)?;
        writeln!(
            w,
            r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
        )?;
        writeln!(w, "  <UnstructuredGrid>")?;
        writeln!(
            w,
            r#"    <Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
            self.number_of_points(),
            self.number_of_cells()
        )?;
        for (tag, arrays) in [("PointData", &self.point_data), ("CellData", &self.cell_data)] {
            writeln!(w, "      <{tag}>")?;
            for array in arrays {
                let components = match array.values {
                    DataValues::Vec3(_) => r#" NumberOfComponents="3""#,
                    _ => "",
                };
                write_array(w, array.values.vtk_type(), &escape_attribute(&array.name), components, |w| {
                    array.values.write_values(w)
                })?;
            }
            writeln!(w, "      </{tag}>")?;
        }

        writeln!(w, "      <Points>")?;
        write_array(w, "Float64", "Points", r#" NumberOfComponents="3""#, |w| write_vec3(w, self.points))?;
        writeln!(w, "      </Points>")?;

        let vertex_count = self.vertex_count();
        writeln!(w, "      <Cells>")?;
        write_array(w, "Int64", "connectivity", "", |w| {
            let vertices = (0..vertex_count).map(|i| i as u64);
            let lines = self.lines.iter().flatten().map(|&p| u64::from(p));
            write_scalars(w, vertices.chain(lines))
        })?;
        write_array(w, "Int64", "offsets", "", |w| {
            let vertices = (1..=vertex_count).map(|i| i as u64);
            let lines = (1..=self.lines.len()).map(|i| (vertex_count + 2 * i) as u64);
            write_scalars(w, vertices.chain(lines))
        })?;
        write_array(w, "UInt8", "types", "", |w| {
            let vertices = std::iter::repeat_n(VTK_VERTEX, vertex_count);
            let lines = std::iter::repeat_n(VTK_LINE, self.lines.len());
            write_scalars(w, vertices.chain(lines))
        })?;
        writeln!(w, "      </Cells>")?;
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </UnstructuredGrid>")?;
        writeln!(w, "</VTKFile>")
    }
}

/// Checks 3-vectors for finiteness; the error index is the tuple (point/cell) index.
fn check_vec3_finite(path: &Path, what: impl FnOnce() -> String, values: &[[f64; 3]]) -> Result<(), IoError> {
    match values.iter().enumerate().find_map(|(i, v)| v.iter().find(|x| !x.is_finite()).map(|&x| (i, x))) {
        None => Ok(()),
        Some((index, value)) => Err(IoError::NonFinite { path: path.to_path_buf(), what: what(), index, value }),
    }
}

/// Writes one ASCII `DataArray` element; `escaped_name` must already be attribute-escaped.
fn write_array(
    w: &mut dyn Write,
    vtk_type: &str,
    escaped_name: &str,
    extra_attributes: &str,
    values: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    writeln!(w, r#"        <DataArray type="{vtk_type}" Name="{escaped_name}"{extra_attributes} format="ascii">"#)?;
    values(w)?;
    writeln!(w, "        </DataArray>")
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

/// 3-vectors, one tuple per line.
fn write_vec3(w: &mut dyn Write, values: &[[f64; 3]]) -> io::Result<()> {
    for [x, y, z] in values {
        writeln!(w, "          {} {} {}", format_f64(*x), format_f64(*y), format_f64(*z))?;
    }
    Ok(())
}
