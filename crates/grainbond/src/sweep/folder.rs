//! The folder of a study (a sweep, a calibration): its definition (`sweep.ron`,
//! `calibration.ron`), which runs in it are complete (`complete.json`), and the refusal of a
//! folder that holds another study.

use super::error::SweepError;
use super::grid::{Field, Sweep, SweepRun};
use grainbond_io::IoError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The version of `sweep.ron` and `complete.json` this build writes.
const FORMAT: u32 = 1;
/// The file that marks a run complete, written after all its outputs.
pub(crate) const COMPLETE: &str = "complete.json";
/// The scene of a run, beside its outputs.
pub(crate) const SCENE: &str = "scene.ron";

/// FNV-1a, 64 bit: a hash that stays the same across Rust releases and machines.
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// One field as `sweep.ron` records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct FieldRecord {
    label: String,
    path: String,
    canonical: String,
    values: Vec<String>,
}

impl From<&Field> for FieldRecord {
    fn from(f: &Field) -> Self {
        FieldRecord {
            label: f.label.clone(),
            path: f.path.clone(),
            canonical: f.canonical.clone(),
            values: f.values.clone(),
        }
    }
}

/// A study's definition as its folder keeps it. A folder holds one study: another one there is
/// refused unless forced.
pub(crate) trait Definition: Serialize + DeserializeOwned {
    /// Its file in the folder.
    const FILE: &'static str;

    /// The study in words: `a sweep of scene.ron`.
    fn describe(&self) -> String;

    /// What differs from `old` in words; empty where the folder's runs serve this study.
    fn differences(&self, old: &Self) -> Vec<&'static str>;
}

/// The files of every kind of study in its folder, beside `runs/` and `plots/`.
const STUDY_FILES: [&str; 5] = ["sweep.ron", "sweep.csv", "calibration.ron", "calibration.json", "calibration.csv"];

/// What `sweep.ron` holds: the sweep's definition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct SweepDefinition {
    format: u32,
    /// The scene as named when the sweep was made (not compared: a path may be spelt two ways).
    scene: String,
    /// Hash of the scene as written out (FNV-1a of its RON text).
    scene_hash: String,
    /// Each axis with the fields linked to it.
    axes: Vec<(FieldRecord, Vec<FieldRecord>)>,
    seeds: Option<Vec<u64>>,
    runs: Vec<String>,
}

impl SweepDefinition {
    pub fn of(sweep: &Sweep) -> Self {
        SweepDefinition {
            format: FORMAT,
            scene: sweep.source.clone(),
            scene_hash: sweep.hash.clone(),
            axes: sweep.axes.iter().map(|(a, l)| (a.into(), l.iter().map(Into::into).collect())).collect(),
            seeds: sweep.seeds.clone(),
            runs: sweep.runs.iter().map(|r| r.name.clone()).collect(),
        }
    }
}

impl Definition for SweepDefinition {
    const FILE: &'static str = "sweep.ron";

    fn describe(&self) -> String {
        format!("a sweep of {}", self.scene)
    }

    fn differences(&self, other: &SweepDefinition) -> Vec<&'static str> {
        let mut out = named(&[
            ("format", self.format != other.format),
            ("scene contents", self.scene_hash != other.scene_hash),
            ("--set values", self.axes != other.axes),
            ("seeds", self.seeds != other.seeds),
        ]);
        if out.is_empty() && self.runs != other.runs {
            out.push("runs");
        }
        out
    }
}

/// The names whose flag is set: what differs between two definitions.
pub(crate) fn named(differences: &[(&'static str, bool)]) -> Vec<&'static str> {
    differences.iter().filter(|(_, differs)| *differs).map(|(name, _)| *name).collect()
}

/// What `complete.json` records of a finished run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Completion {
    format: u32,
    pub run: String,
    /// Hash of the run's scene text.
    pub scene_hash: String,
    /// The run's error, where it ended on one (the watchdog, a refused time step).
    pub error: Option<String>,
}

impl Completion {
    pub fn new(run: &SweepRun, error: Option<String>) -> Self {
        Completion { format: FORMAT, run: run.name.clone(), scene_hash: scene_hash(run), error }
    }
}

fn scene_hash(run: &SweepRun) -> String {
    format!("{:016x}", fnv1a(run.text.as_bytes()))
}

/// The folder of `run` under `out`.
pub(crate) fn run_dir(out: &Path, run: &SweepRun) -> PathBuf {
    out.join("runs").join(&run.name)
}

/// The completion record of `run` in `out`, if the run is complete with its own scene.
pub(crate) fn completion(out: &Path, run: &SweepRun) -> Option<Completion> {
    let dir = run_dir(out, run);
    let text = std::fs::read_to_string(dir.join(COMPLETE)).ok()?;
    let record: Completion = serde_json::from_str(&text).ok()?;
    let whole = record.format == FORMAT && record.run == run.name && record.scene_hash == scene_hash(run);
    (whole && (record.error.is_some() || dir.join("summary.json").is_file())).then_some(record)
}

/// Readies `out` for the study of `definition`: a folder of the same definition is taken as it
/// is (its complete runs are kept); one of another definition, or one with a study's files but
/// not this definition's file, is refused unless `force`, which removes the study's own files
/// first. Writes the definition's file.
pub(crate) fn prepare<D: Definition>(out: &Path, definition: &D, force: bool) -> Result<(), SweepError> {
    let file = out.join(D::FILE);
    let refuse = |reason: String| SweepError::Folder { dir: out.to_path_buf(), reason };
    let found = match std::fs::read_to_string(&file) {
        Ok(text) => Some(ron::from_str::<D>(&text).map_err(|e| e.to_string())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(refuse(format!("cannot read {}: {e}", D::FILE))),
    };
    let conflict = match &found {
        Some(Ok(old)) => {
            let differs = definition.differences(old);
            (!differs.is_empty()).then(|| format!("holds {} with other {}", old.describe(), differs.join(", ")))
        }
        Some(Err(e)) => Some(format!("its {} is not a definition this build reads ({e})", D::FILE)),
        None => {
            let present: Vec<&str> =
                ["runs", "pours"].into_iter().chain(STUDY_FILES).filter(|name| out.join(name).exists()).collect();
            (!present.is_empty()).then(|| format!("holds a study's files ({}) but no {}", present.join(", "), D::FILE))
        }
    };
    if let Some(conflict) = conflict {
        if !force {
            return Err(refuse(format!(
                "{conflict}; choose another --out, or pass --force to remove the study's own files there (nothing \
                 else) first"
            )));
        }
        remove_study_files(out)?;
    }
    std::fs::create_dir_all(out).map_err(|source| IoError::Io { path: out.to_path_buf(), source })?;
    let text = ron::ser::to_string_pretty(definition, ron::ser::PrettyConfig::default())
        .map_err(|e| refuse(format!("cannot write {}: {e}", D::FILE)))?;
    grainbond_io::write_atomically(&file, |w| w.write_all(text.as_bytes()))?;
    Ok(())
}

/// Removes what a study writes in `out`: every run folder's outputs (grainbond's own files,
/// its scene and completion record), the shared pours' outputs, the plots, the definitions and
/// tables ([`STUDY_FILES`]); folders left empty.
fn remove_study_files(out: &Path) -> Result<(), SweepError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SweepError::Output(IoError::Io { path, source })
    };
    for (folder, own) in [("runs", &[COMPLETE, SCENE][..]), ("pours", &[])] {
        let parent = out.join(folder);
        if !parent.is_dir() {
            continue;
        }
        for entry in std::fs::read_dir(&parent).map_err(io(&parent))? {
            let dir = entry.map_err(io(&parent))?.path();
            if !dir.is_dir() {
                continue;
            }
            crate::remove_run_outputs(&dir)?;
            for own in own {
                remove_file(&dir.join(own))?;
            }
            remove_if_empty(&dir)?;
        }
        remove_if_empty(&parent)?;
    }
    let plots = out.join("plots");
    if plots.is_dir() {
        for entry in std::fs::read_dir(&plots).map_err(io(&plots))? {
            let path = entry.map_err(io(&plots))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.contains("_vs_") && (name.ends_with(".svg") || name.ends_with(".png")) {
                remove_file(&path)?;
            }
        }
        remove_if_empty(&plots)?;
    }
    for own in STUDY_FILES {
        remove_file(&out.join(own))?;
    }
    Ok(())
}

fn remove_file(path: &Path) -> Result<(), SweepError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(IoError::Io { path: path.to_path_buf(), source: e }.into())
        }
        _ => Ok(()),
    }
}

fn remove_if_empty(dir: &Path) -> Result<(), SweepError> {
    if std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_none()) {
        std::fs::remove_dir(dir).map_err(|source| IoError::Io { path: dir.to_path_buf(), source })?;
    }
    Ok(())
}
