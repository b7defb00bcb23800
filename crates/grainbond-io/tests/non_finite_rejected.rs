//! Pins the no-NaN contract: the CSV (table and log), JSON, VTU and chart writers refuse NaN
//! and infinities with an error naming the file, the column / array / field and the index,
//! and write nothing.

use std::path::Path;

use grainbond_io::{
    Chart, CsvValue, DataValues, HLine, IoError, Marker, Series, SeriesStyle, SeriesTable, VtuFile, write_csv,
    write_json, write_png, write_svg,
};
use serde::Serialize;

/// Asserts `err` mentions each of `parts`, and that `path` was not created.
fn assert_names(err: &IoError, path: &Path, parts: &[&str]) {
    let message = err.to_string();
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
    assert!(!path.exists(), "{} was written", path.display());
}

#[test]
fn series_table_rejects_non_finite_rows() {
    let mut table = SeriesTable::new(["time_s", "force_n"]);
    table.push_row(&[0.0, 1.0]).unwrap();
    let err = table.push_row(&[1e-6, f64::NAN]).unwrap_err();
    assert!(matches!(err, IoError::Rejected { .. }));
    let message = err.to_string();
    assert!(message.contains("row 1") && message.contains("\"force_n\""), "{message}");
    let err = table.push_row(&[f64::NEG_INFINITY, 0.0]).unwrap_err();
    assert!(err.to_string().contains("\"time_s\""), "{err}");
    assert_eq!(table.len(), 1, "rejected rows are not kept");
}

#[test]
fn csv_log_rejects_non_finite_floats_and_text() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken_bonds.csv");
    let header = ["bond", "mode", "force_n"];
    let good = || -> Vec<CsvValue> { vec![1_u32.into(), "tension".into(), 2.5.into()] };
    let rows = vec![good(), good(), vec![7_u32.into(), "shear".into(), f64::INFINITY.into()]];
    let err = write_csv(&path, &header, rows).unwrap_err();
    assert!(matches!(err, IoError::NonFinite { index: 2, .. }), "{err}");
    assert_names(&err, &path, &["broken_bonds.csv", "column \"force_n\"", "index 2"]);

    let rows = vec![vec![CsvValue::from(3_u32), "NaN".into(), 1.0.into()]];
    let err = write_csv(&path, &header, rows).unwrap_err();
    assert_names(&err, &path, &["column \"mode\"", "index 0"]);
}

#[test]
fn json_rejects_non_finite_fields() {
    #[derive(Serialize)]
    struct Particle {
        id: u32,
        radius: f64,
    }
    #[derive(Serialize)]
    struct Snapshot {
        time_s: f64,
        particles: Vec<Particle>,
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("snapshot.json");
    let snapshot = Snapshot {
        time_s: 1e-3,
        particles: vec![Particle { id: 0, radius: 1e-3 }, Particle { id: 1, radius: f64::NAN }],
    };
    let err = write_json(&path, &snapshot).unwrap_err();
    assert_names(&err, &path, &["snapshot.json", "particles[1].radius", "NaN"]);

    let err = write_json(&path, &vec![0.0_f32, f32::INFINITY]).unwrap_err();
    assert_names(&err, &path, &["[1]", "inf"]);
}

#[test]
fn vtu_rejects_non_finite_points_and_arrays() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frame.vtu");
    let points = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];

    let bad_points = [[0.0; 3], [0.0, f64::NAN, 0.0]];
    let err = VtuFile::new(&bad_points).write(&path).unwrap_err();
    assert!(matches!(err, IoError::NonFinite { index: 1, .. }), "{err}");
    assert_names(&err, &path, &["frame.vtu", "points", "index 1"]);

    let err = VtuFile::new(&points)
        .point_data("radius", DataValues::F64(&[1.0, 1.0, f64::INFINITY]))
        .write(&path)
        .unwrap_err();
    assert_names(&err, &path, &["point data \"radius\"", "index 2", "inf"]);

    let err = VtuFile::new(&points)
        .point_data("velocity", DataValues::Vec3(&[[0.0; 3], [0.0, 0.0, f64::NAN], [0.0; 3]]))
        .write(&path)
        .unwrap_err();
    assert_names(&err, &path, &["point data \"velocity\"", "index 1"]);

    let err = VtuFile::new(&points)
        .lines(&[[0, 1], [1, 2]])
        .cell_data("normal_force", DataValues::F64(&[f64::NAN, 1.0]))
        .write(&path)
        .unwrap_err();
    assert_names(&err, &path, &["cell data \"normal_force\"", "index 0"]);
}

#[test]
fn charts_reject_non_finite_series_markers_and_lines() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("chart.svg");
    let png = dir.path().join("chart.png");
    let base = || {
        let mut chart = Chart::new("t", "x", "y");
        chart.series.push(Series::new("force", vec![(0.0, 0.0), (1.0, 2.0)], SeriesStyle::Line));
        chart
    };

    let mut chart = base();
    chart.series[0].points.push((f64::NAN, 1.0));
    let err = write_svg(&chart, &svg).unwrap_err();
    assert!(matches!(err, IoError::NonFinite { index: 2, .. }), "{err}");
    assert_names(&err, &svg, &["chart.svg", "series \"force\" (x)", "index 2"]);
    let err = write_png(&chart, &png, 800, 600).unwrap_err();
    assert_names(&err, &png, &["chart.png", "series \"force\"", "index 2"]);

    let mut chart = base();
    chart.markers.push(Marker::new("peak", 1.0, f64::INFINITY));
    let err = write_svg(&chart, &svg).unwrap_err();
    assert_names(&err, &svg, &["marker \"peak\" (y)", "index 0"]);

    let mut chart = base();
    chart.hlines.push(HLine::new("experiment", f64::NAN));
    let err = write_png(&chart, &png, 800, 600).unwrap_err();
    assert_names(&err, &png, &["reference line \"experiment\"", "index 0"]);
}
