//! Four-lane numbers and vectors, for kernels that evaluate four pairs (or bonds) at once.
//!
//! Every operation is the IEEE operation of `f64` lane by lane (add, subtract, multiply,
//! divide, square root; no fused multiply-add), so a lane computes bitwise what the scalar
//! code computes when the expressions are the same, in the same order. The compiler turns
//! the lane loops into vector instructions (two SSE2 or one AVX2 instruction an operation).

use crate::math::{Real, Vector};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Number of lanes: pairs a kernel evaluates together.
pub const LANES: usize = 4;

/// One number in each of the lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct F(
    /// The lanes.
    pub [Real; LANES],
);

/// A lane mask (the result of a comparison).
pub type Mask = [bool; LANES];

impl F {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: Real) -> F {
        F([x; LANES])
    }

    /// `f(l)` in lane `l`.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> Real) -> F {
        F(std::array::from_fn(f))
    }

    #[inline(always)]
    fn map(self, f: impl Fn(Real) -> Real) -> F {
        F(self.0.map(f))
    }

    /// The square root of every lane.
    #[inline(always)]
    pub fn sqrt(self) -> F {
        self.map(Real::sqrt)
    }

    /// `a` where `mask` is set, else `b`.
    #[inline(always)]
    pub fn select(mask: Mask, a: F, b: F) -> F {
        F::from_fn(|l| if mask[l] { a.0[l] } else { b.0[l] })
    }

    /// `signum` of every lane.
    #[inline(always)]
    pub fn signum(self) -> F {
        self.map(Real::signum)
    }

    /// The lanes equal to `value`.
    #[inline(always)]
    pub fn eq(self, value: Real) -> Mask {
        self.0.map(|x| x == value)
    }

    /// The lanes above `value`.
    #[inline(always)]
    pub fn gt(self, value: Real) -> Mask {
        self.0.map(|x| x > value)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F {
            type Output = F;
            #[inline(always)]
            fn $method(self, rhs: F) -> F {
                F::from_fn(|l| self.0[l] $op rhs.0[l])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F {
    type Output = F;
    #[inline(always)]
    fn neg(self) -> F {
        self.map(|x| -x)
    }
}

/// One 3D vector in each of the lanes, stored by component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V {
    /// First components.
    pub x: F,
    /// Second components.
    pub y: F,
    /// Third components.
    pub z: F,
}

impl V {
    /// The vectors `vectors[index[l]]`, one a lane.
    #[inline(always)]
    pub fn gather(vectors: &[Vector], index: &[usize; LANES]) -> V {
        let at = |l: usize| &vectors[index[l]];
        V { x: F::from_fn(|l| at(l).x), y: F::from_fn(|l| at(l).y), z: F::from_fn(|l| at(l).z) }
    }

    /// The vectors `vectors[l]`, one a lane.
    #[inline(always)]
    pub fn load(vectors: &[Vector; LANES]) -> V {
        V { x: F::from_fn(|l| vectors[l].x), y: F::from_fn(|l| vectors[l].y), z: F::from_fn(|l| vectors[l].z) }
    }

    /// The vector of lane `l`.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vector {
        Vector::new(self.x.0[l], self.y.0[l], self.z.0[l])
    }

    /// The zero vector in every lane.
    #[inline(always)]
    pub fn zeros() -> V {
        let zero = F::splat(0.0);
        V { x: zero, y: zero, z: zero }
    }

    /// `(x_a x_b + y_a y_b) + z_a z_b`, the order of nalgebra's `dot`.
    #[inline(always)]
    pub fn dot(&self, other: &V) -> F {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// The squared length, `dot(self, self)`.
    #[inline(always)]
    pub fn norm_squared(&self) -> F {
        self.dot(self)
    }

    /// The cross product, in nalgebra's order of operations.
    #[inline(always)]
    pub fn cross(&self, b: &V) -> V {
        V { x: self.y * b.z - self.z * b.y, y: self.z * b.x - self.x * b.z, z: self.x * b.y - self.y * b.x }
    }

    /// Every component times the lane's `s`.
    #[inline(always)]
    pub fn scale(&self, s: F) -> V {
        V { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// Every component divided by the lane's `s`.
    #[inline(always)]
    pub fn divide(&self, s: F) -> V {
        V { x: self.x / s, y: self.y / s, z: self.z / s }
    }

    /// `a` where `mask` is set, else `b`.
    #[inline(always)]
    pub fn select(mask: Mask, a: V, b: V) -> V {
        V { x: F::select(mask, a.x, b.x), y: F::select(mask, a.y, b.y), z: F::select(mask, a.z, b.z) }
    }
}

impl Add for V {
    type Output = V;
    #[inline(always)]
    fn add(self, b: V) -> V {
        V { x: self.x + b.x, y: self.y + b.y, z: self.z + b.z }
    }
}

impl Sub for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, b: V) -> V {
        V { x: self.x - b.x, y: self.y - b.y, z: self.z - b.z }
    }
}

impl std::ops::Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        V { x: -self.x, y: -self.y, z: -self.z }
    }
}

/// [`crate::PairGeometry`] of two spheres in every lane.
#[derive(Clone, Copy, Debug)]
pub struct PairGeometryLanes {
    /// Unit normal `n`, from `j` to `i`.
    pub normal: V,
    /// Overlap `delta = a_i + a_j - |d|`.
    pub overlap: F,
    /// `a'_i = a_i - delta/2`.
    pub corrected_radius_i: F,
    /// `a'_j = a_j - delta/2`.
    pub corrected_radius_j: F,
    /// `a'_ij = a'_i a'_j/(a'_i + a'_j)`.
    pub reduced_corrected_radius: F,
    /// `a_ij = a_i a_j/(a_i + a_j)`.
    pub reduced_radius: F,
}

/// [`crate::PairKinematics`] in every lane (less the contact velocity itself).
#[derive(Clone, Copy, Debug)]
pub struct PairKinematicsLanes {
    /// `v_c . n`.
    pub normal_speed: F,
    /// `v_t`.
    pub tangential: V,
    /// `v_r`.
    pub rolling: V,
    /// `v_o`.
    pub torsion: V,
}

impl PairGeometryLanes {
    /// [`crate::PairGeometry::between_spheres`]: spheres of radii `a_i`, `a_j` whose centres
    /// are `d` apart (from `j` to `i`), `distance = |d| > 0`.
    #[inline(always)]
    pub fn between_spheres(d: &V, distance: F, a_i: F, a_j: F) -> Self {
        let overlap = a_i + a_j - distance;
        let half = F::splat(0.5);
        let corrected_i = a_i - half * overlap;
        let corrected_j = a_j - half * overlap;
        Self {
            normal: d.divide(distance),
            overlap,
            corrected_radius_i: corrected_i,
            corrected_radius_j: corrected_j,
            reduced_corrected_radius: corrected_i * corrected_j / (corrected_i + corrected_j),
            reduced_radius: a_i * a_j / (a_i + a_j),
        }
    }

    /// [`crate::PairGeometry::kinematics`] of two spheres.
    #[inline(always)]
    pub fn kinematics(&self, v_i: V, w_i: V, v_j: V, w_j: V) -> PairKinematicsLanes {
        let n = &self.normal;
        let spin_j = n.cross(&w_j).scale(self.corrected_radius_j);
        let contact = v_i - v_j + n.cross(&w_i).scale(self.corrected_radius_i) + spin_j;
        let normal_speed = contact.dot(n);
        let relative_spin = w_i - w_j;
        PairKinematicsLanes {
            normal_speed,
            tangential: contact - n.scale(normal_speed),
            rolling: n.cross(&relative_spin).scale(-self.reduced_corrected_radius),
            torsion: n.scale(self.reduced_radius * n.dot(&relative_spin)),
        }
    }
}
