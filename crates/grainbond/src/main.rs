//! The `grainbond` command line.

use clap::{Parser, Subcommand};
use grainbond::{AwakeWorkers, Checkpoint, World, resume, run_scene};
use grainbond_scene::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

/// grainbond: discrete element simulation of cemented granular materials.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write its results into the output folder: series.csv, summary.json,
    /// broken_bonds.csv, force.svg/png of load stages, ParaView files if the scene asks.
    /// Without a scene, runs the built-in hourglass traction test (data/scenes/hourglass.ron).
    Run {
        /// The scene file (RON); omit it for the built-in hourglass traction test.
        scene: Option<PathBuf>,
        /// Output folder (created if missing).
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Continue a run from its checkpoint (checkpoint.ron) to bitwise the same results as an
    /// uninterrupted run; writes into the checkpoint's folder unless --out says otherwise.
    Resume {
        /// The checkpoint file.
        checkpoint: PathBuf,
        /// Output folder; default: the checkpoint's folder.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Parse and check a scene: particle count, masses, critical and chosen time step.
    Check {
        /// The scene file (RON).
        scene: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scene, out } => run(scene.as_deref(), &out),
        Command::Check { scene } => check(&scene),
        Command::Resume { checkpoint, out } => {
            let out = out.unwrap_or_else(|| checkpoint.parent().map_or_else(|| PathBuf::from("."), PathBuf::from));
            resume_run(&checkpoint, &out)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The hourglass traction test the binary carries built in.
const BUILT_IN_HOURGLASS: &str = include_str!("../../../data/scenes/hourglass.ron");

fn run(path: Option<&std::path::Path>, out: &std::path::Path) -> Result<(), String> {
    let scene = match path {
        Some(path) => Scene::from_file(path),
        None => Scene::from_ron(BUILT_IN_HOURGLASS, "built-in data/scenes/hourglass.ron"),
    }
    .map_err(|e| e.to_string())?;
    let source = path.map_or("the built-in scene data/scenes/hourglass.ron".to_string(), |p| p.display().to_string());
    println!("running {} ({source}) into {}", scene.name, out.display());
    let outcome = in_awake_pool(|| run_scene(&scene, Some(out)))?
        .map_err(|e| format!("{e} (partial results in {})", out.display()))?;
    report(&outcome.summary, out);
    Ok(())
}

fn resume_run(path: &std::path::Path, out: &std::path::Path) -> Result<(), String> {
    let checkpoint = Checkpoint::read(path).map_err(|e| e.to_string())?;
    println!(
        "resuming {} at step {} (t = {:.4e} s) from {} into {}",
        checkpoint.scene.name,
        checkpoint.world.step,
        checkpoint.world.time,
        path.display(),
        out.display()
    );
    let outcome = in_awake_pool(|| resume(checkpoint, Some(out)))?
        .map_err(|e| format!("{e} (partial results in {})", out.display()))?;
    report(&outcome.summary, out);
    Ok(())
}

/// Runs `job` in a rayon pool of the default size (`RAYON_NUM_THREADS`, or a thread a CPU)
/// whose other workers poll for work through it rather than sleep between the joins of a step
/// ([`AwakeWorkers`]).
fn in_awake_pool<T: Send>(job: impl FnOnce() -> T + Send) -> Result<T, String> {
    let pool = rayon::ThreadPoolBuilder::new().build().map_err(|e| format!("cannot start the worker threads: {e}"))?;
    Ok(AwakeWorkers::install(&pool, job))
}

fn report(s: &grainbond::Summary, out: &std::path::Path) {
    println!(
        "{} particles, {} steps of {:.3e} s ({:.4e} s simulated) in {:.2} s: {:.3e} particle-steps/s",
        s.particles, s.steps, s.time_step_s, s.simulated_time_s, s.wall_time_s, s.particle_steps_per_second
    );
    for t in &s.traction {
        println!(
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
        println!("bonds: {} created, {} intact, broken {:?}", b.created, b.intact, b.broken);
    }
    for w in &s.warnings {
        println!("warning: {w}");
    }
    println!("wrote the results into {}", out.display());
}

fn check(path: &std::path::Path) -> Result<(), String> {
    let scene = Scene::from_file(path).map_err(|e| e.to_string())?;
    let world = World::build(&scene).map_err(|e| e.to_string())?;
    let p = &world.particles;
    let (min, max) = p.mass.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &m| (lo.min(m), hi.max(m)));
    let estimate = world.stability();
    println!("scene           {} ({})", scene.name, path.display());
    println!("particles       {}", p.len());
    println!("mass            min {min:.4e} kg, max {max:.4e} kg, total {:.4e} kg", p.mass.iter().sum::<f64>());
    println!(
        "critical step   {:.4e} s (stiffness {:.4e} N/m, lightest free particle {:.4e} kg, coordination {})",
        estimate.critical, estimate.stiffness, estimate.mass, estimate.coordination
    );
    println!("time step       {:.4e} s = {:.3} x critical", world.dt, world.dt / estimate.critical);
    match world.check_time_step(&scene) {
        Ok(()) => println!("stability       ok (limit {} x critical)", scene.dt_safety),
        Err(e) => println!("stability       REFUSED: {e}"),
    }
    Ok(())
}
