//! A calibration's runs: each evaluation a sweep of the pour seeds at one strength, run by the
//! sweep's machinery into one folder, then `calibration.csv` and `calibration.json`.

use super::error::CalibrationError;
use super::scaling::{at_strength, scene_strength};
use super::search::{SearchError, list, secant_root, solve};
use crate::sweep::{self, Axis, Definition, RunRecord, RunStatus, StudyOptions, Sweep};
use grainbond_scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The version of `calibration.ron` this build writes.
const FORMAT: u32 = 1;
/// The tolerance on sigma_M unless another is given.
pub const DEFAULT_TOLERANCE: f64 = 0.01;
/// The most evaluations unless another number is given.
pub const DEFAULT_MAX_EVALUATIONS: usize = 10;

/// What the calibration aims at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The sigma_M to reach, the mean over the pour seeds (kPa).
    pub sigma_m_kpa: f64,
    /// How close: the search stops at `|sigma_M / target - 1| <= tolerance`.
    pub tolerance: f64,
    /// The most evaluations (each a run per seed), the scene's own strength counted.
    pub max_evaluations: usize,
}

impl Target {
    /// `sigma_m_kpa` with the default tolerance and evaluations.
    pub fn new(sigma_m_kpa: f64) -> Self {
        Target { sigma_m_kpa, tolerance: DEFAULT_TOLERANCE, max_evaluations: DEFAULT_MAX_EVALUATIONS }
    }

    fn check(&self) -> Result<(), CalibrationError> {
        let refuse = |option, value: String, reason: &str| {
            Err(CalibrationError::Option { option, value, reason: reason.to_string() })
        };
        let Target { sigma_m_kpa: s, tolerance: t, max_evaluations: n } = *self;
        if !(s.is_finite() && s > 0.0) {
            return refuse("--target-kpa", s.to_string(), "not a strength in kPa (accepted: finite and positive)");
        }
        if !(t > 0.0 && t < 1.0) {
            return refuse(
                "--tolerance",
                t.to_string(),
                "not a relative tolerance (accepted: more than 0, less than 1)",
            );
        }
        if n < 2 {
            return refuse(
                "--max-evaluations",
                n.to_string(),
                "too few: the search needs the scene's own strength and one guess (accepted: 2 or more)",
            );
        }
        Ok(())
    }
}

/// One run of an evaluation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedRun {
    /// Its name, its folder under `runs/`.
    pub run: String,
    /// Its pour seed, where the calibration sets seeds.
    pub seed: Option<u64>,
    /// Its sigma_M (kPa).
    pub sigma_m_kpa: f64,
}

/// One evaluation: every seed run at one strength.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// The bond strength C (N).
    pub strength_n: f64,
    /// The runs, in the order of the seeds.
    pub runs: Vec<SeedRun>,
    /// The mean sigma_M over the runs (kPa).
    pub sigma_m_kpa: f64,
}

/// The strength at which one seed alone would give the target.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedStrength {
    /// The pour seed, where the calibration sets seeds.
    pub seed: Option<u64>,
    /// Its C (N), from the secant through its own sigma_M at two evaluations
    /// ([`secant_root`](super::secant_root)); `None` where there are no two.
    pub strength_n: Option<f64>,
}

/// What a calibration found: `calibration.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// The scene.
    pub scene: String,
    /// Its own bond strength, where the search starts (N).
    pub scene_strength_n: f64,
    /// The target (kPa).
    pub target_kpa: f64,
    /// Its tolerance, a fraction of it.
    pub tolerance: f64,
    /// The most evaluations allowed.
    pub max_evaluations: usize,
    /// The pour seeds; `None`: the scene's own.
    pub seeds: Option<Vec<u64>>,
    /// Every evaluation, in order; the last one is the answer.
    pub evaluations: Vec<Evaluation>,
    /// The fitted strength (N).
    pub strength_n: f64,
    /// Its mean sigma_M (kPa).
    pub sigma_m_kpa: f64,
    /// The strength each seed alone would need.
    pub per_seed: Vec<SeedStrength>,
    /// Their mean (N).
    pub per_seed_mean_n: Option<f64>,
    /// Their sample standard deviation (N), from two seeds on.
    pub per_seed_sd_n: Option<f64>,
}

/// What `calibration.ron` holds: what the runs of the folder depend on. The tolerance and the
/// most evaluations only say where the search stops, not where it goes: a calibration that
/// changes them takes the folder's runs as they are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct CalibrationDefinition {
    format: u32,
    scene: String,
    /// Hash of the scene as written out (FNV-1a of its RON text).
    scene_hash: String,
    target_kpa: f64,
    tolerance: f64,
    max_evaluations: usize,
    seeds: Option<Vec<u64>>,
}

impl Definition for CalibrationDefinition {
    const FILE: &'static str = "calibration.ron";

    fn describe(&self) -> String {
        format!("a calibration of {} to {} kPa", self.scene, self.target_kpa)
    }

    fn differences(&self, old: &Self) -> Vec<&'static str> {
        sweep::named(&[
            ("format", self.format != old.format),
            ("scene contents", self.scene_hash != old.scene_hash),
            ("target", self.target_kpa != old.target_kpa),
            ("seeds", self.seeds != old.seeds),
        ])
    }
}

/// A calibration of a scene's bond strength, checked: the scene, its pour seeds and the target.
#[derive(Clone, Debug)]
pub struct Calibration {
    scene: Scene,
    base: PathBuf,
    seeds: Option<Vec<u64>>,
    target: Target,
    /// The scene's own strength (N).
    strength: f64,
    /// Hash of the scene as written out.
    hash: String,
}

impl Calibration {
    /// The calibration of `scene` (data files relative to `base`, the scene file's folder) to
    /// `target`, its runs made once per seed of `seeds` (`None`: the scene's own). Everything
    /// is checked before anything runs: the target, the scene's parts
    /// ([`at_strength`](super::at_strength)), the seeds.
    pub fn new(scene: &Scene, base: &Path, seeds: Option<&[u64]>, target: Target) -> Result<Self, CalibrationError> {
        target.check()?;
        if seeds.is_some_and(<[u64]>::is_empty) {
            let reason = "no seed given (accepted: one or more, comma separated)".into();
            return Err(CalibrationError::Option { option: "--seeds", value: String::new(), reason });
        }
        let strength = scene_strength(scene)?;
        let mut calibration = Calibration {
            scene: scene.clone(),
            base: base.to_path_buf(),
            seeds: seeds.map(<[u64]>::to_vec),
            target,
            strength,
            hash: String::new(),
        };
        calibration.hash = calibration.sweep_at(strength)?.hash;
        Ok(calibration)
    }

    /// The scene's own bond strength C (N), where the search starts.
    pub fn strength(&self) -> f64 {
        self.strength
    }

    /// The runs of one evaluation: the scene at strength `c`, once per seed, named
    /// `C=<c>_seed=<s>`.
    fn sweep_at(&self, c: f64) -> Result<Sweep, CalibrationError> {
        let axis = Axis { path: "C".into(), values: vec![format!("{c:?}")], linked: Vec::new() };
        Ok(Sweep::new(&at_strength(&self.scene, c)?, &self.base, &[axis], self.seeds.as_deref())?)
    }

    /// Searches the strength into `out` (see the [module documentation](super)), its runs as
    /// `options` say (`jobs` at once: an evaluation's seeds run in parallel), calling
    /// `on_evaluation` as each evaluation ends.
    pub fn run(
        &self,
        out: &Path,
        options: &StudyOptions,
        mut on_evaluation: impl FnMut(&Evaluation),
    ) -> Result<CalibrationReport, CalibrationError> {
        let Target { sigma_m_kpa: target, tolerance, max_evaluations } = self.target;
        let definition = CalibrationDefinition {
            format: FORMAT,
            scene: self.scene.source().to_string(),
            scene_hash: self.hash.clone(),
            target_kpa: target,
            tolerance,
            max_evaluations,
            seeds: self.seeds.clone(),
        };
        sweep::prepare(out, &definition, options.force)?;
        let mut evaluations: Vec<Evaluation> = Vec::new();
        let mut records: Vec<RunRecord> = Vec::new();
        let mut evaluate = |c: f64| -> Result<f64, CalibrationError> {
            let ran = sweep::run_all(self.sweep_at(c)?.runs(), out, options);
            if let Some(signal) = sweep::stopped(options) {
                return Err(CalibrationError::Stopped { signal });
            }
            let runs = ran.iter().map(|r| self.seed_run(r, c)).collect::<Result<Vec<_>, _>>()?;
            let mean = runs.iter().map(|r| r.sigma_m_kpa).sum::<f64>() / runs.len() as f64;
            let evaluation = Evaluation { strength_n: c, runs, sigma_m_kpa: mean };
            on_evaluation(&evaluation);
            evaluations.push(evaluation);
            records.extend(ran);
            Ok(mean)
        };
        let s0 = evaluate(self.strength)?;
        // sigma_M grows about as C: the first guess scales C by the missing factor.
        let guess = self.strength * target / s0;
        let points = solve(&mut evaluate, (self.strength, s0), guess, target, tolerance, max_evaluations)
            .map_err(|e| self.no_answer(e))?;
        // The answer: the last point, (C0, sigma_M(C0)) at least.
        let (strength_n, sigma_m_kpa) = points[points.len() - 1];
        let per_seed: Vec<SeedStrength> = (0..evaluations[0].runs.len())
            .map(|k| {
                let points: Vec<(f64, f64)> =
                    evaluations.iter().map(|e| (e.strength_n, e.runs[k].sigma_m_kpa)).collect();
                SeedStrength { seed: evaluations[0].runs[k].seed, strength_n: secant_root(&points, strength_n, target) }
            })
            .collect();
        let found: Vec<f64> = per_seed.iter().filter_map(|s| s.strength_n).collect();
        let mean = (!found.is_empty()).then(|| found.iter().sum::<f64>() / found.len() as f64);
        let sd = mean
            .filter(|_| found.len() > 1)
            .map(|m| (found.iter().map(|c| (c - m) * (c - m)).sum::<f64>() / (found.len() - 1) as f64).sqrt());
        let report = CalibrationReport {
            scene: definition.scene,
            scene_strength_n: self.strength,
            target_kpa: target,
            tolerance,
            max_evaluations,
            seeds: self.seeds.clone(),
            evaluations,
            strength_n,
            sigma_m_kpa,
            per_seed,
            per_seed_mean_n: mean,
            per_seed_sd_n: sd,
        };
        sweep::write_table(&out.join("calibration.csv"), &records)?;
        grainbond_io::write_json(&out.join("calibration.json"), &report)?;
        Ok(report)
    }

    /// The sigma_M of a finished run.
    fn seed_run(&self, record: &RunRecord, c: f64) -> Result<SeedRun, CalibrationError> {
        let fail = |reason: String| CalibrationError::Run {
            scene: self.scene.source().to_string(),
            run: record.name.clone(),
            strength_n: c,
            reason,
        };
        match &record.status {
            RunStatus::Done => {}
            RunStatus::Failed(e) => return Err(fail(format!("failed: {e}"))),
            RunStatus::Incomplete(e) => return Err(fail(format!("incomplete: {e}"))),
        }
        let sigma = record.number("traction.sigma_m_kpa").filter(|s| s.is_finite());
        let sigma_m_kpa = sigma.ok_or_else(|| fail("its summary.json gives no traction.sigma_m_kpa".into()))?;
        Ok(SeedRun { run: record.name.clone(), seed: record.seed, sigma_m_kpa })
    }

    /// The search's failure in the options' and the scene's words.
    fn no_answer(&self, error: SearchError<CalibrationError>) -> CalibrationError {
        let Target { sigma_m_kpa, tolerance, max_evaluations } = self.target;
        let reason = match error {
            SearchError::Evaluation(e) => return e,
            SearchError::Flat { step, evaluations } => format!(
                "sigma_M does not respond to the strength: the next secant step leads to C = {step} N, no strength \
                 (C (N) -> sigma_M (kPa): {})",
                list(&evaluations)
            ),
            SearchError::NoBracket { evaluations } => format!(
                "--max-evaluations {max_evaluations}: the target is not bracketed after {} evaluations (C (N) -> \
                 sigma_M (kPa): {}); allow more",
                evaluations.len(),
                list(&evaluations)
            ),
            SearchError::NotWithinTolerance { evaluations } => format!(
                "--max-evaluations {max_evaluations}: the target is bracketed but not within --tolerance {tolerance} \
                 after {} evaluations (C (N) -> sigma_M (kPa): {}); allow more, or a wider tolerance",
                evaluations.len(),
                list(&evaluations)
            ),
        };
        CalibrationError::NoAnswer { scene: self.scene.source().to_string(), target_kpa: sigma_m_kpa, reason }
    }
}
