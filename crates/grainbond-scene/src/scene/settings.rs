//! The scene's materials, walls and run settings: the time step, the neighbour search, what is
//! recorded and which output files are written.

use crate::scene::{Region, WallArea};
use grainbond_bond::BondMaterial;
use grainbond_contact::ContactMaterial;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{ParticleId, Wall};
use serde::{Deserialize, Serialize};

/// A material: density and frictional contact properties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Density (kg/m^3).
    pub density: Real,
    /// Frictional contact properties (defaults: the paper's Table 1).
    #[serde(default)]
    pub contact: ContactMaterial,
    /// Solid-bond properties, for a `Bond` stage that names this material; the stiffness
    /// reading is the contact's.
    #[serde(default)]
    pub bond: Option<BondMaterial>,
    /// A file of measured bond strengths (N), one number per line (`#` starts a comment),
    /// relative to the scene file: the bonds draw their strength from these values
    /// (`StrengthDistribution::Samples`), replacing `bond.strength` when the scene is read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bond_strength_file: Option<String>,
}

/// A named wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Its shape.
    pub shape: Wall,
    /// Material name (its contact properties act at the wall).
    pub material: String,
    /// Prescribed translation velocity (m/s).
    #[serde(default = "Vector::zeros")]
    pub velocity: Vector,
}

/// The time step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TimeStep {
    /// This time step (s).
    Fixed(Real),
    /// This fraction of the critical time step.
    Auto(Real),
}

/// Neighbour search settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeighborSettings {
    /// Verlet skin (m); default a tenth of the largest diameter.
    #[serde(default)]
    pub skin: Option<Real>,
    /// Whether the particles are stored again along the Morton curve at a rebuild of the
    /// neighbour list when they lie scattered in memory (a sample of 4,096 or more whose
    /// neighbours are far apart in index); default true. Particle ids in selections and
    /// outputs stay those of the scene either way.
    #[serde(default = "default_reorder")]
    pub reorder: bool,
}

impl Default for NeighborSettings {
    fn default() -> Self {
        Self { skin: None, reorder: default_reorder() }
    }
}

fn default_reorder() -> bool {
    true
}

/// The time series to record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// Simulated time between two rows (s); 0 records every step.
    pub interval: Real,
    /// The columns.
    pub probes: Vec<Probe>,
}

impl Default for Record {
    fn default() -> Self {
        Self { interval: 1e-3, probes: vec![Probe::KineticEnergy] }
    }
}

/// A recorded quantity. Time and step are always recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Probe {
    /// Total kinetic energy, translation and rotation (J).
    KineticEnergy,
    /// Number of touching unbonded pairs (contacts with walls included).
    Contacts,
    /// Force a named wall receives from the particles (N; x, y, z columns).
    WallForce(String),
    /// Position of one particle, by scene id (m; x, y, z columns).
    ParticlePosition(ParticleId),
    /// Velocity of one particle, by scene id (m/s; x, y, z columns).
    ParticleVelocity(ParticleId),
    /// Angular velocity of one particle, by scene id (rad/s; x, y, z columns).
    ParticleSpin(ParticleId),
    /// Pulling force of a group: minus the interaction forces on it plus its weight, the
    /// force that keeps its prescribed motion (N; x, y, z columns).
    GroupForce(String),
    /// Mean displacement of a group since it was assigned (m; x, y, z columns).
    GroupDisplacement(String),
    /// Intact bonds.
    BondsIntact,
    /// Broken bonds.
    BondsBroken,
    /// Position of a named wall: its plane's point, its axis origin (m; x, y, z columns).
    WallPosition(String),
    /// Normal stress the particles exert on a plane wall over an area (Pa, compression positive).
    WallStress(String, WallArea),
    /// Axial strain between two plane walls: the relative shortening of their gap since the
    /// last `Compress` stage began (before any: since the run began), compression positive.
    WallStrain(String, String),
    /// Best-fit strain of a group's particles since the group was made: the symmetric part of
    /// the displacement gradient fitted to their displacements by least squares, compression
    /// positive (xx, yy, zz, yz, xz, xy columns).
    GroupStrain(String),
    /// Mean stress of the particles whose centre lies in a region (Love-Weber: the sum over
    /// their contacts and bonds of branch vector times force, over the region's volume; Pa,
    /// compression positive; xx, yy, zz, yz, xz, xy columns). A box or a ball.
    Stress(Region),
    /// Porosity of a region: one less the volume of the particles inside it over its volume.
    Porosity(Region),
    /// Coordination of a region: contacts and intact bonds between particles per particle whose
    /// centre lies in it (walls left out).
    Coordination(Region),
}

/// Output files beyond the series and the summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Simulated time between ParaView snapshots (s), in `(0, 1e9]`; `None` (the default)
    /// writes none. With snapshots on, the first is taken at the start and the last at the
    /// end of the run, whatever the interval. Each writes into `vtk/` the particles (point
    /// fields `id`, `radius_m`, `velocity_m_s`, `group`, `broken_bonds`; `group` is the
    /// number of the last group made that holds the particle, 0 for none, and `groups.csv`
    /// names each number), the intact bonds as lines (`normal_force_n`, `shear_force_n`, `g`,
    /// `damage`) and each wall still in the run as a surface where it is (`wall_<k>.pvd`, `k`
    /// its index among the walls in name order, `walls.csv` naming it).
    pub vtk_interval: Option<Real>,
    /// How the snapshots' `.vtu` files hold their arrays; default `Binary`.
    pub vtk_format: VtkFormat,
    /// Simulated time between checkpoints (s); `None` writes only the final one.
    pub checkpoint_interval: Option<Real>,
    /// Write a checkpoint at the end of the run.
    pub final_checkpoint: bool,
    /// Write the force-displacement plot of each load stage (`force.svg`, `force.png`).
    pub plot: bool,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            vtk_interval: None,
            vtk_format: VtkFormat::default(),
            checkpoint_interval: None,
            final_checkpoint: true,
            plot: true,
        }
    }
}

/// How a ParaView `.vtu` file holds its arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum VtkFormat {
    /// Raw little-endian bytes, base64-encoded in the file's appended data: every float
    /// exact, and smaller than `Ascii` (the hourglass's nine frames: 2.4 MB against 3.8 MB).
    /// The default.
    #[default]
    Binary,
    /// Text, every float in its shortest round-trip form: for diffing and reading by eye.
    Ascii,
}
