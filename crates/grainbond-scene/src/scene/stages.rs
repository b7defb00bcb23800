//! The stages of a run, and the selections and regions they take particles by.

use crate::scene::{CompressStage, MotionSpec, PlaceWallStage, WallMotionStage};
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Damping;
use serde::{Deserialize, Serialize};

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
    /// Hold a driven group's pulling force by a servo (a creep test).
    Hold(HoldStage),
    /// Set how a wall moves from now on: a velocity, a ramp, a servo.
    WallMotion(WallMotionStage),
    /// Put a plane wall against the particles (a platen onto a settled sample).
    PlaceWall(PlaceWallStage),
    /// Load a sample between walls and measure its stress-strain curve and strength.
    Compress(CompressStage),
    /// Damp the free particles' motion from now on (docs/model.md section 5, "Damping"):
    /// `Damping((local: 0.7))` for Cundall's local damping, `Damping(())` to stop damping.
    Damping(Damping),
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
    /// Which pairs are bonded: `Touching` (default: every pair within `tolerance`), the pairs a
    /// CSV file lists (`Csv((file: "bonds.csv"))`) or the bonds of the scene's LAMMPS data
    /// files (`LammpsData`), each of which must lie within `tolerance`.
    #[serde(default, skip_serializing_if = "crate::import::BondPairs::is_touching")]
    pub pairs: crate::import::BondPairs,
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
    /// `confirm_time` of simulated time; or at `max_displacement` without a failure. With
    /// `parting`, the failed sample is then pulled apart: the stage ends once no chain of
    /// intact bonds joins the group to a held particle, and the residual force is the weight
    /// the bonds hang on the group.
    Failure {
        /// Fraction of the peak's rise below which the sample counts as failed.
        drop_fraction: Real,
        /// Travel over which the force must stay below it (m).
        confirm_displacement: Real,
        /// Time over which it must stay below it too (s): fast pulls leave the parted pieces
        /// ringing for longer than the pull takes to cover `confirm_displacement`.
        #[serde(default)]
        confirm_time: Real,
        /// Travel at which the stage ends if the failure is not confirmed by then (m).
        max_displacement: Real,
        /// How the failed sample is pulled apart; none: the stage ends at the failure, and the
        /// residual is the mean force since the force last stood above the failure fraction.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        parting: Option<Parting>,
    },
}

/// The parting of a failed sample (docs/model.md section 6, The residual force): the group
/// accelerates from its pull speed to `speed` and keeps it until the bonds no longer join it to
/// the held particles, or until it has travelled `max_travel` since the failure. The peak is
/// over by then, so the parting may be fast; the acceleration bounds the inertial load it adds
/// to the bonds, `acceleration / g` times the weight they hang.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parting {
    /// The speed the group parts at (m/s).
    pub speed: Real,
    /// Its acceleration up to that speed (m/s^2).
    pub acceleration: Real,
    /// The most it travels from the failure's confirmation (m): a sample not parted by then
    /// ends the stage with a warning, its residual the mean force since the failure.
    pub max_travel: Real,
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
    /// How the group is moved: by the dynamics at the scene's time step, or through states of
    /// equilibrium (the quasi-static limit).
    #[serde(default, skip_serializing_if = "LoadMethod::is_explicit")]
    pub method: LoadMethod,
}

/// How a Load stage moves its group (docs/model.md section 5, Quasi-static loading).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum LoadMethod {
    /// The dynamics: the group moves at its `Driven` velocity, step by step.
    #[default]
    Explicit,
    /// The limit of a vanishing rate: the group moves by increments of its travel, and after
    /// each the free particles are brought to equilibrium by Newton iterations on the tangent
    /// stiffness; a bond whose yield function reaches zero breaks, the most loaded first, one
    /// at a time, each followed by a new equilibrium at the same travel. The `Driven` velocity
    /// gives only the direction, and the clock (travel over speed) of the records.
    QuasiStatic(QuasiStaticSpec),
    /// The dynamics with every particle's mass and moment of inertia multiplied by
    /// `(time_step / dt)^2` for the stage, `dt` the run's step when it begins: the stage steps
    /// at `time_step`, which the heavier particles keep as stable as `dt` was. Gravity still
    /// pulls with the true weights and restitution-damped dashpots keep their restitution, so
    /// equilibria are unchanged; the inertia is that of a pull `time_step / dt` times faster
    /// (docs/model.md section 5, Mass scaling).
    MassScaled(MassScalingSpec),
}

impl LoadMethod {
    /// Whether this is the explicit dynamics (serde's test to leave it out).
    pub fn is_explicit(&self) -> bool {
        *self == Self::Explicit
    }
}

/// The time step a mass-scaled Load stage is scaled to, and the inertia it accepts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassScalingSpec {
    /// The stage's time step (s): not below the run's step when the stage begins.
    pub time_step: Real,
    /// The largest inertial number `I = (v / H) d sqrt(rho / sigma)` of the scaled pull that
    /// still counts as quasi-static (`v` the grip's speed, `H` the sample's extent along it,
    /// `d` the mean diameter, `rho` the scaled density, `sigma` the peak force over the
    /// section); above it the run warns that its result carries inertia.
    #[serde(default = "default_max_inertial_number")]
    pub max_inertial_number: Real,
}

fn default_max_inertial_number() -> Real {
    MAX_INERTIAL_NUMBER
}

impl MassScalingSpec {
    /// Scaling to `time_step`, with the default inertial limit.
    pub fn to_time_step(time_step: Real) -> Self {
        Self { time_step, max_inertial_number: default_max_inertial_number() }
    }
}

/// The inertial number below which a pull counts as quasi-static by default.
pub const MAX_INERTIAL_NUMBER: Real = 1e-4;

/// The increments and the equilibrium of a quasi-static Load stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuasiStaticSpec {
    /// The largest travel of one increment (m). Between two breaks the increments aim at the
    /// next bond to reach its yield surface, extrapolating each bond's yield function from
    /// the last two equilibria; this bounds them where the network is not linear.
    pub max_increment: Real,
    /// The smallest travel of one increment (m): how far past the travel at which a bond
    /// reaches its yield surface it may break.
    pub min_increment: Real,
    /// The equilibrium's tolerance: every out-of-balance force (a torque over its particle's
    /// radius) below this times the force of the stiffest spring stretched by `max_increment`.
    #[serde(default = "default_equilibrium_tolerance")]
    pub tolerance: Real,
    /// Newton iterations after which an equilibrium counts as not found (an error).
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
}

impl QuasiStaticSpec {
    /// Increments between `min_increment` and `max_increment` (m), with the default tolerance
    /// and iterations.
    pub fn with_increments(max_increment: Real, min_increment: Real) -> Self {
        Self {
            max_increment,
            min_increment,
            tolerance: default_equilibrium_tolerance(),
            max_iterations: default_max_iterations(),
        }
    }
}

fn default_equilibrium_tolerance() -> Real {
    1e-6
}

fn default_max_iterations() -> usize {
    1000
}

/// Hold the pulling force of a driven group at a target by a servo: each step the group is
/// driven along its direction (that of its `Driven` velocity when the stage begins) at
///
/// ```text
/// v = speed * clamp((force - F) / (tolerance * force), -1, 1)
/// ```
///
/// with `F` its pulling force along that direction, so it ramps up from rest at `speed` and,
/// within `tolerance` of the target, closes the gap in the time `tolerance force / (K speed)`
/// of a sample of stiffness `K` (N/m). The servo is stable and quasi-static while that time
/// spans many steps and the sample's own response: `K speed dt << tolerance force` (docs/model.md
/// section 6, Holds). The stage ends once the grip has travelled `failure_displacement` beyond
/// where it first reached the force (the sample failed: the servo cannot hold the force any
/// more and runs at `speed`), or at `max_time`. The force counts as held while it is within
/// `tolerance` of its target; summary.json gives the time it was first held and the time to
/// failure, from then to the last step it was held.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoldStage {
    /// The driven group whose force is held.
    pub group: String,
    /// The pulling force held (N), positive.
    pub force: Real,
    /// The servo's largest speed (m/s).
    pub speed: Real,
    /// The fraction of the force within which the servo slows down.
    #[serde(default = "default_tolerance")]
    pub tolerance: Real,
    /// The stage ends after this time in any case (s).
    pub max_time: Real,
    /// Travel beyond the point where the force was first reached at which the sample counts
    /// as failed (m).
    pub failure_displacement: Real,
}

/// The servo's default tolerance: it slows down within 2 % of its target.
fn default_tolerance() -> Real {
    0.02
}
