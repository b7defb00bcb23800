//! The scene file format: the [`Scene`] and every type its fields take, one submodule each
//! part of the file: the particle sources ([`ParticleSource`]), the materials, walls and run
//! settings, the stages, and the reading of the RON text.

mod diameters;
mod read;
mod settings;
mod sources;
mod stages;
mod walls;

pub use diameters::Diameters;
pub(crate) use diameters::{DiameterDraw, normal, standard_scores};
pub(crate) use read::parse_error;
pub use settings::{Material, NeighborSettings, OutputSettings, Probe, Record, TimeStep, VtkFormat, WallSpec};
pub use sources::{
    LatticeSpec, MotionSpec, ParticleSource, ParticleSpec, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec,
};
pub use stages::{
    AssignStage, BondStage, HoldStage, LoadEnd, LoadMethod, LoadStage, MAX_INERTIAL_NUMBER, MassScalingSpec, Parting,
    QuasiStaticSpec, Region, RemoveStage, RunStage, Selection, SettleStage, Stage,
};
pub use walls::{
    CompressEnd, CompressStage, PlaceWallStage, ServoSpec, ServoTarget, StressMeasure, WallArea, WallMotion,
    WallMotionStage,
};

use crate::SceneError;
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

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
    /// Where the particles come from, in order: imported particles keep the ids their files
    /// give, the others take the ids after the largest id so far ([`Scene::particle_ids`]).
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

fn default_gravity() -> Vector {
    Vector::new(0.0, 0.0, -9.81)
}

fn default_dt_safety() -> Real {
    1.0
}

impl Scene {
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

    /// The material names in index order (particles refer to materials by this index).
    pub fn material_names(&self) -> Vec<&str> {
        self.materials.keys().map(String::as_str).collect()
    }

    /// The speed (m/s) at which the group `group` is driven when stage `k` begins, as the
    /// `Assign` stages before it set it; `None` if none drives it.
    pub fn driven_speed(&self, k: usize, group: &str) -> Option<Real> {
        let mut speed = None;
        for stage in &self.stages[..k] {
            if let Stage::Assign(assign) = stage
                && assign.group == group
            {
                match assign.motion {
                    Some(MotionSpec::Driven(v)) => speed = Some(v.norm()),
                    Some(MotionSpec::Fixed | MotionSpec::Free) => speed = None,
                    None => {}
                }
            }
        }
        speed
    }
}
