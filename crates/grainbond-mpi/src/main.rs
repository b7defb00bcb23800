//! `grainbond-mpi`: a scene stepped in pieces over MPI ranks (`mpirun -n 4 grainbond-mpi run
//! SCENE.ron --out DIR`), and the throughput of its steps (`bench`).

use clap::{Parser, Subcommand};
use grainbond::Recorder;
use grainbond_domain::{Decomposed, Transport, agree};
use grainbond_mpi::{DistributedScene, Mpi, distributed_scene};
use grainbond_scene::Scene;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// grainbond across MPI ranks: the particles cut into one piece a rank (recursive coordinate
/// bisection by work), each stepped with ghost copies of its neighbours', cut again as they
/// move; bitwise the states and the broken-bond log of `grainbond run` on any number of ranks.
#[derive(Parser)]
#[command(version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene of setup stages (Bond, Assign, Remove, Damping) and Run stages; rank 0
    /// writes DIR/series.csv and DIR/broken_bonds.csv (byte for byte those of `grainbond
    /// run`; the world is gathered on rank 0 for each row) and DIR/summary.json.
    Run {
        /// The scene file.
        scene: PathBuf,
        /// The output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Remove the outputs of another run in the folder first (grainbond's own files only).
        #[arg(long)]
        force: bool,
    },
    /// Time steps of a scene's world after its setup stages; rank 0 prints one JSON line.
    Bench {
        /// The scene file.
        scene: PathBuf,
        /// Untimed steps first.
        #[arg(long, default_value_t = 20)]
        warmup: u64,
        /// Timed steps continue until at least this wall time (s).
        #[arg(long, default_value_t = 10.0)]
        seconds: f64,
    },
}

/// What `run` writes to summary.json.
#[derive(Serialize)]
struct Summary {
    scene: String,
    ranks: usize,
    threads_per_rank: usize,
    particles: usize,
    time_step_s: f64,
    steps: u64,
    simulated_time_s: f64,
    wall_time_s: f64,
    particle_steps_per_second: f64,
    final_kinetic_energy_j: f64,
    bonds_intact: usize,
    bonds_broken: usize,
    /// How many times the pieces were cut (the first included).
    cuts: u64,
    /// Each rank's owned particles and ghosts at the end.
    pieces: Vec<PieceCounts>,
}

/// One rank's share of the particles.
#[derive(Serialize)]
struct PieceCounts {
    owned: u64,
    ghosts: u64,
}

/// What `bench` prints.
#[derive(Serialize)]
struct BenchResult {
    ranks: usize,
    threads_per_rank: usize,
    particles: usize,
    steps: u64,
    wall_s: f64,
    particle_steps_per_s: f64,
    ghosts: u64,
    cuts: u64,
    /// Each rank's wall time in ghost exchanges during the timed steps (s), waits included.
    exchange_s: Vec<f64>,
    /// A ghost's modelled work over an owned particle's, all ranks together: the compute a
    /// ghost adds ([`Decomposed::work`]).
    ghost_cost: f64,
}

/// Each rank's owned particles and ghosts, on every rank.
fn piece_counts(transport: &Mpi, pieces: &Decomposed<Mpi>) -> Vec<PieceCounts> {
    let (size, me) = (transport.size(), transport.rank());
    let mut counts = vec![0u64; 2 * size];
    counts[2 * me] = pieces.owned_count() as u64;
    counts[2 * me + 1] = pieces.ghost_count() as u64;
    transport.sum(&mut counts);
    counts.chunks(2).map(|c| PieceCounts { owned: c[0], ghosts: c[1] }).collect()
}

/// The scene at `path`, cut for a distributed run.
fn setup(path: &Path) -> Result<(Scene, DistributedScene), String> {
    let scene = Scene::from_file(path).map_err(|e| e.to_string())?;
    let cut = distributed_scene(&scene).map_err(|e| e.to_string())?;
    Ok((scene, cut))
}

/// Readies `out` on rank 0 as `grainbond run` does ([`grainbond::prepare_output`]).
fn prepare(out: &Path, force: bool) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    grainbond::prepare_output(out, force, None)
}

fn run(transport: &Mpi, path: &Path, out: &Path, force: bool) -> Result<(), String> {
    let prepared = if transport.rank() == 0 { prepare(out, force) } else { Ok(()) };
    agree(transport, prepared, |rank| format!("rank {rank} failed (its message says why)"))?;
    let (scene, DistributedScene { initial, world, runs }) = setup(path)?;
    let (particles, dt, first_step) = (world.particles.len(), world.dt, world.step);
    let started = Instant::now();
    // Every rank keeps the recorder's clock; rank 0 records the rows, from the gathered world.
    let record = &scene.record;
    let mut recorder = Recorder::new(&record.probes, record.interval);
    recorder.sample(&initial, true).map_err(|e| e.to_string())?;
    drop(initial);
    let mut pieces = Decomposed::new(transport, world).map_err(|e| e.to_string())?;
    let sample = |pieces: &mut Decomposed<Mpi>, recorder: &mut Recorder| -> Result<Option<grainbond::World>, String> {
        let whole = pieces.gather().map_err(|e| e.to_string())?;
        match &whole {
            Some(whole) => recorder.sample(whole, true).map_err(|e| e.to_string())?,
            None => recorder.advance_clock(pieces.piece()),
        }
        Ok(whole)
    };
    for duration in runs {
        let until = pieces.piece().time + duration;
        while !pieces.piece().has_reached(until) {
            pieces.step().map_err(|e| e.to_string())?;
            if recorder.is_due(pieces.piece()) {
                sample(&mut pieces, &mut recorder)?;
            }
        }
    }
    let steps = pieces.piece().step - first_step;
    let counts = piece_counts(transport, &pieces);
    let cuts = pieces.cut_count();
    let gathered = sample(&mut pieces, &mut recorder)?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let Some(world) = gathered else {
        return Ok(());
    };
    let summary = Summary {
        scene: scene.name.clone(),
        ranks: transport.size(),
        threads_per_rank: rayon::current_num_threads(),
        particles,
        time_step_s: dt,
        steps: world.step,
        simulated_time_s: world.time,
        wall_time_s,
        particle_steps_per_second: particles as f64 * steps as f64 / wall_time_s.max(1e-9),
        final_kinetic_energy_j: world.kinetic_energy(),
        bonds_intact: world.bonds.as_ref().map_or(0, |b| b.store.intact()),
        bonds_broken: world.bonds.as_ref().map_or(0, |b| b.broken.len()),
        cuts,
        pieces: counts,
    };
    recorder.table.write(&out.join("series.csv")).map_err(|e| e.to_string())?;
    if world.bonds.is_some() {
        grainbond::write_broken_bonds(&world, &out.join("broken_bonds.csv")).map_err(|e| e.to_string())?;
    }
    grainbond_io::write_json(&out.join("summary.json"), &summary).map_err(|e| e.to_string())?;
    println!(
        "{}: {} particles on {} ranks, {} steps in {:.2} s; {} bonds broken; {} cuts; outputs in {}",
        scene.name,
        particles,
        transport.size(),
        steps,
        wall_time_s,
        summary.bonds_broken,
        cuts,
        out.display()
    );
    Ok(())
}

fn bench(transport: &Mpi, path: &Path, warmup: u64, seconds: f64) -> Result<(), String> {
    let (_, DistributedScene { world, .. }) = setup(path)?;
    let particles = world.particles.len();
    let mut pieces = Decomposed::new(transport, world).map_err(|e| e.to_string())?;
    for _ in 0..warmup {
        pieces.step().map_err(|e| e.to_string())?;
    }
    let started = Instant::now();
    let exchanged_before = pieces.exchange_seconds();
    let mut steps = 0u64;
    loop {
        for _ in 0..10 {
            pieces.step().map_err(|e| e.to_string())?;
        }
        steps += 10;
        // Every rank stops at the same step: when the slowest has run long enough.
        let mut elapsed = [started.elapsed().as_secs_f64()];
        transport.max(&mut elapsed);
        if elapsed[0] >= seconds && steps >= 30 {
            break;
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    let mut wall = [wall_s];
    transport.max(&mut wall);
    let ghosts: u64 = piece_counts(transport, &pieces).iter().map(|c| c.ghosts).sum();
    let mut exchange_s = vec![0.0; transport.size()];
    exchange_s[transport.rank()] = pieces.exchange_seconds() - exchanged_before;
    transport.max(&mut exchange_s);
    let (owned_work, ghost_work) = pieces.work();
    let mut totals = [owned_work, ghost_work, pieces.owned_count() as u64, pieces.ghost_count() as u64];
    transport.sum(&mut totals);
    let per = |work: u64, count: u64| work as f64 / count.max(1) as f64;
    let ghost_cost = per(totals[1], totals[3]) / per(totals[0], totals[2]);
    if transport.rank() == 0 {
        let result = BenchResult {
            ranks: transport.size(),
            threads_per_rank: rayon::current_num_threads(),
            particles,
            steps,
            wall_s: wall[0],
            particle_steps_per_s: particles as f64 * steps as f64 / wall[0],
            ghosts,
            cuts: pieces.cut_count(),
            exchange_s,
            ghost_cost,
        };
        println!("{}", serde_json::to_string(&result).map_err(|e| e.to_string())?);
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let Some(universe) = mpi::initialize() else {
        eprintln!("grainbond-mpi: MPI could not be initialised");
        return ExitCode::FAILURE;
    };
    let transport = Mpi::new(universe.world());
    let result = match &cli.command {
        Command::Run { scene, out, force } => run(&transport, scene, out, *force),
        Command::Bench { scene, warmup, seconds } => bench(&transport, scene, *warmup, *seconds),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            if transport.rank() == 0 || !message.starts_with("rank ") {
                eprintln!("grainbond-mpi (rank {}): {message}", transport.rank());
            }
            ExitCode::FAILURE
        }
    }
}
