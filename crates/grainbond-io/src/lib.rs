//! Output files of the grainbond DEM engine, for ParaView, spreadsheets and papers.
//!
//! The crate knows nothing about the physics: every writer takes plain slices, numbers and
//! names. What it guarantees for every file:
//!
//! - **All or nothing.** Each file is written to a temporary sibling, flushed, synced and
//!   renamed over the target ([`write_atomically`]), so a crash or an error never leaves a
//!   truncated file, and an existing file is only replaced by a complete new one.
//! - **No NaN or infinity in a file.** Writers check first and return an [`IoError`] naming
//!   the file, the array or column, and the index, instead of writing.
//! - **Exact numbers.** Floats are written in their shortest round-trip form: reading a CSV
//!   or VTK file back gives the same bits.
//! - **No panics on bad input**: wrong lengths, bad indices and names are errors.
//!
//! | file | writer |
//! | --- | --- |
//! | time series CSV | [`SeriesTable`] |
//! | mixed-type CSV log (e.g. broken bonds) | [`write_csv`] with [`CsvValue`] |
//! | JSON (parameters, summaries) | [`write_json`] |
//! | ParaView unstructured grid `.vtu` (base64 appended data or text) | [`VtuFile`] with [`DataValues`], [`VtkEncoding`] |
//! | ParaView time series `.pvd` | [`PvdCollection`] |
//! | SVG and PNG line charts | [`Chart`], [`write_svg`], [`write_png`], [`write_svg_and_png`], [`force_displacement_chart`] |
//!
//! ```
//! use grainbond_io::{DataValues, PvdCollection, SeriesTable, VtuFile, force_displacement_chart,
//!     write_svg_and_png};
//!
//! let out = tempfile::tempdir().unwrap();
//!
//! // Two particles joined by one bond, over three frames.
//! let mut force_log = SeriesTable::new(["time_s", "displacement_m", "force_n"]);
//! let mut particles = PvdCollection::create(out.path().join("particles.pvd")).unwrap();
//! let mut bonds = PvdCollection::create(out.path().join("bonds.pvd")).unwrap();
//! for frame in 0..3 {
//!     let time = frame as f64 * 1e-5;
//!     let gap = frame as f64 * 1e-6;
//!     let centres = [[0.0, 0.0, 0.0], [2e-3 + gap, 0.0, 0.0]];
//!     let force = [[0.0, 0.0, 0.0], [-4.0 * frame as f64, 0.0, 0.0]];
//!     let normal_force = [4.0 * frame as f64];
//!
//!     let file = out.path().join(format!("particles_{frame:04}.vtu"));
//!     VtuFile::new(&centres)
//!         .vertex_per_point()
//!         .point_data("radius", DataValues::F64(&[1e-3, 1e-3]))
//!         .point_data("force", DataValues::Vec3(&force))
//!         .write(&file)
//!         .unwrap();
//!     particles.add(time, &file).unwrap();
//!
//!     let file = out.path().join(format!("bonds_{frame:04}.vtu"));
//!     VtuFile::new(&centres)
//!         .lines(&[[0, 1]])
//!         .cell_data("normal_force_n", DataValues::F64(&normal_force))
//!         .write(&file)
//!         .unwrap();
//!     bonds.add(time, &file).unwrap();
//!
//!     force_log.push_row(&[time, gap, normal_force[0]]).unwrap();
//! }
//! force_log.write(&out.path().join("force.csv")).unwrap();
//!
//! // The force-displacement chart, as SVG and PNG.
//! let displacement: Vec<f64> = force_log.rows().map(|row| row[1]).collect();
//! let force: Vec<f64> = force_log.rows().map(|row| row[2]).collect();
//! let chart = force_displacement_chart("Bond test", &displacement, &force, (2e-6, 8.0), 0.0)
//!     .unwrap();
//! write_svg_and_png(&chart, &out.path().join("force_displacement")).unwrap();
//!
//! // A NaN never reaches a file: the error names the file, the array and the index.
//! let err = VtuFile::new(&[[0.0, 0.0, 0.0]])
//!     .point_data("radius", DataValues::F64(&[f64::NAN]))
//!     .write(&out.path().join("bad.vtu"))
//!     .unwrap_err();
//! assert!(err.to_string().contains(r#"point data "radius" has non-finite value NaN at index 0"#));
//! assert!(!out.path().join("bad.vtu").exists());
//! ```

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]
// No unsafe code here: the SIMD and prefetch intrinsics live in grainbond-geom.
#![forbid(unsafe_code)]

mod atomic;
mod csv;
mod error;
mod json;
mod number;
mod plot;
mod vtk;
mod xml;

pub use atomic::{TEMPORARY_TAG, write_atomically};
pub use csv::{CsvValue, SeriesTable, write_csv};
pub use error::IoError;
pub use json::write_json;
pub use plot::{
    Chart, HLine, Marker, SVG_SIZE, Series, SeriesStyle, force_displacement_chart, write_png, write_svg,
    write_svg_and_png,
};
pub use vtk::{DataValues, PvdCollection, VtkEncoding, VtuFile};
