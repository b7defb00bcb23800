//! Advancing the bonds by one step: the one bond of [`BondStore::interact`], every bond of
//! [`BondStore::interact_all`], and the runs of the store ([`BondSlice`]) a driver advances on
//! threads of its own, all reading what a [`BondPass`] holds.

use super::BondStore;
use crate::kernel::{Block, advance_block};
#[cfg(doc)]
use crate::law::bond_interaction;
use crate::law::{BondOutcome, Breakage, bond_interaction_over_step};
use crate::material::{BondMaterial, BondParameters};
use crate::thresholds::Thresholds;
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Bodies, PairForces, PairGeometry, PairKinematics};
use std::ops::Range;

/// Bonds listed at a time by [`BondStore::interact_all`].
const LISTED_CHUNK: usize = 64;

impl BondStore {
    /// Advances intact bond `k` by one step of the bond law, stores its springs and, if it
    /// breaks, marks it broken (see [`bond_interaction`]).
    pub fn interact(
        &mut self,
        k: usize,
        geometry: &PairGeometry,
        kinematics: &PairKinematics,
        params: &BondParameters,
        dt: Real,
    ) -> BondOutcome {
        self.interact_over_step(k, geometry, kinematics, kinematics, params, dt)
    }

    /// [`interact`](Self::interact) with the pair's motion over the step (`drift`, stretches
    /// the springs) told apart from its velocity at the end (`current`, drives the dashpots),
    /// see [`bond_interaction_over_step`].
    pub fn interact_over_step(
        &mut self,
        k: usize,
        geometry: &PairGeometry,
        drift: &PairKinematics,
        current: &PairKinematics,
        params: &BondParameters,
        dt: Real,
    ) -> BondOutcome {
        debug_assert!(!self.is_broken(k), "bond {k} has already broken");
        let mut state = self.state(k);
        let outcome = bond_interaction_over_step(geometry, drift, current, params, &mut state, dt);
        match outcome {
            BondOutcome::Intact(_) => {
                let c = &mut self.columns;
                c.xi_s[k] = state.xi_s;
                c.xi_r[k] = state.xi_r;
                c.xi_o[k] = state.xi_o;
                c.damage[k] = state.damage;
            }
            BondOutcome::Broken(breakage) => self.mark_broken(k, breakage.mode),
        }
        outcome
    }

    /// Advances every intact bond by one step of the law of `material` (read under `reading`),
    /// four at a time where they are intact (bitwise the scalar law, AVX2 when the processor
    /// has it): `bodies` gives the pairs' positions, radii and motion over the step. `out[k]`
    /// gets bond `k`'s [`PairForces`]. Returns the bonds that broke at this step,
    /// `(k, breakage)` in index order, and marks them (the list allocates only on a step where
    /// a bond breaks). The pass runs on the calling thread: a driver that spreads it over
    /// threads advances disjoint parts of the store through [`BondStore::slice_mut`] and
    /// [`BondSlice::split_at`], with the same results bit for bit.
    pub fn interact_all(
        &mut self,
        bodies: &Bodies,
        material: &BondMaterial,
        reading: StiffnessReading,
        dt: Real,
        out: &mut Vec<PairForces>,
    ) -> Vec<(usize, Breakage)> {
        out.resize(self.len(), PairForces::default());
        let pass = BondPass { bodies: *bodies, material, reading, dt, hold: false };
        let broke = advance_in_order(self.slice_mut(), &pass, out);
        for (k, breakage) in &broke {
            self.mark_broken(*k, breakage.mode);
        }
        broke
    }

    /// All bonds, lent for a pass that advances them part by part ([`BondSlice`]). A bond that
    /// breaks in such a pass is reported, not marked: the caller marks it with
    /// [`BondStore::mark_broken`] once the pass is over.
    pub fn slice_mut(&mut self) -> BondSlice<'_> {
        let c = &mut self.columns;
        BondSlice {
            start: 0,
            i: &c.i,
            j: &c.j,
            delta_0: &c.delta_0,
            thresholds: &c.thresholds,
            broken: &c.broken,
            xi_s: &mut c.xi_s,
            xi_r: &mut c.xi_r,
            xi_o: &mut c.xi_o,
            damage: &mut c.damage,
        }
    }
}

/// What the law of every bond of a pass reads: the bodies, the material and the step.
#[derive(Clone, Copy)]
pub struct BondPass<'a> {
    /// Positions, radii and the motion over the step of every body.
    pub bodies: Bodies<'a>,
    /// The material of every bond.
    pub material: &'a BondMaterial,
    /// How its stiffness constants are read.
    pub reading: StiffnessReading,
    /// The step (s); zero evaluates the forces without advancing the springs.
    pub dt: Real,
    /// Whether every bond holds whatever its yield function says (the trial states of a
    /// quasi-static solve, which decides itself which bond breaks); a pass breaks bonds where
    /// this is false.
    pub hold: bool,
}

/// A run of consecutive bonds of a [`BondStore`], lent to advance them: disjoint runs
/// ([`BondSlice::split_at`]) advance on different threads, each part in any order of calls,
/// with bitwise the results of [`BondStore::interact_all`]. Indices are the store's.
///
/// ```
/// use grainbond_bond::{BondMaterial, BondPass, BondState, BondStore, Thresholds};
/// use grainbond_contact::StiffnessReading;
/// use grainbond_geom::math::Vector;
/// use grainbond_geom::{Bodies, PairForces};
///
/// // A chain of three beads, 4 mm apart, its two bonds stretched by 1 um.
/// let position: Vec<Vector> = (0..3).map(|i| Vector::new(i as f64 * 4.001e-3, 0.0, 0.0)).collect();
/// let radius = [2e-3; 3];
/// let still = [Vector::zeros(); 3];
/// let bodies = Bodies {
///     position: &position, radius: &radius,
///     drift_velocity: &still, drift_spin: &still, velocity: &still, spin: &still,
/// };
/// let thresholds = Thresholds { c_n: 1.0, c_s: 1.0, c_r: 1.0, c_o: 1.0 };
/// let mut store = BondStore::from_pairs([(0, 1, BondState::new(0.0, thresholds)), (1, 2, BondState::new(0.0, thresholds))]).unwrap();
/// let material = BondMaterial::default();
/// let pass = BondPass { bodies, material: &material, reading: StiffnessReading::Scaled, dt: 1e-7, hold: false };
/// let (mut first, mut second) = store.slice_mut().split_at(1);
/// let mut out = [PairForces::default(); 1];
/// assert!(first.advance(&[0], &pass, &mut out).is_empty());
/// assert!(out[0].force_i.x > 0.0, "the stretched bond pulls bead 0 towards bead 1");
/// assert!(second.advance(&[1], &pass, &mut out).is_empty());
/// assert!(out[0].force_i.x > 0.0, "and bead 1 towards bead 2");
/// ```
pub struct BondSlice<'a> {
    start: usize,
    i: &'a [u32],
    j: &'a [u32],
    delta_0: &'a [Real],
    thresholds: &'a [Thresholds],
    broken: &'a [bool],
    xi_s: &'a mut [Vector],
    xi_r: &'a mut [Vector],
    xi_o: &'a mut [Vector],
    damage: &'a mut [Real],
}

impl<'a> BondSlice<'a> {
    /// The store index of its first bond.
    pub fn start(&self) -> usize {
        self.start
    }

    /// Its bonds' indices in the store.
    pub fn range(&self) -> Range<usize> {
        self.start..self.start + self.i.len()
    }

    /// The pair `(i, j)` of bond `k` (a store index within [`BondSlice::range`]).
    #[inline(always)]
    pub fn pair(&self, k: usize) -> (u32, u32) {
        (self.i[k - self.start], self.j[k - self.start])
    }

    /// Cuts it before bond `k` (a store index within [`BondSlice::range`] or its end).
    pub fn split_at(self, k: usize) -> (BondSlice<'a>, BondSlice<'a>) {
        let at = k - self.start;
        let (i, i_after) = self.i.split_at(at);
        let (j, j_after) = self.j.split_at(at);
        let (delta_0, delta_0_after) = self.delta_0.split_at(at);
        let (thresholds, thresholds_after) = self.thresholds.split_at(at);
        let (broken, broken_after) = self.broken.split_at(at);
        let (xi_s, xi_s_after) = self.xi_s.split_at_mut(at);
        let (xi_r, xi_r_after) = self.xi_r.split_at_mut(at);
        let (xi_o, xi_o_after) = self.xi_o.split_at_mut(at);
        let (damage, damage_after) = self.damage.split_at_mut(at);
        (
            BondSlice { start: self.start, i, j, delta_0, thresholds, broken, xi_s, xi_r, xi_o, damage },
            BondSlice {
                start: k,
                i: i_after,
                j: j_after,
                delta_0: delta_0_after,
                thresholds: thresholds_after,
                broken: broken_after,
                xi_s: xi_s_after,
                xi_r: xi_r_after,
                xi_o: xi_o_after,
                damage: damage_after,
            },
        )
    }

    /// Advances by one step every intact bond of `listed` (store indices within
    /// [`BondSlice::range`]), writing bond `listed[m]`'s forces into `out[m]` (zero for a marked
    /// bond). Returns the bonds that broke, `(k, breakage)` in the order listed; the caller
    /// marks them ([`BondStore::mark_broken`]). Panics on an index outside the slice.
    pub fn advance(&mut self, listed: &[u32], pass: &BondPass, out: &mut [PairForces]) -> Vec<(usize, Breakage)> {
        assert_eq!(out.len(), listed.len(), "one output slot a bond");
        let block = Block {
            first: self.start,
            i: self.i,
            j: self.j,
            delta_0: self.delta_0,
            thresholds: self.thresholds,
            broken: self.broken,
            xi_s: self.xi_s,
            xi_r: self.xi_r,
            xi_o: self.xi_o,
            damage: self.damage,
            listed,
            out,
            broke: Vec::new(),
        };
        let mut broke = advance_block(pass, block);
        broke.iter_mut().for_each(|(k, _)| *k += self.start);
        broke
    }
}

/// Advances every bond of `slice` into `out` (its slots), [`LISTED_CHUNK`] bonds at a time;
/// the breakages come back in index order.
fn advance_in_order(mut slice: BondSlice, pass: &BondPass, out: &mut [PairForces]) -> Vec<(usize, Breakage)> {
    let mut broke = Vec::new();
    for (first, out) in slice.range().step_by(LISTED_CHUNK).zip(out.chunks_mut(LISTED_CHUNK)) {
        let listed: [u32; LISTED_CHUNK] = std::array::from_fn(|m| (first + m) as u32);
        broke.extend(slice.advance(&listed[..out.len()], pass, out));
    }
    broke
}
