//! The tangent solve of a quasi-static step (docs/model.md section 5, Quasi-static loading):
//! the plain stiffness `K` of the network ([`NetworkStiffness::tangent`]) factorised by faer's
//! sparse Cholesky decomposition `K = L L^T`, then solved for the correction `du` that cancels
//! an out-of-balance force: `K du = R`. `K` is symmetric positive definite where every moving
//! particle is held, through springs, by a particle that does not move. Only the lower
//! triangle is read, laid out in a [`TangentPattern`] whose symbolic analysis serves every
//! matrix it holds.

use crate::{NetworkStiffness, TangentPattern};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::{Col, Side};
use grainbond_geom::math::Real;

/// A factorised tangent stiffness.
///
/// ```
/// use grainbond_geom::{PairGeometry, sphere_sphere};
/// use grainbond_geom::math::Vector;
/// use grainbond_integrate::{Interaction, NetworkStiffness, SpringConstants, Tangent};
///
/// // A bead hanging from a held one on a spring of every kind: its weight m g pulls it down
/// // by m g / k_n.
/// let (a, k, weight) = (2e-3, 2e5, 3.5e-4);
/// let geometry = sphere_sphere(Vector::zeros(), a, Vector::new(0.0, 0.0, 2.0 * a), a).unwrap();
/// let springs = SpringConstants { normal: k, tangential: k, rolling: k / 10.0, torsion: k / 10.0 };
/// let mut stiffness = NetworkStiffness::tangent(&[true, false]);
/// stiffness.add(&Interaction { i: 0, j: Some(1), springs, geometry });
/// let tangent = Tangent::factorize(&stiffness).unwrap();
/// let du = tangent.solve(&[0.0, 0.0, -weight, 0.0, 0.0, 0.0]);
/// assert!((du[2] / (-weight / k) - 1.0).abs() < 1e-12);
/// assert!(du[0].abs() < 1e-18 && du[3].abs() < 1e-15);
/// ```
#[derive(Debug)]
pub struct Tangent {
    llt: Llt<usize, Real>,
    dimension: usize,
}

impl Tangent {
    /// The Cholesky factorisation of `stiffness`; `None` where it is not positive definite (a
    /// particle or a group of them free to move without loading a spring) or not finite.
    pub fn factorize(stiffness: &NetworkStiffness) -> Option<Self> {
        Self::factorize_in(stiffness, &mut TangentPattern::new(stiffness, &[]))
    }

    /// The Cholesky factorisation of `stiffness` laid out in `pattern`, whose symbolic
    /// analysis it reuses, the pattern widened first where an entry lies outside it; `None`
    /// where it is not positive definite or not finite.
    pub fn factorize_in(stiffness: &NetworkStiffness, pattern: &mut TangentPattern) -> Option<Self> {
        let values = match pattern.values(stiffness) {
            Some(values) => values,
            None => {
                *pattern = pattern.widened(stiffness);
                pattern.values(stiffness)?
            }
        };
        if values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let analysis = pattern.analysis()?.clone();
        let llt = Llt::try_new_with_symbolic(analysis, pattern.matrix(&values), Side::Lower).ok()?;
        Some(Self { llt, dimension: stiffness.dimension() })
    }

    /// The degrees of freedom.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// `du = K^-1 r`, `r` one entry a degree of freedom.
    pub fn solve(&self, r: &[Real]) -> Vec<Real> {
        let rhs = Col::<Real>::from_fn(self.dimension, |k| r[k]);
        let du = self.llt.solve(&rhs);
        (0..self.dimension).map(|k| du[k]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Interaction, SpringConstants};
    use grainbond_geom::math::Vector;
    use grainbond_geom::sphere_sphere;

    /// A chain of `n` free beads hanging from a held one on normal, shear, bending and
    /// torsion springs: under its own weight the bead `k` links from the top sinks by
    /// `sum_{l<=k} (n - l + 1) w / k_n`, each link carrying the weight below it.
    #[test]
    fn a_hanging_chain_stretches_under_the_weight_below_each_link() {
        let (a, k, w, n) = (2e-3, 2e5, 3.5e-4, 5);
        let springs = SpringConstants { normal: k, tangential: k, rolling: k / 10.0, torsion: k / 10.0 };
        let x = |i: usize| Vector::new(0.0, 0.0, -2.0 * a * i as Real);
        let mut moving = vec![true; n + 1];
        moving[0] = false;
        let mut stiffness = NetworkStiffness::tangent(&moving);
        for i in 1..=n {
            let geometry = sphere_sphere(x(i), a, x(i - 1), a).unwrap();
            stiffness.add(&Interaction { i, j: Some(i - 1), springs, geometry });
        }
        let mut r = vec![0.0; 6 * n];
        (0..n).for_each(|b| r[6 * b + 2] = -w);
        let du = Tangent::factorize(&stiffness).unwrap().solve(&r);
        let mut sag = 0.0;
        for i in 1..=n {
            sag += (n - i + 1) as Real * w / k;
            let first = stiffness.first_dof(i).unwrap();
            assert!((du[first + 2] / -sag - 1.0).abs() < 1e-10, "bead {i}: {} against {}", du[first + 2], -sag);
        }
    }

    /// A bead on no spring can go anywhere: not positive definite, `None`.
    #[test]
    fn a_loose_bead_has_no_factorisation() {
        let stiffness = NetworkStiffness::tangent(&[true]);
        assert!(Tangent::factorize(&stiffness).is_none());
    }
}
