//! Why a calibration could not be set up or found no strength.

use crate::sweep::SweepError;
use grainbond_io::IoError;
use thiserror::Error;

/// A calibration refused or ended without an answer, naming the option, the field, the value
/// or the run and why.
#[derive(Debug, Error)]
pub enum CalibrationError {
    /// An option out of its range.
    #[error("{option} {value}: {reason}")]
    Option {
        /// The option, as the command line names it (`--target-kpa`).
        option: &'static str,
        /// Its value as given.
        value: String,
        /// Why it is refused, and what is accepted.
        reason: String,
    },
    /// The scene has nothing to calibrate, or is refused at a strength.
    #[error(transparent)]
    Scene(#[from] grainbond_scene::SceneError),
    /// The runs could not be set up (seeds, the folder) or written.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A run ended without a sigma_M.
    #[error("{scene}: the run {run} at C = {strength_n} N: {reason}")]
    Run {
        /// The scene.
        scene: String,
        /// The run's name (its folder under `runs/`).
        run: String,
        /// The strength it ran at (N).
        strength_n: f64,
        /// What happened.
        reason: String,
    },
    /// The search found no strength that gives the target.
    #[error("{scene}: no C gives sigma_M = {target_kpa} kPa: {reason}")]
    NoAnswer {
        /// The scene.
        scene: String,
        /// The target (kPa).
        target_kpa: f64,
        /// Why, with every evaluation.
        reason: String,
    },
    /// A signal stopped the runs.
    #[error("calibration stopped by signal {signal}; run the same command again to continue it")]
    Stopped {
        /// The signal.
        signal: usize,
    },
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] IoError),
}
