//! LAMMPS on the same lattice, through `benches/lammps/run.sh` (GRANULAR + BPM packages, one MPI
//! rank): `run.sh NX NY NZ BONDED STEPS` prints `lammps N=... steps=... loop=...s
//! particle-steps/s=...`.

use crate::Result;
use crate::case::Case;
use serde::Serialize;
use std::path::Path;
use std::process::Command;

/// Particle-steps of the first try (about a second of bonded LAMMPS on one core); later tries
/// scale the step count to the wanted loop time.
const FIRST_PARTICLE_STEPS: u64 = 2_000_000;
/// Tries before giving up on reaching the wanted loop time.
const TRIES: usize = 4;

/// One LAMMPS measurement.
#[derive(Clone, Debug, Serialize)]
pub struct LammpsResult {
    /// Bonded or unbonded.
    pub case: Case,
    /// Lattice spheres along x, y and z.
    pub counts: [u32; 3],
    /// Atoms LAMMPS reports.
    pub particles: usize,
    /// Timed steps.
    pub steps: u64,
    /// LAMMPS's `Loop time` (s): the run loop only, setup excluded.
    pub loop_s: f64,
    /// `particles * steps / loop_s`.
    pub particle_steps_per_s: f64,
}

/// Runs `script` on the lattice on `ranks` MPI ranks with enough steps for at least `seconds`
/// of loop time, trying `first_steps` first (a count that served before), or a guess from the
/// lattice's size.
pub fn measure(
    script: &Path,
    case: Case,
    counts: [u32; 3],
    seconds: f64,
    first_steps: Option<u64>,
    ranks: usize,
) -> Result<LammpsResult> {
    let particles = counts.iter().map(|&c| u64::from(c)).product::<u64>().max(1);
    let mut steps = first_steps.unwrap_or((FIRST_PARTICLE_STEPS / particles).clamp(20, 5_000));
    let mut last = None;
    for _ in 0..TRIES {
        let result = run_once(script, case, counts, steps, ranks)?;
        if result.loop_s >= seconds {
            return Ok(result);
        }
        // Aim 30 % above the wanted time: throughput at a larger step count may differ a bit.
        steps = ((steps as f64) * 1.3 * seconds / result.loop_s.max(1e-3)).ceil() as u64;
        last = Some(result);
    }
    let tried = last.map_or(String::new(), |last| format!(" ({} s at {} steps)", last.loop_s, last.steps));
    Err(format!("LAMMPS loop time stayed below {seconds} s{tried}").into())
}

fn run_once(script: &Path, case: Case, [nx, ny, nz]: [u32; 3], steps: u64, ranks: usize) -> Result<LammpsResult> {
    let bonded = if case == Case::Bonded { "1" } else { "0" };
    eprintln!("  lammps {} {nx}x{ny}x{nz}, {steps} steps, {ranks} rank(s)", case.name());
    let output = Command::new("bash")
        .arg(script)
        .args([nx.to_string(), ny.to_string(), nz.to_string(), bonded.to_string(), steps.to_string()])
        .arg(ranks.to_string())
        // Its mpirun refuses root unless told (CI and containers run as root).
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .map_err(|e| format!("cannot start {}: {e}", script.display()))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        return Err(format!("{} failed ({}): {}", script.display(), output.status, tail.join(" | ")).into());
    }
    let line = stdout
        .lines()
        .find(|l| l.starts_with("lammps "))
        .ok_or_else(|| format!("no `lammps N=...` line in the output of {}", script.display()))?;
    let field = |key: &str| -> Result<&str> {
        line.split_whitespace()
            .find_map(|word| word.strip_prefix(key))
            .ok_or_else(|| format!("no `{key}` in `{line}`").into())
    };
    let particles: usize = field("N=")?.parse()?;
    let steps: u64 = field("steps=")?.parse()?;
    let loop_s: f64 = field("loop=")?.trim_end_matches('s').parse()?;
    // Recomputed from the loop time: run.sh prints the rate with four digits only.
    let particle_steps_per_s = particles as f64 * steps as f64 / loop_s;
    Ok(LammpsResult { case, counts: [nx, ny, nz], particles, steps, loop_s, particle_steps_per_s })
}
