//! The scalar and vector types every grainbond crate uses.

/// The floating-point type of every physical quantity (SI units).
pub type Real = f64;

/// A 3D vector (position, velocity, force, torque, angular velocity).
pub type Vector = nalgebra::Vector3<Real>;
