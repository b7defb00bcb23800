//! `grainbond calibrate`: the command line of [`grainbond::calibrate`].

use clap::Args;
use grainbond::calibrate::{
    Calibration, CalibrationError, DEFAULT_MAX_EVALUATIONS, DEFAULT_TOLERANCE, Evaluation, Target,
};
use grainbond_scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

/// The options of `grainbond calibrate`.
#[derive(Args)]
pub struct CalibrateArgs {
    /// The scene file (RON): one Bond stage whose material's thresholds are
    /// FromStrength(strength: C, d_mean: D), one Load stage after it with a section_diameter,
    /// its group driven by an Assign stage between the two (data/scenes/hourglass.ron).
    scene: PathBuf,
    /// The sigma_M to reach (kPa): the mean over the pour seeds of the Load stage's sigma_M.
    #[arg(long, value_name = "KPA", allow_negative_numbers = true)]
    target_kpa: f64,
    /// Pour seeds: each evaluation runs the scene once per seed, the seed of every random
    /// particle source set to it; default: the scene's own.
    #[arg(long, value_delimiter = ',', value_name = "S1,S2,...")]
    seeds: Option<Vec<u64>>,
    /// The search stops where the mean sigma_M is within this fraction of the target.
    #[arg(long, value_name = "FRACTION", default_value_t = DEFAULT_TOLERANCE, allow_negative_numbers = true)]
    tolerance: f64,
    /// The most evaluations (each a run per seed), the scene's own C counted.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_EVALUATIONS)]
    max_evaluations: usize,
    /// The calibration folder: calibration.ron (the definition), pours/<hash>/ (each seed's
    /// pour, run once, the runs' starting point), runs/C=<C>_seed=<S>/ (each
    /// run's outputs, its scene.ron and complete.json), calibration.csv (one row per run: C,
    /// seed, status and every number of its summary.json) and calibration.json (every
    /// evaluation, the fitted C, the C each seed alone would need, their mean and sd), the two
    /// tables written once the search has its answer. Run again with the same scene, target
    /// and seeds, the search goes the same way and takes the complete runs as they are.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    runs: super::cli_study::StudyArgs,
}

/// One evaluation as it ends.
fn show(k: usize, evaluation: &Evaluation, target: f64) {
    let each: Vec<String> = evaluation.runs.iter().map(|r| format!("{:.3}", r.sigma_m_kpa)).collect();
    super::say(format_args!(
        "evaluation {k}: C = {:.6} N: sigma_M {} kPa, mean {:.3} kPa ({:+.2} % of the target)\n",
        evaluation.strength_n,
        each.join(", "),
        evaluation.sigma_m_kpa,
        100.0 * (evaluation.sigma_m_kpa / target - 1.0)
    ));
}

/// Runs the calibration; the exit status is 1 where it found no answer, that of the signal
/// where one stopped it.
pub fn calibrate(args: &CalibrateArgs, stop: Arc<AtomicUsize>) -> Result<(), (String, u8)> {
    let fail = |e: CalibrationError| match e {
        CalibrationError::Stopped { signal } => (e.to_string(), 128 + signal.min(127) as u8),
        e => (e.to_string(), 1),
    };
    let options = args.runs.options(stop).map_err(|e| (e, 1))?;
    let scene = Scene::from_file(&args.scene).map_err(|e| (e.to_string(), 1))?;
    let base = args.scene.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let target =
        Target { sigma_m_kpa: args.target_kpa, tolerance: args.tolerance, max_evaluations: args.max_evaluations };
    let calibration = Calibration::new(&scene, base, args.seeds.as_deref(), target).map_err(fail)?;
    super::say(format_args!(
        "calibrating the bond strength of {} ({} N) to sigma_M = {} kPa within {} % into {}\n",
        scene.name,
        calibration.strength(),
        args.target_kpa,
        100.0 * args.tolerance,
        args.out.display()
    ));
    let mut count = 0;
    let report = calibration
        .run(&args.out, &options, |evaluation| {
            count += 1;
            show(count, evaluation, args.target_kpa);
        })
        .map_err(fail)?;
    let spread = match (report.per_seed_mean_n, report.per_seed_sd_n) {
        (Some(mean), Some(sd)) => format!("; each seed alone: C = {mean:.4} N mean, {sd:.4} N sd"),
        (Some(mean), None) => format!("; the seed alone: C = {mean:.4} N"),
        _ => "; no seed has two evaluations to read its own C from".into(),
    };
    super::say(format_args!(
        "C = {:.6} N gives sigma_M = {:.3} kPa after {} evaluations{spread}; wrote {} and {}\n",
        report.strength_n,
        report.sigma_m_kpa,
        report.evaluations.len(),
        args.out.join("calibration.json").display(),
        args.out.join("calibration.csv").display()
    ));
    Ok(())
}
