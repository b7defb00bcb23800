//! Parametric studies: one scene run over a grid of values of its fields (`grainbond sweep`).
//!
//! A [`Sweep`] takes a scene and a list of [`Axis`]: each names a field by a dotted path into
//! the scene's RON tree and gives its values. The grid is the cartesian product of the axes'
//! values and of the pour seeds, if given (`seeds` set the seed of every random particle
//! source). Each point of the grid is the scene written out by `ron`, the values put in
//! place of the fields' text, read again by [`Scene::from_ron_in`](grainbond_scene::Scene::from_ron_in) with all its checks: a bad
//! path or value is refused before anything runs, naming the scene, the path, the value and
//! the reason.
//!
//! # Paths
//!
//! A path names struct fields and map keys by name and list entries by index, and sees
//! through enum variants, newtypes and options: `materials.glass.bond.thresholds.strength`,
//! `stages.1.tolerance` (the field of the `Bond` stage, second in the list),
//! `particles.0.seed`, `walls."lower cone".velocity.2`. A value is RON text: `0.42`, `1e-4`,
//! `Independent`, `Fixed(2e-6)`, a whole struct `(c_n: 0.4, c_s: 0.2, c_r: inf, c_o: inf)`;
//! an option takes the bare value. Lists split at commas outside brackets and quotes.
//! Aliases name the bond parameters of the material the scene's `Bond` stage bonds with
//! ([`ALIASES`]): `C` (or `strength`), `k_n`, `k_s`, `k_r`, `k_o`, `criterion`, `tolerance`.
//! An axis may carry linked fields that take their i-th value with its i-th
//! ([`Axis::linked`], `--with` on the command line): a pull rate and the travel limit that
//! goes with it.
//!
//! # The sweep folder
//!
//! ```text
//! DIR/sweep.ron                 the definition: scene, its hash, axes, seeds, run names
//! DIR/pours/<hash>/             a shared pour: the outputs and checkpoint of the stages
//!                               before the first `Bond` stage, those runs start from
//! DIR/runs/<name>/              each run's usual outputs (summary.json, series.csv, ...),
//!                               its scene (scene.ron) and complete.json, written last
//! DIR/sweep.csv                 one row per run: its values, seed, status, and every number
//!                               of its summary.json under its flattened name
//! DIR/plots/<q>_vs_<axis>.svg   chosen summary quantities against each numeric axis (and .png)
//! ```
//!
//! A run's name is its values, `strength=0.2_tolerance=0_seed=1`. The runs go in parallel,
//! each on a one-thread pool of its own, so that its outputs are bitwise those of a run alone
//! whatever the number of jobs (wall times aside). A run is complete once `complete.json` is
//! written: the library writes `summary.json` before the force plots, so it does not mark a
//! finished run. Run again with the same definition, a sweep skips its complete runs and
//! redoes the others, from their checkpoint where one of the same scene is left
//! (`grainbond resume`'s bitwise continuation); a folder of another definition is refused
//! unless `force`, which removes the sweep's own files there first. A run that fails (the
//! watchdog, a time step refused) is complete with its error in `complete.json` and in the
//! table; one stopped from outside or kept from writing is not.
//!
//! Runs that differ only in the bond material or in the stages from the first `Bond` on (a
//! sweep of `C`, a calibration's evaluations of one seed) share their pour: it runs once,
//! first, the jobs' threads spread over the distinct pours, and each run continues from its
//! checkpoint with its own scene, to the bits of the run alone (its `summary.json` gives
//! `resumed_from_step`, the pour's steps). A pour that cannot run leaves its runs to pour on
//! their own.

mod error;
mod execute;
mod fields;
mod folder;
mod grid;
mod json;
mod path;
mod plots;
mod pour;
mod resolve;
mod table;
mod tree;

// What a calibration shares with a sweep: its runs, their folder and table.
pub(crate) use execute::{run_all, stopped};
pub(crate) use folder::{Definition, named, prepare};
pub(crate) use table::write as write_table;

pub use error::SweepError;
pub use execute::{RunRecord, RunStatus, StudyOptions, SweepOptions, SweepReport};
pub use fields::ALIASES;
pub use grid::{Axis, Sweep, SweepRun};
pub use plots::DEFAULT_PLOTS;
pub use table::flatten_numbers;
