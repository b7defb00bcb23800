//! The hourglass case of `cargo xtask bench`, in its own process (`xtask bench-hourglass`):
//! pour and bond the built-in sample (`HourglassSpec::default()`), then time the bonded packing
//! at rest, held by both grips, and the traction stage at the built-in pull rate; prints one
//! JSON line.

use crate::Result;
use clap::Args;
use grainbond::run_scene;
use grainbond_integrate::Motion;
use grainbond_scene::{AssignStage, HourglassSpec, MotionSpec, OutputSettings, Stage};
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// What the hourglass case runs.
#[derive(Args, Clone, Debug)]
pub struct HourglassArgs {
    /// Size of the rayon pool the case runs in.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub threads: usize,
    /// Timed steps of each phase continue until at least this wall time (s).
    #[arg(long)]
    pub seconds: f64,
}

/// What the hourglass case measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HourglassResult {
    /// Size of the rayon pool.
    pub threads: usize,
    /// Particles of the sample.
    pub particles: usize,
    /// Bonds created.
    pub bonds: usize,
    /// Time step (s).
    pub dt_s: f64,
    /// Pour, settle, bond, grips and the hold before the pull (s of wall time).
    pub setup_s: f64,
    /// Steps per second of the bonded packing held by both grips, walls removed.
    pub packing_steps_per_s: f64,
    /// Steps per second of the traction stage (the upper grip driven).
    pub traction_steps_per_s: f64,
    /// The pull speed of the traction stage (m/s).
    pub pull_speed_m_s: f64,
    /// Wall time a pull at [`SLOW_PULL`] would take over [`SLOW_TRAVEL`] at the measured
    /// traction steps per second (s): an estimate, the step costing the same at any rate.
    pub slow_pull_estimate_s: f64,
}

/// The experiment's pull rate of the performance target (m/s) and the travel of a pull to
/// failure at it (m): the built-in sample peaks after 6 um and its load stage, ended on
/// `failure_end`, stops after 29 um (`grainbond run` of the built-in scene at 1e-5 m/s).
pub const SLOW_PULL: f64 = 1e-5;
pub const SLOW_TRAVEL: f64 = 3e-5;

/// Runs the case in a rayon pool of the requested size and prints its [`HourglassResult`].
pub fn run(args: &HourglassArgs) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(args.threads).build()?;
    let result = grainbond::AwakeWorkers::install(&pool, || measure(args))?;
    println!("{}", serde_json::to_string(&result)?);
    Ok(())
}

fn measure(args: &HourglassArgs) -> Result<HourglassResult> {
    let setup = Instant::now();
    let mut scene = HourglassSpec::default().scene();
    // Run the stages before the pull; the assignment that drives the upper grip is applied
    // by hand after the packing's measurement.
    let load =
        scene.stages.iter().position(|s| matches!(s, Stage::Load(_))).ok_or("the hourglass has no Load stage")?;
    let (drive, group, velocity) = scene.stages[..load]
        .iter()
        .enumerate()
        .rev()
        .find_map(|(k, stage)| match stage {
            Stage::Assign(AssignStage { group, motion: Some(MotionSpec::Driven(v)), .. }) => {
                Some((k, group.clone(), *v))
            }
            _ => None,
        })
        .ok_or("the hourglass drives no grip before its Load stage")?;
    scene.stages.truncate(drive);
    scene.output = OutputSettings {
        vtk_interval: None,
        checkpoint_interval: None,
        final_checkpoint: false,
        plot: false,
        ..Default::default()
    };
    let mut world = run_scene(&scene, None)?.world;
    let setup_s = setup.elapsed().as_secs_f64();

    let target = Duration::from_secs_f64(args.seconds);
    let timed = |world: &mut grainbond::World| {
        let started = Instant::now();
        let mut steps = 0u64;
        while steps < 10 || started.elapsed() < target {
            world.step_deferring_kick();
            steps += 1;
        }
        world.finish_kick();
        steps as f64 / started.elapsed().as_secs_f64()
    };
    let packing_steps_per_s = timed(&mut world);
    let members = world.group(&group).ok_or_else(|| format!("no group `{group}`"))?.members.clone();
    world.set_motion(&members, Motion::Driven(velocity));
    let traction_steps_per_s = timed(&mut world);
    if !world.state_is_finite() {
        return Err("the hourglass blew up: non-finite state".into());
    }
    let pull_speed = velocity.norm();
    Ok(HourglassResult {
        threads: args.threads,
        particles: world.particles.len(),
        bonds: world.bonds.as_ref().map_or(0, |b| b.store.len()),
        dt_s: world.dt,
        setup_s,
        packing_steps_per_s,
        traction_steps_per_s,
        pull_speed_m_s: pull_speed,
        slow_pull_estimate_s: SLOW_TRAVEL / (SLOW_PULL * world.dt) / traction_steps_per_s,
    })
}
