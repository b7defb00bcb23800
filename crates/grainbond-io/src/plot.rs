//! Line charts as SVG (for papers) and PNG (for quick looks), drawn with `plotters`.
//!
//! A [`Chart`] is plain data: title, axis labels (with units), optional logarithmic axes,
//! [`Series`] of points, annotated [`Marker`]s and horizontal reference lines ([`HLine`]).
//! The writers validate it (every value finite, log axes only positive values), choose the
//! axis ranges with a 5 % margin, render into memory and write the file atomically.
//!
//! Text is rendered with DejaVu Sans, embedded in the binary (see the `dejavu` crate) and
//! registered with plotters' pure-Rust `ab_glyph` text support under the family name
//! `sans-serif` on first use: no system font or library is needed at build or run time. The
//! SVG files name the generic `sans-serif` family, so viewers use their own sans-serif font.
//!
//! ```
//! use grainbond_io::{Chart, HLine, Marker, Series, SeriesStyle, write_svg_and_png};
//!
//! let mut chart = Chart::new("Uniaxial compression", "strain (-)", "stress (kPa)");
//! chart.series.push(Series::new(
//!     "simulation",
//!     vec![(0.0, 0.0), (0.01, 12.0), (0.02, 27.5), (0.03, 18.0)],
//!     SeriesStyle::LineAndPoints,
//! ));
//! chart.markers.push(Marker::new("peak 27.5 kPa", 0.02, 27.5));
//! chart.hlines.push(HLine::new("experiment 30 kPa", 30.0));
//!
//! let dir = tempfile::tempdir().unwrap();
//! write_svg_and_png(&chart, &dir.path().join("stress_strain")).unwrap();
//! assert!(dir.path().join("stress_strain.svg").is_file());
//! assert!(dir.path().join("stress_strain.png").is_file());
//! ```

mod axis;
mod chart;
mod font;
mod force_displacement;
mod legend;
mod render;
mod write;

pub use chart::{Chart, HLine, Marker, Series, SeriesStyle};
pub use force_displacement::force_displacement_chart;
pub use write::{SVG_SIZE, write_png, write_svg, write_svg_and_png};
