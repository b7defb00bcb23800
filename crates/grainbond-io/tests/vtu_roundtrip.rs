//! Pins the `.vtu` format: a file written by `VtuFile` is read back by an independent strict
//! XML parser (roxmltree) and must be a VTK `UnstructuredGrid` whose piece declares the right
//! point and cell counts, whose every `DataArray` holds exactly components × count values,
//! whose connectivity / offsets / types describe the vertex and line cells given, and whose
//! values (coordinates, f64 / i32 / u32 scalars, 3-vectors) round-trip bit for bit.

use std::path::Path;

use grainbond_io::{DataValues, IoError, VtuFile};
use roxmltree::{Document, Node};

/// The values of a `DataArray` as text tokens.
fn tokens<'a>(array: Node<'a, '_>) -> Vec<&'a str> {
    array.text().unwrap_or("").split_whitespace().collect()
}

fn f64s(array: Node<'_, '_>) -> Vec<f64> {
    tokens(array).iter().map(|t| t.parse().unwrap()).collect()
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

/// Checks the structure common to every grid and returns (points, cells) counts.
fn check_structure(doc: &Document<'_>) -> (usize, usize) {
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "VTKFile");
    assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
    assert!(matches!(root.attribute("version"), Some("0.1" | "1.0")));
    let piece = child(child(root, "UnstructuredGrid"), "Piece");
    let n_points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
    let n_cells: usize = piece.attribute("NumberOfCells").unwrap().parse().unwrap();

    // Every DataArray anywhere holds exactly components × count values.
    for array in doc.descendants().filter(|n| n.has_tag_name("DataArray")) {
        assert_eq!(array.attribute("format"), Some("ascii"));
        let components: usize = array.attribute("NumberOfComponents").map_or(1, |c| c.parse().unwrap());
        let parent = array.parent_element().unwrap().tag_name().name();
        let expected = match (parent, array.attribute("Name")) {
            ("Points" | "PointData", _) => components * n_points,
            ("CellData", _) | ("Cells", Some("offsets" | "types")) => components * n_cells,
            ("Cells", Some("connectivity")) => {
                let offsets = f64s(find_array(child(piece, "Cells"), "offsets"));
                offsets.last().map_or(0, |&o| o as usize)
            }
            other => panic!("unexpected DataArray {other:?}"),
        };
        assert_eq!(tokens(array).len(), expected, "DataArray {:?} in <{parent}>", array.attribute("Name"));
    }
    (n_points, n_cells)
}

#[test]
fn particles_and_bonds_round_trip() {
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
    assert_eq!(check_structure(&doc), (4, 7));
    let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();

    // Points.
    let coords = f64s(find_array(child(piece, "Points"), "Points"));
    let expected: Vec<f64> = points.iter().flatten().copied().collect();
    assert_eq!(bits(&coords), bits(&expected));

    // Cells: vertices 0..4, then the line pairs.
    let cells = child(piece, "Cells");
    let connectivity: Vec<u64> = tokens(find_array(cells, "connectivity")).iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(connectivity, [0, 1, 2, 3, 0, 1, 1, 2, 3, 0]);
    let offsets: Vec<u64> = tokens(find_array(cells, "offsets")).iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(offsets, [1, 2, 3, 4, 6, 8, 10]);
    let types: Vec<u8> = tokens(find_array(cells, "types")).iter().map(|t| t.parse().unwrap()).collect();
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
    assert_eq!(bits(&f64s(radius_array)), bits(&radius));
    let velocity_array = find_array(point_data, "velocity");
    assert_eq!(velocity_array.attribute("NumberOfComponents"), Some("3"));
    let flat: Vec<f64> = velocity.iter().flatten().copied().collect();
    assert_eq!(bits(&f64s(velocity_array)), bits(&flat));
    let group_array = find_array(point_data, "group");
    assert_eq!(group_array.attribute("type"), Some("UInt32"));
    let group_back: Vec<u32> = tokens(group_array).iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(group_back, group);
    let flag_array = find_array(point_data, "flag");
    assert_eq!(flag_array.attribute("type"), Some("Int32"));
    let flag_back: Vec<i32> = tokens(flag_array).iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(flag_back, flag);

    // Cell data.
    let cell_data = child(piece, "CellData");
    assert_eq!(bits(&f64s(find_array(cell_data, "normal_force"))), bits(&normal_force));
    let flat: Vec<f64> = shear.iter().flatten().copied().collect();
    assert_eq!(bits(&f64s(find_array(cell_data, "shear"))), bits(&flat));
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
    assert_eq!(check_structure(&doc), (3, 2));

    let path = dir.path().join("empty.vtu");
    VtuFile::new(&[]).vertex_per_point().write(&path).unwrap();
    let text = read(&path);
    assert_eq!(check_structure(&Document::parse(&text).unwrap()), (0, 0));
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
