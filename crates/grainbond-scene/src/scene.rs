//! The scene file format.

use crate::SceneError;
use grainbond_bond::BondMaterial;
use grainbond_contact::ContactMaterial;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{ParticleId, Wall};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// A whole experiment: what is simulated, how, and what is recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short title, used in reports and plots.
    pub name: String,
    /// Free text: where the scene comes from, what it shows.
    #[serde(default)]
    pub description: String,
    /// Named materials; particles and walls refer to them by name (each name once).
    #[serde(deserialize_with = "unique_keys")]
    pub materials: BTreeMap<String, Material>,
    /// Where the particles come from, in order (ids follow this order).
    pub particles: Vec<ParticleSource>,
    /// Named walls (each name once).
    #[serde(default, deserialize_with = "unique_keys")]
    pub walls: BTreeMap<String, WallSpec>,
    /// Gravitational acceleration (m/s^2).
    #[serde(default = "default_gravity")]
    pub gravity: Vector,
    /// The time step.
    pub time_step: TimeStep,
    /// Run even with a time step above `dt_safety` times the critical estimate; the
    /// watchdog still stops a run that blows up.
    #[serde(default)]
    pub allow_unstable_dt: bool,
    /// The largest accepted time step as a fraction of the critical estimate.
    #[serde(default = "default_dt_safety")]
    pub dt_safety: Real,
    /// Neighbour search settings.
    #[serde(default)]
    pub neighbor: NeighborSettings,
    /// Where the experiment takes place: a free particle whose centre has left this region
    /// is lost to it and held where it left (checked at each neighbour-list rebuild, so at
    /// most half a skin beyond), e.g. a fragment falling off an hourglass whose walls are
    /// gone, which would otherwise fall on for ever and force a rebuild every few steps.
    /// `None`: no bound.
    #[serde(default)]
    pub domain: Option<Region>,
    /// What to record in `series.csv`.
    #[serde(default)]
    pub record: Record,
    /// The stages, run in order.
    pub stages: Vec<Stage>,
    /// Output files beyond `series.csv` and `summary.json`.
    #[serde(default)]
    pub output: OutputSettings,
    /// Where the scene was read from (the file, or the label given to [`Scene::from_ron`]),
    /// named by its errors; not written, and ignored by `==`.
    #[serde(skip)]
    pub(crate) source: Source,
}

/// Where a scene was read from, for its error messages. It is not part of the scene: a
/// checkpoint does not carry it, and two scenes that differ only in it are equal.
#[derive(Clone, Debug, Default)]
pub(crate) struct Source(String);

impl PartialEq for Source {
    /// Always true: the source says where a scene came from, not what it is.
    fn eq(&self, _: &Source) -> bool {
        true
    }
}

/// Reads a map refusing a name given twice (a map would otherwise keep the last silently).
fn unique_keys<'de, D, V>(deserializer: D) -> Result<BTreeMap<String, V>, D::Error>
where
    D: serde::Deserializer<'de>,
    V: Deserialize<'de>,
{
    /// Builds the map entry by entry.
    struct Unique<V>(std::marker::PhantomData<V>);

    impl<'de, V: Deserialize<'de>> serde::de::Visitor<'de> for Unique<V> {
        type Value = BTreeMap<String, V>;

        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a map of names to entries")
        }

        fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some((name, value)) = map.next_entry::<String, V>()? {
                if out.contains_key(&name) {
                    return Err(serde::de::Error::custom(format!("the name `{name}` is given twice")));
                }
                out.insert(name, value);
            }
            Ok(out)
        }
    }

    deserializer.deserialize_map(Unique(std::marker::PhantomData))
}

/// Output files beyond the series and the summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Simulated time between ParaView snapshots (s); `None` writes none.
    pub vtk_interval: Option<Real>,
    /// Simulated time between checkpoints (s); `None` writes only the final one.
    pub checkpoint_interval: Option<Real>,
    /// Write a checkpoint at the end of the run.
    pub final_checkpoint: bool,
    /// Write the force-displacement plot of each load stage (`force.svg`, `force.png`).
    pub plot: bool,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self { vtk_interval: None, checkpoint_interval: None, final_checkpoint: true, plot: true }
    }
}

fn default_gravity() -> Vector {
    Vector::new(0.0, 0.0, -9.81)
}

fn default_dt_safety() -> Real {
    1.0
}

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

/// One source of particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ParticleSource {
    /// Particles listed one by one.
    Explicit(Vec<ParticleSpec>),
    /// A simple-cubic lattice.
    Lattice(LatticeSpec),
    /// Random non-overlapping spheres in a box.
    RandomBox(RandomBoxSpec),
    /// Random non-overlapping spheres in an upright cylinder (axis along z).
    RandomCylinder(RandomCylinderSpec),
    /// Random non-overlapping spheres in an upright solid of revolution (axis along z) with a
    /// piecewise-linear radius profile: cones, hourglasses, funnels.
    RandomAxisymmetric(RandomAxisymmetricSpec),
}

impl ParticleSource {
    /// How many particles the source gives; `None` for a lattice whose count overflows `u64`.
    pub fn count(&self) -> Option<u64> {
        match self {
            ParticleSource::Explicit(list) => u64::try_from(list.len()).ok(),
            ParticleSource::Lattice(l) => {
                let (nx, ny, nz) = l.counts;
                u64::from(nx).checked_mul(u64::from(ny)).and_then(|n| n.checked_mul(u64::from(nz)))
            }
            ParticleSource::RandomBox(b) => Some(u64::from(b.count)),
            ParticleSource::RandomCylinder(c) => Some(u64::from(c.count)),
            ParticleSource::RandomAxisymmetric(a) => Some(u64::from(a.count)),
        }
    }
}

/// One particle given explicitly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Material name.
    pub material: String,
    /// Initial velocity (m/s).
    #[serde(default = "Vector::zeros")]
    pub velocity: Vector,
    /// Initial angular velocity (rad/s).
    #[serde(default = "Vector::zeros")]
    pub spin: Vector,
    /// Free, fixed or driven.
    #[serde(default)]
    pub motion: MotionSpec,
}

/// A simple-cubic lattice of equal spheres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    /// Centre of the first sphere (m).
    pub origin: Vector,
    /// Centre-to-centre spacing (m).
    pub spacing: Real,
    /// Number of spheres along x, y and z.
    pub counts: (u32, u32, u32),
    /// Radius (m).
    pub radius: Real,
    /// Material name.
    pub material: String,
}

/// Sphere diameters of a generated packing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Diameters {
    /// All the same (m).
    Constant(Real),
    /// Uniform in `[min, max]` (m).
    Uniform(Real, Real),
}

impl Diameters {
    /// The largest diameter.
    pub fn max(&self) -> Real {
        match *self {
            Diameters::Constant(d) => d,
            Diameters::Uniform(_, max) => max,
        }
    }

    /// The mean diameter.
    pub fn mean(&self) -> Real {
        match *self {
            Diameters::Constant(d) => d,
            Diameters::Uniform(min, max) => 0.5 * (min + max),
        }
    }
}

/// Random non-overlapping spheres in an axis-aligned box (sequential random insertion).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomBoxSpec {
    /// Lower corner of the region the spheres lie in entirely (m).
    pub min: Vector,
    /// Upper corner (m).
    pub max: Vector,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed: the same seed gives the same packing.
    #[serde(default)]
    pub seed: u64,
}

/// Random non-overlapping spheres in an upright cylinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomCylinderSpec {
    /// Centre of the cylinder's base (m).
    pub base: Vector,
    /// Radius of the region the spheres lie in entirely (m).
    pub radius: Real,
    /// Height (m).
    pub height: Real,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed.
    #[serde(default)]
    pub seed: u64,
}

/// Random non-overlapping spheres inside an upright solid of revolution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomAxisymmetricSpec {
    /// The point of the axis where heights start (m).
    pub base: Vector,
    /// The radius profile: `(height above base, radius)` points (m), heights increasing; the
    /// radius is linear in between.
    pub profile: Vec<(Real, Real)>,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed.
    #[serde(default)]
    pub seed: u64,
}

impl RandomAxisymmetricSpec {
    /// The smallest radius of the profile over heights `[lo, hi]`, or `None` outside it (or
    /// for a profile of fewer than two points).
    pub fn min_radius(&self, lo: Real, hi: Real) -> Option<Real> {
        let (first, last) = (self.profile.first()?.0, self.profile.last()?.0);
        if self.profile.len() < 2 || lo < first || hi > last {
            return None;
        }
        let at = |z: Real| {
            let k = self.profile.partition_point(|&(h, _)| h <= z).clamp(1, self.profile.len() - 1);
            let ((z0, r0), (z1, r1)) = (self.profile[k - 1], self.profile[k]);
            if z1 > z0 { r0 + (r1 - r0) * (z - z0) / (z1 - z0) } else { r0.min(r1) }
        };
        let inner = self.profile.iter().filter(|(h, _)| *h > lo && *h < hi).map(|(_, r)| *r);
        Some(inner.fold(at(lo).min(at(hi)), Real::min))
    }
}

/// How a particle moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum MotionSpec {
    /// Under forces and gravity.
    #[default]
    Free,
    /// Held at rest.
    Fixed,
    /// At this velocity (m/s), without spin.
    Driven(Vector),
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
}

/// A stage of the run. Stages run in order; each ends on its own condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Stage {
    /// Run for a fixed simulated time.
    Run(RunStage),
    /// Let the particles settle (frictional only) until their kinetic energy is negligible.
    Settle(SettleStage),
    /// Activate cohesion: bond every pair whose overlap exceeds `-tolerance` (docs/model.md 4).
    Bond(BondStage),
    /// Put particles into a named group and optionally set how the group moves.
    Assign(AssignStage),
    /// Take walls out of the run.
    Remove(RemoveStage),
    /// Pull (or push) a driven group and measure its force until the end condition.
    Load(LoadStage),
}

/// Run for a fixed simulated time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunStage {
    /// Simulated time (s).
    pub duration: Real,
}

/// Settle until the mean kinetic energy of the free particles falls below a threshold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettleStage {
    /// The stage ends once the kinetic energy per free particle is below this (J).
    pub kinetic_energy_per_particle: Real,
    /// It runs at least this long (s), so a pour in free fall is not taken as settled.
    #[serde(default)]
    pub min_time: Real,
    /// It ends at this duration (s) in any case, with a warning in the summary.
    pub max_time: Real,
}

/// Activate cohesion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondStage {
    /// The material whose `bond` properties the new bonds take.
    pub material: String,
    /// Pairs with overlap above `-tolerance` (m) are bonded.
    #[serde(default)]
    pub tolerance: Real,
}

/// Which particles a selection takes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Selection {
    /// Every particle.
    All,
    /// Particles by scene id.
    Ids(Vec<ParticleId>),
    /// Particles whose overlap with a named wall exceeds `-tolerance` (m).
    TouchingWall {
        /// The wall's name.
        wall: String,
        /// Gap still counted as touching (m).
        #[serde(default)]
        tolerance: Real,
    },
    /// Particles whose centre lies in a region.
    Region(Region),
    /// The members of a group made by an earlier stage.
    Group(String),
    /// Particles every one of these selections takes.
    AllOf(Vec<Selection>),
}

/// A region of space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Region {
    /// An axis-aligned box.
    Box {
        /// Lower corner (m).
        min: Vector,
        /// Upper corner (m).
        max: Vector,
    },
    /// The half-space on the side `normal` points to.
    HalfSpace {
        /// A point on the bounding plane (m).
        point: Vector,
        /// Unit normal pointing into the region.
        normal: Vector,
    },
    /// A ball.
    Ball {
        /// Centre (m).
        center: Vector,
        /// Radius (m).
        radius: Real,
    },
}

impl Region {
    /// True if `x` lies in the region (its boundary included).
    pub fn contains(&self, x: &Vector) -> bool {
        match self {
            Region::Box { min, max } => (0..3).all(|c| x[c] >= min[c] && x[c] <= max[c]),
            Region::HalfSpace { point, normal } => (x - point).dot(normal) >= 0.0,
            Region::Ball { center, radius } => (x - center).norm() <= *radius,
        }
    }
}

/// Make a named group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssignStage {
    /// The group's name (a new group, or one to replace).
    pub group: String,
    /// Which particles.
    pub select: Selection,
    /// How the group moves from now on; `None` leaves each particle as it was.
    #[serde(default)]
    pub motion: Option<MotionSpec>,
    /// Particles already in one of these groups are left out (e.g. grips that must not overlap).
    #[serde(default)]
    pub exclude: Vec<String>,
}

/// Take walls out of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemoveStage {
    /// The walls' names.
    pub walls: Vec<String>,
}

/// When a load stage ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum LoadEnd {
    /// After the driven group moved this far (m).
    Displacement(Real),
    /// After this simulated time (s).
    Time(Real),
    /// Once the sample has failed: the force's rise above its value at the first step (the
    /// load the grip carries at rest, e.g. the weight hanging on it) stayed below
    /// `drop_fraction` of the peak's rise over `confirm_displacement` of further travel and
    /// `confirm_time` of simulated time; or at `max_displacement` in any case.
    Failure {
        /// Fraction of the peak's rise below which the sample counts as failed.
        drop_fraction: Real,
        /// Travel over which the force must stay below it (m).
        confirm_displacement: Real,
        /// Time over which it must stay below it too (s): fast pulls leave the parted pieces
        /// ringing for longer than the pull takes to cover `confirm_displacement`.
        #[serde(default)]
        confirm_time: Real,
        /// Travel at which the stage ends in any case (m).
        max_displacement: Real,
    },
}

/// Drive a group and measure its pulling force (docs/model.md section 6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadStage {
    /// The driven group whose force is measured.
    pub group: String,
    /// When the stage ends.
    pub until: LoadEnd,
    /// Diameter of the failure section (m), for `sigma_M = F_M / (pi/4 D^2)`.
    #[serde(default)]
    pub section_diameter: Option<Real>,
}

impl Scene {
    /// Reads a scene from RON text; `file` names it in errors (it becomes its
    /// [`source`](Self::source)), and data files it names are read relative to the current
    /// directory.
    pub fn from_ron(text: &str, file: &str) -> Result<Scene, SceneError> {
        Self::from_ron_in(text, file, Path::new("."))
    }

    /// Reads a scene from RON text whose data files lie relative to `base`; `file` names it in
    /// errors.
    pub fn from_ron_in(text: &str, file: &str, base: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = ron::from_str(text).map_err(|e| parse_error(text, file, &e))?;
        scene.set_source(file);
        scene.validate()?;
        scene.load_strength_files(base)?;
        Ok(scene)
    }

    /// Reads and checks a scene file; its path becomes the scene's [`source`](Self::source).
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Read { file: file.clone(), reason: e.to_string() })?;
        Self::from_ron_in(&text, &file, path.parent().unwrap_or(Path::new(".")))
    }

    /// Where the scene was read from, as its errors name it: the file of
    /// [`from_file`](Self::from_file), the label given to [`from_ron`](Self::from_ron), the
    /// one [`set_source`](Self::set_source) gave; empty for a scene built in code or read
    /// back from a checkpoint (its errors then name the scene by its `name`).
    pub fn source(&self) -> &str {
        &self.source.0
    }

    /// Sets what the scene's errors name it by (e.g. the checkpoint a resumed scene came from).
    pub fn set_source(&mut self, source: impl Into<String>) {
        self.source = Source(source.into());
    }

    /// How errors name the scene: its source, or its name where it has none.
    pub(crate) fn origin(&self) -> String {
        match self.source() {
            "" => format!("scene `{}`", self.name),
            source => source.to_string(),
        }
    }

    /// The error refusing `field` of this scene for `reason`.
    pub(crate) fn invalid(&self, field: impl Into<String>, reason: impl Into<String>) -> SceneError {
        SceneError::Invalid { file: self.origin(), field: field.into(), reason: reason.into() }
    }

    /// Replaces the strength of every bond material that names a `bond_strength_file` by
    /// the values of that file.
    fn load_strength_files(&mut self, base: &Path) -> Result<(), SceneError> {
        let origin = self.origin();
        for (name, material) in &mut self.materials {
            let (Some(path), Some(bond)) = (&material.bond_strength_file, &mut material.bond) else {
                continue;
            };
            let path = base.join(path);
            let field = format!("materials.{name}.bond_strength_file");
            let invalid = |reason: String| SceneError::Invalid { file: origin.clone(), field: field.clone(), reason };
            let text = std::fs::read_to_string(&path).map_err(|e| invalid(format!("{}: {e}", path.display())))?;
            let mut values = Vec::new();
            for (k, line) in text.lines().enumerate() {
                let line = line.split('#').next().unwrap_or("").trim();
                if line.is_empty() {
                    continue;
                }
                let value: Real = line
                    .parse()
                    .map_err(|_| invalid(format!("{}:{}: `{line}` is not a number", path.display(), k + 1)))?;
                if !(value > 0.0 && value.is_finite()) {
                    return Err(invalid(format!(
                        "{}:{}: a strength must be positive and finite (got {value:?})",
                        path.display(),
                        k + 1
                    )));
                }
                values.push(value);
            }
            if values.is_empty() {
                return Err(invalid(format!("{}: no strength values", path.display())));
            }
            bond.strength = grainbond_bond::StrengthDistribution::Samples { values };
        }
        Ok(())
    }

    /// The material names in index order (particles refer to materials by this index).
    pub fn material_names(&self) -> Vec<&str> {
        self.materials.keys().map(String::as_str).collect()
    }
}

/// The longest excerpt of the text a parse error quotes, in characters either side of the
/// error's column.
const EXCERPT_REACH: usize = 30;

/// A parse error of `text` read as `file`, quoting the text at the error's position: ron's
/// messages (e.g. "Integer is out of bounds") name no field.
pub(crate) fn parse_error(text: &str, file: &str, error: &ron::error::SpannedError) -> SceneError {
    let (line, column) = (error.span.start.line, error.span.start.col);
    let reason = match excerpt(text, line, column) {
        Some(quote) => format!("{} (at `{quote}`)", error.code),
        None if blank_from(text, line, column) => format!("{} (at the end of the text)", error.code),
        None => error.code.to_string(),
    };
    SceneError::Parse { file: file.to_string(), line, column, reason }
}

/// Whether nothing but white space follows `line`:`column` (1-based) in `text`.
fn blank_from(text: &str, line: usize, column: usize) -> bool {
    let mut rows = text.lines().skip(line.saturating_sub(1));
    let here = rows.next().is_none_or(|row| row.chars().skip(column.saturating_sub(1)).all(char::is_whitespace));
    here && rows.all(|row| row.trim().is_empty())
}

/// The text of `line` around `column` (both 1-based, the column in characters), trimmed, at
/// most [`EXCERPT_REACH`] characters either side (`...` where cut); `None` where the line is
/// blank or past the end of the text.
fn excerpt(text: &str, line: usize, column: usize) -> Option<String> {
    let row: Vec<char> = text.lines().nth(line.checked_sub(1)?)?.chars().collect();
    let at = column.saturating_sub(1).min(row.len());
    let (from, to) = (at.saturating_sub(EXCERPT_REACH), (at + EXCERPT_REACH).min(row.len()));
    let piece: String = row[from..to].iter().collect();
    let piece = piece.trim().trim_end_matches(',').trim_end();
    if piece.is_empty() {
        return None;
    }
    let (open, close) = (if from > 0 { "..." } else { "" }, if to < row.len() { "..." } else { "" });
    Some(format!("{open}{piece}{close}"))
}
