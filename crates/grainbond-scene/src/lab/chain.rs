//! A vertical chain of bonded beads pulled at its top, as a scene: the smallest bonded sample
//! with a closed-form answer (docs/model.md section 5). Under gravity, the bottom bead held and
//! the top one the grip, every bond carries the weights below it less the tension the grip
//! pulls the chain with; the top bond carries most, so it breaks first, when the grip pulls its
//! own weight plus the bond's strength `C_n`: the peak force of every quasi-static pull.

use crate::BondPairs;
use crate::scene::{
    AssignStage, BondStage, LoadEnd, LoadMethod, LoadStage, Material, MotionSpec, OutputSettings, ParticleSource,
    ParticleSpec, Probe, Record, Scene, Selection, Stage, TimeStep,
};
use grainbond_bond::{BondMaterial, ThresholdSpec};
use grainbond_contact::ContactMaterial;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Damping;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The parameters of a pulled chain: Table 1's glass beads and bond.
///
/// ```
/// use grainbond_scene::ChainSpec;
///
/// let chain = ChainSpec { pull_velocity: 1e-4, ..ChainSpec::default() };
/// let scene = chain.scene();
/// assert!(scene.validate().is_ok());
/// assert!((chain.quasi_static_peak() - 0.4209).abs() < 1e-4);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChainSpec {
    /// Number of beads, two at least.
    pub beads: usize,
    /// Bead radius (m).
    pub radius: Real,
    /// Bead density (kg/m^3).
    pub density: Real,
    /// Bond strength `C` (N), between beads of the chain's diameter.
    pub strength: Real,
    /// The grip's speed up (m/s).
    pub pull_velocity: Real,
    /// How the Load stage moves the grip.
    pub method: LoadMethod,
    /// Cundall's local damping during the pull (0: none).
    pub pull_damping: Real,
    /// Time step (s).
    pub time_step: Real,
}

impl Default for ChainSpec {
    fn default() -> Self {
        Self {
            beads: 3,
            radius: 2e-3,
            density: 2600.0,
            strength: 0.42,
            pull_velocity: 1e-3,
            method: LoadMethod::Explicit,
            pull_damping: 0.0,
            time_step: 5.6e-6,
        }
    }
}

impl ChainSpec {
    /// The grip's weight (N) under 9.81 m/s^2.
    pub fn grip_weight(&self) -> Real {
        self.density * 4.0 / 3.0 * PI * self.radius.powi(3) * 9.81
    }

    /// The grip's peak pull of a quasi-static pull: `C_n + m g` (N).
    pub fn quasi_static_peak(&self) -> Real {
        self.strength + self.grip_weight()
    }

    /// The scene: bond the touching beads, hold the bottom one, drive the top one up until the
    /// chain has failed (the force's rise below a tenth of its peak's over 1 um of travel), or
    /// after 0.1 mm.
    pub fn scene(&self) -> Scene {
        let d = 2.0 * self.radius;
        let particles = (0..self.beads)
            .map(|k| ParticleSpec {
                position: Vector::new(0.0, 0.0, k as Real * d),
                radius: self.radius,
                material: "glass".into(),
                velocity: Vector::zeros(),
                spin: Vector::zeros(),
                motion: MotionSpec::Free,
            })
            .collect();
        let bond = BondMaterial {
            thresholds: ThresholdSpec::FromStrength { strength: self.strength, d_mean: d },
            ..BondMaterial::default()
        };
        let material = Material {
            density: self.density,
            contact: ContactMaterial::default(),
            bond: Some(bond),
            bond_strength_file: None,
        };
        let assign = |group: &str, id: usize, motion: MotionSpec| {
            Stage::Assign(AssignStage {
                group: group.into(),
                select: Selection::Ids(vec![ParticleId(id as u32)]),
                motion: Some(motion),
                exclude: vec![],
            })
        };
        let mut stages = vec![
            Stage::Bond(BondStage { material: "glass".into(), tolerance: 1e-9, pairs: BondPairs::Touching }),
            assign("lower", 0, MotionSpec::Fixed),
        ];
        if self.pull_damping > 0.0 {
            stages.push(Stage::Damping(Damping { local: self.pull_damping, viscous: 0.0 }));
        }
        stages.push(assign(
            "upper",
            self.beads.saturating_sub(1),
            MotionSpec::Driven(Vector::new(0.0, 0.0, self.pull_velocity)),
        ));
        stages.push(Stage::Load(LoadStage {
            group: "upper".into(),
            until: LoadEnd::Failure {
                drop_fraction: 0.1,
                confirm_displacement: 1e-6,
                confirm_time: 0.0,
                max_displacement: 1e-4,
                parting: None,
            },
            section_diameter: None,
            method: self.method,
        }));
        Scene {
            name: "a bonded chain".into(),
            description: format!("A vertical chain of {} bonded glass beads pulled up at its top.", self.beads),
            materials: BTreeMap::from([("glass".to_string(), material)]),
            particles: vec![ParticleSource::Explicit(particles)],
            walls: BTreeMap::new(),
            gravity: Vector::new(0.0, 0.0, -9.81),
            time_step: TimeStep::Fixed(self.time_step),
            allow_unstable_dt: false,
            dt_safety: 1.0,
            neighbor: Default::default(),
            domain: None,
            record: Record {
                interval: 0.0,
                probes: vec![
                    Probe::GroupForce("upper".into()),
                    Probe::GroupDisplacement("upper".into()),
                    Probe::BondsIntact,
                ],
            },
            stages,
            output: OutputSettings { final_checkpoint: false, plot: false, ..OutputSettings::default() },
            source: Default::default(),
        }
    }
}
