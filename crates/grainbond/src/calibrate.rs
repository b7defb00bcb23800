//! Back-analysis of the bond strength: the C that brings a scene's sigma_M, the mean over its
//! pour seeds, to a measured value (`grainbond calibrate`).
//!
//! # What changes with C
//!
//! The scene needs one `Bond` stage whose material's thresholds follow one strength,
//! `FromStrength(strength: C, d_mean: D)` (`C_n = C`, `C_s = C/2`, `C_r = C_o = 2 D C`,
//! docs/model.md 4), and one `Load` stage after it with a `section_diameter`, whose group an
//! `Assign` stage between the two drives ([`at_strength`]). At strength C the thresholds follow
//! C, the stiffness stays, and the pull is scaled by C/C0 (C0 the scene's own strength): the
//! `Driven` velocities those Assign stages set, the Load end's travels (its
//! `confirm_displacement` and `max_displacement`, or its `Displacement`) and its parting's
//! speed, acceleration and travel.
//!
//! A bond of strength C breaks after C/k of stretch, and a pull at v loads it in C/(k v): a
//! pull at C is the pull at C0 seen in units of C/C0 when its rate and its travels are scaled
//! by C/C0, so every evaluation runs at the same dimensionless rate (v sqrt(k m)/C, the grip's
//! step per bond stretch v dt k/C) as the scene at C0, in the same number of steps, and its
//! times (a `Run` stage, the Load end's `confirm_time`) stay as they are. Only gravity does not
//! scale: the weight hanging on the grip stays what it was. The scene's own rate is taken as
//! given: the scene at C0 is the experiment whose rate the calibration keeps, so a
//! calibration at another rate is one of a scene pulled at that rate.
//!
//! # The search
//!
//! [`solve`]: the first evaluation is the scene's own C0; the first guess scales it by the
//! missing factor, `C0 target / sigma_M(C0)` (sigma_M grows about as C); secant steps outward
//! until the target is bracketed, then regula falsi (Illinois) until the mean sigma_M is within
//! the tolerance of the target. Each evaluation runs the scene once per pour seed, the seeds
//! in parallel, each on one thread, through the sweep's machinery ([`crate::sweep`]): each
//! seed's pour (the stages before the first `Bond` stage, which C does not change) runs once
//! for the whole search, every evaluation continuing from it; its outputs are bitwise those of
//! a run alone whatever the number of jobs, and so is every step of the search. The spread over the seeds is the C each seed alone would
//! need, from the secant through its own sigma_M at two evaluations around the answer
//! ([`secant_root`]).
//!
//! # The folder
//!
//! ```text
//! DIR/calibration.ron    the definition: scene, its hash, target, tolerance, seeds
//! DIR/pours/<hash>/      each seed's pour, run once, the runs' starting point
//! DIR/runs/<name>/       each run's outputs, its scene.ron and complete.json, written last;
//!                        named C=<C>_seed=<seed>
//! DIR/calibration.csv    one row per run: C, seed, status, every number of its summary.json
//! DIR/calibration.json   target, tolerance, seeds, every evaluation (C, sigma_M per seed and
//!                        mean), the fitted C and the C of each seed alone, their mean and sd
//! ```
//!
//! The two tables are written once the search has its answer, each completely or not at all.
//! Run again with the same scene, target and seeds, the calibration takes the complete runs as
//! they are and redoes the others (from their checkpoints): it goes the same way, so a search
//! stopped by a signal, or one that ran out of evaluations, continues where it stopped (a
//! tighter tolerance or more evaluations included). A folder of another study is refused
//! unless forced, which removes that study's own files first.

mod error;
mod scaling;
mod search;
mod study;

pub use error::CalibrationError;
pub use scaling::{at_strength, scene_strength};
pub use search::{SearchError, secant_root, solve};
pub use study::{
    Calibration, CalibrationReport, DEFAULT_MAX_EVALUATIONS, DEFAULT_TOLERANCE, Evaluation, SeedRun, SeedStrength,
    Target,
};
