//! Four-lane numbers and vectors for the batched bond kernel ([`crate::kernel`]).
//!
//! Every operation is the IEEE operation of `f64` lane by lane (add, subtract, multiply,
//! divide, square root; no fused multiply-add), so a lane computes bitwise what the scalar
//! code computes when the expressions are the same, in the same order. The compiler turns
//! the lane loops into vector instructions (two SSE2 or one AVX2 instruction an operation).

use grainbond_geom::math::{Real, Vector};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Number of bonds a batch evaluates together.
pub(crate) const LANES: usize = 4;

/// One number in each of the lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct F(pub [Real; LANES]);

/// A lane mask (the result of a comparison).
pub(crate) type Mask = [bool; LANES];

impl F {
    #[inline(always)]
    pub fn splat(x: Real) -> F {
        F([x; LANES])
    }

    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> Real) -> F {
        F(std::array::from_fn(f))
    }

    #[inline(always)]
    fn map(self, f: impl Fn(Real) -> Real) -> F {
        F(self.0.map(f))
    }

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

    #[inline(always)]
    pub fn eq(self, value: Real) -> Mask {
        self.0.map(|x| x == value)
    }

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
pub(crate) struct V {
    pub x: F,
    pub y: F,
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

    #[inline(always)]
    pub fn norm_squared(&self) -> F {
        self.dot(self)
    }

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
