//! `grainbond check`: the verdict `run` will give, before the run. The world is built and
//! judged as `run` judges it ([`World::check_run`]); where a `Bond` stage will stiffen it, the
//! stages up to that one are run first without outputs (a dry run: the pour a packing needs
//! before it is bonded, say), so that the step is judged on the bonds that stage creates, as in
//! the run. Then the steps of the rest are counted and their wall time estimated.

use crate::error::RunError;
use crate::progress::ProgressMode;
use crate::run::{RunControl, bond_stage, dry_run};
use crate::run_length::{RunLength, stage_name};
use crate::world::{EXACT_MAX_DOF, ExactStability, StabilityEstimate, World};
use grainbond_geom::math::Real;
use grainbond_scene::{Scene, Stage};
use std::time::{Duration, Instant};

/// How far `check` goes.
#[derive(Clone, Debug)]
pub struct CheckOptions {
    /// The most steps of the dry run up to the `Bond` stage; past them (and with `Some(0)`)
    /// the bonds are made on the configuration the dry run reached, and the verdict on the
    /// bonded step is an estimate. `None` (the default): no bound.
    pub dry_run_steps: Option<u64>,
    /// Whether the dry run reports its progress.
    pub progress: ProgressMode,
    /// Where the dry run took less, how long a copy of the world is stepped to measure the
    /// speed (default 0.3 s; at least one step is timed).
    pub speed_sample: Duration,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self { dry_run_steps: None, progress: ProgressMode::Quiet, speed_sample: Duration::from_millis(300) }
    }
}

/// The time step as judged at one point of the run.
#[derive(Clone, Debug)]
pub struct TimeStepVerdict {
    /// Where: `start`, or the `Bond` stage after which the step was judged.
    pub at: String,
    /// The time step (s).
    pub dt: Real,
    /// The critical step estimate and what it comes from.
    pub stability: StabilityEstimate,
    /// The exact critical step of the same springs (`None`: no free particle, more than
    /// [`EXACT_MAX_DOF`] degrees of freedom, or the eigensolver found no finite answer).
    pub exact: Option<ExactStability>,
    /// Degrees of freedom of the network (six a free particle).
    pub dof: usize,
    /// The largest accepted step, `dt_safety` times the critical step the guard judged by
    /// (s): the estimate's where it admits the step, else the exact one.
    pub limit: Real,
    /// Bonds made by then.
    pub bonds: usize,
    /// True when judged on bonds made early (a dry run stopped before its `Bond` stage).
    pub estimated: bool,
}

/// What `check` found: the scene accepted, its size, the time step at every point it is
/// judged, and how long the run takes.
#[derive(Clone, Debug)]
pub struct CheckReport {
    /// Particles.
    pub particles: usize,
    /// Lightest, heaviest and total mass (kg).
    pub mass: (Real, Real, Real),
    /// The time step at the start and after the `Bond` stage.
    pub verdicts: Vec<TimeStepVerdict>,
    /// Steps the dry run took, and its wall time (s).
    pub dry_run: Option<(u64, Real)>,
    /// The steps of the stages left after the dry run, each at most.
    pub length: RunLength,
    /// Steps of the whole run at most: the dry run's and the rest's.
    pub steps: Real,
    /// Particle-steps per second measured here (on this machine, in this pool of threads).
    pub particle_steps_per_second: Real,
    /// The wall time the run takes at most, at that speed (s).
    pub wall_time_s: Real,
}

/// Judges `scene` as `grainbond run` will (see the module documentation); `Err` is the
/// refusal `run` would give.
pub fn check_scene(scene: &Scene, options: &CheckOptions) -> Result<CheckReport, RunError> {
    // As `World::from_scene` builds and judges the world for a run, keeping the length.
    let world = World::build(scene)?;
    let length = world.check_run(scene, 0)?;
    crate::run::check_probes(scene, &world)?;
    let p = &world.particles;
    let mass = p
        .mass
        .iter()
        .fold((Real::INFINITY, 0.0, 0.0), |(lo, hi, sum): (Real, Real, Real), &m| (lo.min(m), hi.max(m), sum + m));
    let mut verdicts = vec![verdict(&world, scene, "start".into(), false)];
    let first_bond = scene.stages.iter().enumerate().find_map(|(k, s)| match s {
        Stage::Bond(b) => Some((k, b)),
        _ => None,
    });
    let Some((bond, stage)) = first_bond else {
        let speed = measure_speed(&world, None, options.speed_sample);
        return Ok(report(&world, mass, verdicts, None, length, 0, speed));
    };
    let control = RunControl { max_steps: options.dry_run_steps, progress: options.progress, ..RunControl::default() };
    let started = Instant::now();
    let (mut world, result) = dry_run(scene, world, &control, bond + 1)?;
    let dry = (world.step, started.elapsed().as_secs_f64());
    let name = stage_name(bond, &scene.stages[bond]);
    let (length, estimated) = match result {
        // The Bond stage judged the run; what is left of it is counted here.
        Ok(()) => (world.check_length(scene, bond + 1)?, false),
        // Stopped before the Bond stage: bond the configuration reached, as the run will.
        Err(RunError::Stopped { .. }) if world.bonds.is_none() => (bond_stage(scene, bond, stage, &mut world)?.1, true),
        Err(error) => return Err(error),
    };
    verdicts.push(verdict(&world, scene, name, estimated));
    let speed = measure_speed(&world, Some(dry), options.speed_sample);
    Ok(report(&world, mass, verdicts, Some(dry), length, dry.0, speed))
}

fn verdict(world: &World, scene: &Scene, at: String, estimated: bool) -> TimeStepVerdict {
    let stability = world.stability();
    let exact = world.exact_stability();
    TimeStepVerdict {
        at,
        dt: world.dt,
        stability,
        limit: scene.dt_safety * world.guard_critical(scene, &stability, || exact),
        exact,
        dof: 6 * world.particles.free_count(),
        bonds: world.bonds.as_ref().map_or(0, |b| b.store.intact()),
        estimated,
    }
}

fn report(
    world: &World,
    mass: (Real, Real, Real),
    verdicts: Vec<TimeStepVerdict>,
    dry_run: Option<(u64, Real)>,
    length: RunLength,
    steps_taken: u64,
    particle_steps_per_second: Real,
) -> CheckReport {
    let particles = world.particles.len();
    let left = length.steps();
    CheckReport {
        particles,
        mass,
        verdicts,
        dry_run,
        steps: steps_taken as Real + left,
        wall_time_s: if particles == 0 { 0.0 } else { left * particles as Real / particle_steps_per_second },
        length,
        particle_steps_per_second,
    }
}

/// Particle-steps per second: the dry run's, or, where it took less than `sample`, those of a
/// copy of `world` stepped that long (one step at least).
fn measure_speed(world: &World, dry_run: Option<(u64, Real)>, sample: Duration) -> Real {
    let n = world.particles.len() as Real;
    if let Some((steps, wall)) = dry_run
        && steps > 0
        && wall >= sample.as_secs_f64()
    {
        return n * steps as Real / wall;
    }
    let mut copy = world.clone();
    let started = Instant::now();
    let mut steps = 0u64;
    while steps == 0 || started.elapsed() < sample {
        copy.step();
        steps += 1;
    }
    n * steps as Real / started.elapsed().as_secs_f64().max(1e-9)
}

impl CheckReport {
    /// The lines `grainbond check` prints for `scene`.
    pub fn lines(&self, scene: &Scene) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        // Writing into a String cannot fail.
        let mut line = |text: String| {
            let _ = writeln!(out, "{text}");
        };
        let (min, max, total) = self.mass;
        line(format!("scene           {} ({})", scene.name, scene.source()));
        line(format!("particles       {}", self.particles));
        line(format!("mass            min {min:.4e} kg, max {max:.4e} kg, total {total:.4e} kg"));
        for v in &self.verdicts {
            let s = &v.stability;
            let estimated = if v.estimated { " (estimated: the dry run stopped before it)" } else { "" };
            line(format!("time step at {}{estimated}: {} bonds", v.at, v.bonds));
            line(format!(
                "  critical      {:.4e} s (stiffness {:.4e} N/m, lightest free particle {:.4e} kg, coordination {})",
                s.critical, s.stiffness, s.mass, s.coordination
            ));
            if let Some(e) = &v.exact {
                let how = if e.dense { "dense" } else { "Krylov" };
                line(format!(
                    "  exact         {:.4e} s (largest eigenvalue of {} degrees of freedom, {how}; \
                     the estimate is {:.3} of it)",
                    e.critical,
                    e.dof,
                    s.critical / e.critical
                ));
            } else {
                let why = if v.dof == 0 {
                    "not sought: no free particle".to_string()
                } else if v.dof > EXACT_MAX_DOF {
                    format!("not sought: {} degrees of freedom, more than {EXACT_MAX_DOF}", v.dof)
                } else {
                    "the eigensolver found no finite answer".to_string()
                };
                line(format!("  exact         none ({why}): the estimate stands"));
            }
            let ratio = v.dt / s.critical;
            line(format!("  chosen        {:.4e} s = {ratio:.3} x critical, limit {:.4e} s: ok", v.dt, v.limit));
        }
        if let Some((steps, wall)) = self.dry_run.filter(|(steps, _)| *steps > 0) {
            line(format!("dry run         {steps} steps in {wall:.2} s"));
        }
        for &(k, steps) in self.length.stages.iter().filter(|(_, steps)| *steps > 0.0) {
            line(format!("  {:<34} at most {steps:.3e} steps", stage_name(k, &scene.stages[k])));
        }
        line(format!(
            "run             at most {:.4e} steps, about {} of wall time at most ({:.3e} particle-steps/s here)",
            self.steps,
            duration(self.wall_time_s),
            self.particle_steps_per_second
        ));
        line("verdict         ok: `grainbond run` accepts this scene".into());
        out
    }
}

/// A wall time as people read it.
fn duration(seconds: Real) -> String {
    match seconds {
        s if s < 120.0 => format!("{s:.1} s"),
        s if s < 7200.0 => format!("{:.1} min", s / 60.0),
        s if s < 172_800.0 => format!("{:.1} h", s / 3600.0),
        s => format!("{:.1} days", s / 86_400.0),
    }
}
