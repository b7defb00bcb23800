//! Pins the `.vtu` format: a file written by `VtuFile` is read back by an independent strict
//! XML parser (roxmltree) and, in base64 appended data, a base64 decoder of its own; it must be
//! a VTK `UnstructuredGrid` whose piece declares the right point and cell counts, whose every
//! `DataArray` holds exactly components × count values, whose connectivity / offsets / types
//! describe the vertex, line and triangle cells given, and whose values (coordinates, f64 /
//! i32 / u32 scalars, 3-vectors) round-trip bit for bit, in both encodings. The appended data
//! follow VTK's layout: per array a `UInt64` byte count and the bytes, base64-encoded apart,
//! each array's `offset` the characters before it after the leading `_`.

use std::path::Path;

use grainbond_io::{DataValues, IoError, VtkEncoding, VtuFile};
use roxmltree::{Document, Node};

/// Decodes padded base64 (RFC 4648); panics on anything else.
fn base64_decode(text: &[u8]) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => u32::from(c - b'A'),
        b'a'..=b'z' => u32::from(c - b'a') + 26,
        b'0'..=b'9' => u32::from(c - b'0') + 52,
        b'+' => 62,
        b'/' => 63,
        other => panic!("not a base64 digit: {other:?}"),
    };
    assert_eq!(text.len() % 4, 0, "base64 comes in groups of 4");
    let mut out = Vec::new();
    for group in text.chunks(4) {
        let pad = group.iter().rev().take_while(|&&c| c == b'=').count();
        let n = group[..4 - pad].iter().fold(0u32, |n, &c| n << 6 | value(c)) << (6 * pad);
        out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
    }
    out
}

/// The characters after the `_` of the `<AppendedData encoding="base64">` section, if any.
fn appended(text: &str) -> Option<&str> {
    let start = text.find(r#"<AppendedData encoding="base64">"#)?;
    let data = &text[start..];
    let underscore = data.find('_').unwrap() + 1;
    let end = data.find("</AppendedData>").unwrap();
    Some(data[underscore..end].trim_end())
}

/// The bytes of an appended array: its header's count, then that many bytes, each part
/// decoded on its own; returns them with the characters they took.
fn appended_bytes(data: &str, offset: usize) -> (Vec<u8>, usize) {
    let header = base64_decode(&data.as_bytes()[offset..offset + 12]);
    let count = u64::from_le_bytes(header.try_into().unwrap()) as usize;
    let chars = count.div_ceil(3) * 4;
    let bytes = base64_decode(&data.as_bytes()[offset + 12..offset + 12 + chars]);
    assert_eq!(bytes.len(), count);
    (bytes, 12 + chars)
}

/// The values of a `DataArray` as numbers (every VTK type here fits an f64 or an i128 exactly;
/// floats are compared by bits), from the text or the appended data.
#[derive(Debug, PartialEq)]
enum Value {
    Float(u64),
    Int(i128),
}

fn values(array: Node<'_, '_>, text: &str) -> Vec<Value> {
    let kind = array.attribute("type").unwrap();
    match array.attribute("format") {
        Some("ascii") => array
            .text()
            .unwrap_or("")
            .split_whitespace()
            .map(|t| match kind {
                "Float64" => Value::Float(t.parse::<f64>().unwrap().to_bits()),
                _ => Value::Int(t.parse().unwrap()),
            })
            .collect(),
        Some("appended") => {
            let offset: usize = array.attribute("offset").unwrap().parse().unwrap();
            let (bytes, _) = appended_bytes(appended(text).unwrap(), offset);
            let size = match kind {
                "Float64" | "Int64" | "UInt64" => 8,
                "Int32" | "UInt32" => 4,
                "UInt8" => 1,
                other => panic!("unexpected type {other}"),
            };
            assert_eq!(bytes.len() % size, 0);
            bytes
                .chunks(size)
                .map(|b| match (kind, b.len()) {
                    ("Float64", _) => Value::Float(u64::from_le_bytes(b.try_into().unwrap())),
                    ("Int64", _) => Value::Int(i64::from_le_bytes(b.try_into().unwrap()).into()),
                    ("UInt64", _) => Value::Int(u64::from_le_bytes(b.try_into().unwrap()).into()),
                    ("Int32", _) => Value::Int(i32::from_le_bytes(b.try_into().unwrap()).into()),
                    ("UInt32", _) => Value::Int(u32::from_le_bytes(b.try_into().unwrap()).into()),
                    _ => Value::Int(b[0].into()),
                })
                .collect()
        }
        other => panic!("unexpected format {other:?}"),
    }
}

fn floats(array: Node<'_, '_>, text: &str) -> Vec<u64> {
    values(array, text).into_iter().map(|v| if let Value::Float(b) = v { b } else { panic!("{v:?}") }).collect()
}

fn ints(array: Node<'_, '_>, text: &str) -> Vec<i128> {
    values(array, text).into_iter().map(|v| if let Value::Int(i) = v { i } else { panic!("{v:?}") }).collect()
}

fn find_array<'a, 'i>(section: Node<'a, 'i>, name: &str) -> Node<'a, 'i> {
    section
        .children()
        .find(|n| n.has_tag_name("DataArray") && n.attribute("Name") == Some(name))
        .unwrap_or_else(|| panic!("no DataArray {name}"))
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Node<'a, 'i> {
    node.children()
        .find(|n| n.has_tag_name(tag))
        .unwrap_or_else(|| panic!("no <{tag}> in <{}>", node.tag_name().name()))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// Checks the structure common to every grid and returns (points, cells) counts; in appended
/// data, also that the arrays follow each other from offset 0 and fill the section exactly.
fn check_structure(doc: &Document<'_>, text: &str) -> (usize, usize) {
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "VTKFile");
    assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
    assert_eq!(root.attribute("header_type"), Some("UInt64"));
    assert!(matches!(root.attribute("version"), Some("0.1" | "1.0")));
    let piece = child(child(root, "UnstructuredGrid"), "Piece");
    let n_points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
    let n_cells: usize = piece.attribute("NumberOfCells").unwrap().parse().unwrap();

    // Every DataArray anywhere holds exactly components × count values.
    let mut next_offset = 0;
    for array in doc.descendants().filter(|n| n.has_tag_name("DataArray")) {
        let components: usize = array.attribute("NumberOfComponents").map_or(1, |c| c.parse().unwrap());
        let parent = array.parent_element().unwrap().tag_name().name();
        let expected = match (parent, array.attribute("Name")) {
            ("Points" | "PointData", _) => components * n_points,
            ("CellData", _) | ("Cells", Some("offsets" | "types")) => components * n_cells,
            ("Cells", Some("connectivity")) => {
                let offsets = ints(find_array(child(piece, "Cells"), "offsets"), text);
                offsets.last().map_or(0, |&o| o as usize)
            }
            other => panic!("unexpected DataArray {other:?}"),
        };
        assert_eq!(values(array, text).len(), expected, "DataArray {:?} in <{parent}>", array.attribute("Name"));
        if array.attribute("format") == Some("appended") {
            let offset: usize = array.attribute("offset").unwrap().parse().unwrap();
            assert_eq!(offset, next_offset, "{:?}", array.attribute("Name"));
            next_offset += appended_bytes(appended(text).unwrap(), offset).1;
        }
    }
    if let Some(data) = appended(text) {
        assert_eq!(data.len(), next_offset, "the appended section holds the arrays and nothing else");
    }
    (n_points, n_cells)
}

#[test]
fn particles_and_bonds_round_trip() {
    for encoding in [VtkEncoding::Base64, VtkEncoding::Ascii] {
        round_trip(encoding);
    }
}

fn round_trip(encoding: VtkEncoding) {
    let dir = tempfile::tempdir().unwrap();
    let points =
        [[0.0, 0.0, 0.0], [1.0 / 3.0, -2.5e-7, 1e300], [f64::MIN_POSITIVE, -0.0, 123_456.789], [0.1, 0.2, 0.3]];
    let radius = [1e-3, 2e-3 / 3.0, 5e-324, 0.7];
    let velocity = [[0.1, -0.2, 0.3], [1e-9, 0.0, -1.0], [0.0; 3], [7.0, 8.0, 9.0]];
    let group = [0_u32, 1, u32::MAX, 2];
    let flag = [-1_i32, 0, i32::MIN, i32::MAX];
    let lines = [[0_u32, 1], [1, 2], [3, 0]];
    // Cell data: 4 vertex cells first, then 3 lines.
    let cell_id = [0_u32, 1, 2, 3, 4, 5, 6];
    let normal_force = [0.0, 0.0, 0.0, 0.0, 12.5, -1.0 / 7.0, 3e-12];
    let shear = [[0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [1.0, 2.0, 3.0], [0.5; 3], [-4.0; 3]];

    let path = dir.path().join("grid.vtu");
    VtuFile::new(&points)
        .encoding(encoding)
        .vertex_per_point()
        .lines(&lines)
        .point_data("radius", DataValues::F64(&radius))
        .point_data("velocity", DataValues::Vec3(&velocity))
        .point_data("group", DataValues::U32(&group))
        .point_data("flag", DataValues::I32(&flag))
        .cell_data("cell_id", DataValues::U32(&cell_id))
        .cell_data("normal_force", DataValues::F64(&normal_force))
        .cell_data("shear", DataValues::Vec3(&shear))
        .write(&path)
        .unwrap();

    let text = read(&path);
    let doc = Document::parse(&text).expect("well-formed XML");
    assert_eq!(check_structure(&doc, &text), (4, 7));
    let format = if encoding == VtkEncoding::Ascii { "ascii" } else { "appended" };
    assert!(doc.descendants().filter(|n| n.has_tag_name("DataArray")).all(|n| n.attribute("format") == Some(format)));
    let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();

    // Points.
    let coords = floats(find_array(child(piece, "Points"), "Points"), &text);
    let expected: Vec<f64> = points.iter().flatten().copied().collect();
    assert_eq!(coords, bits(&expected));

    // Cells: vertices 0..4, then the line pairs.
    let cells = child(piece, "Cells");
    let connectivity = ints(find_array(cells, "connectivity"), &text);
    assert_eq!(connectivity, [0, 1, 2, 3, 0, 1, 1, 2, 3, 0]);
    let offsets = ints(find_array(cells, "offsets"), &text);
    assert_eq!(offsets, [1, 2, 3, 4, 6, 8, 10]);
    let types = ints(find_array(cells, "types"), &text);
    assert_eq!(types, [1, 1, 1, 1, 3, 3, 3]);
    // Consistency: offsets strictly increase, each step is the cell's point count.
    let mut previous = 0;
    for (offset, kind) in offsets.iter().zip(&types) {
        let size = offset - previous;
        assert_eq!(size, if *kind == 1 { 1 } else { 2 });
        previous = *offset;
    }
    assert_eq!(previous as usize, connectivity.len());

    // Point data.
    let point_data = child(piece, "PointData");
    let radius_array = find_array(point_data, "radius");
    assert_eq!(radius_array.attribute("type"), Some("Float64"));
    assert_eq!(floats(radius_array, &text), bits(&radius));
    let velocity_array = find_array(point_data, "velocity");
    assert_eq!(velocity_array.attribute("NumberOfComponents"), Some("3"));
    let flat: Vec<f64> = velocity.iter().flatten().copied().collect();
    assert_eq!(floats(velocity_array, &text), bits(&flat));
    let group_array = find_array(point_data, "group");
    assert_eq!(group_array.attribute("type"), Some("UInt32"));
    let expected: Vec<i128> = group.iter().map(|&g| g.into()).collect();
    assert_eq!(ints(group_array, &text), expected);
    let flag_array = find_array(point_data, "flag");
    assert_eq!(flag_array.attribute("type"), Some("Int32"));
    let expected: Vec<i128> = flag.iter().map(|&g| g.into()).collect();
    assert_eq!(ints(flag_array, &text), expected);

    // Cell data.
    let cell_data = child(piece, "CellData");
    assert_eq!(floats(find_array(cell_data, "normal_force"), &text), bits(&normal_force));
    let flat: Vec<f64> = shear.iter().flatten().copied().collect();
    assert_eq!(floats(find_array(cell_data, "shear"), &text), bits(&flat));
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn bonds_only_grid_and_empty_grid_are_valid() {
    let dir = tempfile::tempdir().unwrap();
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let path = dir.path().join("bonds.vtu");
    VtuFile::new(&points).lines(&[[0, 1], [1, 2]]).cell_data("g", DataValues::F64(&[0.25, 1.0])).write(&path).unwrap();
    let text = read(&path);
    let doc = Document::parse(&text).unwrap();
    assert_eq!(check_structure(&doc, &text), (3, 2));

    let path = dir.path().join("empty.vtu");
    VtuFile::new(&[]).vertex_per_point().write(&path).unwrap();
    let text = read(&path);
    assert_eq!(check_structure(&Document::parse(&text).unwrap(), &text), (0, 0));
}

#[test]
fn triangles_follow_the_lines() {
    let dir = tempfile::tempdir().unwrap();
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
    let path = dir.path().join("square.vtu");
    VtuFile::new(&points)
        .lines(&[[0, 2]])
        .triangles(&[[0, 1, 2], [0, 2, 3]])
        .cell_data("side", DataValues::U8(&[0, 1, 2]))
        .write(&path)
        .unwrap();
    let text = read(&path);
    let doc = Document::parse(&text).unwrap();
    assert_eq!(check_structure(&doc, &text), (4, 3));
    let cells = child(doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap(), "Cells");
    assert_eq!(ints(find_array(cells, "connectivity"), &text), [0, 2, 0, 1, 2, 0, 2, 3]);
    assert_eq!(ints(find_array(cells, "offsets"), &text), [2, 5, 8]);
    assert_eq!(ints(find_array(cells, "types"), &text), [3, 5, 5]);
    let err = VtuFile::new(&points).triangles(&[[0, 1, 4]]).write(&path).unwrap_err();
    assert!(err.to_string().contains("triangle 0 refers to point 4"), "{err}");
}

#[test]
fn names_are_escaped_in_attributes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("names.vtu");
    VtuFile::new(&[[0.0; 3]]).point_data("force <N> & \"more\"", DataValues::F64(&[1.0])).write(&path).unwrap();
    let text = read(&path);
    let doc = Document::parse(&text).unwrap();
    assert!(doc.descendants().any(|n| n.attribute("Name") == Some("force <N> & \"more\"")));
}

#[test]
fn wrong_lengths_bad_indices_and_bad_names_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.vtu");
    let points = [[0.0; 3], [1.0, 0.0, 0.0]];

    let err = VtuFile::new(&points).point_data("radius", DataValues::F64(&[1.0])).write(&path).unwrap_err();
    assert!(matches!(&err, IoError::Length { what, expected: 2, actual: 1, .. } if what.contains("radius")), "{err}");

    // Cell data must count vertex cells and line cells together.
    let err = VtuFile::new(&points)
        .vertex_per_point()
        .lines(&[[0, 1]])
        .cell_data("normal_force", DataValues::F64(&[1.0]))
        .write(&path)
        .unwrap_err();
    assert!(matches!(&err, IoError::Length { expected: 3, actual: 1, .. }), "{err}");

    let err = VtuFile::new(&points).lines(&[[0, 2]]).write(&path).unwrap_err();
    assert!(matches!(err, IoError::Invalid { .. }));
    assert!(err.to_string().contains("line 0 refers to point 2"), "{err}");

    let err = VtuFile::new(&points)
        .point_data("r", DataValues::F64(&[1.0, 1.0]))
        .point_data("r", DataValues::F64(&[1.0, 1.0]))
        .write(&path)
        .unwrap_err();
    assert!(err.to_string().contains("more than once"), "{err}");

    let err = VtuFile::new(&points).point_data("", DataValues::U32(&[1, 1])).write(&path).unwrap_err();
    assert!(err.to_string().contains("empty name"), "{err}");

    assert!(!path.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
