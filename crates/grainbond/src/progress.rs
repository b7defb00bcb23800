//! A one-line progress report on stderr for stages that take more than a second: stage,
//! simulated time, steps per second and the time left. Quiet when stderr is not a terminal.

use grainbond_geom::math::Real;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// How often the line is redrawn.
const REFRESH: Duration = Duration::from_millis(500);
/// A stage shows progress only after running this long.
const QUIET_START: Duration = Duration::from_secs(1);

/// The progress line of the stage in progress.
#[derive(Debug)]
pub struct Progress {
    enabled: bool,
    label: String,
    /// Simulated time at the start of the stage and at its latest possible end (s).
    span: Option<(Real, Real)>,
    started: Instant,
    steps_at_start: u64,
    last_draw: Option<Instant>,
}

impl Progress {
    /// A progress line, drawn only if stderr is a terminal.
    pub fn new() -> Self {
        Self {
            enabled: std::io::stderr().is_terminal(),
            label: String::new(),
            span: None,
            started: Instant::now(),
            steps_at_start: 0,
            last_draw: None,
        }
    }

    /// Starts a stage: `span` is its simulated start and latest end, if known.
    pub fn start(&mut self, label: &str, span: Option<(Real, Real)>, step: u64) {
        self.finish();
        self.label = label.to_string();
        self.span = span;
        self.started = Instant::now();
        self.steps_at_start = step;
    }

    /// Redraws the line if it is due.
    pub fn update(&mut self, time: Real, step: u64) {
        if !self.enabled || self.started.elapsed() < QUIET_START {
            return;
        }
        let now = Instant::now();
        if self.last_draw.is_some_and(|last| now - last < REFRESH) {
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
        eprint!("\r{}: t = {time:.5e} s, {rate:.3e} steps/s{eta}\x1b[K", self.label);
        let _ = std::io::stderr().flush();
    }

    /// Ends the line of the stage.
    pub fn finish(&mut self) {
        if self.last_draw.take().is_some() {
            eprintln!();
        }
    }
}
