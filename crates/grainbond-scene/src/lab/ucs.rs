//! The unconfined compression test (UCS) of a bonded cylinder between two platens, as a scene
//! (docs/model.md section 6, "Compression tests"): beads poured into a mould on the floor and
//! settled, the upper platen put on the sample and a servo compacting it, the touching pairs
//! bonded, the mould taken away and the platen eased to a seating stress, then driven down at
//! a constant speed until the sample has failed.

use crate::BondPairs;
use crate::scene::{
    AssignStage, BondStage, CompressEnd, CompressStage, Diameters, Material, OutputSettings, ParticleSource,
    PlaceWallStage, Probe, RandomCylinderSpec, Record, Region, RemoveStage, RunStage, Scene, Selection, ServoSpec,
    ServoTarget, SettleStage, Stage, StressMeasure, TimeStep, WallArea, WallMotion, WallMotionStage, WallSpec,
};
use grainbond_bond::{BondMaterial, ThresholdSpec};
use grainbond_contact::{ContactMaterial, NormalDamping, StiffnessReading};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Cylinder, Plane, Side, Wall};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The parameters of a UCS test; the defaults are `data/scenes/ucs.ron`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UcsSpec {
    /// The sample's (and mould's) diameter (m).
    pub diameter: Real,
    /// The height the beads are inserted over before they fall (m): about three times the
    /// settled sample's, loose enough for random insertion.
    pub pour_height: Real,
    /// Number of beads.
    pub count: u32,
    /// Bead diameters.
    pub diameters: Diameters,
    /// Bead density (kg/m^3).
    pub density: Real,
    /// Seed of the pour.
    pub seed: u64,
    /// Bond strength `C` (N); the other bond constants are the defaults.
    pub strength: Real,
    /// The stress the sample is compacted at before it is bonded (Pa).
    pub compaction_stress: Real,
    /// The stress the platen eases to once the mould is gone (Pa).
    pub seating_stress: Real,
    /// The platen's speed down (m/s).
    pub platen_speed: Real,
    /// The largest strain of the compression.
    pub max_strain: Real,
}

impl Default for UcsSpec {
    fn default() -> Self {
        Self {
            diameter: 0.02,
            pour_height: 0.12,
            count: 1800,
            diameters: Diameters::Uniform(0.0016, 0.0024),
            density: 2600.0,
            seed: 1,
            strength: 0.42,
            compaction_stress: 20000.0,
            seating_stress: 1000.0,
            platen_speed: 0.01,
            max_strain: 0.02,
        }
    }
}

/// A servo holding `stress` on the platen over the sample's section.
fn servo(stress: Real, diameter: Real) -> Stage {
    Stage::WallMotion(WallMotionStage {
        wall: "platen".into(),
        motion: WallMotion::Servo(ServoSpec {
            target: ServoTarget::Stress { stress, area: WallArea::Disc(diameter) },
            max_speed: 0.05,
            gain: 0.5,
        }),
    })
}

impl UcsSpec {
    /// The scene.
    pub fn scene(&self) -> Scene {
        let (r, axis) = (0.5 * self.diameter, Vector::z());
        let wall = |shape: Wall| WallSpec { shape, material: "glass".into(), velocity: Vector::zeros() };
        let platen_start = self.pour_height + 0.01;
        let walls = BTreeMap::from([
            ("floor".to_string(), wall(Wall::Plane(Plane { point: Vector::zeros(), normal: axis }))),
            (
                "mould".to_string(),
                wall(Wall::Cylinder(Cylinder {
                    origin: Vector::zeros(),
                    axis,
                    radius: r,
                    extent: None,
                    side: Side::Inside,
                })),
            ),
            ("platen".to_string(), wall(Wall::Plane(Plane { point: platen_start * axis, normal: -axis }))),
        ]);
        // A box in the middle of the sample, clear of the platens and the sides.
        let middle = Region::Box {
            min: Vector::new(-0.25, -0.25, 0.5) * self.diameter,
            max: Vector::new(0.25, 0.25, 1.25) * self.diameter,
        };
        let section = WallArea::Disc(self.diameter);
        Scene {
            name: format!("UCS, bonded glass beads, D = {} mm", self.diameter * 1e3),
            description: format!(
                "Unconfined compression of a bonded cylinder (D = {} mm) between platens at {} m/s.",
                self.diameter * 1e3,
                self.platen_speed
            ),
            materials: BTreeMap::from([(
                "glass".to_string(),
                Material {
                    density: self.density,
                    contact: ContactMaterial {
                        stiffness: StiffnessReading::Scaled,
                        normal_damping: NormalDamping::Restitution(0.3),
                        ..ContactMaterial::default()
                    },
                    bond: Some(BondMaterial {
                        thresholds: ThresholdSpec::FromStrength {
                            strength: self.strength,
                            d_mean: self.diameters.mean(),
                        },
                        ..BondMaterial::default()
                    }),
                    bond_strength_file: None,
                },
            )]),
            particles: vec![ParticleSource::RandomCylinder(RandomCylinderSpec {
                base: Vector::zeros(),
                radius: r,
                height: self.pour_height,
                count: self.count,
                diameters: self.diameters.clone(),
                material: "glass".into(),
                seed: self.seed,
            })],
            walls,
            gravity: Vector::new(0.0, 0.0, -9.81),
            time_step: TimeStep::Auto(0.5),
            allow_unstable_dt: false,
            dt_safety: 1.0,
            neighbor: Default::default(),
            domain: None,
            record: Record {
                interval: 1e-4,
                probes: vec![
                    Probe::WallStress("platen".into(), section.clone()),
                    Probe::WallStrain("platen".into(), "floor".into()),
                    Probe::GroupStrain("sample".into()),
                    Probe::Stress(middle.clone()),
                    Probe::Porosity(middle.clone()),
                    Probe::Coordination(middle),
                    Probe::BondsIntact,
                    Probe::KineticEnergy,
                ],
            },
            stages: vec![
                Stage::Settle(SettleStage { kinetic_energy_per_particle: 1e-10, min_time: 0.1, max_time: 1.0 }),
                Stage::PlaceWall(PlaceWallStage { wall: "platen".into(), against: Selection::All, gap: 0.0 }),
                servo(self.compaction_stress, self.diameter),
                Stage::Run(RunStage { duration: 0.02 }),
                Stage::Bond(BondStage { material: "glass".into(), tolerance: 2e-5, pairs: BondPairs::Touching }),
                Stage::Remove(RemoveStage { walls: vec!["mould".into()] }),
                servo(self.seating_stress, self.diameter),
                Stage::Run(RunStage { duration: 0.01 }),
                Stage::Assign(AssignStage {
                    group: "sample".into(),
                    select: Selection::All,
                    motion: None,
                    exclude: vec![],
                }),
                Stage::WallMotion(WallMotionStage {
                    wall: "platen".into(),
                    motion: WallMotion::Velocity(-self.platen_speed * axis),
                }),
                Stage::Compress(CompressStage {
                    wall: "platen".into(),
                    opposite: "floor".into(),
                    stress: StressMeasure::Area(section),
                    confinement: vec![],
                    lateral: Some("sample".into()),
                    until: CompressEnd::Failure {
                        drop_fraction: 0.5,
                        confirm_strain: 0.002,
                        max_strain: self.max_strain,
                    },
                }),
            ],
            output: OutputSettings::default(),
            source: Default::default(),
        }
    }
}
