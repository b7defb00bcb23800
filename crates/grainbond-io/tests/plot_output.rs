//! Pins the chart writers' output: the SVG is well-formed XML of the documented size that
//! contains the title, axis labels, marker and reference-line text; the PNG decodes with the
//! requested size, is not a blank or uniform image, and shows rendered glyphs of the embedded
//! font in the title band (so text really is drawn without any system font); log axes and
//! the force-displacement convenience chart render; `write_svg_and_png` writes both files.

use std::path::Path;

use grainbond_io::{
    Chart, HLine, Marker, SVG_SIZE, Series, SeriesStyle, force_displacement_chart, write_png, write_svg,
    write_svg_and_png,
};

fn sample_chart() -> Chart {
    let mut chart = Chart::new("Breakage of a bonded pair", "displacement (µm)", "force (N)");
    let curve: Vec<(f64, f64)> = (0..=50)
        .map(|i| {
            let d = f64::from(i) * 0.2;
            (d, 12.3 * (d / 4.0) * (1.0 - d / 4.0).exp())
        })
        .collect();
    chart.series.push(Series::new("simulation", curve, SeriesStyle::Line));
    chart.series.push(Series::new(
        "experiment",
        vec![(1.0, 6.0), (3.0, 11.0), (5.0, 12.0), (8.0, 9.0)],
        SeriesStyle::Points,
    ));
    chart.markers.push(Marker::new("peak 12.3 N", 4.0, 12.3));
    chart.hlines.push(HLine::new("experiment 10 N", 10.0));
    chart
}

/// Decoded RGB(A) pixels: (width, height, bytes per pixel, data).
fn decode_png(path: &Path) -> (u32, u32, usize, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut data = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut data).unwrap();
    data.truncate(info.buffer_size());
    (info.width, info.height, info.color_type.samples(), data)
}

#[test]
fn svg_is_xml_with_the_title_and_annotations() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("chart.svg");
    write_svg(&sample_chart(), &path).unwrap();

    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some(SVG_SIZE.0.to_string().as_str()));
    assert_eq!(root.attribute("height"), Some(SVG_SIZE.1.to_string().as_str()));
    let texts: Vec<&str> =
        doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).map(str::trim).collect();
    for expected in [
        "Breakage of a bonded pair",
        "displacement (µm)",
        "force (N)",
        "peak 12.3 N",
        "experiment 10 N",
        "simulation",
        "experiment",
    ] {
        assert!(texts.contains(&expected), "missing text {expected:?} in {texts:?}");
    }
    // Data is drawn: a polyline for the line series, circles for the points.
    assert!(doc.descendants().any(|n| n.has_tag_name("polyline")));
    assert!(doc.descendants().filter(|n| n.has_tag_name("circle")).count() >= 4);
}

#[test]
fn png_has_the_requested_size_and_rendered_text() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("chart.png");
    let (width, height) = (640, 480);
    write_png(&sample_chart(), &path, width, height).unwrap();

    let (w, h, channels, data) = decode_png(&path);
    assert_eq!((w, h), (width, height));
    assert!(channels >= 3);
    let pixel = |x: u32, y: u32| {
        let i = (y as usize * w as usize + x as usize) * channels;
        [data[i], data[i + 1], data[i + 2]]
    };
    let background = pixel(0, 0);
    assert_eq!(background, [255, 255, 255], "white background");

    // Non-uniform: many pixels differ from the background overall.
    let differing =
        (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| pixel(x, y) != background).count();
    assert!(differing > 5_000, "only {differing} non-background pixels");

    // The title band (top 10 %, above the plot frame) holds only the caption: if the font
    // renders, it contains dark, anti-aliased glyph pixels spread over the width of the text.
    let band = h / 10;
    let mut dark_columns = std::collections::BTreeSet::new();
    let mut grey_levels = std::collections::BTreeSet::new();
    for y in 0..band {
        for x in 0..w {
            let p = pixel(x, y);
            if p != background {
                grey_levels.insert(p);
                if p.iter().all(|&c| c < 128) {
                    dark_columns.insert(x);
                }
            }
        }
    }
    assert!(dark_columns.len() > 100, "title glyphs span {} columns", dark_columns.len());
    assert!(grey_levels.len() > 5, "anti-aliasing gives intermediate shades");
    let leftmost = *dark_columns.first().unwrap();
    let rightmost = *dark_columns.last().unwrap();
    assert!(leftmost > w / 10 && rightmost < w - w / 10, "title is centred");
}

#[test]
fn write_svg_and_png_writes_both_files_next_to_the_stem() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("run.3").join("force");
    std::fs::create_dir_all(stem.parent().unwrap()).unwrap();
    write_svg_and_png(&sample_chart(), &stem).unwrap();
    let svg = dir.path().join("run.3/force.svg");
    let png = dir.path().join("run.3/force.png");
    roxmltree::Document::parse(&std::fs::read_to_string(svg).unwrap()).unwrap();
    let (w, h, _, _) = decode_png(&png);
    assert_eq!((w, h), (1800, 1200));
    assert_eq!(std::fs::read_dir(stem.parent().unwrap()).unwrap().count(), 2);
}

#[test]
fn log_axes_render() {
    let dir = tempfile::tempdir().unwrap();
    let mut chart = Chart::new("Kinetic energy", "time (s)", "energy (J)");
    chart.x_log = true;
    chart.y_log = true;
    let decay: Vec<(f64, f64)> = (1..=40)
        .map(|i| {
            let t = 1e-6 * f64::from(i).powi(2);
            (t, 1e-3 * (-t * 2e3).exp() + 1e-9)
        })
        .collect();
    chart.series.push(Series::new("kinetic", decay, SeriesStyle::LineAndPoints));
    chart.hlines.push(HLine::new("threshold 1e-6 J", 1e-6));
    for (x_log, y_log) in [(true, true), (true, false), (false, true)] {
        chart.x_log = x_log;
        chart.y_log = y_log;
        let stem = dir.path().join(format!("energy_{x_log}_{y_log}"));
        write_svg_and_png(&chart, &stem).unwrap();
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
    }

    // Zero cannot be shown on a log axis.
    chart.y_log = true;
    chart.hlines.push(HLine::new("zero", 0.0));
    let err = write_svg(&chart, &dir.path().join("bad.svg")).unwrap_err();
    assert!(err.to_string().contains("reference line \"zero\""), "{err}");
}

#[test]
fn force_displacement_chart_picks_units_and_annotates() {
    let displacement: Vec<f64> = (0..=100).map(|i| f64::from(i) * 5e-8).collect();
    let force: Vec<f64> = displacement.iter().map(|&d| 30.0 * (d / 2e-6) * (1.0 - d / 2e-6).exp() + 1.0).collect();
    let chart = force_displacement_chart("Pair test", &displacement, &force, (2e-6, 31.0), 4.2).unwrap();
    assert_eq!(chart.x_label, "displacement (µm)");
    assert_eq!(chart.y_label, "force (N)");
    assert_eq!(chart.markers[0].label, "peak 31 N");
    assert!((chart.markers[0].x - 2.0).abs() < 1e-9);
    assert_eq!(chart.hlines[0].label, "residual 4.2 N");
    assert_eq!(chart.hlines[0].y, 4.2);
    let last = chart.series[0].points.last().unwrap();
    assert!((last.0 - 5.0).abs() < 1e-9);

    let millimetres: Vec<f64> = displacement.iter().map(|d| d * 1e3).collect();
    let chart = force_displacement_chart("Big", &millimetres, &force, (2e-3, 31.0), 4.2).unwrap();
    assert_eq!(chart.x_label, "displacement (mm)");
    assert!((chart.series[0].points.last().unwrap().0 - 5.0).abs() < 1e-9);

    let err = force_displacement_chart("Mismatch", &displacement, &force[1..], (0.0, 0.0), 0.0).unwrap_err();
    assert!(err.to_string().contains("101 displacements but 100 forces"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let chart = force_displacement_chart("Pair test", &displacement, &force, (2e-6, 31.0), 4.2).unwrap();
    write_svg_and_png(&chart, &dir.path().join("fd")).unwrap();
}

#[test]
fn png_size_limits_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tiny.png");
    for (w, h) in [(0, 0), (10, 10), (100_000, 600)] {
        assert!(write_png(&sample_chart(), &path, w, h).is_err());
    }
    assert!(!path.exists());
}

#[test]
fn an_empty_chart_still_renders() {
    let dir = tempfile::tempdir().unwrap();
    write_svg_and_png(&Chart::new("Nothing yet", "x", "y"), &dir.path().join("empty")).unwrap();
}
