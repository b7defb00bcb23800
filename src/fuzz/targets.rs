//! The two commands under fuzz, in process: what `grainbond check` and `grainbond resume` do
//! with a text, returning what they would print (`Ok`) or their refusal (`Err`).
//!
//! These are thin on purpose: they stand in for the in-process entry points of `check` and
//! `resume` and are to be replaced by calls to them. They do not bound their own time:
//! `resume_checkpoint` can run for ever on a checkpoint whose stage never ends, so call it
//! through [`super::harness`], which runs each case on a worker thread with a wall-clock bound.

use grainbond::{Checkpoint, Summary, World, resume};
use grainbond_scene::Scene;
use std::fmt::Write;
use std::sync::atomic::{AtomicU64, Ordering};

/// The file name refusals quote.
const MUTANT_FILE: &str = "mutant.ron";

/// `grainbond check` on a scene text: the lines it prints (particle count, masses, critical
/// and chosen time step, stability verdict), or the reason it refuses the scene.
pub fn check_scene(text: &str) -> Result<String, String> {
    let scene = Scene::from_ron(text, MUTANT_FILE).map_err(|e| e.to_string())?;
    let world = World::build(&scene).map_err(|e| e.to_string())?;
    let p = &world.particles;
    let (min, max) = p.mass.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &m| (lo.min(m), hi.max(m)));
    let estimate = world.stability();
    let mut out = String::new();
    let total = p.mass.iter().sum::<f64>();
    // Writing into a String cannot fail.
    let _ = writeln!(out, "scene           {} ({MUTANT_FILE})", scene.name);
    let _ = writeln!(out, "particles       {}", p.len());
    let _ = writeln!(out, "mass            min {min:.4e} kg, max {max:.4e} kg, total {total:.4e} kg");
    let _ = writeln!(
        out,
        "critical step   {:.4e} s (stiffness {:.4e} N/m, lightest free particle {:.4e} kg, coordination {})",
        estimate.critical, estimate.stiffness, estimate.mass, estimate.coordination
    );
    let _ = writeln!(out, "time step       {:.4e} s = {:.3} x critical", world.dt, world.dt / estimate.critical);
    let _ = match world.check_time_step(&scene) {
        Ok(()) => writeln!(out, "stability       ok (limit {} x critical)", scene.dt_safety),
        Err(e) => writeln!(out, "stability       REFUSED: {e}"),
    };
    Ok(out)
}

/// `grainbond resume` on a checkpoint text, writing no files: the lines it prints (where it
/// resumes, the run's summary), or the reason it refuses the checkpoint or stops the run.
/// May not return today (see the module's documentation).
pub fn resume_checkpoint(text: &str) -> Result<String, String> {
    let checkpoint = read_checkpoint(text)?;
    let mut out = format!(
        "resuming {} at step {} (t = {:.4e} s) from {MUTANT_FILE}\n",
        checkpoint.scene.name, checkpoint.world.step, checkpoint.world.time
    );
    let outcome = resume(checkpoint, None).map_err(|e| e.to_string())?;
    summary_lines(&outcome.summary, &mut out);
    Ok(out)
}

/// Reads a checkpoint text as `grainbond resume` reads its file (`Checkpoint::read`: parse,
/// then the format version), through a temporary file; refusals name the file `mutant.ron`.
fn read_checkpoint(text: &str) -> Result<Checkpoint, String> {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let name = format!("grainbond-fuzz-{}-{}.ron", std::process::id(), NEXT.fetch_add(1, Ordering::Relaxed));
    let path = std::env::temp_dir().join(name);
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let checkpoint =
        Checkpoint::read(&path).map_err(|e| e.to_string().replace(&path.display().to_string(), MUTANT_FILE));
    let _ = std::fs::remove_file(&path);
    checkpoint
}

/// The lines `grainbond` prints after a run, but the one naming the output folder.
fn summary_lines(s: &Summary, out: &mut String) {
    let _ = writeln!(
        out,
        "{} particles, {} steps of {:.3e} s ({:.4e} s simulated) in {:.2} s: {:.3e} particle-steps/s",
        s.particles, s.steps, s.time_step_s, s.simulated_time_s, s.wall_time_s, s.particle_steps_per_second
    );
    for t in &s.traction {
        let _ = writeln!(
            out,
            "traction of `{}`: peak {:.4} N at {:.3e} m, residual {:.4} N, F_M {:.4} N{}",
            t.group,
            t.peak_force_n,
            t.displacement_at_peak_m,
            t.residual_force_n,
            t.strength_force_n,
            t.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
        );
    }
    if let Some(b) = &s.bonds {
        let _ = writeln!(out, "bonds: {} created, {} intact, broken {:?}", b.created, b.intact, b.broken);
    }
    for w in &s.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
}
