//! `cargo xtask validate`: the engine against analytic solutions, docs/model.md and the seed paper's
//! measurements, with a verdict per check, `target/validate/report.md` and `results.json`.
//!
//! Every check runs in a release build: a dev-built `validate` builds `xtask --release` and runs
//! itself again with that binary (as `bench` does); a release-built one runs the checks itself.
//! Each check can run alone (`cargo xtask validate contact`); the report keeps the latest result
//! of every check, stamped with the commit and date it ran on.
//!
//! Every test names what its expectation rests on (`result::Basis`): an independent reference
//! (PASS or FAIL), the experiment (PASS or FAIL, counted apart), the engine itself (CONSISTENT or
//! INCONSISTENT), or nothing (MEASURED). The exit status is non-zero when a check run now fails
//! an independent reference or is inconsistent; a FAIL against the experiment is the model's
//! finding, printed and counted, and does not fail the command. Hourglass runs are kept in `target/validate/runs/`
//! with checkpoints: an interrupted `--full` resumes where it stopped, and a finished run of
//! the same engine state and scene is reused (`--fresh` runs everything again).

mod absolute;
mod cache;
mod calibration;
mod contact;
mod criterion;
mod cross_code;
mod damage;
mod dt_sweep;
mod grips;
mod hourglass;
mod lab;
mod lammps;
mod math;
mod parametric;
mod report;
mod result;
mod rumpf;
mod scatter;
mod single_bond;
mod speed;

use crate::Result;
use crate::machine::{Layout, Machine};
use clap::{Args, ValueEnum};
use grainbond_io::{Chart, write_svg_and_png};
use result::{CheckResult, Figure, Findings, Tally, experiment_lines};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

/// Options of `cargo xtask validate`.
#[derive(Args, Clone, Debug)]
pub struct ValidateArgs {
    /// The checks to run (default: all, in this order).
    #[arg(value_enum)]
    checks: Vec<CheckName>,
    /// Higher resolution: more rates, seeds and samples, finer steps (hours for hourglass-rate).
    #[arg(long)]
    full: bool,
    /// Run every hourglass pull again instead of reusing a finished run of the same engine
    /// state and scene from target/validate/runs.
    #[arg(long)]
    fresh: bool,
}

/// The checks, in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, ValueEnum)]
pub enum CheckName {
    /// Restitution, contact duration, sliding to rolling, rolling and torsion resistance.
    Contact,
    /// Break force of one bond in each pure mode, against pull rate, and the strength scatter.
    SingleBond,
    /// The paper's hourglass traction test: sigma_M against pull rate.
    HourglassRate,
    /// The literal (absolute) stiffness reading: critical step and sigma_M.
    AbsoluteReading,
    /// Energy error of velocity Verlet against the time step, and the step guard.
    DtSweep,
    /// sigma_M error and wall time against the time step, the neighbour skin and the quasi-static method.
    SpeedAccuracy,
    /// sigma_M with a constant bond strength and with the measured scatter.
    StrengthScatter,
    /// sigma_M against Rumpf's estimate from the packing's solid fraction and coordination.
    Rumpf,
    /// sigma_M and failure modes under the three failure criteria.
    Criterion,
    /// The paper's grips against grips clear of the neck: sigma_M and where bonds break.
    Grips,
    /// Is sigma_M with C = 0.42 N inside the experiments' range; the C that gives 30 kPa.
    Calibration,
    /// Softening and creep bonds in the hourglass: sigma_M against the fracture energy, life under a held force.
    Damage,
    /// grainbond against LAMMPS on the same samples: one bond, and the hourglass with `--full`.
    CrossCode,
    /// The sweep: the hourglass-rate table again, and sigma_M over C, k_s/k_n and coordination.
    Parametric,
    /// The LAMMPS export and import against LAMMPS: one bond, and a bonded lattice and a settled
    /// random packing read from LAMMPS data files.
    Lammps,
    /// Laboratory tests: a bonded lattice's modulus, servo and Love-Weber stress; UCS against rate; triaxial envelope.
    Lab,
}

impl CheckName {
    /// The name on the command line.
    pub fn name(self) -> String {
        self.to_possible_value().map(|v| v.get_name().to_string()).unwrap_or_default()
    }

    fn run(self, ctx: &Context) -> Result<Findings> {
        match self {
            CheckName::Contact => contact::run(ctx),
            CheckName::SingleBond => single_bond::run(ctx),
            CheckName::HourglassRate => hourglass::run(ctx),
            CheckName::AbsoluteReading => absolute::run(ctx),
            CheckName::DtSweep => dt_sweep::run(ctx),
            CheckName::SpeedAccuracy => speed::run(ctx),
            CheckName::StrengthScatter => scatter::run(ctx),
            CheckName::Rumpf => rumpf::run(ctx),
            CheckName::Criterion => criterion::run(ctx),
            CheckName::Grips => grips::run(ctx),
            CheckName::Calibration => calibration::run(ctx),
            CheckName::Damage => damage::run(ctx),
            CheckName::CrossCode => cross_code::run(ctx),
            CheckName::Parametric => parametric::run(ctx),
            CheckName::Lammps => lammps::run(ctx),
            CheckName::Lab => lab::run(ctx),
        }
    }
}

/// What every check may use: the profile, where to write, and the hourglass packings.
pub struct Context {
    /// `--full`.
    pub full: bool,
    /// `--fresh`.
    pub fresh: bool,
    /// `target/validate`.
    pub out: PathBuf,
    /// Identifies the engine's source state (commit and uncommitted changes); `None` outside
    /// a git checkout, where nothing is reused.
    pub engine_key: Option<String>,
    /// The name of the check running.
    check: std::cell::RefCell<String>,
    /// Settled hourglass packings by pour seed.
    packings: hourglass::Packings,
    /// Run folders written by this invocation (reused even with `--fresh`).
    ran: std::cell::RefCell<std::collections::BTreeSet<PathBuf>>,
}

impl Context {
    /// `quick` or `full`.
    pub fn profile(&self) -> &'static str {
        if self.full { "full" } else { "quick" }
    }

    /// The name of the check running.
    pub fn check_name(&self) -> String {
        self.check.borrow().clone()
    }

    /// Prints a progress line of the running check.
    pub fn progress(&self, message: impl AsRef<str>) {
        eprintln!("  [{}] {}", self.check.borrow(), message.as_ref());
    }

    /// Writes `chart` as `figures/<stem>.svg` and `.png`.
    pub fn figure(&self, chart: &Chart, stem: &str, caption: impl Into<String>) -> Result<Figure> {
        let dir = self.out.join("figures");
        std::fs::create_dir_all(&dir)?;
        write_svg_and_png(chart, &dir.join(stem))?;
        Ok(Figure { stem: stem.to_string(), caption: caption.into() })
    }
}

/// Runs the checks (in a release build) and writes the report.
pub fn run(args: &ValidateArgs) -> Result<()> {
    let layout = Layout::from_cargo()?;
    if cfg!(debug_assertions) {
        let exe = crate::bench::case_binary(&layout)?;
        let mut command = Command::new(exe);
        command.arg("validate").args(args.checks.iter().map(|c| c.name()));
        if args.full {
            command.arg("--full");
        }
        if args.fresh {
            command.arg("--fresh");
        }
        let status = command.status()?;
        return if status.success() { Ok(()) } else { Err(format!("validation failed ({status})").into()) };
    }
    let mut checks = args.checks.clone();
    if checks.is_empty() {
        checks = CheckName::value_variants().to_vec();
    }
    checks.sort();
    checks.dedup();
    let machine = Machine::describe(&layout.workspace);
    let out = layout.target.join("validate");
    std::fs::create_dir_all(&out)?;
    let ctx = Context {
        full: args.full,
        fresh: args.fresh,
        out: out.clone(),
        engine_key: cache::engine_key(&layout.workspace),
        check: Default::default(),
        packings: Default::default(),
        ran: Default::default(),
    };
    eprintln!(
        "validating ({} profile, commit {}, load average {}): {}",
        ctx.profile(),
        machine.commit,
        machine.load_average,
        checks.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ")
    );
    let started = Instant::now();
    let mut results = Vec::new();
    for check in &checks {
        let name = check.name();
        *ctx.check.borrow_mut() = name.clone();
        ctx.progress(format!("started ({} profile)", ctx.profile()));
        let t0 = Instant::now();
        let findings = check.run(&ctx).unwrap_or_else(|e| Findings::error(&name, &e.to_string()));
        let result = CheckResult::stamp(&name, findings, &ctx, &machine, t0.elapsed().as_secs_f64());
        println!("{} {name}: {} ({:.0} s)", result.label(), result.findings.summary, result.wall_s);
        results.push(result);
    }
    let wall_s = started.elapsed().as_secs_f64();
    report::write(&out, &machine, ctx.profile(), wall_s, &results)?;
    println!("tests: {}", Tally::of(&results).line());
    let experiment = experiment_lines(&results);
    if !experiment.is_empty() {
        println!("the model against the experiment (why: report.md, \"The model against the experiment\"):");
        for line in experiment {
            println!("  {line}");
        }
    }
    println!("validation took {wall_s:.0} s; wrote {}", out.join("report.md").display());
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| r.findings.tests.iter().any(|t| t.engine_failure()))
        .map(|r| r.name.as_str())
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("failed against an independent reference or inconsistent: {}", failed.join(", ")).into())
    }
}

impl Findings {
    /// The findings of a check that could not run.
    fn error(name: &str, error: &str) -> Self {
        Findings {
            title: name.to_string(),
            summary: format!("could not run: {error}"),
            method: String::new(),
            tests: vec![result::Test::holds("the check runs", "", "no error", error, false)],
            tables: Vec::new(),
            figures: Vec::new(),
            notes: Vec::new(),
            data: serde_json::Value::Null,
        }
    }
}

impl CheckResult {
    fn stamp(name: &str, findings: Findings, ctx: &Context, machine: &Machine, wall_s: f64) -> Self {
        CheckResult {
            name: name.to_string(),
            verdict: findings.verdict(),
            profile: ctx.profile().to_string(),
            commit: machine.commit.clone(),
            date_utc: machine.date_utc.clone(),
            wall_s,
            findings,
        }
    }
}
