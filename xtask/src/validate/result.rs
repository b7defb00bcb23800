//! What a check produces: its tests with verdicts, tables, figures and raw data.

use serde::{Deserialize, Serialize};

/// What a test's expectation rests on: it decides which verdicts the test can reach.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Basis {
    /// A reference outside the engine: an analytic solution, a conservation law, a threshold of
    /// the model's formulas, another code. PASS or FAIL.
    #[default]
    Independent,
    /// The experiment: PASS or FAIL, counted apart, since a FAIL is the model's finding (its
    /// parameters and its physics against the laboratory) and not a fault of the engine.
    Experiment,
    /// The engine against itself (another path, another setting, a reused state): CONSISTENT
    /// or INCONSISTENT.
    Engine,
    /// No expectation: the value is MEASURED and reported.
    Measurement,
}

/// The verdict of one test or of a whole check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    /// Within its tolerance of an independent reference or the experiment.
    Pass,
    /// Outside its tolerance of an independent reference or the experiment.
    Fail,
    /// The engine agrees with itself within the tolerance.
    Consistent,
    /// The engine disagrees with itself beyond the tolerance.
    Inconsistent,
    /// A finding reported with no expectation.
    Measured,
}

impl Verdict {
    /// `PASS`, `FAIL`, `CONSISTENT`, `INCONSISTENT` or `MEASURED`.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Consistent => "CONSISTENT",
            Verdict::Inconsistent => "INCONSISTENT",
            Verdict::Measured => "MEASURED",
        }
    }

    /// Every verdict, from the worst to the least telling: a check takes the first its tests
    /// reach.
    pub const ORDER: [Verdict; 5] =
        [Verdict::Fail, Verdict::Inconsistent, Verdict::Pass, Verdict::Consistent, Verdict::Measured];

    /// The verdict of a test of `basis` that holds (`ok`) or not.
    fn of(basis: Basis, ok: bool) -> Self {
        match (basis, ok) {
            (Basis::Independent | Basis::Experiment, true) => Verdict::Pass,
            (Basis::Independent | Basis::Experiment, false) => Verdict::Fail,
            (Basis::Engine, true) => Verdict::Consistent,
            (Basis::Engine, false) => Verdict::Inconsistent,
            (Basis::Measurement, _) => Verdict::Measured,
        }
    }
}

/// One measured quantity against its reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Test {
    /// What is measured.
    pub quantity: String,
    /// Where the expected value comes from (formula, docs/model.md section, data).
    pub reference: String,
    /// The expected value, formatted with its unit.
    pub expected: String,
    /// The measured value, formatted with its unit.
    pub measured: String,
    /// Relative error `measured/expected - 1`, when both are numbers.
    pub error: Option<f64>,
    /// Tolerance on `|error|`; `None` for a yes/no statement or a reported value.
    pub tolerance: Option<f64>,
    /// What the expectation rests on.
    #[serde(default)]
    pub basis: Basis,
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

    /// `measured` beside `expected`, reported without a tolerance (MEASURED).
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

    /// A numeric quantity with its `error` against an independent reference: passes when
    /// `|error| <= tolerance`; MEASURED without a tolerance.
    fn numeric(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        (expected, measured): (f64, f64),
        unit: &str,
        error: f64,
        tolerance: Option<f64>,
    ) -> Self {
        let basis = if tolerance.is_some() { Basis::Independent } else { Basis::Measurement };
        Self {
            quantity: quantity_name.into(),
            reference: reference.into(),
            expected: quantity(expected, unit),
            measured: quantity(measured, unit),
            error: error.is_finite().then_some(error),
            tolerance,
            basis,
            verdict: Verdict::of(basis, tolerance.is_some_and(|t| error.abs() <= t)),
        }
    }

    /// A statement that holds or not against an independent reference (`expected` says what
    /// must happen, `measured` what did).
    pub fn holds(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
        ok: bool,
    ) -> Self {
        Self::text(quantity_name, reference, expected, measured, Basis::Independent, ok)
    }

    /// A reported value with no expectation to pass or fail against (MEASURED).
    pub fn info(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
    ) -> Self {
        Self::text(quantity_name, reference, expected, measured, Basis::Measurement, true)
    }

    /// A quantity given as text, with no numeric error.
    fn text(
        quantity_name: impl Into<String>,
        reference: impl Into<String>,
        expected: impl Into<String>,
        measured: impl Into<String>,
        basis: Basis,
        ok: bool,
    ) -> Self {
        Self {
            quantity: quantity_name.into(),
            reference: reference.into(),
            expected: expected.into(),
            measured: measured.into(),
            error: None,
            tolerance: None,
            basis,
            verdict: Verdict::of(basis, ok),
        }
    }

    /// The same test with the engine as its reference: CONSISTENT or INCONSISTENT.
    pub fn against_engine(self) -> Self {
        self.rebased(Basis::Engine)
    }

    /// The same test with the experiment as its reference: PASS or FAIL, counted apart.
    pub fn against_experiment(self) -> Self {
        self.rebased(Basis::Experiment)
    }

    fn rebased(mut self, basis: Basis) -> Self {
        let ok = matches!(self.verdict, Verdict::Pass | Verdict::Consistent);
        if self.basis != Basis::Measurement {
            self.basis = basis;
            self.verdict = Verdict::of(basis, ok);
        }
        self
    }

    /// The verdict's label, with `(experiment)` for a test against the experiment.
    pub fn label(&self) -> String {
        match self.basis {
            Basis::Experiment => format!("{} (experiment)", self.verdict.label()),
            _ => self.verdict.label().into(),
        }
    }

    /// A failure that is the engine's: FAIL against an independent reference, or INCONSISTENT.
    pub fn engine_failure(&self) -> bool {
        match self.verdict {
            Verdict::Fail => self.basis != Basis::Experiment,
            Verdict::Inconsistent => true,
            _ => false,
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
    /// The worst verdict of its tests, in the order of [`Verdict::ORDER`].
    pub verdict: Verdict,
    /// What the check found.
    #[serde(flatten)]
    pub findings: Findings,
}

impl CheckResult {
    /// The verdict's label, `FAIL against the experiment` where every failing test is one.
    pub fn label(&self) -> String {
        let failing = self.findings.tests.iter().filter(|t| t.verdict == Verdict::Fail);
        let all_experiment = failing.clone().all(|t| t.basis == Basis::Experiment);
        if self.verdict == Verdict::Fail && all_experiment && failing.count() > 0 {
            "FAIL against the experiment".into()
        } else {
            self.verdict.label().into()
        }
    }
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

/// What one part of a check made of parts found.
#[derive(Default)]
pub struct Part {
    /// Its tests.
    pub tests: Vec<Test>,
    /// Its tables.
    pub tables: Vec<Table>,
    /// Its figures.
    pub figures: Vec<Figure>,
    /// Its remarks.
    pub notes: Vec<String>,
    /// Its line of the console summary.
    pub summary: String,
    /// Its paragraph of the method.
    pub method: String,
    /// Its raw numbers.
    pub data: serde_json::Value,
}

impl Findings {
    /// The findings of a check made of named parts: their tests, tables, figures and notes in
    /// order, the summaries joined by `; `, the methods by blank lines, each part's numbers
    /// under its name.
    pub fn of_parts(title: impl Into<String>, parts: impl IntoIterator<Item = (&'static str, Part)>) -> Findings {
        let mut findings = Findings {
            title: title.into(),
            summary: String::new(),
            method: String::new(),
            tests: Vec::new(),
            tables: Vec::new(),
            figures: Vec::new(),
            notes: Vec::new(),
            data: serde_json::json!({}),
        };
        let (mut summaries, mut methods) = (Vec::new(), Vec::new());
        for (name, part) in parts {
            summaries.push(part.summary);
            methods.push(part.method);
            findings.tests.extend(part.tests);
            findings.tables.extend(part.tables);
            findings.figures.extend(part.figures);
            findings.notes.extend(part.notes);
            findings.data[name] = part.data;
        }
        findings.summary = summaries.join("; ");
        findings.method = methods.join("\n\n");
        findings
    }

    /// The check's verdict: the worst of its tests' (a check without tests is MEASURED).
    pub fn verdict(&self) -> Verdict {
        Verdict::ORDER.into_iter().find(|v| self.tests.iter().any(|t| t.verdict == *v)).unwrap_or(Verdict::Measured)
    }
}

/// The tests' verdicts counted over checks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// PASS against an independent reference or the experiment.
    pub pass: usize,
    /// FAIL against an independent reference (the engine's failures).
    pub fail: usize,
    /// FAIL against the experiment (the model's findings).
    pub fail_experiment: usize,
    /// CONSISTENT.
    pub consistent: usize,
    /// INCONSISTENT.
    pub inconsistent: usize,
    /// MEASURED.
    pub measured: usize,
}

impl Tally {
    /// The counts over every test of `checks`.
    pub fn of<'a>(checks: impl IntoIterator<Item = &'a CheckResult>) -> Self {
        let mut tally = Tally::default();
        for test in checks.into_iter().flat_map(|c| &c.findings.tests) {
            let count = match (test.verdict, test.basis) {
                (Verdict::Pass, _) => &mut tally.pass,
                (Verdict::Fail, Basis::Experiment) => &mut tally.fail_experiment,
                (Verdict::Fail, _) => &mut tally.fail,
                (Verdict::Consistent, _) => &mut tally.consistent,
                (Verdict::Inconsistent, _) => &mut tally.inconsistent,
                (Verdict::Measured, _) => &mut tally.measured,
            };
            *count += 1;
        }
        tally
    }

    /// `12 PASS, 1 FAIL, 2 FAIL against the experiment, 5 CONSISTENT, 0 INCONSISTENT, 9 MEASURED`.
    pub fn line(&self) -> String {
        format!(
            "{} PASS, {} FAIL, {} FAIL against the experiment, {} CONSISTENT, {} INCONSISTENT, {} MEASURED",
            self.pass, self.fail, self.fail_experiment, self.consistent, self.inconsistent, self.measured
        )
    }
}

/// The model against the experiment in words: one line for every test against the experiment
/// (`check: quantity: measured against expected, PASS or FAIL`).
pub fn experiment_lines<'a>(checks: impl IntoIterator<Item = &'a CheckResult>) -> Vec<String> {
    checks
        .into_iter()
        .flat_map(|c| c.findings.tests.iter().map(move |t| (c, t)))
        .filter(|(_, t)| t.basis == Basis::Experiment)
        .map(|(c, t)| {
            format!("{}: {}: {} against {} ({})", c.name, t.quantity, t.measured, t.expected, t.verdict.label())
        })
        .collect()
}
