//! Errors of scene reading and checking, and of the packing generators.

use crate::generate::ATTEMPTS_PER_PACKING;
use grainbond_geom::math::{Real, Vector};
use thiserror::Error;

/// A scene that cannot be read or run, with the file, the field and the reason.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The scene file.
        file: String,
        /// What the operating system said.
        reason: String,
    },
    /// The text is not a valid scene (syntax, unknown or missing field, wrong type).
    #[error("{file}:{line}:{column}: {reason}")]
    Parse {
        /// The scene file.
        file: String,
        /// Line of the error (1-based).
        line: usize,
        /// Column of the error (1-based).
        column: usize,
        /// The parser's message, naming the field.
        reason: String,
    },
    /// A field has a value the engine cannot use.
    #[error("{file}: `{field}`: {reason}")]
    Invalid {
        /// The scene file.
        file: String,
        /// The path of the field, e.g. `materials.glass.contact.k_n`.
        field: String,
        /// Why the value is refused.
        reason: String,
    },
}

impl SceneError {
    /// The error ron's parser gave reading `text` as `file`, quoting the text at its position
    /// (ron's messages, e.g. "Integer is out of bounds", name no field).
    pub fn parse(text: &str, file: &str, error: &ron::error::SpannedError) -> Self {
        crate::scene::parse_error(text, file, error)
    }
}

/// Why a packing generator ([`random_in_box`](crate::random_in_box),
/// [`random_in_cylinder`](crate::random_in_cylinder),
/// [`random_in_axisymmetric`](crate::random_in_axisymmetric)) gave no packing: parameters it
/// cannot work with or a fill it cannot reach, refused before any sphere is placed, or the
/// insertion that gave up.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PackingError {
    /// A radius profile without points.
    #[error("the profile has no points")]
    EmptyProfile,
    /// Diameters out of their range or inconsistent (a uniform range with `min > max`, a sieve
    /// curve whose fractions decrease, ...), as a scene's check refuses them.
    #[error("`{field}`: {reason}")]
    Diameters {
        /// The field, e.g. `diameters.sigma_ln` or `diameters.Sieve[2].fraction`.
        field: String,
        /// Why its value is refused, with the value.
        reason: String,
    },
    /// A region that is not finite, or of no positive extent or volume.
    #[error(
        "the region must be finite with a positive extent (got corners ({:?}, {:?}, {:?}) and ({:?}, {:?}, {:?}))",
        .lo.x, .lo.y, .lo.z, .hi.x, .hi.y, .hi.z
    )]
    Region {
        /// Lower corner of the box around the region (m).
        lo: Vector,
        /// Upper corner (m).
        hi: Vector,
    },
    /// More spheres than any packing fits in the region, even all of the smallest diameter.
    #[error(
        "{count} spheres of diameter at least {d_min:?} m would take a solid fraction of at least {fraction:.3e} of \
         the region's {volume:.3e} m^3; no packing of spheres exceeds 0.74, and random insertion jams near 0.38"
    )]
    Overfilled {
        /// Spheres asked for.
        count: u32,
        /// Their smallest diameter (m).
        d_min: Real,
        /// The solid fraction they would take at least.
        fraction: Real,
        /// The region's volume (m^3).
        volume: Real,
    },
    /// The memory for the spheres cannot be allocated.
    #[error("cannot allocate memory for {count} spheres")]
    Memory {
        /// Spheres asked for.
        count: u32,
    },
    /// The insertion grid has more cells than `usize` counts.
    #[error("the insertion grid of {dims:?} cells overflows")]
    GridOverflow {
        /// Its cells along x, y and z.
        dims: [usize; 3],
    },
    /// The memory for the insertion grid cannot be allocated.
    #[error("cannot allocate the insertion grid of {cells} cells")]
    GridMemory {
        /// Its cells.
        cells: usize,
    },
    /// The packing used up the attempts it is allowed (a fixed number a sphere on average, the
    /// message says how many): the region is too full.
    #[error(
        "placed only {placed} of {count} spheres after {} attempts a sphere on average: the region is too full \
         for random insertion (it jams near a solid fraction of 0.38)",
        ATTEMPTS_PER_PACKING
    )]
    OverBudget {
        /// Spheres placed.
        placed: u32,
        /// Spheres asked for.
        count: u32,
    },
    /// A sphere found no free place in all its attempts: the region is too full.
    #[error("placed only {placed} of {count} spheres: the region is too full for random insertion")]
    Jammed {
        /// Spheres placed.
        placed: u32,
        /// Spheres asked for.
        count: u32,
    },
    /// A sphere is too large for the region.
    #[error("a sphere of diameter {diameter} does not fit in the region")]
    DoesNotFit {
        /// Its diameter (m).
        diameter: Real,
    },
}
