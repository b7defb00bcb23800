//! The exact critical time step of velocity Verlet for a spring network (docs/model.md
//! section 5): the mass-scaled stiffness matrix `A = M^-1/2 K M^-1/2` of the translation and
//! rotation of every free particle, assembled sparse interaction by interaction, and its largest
//! eigenvalue `omega_max^2` (faer: the dense symmetric eigenvalues for a small network, a
//! thick-restart Lanczos (Krylov-Schur) iteration on the sparse operator for a large one).
//!
//! The stiffness is that of the linearised spring laws about the present configuration, the
//! preload's geometric stiffness (`f/L`, some orders of magnitude below the springs) left out.
//! With `n` the unit normal from `j` to `i`, `t` either of two unit tangents, `a'` the corrected
//! radii (the levers of the tangential force at the contact point), `a_ij` the reduced and `rho`
//! the reduced corrected radius, each spring is a sum of rank-one terms `c b b^T` over the
//! displacements and rotations `(u_i, theta_i, u_j, theta_j)`:
//!
//! ```text
//! normal    c = k_n               b = (n, 0, -n, 0)
//! shear     c = k_t               b = (t, a'_i t x n, -t, a'_j t x n)      (two tangents)
//! bending   c = k_r a_ij rho      b = (0, t, 0, -t)                        (two tangents)
//! torsion   c = k_o a_ij^2        b = (0, n, 0, -n)
//! ```
//!
//! (the bending spring stretches by `rho` times the relative rotation and its moment has the
//! lever `a_ij`, [`grainbond_geom::PairGeometry::kinematics`]). A wall or a held particle has
//! no degrees of freedom: its entries drop out, its springs still load its partner. Each entry
//! is divided by the square root of the masses (or moments of inertia) of its row and column.

use crate::{Motion, Spheres, SpringConstants};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::matrix_free::eigen::{PartialEigenParams, partial_self_adjoint_eigen, partial_self_adjoint_eigen_scratch};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Col, Mat, Par, Side};
use grainbond_geom::PairGeometry;
use grainbond_geom::math::{Real, Vector};

/// Networks of at most this many degrees of freedom are solved dense (a few milliseconds);
/// larger ones by the Krylov iteration, whose subspace (64 vectors) must be smaller than the
/// network.
pub const DENSE_DOF: usize = 600;

/// The Krylov iteration's tolerance on the residual `|A v - lambda v|` of its eigenpair,
/// relative to the largest absolute row sum of `A` (a bound on `lambda`).
const TOLERANCE: Real = 1e-10;

/// One interaction of the network as the stability limits read it: the particles it joins
/// (`j = None`: a wall), its springs and the geometry they act through (`j` the wall's side of
/// a wall contact).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interaction {
    /// The first particle.
    pub i: usize,
    /// The second particle, `None` for a wall.
    pub j: Option<usize>,
    /// Spring constants (N/m).
    pub springs: SpringConstants,
    /// Normal from `j` to `i`, levers and radii.
    pub geometry: PairGeometry,
}

/// The stiffness matrix of a network (module docs), assembled interaction by interaction:
/// mass-scaled, `M^-1/2 K M^-1/2`, for the stability limit ([`NetworkStiffness::mass_scaled`]),
/// or plain, `K`, the tangent of a quasi-static solve ([`NetworkStiffness::tangent`]).
///
/// ```
/// use grainbond_geom::{PairGeometry, sphere_sphere};
/// use grainbond_geom::math::Vector;
/// use grainbond_integrate::{Interaction, NetworkStiffness, Motion, Motions, Spheres, SpringConstants};
///
/// // Two equal free spheres touching on a normal spring only: omega^2 = 2 k/m.
/// let (m, a, k) = (1e-4, 2e-3, 1e5);
/// let motion = Motions::from(vec![Motion::Free; 2]);
/// let inv_inertia = [1.0 / (0.4 * m * a * a); 2];
/// let spheres = Spheres { mass: &[m, m], inv_inertia: &inv_inertia, radius: &[a, a], motion: &motion };
/// let geometry = sphere_sphere(Vector::zeros(), a, Vector::new(0.0, 0.0, 2.0 * a), a).unwrap();
/// let springs = SpringConstants { normal: k, ..SpringConstants::default() };
/// let mut stiffness = NetworkStiffness::mass_scaled(&spheres);
/// stiffness.add(&Interaction { i: 0, j: Some(1), springs, geometry });
/// let omega_squared = stiffness.largest_eigenvalue().unwrap();
/// assert!((omega_squared / (2.0 * k / m) - 1.0).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct NetworkStiffness {
    /// The first degree of freedom of each particle (translation, then rotation), `None` if held.
    first: Vec<Option<usize>>,
    /// `1/sqrt(m)` and `1/sqrt(I)` of each particle.
    scale: Vec<[Real; 2]>,
    dimension: usize,
    entries: Vec<Triplet<usize, usize, Real>>,
}

impl NetworkStiffness {
    /// The mass-scaled matrix of the particles `p`, no interaction added yet: six degrees of
    /// freedom for each free particle, none for the others.
    pub fn mass_scaled(p: &Spheres) -> Self {
        let scale = (0..p.mass.len()).map(|i| [1.0 / p.mass[i].sqrt(), p.inv_inertia[i].sqrt()]).collect();
        Self::over(scale, (0..p.mass.len()).map(|i| p.motion[i] == Motion::Free))
    }

    /// The plain stiffness `K` of `moving.len()` particles, no interaction added yet: six
    /// degrees of freedom for each particle `i` with `moving[i]`, none for the others.
    pub fn tangent(moving: &[bool]) -> Self {
        Self::over(vec![[1.0; 2]; moving.len()], moving.iter().copied())
    }

    /// The matrix of particles that move where `moving` says, each row and column of
    /// particle `i` multiplied by `scale[i]` (translation, rotation).
    fn over(scale: Vec<[Real; 2]>, moving: impl Iterator<Item = bool>) -> Self {
        let mut dimension = 0;
        let first = moving
            .map(|moves| {
                moves.then(|| {
                    dimension += 6;
                    dimension - 6
                })
            })
            .collect();
        Self { first, scale, dimension, entries: Vec::new() }
    }

    /// The first of the six degrees of freedom (translation, then rotation) of particle `i`,
    /// `None` where it has none.
    pub fn first_dof(&self, i: usize) -> Option<usize> {
        self.first.get(i).copied().flatten()
    }

    /// The number of degrees of freedom.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Adds the springs of one interaction (module docs).
    pub fn add(&mut self, interaction: &Interaction) {
        let g = &interaction.geometry;
        let k = &interaction.springs;
        let n = g.normal;
        let t1 = n.cross(&if n.x.abs() < 0.9 { Vector::x() } else { Vector::y() }).normalize();
        let t2 = n.cross(&t1);
        let (i, j) = (interaction.i, interaction.j);
        let zero = Vector::zeros();
        // (translation of i, rotation of i, translation of j, rotation of j) of each term.
        let [shear_1, shear_2] = [t1, t2].map(|t| {
            let arm = t.cross(&n);
            (k.tangential, [t, arm * g.corrected_radius_i, -t, arm * g.corrected_radius_j])
        });
        let [bending_1, bending_2] =
            [t1, t2].map(|t| (k.rolling * g.reduced_radius * g.reduced_corrected_radius, [zero, t, zero, -t]));
        let terms = [
            (k.normal, [n, zero, -n, zero]),
            (k.torsion * g.reduced_radius.powi(2), [zero, n, zero, -n]),
            shear_1,
            bending_1,
            shear_2,
            bending_2,
        ];
        // The interaction's 12 local degrees of freedom (the four blocks' three axes): global
        // index and scale, `None` where the particle has none.
        let mut local = [None; 12];
        for (block, (particle, rotation)) in [(Some(i), 0), (Some(i), 1), (j, 0), (j, 1)].into_iter().enumerate() {
            let first =
                particle.and_then(|p| self.first[p].map(|first| (first + 3 * rotation, self.scale[p][rotation])));
            for axis in 0..3 {
                local[3 * block + axis] = first.map(|(first, scale)| (first + axis, scale));
            }
        }
        // Summed over the terms first: one entry per pair of local degrees of freedom.
        let mut block = [[0.0; 12]; 12];
        for (c, b) in terms.into_iter().filter(|&(c, _)| c > 0.0) {
            let mut flat = [0.0; 12];
            for (axes, v) in flat.chunks_exact_mut(3).zip(b) {
                axes.copy_from_slice(v.as_slice());
            }
            for (row, &u) in flat.iter().enumerate().filter(|&(_, &u)| u != 0.0) {
                for (col, &v) in flat.iter().enumerate().filter(|&(_, &v)| v != 0.0) {
                    block[row][col] += c * u * v;
                }
            }
        }
        for (row, r) in local.iter().enumerate() {
            let Some((global_row, scale_row)) = *r else { continue };
            for (col, c) in local.iter().enumerate() {
                let Some((global_col, scale_col)) = *c else { continue };
                if block[row][col] != 0.0 {
                    self.entries.push(Triplet::new(global_row, global_col, block[row][col] * scale_row * scale_col));
                }
            }
        }
    }

    /// Adds `translation` to the three diagonal entries of particle `i`'s translation and
    /// `rotation` to those of its rotation (scaled as every entry), where it has degrees of
    /// freedom.
    pub fn add_to_diagonal(&mut self, i: usize, translation: Real, rotation: Real) {
        let Some(first) = self.first_dof(i) else { return };
        for (offset, value) in [(0, translation), (3, rotation)] {
            let scale = self.scale[i][offset / 3];
            for axis in 0..3 {
                let k = first + offset + axis;
                self.entries.push(Triplet::new(k, k, value * scale * scale));
            }
        }
    }

    /// The entries in the order they were added, duplicates not yet summed.
    pub(crate) fn entries(&self) -> &[Triplet<usize, usize, Real>] {
        &self.entries
    }

    /// The assembled sparse matrix (duplicate entries summed).
    pub fn matrix(&self) -> SparseColMat<usize, Real> {
        #[expect(clippy::expect_used, reason = "every index is below the dimension the matrix is made with")]
        SparseColMat::try_new_from_triplets(self.dimension, self.dimension, &self.entries)
            .expect("triplets within the dimension")
    }

    /// `omega_max^2` (1/s^2): by [`dense_largest_eigenvalue`](Self::dense_largest_eigenvalue)
    /// up to [`DENSE_DOF`] degrees of freedom, by
    /// [`krylov_largest_eigenvalue`](Self::krylov_largest_eigenvalue) beyond; zero without
    /// springs. `None` where the method failed (it did not converge) or a stiffness is not
    /// finite (a spring beyond the range of a float).
    pub fn largest_eigenvalue(&self) -> Option<Real> {
        if self.entries.iter().any(|e| !e.val.is_finite()) {
            None
        } else if self.entries.is_empty() {
            Some(0.0)
        } else if self.dimension <= DENSE_DOF {
            self.dense_largest_eigenvalue()
        } else {
            self.krylov_largest_eigenvalue()
        }
    }

    /// The largest eigenvalue of the dense matrix, by faer's symmetric eigen decomposition.
    pub fn dense_largest_eigenvalue(&self) -> Option<Real> {
        let eigenvalues = self.matrix().to_dense().self_adjoint_eigenvalues(Side::Lower).ok()?;
        let largest = eigenvalues.last().copied().unwrap_or(0.0);
        largest.is_finite().then_some(largest.max(0.0))
    }

    /// The largest eigenvalue by faer's thick-restart Lanczos iteration on the sparse matrix
    /// (`A` is positive semi-definite, so the eigenvalue of largest magnitude is the largest),
    /// from a fixed pseudo-random start. Converged where the residual bound of its Ritz pair,
    /// `|beta_m| |q_m|`, is below `1e-10` times the largest absolute row sum of `A`; the answer
    /// is then checked by the residual `|A v - lambda v|` of the returned vector itself: an
    /// eigenvalue of `A` lies within that residual of `lambda`. `None` where it did not
    /// converge, the check failed, or the network has no more than 64 degrees of freedom.
    pub fn krylov_largest_eigenvalue(&self) -> Option<Real> {
        let n = self.dimension;
        let a = self.matrix();
        let params = PartialEigenParams { max_dim: 64, ..PartialEigenParams::default() };
        if n <= params.max_dim {
            return None;
        }
        let mut row_sums = vec![0.0; n];
        for e in &self.entries {
            row_sums[e.row] += e.val.abs();
        }
        let tolerance = TOLERANCE * row_sums.iter().cloned().fold(0.0, Real::max);
        // A fixed start with a component along every degree of freedom (splitmix64 in [-1, 1)).
        let v0 = Col::<Real>::from_fn(n, |k| {
            let mut z = (k as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as Real / u64::MAX as Real * 2.0 - 1.0
        });
        let mut vectors = Mat::<Real>::zeros(n, 1);
        let mut values = [0.0];
        let mut buffer = MemBuffer::new(partial_self_adjoint_eigen_scratch(&a, 1, Par::Seq, params));
        let info = partial_self_adjoint_eigen(
            vectors.as_mut(),
            &mut values,
            &a,
            v0.as_ref(),
            tolerance,
            Par::Seq,
            MemStack::new(&mut buffer),
            params,
        );
        let (lambda, v) = (values[0], vectors.col(0));
        let mut residual: Vec<Real> = (0..n).map(|k| -lambda * v[k]).collect();
        for e in &self.entries {
            residual[e.row] += e.val * v[e.col];
        }
        let residual = residual.iter().map(|r| r * r).sum::<Real>().sqrt() / v.norm_l2();
        (info.n_converged_eigen >= 1 && lambda.is_finite() && residual <= 10.0 * tolerance).then_some(lambda.max(0.0))
    }
}

/// `dt_crit = 2/omega_max` (s) for `omega_max^2 = omega_squared`; infinite for zero.
pub fn time_step_of(omega_squared: Real) -> Real {
    if omega_squared > 0.0 { 2.0 / omega_squared.sqrt() } else { Real::INFINITY }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Motions;
    use grainbond_geom::sphere_sphere;

    const A: Real = 2e-3;
    const K: Real = 2.04e5;

    fn bead_mass(a: Real) -> Real {
        2600.0 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3)
    }

    /// Table 1's bond springs between beads: shear as stiff as normal, bending and torsion a
    /// tenth.
    fn bond() -> SpringConstants {
        SpringConstants { normal: K, tangential: K, rolling: 0.1 * K, torsion: 0.1 * K }
    }

    struct Network {
        mass: Vec<Real>,
        inv_inertia: Vec<Real>,
        radius: Vec<Real>,
        motion: Motions,
        interactions: Vec<Interaction>,
    }

    impl Network {
        fn new(x: &[Vector], radius: Vec<Real>, motion: Vec<Motion>, springs: SpringConstants) -> Self {
            let mass: Vec<Real> = radius.iter().map(|&a| bead_mass(a)).collect();
            let inv_inertia = mass.iter().zip(&radius).map(|(m, a)| 1.0 / (0.4 * m * a * a)).collect();
            let mut interactions = Vec::new();
            for i in 0..x.len() {
                for j in i + 1..x.len() {
                    if (x[i] - x[j]).norm() <= (radius[i] + radius[j]) * (1.0 + 1e-9) {
                        let geometry = sphere_sphere(x[i], radius[i], x[j], radius[j]).unwrap();
                        interactions.push(Interaction { i, j: Some(j), springs, geometry });
                    }
                }
            }
            Self { mass, inv_inertia, radius, motion: Motions::from(motion), interactions }
        }

        fn stiffness(&self) -> NetworkStiffness {
            let spheres = Spheres {
                mass: &self.mass,
                inv_inertia: &self.inv_inertia,
                radius: &self.radius,
                motion: &self.motion,
            };
            let mut k = NetworkStiffness::mass_scaled(&spheres);
            self.interactions.iter().for_each(|i| k.add(i));
            k
        }
    }

    fn pair(springs: SpringConstants, axis: Vector) -> NetworkStiffness {
        let x = [Vector::zeros(), axis.normalize() * 2.0 * A];
        Network::new(&x, vec![A; 2], vec![Motion::Free; 2], springs).stiffness()
    }

    fn relative(a: Real, b: Real) -> Real {
        (a / b - 1.0).abs()
    }

    /// A touching pair of equal beads: the shear-rotation mode `omega^2 = 7 k_s/m` is the
    /// fastest of the bonded pair (the normal mode `2 k_n/m`, bending and torsion
    /// `k a^2/(4 I)` each), along any axis.
    #[test]
    fn bonded_pair_in_closed_form() {
        let m = bead_mass(A);
        for axis in [Vector::z(), Vector::new(1.0, -2.0, 0.5)] {
            assert!(relative(pair(bond(), axis).largest_eigenvalue().unwrap(), 7.0 * K / m) < 1e-12);
            let normal = SpringConstants { normal: K, ..SpringConstants::default() };
            assert!(relative(pair(normal, axis).largest_eigenvalue().unwrap(), 2.0 * K / m) < 1e-12);
            // Bending alone: relative rotation 2 theta, k_r a_ij rho (2 theta)^2/2 = I omega^2 theta^2.
            let bending = SpringConstants { rolling: K, ..SpringConstants::default() };
            let inertia = 0.4 * m * A * A;
            assert!(relative(pair(bending, axis).largest_eigenvalue().unwrap(), K * A * A / (2.0 * inertia)) < 1e-12);
        }
    }

    /// A spring beyond a float's range has no finite eigenvalue: `None`, never an infinite
    /// critical step.
    #[test]
    fn an_overflowing_spring_has_no_answer() {
        let springs = SpringConstants { normal: 1e308, tangential: 1e308, ..SpringConstants::default() };
        assert_eq!(pair(springs, Vector::z()).largest_eigenvalue(), None);
    }

    /// A bead bonded to a held one: the held bead drops out, the free one keeps its springs,
    /// shear and rotation `omega^2 = k_s (1/m + a^2/I) = 3.5 k_s/m`.
    #[test]
    fn held_partner_loads_its_free_neighbour() {
        let x = [Vector::zeros(), Vector::new(0.0, 0.0, 2.0 * A)];
        let springs = SpringConstants { tangential: K, ..SpringConstants::default() };
        let network = Network::new(&x, vec![A; 2], vec![Motion::Free, Motion::Fixed], springs);
        let k = network.stiffness();
        assert_eq!(k.dimension(), 6);
        assert!(relative(k.largest_eigenvalue().unwrap(), 3.5 * K / bead_mass(A)) < 1e-12);
    }

    /// A 4x4x4 bonded lattice of touching beads of random masses (so no symmetry helps), one
    /// held: the Krylov iteration's largest eigenvalue is the dense decomposition's, and both
    /// lie below the Gershgorin bound of the same springs.
    #[test]
    fn krylov_agrees_with_dense_on_a_lattice() {
        let side = 4;
        let mut seed = 1u64;
        let mut random = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as Real / (1u64 << 53) as Real
        };
        let x: Vec<Vector> = (0..side * side * side)
            .map(|k| {
                Vector::new((k % side) as Real, ((k / side) % side) as Real, (k / (side * side)) as Real) * 2.0 * A
            })
            .collect();
        let mut motion = vec![Motion::Free; x.len()];
        motion[0] = Motion::Fixed;
        let mut network = Network::new(&x, vec![A; x.len()], motion, bond());
        for (m, inv) in network.mass.iter_mut().zip(network.inv_inertia.iter_mut()) {
            *m *= 0.5 + random();
            *inv = 1.0 / (0.4 * *m * A * A);
        }
        let k = network.stiffness();
        assert!(k.dimension() > 64 && k.dimension() <= DENSE_DOF);
        let dense = k.dense_largest_eigenvalue().unwrap();
        let krylov = k.krylov_largest_eigenvalue().unwrap();
        assert!(relative(krylov, dense) < 1e-9, "krylov {krylov:e} dense {dense:e}");
        let spheres = Spheres {
            mass: &network.mass,
            inv_inertia: &network.inv_inertia,
            radius: &network.radius,
            motion: &network.motion,
        };
        let mut rows = crate::StabilityRows::new(x.len());
        network.interactions.iter().for_each(|i| rows.add(&spheres, i.i, i.j, &i.springs));
        let gershgorin = rows.critical_time_step(&spheres, 1, &SpringConstants::default());
        assert!(time_step_of(dense) > gershgorin);
    }
}
