//! Where to put the legend: the plot corner with the least drawn content.

use plotters::chart::SeriesLabelPosition;

use super::axis::Frame;
use super::chart::Chart;

/// Width and height of a corner region, as fractions of the plot.
const CORNER: (f64, f64) = (0.4, 0.3);

/// How many points a reference line's label counts as.
const LABEL_WEIGHT: usize = 20;

/// The corner (upper right, upper left, lower right, lower left, in order of preference on a
/// tie) holding the fewest points, markers and reference lines
/// (whose labels, at the right end, weigh more).
pub(super) fn position(chart: &Chart, frame: &Frame) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let in_band = |fraction: f64, high: bool, size: f64| {
        if high { fraction >= 1.0 - size } else { fraction <= size }
    };
    let points =
        chart.series.iter().flat_map(|s| s.points.iter().copied()).chain(chart.markers.iter().map(|m| (m.x, m.y)));
    let mut counts = [0_usize; 4];
    for (x, y) in points {
        let (fx, fy) = (frame.x.fraction(x), frame.y.fraction(y));
        for (count, &(_, right, top)) in counts.iter_mut().zip(&corners) {
            if in_band(fx, right, CORNER.0) && in_band(fy, top, CORNER.1) {
                *count += 1;
            }
        }
    }
    for line in &chart.hlines {
        let fy = frame.y.fraction(line.y);
        for (count, &(_, right, top)) in counts.iter_mut().zip(&corners) {
            if in_band(fy, top, CORNER.1) {
                // The label sits at the right end: avoid covering it more than the line.
                *count += if right { LABEL_WEIGHT } else { 1 };
            }
        }
    }
    let best = (0..corners.len()).min_by_key(|&i| counts[i]).unwrap_or_default();
    corners[best].0.clone()
}
