//! The chart description: plain data, no drawing.

/// A line chart: what to draw, not how (the writers choose ranges, colours and layout).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Caption above the plot.
    pub title: String,
    /// X axis description, with units, e.g. `"displacement (µm)"`.
    pub x_label: String,
    /// Y axis description, with units, e.g. `"force (N)"`.
    pub y_label: String,
    /// Logarithmic x axis (every x value must then be positive).
    pub x_log: bool,
    /// Logarithmic y axis (every y value, marker and reference line must then be positive).
    pub y_log: bool,
    /// The data series, drawn in order with distinct colours.
    pub series: Vec<Series>,
    /// Annotated points, e.g. the peak.
    pub markers: Vec<Marker>,
    /// Horizontal reference lines across the whole plot, labelled at the right end.
    pub hlines: Vec<HLine>,
}

impl Chart {
    /// A chart with linear axes and nothing in it yet.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Chart { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), ..Chart::default() }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A polyline through the points in order.
    #[default]
    Line,
    /// A dot at each point.
    Points,
    /// A polyline with a dot at each point.
    LineAndPoints,
}

/// One data series.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend entry; an empty name leaves the series out of the legend.
    pub name: String,
    /// The (x, y) points, in drawing order; all must be finite.
    pub points: Vec<(f64, f64)>,
    /// Line, points or both.
    pub style: SeriesStyle,
}

impl Series {
    /// A series from its parts.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Series { name: name.into(), points, style }
    }
}

/// An annotated point, e.g. `peak 12.3 N`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Marker {
    /// Text written next to the point.
    pub label: String,
    /// X coordinate, in data units.
    pub x: f64,
    /// Y coordinate, in data units.
    pub y: f64,
}

impl Marker {
    /// A marker at (`x`, `y`) labelled `label`.
    pub fn new(label: impl Into<String>, x: f64, y: f64) -> Self {
        Marker { label: label.into(), x, y }
    }
}

/// A horizontal reference line, e.g. `experiment 30 kPa`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HLine {
    /// Text written above the line at its right end.
    pub label: String,
    /// Height of the line, in data units.
    pub y: f64,
}

impl HLine {
    /// A reference line at `y` labelled `label`.
    pub fn new(label: impl Into<String>, y: f64) -> Self {
        HLine { label: label.into(), y }
    }
}
