//! The standard chart of a breakage test: force against displacement, peak and residual.

use super::chart::{Chart, HLine, Marker, Series, SeriesStyle};
use crate::IoError;
use crate::number::format_significant;

/// Displacements below this (in metres) are shown in micrometres, others in millimetres.
const MICROMETRE_LIMIT_M: f64 = 1e-3;

/// Builds the force–displacement chart of a breakage test.
///
/// `displacement_m[i]` (metres) and `force_n[i]` (newtons) form the curve; `peak` is the
/// (displacement in m, force in N) of the peak, marked and labelled `peak <F> N`; `residual`
/// (N) is drawn as a horizontal reference line labelled `residual <F> N`. Displacements are
/// shown in µm when all of them (and the peak's) are below 1 mm, in mm otherwise.
///
/// Fails with [`IoError::Rejected`] when the two slices differ in length. Non-finite values
/// are reported when the chart is written.
///
/// ```
/// let d = [0.0, 1e-6, 2e-6, 3e-6];
/// let f = [0.0, 8.0, 12.3, 4.0];
/// let chart = grainbond_io::force_displacement_chart("Bonded pair", &d, &f, (2e-6, 12.3), 4.0)
///     .unwrap();
/// assert_eq!(chart.x_label, "displacement (µm)");
/// let (x, y) = chart.series[0].points[2];
/// assert!((x - 2.0).abs() < 1e-9 && y == 12.3);
/// assert_eq!(chart.markers[0].label, "peak 12.3 N");
/// ```
pub fn force_displacement_chart(
    title: &str,
    displacement_m: &[f64],
    force_n: &[f64],
    peak: (f64, f64),
    residual: f64,
) -> Result<Chart, IoError> {
    if displacement_m.len() != force_n.len() {
        return Err(IoError::Rejected {
            what: format!("force-displacement data for \"{title}\""),
            reason: format!("{} displacements but {} forces", displacement_m.len(), force_n.len()),
        });
    }
    let largest = displacement_m.iter().chain([&peak.0]).map(|d| d.abs()).fold(0.0, f64::max);
    let (unit, per_metre) = if largest < MICROMETRE_LIMIT_M { ("µm", 1e6) } else { ("mm", 1e3) };
    let mut chart = Chart::new(title, format!("displacement ({unit})"), "force (N)");
    chart.series.push(Series::new(
        "simulation",
        displacement_m.iter().zip(force_n).map(|(&d, &f)| (d * per_metre, f)).collect(),
        SeriesStyle::Line,
    ));
    chart.markers.push(Marker::new(format!("peak {} N", format_significant(peak.1, 4)), peak.0 * per_metre, peak.1));
    chart.hlines.push(HLine::new(format!("residual {} N", format_significant(residual, 4)), residual));
    Ok(chart)
}
