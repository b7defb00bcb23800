//! Probes: the columns of `series.csv`, sampled at the scene's interval.

use crate::world::{World, voigt};
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_io::{IoError, SeriesTable};
use grainbond_scene::{Probe, Region};

/// Samples the scene's probes into a table.
#[derive(Clone, Debug)]
pub struct Recorder {
    probes: Vec<Probe>,
    interval: Real,
    next_time: Real,
    /// The recorded rows.
    pub table: SeriesTable,
}

fn vector_columns(name: &str) -> [String; 3] {
    [format!("{name}_x"), format!("{name}_y"), format!("{name}_z")]
}

/// The six columns of a symmetric tensor, in Voigt order.
fn tensor_columns(name: &str) -> [String; 6] {
    ["xx", "yy", "zz", "yz", "xz", "xy"].map(|c| format!("{name}_{c}"))
}

/// A region as a column name reads it: its kind and numbers.
fn region_label(region: &Region) -> String {
    let v = |v: &Vector| format!("{}_{}_{}", v.x, v.y, v.z);
    match region {
        Region::Box { min, max } => format!("box_{}_{}", v(min), v(max)),
        Region::Ball { center, radius } => format!("ball_{}_{radius}", v(center)),
        Region::HalfSpace { point, normal } => format!("halfspace_{}_{}", v(point), v(normal)),
    }
}

impl Recorder {
    /// A recorder of `probes` every `interval` seconds of simulated time (0: every step).
    pub fn new(probes: &[Probe], interval: Real) -> Self {
        let mut columns = vec!["time_s".to_string(), "step".to_string()];
        for probe in probes {
            match probe {
                Probe::KineticEnergy => columns.push("kinetic_energy_j".into()),
                Probe::Contacts => columns.push("contacts".into()),
                Probe::WallForce(wall) => columns.extend(vector_columns(&format!("wall_force_n:{wall}"))),
                Probe::ParticlePosition(i) => columns.extend(vector_columns(&format!("position_m:{i}"))),
                Probe::ParticleVelocity(i) => columns.extend(vector_columns(&format!("velocity_m_s:{i}"))),
                Probe::ParticleSpin(i) => columns.extend(vector_columns(&format!("spin_rad_s:{i}"))),
                Probe::GroupForce(g) => columns.extend(vector_columns(&format!("force_n:{g}"))),
                Probe::GroupDisplacement(g) => columns.extend(vector_columns(&format!("displacement_m:{g}"))),
                Probe::BondsIntact => columns.push("bonds_intact".into()),
                Probe::BondsBroken => columns.push("bonds_broken".into()),
                Probe::WallPosition(wall) => columns.extend(vector_columns(&format!("wall_position_m:{wall}"))),
                Probe::WallStress(wall, _) => columns.push(format!("wall_stress_pa:{wall}")),
                Probe::WallStrain(a, b) => columns.push(format!("wall_strain:{a}:{b}")),
                Probe::GroupStrain(g) => columns.extend(tensor_columns(&format!("strain:{g}"))),
                Probe::Stress(region) => columns.extend(tensor_columns(&format!("stress_pa:{}", region_label(region)))),
                Probe::Porosity(region) => columns.push(format!("porosity:{}", region_label(region))),
                Probe::Coordination(region) => columns.push(format!("coordination:{}", region_label(region))),
            }
        }
        Self { probes: probes.to_vec(), interval, next_time: 0.0, table: SeriesTable::new(columns) }
    }

    /// The time of the next row and every row so far, for a checkpoint.
    pub fn state(&self) -> (Real, Vec<Vec<Real>>) {
        (self.next_time, self.table.rows().map(<[Real]>::to_vec).collect())
    }

    /// A recorder that continues from a checkpoint's [`state`](Self::state).
    pub fn from_state(probes: &[Probe], interval: Real, next_time: Real, rows: &[Vec<Real>]) -> Result<Self, IoError> {
        let mut recorder = Self::new(probes, interval);
        recorder.next_time = next_time;
        for row in rows {
            recorder.table.push_row(row)?;
        }
        Ok(recorder)
    }

    /// True when the interval has passed since the last row.
    pub fn is_due(&self, world: &World) -> bool {
        world.has_reached(self.next_time)
    }

    /// Moves the time of the next row on as a row taken now would, without taking it: a rank of
    /// a distributed run keeps the clock of the recorder whose rows rank 0 takes.
    pub fn advance_clock(&mut self, world: &World) {
        self.next_time = world.time + self.interval;
    }

    /// Records a row if it is due (or `force`).
    pub fn sample(&mut self, world: &World, force: bool) -> Result<(), IoError> {
        if !force && !self.is_due(world) {
            return Ok(());
        }
        self.advance_clock(world);
        let mut row = vec![world.time, world.step as Real];
        let particle = |id: ParticleId| {
            world.particle(id).ok_or_else(|| IoError::Invalid {
                path: "series.csv".into(),
                reason: format!("a probe names particle {id}, which the scene does not have"),
            })
        };
        let vector = |row: &mut Vec<Real>, v: Vector| row.extend_from_slice(v.as_slice());
        for probe in &self.probes {
            match probe {
                Probe::KineticEnergy => row.push(world.kinetic_energy()),
                Probe::Contacts => row.push(world.contact_count() as Real),
                Probe::WallForce(name) => {
                    let force = world.walls.iter().find(|w| &w.name == name).map_or(Vector::zeros(), |w| w.force);
                    vector(&mut row, force);
                }
                Probe::ParticlePosition(id) => vector(&mut row, particle(*id)?.position),
                Probe::ParticleVelocity(id) => vector(&mut row, particle(*id)?.velocity),
                Probe::ParticleSpin(id) => vector(&mut row, particle(*id)?.spin),
                // A group not made yet reads zero.
                Probe::GroupForce(name) => {
                    vector(&mut row, world.group(name).map_or(Vector::zeros(), |g| world.group_force(g)))
                }
                Probe::GroupDisplacement(name) => {
                    vector(&mut row, world.group(name).map_or(Vector::zeros(), |g| world.group_displacement(g)))
                }
                Probe::BondsIntact => row.push(world.bonds.as_ref().map_or(0, |b| b.store.intact()) as Real),
                Probe::BondsBroken => row.push(world.bonds.as_ref().map_or(0, |b| b.broken.len()) as Real),
                // A wall taken out of the run reads zero, as a group not made yet does.
                Probe::WallPosition(name) => {
                    vector(&mut row, world.wall(name).map_or(Vector::zeros(), |w| w.shape.anchor()))
                }
                Probe::WallStress(name, area) => row.push(world.wall_stress(name, area).unwrap_or(0.0)),
                Probe::WallStrain(a, b) => row.push(world.wall_strain(a, b).unwrap_or(0.0)),
                // A group that spans no volume (or is not made yet) reads zero.
                Probe::GroupStrain(name) => {
                    let strain = world.group(name).and_then(|g| world.group_strain(g)).unwrap_or_default();
                    row.extend_from_slice(&voigt(&strain));
                }
                Probe::Stress(region) => {
                    row.extend_from_slice(&voigt(&world.love_weber_stress(region).unwrap_or_default()))
                }
                Probe::Porosity(region) => row.push(world.porosity(region).unwrap_or(0.0)),
                Probe::Coordination(region) => row.push(world.region_coordination(region)),
            }
        }
        self.table.push_row(&row)
    }
}
