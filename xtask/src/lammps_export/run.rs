//! Running LAMMPS on an exported [`Sample`]: the binary `benches/lammps/run.sh` installs, the
//! script, its output.

use super::Sample;
use crate::Result;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The input script (`data/lammps/pull.in`), copied into every run folder.
const TEMPLATE: &str = include_str!("../../../data/lammps/pull.in");

/// How the exported sample is loaded.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Pull {
    /// Steps with both grips held.
    pub relax_steps: u64,
    /// Steps with the driven grip moving.
    pub steps: u64,
    /// Grip speed (m/s).
    pub speed: f64,
    /// Unit direction of the drive.
    pub direction: [f64; 3],
}

/// One output step of the pull.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Point {
    /// Grip travel `v t` (m).
    pub travel: f64,
    /// Pulling force along the drive (N).
    pub force: f64,
    /// Intact bonds.
    pub bonds: usize,
}

/// What LAMMPS gave.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// Every step of the pull, the first at zero travel.
    pub points: Vec<Point>,
    /// LAMMPS's `Loop time` of both runs (s).
    pub loop_s: f64,
    /// Wall time of the process (s).
    pub wall_s: f64,
}

/// A LAMMPS binary of the venv `benches/lammps/run.sh` installs.
pub struct Lammps {
    exe: PathBuf,
    lib: PathBuf,
}

impl Lammps {
    /// The `lmp` of the venv `$LAMMPS_VENV` (default `~/.cache/grainbond-peers/lammps-venv`, which
    /// benches/lammps/run.sh installs); `None` when there is none.
    pub fn locate() -> Result<Option<Lammps>> {
        let venv = match std::env::var_os("LAMMPS_VENV") {
            Some(v) => PathBuf::from(v),
            None => PathBuf::from(std::env::var_os("HOME").ok_or("HOME is not set")?)
                .join(".cache/grainbond-peers/lammps-venv"),
        };
        let python = venv.join("bin/python");
        if !python.is_file() {
            return Ok(None);
        }
        let output = Command::new(&python)
            .args(["-c", "import lammps,os;print(os.path.join(os.path.dirname(lammps.__file__),'lmp'))"])
            .output()
            .map_err(|e| format!("cannot start {}: {e}", python.display()))?;
        let exe = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
        Ok((output.status.success() && exe.is_file()).then(|| Lammps { exe, lib: venv.join("lib") }))
    }

    /// The binary.
    pub fn exe(&self) -> &Path {
        &self.exe
    }

    /// Writes `sample`, its coefficients and the script into `dir` and runs LAMMPS on one core.
    pub fn run(&self, sample: &Sample, pull: &Pull, dir: &Path) -> Result<Run> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for (name, text) in [("sample.data", sample.data()), ("coeffs.in", sample.coeffs()), ("pull.in", TEMPLATE)] {
            std::fs::write(dir.join(name), text).map_err(|e| format!("{}: {e}", dir.join(name).display()))?;
        }
        let c = &sample.contact;
        let [ex, ey, ez] = pull.direction;
        let vars = [
            ("data", "sample.data".to_string()),
            ("coeffs", "coeffs.in".into()),
            ("out", "pull.txt".into()),
            ("dt", format!("{:e}", sample.dt)),
            // Half the smallest bead's radius: bonds and contacts move microns between rebuilds.
            ("skin", "5e-4".into()),
            ("relax", pull.relax_steps.to_string()),
            ("steps", pull.steps.to_string()),
            ("v", format!("{:e}", pull.speed)),
            ("ex", format!("{ex:e}")),
            ("ey", format!("{ey:e}")),
            ("ez", format!("{ez:e}")),
            ("g", format!("{:e}", sample.gravity)),
            ("kn", format!("{:e}", c.kn)),
            ("kt", format!("{:e}", c.kt)),
            ("gn", format!("{:e}", c.gamma_n)),
            ("mu", format!("{:e}", c.mu)),
        ];
        let mut args = vec!["-in".to_string(), "pull.in".into(), "-log".into(), "log.lammps".into()];
        args.extend(["-screen".into(), "none".into()]);
        for (name, value) in vars {
            args.extend(["-var".into(), name.into(), value]);
        }
        std::fs::write(dir.join("command.txt"), format!("{} {}\n", self.exe.display(), args.join(" ")))?;
        let started = Instant::now();
        let status = Command::new(&self.exe)
            .args(&args)
            .current_dir(dir)
            .env("OMP_NUM_THREADS", "1")
            .env("LD_LIBRARY_PATH", &self.lib)
            .status()
            .map_err(|e| format!("cannot start {}: {e}", self.exe.display()))?;
        let wall_s = started.elapsed().as_secs_f64();
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        if !status.success() {
            let error = log.lines().filter(|l| l.starts_with("ERROR")).collect::<Vec<_>>().join(" | ");
            return Err(format!("LAMMPS failed ({status}) in {}: {error}", dir.display()).into());
        }
        let loop_s = log
            .lines()
            .filter_map(|l| l.strip_prefix("Loop time of ")?.split_whitespace().next()?.parse::<f64>().ok())
            .sum();
        Ok(Run { points: read_points(&dir.join("pull.txt"))?, loop_s, wall_s })
    }
}

/// The `travel force bonds` lines of the script's output.
fn read_points(path: &Path) -> Result<Vec<Point>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate().filter(|(_, l)| !l.starts_with('#')) {
        let bad = || format!("{} line {}: expected `travel force bonds`, got `{line}`", path.display(), k + 1);
        let mut words = line.split_whitespace();
        let mut next = || words.next().ok_or_else(bad);
        let (travel, force, bonds) = (next()?.parse()?, next()?.parse()?, next()?.parse::<f64>()?);
        points.push(Point { travel, force, bonds: bonds as usize });
    }
    if points.is_empty() {
        return Err(format!("{}: no output step", path.display()).into());
    }
    Ok(points)
}
