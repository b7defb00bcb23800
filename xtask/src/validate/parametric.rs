//! `parametric`: parametric studies of the hourglass with `grainbond::sweep`, the library of
//! `grainbond sweep`.
//!
//! 1. **Rates**: the hourglass-rate table made again by a sweep over the pull rate of that
//!    check's own pull scenes (one sweep per pour seed, the packing being the seed's), each run
//!    compared with the check's own pull of the same scene: the numbers must agree to 1e-12
//!    (CONSISTENT), and are bitwise the same where the two paths run the same steps.
//! 2. **Map**: sigma_M over the bond strength `C`, the stiffness ratio `k_s/k_n` and the
//!    coordination (the Bond stage's tolerance), each point read as brittle or chain-like from
//!    its force-displacement curve (`parametric/response.rs`); MEASURED, except that sigma_M
//!    must rise with `C` and the bonds with the tolerance.
//!
//! Every sweep runs in `target/validate/runs/parametric/<name>/`, a sweep folder
//! (`sweep.ron`, `runs/`, `sweep.csv`, `plots/`) kept for the engine state that made it
//! (`key.txt`): a later invocation takes its complete runs, an interrupted one redoes the rest.

mod map;
mod map_report;
mod rates;
mod response;

use super::Context;
use super::cache;
use super::result::Findings;
pub(super) use super::result::Part;
use crate::Result;
use grainbond::sweep::{RunStatus, StudyOptions, Sweep, SweepOptions, SweepReport};
use serde_json::json;

/// Runs `sweep` in `runs/parametric/<name>`, taking the complete runs a folder of the same
/// engine state holds (with `--fresh`, only those of this invocation); every run must finish.
fn sweep_in(ctx: &Context, name: &str, sweep: &Sweep) -> Result<SweepReport> {
    let dir = ctx.out.join("runs").join(ctx.check_name()).join(name);
    let scenes: Vec<&str> = sweep.runs().iter().map(|r| r.text.as_str()).collect();
    let key = ctx.engine_key.as_deref().map(|k| cache::run_key(k, &scenes)).transpose()?;
    let fresh_enough = !ctx.fresh || ctx.ran.borrow().contains(&dir);
    if !key.as_deref().is_some_and(|k| fresh_enough && cache::matches(&dir, k)) {
        cache::claim(&dir, key.as_deref())?;
    }
    ctx.progress(format!("{name}: {} runs in {}", sweep.runs().len(), dir.display()));
    let options =
        SweepOptions { runs: StudyOptions { progress: true, ..StudyOptions::default() }, ..SweepOptions::default() };
    let report = sweep.run(&dir, &options)?;
    ctx.ran.borrow_mut().insert(dir.clone());
    let failed: Vec<String> = report
        .runs
        .iter()
        .filter(|r| r.status != RunStatus::Done)
        .map(|r| format!("{}: {:?}", r.name, r.status))
        .collect();
    if !failed.is_empty() {
        return Err(format!("{}: runs without a result: {}", dir.display(), failed.join("; ")).into());
    }
    let reused = report.runs.iter().filter(|r| !r.ran).count();
    ctx.progress(format!("{name}: done ({reused} of {} runs reused)", report.runs.len()));
    Ok(report)
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let rates = rates::run(ctx)?;
    let map = map::run(ctx)?;
    let profile = if ctx.full {
        String::new()
    } else {
        " `--full` sweeps the map over 3 x 3 x 3 values and pour seeds 1 to 3.".into()
    };
    Ok(Findings {
        title: "Parametric studies with the sweep".into(),
        summary: format!("{}; {}", rates.summary, map.summary),
        method: format!(
            "`grainbond::sweep` (the library of `grainbond sweep`) on the hourglass pull scenes of the other checks \
             (the settled packing of each pour seed, module documentation of xtask/src/validate/hourglass.rs).\n\n{}\n\n{}{profile}",
            rates.method, map.method
        ),
        tests: [rates.tests, map.tests].concat(),
        tables: [map.tables, rates.tables].concat(),
        figures: [map.figures, rates.figures].concat(),
        notes: vec![format!(
            "The sweep folders, with each run's outputs, sweep.csv and the sweep's own plots, are in {}.",
            ctx.out.join("runs").join(ctx.check_name()).display()
        )],
        data: json!({"rates": rates.data, "map": map.data}),
    })
}
