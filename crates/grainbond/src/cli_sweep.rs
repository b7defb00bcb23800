//! `grainbond sweep`: the command line of [`grainbond::sweep`].

use clap::{ArgMatches, Args};
use grainbond::sweep::{Axis, RunStatus, Sweep, SweepOptions};
use grainbond_scene::Scene;
use std::path::{Path, PathBuf};

/// The options of `grainbond sweep`.
#[derive(Args)]
pub struct SweepArgs {
    /// The scene file (RON).
    scene: PathBuf,
    /// A swept field and its values, `PATH=V1,V2,...`; repeat for more axes (the grid is the
    /// product of all). PATH is a dotted path into the scene (struct fields and map keys by
    /// name, list entries by index, a key with spaces in double quotes; enum variants, newtypes
    /// and options are seen through): `materials.glass.bond.thresholds.strength`,
    /// `materials.glass.bond.k_s`, `stages.1.tolerance` (a field of the second stage),
    /// `particles.0.seed`, `time_step` (=`Fixed(2e-6)`). Aliases for the bond parameters of
    /// the material the Bond stage bonds with: `C` or `strength` (thresholds.strength), `k_n`,
    /// `k_s`, `k_r`, `k_o`, `criterion`, and `tolerance` (the Bond stage's). Values are RON
    /// text, split at commas outside brackets and quotes: `0.2,0.42`, `Independent,Paraboloid`,
    /// `"(c_n: 0.4, c_s: 0.2, c_r: inf, c_o: inf)"`; an option takes the bare value, and a field the
    /// written scene leaves out at its default (`contact_point`) is added.
    #[arg(long = "set", value_name = "PATH=V1,V2,...")]
    set: Vec<String>,
    /// A field that moves with the --set before it, `PATH=W1,W2,...` (as many values): its
    /// i-th value goes with that axis' i-th (e.g. a travel limit with each pull rate).
    #[arg(long = "with", value_name = "PATH=W1,W2,...")]
    with: Vec<String>,
    /// Pour seeds: each run of the grid is made once per seed, the seed of every random
    /// particle source set to it; default: the scene's own.
    #[arg(long, value_delimiter = ',', value_name = "S1,S2,...")]
    seeds: Option<Vec<u64>>,
    /// The sweep folder: sweep.ron (the definition), pours/<hash>/ (the pours runs share, the
    /// stages before the first Bond stage), runs/<name>/ (each run's outputs, its
    /// scene.ron and complete.json, written last), sweep.csv (one row per run: its values,
    /// seed, status and every number of its summary.json by dotted name, e.g.
    /// traction.sigma_m_kpa) and plots/<quantity>_vs_<axis>.svg/png. Run again with the same
    /// arguments, the sweep skips complete runs and redoes the others (from their checkpoint
    /// where they left one).
    #[arg(long)]
    out: PathBuf,
    /// A summary quantity to plot against each numeric axis, by its name in sweep.csv
    /// (repeat for more); default: traction.sigma_m_kpa, traction.peak_force_n,
    /// traction.strength_force_n, bonds.broken.total.
    #[arg(long = "plot", value_name = "QUANTITY")]
    plot: Vec<String>,
    #[command(flatten)]
    runs: super::cli_study::StudyArgs,
}

/// The axes in the order given, each --with linked to the --set before it.
fn axes(matches: &ArgMatches) -> Result<Vec<Axis>, String> {
    let positioned = |id: &str| -> Vec<(usize, String)> {
        let values = matches.get_many::<String>(id).into_iter().flatten().cloned();
        matches.indices_of(id).into_iter().flatten().zip(values).collect()
    };
    let mut all: Vec<(usize, bool, String)> = positioned("set").into_iter().map(|(i, v)| (i, true, v)).collect();
    all.extend(positioned("with").into_iter().map(|(i, v)| (i, false, v)));
    all.sort();
    let mut axes: Vec<Axis> = Vec::new();
    for (_, is_axis, text) in all {
        let (path, values) =
            Axis::parse(&text).map_err(|e| format!("--{}: {e}", if is_axis { "set" } else { "with" }))?;
        if is_axis {
            axes.push(Axis { path, values, linked: Vec::new() });
        } else {
            let axis = axes.last_mut().ok_or_else(|| format!("--with {text}: it follows no --set"))?;
            axis.linked.push((path, values));
        }
    }
    Ok(axes)
}

/// Runs the sweep; the exit status is 1 where a run failed or is incomplete, that of the
/// signal where one stopped the sweep.
pub fn sweep(
    args: &SweepArgs,
    matches: &ArgMatches,
    stop: std::sync::Arc<std::sync::atomic::AtomicUsize>,
) -> Result<(), (String, u8)> {
    let fail = |message: String| (message, 1);
    let runs = args.runs.options(stop).map_err(fail)?;
    let scene = Scene::from_file(&args.scene).map_err(|e| fail(e.to_string()))?;
    let base = args.scene.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let sweep = Sweep::new(&scene, base, &axes(matches).map_err(fail)?, args.seeds.as_deref())
        .map_err(|e| fail(e.to_string()))?;
    let mut options = SweepOptions { runs, ..SweepOptions::default() };
    if !args.plot.is_empty() {
        options.plots = args.plot.clone();
    }
    if !args.runs.quiet {
        eprintln!("sweep of {} runs of {} into {}", sweep.runs().len(), scene.name, args.out.display());
    }
    let report = sweep.run(&args.out, &options).map_err(|e| fail(e.to_string()))?;
    let before = report.runs.iter().filter(|r| !r.ran && !matches!(r.status, RunStatus::Incomplete(_))).count();
    let bad: Vec<String> = report
        .runs
        .iter()
        .filter(|r| r.status != RunStatus::Done)
        .map(|r| {
            format!(
                "{}: {}",
                r.name,
                match &r.status {
                    RunStatus::Failed(e) => format!("failed: {e}"),
                    RunStatus::Incomplete(e) => format!("incomplete: {e}"),
                    RunStatus::Done => String::new(),
                }
            )
        })
        .collect();
    super::say(format_args!(
        "{} runs ({} complete before), {} without a result; wrote {} and {} plots in {}\n",
        report.runs.len(),
        before,
        bad.len(),
        report.table.display(),
        report.plots.len(),
        args.out.join("plots").display()
    ));
    if let Some(signal) = report.stopped {
        let message = format!("sweep stopped by signal {signal}; run the same command again to continue it");
        return Err((message, 128 + signal.min(127) as u8));
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(fail(format!("{} runs have no result:\n  {}", bad.len(), bad.join("\n  "))))
    }
}
