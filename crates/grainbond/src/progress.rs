//! Progress of the stages that take more than a second, on stderr: stage, simulated time, steps
//! per second and the time left at most. On a terminal one line is redrawn in place; elsewhere
//! (a batch job's log) a plain line is written every few seconds.

use grainbond_geom::math::Real;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// How often the terminal line is redrawn.
const REFRESH: Duration = Duration::from_millis(500);
/// How often a log line is written when stderr is not a terminal.
const LOG_INTERVAL: Duration = Duration::from_secs(5);
/// A stage shows progress only after running this long.
const QUIET_START: Duration = Duration::from_secs(1);

/// Whether a run reports its progress.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ProgressMode {
    /// Nothing on stderr (the library's default: tests and other programs embed runs).
    #[default]
    Quiet,
    /// A line redrawn in place on a terminal, a plain line every few seconds elsewhere.
    Shown,
}

/// Where progress lines go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sink {
    Quiet,
    Terminal,
    Log,
}

/// The progress report of the stage in progress.
#[derive(Debug)]
pub struct Progress {
    sink: Sink,
    label: String,
    /// Simulated time at the start of the stage and at its latest possible end (s).
    span: Option<(Real, Real)>,
    started: Instant,
    steps_at_start: u64,
    last_draw: Option<Instant>,
}

impl Progress {
    /// A progress report in `mode`, on a terminal or as log lines, as stderr is.
    pub fn new(mode: ProgressMode) -> Self {
        let sink = match mode {
            ProgressMode::Quiet => Sink::Quiet,
            ProgressMode::Shown if std::io::stderr().is_terminal() => Sink::Terminal,
            ProgressMode::Shown => Sink::Log,
        };
        Self { sink, label: String::new(), span: None, started: Instant::now(), steps_at_start: 0, last_draw: None }
    }

    /// Starts a stage: `span` is its simulated start and latest end, if known.
    pub fn start(&mut self, label: &str, span: Option<(Real, Real)>, step: u64) {
        self.finish();
        self.label = label.to_string();
        self.span = span;
        self.started = Instant::now();
        self.steps_at_start = step;
    }

    /// Reports the stage's progress if it is due.
    pub fn update(&mut self, time: Real, step: u64) {
        if self.sink == Sink::Quiet || self.started.elapsed() < QUIET_START {
            return;
        }
        let now = Instant::now();
        let every = if self.sink == Sink::Terminal { REFRESH } else { LOG_INTERVAL };
        if self.last_draw.is_some_and(|last| now - last < every) {
            return;
        }
        self.last_draw = Some(now);
        let elapsed = self.started.elapsed().as_secs_f64();
        let rate = (step - self.steps_at_start) as Real / elapsed.max(1e-9);
        let eta = self.span.and_then(|(start, end)| {
            let done = (time - start) / (end - start);
            (done > 0.0).then(|| elapsed * (1.0 - done.min(1.0)) / done)
        });
        let eta = eta.map_or(String::new(), |s| format!(", at most {s:.0} s left"));
        let line = format!("{}: t = {time:.5e} s, {rate:.3e} steps/s{eta}", self.label);
        let mut stderr = std::io::stderr();
        // Progress is a courtesy: a closed stderr must not stop the run.
        let _ = match self.sink {
            Sink::Terminal => write!(stderr, "\r{line}\x1b[K"),
            _ => writeln!(stderr, "{line}"),
        };
        let _ = stderr.flush();
    }

    /// Ends the stage's report (the terminal line is closed).
    pub fn finish(&mut self) {
        if self.last_draw.take().is_some() && self.sink == Sink::Terminal {
            eprintln!();
        }
    }
}
