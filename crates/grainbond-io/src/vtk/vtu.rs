//! [`VtuFile`]: a VTK XML unstructured grid (`.vtu`) of points, vertex/line/triangle cells and
//! named data arrays, its arrays in base64 appended data (the default) or as text.

use std::collections::HashSet;
use std::io::{self, Write};
use std::path::Path;

use super::base64::{encode, encoded_len};
use super::data::{DataValues, check_vec3_finite};
use crate::IoError;
use crate::atomic::write_atomically;
use crate::xml::{escape_attribute, forbidden_char};

/// VTK cell type id of a single-point cell.
const VTK_VERTEX: u8 = 1;
/// VTK cell type id of a two-point line segment.
const VTK_LINE: u8 = 3;
/// VTK cell type id of a triangle.
const VTK_TRIANGLE: u8 = 5;

/// Bytes of the header before each array's data in the appended section: its byte count as
/// a `UInt64` (the file's `header_type`).
const HEADER_BYTES: usize = 8;

/// How a `.vtu` file holds its arrays.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum VtkEncoding {
    /// Raw little-endian bytes in one `<AppendedData encoding="base64">` section at the end of
    /// the file, each array a `UInt64` byte count then its data, both base64-encoded (apart,
    /// as VTK's own writer does); each `DataArray` gives its `offset` in characters from the
    /// section's leading `_`. Floats keep their exact bits, in 10.7 characters against up to
    /// 24 as text (the hourglass's particle frames are 37 % smaller, its bond frames 21 %:
    /// their Int64 connectivity takes more room than short decimal indices). The default.
    #[default]
    Base64,
    /// Text (`format="ascii"`), each float in its shortest round-trip form: for diffing and
    /// reading by eye.
    Ascii,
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
/// [`lines`](Self::lines), then the triangles of [`triangles`](Self::triangles). Cell data
/// arrays need one value per cell in that order. The arrays go into base64 appended data
/// unless [`encoding`](Self::encoding) asks for text ([`VtkEncoding`]).
///
/// Nothing is checked until [`write`](Self::write), which validates everything first (finite
/// coordinates and float values, line and triangle indices within the point count, each
/// array's length equal to the point or cell count, unique non-empty names) and writes nothing
/// when any check fails.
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
    triangles: &'a [[u32; 3]],
    point_data: Vec<NamedArray<'a>>,
    cell_data: Vec<NamedArray<'a>>,
    encoding: VtkEncoding,
}

impl<'a> VtuFile<'a> {
    /// A grid over `points` (x, y, z), with no cells and no data yet.
    pub fn new(points: &'a [[f64; 3]]) -> Self {
        VtuFile {
            points,
            vertex_per_point: false,
            lines: &[],
            triangles: &[],
            point_data: Vec::new(),
            cell_data: Vec::new(),
            encoding: VtkEncoding::default(),
        }
    }

    /// How the arrays are written: base64 appended data by default, or text.
    pub fn encoding(&mut self, encoding: VtkEncoding) -> &mut Self {
        self.encoding = encoding;
        self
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

    /// Sets the triangle cells (`VTK_TRIANGLE`), each three point indices counter-clockwise
    /// about its normal (e.g. the facets of a wall).
    pub fn triangles(&mut self, triangles: &'a [[u32; 3]]) -> &mut Self {
        self.triangles = triangles;
        self
    }

    /// Adds a named point data array (one entry per point).
    pub fn point_data(&mut self, name: impl Into<String>, values: DataValues<'a>) -> &mut Self {
        self.point_data.push(NamedArray { name: name.into(), values });
        self
    }

    /// Adds a named cell data array (one entry per cell: vertices first, then lines, then
    /// triangles).
    pub fn cell_data(&mut self, name: impl Into<String>, values: DataValues<'a>) -> &mut Self {
        self.cell_data.push(NamedArray { name: name.into(), values });
        self
    }

    /// Number of points.
    pub fn number_of_points(&self) -> usize {
        self.points.len()
    }

    /// Number of cells: the vertex cells (if any), the line cells and the triangles.
    pub fn number_of_cells(&self) -> usize {
        self.vertex_count() + self.lines.len() + self.triangles.len()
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
        let outside =
            |cell: &[u32]| cell.iter().find(|&&p| usize::try_from(p).map_or(true, |p| p >= n_points)).copied();
        let lines = self.lines.iter().enumerate().map(|(i, c)| ("line", i, outside(c)));
        let triangles = self.triangles.iter().enumerate().map(|(i, c)| ("triangle", i, outside(c)));
        if let Some((kind, k, Some(point))) = lines.chain(triangles).find(|c| c.2.is_some()) {
            return Err(invalid(format!("{kind} {k} refers to point {point}, but there are only {n_points} points")));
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

    /// The cells' `connectivity`, `offsets` and `types`.
    fn cells(&self) -> (Vec<i64>, Vec<i64>, Vec<u8>) {
        let vertices = self.vertex_count();
        let mut connectivity: Vec<i64> = (0..vertices as i64).collect();
        connectivity.extend(self.lines.iter().flatten().chain(self.triangles.iter().flatten()).map(|&p| i64::from(p)));
        let mut offsets: Vec<i64> = (1..=vertices as i64).collect();
        let mut end = vertices as i64;
        for size in std::iter::repeat_n(2, self.lines.len()).chain(std::iter::repeat_n(3, self.triangles.len())) {
            end += size;
            offsets.push(end);
        }
        let mut types = vec![VTK_VERTEX; vertices];
        types.extend(std::iter::repeat_n(VTK_LINE, self.lines.len()));
        types.extend(std::iter::repeat_n(VTK_TRIANGLE, self.triangles.len()));
        (connectivity, offsets, types)
    }

    fn write_xml(&self, w: &mut dyn Write) -> io::Result<()> {
        let (connectivity, offsets, types) = self.cells();
        let named = |section, arrays: &[NamedArray<'a>]| -> Vec<Array<'a>> {
            arrays.iter().map(|a| Array { section, name: escape_attribute(&a.name), values: a.values }).collect()
        };
        let mut arrays = named(Section::PointData, &self.point_data);
        arrays.extend(named(Section::CellData, &self.cell_data));
        arrays.push(Array { section: Section::Points, name: "Points".into(), values: DataValues::Vec3(self.points) });
        for (name, values) in [
            ("connectivity", DataValues::I64(&connectivity)),
            ("offsets", DataValues::I64(&offsets)),
            ("types", DataValues::U8(&types)),
        ] {
            arrays.push(Array { section: Section::Cells, name: name.into(), values });
        }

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
        let mut offset = 0;
        for section in [Section::PointData, Section::CellData, Section::Points, Section::Cells] {
            writeln!(w, "      <{}>", section.tag())?;
            for array in arrays.iter().filter(|a| a.section == section) {
                let components = match array.values.components() {
                    1 => String::new(),
                    n => format!(r#" NumberOfComponents="{n}""#),
                };
                let start = format!(
                    r#"        <DataArray type="{}" Name="{}"{components}"#,
                    array.values.vtk_type(),
                    array.name
                );
                match self.encoding {
                    VtkEncoding::Ascii => {
                        writeln!(w, r#"{start} format="ascii">"#)?;
                        array.values.write_ascii(w)?;
                        writeln!(w, "        </DataArray>")?;
                    }
                    VtkEncoding::Base64 => {
                        writeln!(w, r#"{start} format="appended" offset="{offset}"/>"#)?;
                        offset += encoded_len(HEADER_BYTES) + encoded_len(array.values.byte_len());
                    }
                }
            }
            writeln!(w, "      </{}>", section.tag())?;
        }
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </UnstructuredGrid>")?;
        if self.encoding == VtkEncoding::Base64 {
            write!(w, "  <AppendedData encoding=\"base64\">\n   _")?;
            let (mut bytes, mut text) = (Vec::new(), Vec::new());
            for array in &arrays {
                bytes.clear();
                text.clear();
                encode(&(array.values.byte_len() as u64).to_le_bytes(), &mut text);
                array.values.extend_bytes(&mut bytes);
                encode(&bytes, &mut text);
                w.write_all(&text)?;
            }
            writeln!(w, "\n  </AppendedData>")?;
        }
        writeln!(w, "</VTKFile>")
    }
}

/// The sections of a piece that hold data arrays, in the order of the file.
#[derive(Clone, Copy, PartialEq)]
enum Section {
    PointData,
    CellData,
    Points,
    Cells,
}

impl Section {
    fn tag(self) -> &'static str {
        match self {
            Section::PointData => "PointData",
            Section::CellData => "CellData",
            Section::Points => "Points",
            Section::Cells => "Cells",
        }
    }
}

/// One array of the file: where it goes, its name (attribute-escaped) and its values.
struct Array<'a> {
    section: Section,
    name: String,
    values: DataValues<'a>,
}
