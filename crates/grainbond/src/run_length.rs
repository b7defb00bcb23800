//! How long a run will be, judged before it steps: a time step that is positive, a number of
//! steps a run can finish, a clock that still advances at the end, and motions whose steps are
//! not lost to rounding. `run` judges at the start and after each `Bond` stage (where an
//! automatic time step changes); `check` judges at the same points, so both give one verdict.

use crate::error::RunError;
use crate::world::World;
use grainbond_geom::Wall;
use grainbond_geom::math::{Real, Vector};
use grainbond_scene::{CompressEnd, LoadEnd, LoadMethod, MotionSpec, Scene, SceneError, Stage, TimeStep, WallMotion};

/// The most steps a run may take. At 1e7 particle-steps a second, 1e12 steps of a single
/// particle take a day; a count beyond it is a time step or a duration mistyped.
pub const MAX_STEPS: Real = 1e12;

/// The share of a step's move that the coordinates where it happens must resolve: moves
/// rounded by more than this drift measurably over a load stage.
const MOVE_RESOLUTION: Real = 1e-3;

/// The share of its radius that a particle's coordinates must resolve: contact overlaps are
/// a small fraction of a radius.
const RADIUS_RESOLUTION: Real = 1e-6;

/// The steps a run may still take, stage by stage: each an upper bound (a settle stage to its
/// `max_time`, a load stage to its largest travel).
#[derive(Clone, Debug, PartialEq)]
pub struct RunLength {
    /// `(stage index, steps at most)` of every stage from the next on.
    pub stages: Vec<(usize, Real)>,
}

impl RunLength {
    /// The steps of every stage together, at most.
    pub fn steps(&self) -> Real {
        self.stages.iter().map(|(_, n)| n).sum()
    }
}

/// `stages[k] (Kind)`, as reports and errors name a stage.
pub fn stage_name(k: usize, stage: &Stage) -> String {
    let kind = match stage {
        Stage::Run(_) => "Run",
        Stage::Settle(_) => "Settle",
        Stage::Bond(_) => "Bond",
        Stage::Assign(_) => "Assign",
        Stage::Remove(_) => "Remove",
        Stage::Load(_) => "Load",
        Stage::Hold(_) => "Hold",
        Stage::WallMotion(_) => "WallMotion",
        Stage::PlaceWall(_) => "PlaceWall",
        Stage::Compress(_) => "Compress",
        Stage::Damping(_) => "Damping",
    };
    format!("stages[{k}] ({kind})")
}

fn invalid(scene: &Scene, field: String, reason: String) -> RunError {
    SceneError::Invalid { file: scene.source().to_string(), field, reason }.into()
}

/// The steps a stage of `duration` takes at most: it ends at the first step within half a step
/// of its end time, one more where the clock's rounding keeps it just short.
fn timed_steps(duration: Real, dt: Real) -> Real {
    (duration / dt + 0.5).ceil()
}

/// The steps stage `k` takes at most at time step `dt`, or why it would never end.
fn stage_steps(scene: &Scene, k: usize, dt: Real) -> Result<Real, RunError> {
    let name = stage_name(k, &scene.stages[k]);
    Ok(match &scene.stages[k] {
        Stage::Run(run) => timed_steps(run.duration, dt),
        Stage::Settle(settle) => timed_steps(settle.max_time, dt),
        Stage::Hold(hold) => timed_steps(hold.max_time, dt),
        Stage::Load(load) => {
            // A parting steps at the run's own time step whatever the method: its ramp, then
            // its travel at its speed at most.
            let parting = match load.until {
                LoadEnd::Failure { parting: Some(p), .. } => {
                    timed_steps(p.speed / p.acceleration + p.max_travel / p.speed, dt)
                }
                _ => 0.0,
            };
            // A mass-scaled stage pulls at its own time step.
            let dt = match load.method {
                LoadMethod::MassScaled(spec) => spec.time_step,
                _ => dt,
            };
            let quasi_static = matches!(load.method, LoadMethod::QuasiStatic(_));
            let travel = match load.until {
                LoadEnd::Time(_) if quasi_static => return Ok(0.0),
                LoadEnd::Time(t) => return Ok(timed_steps(t, dt)),
                LoadEnd::Displacement(d) | LoadEnd::Failure { max_displacement: d, .. } => d,
            };
            match scene.driven_speed(k, &load.group) {
                // A quasi-static pull takes no step of the dynamics.
                Some(speed) if speed > 0.0 && quasi_static => parting,
                Some(speed) if speed > 0.0 => travel / (speed * dt) + parting,
                _ => {
                    return Err(invalid(
                        scene,
                        format!("{name}.until"),
                        format!(
                            "the group `{}` is not driven at a speed above 0 m/s when the stage begins, so it never \
                             travels the {travel:e} m the stage ends at",
                            load.group
                        ),
                    ));
                }
            }
        }
        Stage::Compress(compress) => {
            let (CompressEnd::Strain(strain) | CompressEnd::Failure { max_strain: strain, .. }) = compress.until;
            let gap = wall_gap(scene, &compress.wall, &compress.opposite);
            let speed = wall_speed(scene, k, &compress.wall) + wall_speed(scene, k, &compress.opposite);
            if speed <= 0.0 {
                return Err(invalid(
                    scene,
                    format!("{name}.wall"),
                    format!(
                        "neither `{}` nor `{}` is set moving towards the sample (along its normal) at a velocity \
                         by an earlier WallMotion stage, so the sample is never compressed (a servo holds a force, \
                         not a rate: it may stand still, and the stage would not end)",
                        compress.wall, compress.opposite
                    ),
                ));
            }
            strain * gap / (speed * dt)
        }
        Stage::Bond(_)
        | Stage::Assign(_)
        | Stage::Remove(_)
        | Stage::WallMotion(_)
        | Stage::PlaceWall(_)
        | Stage::Damping(_) => 0.0,
    })
}

/// The gap between two plane walls where the scene puts them (m): the most a sample between
/// them spans, which placing a wall only shortens.
fn wall_gap(scene: &Scene, a: &str, b: &str) -> Real {
    match (scene.walls.get(a).map(|w| &w.shape), scene.walls.get(b).map(|w| &w.shape)) {
        (Some(Wall::Plane(pa)), Some(Wall::Plane(pb))) => (pb.point - pa.point).dot(&pa.normal).abs(),
        _ => 0.0,
    }
}

/// The speed along its normal towards the particles (m/s, negative: away) at which the plane
/// wall `name` moves when stage `k` begins, as the scene and its WallMotion stages before `k`
/// set it; 0 for a servo, which may stand still.
fn wall_speed(scene: &Scene, k: usize, name: &str) -> Real {
    let Some(spec) = scene.walls.get(name) else { return 0.0 };
    let Wall::Plane(plane) = &spec.shape else { return 0.0 };
    let mut speed = spec.velocity.dot(&plane.normal);
    for stage in &scene.stages[..k] {
        match stage {
            Stage::WallMotion(m) if m.wall == name => {
                speed = match &m.motion {
                    WallMotion::Velocity(v) => v.dot(&plane.normal),
                    // A ramp ends before the stage may: it counts as a wall at rest.
                    WallMotion::Ramp { .. } => 0.0,
                    WallMotion::Servo(_) => 0.0,
                }
            }
            Stage::PlaceWall(p) if p.wall == name => speed = 0.0,
            _ => {}
        }
    }
    speed
}

/// The largest coordinate magnitude of `x`.
fn extent(x: &Vector) -> Real {
    x.amax()
}

/// Refuses a move of `speed * dt` a step made `distance` from the origin, where the
/// coordinates resolve `distance * EPSILON`, if rounding takes more than [`MOVE_RESOLUTION`]
/// of it.
fn check_move(scene: &Scene, field: String, speed: Real, dt: Real, distance: Real) -> Result<(), RunError> {
    let step = speed * dt;
    let resolution = distance * Real::EPSILON;
    if speed == 0.0 || resolution <= MOVE_RESOLUTION * step {
        return Ok(());
    }
    Err(invalid(
        scene,
        field,
        format!(
            "a move of {step:e} m a step ({speed:e} m/s at a time step of {dt:e} s) made {distance:e} m from the \
             origin, where coordinates resolve {resolution:e} m, is lost to rounding (accepted: moves that the \
             coordinates resolve to {MOVE_RESOLUTION:e} of a step, here within {:e} m of the origin): move the \
             sample near the origin",
            MOVE_RESOLUTION * step / Real::EPSILON
        ),
    ))
}

impl World {
    /// Judges the rest of a run of `scene` from stage `next` on, at the present time step: the
    /// step is positive and finite and within the stability limit ([`World::check_time_step`]),
    /// and the run's length is one it can finish ([`World::check_length`]). Returns the steps
    /// each stage may take.
    pub fn check_run(&self, scene: &Scene, next: usize) -> Result<RunLength, RunError> {
        self.check_step_is_positive(scene)?;
        self.check_time_step(scene)?;
        self.check_length(scene, next)
    }

    /// Refuses a time step that is zero (an automatic step can round to it), negative or not
    /// finite.
    fn check_step_is_positive(&self, scene: &Scene) -> Result<(), RunError> {
        let dt = self.dt;
        if !(dt > 0.0 && dt.is_finite()) {
            let asked = match scene.time_step {
                TimeStep::Fixed(dt) => format!("Fixed({dt:e})"),
                TimeStep::Auto(f) => {
                    let s = self.stability();
                    format!(
                        "Auto({f:e}) of the critical step {:e} s (stiffness {:e} N/m, lightest free particle {:e} kg)",
                        s.critical, s.stiffness, s.mass
                    )
                }
            };
            return Err(invalid(
                scene,
                "time_step".into(),
                format!("the time step {asked} is {dt:e} s (accepted: a positive, finite step)"),
            ));
        }
        Ok(())
    }

    /// Judges the length of the rest of a run of `scene` from stage `next` on, at the present
    /// time step: positive and finite; the stages take at most [`MAX_STEPS`] steps together;
    /// the clock still advances at their end; every particle's coordinates resolve a millionth
    /// of its radius; and no driven particle or moving wall (now, or driven by a later
    /// `Assign`) loses its steps' moves to rounding. Returns the steps each stage may take.
    pub fn check_length(&self, scene: &Scene, next: usize) -> Result<RunLength, RunError> {
        self.check_step_is_positive(scene)?;
        let dt = self.dt;
        let mut length = RunLength { stages: Vec::new() };
        for k in next..scene.stages.len() {
            length.stages.push((k, stage_steps(scene, k, dt)?));
        }
        let steps = length.steps();
        if steps.is_nan() || steps > MAX_STEPS {
            let (k, most) = length.stages.iter().copied().fold((next, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            return Err(invalid(
                scene,
                stage_name(k, &scene.stages[k]),
                format!(
                    "the run would take {steps:e} steps at a time step of {dt:e} s, {most:e} of them in this stage \
                     (accepted: at most {MAX_STEPS:e}): lengthen the time step or shorten the stage"
                ),
            ));
        }
        let end = self.time + steps * dt;
        if end.is_nan() || end * Real::EPSILON > MOVE_RESOLUTION * dt {
            return Err(invalid(
                scene,
                "time_step".into(),
                format!(
                    "the clock reaches {end:e} s, where a time step of {dt:e} s is lost to rounding (accepted: a \
                     step above {:e} s there)",
                    end * Real::EPSILON / MOVE_RESOLUTION
                ),
            ));
        }
        self.check_resolution(scene, dt, next)?;
        Ok(length)
    }

    /// The coordinates' resolution against radii and against the moves of driven particles
    /// and walls (see [`World::check_run`]).
    fn check_resolution(&self, scene: &Scene, dt: Real, next: usize) -> Result<(), RunError> {
        let p = &self.particles;
        let mut farthest: Real = 0.0;
        for slot in 0..p.len() {
            let distance = extent(&p.position[slot]);
            farthest = farthest.max(distance);
            let id = self.id(grainbond_geom::Slot(slot as u32));
            if distance * Real::EPSILON > RADIUS_RESOLUTION * p.radius[slot] {
                return Err(invalid(
                    scene,
                    scene.particle_field(id),
                    format!(
                        "particle {id} lies {distance:e} m from the origin, where coordinates resolve {:e} m, more \
                         than {RADIUS_RESOLUTION:e} of its radius {:e} m (accepted: within {:e} m of the origin)",
                        distance * Real::EPSILON,
                        p.radius[slot],
                        RADIUS_RESOLUTION * p.radius[slot] / Real::EPSILON
                    ),
                ));
            }
            if let grainbond_integrate::Motion::Driven(v) = p.motion[slot] {
                check_move(scene, format!("{}.motion", scene.particle_field(id)), v.norm(), dt, distance)?;
            }
        }
        for wall in &self.walls {
            let field = format!("walls.{}.velocity", wall.name);
            check_move(scene, field, wall.velocity.norm(), dt, extent(&wall.shape.anchor()))?;
        }
        for (k, stage) in scene.stages.iter().enumerate().skip(next) {
            if let Stage::Assign(assign) = stage
                && let Some(MotionSpec::Driven(v)) = assign.motion
            {
                let field = format!("{}.motion", stage_name(k, stage));
                check_move(scene, field, v.norm(), dt, farthest)?;
            }
            if let Stage::WallMotion(m) = stage
                && let WallMotion::Velocity(v) = m.motion
            {
                let field = format!("{}.motion", stage_name(k, stage));
                check_move(scene, field, v.norm(), dt, farthest)?;
            }
        }
        Ok(())
    }
}
