//! What a check produces: its tests with verdicts, tables, figures and raw data.

use serde::{Deserialize, Serialize};

/// The verdict of one test or of a whole check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    /// Within its tolerance.
    Pass,
    /// Outside its tolerance.
    Fail,
    /// Reported without a tolerance.
    Info,
}

impl Verdict {
    /// `PASS`, `FAIL` or `INFO`.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Info => "INFO",
        }
    }
}

/// One measured quantity against its reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Test {
    /// What is measured.
    pub quantity: String,
    /// Where the expected value comes from (formula, MODEL.md section, data).
    pub reference: String,
    /// The expected value, formatted with its unit.
    pub expected: String,
    /// The measured value, formatted with its unit.
    pub measured: String,
    /// Relative error `measured/expected - 1`, when both are numbers.
    pub error: Option<f64>,
    /// Tolerance on `|error|`; `None` for a yes/no statement or a reported value.
    pub tolerance: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

/// Formats a number with 4 significant digits and its unit.
pub fn quantity(value: f64, unit: &str) -> String {
    let text = if value != 0.0 && (value.abs() >= 1e4 || value.abs() < 1e-2) {
        format!("{value:.4e}")
    } else {
        format!("{value:.4}")
    };
    if unit.is_empty() { text } else { format!("{text} {unit}") }
}

impl Test {
    /// `measured` against `expected` within the relative `tolerance`.
    pub fn relative(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: f64,
        measured: f64,
        unit: &str,
        tolerance: f64,
    ) -> Self {
        let error = measured / expected - 1.0;
        Self::numeric(quantity_name, reference, (expected, measured), unit, error, Some(tolerance))
    }

    /// `measured` against `expected` within `tolerance` times `scale` (for quantities that may be
    /// near zero); the error is reported as `(measured - expected)/scale`.
    pub fn within(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        (expected, measured): (f64, f64),
        unit: &str,
        scale: f64,
        tolerance: f64,
    ) -> Self {
        let error = (measured - expected) / scale;
        Self::numeric(quantity_name, reference, (expected, measured), unit, error, Some(tolerance))
    }

    /// `measured` beside `expected`, reported without a tolerance.
    pub fn compare(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: f64,
        measured: f64,
        unit: &str,
    ) -> Self {
        let error = measured / expected - 1.0;
        Self::numeric(quantity_name, reference, (expected, measured), unit, error, None)
    }

    /// A numeric quantity with its `error`: passes when `|error| <= tolerance`, informs only
    /// without a tolerance.
    fn numeric(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        (expected, measured): (f64, f64),
        unit: &str,
        error: f64,
        tolerance: Option<f64>,
    ) -> Self {
        let verdict = match tolerance {
            Some(t) if error.abs() <= t => Verdict::Pass,
            Some(_) => Verdict::Fail,
            None => Verdict::Info,
        };
        Self {
            quantity: quantity_name.into(),
            reference: reference.into(),
            expected: quantity(expected, unit),
            measured: quantity(measured, unit),
            error: error.is_finite().then_some(error),
            tolerance,
            verdict,
        }
    }

    /// A statement that holds or not (`expected` says what must happen, `measured` what did).
    pub fn holds(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
        ok: bool,
    ) -> Self {
        let verdict = if ok { Verdict::Pass } else { Verdict::Fail };
        Self::text(quantity_name, reference, expected, measured, verdict)
    }

    /// A reported value without a reference to pass or fail against.
    pub fn info(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
    ) -> Self {
        Self::text(quantity_name, reference, expected, measured, Verdict::Info)
    }

    /// A quantity given as text, with no numeric error.
    fn text(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
        verdict: Verdict,
    ) -> Self {
        Self {
            quantity: quantity_name.into(),
            reference: reference.into(),
            expected: expected.into(),
            measured: measured.into(),
            error: None,
            tolerance: None,
            verdict,
        }
    }
}

/// A table of the report.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Table {
    /// The caption above it.
    pub caption: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with a caption and headers.
    pub fn new(caption: impl Into<String>, header: &[&str]) -> Self {
        Self { caption: caption.into(), header: header.iter().map(|h| h.to_string()).collect(), rows: Vec::new() }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }
}

/// A figure written as `figures/<stem>.svg` and `.png`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Figure {
    /// File stem under `figures/`.
    pub stem: String,
    /// What it shows.
    pub caption: String,
}

/// Everything one check found.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CheckResult {
    /// The check's command-line name.
    pub name: String,
    /// `quick` or `full`.
    pub profile: String,
    /// Commit of the engine the check ran on.
    pub commit: String,
    /// When it ran (UTC).
    pub date_utc: String,
    /// Wall time of the check (s).
    pub wall_s: f64,
    /// The verdict: FAIL if any test failed, PASS if all with a tolerance passed, else INFO.
    pub verdict: Verdict,
    /// What the check found.
    #[serde(flatten)]
    pub findings: Findings,
}

/// What a check returns before the driver stamps it with time and commit.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Findings {
    /// A title for the report.
    pub title: String,
    /// One line for the console.
    pub summary: String,
    /// Method and references (markdown).
    pub method: String,
    /// The tests.
    pub tests: Vec<Test>,
    /// Further tables.
    pub tables: Vec<Table>,
    /// The figures.
    pub figures: Vec<Figure>,
    /// Remarks.
    pub notes: Vec<String>,
    /// The raw numbers.
    pub data: serde_json::Value,
}

impl Findings {
    /// The check's verdict from its tests.
    pub fn verdict(&self) -> Verdict {
        if self.tests.iter().any(|t| t.verdict == Verdict::Fail) {
            Verdict::Fail
        } else if self.tests.iter().any(|t| t.verdict == Verdict::Pass) {
            Verdict::Pass
        } else {
            Verdict::Info
        }
    }
}
