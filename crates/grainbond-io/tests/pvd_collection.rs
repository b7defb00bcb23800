//! Pins the `.pvd` collection: it exists (valid, empty) from creation on, is rewritten after
//! every addition so it always parses as a VTK `Collection` listing every entry added so far
//! with its time, references files relative to its own directory that exist, and rejects a
//! missing dataset or a non-finite time without changing the file.

use std::path::Path;

use grainbond_io::{DataValues, IoError, PvdCollection, VtuFile};

/// (timestep, file) of every `<DataSet>` in the collection file.
fn listed(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "VTKFile");
    assert_eq!(root.attribute("type"), Some("Collection"));
    let collection = root.children().find(|n| n.has_tag_name("Collection")).expect("<Collection>");
    collection
        .children()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| (n.attribute("timestep").unwrap().parse().unwrap(), n.attribute("file").unwrap().to_owned()))
        .collect()
}

fn write_frame(path: &Path) {
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    VtuFile::new(&points).vertex_per_point().point_data("radius", DataValues::F64(&[0.5, 0.5])).write(path).unwrap();
}

#[test]
fn lists_every_entry_after_every_addition() {
    let dir = tempfile::tempdir().unwrap();
    let pvd = dir.path().join("particles.pvd");
    let mut collection = PvdCollection::create(&pvd).unwrap();
    assert!(listed(&pvd).is_empty(), "valid and empty right after creation");

    let frames = dir.path().join("frames");
    std::fs::create_dir(&frames).unwrap();
    let times = [0.0, 2.5e-6, 5e-6, 1.0 / 3.0];
    for (i, &time) in times.iter().enumerate() {
        let file = frames.join(format!("particles_{i:04}.vtu"));
        write_frame(&file);
        collection.add(time, &file).unwrap();

        // After each addition the file on disk lists all entries so far, in order.
        let entries = listed(&pvd);
        assert_eq!(entries.len(), i + 1);
        for (j, (t, name)) in entries.iter().enumerate() {
            assert_eq!(t.to_bits(), times[j].to_bits());
            assert_eq!(name, &format!("frames/particles_{j:04}.vtu"));
            assert!(dir.path().join(name).is_file(), "{name} exists next to the .pvd");
        }
    }
    assert_eq!(collection.len(), times.len());
    let in_memory: Vec<(f64, String)> = collection.entries().map(|(t, f)| (t, f.to_owned())).collect();
    assert_eq!(in_memory, listed(&pvd));
}

#[test]
fn accepts_paths_already_relative_to_the_collection() {
    let dir = tempfile::tempdir().unwrap();
    let mut collection = PvdCollection::create(dir.path().join("bonds.pvd")).unwrap();
    write_frame(&dir.path().join("bonds_0000.vtu"));
    collection.add(0.0, Path::new("bonds_0000.vtu")).unwrap();
    collection.add(1.0, Path::new("./bonds_0000.vtu")).unwrap();
    let entries = listed(collection.path());
    assert_eq!(entries[0].1, "bonds_0000.vtu");
    assert_eq!(entries[1].1, "bonds_0000.vtu");
}

#[test]
fn rejects_missing_files_and_non_finite_times_without_changing_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let pvd = dir.path().join("run.pvd");
    let mut collection = PvdCollection::create(&pvd).unwrap();
    let file = dir.path().join("frame.vtu");
    write_frame(&file);
    collection.add(0.0, &file).unwrap();
    let before = std::fs::read(&pvd).unwrap();

    let err = collection.add(1.0, &dir.path().join("missing.vtu")).unwrap_err();
    assert!(matches!(err, IoError::Invalid { .. }));
    assert!(err.to_string().contains("missing.vtu"), "{err}");

    let err = collection.add(f64::NAN, &file).unwrap_err();
    assert!(matches!(err, IoError::NonFinite { index: 1, .. }), "{err}");
    assert!(err.to_string().contains("timestep"), "{err}");

    assert_eq!(std::fs::read(&pvd).unwrap(), before);
    assert_eq!(collection.len(), 1);
}
