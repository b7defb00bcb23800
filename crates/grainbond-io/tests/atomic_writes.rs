//! Pins the all-or-nothing contract: a write whose closure fails (or panics) leaves no
//! target and no temporary file behind, an existing target is untouched when a write fails,
//! every writer of the crate (CSV, JSON, VTU, PVD, SVG, PNG) leaves an existing file intact
//! when it rejects its data, and a successful write leaves only the target in the directory.

use std::path::Path;

use grainbond_io::{
    Chart, CsvValue, DataValues, IoError, Series, SeriesStyle, SeriesTable, VtuFile, write_atomically, write_csv,
    write_json, write_png, write_svg,
};

fn directory_entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn failing_closure_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let err = write_atomically(&path, |w| {
        w.write_all(b"half a file")?;
        Err(std::io::Error::other("disk on fire"))
    })
    .unwrap_err();
    assert!(matches!(&err, IoError::Io { path: p, .. } if p == &path));
    let message = err.to_string();
    assert!(message.contains("out.csv") && message.contains("disk on fire"), "{message}");
    assert!(directory_entries(dir.path()).is_empty());
}

#[test]
fn failing_closure_leaves_existing_target_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.txt");
    std::fs::write(&path, "previous complete contents\n").unwrap();
    let result = write_atomically(&path, |w| {
        w.write_all(b"new but")?;
        Err(std::io::Error::other("interrupted"))
    });
    assert!(result.is_err());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "previous complete contents\n");
    assert_eq!(directory_entries(dir.path()), ["out.txt"]);
}

#[test]
fn panicking_closure_removes_its_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.txt");
    let outcome = std::panic::catch_unwind(|| {
        let _ = write_atomically(&path, |w| {
            w.write_all(b"partial")?;
            panic!("writer bug");
        });
    });
    assert!(outcome.is_err());
    assert!(directory_entries(dir.path()).is_empty());
}

#[test]
fn success_replaces_the_target_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.txt");
    std::fs::write(&path, "old").unwrap();
    write_atomically(&path, |w| w.write_all(b"new")).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
    assert_eq!(directory_entries(dir.path()), ["out.txt"]);
}

#[test]
fn missing_directory_is_an_io_error_naming_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no_such_dir").join("out.txt");
    let err = write_atomically(&path, |w| w.write_all(b"x")).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }));
    assert!(err.to_string().contains("no_such_dir"), "{err}");
}

#[test]
fn every_writer_keeps_an_existing_file_when_it_rejects_data() {
    let dir = tempfile::tempdir().unwrap();
    let original = b"complete earlier version\n";
    let prepare = |name: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, original).unwrap();
        path
    };

    // Streaming CSV: the bad row comes after good rows were already written to the temp file.
    let path = prepare("log.csv");
    let rows: Vec<Vec<CsvValue>> =
        vec![vec![1_u32.into(), 0.5.into()], vec![2_u32.into(), 0.25.into()], vec![3_u32.into(), f64::NAN.into()]];
    assert!(write_csv(&path, &["id", "force"], rows).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);

    let path = prepare("table.csv");
    assert!(SeriesTable::new(Vec::<String>::new()).write(&path).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);

    let path = prepare("summary.json");
    assert!(write_json(&path, &[1.0, f64::INFINITY]).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);

    let path = prepare("frame.vtu");
    let err = VtuFile::new(&[[0.0; 3]]).point_data("radius", DataValues::F64(&[f64::NAN])).write(&path);
    assert!(err.is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);

    let mut chart = Chart::new("t", "x", "y");
    chart.series.push(Series::new("s", vec![(0.0, f64::NAN)], SeriesStyle::Line));
    let path = prepare("chart.svg");
    assert!(write_svg(&chart, &path).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);
    let path = prepare("chart.png");
    assert!(write_png(&chart, &path, 900, 600).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), original);

    assert_eq!(
        directory_entries(dir.path()),
        ["chart.png", "chart.svg", "frame.vtu", "log.csv", "summary.json", "table.csv"]
    );
}
