//! The hourglass traction test of the seed paper (docs/model.md section 6), as a scene.
//!
//! Two truncated cones joined at their narrow ends (the neck) are filled by pouring beads
//! under gravity with frictional contacts only; once settled, cohesion is activated, the
//! beads touching the lower cone are held, those touching the upper cone are pulled upward,
//! the walls are removed, and the pulling force is recorded until the sample has failed.

use crate::BondPairs;
use crate::scene::{
    AssignStage, BondStage, Diameters, LoadEnd, LoadMethod, LoadStage, Material, MotionSpec, OutputSettings,
    ParticleSource, Parting, Probe, RandomAxisymmetricSpec, Record, Region, RemoveStage, RunStage, Scene, Selection,
    SettleStage, Stage, TimeStep, WallSpec,
};
use grainbond_bond::BondMaterial;
use grainbond_contact::{ContactMaterial, NormalDamping, StiffnessReading};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Cone, Cylinder, InvalidParameter, Plane, Side, Wall};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// When the pull of an hourglass test ends, at most after `max_displacement` (m): once the
/// force's rise above its value at rest has stayed below a quarter of the peak's over 10 um of
/// travel and 3 ms (fast pulls leave the parted pieces ringing for milliseconds, longer than
/// 10 um takes above 3 mm/s). After the neck has parted the grip still drags grains past the
/// fixed ones at the neck wall and through bonded chains that swing open: the force settles a
/// little above the load at rest (about a tenth of the peak's rise), so a tenth would confirm
/// the failure only by chance, after 40 to 150 um of travel (docs/decisions.md).
/// With `parting`, the failed sample is then pulled apart (the paper's "until separation of the
/// two cones"), and the residual is the weight the bonds hang on the upper grip.
pub fn failure_end(max_displacement: Real, parting: Option<Parting>) -> LoadEnd {
    LoadEnd::Failure { drop_fraction: 0.25, confirm_displacement: 1e-5, confirm_time: 3e-3, max_displacement, parting }
}

/// The parting of the hourglass's failed sample: the upper grip accelerates at one g to 0.1 m/s,
/// so that the parting adds at most the weight the bonds hang to their load. Measured on pour
/// seeds 1-3 (docs/model.md section 6): the last bond across the crack breaks 0.5 to 2.3 mm
/// after the failure, and the weight it leaves hanging is that of pulls at 1e-3 m/s
/// throughout within 0.016 N, 0.4 % of `F_M`. The parting stops after 5 mm in any case, twice
/// the longest measured.
pub const HOURGLASS_PARTING: Parting = Parting { speed: 0.1, acceleration: 9.81, max_travel: 5e-3 };

/// The travel at which an hourglass pull stops if the sample has not failed by then (m): the
/// failures are confirmed after 19 to 330 um at every rate (docs/decisions.md).
const MAX_TRAVEL: Real = 1e-3;

/// The parameters of an hourglass traction test. Defaults: the paper's Table 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HourglassSpec {
    /// Neck diameter `D` (m), also the failure section of `sigma_M`.
    pub neck_diameter: Real,
    /// Diameter at both ends `D_b` (m).
    pub base_diameter: Real,
    /// Height of each cone (m); the device is twice as tall.
    pub cone_height: Real,
    /// Bead diameters.
    pub diameters: Diameters,
    /// Bead density (kg/m^3).
    pub density: Real,
    /// Solid fraction the pour is sized for: the bead count fills the device to it.
    pub solid_fraction: Real,
    /// Seed of the pour.
    pub seed: u64,
    /// Contact properties (Table 1, with a restitution for the pour to settle).
    pub contact: ContactMaterial,
    /// Bond properties (Table 1, `C = 0.42 N`).
    pub bond: BondMaterial,
    /// Upward pull velocity of the upper grip (m/s).
    pub pull_velocity: Real,
    /// How the failed sample is pulled apart; none ends the pull at the failure, the residual
    /// the mean force after it.
    pub parting: Option<Parting>,
    /// Time step (s).
    pub time_step: Real,
    /// A bead within this gap of a cone wall counts as touching it (m).
    pub grip_tolerance: Real,
    /// Beads whose centres lie within this distance of the neck plane belong to neither grip
    /// (m). Zero is the paper's grips, which meet at the neck wall; one mean diameter keeps
    /// every fixed bead out of reach of every driven one.
    pub grip_clearance: Real,
}

impl Default for HourglassSpec {
    fn default() -> Self {
        Self {
            neck_diameter: 0.030,
            base_diameter: 0.040,
            cone_height: 0.0405,
            diameters: Diameters::Uniform(0.0032, 0.0048),
            density: 2600.0,
            solid_fraction: 0.6,
            seed: 1,
            contact: ContactMaterial {
                stiffness: StiffnessReading::Scaled,
                normal_damping: NormalDamping::Restitution(0.3),
                ..ContactMaterial::default()
            },
            bond: BondMaterial::default(),
            pull_velocity: 1e-3,
            parting: Some(HOURGLASS_PARTING),
            time_step: 5.6e-6,
            grip_tolerance: 2e-4,
            grip_clearance: 0.0,
        }
    }
}

/// Solid fraction of the random insertion before the pour settles: loose enough for random
/// insertion to place every bead, dense enough that the fall is short.
const INSERTION_FRACTION: Real = 0.2;

/// Simulated time between the ParaView snapshots of the hourglass (s): about ten frames over
/// its 0.28 s.
const VTK_INTERVAL: Real = 0.04;

/// The group of the beads kept out of the grips by `grip_clearance`.
const NECK_GROUP: &str = "neck";

/// `x` (positive) rounded down to three significant digits: the float a scene file writes as
/// `3.55e-10` rather than `3.5556113370180145e-10`. The digits are a whole number and the
/// power of ten is exact (up to 1e22), so the one division or product rounds once, to the
/// float nearest the decimal. Rounded down, a threshold of the settling energy never ends a
/// pour earlier than the unrounded one would; for the default beads it ends at the same step
/// (3.5556e-10 J unrounded, 3.542e-10 J at the step the pour ends).
fn three_digits_down(x: Real) -> Real {
    let shift = 2 - x.log10().floor() as i32;
    let scale = 10.0_f64.powi(shift.abs());
    if shift >= 0 { (x * scale).floor() / scale } else { (x / scale).floor() * scale }
}

impl HourglassSpec {
    /// Volume of the two truncated cones (m^3).
    pub fn device_volume(&self) -> Real {
        let (r, rb) = (0.5 * self.neck_diameter, 0.5 * self.base_diameter);
        2.0 * PI * self.cone_height / 3.0 * (rb * rb + rb * r + r * r)
    }

    /// Mean bead volume (m^3): `pi/6 <d^3>`.
    pub fn mean_bead_volume(&self) -> Real {
        PI / 6.0 * self.diameters.mean_cube()
    }

    /// Number of beads that fill the device at `solid_fraction`.
    pub fn bead_count(&self) -> u32 {
        (self.solid_fraction * self.device_volume() / self.mean_bead_volume()).round() as u32
    }

    /// Checks the parameters a scene cannot check once built: the device's proportions and
    /// the grip clearance, which must leave beads to grip in both cones.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let positive = [
            ("neck_diameter", self.neck_diameter),
            ("base_diameter", self.base_diameter),
            ("cone_height", self.cone_height),
            ("density", self.density),
            ("solid_fraction", self.solid_fraction),
            ("pull_velocity", self.pull_velocity),
            ("time_step", self.time_step),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(InvalidParameter::new(name, value, "positive and finite").within("hourglass"));
            }
        }
        for (name, value) in [("grip_tolerance", self.grip_tolerance), ("grip_clearance", self.grip_clearance)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(InvalidParameter::new(name, value, "zero or positive").within("hourglass"));
            }
        }
        if self.grip_clearance >= self.cone_height {
            let accepted = format!("below the cone height, {} m, to leave beads to grip", self.cone_height);
            return Err(InvalidParameter::new("grip_clearance", self.grip_clearance, accepted).within("hourglass"));
        }
        Ok(())
    }

    /// The scene.
    pub fn scene(&self) -> Scene {
        let (r, rb, h) = (0.5 * self.neck_diameter, 0.5 * self.base_diameter, self.cone_height);
        let count = self.bead_count();
        // A funnel above the device holds what random insertion cannot fit inside it.
        let funnel_volume = count as Real * self.mean_bead_volume() / INSERTION_FRACTION - self.device_volume();
        let funnel_height = (funnel_volume / (PI * rb * rb)).max(self.diameters.max());
        let axis = Vector::z();
        let wall = |shape: Wall| WallSpec { shape, material: "glass".into(), velocity: Vector::zeros() };
        let walls = BTreeMap::from([
            ("floor".to_string(), wall(Wall::Plane(Plane { point: Vector::zeros(), normal: axis }))),
            (
                "lower cone".to_string(),
                wall(Wall::Cone(Cone {
                    origin: Vector::zeros(),
                    axis,
                    s0: 0.0,
                    r0: rb,
                    s1: h,
                    r1: r,
                    side: Side::Inside,
                })),
            ),
            (
                "upper cone".to_string(),
                wall(Wall::Cone(Cone {
                    origin: Vector::zeros(),
                    axis,
                    s0: h,
                    r0: r,
                    s1: 2.0 * h,
                    r1: rb,
                    side: Side::Inside,
                })),
            ),
            (
                "funnel".to_string(),
                wall(Wall::Cylinder(Cylinder {
                    origin: Vector::zeros(),
                    axis,
                    radius: rb,
                    extent: Some((2.0 * h, 2.0 * h + funnel_height)),
                    side: Side::Inside,
                })),
            ),
        ]);
        let d_mean = self.diameters.mean();
        let bead_mass = self.density * self.mean_bead_volume();
        // Grips kept clear of the neck: the beads near the neck plane are set aside first.
        let (neck_stage, grip_exclude) = if self.grip_clearance > 0.0 {
            let (c, wide) = (self.grip_clearance, rb + self.diameters.max());
            let stage = Stage::Assign(AssignStage {
                group: NECK_GROUP.into(),
                select: Selection::Region(Region::Box {
                    min: Vector::new(-wide, -wide, h - c),
                    max: Vector::new(wide, wide, h + c),
                }),
                motion: None,
                exclude: vec![],
            });
            (Some(stage), vec![NECK_GROUP.to_string()])
        } else {
            (None, vec![])
        };
        let mut stages = vec![
            Stage::Settle(SettleStage {
                // A ten-thousandth of a bead's weight times its diameter, to three digits.
                kinetic_energy_per_particle: three_digits_down(1e-4 * bead_mass * 9.81 * d_mean),
                min_time: 0.1,
                max_time: 1.5,
            }),
            Stage::Bond(BondStage { material: "glass".into(), tolerance: 0.0, pairs: BondPairs::Touching }),
        ];
        stages.extend(neck_stage);
        stages.extend([
            Stage::Assign(AssignStage {
                group: "lower".into(),
                select: Selection::TouchingWall { wall: "lower cone".into(), tolerance: self.grip_tolerance },
                motion: Some(MotionSpec::Fixed),
                exclude: grip_exclude.clone(),
            }),
            Stage::Assign(AssignStage {
                group: "upper".into(),
                select: Selection::TouchingWall { wall: "upper cone".into(), tolerance: self.grip_tolerance },
                motion: Some(MotionSpec::Fixed),
                exclude: [&["lower".to_string()][..], &grip_exclude[..]].concat(),
            }),
            // Without the walls the beads hang on their bonds: let that settle, grips held.
            Stage::Remove(RemoveStage { walls: walls.keys().cloned().collect() }),
            Stage::Run(RunStage { duration: 0.01 }),
            Stage::Assign(AssignStage {
                group: "upper".into(),
                select: Selection::Group("upper".into()),
                motion: Some(MotionSpec::Driven(self.pull_velocity * axis)),
                exclude: vec![],
            }),
            Stage::Load(LoadStage {
                group: "upper".into(),
                until: failure_end(MAX_TRAVEL, self.parting),
                section_diameter: Some(self.neck_diameter),
                method: LoadMethod::Explicit,
            }),
        ]);
        Scene {
            name: format!("hourglass traction, D = {} mm, v = {} m/s", self.neck_diameter * 1e3, self.pull_velocity),
            description: "The seed paper's hourglass traction test (docs/model.md section 6, Table 1): pour, settle, \
                          bond, grip, remove the walls, pull until the sample has failed, then apart."
                .into(),
            materials: BTreeMap::from([(
                "glass".to_string(),
                Material {
                    density: self.density,
                    contact: self.contact.clone(),
                    bond: Some(self.bond.clone()),
                    bond_strength_file: None,
                },
            )]),
            particles: vec![ParticleSource::RandomAxisymmetric(RandomAxisymmetricSpec {
                base: Vector::zeros(),
                profile: vec![(0.0, rb), (h, r), (2.0 * h, rb), (2.0 * h + funnel_height, rb)],
                count,
                diameters: self.diameters.clone(),
                material: "glass".into(),
                seed: self.seed,
            })],
            walls,
            // The device and its funnel with a margin of two and a half of the largest beads,
            // rounded to the micrometre (12 mm, not 0.011999999999999999, for the default
            // beads): grains that fall off the sample once the walls are gone leave it.
            domain: Some({
                let margin = (2.5e6 * self.diameters.max()).round() / 1e6;
                let (side, top) = (rb + margin, 2.0 * h + funnel_height + margin);
                Region::Box { min: Vector::new(-side, -side, -margin), max: Vector::new(side, side, top) }
            }),
            gravity: Vector::new(0.0, 0.0, -9.81),
            time_step: TimeStep::Fixed(self.time_step),
            allow_unstable_dt: false,
            // Table 1's step is 0.70 of the bonded sample's exact stability limit, which the
            // guard consults where the cheap (Gershgorin) bound refuses it (docs/model.md 5).
            dt_safety: 1.0,
            neighbor: Default::default(),
            record: Record {
                interval: 1e-4,
                probes: vec![
                    Probe::GroupForce("upper".into()),
                    Probe::GroupDisplacement("upper".into()),
                    Probe::BondsIntact,
                    Probe::KineticEnergy,
                ],
            },
            stages,
            // ParaView frames every 0.04 s: the pour (from 0 to 0.24 s), the bonded sample
            // hanging without its walls (0.28 s) and the parted sample at the end (about 0.284 s).
            output: OutputSettings { vtk_interval: Some(VTK_INTERVAL), ..OutputSettings::default() },
            source: Default::default(),
        }
    }
}
