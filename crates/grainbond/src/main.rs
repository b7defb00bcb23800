//! The `grainbond` command line.

use clap::{Parser, Subcommand};
use grainbond::{World, run_scene};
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
    /// Run a scene and write series.csv and summary.json into the output folder.
    Run {
        /// The scene file (RON).
        scene: PathBuf,
        /// Output folder (created if missing).
        #[arg(long, default_value = "out")]
        out: PathBuf,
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
        Command::Run { scene, out } => run(&scene, &out),
        Command::Check { scene } => check(&scene),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(path: &std::path::Path, out: &std::path::Path) -> Result<(), String> {
    let scene = Scene::from_file(path).map_err(|e| e.to_string())?;
    println!("running {} ({}) into {}", scene.name, path.display(), out.display());
    let outcome = run_scene(&scene, Some(out)).map_err(|e| format!("{e} (partial results in {})", out.display()))?;
    let s = &outcome.summary;
    println!(
        "{} particles, {} steps of {:.3e} s ({:.4e} s simulated) in {:.2} s: {:.3e} particle-steps/s",
        s.particles, s.steps, s.time_step_s, s.simulated_time_s, s.wall_time_s, s.particle_steps_per_second
    );
    println!("wrote {}/series.csv and {}/summary.json", out.display(), out.display());
    Ok(())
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
