//! The runner: steps a world through a scene's stages, with the watchdog, the records, the
//! snapshots, checkpoints and the stop requests.

use super::inertia::inertial_number;
use super::quasi_static::Pull;
use super::{
    CHECK_INTERVAL, CHECKPOINT_FORMAT, Checkpoint, Progress, RunControl, RunnerState, StageReport, bond_stage,
    mismatched,
};
use crate::error::{RunError, StopReason};
use crate::output::Snapshots;
use crate::record::Recorder;
use crate::run_length::stage_name;
use crate::traction::TractionResult;
use crate::world::{Group, World};
use grainbond_geom::math::{Real, Vector};
use grainbond_io::IoError;
use grainbond_scene::{LoadEnd, LoadMethod, LoadStage, MAX_INERTIAL_NUMBER, Scene, SettleStage, Stage};
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// Everything a run keeps besides the world.
pub(super) struct Runner<'a> {
    pub(super) scene: &'a Scene,
    pub(super) out: Option<&'a Path>,
    pub(super) control: &'a RunControl,
    pub(super) progress: crate::progress::Progress,
    pub(super) recorder: Recorder,
    pub(super) snapshots: Option<Snapshots>,
    pub(super) state: RunnerState,
    /// Steps taken by this invocation.
    pub(super) steps_taken: u64,
    /// When the last checkpoint was written (or the run began).
    pub(super) last_checkpoint: Instant,
}

impl Runner<'_> {
    /// One step with the watchdog, the probes, the snapshots and the checkpoints. The step's
    /// closing half kick is left to the next one ([`World::step_deferring_kick`]) unless one of
    /// them reads the velocities now.
    pub(super) fn step(&mut self, world: &mut World) -> Result<(), RunError> {
        world.step_deferring_kick();
        self.steps_taken += 1;
        self.state.watchdog.steps_since_check += 1;
        let due = self.recorder.is_due(world);
        let check = due || self.state.watchdog.steps_since_check >= CHECK_INTERVAL;
        let snapshot = self.snapshot_is_due(world);
        let checkpoint =
            self.scene.output.checkpoint_interval.filter(|_| world.has_reached(self.state.next_checkpoint));
        // The wall clock is read at the watchdog's checks only.
        let timed = check && self.checkpoint_is_timed();
        let stop = self.stop_reason();
        if check || snapshot || checkpoint.is_some() || timed || stop.is_some() {
            world.finish_kick();
        }
        if check {
            self.state.watchdog.rejudge(world, self.scene, self.state.stage)?;
            self.state.watchdog.check(world)?;
        }
        if due {
            self.recorder.sample(world, true)?;
        }
        if snapshot {
            self.write_snapshot(world)?;
        }
        self.progress.update(world.time, world.step);
        if let Some(interval) = checkpoint {
            self.state.next_checkpoint = world.time + interval;
        }
        self.checkpoint_and_stop(world, stop, checkpoint.is_some() || timed)
    }

    /// Whether the wall-clock interval between checkpoints has passed since the last one.
    pub(super) fn checkpoint_is_timed(&self) -> bool {
        self.control.checkpoint_every.is_some_and(|every| self.last_checkpoint.elapsed() >= every)
    }

    /// Writes the checkpoint where it is `due` or the run must `stop`, then stops it there.
    pub(super) fn checkpoint_and_stop(
        &mut self,
        world: &World,
        stop: Option<StopReason>,
        due: bool,
    ) -> Result<(), RunError> {
        if due || stop.is_some() {
            self.write_checkpoint(world)?;
        }
        match stop {
            Some(reason) => Err(RunError::Stopped { step: world.step, time: world.time, reason }),
            None => Ok(()),
        }
    }

    /// Why the run must stop after this step, if it must.
    pub(super) fn stop_reason(&self) -> Option<StopReason> {
        if let Some(signal) = self.control.stop.as_ref().map(|s| s.load(Ordering::Relaxed)).filter(|&s| s != 0) {
            return Some(StopReason::Signal(signal));
        }
        self.control.max_steps.filter(|&most| self.steps_taken >= most).map(StopReason::StepLimit)
    }

    pub(super) fn snapshot_is_due(&self, world: &World) -> bool {
        self.snapshots.is_some()
            && self.scene.output.vtk_interval.is_some()
            && world.has_reached(self.state.next_snapshot)
    }

    pub(super) fn write_snapshot(&mut self, world: &World) -> Result<(), RunError> {
        if let (Some(snapshots), Some(interval)) = (&mut self.snapshots, self.scene.output.vtk_interval) {
            snapshots.write(world)?;
            self.state.next_snapshot = world.time + interval;
        }
        Ok(())
    }

    /// Writes the snapshot of the end of the run, unless the last one was taken then.
    pub(super) fn write_final_snapshot(&mut self, world: &World) -> Result<(), RunError> {
        match &self.snapshots {
            Some(snapshots) if snapshots.last_time() != Some(world.time) => self.write_snapshot(world),
            _ => Ok(()),
        }
    }

    /// Writes `checkpoint.ron` into the output folder (atomically).
    pub(super) fn write_checkpoint(&mut self, world: &World) -> Result<(), RunError> {
        let Some(dir) = self.out else {
            return Ok(());
        };
        (self.state.recorder_next_time, self.state.rows) = self.recorder.state();
        if let Some(snapshots) = &self.snapshots {
            (self.state.particle_snapshots, self.state.bond_snapshots) = snapshots.entries();
            self.state.wall_snapshots = snapshots.wall_entries();
        }
        let checkpoint = Checkpoint {
            format: CHECKPOINT_FORMAT,
            scene: self.scene.clone(),
            world: world.clone(),
            runner: self.state.clone(),
        };
        let path = dir.join("checkpoint.ron");
        let text =
            ron::to_string(&checkpoint).map_err(|e| IoError::Invalid { path: path.clone(), reason: e.to_string() })?;
        grainbond_io::write_atomically(&path, |w| w.write_all(text.as_bytes()))?;
        self.last_checkpoint = Instant::now();
        Ok(())
    }

    /// Runs (or continues) stage `k`.
    pub(super) fn run_stage(&mut self, k: usize, stage: &Stage, world: &mut World) -> Result<(), RunError> {
        let name = stage_name(k, stage);
        let failed = |reason: String| RunError::Stage { file: self.scene.source().into(), stage: name.clone(), reason };
        if matches!(self.state.progress, Progress::Start) {
            self.state.stage_first_step = world.step;
        }
        let latest_end = match stage {
            Stage::Run(run) => Some(run.duration),
            Stage::Settle(settle) => Some(settle.max_time),
            Stage::Hold(hold) => Some(hold.max_time),
            Stage::Load(load) => match load.until {
                LoadEnd::Time(t) => Some(t),
                LoadEnd::Displacement(d) | LoadEnd::Failure { max_displacement: d, .. } => {
                    world.group(&load.group).and_then(|g| world.group_velocity(g)).map(|v| d / v.norm())
                }
            },
            _ => None,
        };
        self.progress.start(&name, latest_end.map(|d| (world.time, world.time + d)), world.step);
        let note = match stage {
            Stage::Run(run) => {
                if matches!(self.state.progress, Progress::Start) {
                    self.state.progress = Progress::Run { until: world.time + run.duration };
                }
                while let Progress::Run { until } = self.state.progress
                    && !world.has_reached(until)
                {
                    self.step(world)?;
                }
                format!("ran {} s", run.duration)
            }
            Stage::Settle(settle) => self.settle(world, settle, &name)?,
            Stage::Bond(bond) => {
                let (count, _) = bond_stage(self.scene, k, bond, world)?;
                self.state.bonds_created = count;
                let z = world.coordination();
                let mean = z.iter().sum::<usize>() as Real / z.len().max(1) as Real;
                format!("{count} bonds, mean coordination {mean:.2}, time step {:.4e} s", world.dt)
            }
            Stage::Assign(assign) => {
                let mut members = world.select(&assign.select).map_err(|e| failed(e.to_string()))?;
                for excluded in &assign.exclude {
                    let group = world.group(excluded).ok_or_else(|| failed(format!("no group `{excluded}`")))?;
                    members.retain(|i| group.members.binary_search(i).is_err());
                }
                if let Some(motion) = assign.motion {
                    world.set_motion(&members, motion.motion());
                }
                let note = format!("{} particles in `{}`", members.len(), assign.group);
                world.assign_group(&assign.group, members);
                note
            }
            Stage::Remove(remove) => {
                world.remove_walls(&remove.walls);
                format!("removed {}", remove.walls.join(", "))
            }
            Stage::Load(load) => self.load(world, load, &name)?,
            Stage::Hold(hold) => self.hold(world, hold, &name)?,
            Stage::WallMotion(stage) => {
                if !world.set_wall_motion(&stage.wall, &stage.motion) {
                    return Err(failed(format!("the wall `{}` is not in the run", stage.wall)));
                }
                format!("`{}` moves by {:?}", stage.wall, stage.motion)
            }
            Stage::PlaceWall(place) => {
                let members = world.select(&place.against).map_err(|e| failed(e.to_string()))?;
                let moved = world.place_wall(&place.wall, &members, place.gap).ok_or_else(|| {
                    failed(format!("`{}` is not a plane in the run, or the selection is empty", place.wall))
                })?;
                format!("`{}` moved {moved:.6e} m along its normal", place.wall)
            }
            Stage::Compress(compress) => self.compress(world, compress, &name)?,
            Stage::Damping(damping) => {
                // The viscous term is explicit: it decays a velocity by `1 - c dt` a step.
                if damping.viscous * world.dt >= 1.0 {
                    return Err(failed(format!(
                        "viscous damping {} 1/s times the time step {:e} s is {}, not below 1: the explicit \
                         update would overshoot rest; lower it below {:.4e} 1/s",
                        damping.viscous,
                        world.dt,
                        damping.viscous * world.dt,
                        1.0 / world.dt
                    )));
                }
                world.damping = *damping;
                format!("local damping {}, viscous damping {} 1/s", damping.local, damping.viscous)
            }
        };
        world.finish_kick();
        self.progress.finish();
        let steps = world.step - self.state.stage_first_step;
        self.state.reports.push(StageReport { stage: name, end_time_s: world.time, steps, note });
        self.state.progress = Progress::Start;
        self.state.stage = k + 1;
        Ok(())
    }

    pub(super) fn settle(&mut self, world: &mut World, settle: &SettleStage, name: &str) -> Result<String, RunError> {
        if matches!(self.state.progress, Progress::Start) {
            self.state.progress = Progress::Settle { start: world.time };
        }
        let Progress::Settle { start } = self.state.progress else { return Err(mismatched(self.scene, name)) };
        let per_particle = |world: &World| world.kinetic_energy() / world.particles.free_count().max(1) as Real;
        // Check, then step: a run resumed from a checkpoint written after a step makes the
        // same checks.
        loop {
            let elapsed = world.time - start;
            if world.step.is_multiple_of(CHECK_INTERVAL) && elapsed >= settle.min_time {
                world.finish_kick();
                let energy = per_particle(world);
                if energy < settle.kinetic_energy_per_particle {
                    return Ok(format!("settled after {elapsed:.4} s ({energy:.3e} J per particle)"));
                }
            }
            if elapsed >= settle.max_time {
                world.finish_kick();
                let energy = per_particle(world);
                self.state.warnings.push(format!(
                    "{name}: not settled after max_time = {} s ({energy:.3e} J per particle, threshold {:.3e})",
                    settle.max_time, settle.kinetic_energy_per_particle
                ));
                return Ok(format!("stopped at max_time, {energy:.3e} J per particle"));
            }
            self.step(world)?;
        }
    }

    pub(super) fn load(&mut self, world: &mut World, load: &LoadStage, name: &str) -> Result<String, RunError> {
        let group = world
            .group(&load.group)
            .ok_or_else(|| RunError::Stage {
                file: self.scene.source().into(),
                stage: name.to_string(),
                reason: format!("no group `{}` has been made", load.group),
            })?
            .clone();
        let velocity = world.group_velocity(&group).filter(|v| v.norm() > 0.0).ok_or_else(|| RunError::Stage {
            file: self.scene.source().into(),
            stage: name.to_string(),
            reason: format!("the group `{}` is empty or not driven", load.group),
        })?;
        let direction = velocity.normalize();
        let drop_fraction = match load.until {
            LoadEnd::Failure { drop_fraction, .. } => Some(drop_fraction),
            _ => None,
        };
        if matches!(self.state.progress, Progress::Start) {
            let origin = world.group_displacement(&group);
            let (curve, increments) = Default::default();
            let unscaled_dt = match load.method {
                LoadMethod::MassScaled(spec) => Some(self.scale_masses(world, spec.time_step, name)?),
                _ => None,
            };
            let parting = None;
            self.state.progress = Progress::Load { start: world.time, origin, curve, increments, unscaled_dt, parting };
        }
        // A run resumed during the parting finds the group at the parting's speed.
        let (pull_speed, parting) = match &self.state.progress {
            Progress::Load { parting: Some(began), .. } => (began.pull_speed, true),
            _ => (velocity.norm(), false),
        };
        let dynamic = !matches!(load.method, LoadMethod::QuasiStatic(_));
        match &load.method {
            _ if parting => {}
            LoadMethod::QuasiStatic(spec) => {
                let pull = Pull { group: &group, direction, speed: pull_speed, drop_fraction };
                self.load_quasi_static(world, load, spec, &pull, name)?;
            }
            _ => self.load_dynamically(world, load, &group, &direction, drop_fraction, name)?,
        }
        // The pull ended on the failure's confirmation unless at its travel limit.
        let confirmed = match (&self.state.progress, &load.until) {
            (Progress::Load { curve, .. }, LoadEnd::Failure { max_displacement, .. }) => {
                curve.parting_from().is_some() || curve.travel() < *max_displacement
            }
            _ => false,
        };
        // The parting's inertia is the true one: a mass-scaled stage gets its masses back first.
        let restored_dt = match (&mut self.state.progress, confirmed) {
            (Progress::Load { unscaled_dt, .. }, true) => unscaled_dt.take(),
            _ => None,
        };
        if let Some(dt) = restored_dt {
            unscale_masses(world, dt);
        }
        let parted_weight = match confirmed {
            true => self.part(world, load, &group, &direction, pull_speed, name)?,
            false => None,
        };
        let Progress::Load { curve, increments, unscaled_dt, .. } = std::mem::take(&mut self.state.progress) else {
            return Err(mismatched(self.scene, name));
        };
        let mut result = curve.result(&load.group, load.section_diameter, &load.until, parted_weight);
        result.hanging_weight_n = parted_weight.or_else(|| world.hanging_weight(&group));
        // A mass-scaled stage's scale, its masses restored or not (before a parting, or on a
        // run resumed during it): the inertial number is that of the scaled density.
        let stage_scale = match load.method {
            LoadMethod::MassScaled(spec) => (spec.time_step / unscaled_dt.or(restored_dt).unwrap_or(world.dt)).powi(2),
            _ => 1.0,
        };
        if dynamic {
            let peak = result.peak_force_n;
            let inertia = inertial_number(world, &direction, pull_speed, peak, load.section_diameter);
            result.inertial_number = inertia.map(|i| i * (stage_scale / world.mass_scale()).sqrt());
        }
        if let Some(dt) = unscaled_dt {
            unscale_masses(world, dt);
        }
        result.method = match load.method {
            LoadMethod::Explicit => format!("explicit at {pull_speed:e} m/s"),
            LoadMethod::MassScaled(spec) => format!(
                "explicit at {pull_speed:e} m/s, masses x {:.4e} for a step of {:e} s",
                stage_scale, spec.time_step
            ),
            LoadMethod::QuasiStatic(spec) => {
                format!("quasi-static, increments of {:e} to {:e} m", spec.min_increment, spec.max_increment)
            }
        };
        if let LoadEnd::Failure { parting: Some(p), .. } = load.until {
            result.method.push_str(&format!(", parted at {:e} m/s", p.speed));
        }
        let mut note = format!(
            "{}: peak {:.4} N at {:.3e} m, residual {:.4} N{}",
            result.method,
            result.peak_force_n,
            result.displacement_at_peak_m,
            result.residual_force_n,
            result.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
        );
        note.push_str(&match (parted_weight, result.hanging_weight_n) {
            (Some(_), _) => format!(
                ", parted after {:.3e} m of travel: the residual is the weight the bonds hang on `{}`",
                result.displacement_m, load.group
            ),
            (None, Some(w)) => format!(", parted: the bonds hang {w:.4} N on `{}`", load.group),
            (None, None) => format!(", bonds still join `{}` to the held particles", load.group),
        });
        if let LoadEnd::Failure { parting: Some(parting), .. } = load.until
            && confirmed
            && parted_weight.is_none()
        {
            self.state.warnings.push(format!(
                "{name}: not parted after parting.max_travel = {:e} m: bonds still join `{}` to the held particles, and \
                 the residual {:.4} N is the mean force after the failure, which holds their load (a larger max_travel \
                 parts the sample)",
                parting.max_travel,
                load.group, result.residual_force_n
            ));
        }
        match load.method {
            LoadMethod::QuasiStatic(_) => note = format!("{note}; {}", increments.note()),
            LoadMethod::MassScaled(spec) => self.judge_inertia(&mut result, spec.max_inertial_number, name, &mut note),
            LoadMethod::Explicit => self.judge_inertia(&mut result, MAX_INERTIAL_NUMBER, name, &mut note),
        }
        self.state.curves.push(curve);
        self.state.traction.push(result);
        Ok(note)
    }

    /// Scales the masses for a mass-scaled Load stage so that it steps at `time_step`, and
    /// judges that step against the scaled limit; returns the step it replaced.
    fn scale_masses(&mut self, world: &mut World, time_step: Real, name: &str) -> Result<Real, RunError> {
        let dt = world.dt;
        if time_step < dt {
            return Err(RunError::Stage {
                file: self.scene.source().into(),
                stage: name.to_string(),
                reason: format!(
                    "method.MassScaled.time_step {time_step:e} s is below the run's time step {dt:e} s: mass scaling \
                     makes the particles heavier, never lighter (accepted: {dt:e} s or more)"
                ),
            });
        }
        world.finish_kick();
        // The heavier particles keep their velocities: the kinetic energy they gain is energy
        // the system received.
        let kinetic = world.kinetic_energy();
        world.set_mass_scale((time_step / dt).powi(2));
        self.state.watchdog.budget += world.kinetic_energy() - kinetic;
        world.dt = time_step;
        world.check_time_step(self.scene)?;
        Ok(dt)
    }

    /// Adds the pull's inertial number to the stage's note, and a warning where it lies above
    /// `limit`: the result then carries the inertia of the pull.
    fn judge_inertia(&mut self, result: &mut TractionResult, limit: Real, name: &str, note: &mut String) {
        let Some(inertia) = result.inertial_number else { return };
        note.push_str(&format!(", inertial number {inertia:.2e}"));
        if inertia <= limit {
            result.method.push_str(&format!(": quasi-static, its inertial number {inertia:.2e} at most {limit:e}"));
        } else {
            result.method.push_str(&format!(": its inertial number {inertia:.2e} above the quasi-static {limit:e}"));
            self.state.warnings.push(format!(
                "{name}: the pull's inertial number {inertia:.2e} is above the quasi-static {limit:e}: its \
                 result carries the inertia of the pull (a slower pull, or the QuasiStatic method, gives the \
                 rate-independent one)"
            ));
        }
    }

    /// Steps a Load stage's dynamics until its end condition holds, recording the curve.
    fn load_dynamically(
        &mut self,
        world: &mut World,
        load: &LoadStage,
        group: &Group,
        direction: &Vector,
        drop_fraction: Option<Real>,
        name: &str,
    ) -> Result<(), RunError> {
        loop {
            let Progress::Load { start, origin, curve, .. } = &mut self.state.progress else {
                return Err(mismatched(self.scene, name));
            };
            let displacement = (world.group_displacement(group) - *origin).dot(direction);
            let time = world.time - *start;
            curve.push(displacement, time, world.group_force(group).dot(direction), drop_fraction);
            if curve.finished(&load.until, displacement, time) {
                return Ok(());
            }
            self.step(world)?;
        }
    }
}

/// Gives a mass-scaled stage's world its true masses and the time step `dt` back.
fn unscale_masses(world: &mut World, dt: Real) {
    // The last step's closing half kick belongs to the scaled masses.
    world.finish_kick();
    world.set_mass_scale(1.0);
    world.dt = dt;
}
