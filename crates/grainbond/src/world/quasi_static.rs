//! Quasi-static loading (docs/model.md section 5, Quasi-static loading): the equilibrium of the
//! free particles under the prescribed motion of the driven ones, by Newton steps on the
//! tangent stiffness of the network, and the bonds' yield functions there.
//!
//! An increment of pseudo-duration `t` moves every driven particle by its velocity times `t`;
//! the displacements and rotations `u` of the free particles (six a particle) then solve
//! `F(u) + m g = 0`, `T(u) = 0`. Each iteration evaluates the forces of the engine's own laws
//! on a trial copy of the world moved by `u` from the last equilibrium: the springs stretched by
//! the motion as one nominal step of [`NOMINAL_STEP`] at velocity `u / NOMINAL_STEP`, the
//! dashpots at rest, every bond held whatever its yield function. It then corrects `u` by
//! `K du = R` with the out-of-balance force `R` and `K` the tangent stiffness of the network
//! ([`NetworkStiffness::tangent`], faer's sparse Cholesky), factorised again only where a
//! contact has closed or opened since it was built (a contact that opens a second time stays
//! in: at the edge it would flip at every iteration). Its sparsity pattern holds every pair of
//! particles within [`PATTERN_GAP`] of touching at the increment's start, so that a contact
//! closing changes the values only: faer's symbolic analysis of the pattern serves every
//! factorisation of the increment and of the next ones, as long as their patterns have the
//! same blocks (the pattern is a function of the state where an increment starts, so a run
//! resumed from a checkpoint factorises to the same bits). `K` leaves out the sliding of contacts
//! and the geometric stiffness of the preload, so the iteration is a modified Newton one: it
//! converges linearly, slowly where a sliding contact is the stiffest spring of a mode.
//!
//! The free particles that move are those a chain of intact bonds ties to a held or driven
//! particle; an increment holds the others where they are, and counts them: a fragment with no
//! bond to a grip has no equilibrium under gravity (it makes `K` singular), and a grain held by
//! contacts alone has soft modes (two touching neighbours on opposite sides let it spin about
//! their line, its contacts sliding) that no linear solve settles. Contacts still act on, and
//! stiffen, the bonded particles they touch, held ones counting as obstacles.
//!
//! Which bond breaks, and when, is the caller's ([`World::bond_yields`], [`World::break_bond`]):
//! the trial states never break one.

use super::{World, id_of};
use grainbond_bond::BondOutcome;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::{Anderson, Interaction, Motion, NetworkStiffness, Tangent, TangentPattern};
use grainbond_neighbor::linked_cell_pairs;
use std::collections::BTreeMap;

/// The nominal duration (s) of the step through which a trial state's springs stretch by its
/// displacement: any positive value gives the same springs; the dashpots read no velocity.
const NOMINAL_STEP: Real = 1.0;

/// How many past iterations the Anderson acceleration combines.
const ANDERSON_DEPTH: usize = 5;

/// The tangent's floor on every degree of freedom, relative to the stiffest spring.
const REGULARIZATION: Real = 1e-6;

/// The gap within which a pair of particles belongs to the tangent's sparsity pattern
/// (module docs), relative to the smallest radius: a contact that closes within an increment
/// was nearer than that at its start, or the pattern is widened for it.
pub const PATTERN_GAP: Real = 0.05;

/// How an equilibrium is sought.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuasiStaticSettings {
    /// Converged where every free particle's out-of-balance force, and its torque over its
    /// radius, is below `tolerance` times the force of the stiffest spring stretched by
    /// `length`.
    pub tolerance: Real,
    /// The length (m) that scales the tolerance: the largest grip travel of an increment.
    pub length: Real,
    /// Iterations after which the equilibrium counts as not found.
    pub max_iterations: usize,
}

/// An equilibrium found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuasiStaticSolve {
    /// Newton iterations it took (each one force evaluation and one solve).
    pub iterations: usize,
    /// The largest out-of-balance force left (N).
    pub residual: Real,
    /// Free particles held where they were because nothing tied them to a held one.
    pub held_loose: usize,
}

/// Why no equilibrium was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QuasiStaticError {
    /// The iterations did not bring the out-of-balance force below the tolerance (a particle
    /// sliding off with no equilibrium, or a network too nonlinear for the increment).
    #[error(
        "no equilibrium after {iterations} Newton iterations: particle {particle} is still out of balance by \
         {residual:.3e} N (tolerance {tolerance:.3e} N); a smaller increment, or more iterations, may find it"
    )]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The largest out-of-balance force left (N).
        residual: Real,
        /// The particle that carries it.
        particle: ParticleId,
        /// The tolerance (N).
        tolerance: Real,
    },
    /// The tangent stiffness is not positive definite (or not finite).
    #[error(
        "the tangent stiffness of the network ({dof} degrees of freedom) is not positive definite: a group of \
         particles can move without loading a spring"
    )]
    Singular {
        /// Degrees of freedom of the network.
        dof: usize,
    },
}

/// An intact bond's yield function at the present state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondYield {
    /// The bond's index in the store (valid until the next force evaluation).
    pub index: usize,
    /// The ids of its particles, the smaller first.
    pub ids: (ParticleId, ParticleId),
    /// Its yield function `g` (negative: inside the surface).
    pub g: Real,
}

/// The network linearised about one state: its tangent stiffness, factorised, the tolerance it
/// gives, and the interactions it was built on.
struct Linearised {
    stiffness: NetworkStiffness,
    /// Where `stiffness` lies, with the pairs near enough to touch within the increment.
    pattern: TangentPattern,
    /// `None` without degrees of freedom.
    solver: Option<Tangent>,
    /// The largest out-of-balance force accepted (N).
    tolerance: Real,
    interactions: Vec<Interaction>,
    /// The interactions' particles, in increasing order.
    touching: Vec<Key>,
    /// How often each contact has opened since the increment began.
    openings: BTreeMap<Key, u32>,
}

/// An interaction by its particles (`None`: a wall).
type Key = (usize, Option<usize>);

fn key(s: &Interaction) -> Key {
    (s.i, s.j)
}

impl Linearised {
    /// The tangent of `world` over the particles that are `moving`, in the pattern of its
    /// near pairs, or in `kept` where that has the same blocks.
    fn of(
        world: &World,
        moving: &[bool],
        settings: &QuasiStaticSettings,
        kept: Option<TangentPattern>,
    ) -> Result<Self, QuasiStaticError> {
        let near = world.near_pairs();
        Self::over(world, world.interactions(), moving, settings, |stiffness| {
            let fresh = TangentPattern::new(stiffness, &near);
            kept.filter(|kept| kept.has_blocks_of(&fresh)).unwrap_or(fresh)
        })
    }

    /// The tangent that follows the network to `interactions` in `world` (and true), or `self`
    /// (and false) where they are those it was built on: contacts that closed come in, those that opened go out,
    /// unless they have opened twice already (a contact at the edge would flip in and out at
    /// every iteration; kept in, it only makes the tangent stiffer than the network).
    fn follow(
        mut self,
        world: &World,
        mut interactions: Vec<Interaction>,
        moving: &[bool],
        settings: &QuasiStaticSettings,
    ) -> Result<(Self, bool), QuasiStaticError> {
        let mut now: Vec<Key> = interactions.iter().map(key).collect();
        now.sort();
        let is_now = |key: &Key| now.binary_search(key).is_ok();
        let closed = now.iter().any(|key| self.touching.binary_search(key).is_err());
        let opened = self.touching.iter().any(|key| !is_now(key) && self.openings.get(key).is_none_or(|&n| n < 2));
        if !closed && !opened {
            return Ok((self, false));
        }
        for s in std::mem::take(&mut self.interactions).into_iter().filter(|s| !is_now(&key(s))) {
            let openings = self.openings.entry(key(&s)).or_insert(0);
            *openings += 1;
            if *openings >= 2 {
                interactions.push(s);
            }
        }
        let openings = std::mem::take(&mut self.openings);
        Ok((Self { openings, ..Self::over(world, interactions, moving, settings, |_| self.pattern)? }, true))
    }

    /// The tangent of `interactions` over the particles that are `moving`, laid out in the
    /// pattern `pattern_of` gives for its stiffness.
    fn over(
        world: &World,
        interactions: Vec<Interaction>,
        moving: &[bool],
        settings: &QuasiStaticSettings,
        pattern_of: impl FnOnce(&NetworkStiffness) -> TangentPattern,
    ) -> Result<Self, QuasiStaticError> {
        let mut stiffness = NetworkStiffness::tangent(moving);
        interactions.iter().for_each(|s| stiffness.add(s));
        let stiffest = interactions.iter().map(|s| s.springs.normal.max(s.springs.tangential)).fold(0.0, Real::max);
        // A sphere between two neighbours on opposite sides turns about their line against
        // nothing but its bonds' torsion, or freely between contacts without rolling friction:
        // the tangent gets a floor of a millionth of the stiffest spring (for a rotation, over
        // the radius squared) on every degree of freedom, which keeps it no softer than the
        // network and the equilibrium as it is.
        for i in (0..moving.len()).filter(|&i| moving[i]) {
            let floor = REGULARIZATION * stiffest;
            stiffness.add_to_diagonal(i, floor, floor * world.particles.radius[i].powi(2));
        }
        // The floor lies on the diagonal blocks, which every pattern holds.
        let mut pattern = pattern_of(&stiffness);
        let dof = stiffness.dimension();
        let solver = match dof {
            0 => None,
            _ => Some(Tangent::factorize_in(&stiffness, &mut pattern).ok_or(QuasiStaticError::Singular { dof })?),
        };
        let tolerance = settings.tolerance * stiffest * settings.length;
        let mut touching: Vec<Key> = interactions.iter().map(key).collect();
        touching.sort();
        Ok(Self { stiffness, pattern, solver, tolerance, interactions, touching, openings: BTreeMap::new() })
    }
}

impl World {
    /// Moves every driven particle by its velocity times `duration` (s) and finds the
    /// equilibrium of the free ones (module docs); on success the world is there, at rest,
    /// `duration` later, every bond intact that was. Free particles that nothing ties to a held
    /// or driven one are held first. On error the world is as it was but for those.
    pub fn quasi_static_increment(
        &mut self,
        duration: Real,
        settings: &QuasiStaticSettings,
    ) -> Result<QuasiStaticSolve, QuasiStaticError> {
        self.finish_kick();
        let held_loose = self.hold_loose_particles();
        let moving: Vec<bool> = self.particles.motion.iter().map(|m| *m == Motion::Free).collect();
        let kept = self.tangent_pattern.take();
        let mut tangent = Linearised::of(self, &moving, settings, kept)?;
        let mut u = vec![0.0; tangent.stiffness.dimension()];
        let mut worst = (Real::INFINITY, 0);
        let mut anderson = Anderson::new(ANDERSON_DEPTH);
        for iteration in 0..=settings.max_iterations {
            let trial = self.trial(duration, &u, &tangent.stiffness);
            let (residual, largest, at) = trial.out_of_balance(&tangent.stiffness);
            worst = (largest, at);
            if largest <= tangent.tolerance {
                *self = trial;
                self.tangent_pattern = Some(tangent.pattern);
                self.come_to_rest(duration);
                return Ok(QuasiStaticSolve { iterations: iteration, residual: largest, held_loose });
            }
            let followed = tangent.follow(&trial, trial.interactions(), &moving, settings)?;
            if followed.1 {
                anderson.reset();
            }
            tangent = followed.0;
            if let Some(solver) = &tangent.solver {
                u = anderson.next(&u, &solver.solve(&residual));
            }
        }
        Err(QuasiStaticError::NotConverged {
            iterations: settings.max_iterations,
            residual: worst.0,
            particle: id_of(&self.ids, worst.1),
            tolerance: tangent.tolerance,
        })
    }

    /// The pairs of particles within [`PATTERN_GAP`] of touching.
    fn near_pairs(&self) -> Vec<(usize, usize)> {
        let p = &self.particles;
        let gap = PATTERN_GAP * p.radius.iter().copied().fold(Real::INFINITY, Real::min);
        let mut pairs = Vec::new();
        linked_cell_pairs(&p.position, &p.radius, gap, &mut pairs);
        pairs.into_iter().map(|[i, j]| (i as usize, j as usize)).collect()
    }

    /// The yield function of every intact bond at the present state, in store order.
    pub fn bond_yields(&self) -> Vec<BondYield> {
        let Some(bonds) = &self.bonds else {
            return Vec::new();
        };
        (0..bonds.store.len())
            .filter(|&k| !bonds.store.is_broken(k))
            .filter_map(|k| {
                let outcome = self.bond_outcome_now(k)?;
                let g = match outcome {
                    BondOutcome::Intact(forces) => forces.g,
                    BondOutcome::Broken(breakage) => breakage.g,
                };
                let (i, j) = bonds.store.pair(k);
                let (a, b) = (id_of(&self.ids, i as usize), id_of(&self.ids, j as usize));
                Some(BondYield { index: k, ids: (a.min(b), a.max(b)), g })
            })
            .collect()
    }

    /// Breaks the intact bond `index` of the store if its yield function has reached zero at
    /// the present state, logging it as a step would; says whether it did.
    pub fn break_bond(&mut self, index: usize) -> bool {
        let Some(BondOutcome::Broken(breakage)) = self.bond_outcome_now(index) else {
            return false;
        };
        self.record_breaks(&[(index, breakage)]);
        self.refresh_pairs();
        true
    }

    /// A copy of the world moved by `u` (the free particles' degrees of freedom in
    /// `stiffness`) and the driven ones by their velocity over `duration`, its forces evaluated
    /// with every bond held.
    fn trial(&self, duration: Real, u: &[Real], stiffness: &NetworkStiffness) -> World {
        let mut w = self.clone();
        w.holding_bonds = true;
        let p = &mut w.particles;
        for i in 0..p.len() {
            let (moved, turned) = match (stiffness.first_dof(i), p.motion[i].prescribed_velocity()) {
                (Some(f), _) => (Vector::new(u[f], u[f + 1], u[f + 2]), Vector::new(u[f + 3], u[f + 4], u[f + 5])),
                (None, Some(velocity)) => (velocity * duration, Vector::zeros()),
                (None, None) => (Vector::zeros(), Vector::zeros()),
            };
            p.position[i] += moved;
            p.velocity[i] = moved / NOMINAL_STEP;
            p.spin[i] = turned / NOMINAL_STEP;
        }
        w.predicted_velocity.fill(Vector::zeros());
        w.predicted_spin.fill(Vector::zeros());
        w.update_neighbors(None);
        w.particles.force.fill(Vector::zeros());
        w.particles.torque.fill(Vector::zeros());
        w.compute_forces(NOMINAL_STEP);
        w
    }

    /// The out-of-balance force and torque of every free particle in `stiffness` (one entry a
    /// degree of freedom), the largest of their norms (a torque over its particle's radius)
    /// and the particle that has it.
    fn out_of_balance(&self, stiffness: &NetworkStiffness) -> (Vec<Real>, Real, usize) {
        let (p, g) = (&self.particles, self.applied_gravity());
        let mut residual = vec![0.0; stiffness.dimension()];
        let mut worst = (0.0, 0);
        for i in 0..p.len() {
            let Some(f) = stiffness.first_dof(i) else { continue };
            let force = p.force[i] + p.mass[i] * g;
            residual[f..f + 3].copy_from_slice(force.as_slice());
            residual[f + 3..f + 6].copy_from_slice(p.torque[i].as_slice());
            let size = force.norm().max(p.torque[i].norm() / p.radius[i]);
            // A non-finite force is the worst of all.
            if size > worst.0 || size.is_nan() {
                worst = (size, i);
            }
        }
        (residual, worst.0, worst.1)
    }

    /// After an equilibrium: bonds may break again, the free particles are at rest, the driven
    /// ones at their velocity, and the clock `duration` on.
    fn come_to_rest(&mut self, duration: Real) {
        self.holding_bonds = false;
        let p = &mut self.particles;
        for i in 0..p.len() {
            p.velocity[i] = p.motion[i].prescribed_velocity().unwrap_or(Vector::zeros());
            p.spin[i] = Vector::zeros();
        }
        self.predicted_velocity.clone_from(&p.velocity);
        self.predicted_spin.fill(Vector::zeros());
        self.time += duration;
    }

    /// Holds every free particle that no chain of intact bonds ties to a held or driven
    /// particle; returns how many.
    fn hold_loose_particles(&mut self) -> usize {
        let parts = self.bonded_parts();
        let n = self.particles.len();
        let mut anchored = vec![false; n];
        for i in (0..n).filter(|&i| self.particles.motion[i] != Motion::Free) {
            anchored[parts[i]] = true;
        }
        let loose: Vec<usize> =
            (0..n).filter(|&i| self.particles.motion[i] == Motion::Free && !anchored[parts[i]]).collect();
        for &i in &loose {
            self.particles.motion.set(i, Motion::Fixed);
            self.particles.velocity[i] = Vector::zeros();
            self.particles.spin[i] = Vector::zeros();
        }
        loose.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_scene::Scene;

    /// A pair, the lower bead held, the upper free, no gravity: bonded, or pressed 1 um into a
    /// contact.
    fn pair(bonded: bool) -> World {
        let text = r#"Scene(
            name: "pair",
            materials: { "glass": (density: 2600.0, contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3),
                bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
                    thresholds: FromStrength(strength: 0.42, d_mean: 0.004)))) },
            particles: [Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass"),
                (position: (0.0, 0.0, POSITION), radius: 0.002, material: "glass")])],
            gravity: (0.0, 0.0, 0.0),
            time_step: Fixed(1e-7),
            stages: [BOND Assign((group: "base", select: Ids([0]), motion: Some(Fixed)))],
            output: (final_checkpoint: false, plot: false),
        )"#;
        let text = text.replace("POSITION", if bonded { "0.004" } else { "0.003999" });
        let text = text.replace("BOND", if bonded { r#"Bond((material: "glass", tolerance: 1e-9)),"# } else { "" });
        let scene = Scene::from_ron(&text, "pair.ron").unwrap();
        crate::run_scene(&scene, None).unwrap().world
    }

    /// The tangent is the derivative of the forces: each column of `K` is minus the change of
    /// the out-of-balance force a small move of its degree of freedom makes.
    #[test]
    fn the_tangent_is_the_derivative_of_the_forces() {
        for bonded in [true, false] {
            tangent_is_derivative(pair(bonded));
        }
    }

    fn tangent_is_derivative(world: World) {
        let moving: Vec<bool> = world.particles.motion.iter().map(|m| *m == Motion::Free).collect();
        let mut stiffness = NetworkStiffness::tangent(&moving);
        world.interactions().iter().for_each(|s| stiffness.add(s));
        let k = stiffness.matrix().to_dense();
        let (r0, _, _) = world.trial(0.0, &[0.0; 6], &stiffness).out_of_balance(&stiffness);
        for dof in 0..6 {
            let step = if dof < 3 { 1e-10 } else { 1e-8 };
            let mut u = [0.0; 6];
            u[dof] = step;
            let (r, _, _) = world.trial(0.0, &u, &stiffness).out_of_balance(&stiffness);
            for row in 0..6 {
                let derivative = -(r[row] - r0[row]) / step;
                let scale = k[(row, row)].abs().max(k[(dof, dof)].abs());
                assert!(
                    (derivative - k[(row, dof)]).abs() <= 1e-3 * scale,
                    "K[{row}][{dof}] = {:e}, the forces' derivative {derivative:e}",
                    k[(row, dof)]
                );
            }
        }
    }
}
