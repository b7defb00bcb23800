//! Wall control: how a wall moves from a stage on (a velocity, a displacement ramp, a servo
//! holding a stress), where a wall is placed against the sample, and the compression stage that
//! loads a sample between walls and measures its stress-strain curve.

use crate::scene::Selection;
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// How a wall moves, from the stage that sets it until another one changes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum WallMotion {
    /// Translation at this constant velocity (m/s); `Velocity((0, 0, 0))` stops the wall.
    Velocity(Vector),
    /// Translation by `displacement` (m) at constant velocity over `duration` (s), then at rest.
    Ramp {
        /// The whole displacement (m).
        displacement: Vector,
        /// The time it takes (s).
        duration: Real,
    },
    /// A plane wall moved along its normal so that the normal force or stress the particles
    /// exert on it holds a target (docs/model.md section 6, "Servo walls").
    Servo(ServoSpec),
}

/// A servo wall: each step a plane wall moves along its normal at
///
/// ```text
/// v = clamp(v_c + gain (N_target - N) / (K dt + Gamma), -max_speed, max_speed)
/// ```
///
/// towards the particles (positive along the normal), with `N` the compressive normal force the
/// particles exert on it, `K` the summed normal contact stiffness and `Gamma` the summed normal
/// contact damping of the particles touching it (the stiffest response the wall can feel: `K v
/// dt` through the springs and `Gamma v` through the dashpots for an advance `v dt` relative to
/// them), and `v_c` those particles' stiffness-weighted mean velocity along the normal: moving
/// with its contacts keeps the wall's force, so it follows a bulging or dilating sample instead
/// of trailing it. Without a touching particle it advances at `max_speed`. The force error
/// decays by a factor between `1 - gain` and 1 a step: without overshoot for `gain <= 1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// What is held.
    pub target: ServoTarget,
    /// The wall's largest speed (m/s): a quasi-static servo moves the wall far slower than the
    /// sample's waves travel.
    pub max_speed: Real,
    /// The fraction of the force error the servo closes per step on the stiffest sample, in (0, 1].
    #[serde(default = "default_gain")]
    pub gain: Real,
}

/// The default servo gain: half the error a step on the stiffest sample.
fn default_gain() -> Real {
    0.5
}

/// What a servo wall holds: compression positive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ServoTarget {
    /// A normal force (N).
    Force(Real),
    /// A normal stress (Pa) over an area.
    Stress {
        /// The stress (Pa).
        stress: Real,
        /// The area it acts on.
        area: WallArea,
    },
}

/// The area a wall's force is spread over to give a stress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum WallArea {
    /// A fixed area (m^2).
    Fixed(Real),
    /// The section of a cylinder of this diameter (m): `pi D^2 / 4`.
    Disc(Real),
    /// The rectangle spanned by two pairs of opposite plane walls, `gap(a, b) gap(c, d)` (m^2)
    /// as the walls stand now: the face of a box of six walls. Written as a tuple of the four
    /// names, `Between(("x-", "x+", "y-", "y+"))`.
    Between([String; 4]),
}

/// Set how a wall moves from now on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallMotionStage {
    /// The wall's name.
    pub wall: String,
    /// Its motion.
    pub motion: WallMotion,
}

/// Move a plane wall along its normal until it stands `gap` from the nearest surface of the
/// selected particles on its side (a platen put down on a settled sample), and stop it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaceWallStage {
    /// The wall's name (a plane).
    pub wall: String,
    /// The particles it is placed against.
    #[serde(default = "all")]
    pub against: Selection,
    /// The gap left between the wall and the nearest particle (m), 0 or more: 0 touches.
    #[serde(default)]
    pub gap: Real,
}

fn all() -> Selection {
    Selection::All
}

/// How a compression stage turns the loading wall's force into the stress it reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum StressMeasure {
    /// The force over an area (unconfined and triaxial compression).
    Area(WallArea),
    /// The diametral (Brazilian) test's tensile stress `2 F / (pi D t)`.
    Diametral {
        /// The disc's diameter (m).
        diameter: Real,
        /// Its thickness (m).
        thickness: Real,
    },
}

/// When a compression stage ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum CompressEnd {
    /// At this axial strain.
    Strain(Real),
    /// Once the stress fell below `drop_fraction` of its peak and stayed there over
    /// `confirm_strain` of further strain; at `max_strain` in any case.
    Failure {
        /// Fraction of the peak below which the sample counts as failed.
        drop_fraction: Real,
        /// Strain over which the stress must stay below it.
        confirm_strain: Real,
        /// Strain at which the stage ends in any case.
        max_strain: Real,
    },
}

/// Load a sample between two walls and measure its stress-strain curve (docs/model.md section 6,
/// "Compression tests"): the walls move as their [`WallMotion`]s say (set by earlier stages), the
/// axial strain is the relative shortening of the gap between `wall` and `opposite` since the
/// stage began, the stress that of `wall`'s normal force. summary.json's `compression` gives the
/// peak, the Young's modulus of the initial slope and, with a `lateral` group, Poisson's ratio;
/// `stress_strain.csv` and `stress_strain.svg` the curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompressStage {
    /// The loading wall (a plane), whose force is measured.
    pub wall: String,
    /// The wall opposite it (a plane), the other end of the sample.
    pub opposite: String,
    /// How the force becomes a stress.
    pub stress: StressMeasure,
    /// Walls whose mean normal stress is the confinement, subtracted to give the deviator
    /// stress `q = sigma_1 - sigma_3` (a triaxial test); empty: none.
    #[serde(default)]
    pub confinement: Vec<(String, WallArea)>,
    /// A group whose best-fit strain gives the lateral strain: the mean of its two strains
    /// across the axis (a cylinder's radial strain), for Poisson's ratio.
    #[serde(default)]
    pub lateral: Option<String>,
    /// When the stage ends.
    pub until: CompressEnd,
}
