//! A study's shared pours: the stages before a scene's first `Bond` stage (the pour and settle
//! of its packing) read neither the bond material nor the later stages, so the runs of a study
//! that differ only there start from one pour, run once into `DIR/pours/<key hash>/` and
//! continued by each run as `grainbond resume` continues a checkpoint: bitwise the outputs of
//! the run alone.

use super::execute::{StudyOptions, stopped};
use super::folder::fnv1a;
use super::grid::SweepRun;
use crate::run::run_stages_before;
use crate::{Checkpoint, ProgressMode, RunControl};
use grainbond_scene::{Scene, Stage};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The checkpoint a pour leaves, the runs' starting point.
const CHECKPOINT: &str = "checkpoint.ron";

/// The part of a scene that its pour runs.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pour {
    /// The stages run: those before this one, the first `Bond` stage.
    pub until: usize,
    /// The scene as the pour reads it: its stages before `until`, no bond properties (RON).
    pub key: String,
}

impl Pour {
    /// The pour of `scene`; none where its first stage bonds or no stage does (nothing to share).
    pub fn of(scene: &Scene) -> Option<Pour> {
        let until = scene.stages.iter().position(|s| matches!(s, Stage::Bond(_))).filter(|&k| k > 0)?;
        let mut poured = scene.clone();
        poured.stages.truncate(until);
        for material in poured.materials.values_mut() {
            material.bond = None;
            material.bond_strength_file = None;
        }
        Some(Pour { until, key: ron::to_string(&poured).ok()? })
    }

    /// Its folder in the study folder `out`.
    pub fn dir(&self, out: &Path) -> PathBuf {
        out.join("pours").join(format!("{:016x}", fnv1a(self.key.as_bytes())))
    }

    /// The checkpoint at its end, where `dir` holds this pour done.
    pub fn done(&self, dir: &Path) -> Option<Checkpoint> {
        self.checkpoint(dir).filter(|c| c.stage() == self.until)
    }

    /// The checkpoint `dir` holds of this pour, done or on its way.
    fn checkpoint(&self, dir: &Path) -> Option<Checkpoint> {
        let path = dir.join(CHECKPOINT);
        let checkpoint = Checkpoint::read(&path).ok()?;
        (checkpoint.stage() <= self.until && Pour::of(&checkpoint.scene).as_ref() == Some(self)).then_some(checkpoint)
    }
}

/// Runs the pours that the incomplete runs among `runs` start from and that `out/pours/` does
/// not hold done: each once, `options.jobs` threads shared among them, each where it stopped
/// if it left a checkpoint. A pour that fails leaves its runs to pour on their own.
pub(crate) fn pour_all(runs: &[&SweepRun], out: &Path, options: &StudyOptions) {
    // Each pour with the first of its runs, whose scene it runs, and how many start from it.
    let mut pours: Vec<(Pour, &SweepRun, usize)> = Vec::new();
    for run in runs {
        let Some(pour) = Pour::of(&run.scene) else { continue };
        match pours.iter_mut().find(|(p, _, _)| *p == pour) {
            Some((_, _, count)) => *count += 1,
            None => pours.push((pour, run, 1)),
        }
    }
    pours.retain(|(pour, _, _)| pour.done(&pour.dir(out)).is_none());
    if pours.is_empty() {
        return;
    }
    let jobs = options.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from)).max(1);
    let workers = jobs.min(pours.len());
    // Any number of threads gives the same bits: the cores runs would not use go to the pours.
    let threads = jobs / workers;
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                while let Some((pour, first, runs)) = pours.get(next.fetch_add(1, Ordering::Relaxed)) {
                    if stopped(options).is_some() {
                        break;
                    }
                    let started = Instant::now();
                    let result = pour_one(pour, &first.scene, out, options, threads);
                    if options.progress {
                        let name = pour.dir(Path::new("")).display().to_string();
                        match result {
                            Ok(()) => eprintln!(
                                "  {name}: poured for {runs} run(s) in {:.1} s",
                                started.elapsed().as_secs_f64()
                            ),
                            Err(e) if stopped(options).is_some() => eprintln!("  {name}: stopped: {e}"),
                            Err(e) => eprintln!("  {name}: not poured, its runs pour on their own: {e}"),
                        }
                    }
                }
            });
        }
    });
}

/// Runs `pour`, that of `scene`, into its folder on `threads` threads, from its checkpoint
/// where it left one.
fn pour_one(pour: &Pour, scene: &Scene, out: &Path, options: &StudyOptions, threads: usize) -> Result<(), String> {
    let dir = pour.dir(out);
    let from = pour.checkpoint(&dir);
    if from.is_none() {
        crate::remove_run_outputs(&dir).map_err(|e| e.to_string())?;
    }
    let control = RunControl {
        stop: options.stop.clone(),
        checkpoint_every: options.checkpoint_every,
        progress: ProgressMode::Quiet,
        max_steps: None,
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
    pool.install(|| run_stages_before(scene, from, pour.until, &dir, &control)).map_err(|e| e.to_string())
}

/// Starts the run whose folder is `dir` from the end of its pour, where the study folder `out`
/// holds that pour done: the pour's outputs copied in, its checkpoint taken with the run's
/// scene. `None` where there is no such pour.
pub(crate) fn start_from_pour(run: &SweepRun, out: &Path, dir: &Path) -> Result<Option<Checkpoint>, crate::RunError> {
    let Some(pour) = Pour::of(&run.scene) else { return Ok(None) };
    let from = pour.dir(out);
    let Some(checkpoint) = pour.done(&from) else { return Ok(None) };
    for file in crate::run_outputs(&from)? {
        let Ok(relative) = file.strip_prefix(&from) else { continue };
        if relative == Path::new(CHECKPOINT) {
            continue;
        }
        let target = dir.join(relative);
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| grainbond_io::IoError::Io { path, source }
        };
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
        }
        std::fs::copy(&file, &target).map_err(io(&target))?;
    }
    let file = from.join(CHECKPOINT).display().to_string();
    checkpoint.with_scene(run.scene.clone(), &file).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(seed: u64, strength: f64, stages: &str) -> Scene {
        let text = format!(
            r#"Scene(name: "box", materials: {{"glass": (density: 2600.0,
                bond: Some((thresholds: FromStrength(strength: {strength:?}, d_mean: 0.002))))}},
            particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.02, 0.02, 0.02), count: 20,
                diameters: Constant(0.002), material: "glass", seed: {seed}))],
            time_step: Auto(0.1), stages: [{stages}])"#
        );
        Scene::from_ron(&text, "box.ron").unwrap()
    }

    const POUR: &str = r#"Run((duration: 1e-4)), Bond((material: "glass", tolerance: 0.0))"#;

    #[test]
    fn a_pour_is_the_stages_before_the_first_bond_whatever_the_bond_and_the_rest() {
        let pour = Pour::of(&scene(7, 0.42, &format!("{POUR}, Run((duration: 1e-4))"))).unwrap();
        assert_eq!(pour.until, 1);
        assert_eq!(Pour::of(&scene(7, 0.9, &format!("{POUR}, Run((duration: 3e-4))"))), Some(pour.clone()));
        assert_eq!(Pour::of(&scene(7, 0.42, POUR)), Some(pour.clone()));
        // Another seed or another pour is another pour.
        assert_ne!(Pour::of(&scene(8, 0.42, POUR)), Some(pour.clone()));
        let longer = Pour::of(&scene(7, 0.42, r#"Run((duration: 2e-4)), Bond((material: "glass", tolerance: 0.0))"#));
        assert_ne!(longer, Some(pour.clone()));
        assert_ne!(longer.unwrap().dir(Path::new("out")), pour.dir(Path::new("out")));
    }

    #[test]
    fn nothing_is_shared_where_the_first_stage_bonds_or_none_does() {
        assert_eq!(
            Pour::of(&scene(7, 0.42, r#"Bond((material: "glass", tolerance: 0.0)), Run((duration: 1e-4))"#)),
            None
        );
        assert_eq!(Pour::of(&scene(7, 0.42, "Run((duration: 1e-4))")), None);
    }
}
