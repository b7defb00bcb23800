//! Storage of all bonds of a scene, built for the force loop.
//!
//! A structure of arrays (one column per field) kept sorted by `(i, j)` with `i < j`, the
//! order of the neighbour lists, so the driver visits bonds and contacts together with one
//! sorted merge and never looks a bond up in a tree or a hash. A bond that breaks is only
//! marked (O(1)); marked bonds stay in place, skipped through [`BondStore::is_broken`], until
//! [`BondStore::compact`] removes them all in one order-keeping pass, which it does once they
//! make up a sixteenth of the store, so each removal costs O(1) amortised.

use crate::criterion::FailureMode;
use crate::kernel::{Block, advance_block};
#[cfg(doc)]
use crate::law::bond_interaction;
use crate::law::{BondOutcome, Breakage, bond_interaction_over_step};
use crate::material::{BondMaterial, BondParameters};
use crate::state::BondState;
use crate::thresholds::Thresholds;
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Bodies, PairForces, PairGeometry, PairKinematics};
use serde::{Deserialize, Serialize, Serializer};
use std::ops::Range;

/// Bonds listed at a time by [`BondStore::interact_all`].
const LISTED_CHUNK: usize = 64;

/// How many bonds have broken in each mode since creation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrokenCounts {
    /// Bonds broken in tension.
    pub tension: u64,
    /// Bonds broken in shear.
    pub shear: u64,
    /// Bonds broken in bending.
    pub bending: u64,
    /// Bonds broken in torsion.
    pub torsion: u64,
}

impl BrokenCounts {
    /// The count of bonds broken in `mode`.
    pub fn get(&self, mode: FailureMode) -> u64 {
        match mode {
            FailureMode::Tension => self.tension,
            FailureMode::Shear => self.shear,
            FailureMode::Bending => self.bending,
            FailureMode::Torsion => self.torsion,
        }
    }

    /// All broken bonds.
    pub fn total(&self) -> u64 {
        self.tension + self.shear + self.bending + self.torsion
    }

    fn record(&mut self, mode: FailureMode) {
        let count = match mode {
            FailureMode::Tension => &mut self.tension,
            FailureMode::Shear => &mut self.shear,
            FailureMode::Bending => &mut self.bending,
            FailureMode::Torsion => &mut self.torsion,
        };
        *count += 1;
    }
}

/// Runs `$op` once for every per-bond column of the [`Columns`] `$c`, bound to `$column`
/// (`&mut Vec<_>`): the one list of them for whole-store operations (reserve, compaction), so
/// a column added to the struct is added to those in one place.
macro_rules! each_column {
    ($c:expr, |$column:ident| $op:expr) => {
        each_column!(@ $c, $column, $op, i j delta_0 xi_s xi_r xi_o thresholds broken)
    };
    (@ $c:expr, $column:ident, $op:expr, $($field:ident)*) => {{
        let c: &mut Columns = $c;
        $({
            let $column = &mut c.$field;
            $op;
        })*
    }};
}

/// The columns of the store, as they are serialised.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Columns {
    i: Vec<u32>,
    j: Vec<u32>,
    delta_0: Vec<Real>,
    xi_s: Vec<Vector>,
    xi_r: Vec<Vector>,
    xi_o: Vec<Vector>,
    thresholds: Vec<Thresholds>,
    broken: Vec<bool>,
    broken_counts: BrokenCounts,
}

/// All bonds of a scene (see [`crate::store`] for the layout). Serialises its whole state,
/// marked bonds and counts included, so a checkpoint restores it exactly; deserialising checks
/// the order and the column lengths.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(try_from = "Columns")]
pub struct BondStore {
    columns: Columns,
    /// Number of marked (broken, not yet removed) bonds.
    pending: usize,
}

impl Serialize for BondStore {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.columns.serialize(serializer)
    }
}

/// A bond store that does not hold together: which bond, and why.
#[derive(Clone, Debug, PartialEq)]
pub enum StoreError {
    /// A column of another length than `i`'s.
    ColumnLength {
        /// The column.
        column: &'static str,
        /// Its entries.
        len: usize,
        /// The entries of `i`.
        expected: usize,
    },
    /// A pair `(i, j)` without `i < j`.
    Unordered {
        /// The pair.
        pair: (u32, u32),
    },
    /// A pair that does not come strictly after the one before it.
    OutOfOrder {
        /// The pair.
        pair: (u32, u32),
        /// The pair before it.
        after: (u32, u32),
    },
    /// A bond naming a particle beyond those it bonds.
    ParticleBeyond {
        /// The bond's index.
        bond: usize,
        /// Its pair.
        pair: (u32, u32),
        /// The number of particles.
        particles: usize,
    },
    /// A bond whose reference overlap or springs are not finite.
    NotFinite {
        /// The bond's index.
        bond: usize,
    },
    /// A bond with a threshold that is not positive.
    Thresholds {
        /// The bond's index.
        bond: usize,
        /// Its thresholds.
        thresholds: Thresholds,
    },
}

impl std::fmt::Display for StoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ColumnLength { column, len, expected } => {
                write!(f, "`{column}` has {len} entries, `i` has {expected}")
            }
            Self::Unordered { pair: (i, j) } => write!(f, "bond ({i}, {j}) must have i < j"),
            Self::OutOfOrder { pair: (i, j), after: (a, b) } => write!(f, "bond ({i}, {j}) must come after ({a}, {b})"),
            Self::ParticleBeyond { bond, pair: (i, j), particles } => {
                write!(f, "bond {bond} ({i}, {j}) names a particle beyond the {particles}")
            }
            Self::NotFinite { bond } => write!(f, "bond {bond}: its springs are not finite"),
            Self::Thresholds { bond, thresholds } => {
                write!(f, "bond {bond}: its thresholds {thresholds:?} are not all positive")
            }
        }
    }
}

impl std::error::Error for StoreError {}

/// For the callers that gather refusals as text (a checkpoint's).
impl From<StoreError> for String {
    fn from(error: StoreError) -> Self {
        error.to_string()
    }
}

impl TryFrom<Columns> for BondStore {
    type Error = StoreError;

    fn try_from(columns: Columns) -> Result<Self, StoreError> {
        let n = columns.i.len();
        let lengths = [
            ("j", columns.j.len()),
            ("delta_0", columns.delta_0.len()),
            ("xi_s", columns.xi_s.len()),
            ("xi_r", columns.xi_r.len()),
            ("xi_o", columns.xi_o.len()),
            ("thresholds", columns.thresholds.len()),
            ("broken", columns.broken.len()),
        ];
        if let Some(&(column, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return Err(StoreError::ColumnLength { column, len, expected: n });
        }
        for k in 0..n {
            let previous = k.checked_sub(1).map(|p| (columns.i[p], columns.j[p]));
            check_order(previous, columns.i[k], columns.j[k])?;
        }
        let pending = columns.broken.iter().filter(|b| **b).count();
        Ok(Self { columns, pending })
    }
}

/// Checks that `(i, j)` has `i < j` and comes strictly after `previous`.
fn check_order(previous: Option<(u32, u32)>, i: u32, j: u32) -> Result<(), StoreError> {
    if i >= j {
        return Err(StoreError::Unordered { pair: (i, j) });
    }
    match previous {
        Some(last) if last >= (i, j) => Err(StoreError::OutOfOrder { pair: (i, j), after: last }),
        _ => Ok(()),
    }
}

impl BondStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Checks a store read from a file against the `particles` it bonds: every index below
    /// that count, every state finite (a threshold may be `+inf`, a mode that never breaks,
    /// but not zero, negative or NaN).
    pub fn check(&self, particles: usize) -> Result<(), StoreError> {
        let c = &self.columns;
        for k in 0..c.i.len() {
            if c.j[k] as usize >= particles {
                return Err(StoreError::ParticleBeyond { bond: k, pair: (c.i[k], c.j[k]), particles });
            }
            let finite = |v: &Vector| v.iter().all(|x| x.is_finite());
            if !(c.delta_0[k].is_finite() && finite(&c.xi_s[k]) && finite(&c.xi_r[k]) && finite(&c.xi_o[k])) {
                return Err(StoreError::NotFinite { bond: k });
            }
            let t = &c.thresholds[k];
            if ![t.c_n, t.c_s, t.c_r, t.c_o].iter().all(|&x| x > 0.0) {
                return Err(StoreError::Thresholds { bond: k, thresholds: *t });
            }
        }
        Ok(())
    }

    /// A store of the bonds `(i, j, state)`, given in strictly increasing `(i, j)` with
    /// `i < j`; fails on the first pair out of order.
    pub fn from_pairs(bonds: impl IntoIterator<Item = (u32, u32, BondState)>) -> Result<Self, StoreError> {
        let bonds = bonds.into_iter();
        let mut store = Self::new();
        store.reserve(bonds.size_hint().0);
        for (i, j, state) in bonds {
            store.push(i, j, state)?;
        }
        Ok(store)
    }

    /// Room for `additional` more bonds in every column (a store built at once is then exactly
    /// as large as it needs).
    pub fn reserve(&mut self, additional: usize) {
        each_column!(&mut self.columns, |column| column.reserve_exact(additional));
    }

    /// Appends the bond `(i, j)`, which must have `i < j` and come after the last bond.
    pub fn push(&mut self, i: u32, j: u32, state: BondState) -> Result<(), StoreError> {
        let c = &mut self.columns;
        let last = c.i.last().copied().zip(c.j.last().copied());
        check_order(last, i, j)?;
        c.i.push(i);
        c.j.push(j);
        c.delta_0.push(state.delta_0);
        c.xi_s.push(state.xi_s);
        c.xi_r.push(state.xi_r);
        c.xi_o.push(state.xi_o);
        c.thresholds.push(state.thresholds);
        c.broken.push(false);
        Ok(())
    }

    /// Number of stored bonds, marked ones included (the range of bond indices `k`).
    pub fn len(&self) -> usize {
        self.columns.i.len()
    }

    /// True when no bond is stored.
    pub fn is_empty(&self) -> bool {
        self.columns.i.is_empty()
    }

    /// Number of intact bonds.
    pub fn intact(&self) -> usize {
        self.len() - self.pending
    }

    /// How many bonds have broken in each mode.
    pub fn broken_counts(&self) -> BrokenCounts {
        self.columns.broken_counts
    }

    /// The first particle of every bond, sorted (with [`j`](Self::j), the sorted pair list).
    pub fn i(&self) -> &[u32] {
        &self.columns.i
    }

    /// The second particle of every bond.
    pub fn j(&self) -> &[u32] {
        &self.columns.j
    }

    /// The pair `(i, j)` of bond `k`.
    pub fn pair(&self, k: usize) -> (u32, u32) {
        (self.columns.i[k], self.columns.j[k])
    }

    /// True when bond `k` has broken and waits for removal: skip it.
    pub fn is_broken(&self, k: usize) -> bool {
        self.columns.broken[k]
    }

    /// The state of bond `k`.
    pub fn state(&self, k: usize) -> BondState {
        let c = &self.columns;
        BondState {
            delta_0: c.delta_0[k],
            xi_s: c.xi_s[k],
            xi_r: c.xi_r[k],
            xi_o: c.xi_o[k],
            thresholds: c.thresholds[k],
        }
    }

    /// The index of the bond `(i, j)`, marked or not, by binary search: for diagnostics and
    /// tests, not for the force loop (which merges sorted lists).
    pub fn find(&self, i: u32, j: u32) -> Option<usize> {
        let c = &self.columns;
        let start = c.i.partition_point(|&x| x < i);
        let end = start + c.i[start..].partition_point(|&x| x == i);
        c.j[start..end].binary_search(&j).ok().map(|offset| start + offset)
    }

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
        let pass = BondPass { bodies: *bodies, material, reading, dt };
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
        }
    }

    /// Gives every bond the particles' new indices after the particles were reordered:
    /// particle `x` is now `new_index[x]`. A bond whose two particles swap order is turned
    /// round: `i` and `j` trade places, which reverses its normal and relative motion, so the
    /// shear and torsion springs change sign (`xi_s`, `xi_o` follow `v_i - v_j` and
    /// `n (w_i - w_j) . n`) while the rolling spring (`-a n x (w_i - w_j)`) stays. The store is
    /// sorted again; broken marks and counts are kept.
    pub fn renumber(&mut self, new_index: &[u32]) {
        let c = &mut self.columns;
        for k in 0..c.i.len() {
            let (i, j) = (new_index[c.i[k] as usize], new_index[c.j[k] as usize]);
            if i < j {
                (c.i[k], c.j[k]) = (i, j);
            } else {
                (c.i[k], c.j[k]) = (j, i);
                c.xi_s[k] = -c.xi_s[k];
                c.xi_o[k] = -c.xi_o[k];
            }
        }
        let mut order: Vec<usize> = (0..c.i.len()).collect();
        order.sort_unstable_by_key(|&k| (c.i[k], c.j[k]));
        each_column!(c, |column| *column = order.iter().map(|&k| column[k]).collect());
    }

    /// Marks bond `k` broken in `mode` (O(1)); it stays in place until [`compact`](Self::compact).
    /// Marking a bond already marked changes nothing.
    pub fn mark_broken(&mut self, k: usize, mode: FailureMode) {
        if !self.columns.broken[k] {
            self.columns.broken[k] = true;
            self.columns.broken_counts.record(mode);
            self.pending += 1;
        }
    }

    /// Removes the marked bonds in one order-keeping pass once they make up at least a
    /// sixteenth of the store (call it at the end of every step); returns whether it did.
    pub fn compact(&mut self) -> bool {
        if self.pending == 0 || self.pending * 16 < self.len() {
            return false;
        }
        self.compact_all();
        true
    }

    /// Removes every marked bond now, in one order-keeping pass.
    pub fn compact_all(&mut self) {
        if self.pending == 0 {
            return;
        }
        let c = &mut self.columns;
        let mut kept = 0;
        for k in 0..c.i.len() {
            // A kept bond is intact: its `broken` entry copies as `false`.
            if !c.broken[k] {
                each_column!(c, |column| column[kept] = column[k]);
                kept += 1;
            }
        }
        each_column!(c, |column| column.truncate(kept));
        self.pending = 0;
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
/// let pass = BondPass { bodies, material: &material, reading: StiffnessReading::Scaled, dt: 1e-7 };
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
        (
            BondSlice { start: self.start, i, j, delta_0, thresholds, broken, xi_s, xi_r, xi_o },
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
