//! The candidate pairs of the neighbour list and the history each contact carries.
//!
//! Histories are stored parallel to the sorted pair list. When the list is rebuilt they are
//! carried over by pair identity with one sorted merge; a pair that left the list cannot
//! have been touching (the Verlet skin guarantees it), so nothing of value is dropped.
//! Intact bonds are left out of the list ([`unbonded`]): a bonded pair is no contact, so the
//! force loop never visits it; a bond that breaks brings its pair back, with a fresh history.

use grainbond_bond::BondStore;
use grainbond_contact::ContactHistory;
use grainbond_contact::lanes::ContactHistoryLanes;
use grainbond_geom::isa::Isa;
use grainbond_geom::lanes::{LANES, V};
use grainbond_geom::math::Vector;
use serde::{Deserialize, Serialize};

/// Sorted candidate pairs `[i, j]` (`i < j`) with the springs of each contact: the tangential
/// one always, the rolling and torsion ones only where a material resists rolling or torsion
/// (24 bytes a pair instead of 72 otherwise). Serialised as one [`ContactHistory`] a pair.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(from = "PairListFile", into = "PairListFile")]
pub struct PairList {
    /// The pairs, sorted and unique.
    pub pairs: Vec<[u32; 2]>,
    /// The springs of every pair (zero while the pair does not touch).
    pub springs: PairSprings,
}

/// Why a [`PairList`] read from a file was refused ([`PairList::check`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PairListError {
    /// The springs do not give one history a pair.
    #[error("{pairs} pairs but {histories} histories")]
    HistoryCount {
        /// The pairs of the list.
        pairs: usize,
        /// The tangential springs it carries.
        histories: usize,
    },
    /// A pair is not `i < j` below the particle count, or not after the pair before it.
    #[error("pair {index} ({i}, {j}) is out of range or out of order")]
    OutOfOrder {
        /// Its place in the list.
        index: usize,
        /// Its first particle.
        i: u32,
        /// Its second particle.
        j: u32,
    },
    /// A spring of the pair is NaN or infinite.
    #[error("pair {index} ({i}, {j}): its history is not finite")]
    NotFinite {
        /// Its place in the list.
        index: usize,
        /// Its first particle.
        i: u32,
        /// Its second particle.
        j: u32,
    },
}

/// The springs of a [`PairList`], one entry a pair.
#[derive(Clone, Debug, Default)]
pub struct PairSprings {
    tangential: Vec<Vector>,
    /// `[rolling, torsion]` of every pair, or empty where no material needs them.
    moments: Vec<[Vector; 2]>,
}

/// How a [`PairList`] is written: a full history a pair.
#[derive(Clone, Serialize, Deserialize)]
struct PairListFile {
    pairs: Vec<[u32; 2]>,
    histories: Vec<ContactHistory>,
}

impl From<PairList> for PairListFile {
    fn from(list: PairList) -> Self {
        let histories = (0..list.pairs.len()).map(|k| list.springs.history(k)).collect();
        PairListFile { pairs: list.pairs, histories }
    }
}

impl From<PairListFile> for PairList {
    /// Keeps the moments if any pair carries one; the next rebuild settles them by material.
    fn from(file: PairListFile) -> Self {
        let with_moments = file.histories.iter().any(|h| h.rolling != Vector::zeros() || h.torsion != Vector::zeros());
        PairList { pairs: file.pairs, springs: PairSprings::from_histories(file.histories.into_iter(), with_moments) }
    }
}

/// The full history of pair `k` from the springs' columns (zero moments where there are none).
#[inline(always)]
fn history_at(tangential: &[Vector], moments: &[[Vector; 2]], k: usize) -> ContactHistory {
    let [rolling, torsion] = moments.get(k).copied().unwrap_or_default();
    ContactHistory { tangential: tangential[k], rolling, torsion }
}

impl PairList {
    /// Checks a list read from a file against the `particles` it pairs: pairs `i < j` below
    /// that count, sorted and unique, and a finite history for each.
    pub fn check(&self, particles: usize) -> Result<(), PairListError> {
        let springs = &self.springs;
        let moments_fit = springs.moments.is_empty() || springs.moments.len() == self.pairs.len();
        if springs.tangential.len() != self.pairs.len() || !moments_fit {
            return Err(PairListError::HistoryCount { pairs: self.pairs.len(), histories: springs.tangential.len() });
        }
        for (index, &[i, j]) in self.pairs.iter().enumerate() {
            let after = index.checked_sub(1).is_none_or(|p| self.pairs[p] < [i, j]);
            if !(i < j && (j as usize) < particles && after) {
                return Err(PairListError::OutOfOrder { index, i, j });
            }
            if !springs.history(index).is_finite() {
                return Err(PairListError::NotFinite { index, i, j });
            }
        }
        Ok(())
    }
}

impl PairSprings {
    /// The springs of the pairs' `histories`, in order, the moments kept `with_moments` only.
    pub(crate) fn from_histories(histories: impl ExactSizeIterator<Item = ContactHistory>, with_moments: bool) -> Self {
        let len = histories.len();
        let mut springs = PairSprings {
            tangential: Vec::with_capacity(len),
            moments: Vec::with_capacity(if with_moments { len } else { 0 }),
        };
        for history in histories {
            springs.tangential.push(history.tangential);
            if with_moments {
                springs.moments.push([history.rolling, history.torsion]);
            }
        }
        springs
    }

    /// The full history of pair `k`.
    pub fn history(&self, k: usize) -> ContactHistory {
        history_at(&self.tangential, &self.moments, k)
    }

    /// All springs, lent to a force pass.
    pub fn as_mut(&mut self) -> SpringsMut<'_> {
        SpringsMut { tangential: &mut self.tangential, moments: &mut self.moments }
    }
}

/// The springs of a run of consecutive pairs, lent to a force pass; indices are within the run.
pub struct SpringsMut<'a> {
    tangential: &'a mut [Vector],
    moments: &'a mut [[Vector; 2]],
}

impl<'a> SpringsMut<'a> {
    /// Cuts the run before pair `at`.
    pub fn split_at(self, at: usize) -> (SpringsMut<'a>, SpringsMut<'a>) {
        let (tangential, tangential_after) = self.tangential.split_at_mut(at);
        let (moments, moments_after) = match self.moments.is_empty() {
            true => (&mut [][..], &mut [][..]),
            false => self.moments.split_at_mut(at),
        };
        (SpringsMut { tangential, moments }, SpringsMut { tangential: tangential_after, moments: moments_after })
    }

    /// The history of pair `k`, to advance and [`put`](Self::put) back.
    #[inline(always)]
    pub fn get(&self, k: usize) -> ContactHistory {
        history_at(self.tangential, self.moments, k)
    }

    /// Stores the history of pair `k` (its moments only where the run keeps them).
    #[inline(always)]
    pub fn put(&mut self, k: usize, history: &ContactHistory) {
        self.tangential[k] = history.tangential;
        if let Some(moments) = self.moments.get_mut(k) {
            *moments = [history.rolling, history.torsion];
        }
    }

    /// The histories of the pairs `ks`, one a lane (zero moments where the run keeps none).
    #[inline(always)]
    pub fn get_lanes<S: Isa>(&self, isa: S, ks: &[usize; LANES]) -> ContactHistoryLanes<S> {
        let tangential = V::gather(isa, self.tangential, ks);
        if self.moments.is_empty() {
            return ContactHistoryLanes { tangential, rolling: V::zeros(isa), torsion: V::zeros(isa) };
        }
        ContactHistoryLanes {
            tangential,
            rolling: self.moment_lanes(isa, ks, 0),
            torsion: self.moment_lanes(isa, ks, 1),
        }
    }

    /// The rolling (`which` 0) or torsion (1) springs of the pairs `ks`, one a lane; the run
    /// keeps moments.
    #[inline(always)]
    fn moment_lanes<S: Isa>(&self, isa: S, ks: &[usize; LANES], which: usize) -> V<S> {
        V::load(isa, &ks.map(|k| self.moments[k][which]))
    }

    /// Stores the histories of the pairs `ks`, one a lane, as [`put`](Self::put) does.
    #[inline(always)]
    pub fn put_lanes<S: Isa>(&mut self, ks: &[usize; LANES], history: &ContactHistoryLanes<S>) {
        for (l, &k) in ks.iter().enumerate() {
            self.tangential[k] = history.tangential.lane(l);
        }
        if !self.moments.is_empty() {
            for (l, &k) in ks.iter().enumerate() {
                self.moments[k] = [history.rolling.lane(l), history.torsion.lane(l)];
            }
        }
    }

    /// The pairs `ks` (one a lane) whose springs hold something, as [`forget`](Self::forget)
    /// tells: lane `l` in bit `l`.
    #[inline(always)]
    pub fn holding_lanes<S: Isa>(&self, isa: S, ks: &[usize; LANES]) -> u32 {
        let zero = |v: V<S>| v.x.eq(0.0).and(v.y.eq(0.0)).and(v.z.eq(0.0)).bits();
        let mut empty = zero(V::gather(isa, self.tangential, ks));
        if !self.moments.is_empty() {
            empty &= zero(self.moment_lanes(isa, ks, 0)) & zero(self.moment_lanes(isa, ks, 1));
        }
        !empty & ((1 << LANES) - 1)
    }

    /// Clears the springs of pair `k`, which does not touch, writing only what holds something.
    #[inline(always)]
    pub fn forget(&mut self, k: usize) {
        if self.tangential[k] != Vector::zeros() {
            self.tangential[k] = Vector::zeros();
        }
        if let Some(moments) = self.moments.get_mut(k)
            && *moments != [Vector::zeros(); 2]
        {
            *moments = [Vector::zeros(); 2];
        }
    }
}

impl PairList {
    /// Gives every pair the particles' new indices after the particles were reordered
    /// (particle `x` is now `new_index[x]`), sorted again. A pair whose particles swap order is
    /// turned round, which reverses its normal and relative motion: the tangential and torsion
    /// springs change sign, the rolling spring (`-a n x (w_i - w_j)`) stays.
    pub fn renumber(&mut self, new_index: &[u32]) {
        let mut renumbered: Vec<([u32; 2], ContactHistory)> = (0..self.pairs.len())
            .map(|k| {
                let [i, j] = self.pairs[k].map(|x| new_index[x as usize]);
                let history = self.springs.history(k);
                match i < j {
                    true => ([i, j], history),
                    false => (
                        [j, i],
                        ContactHistory { tangential: -history.tangential, torsion: -history.torsion, ..history },
                    ),
                }
            })
            .collect();
        renumbered.sort_unstable_by_key(|(pair, _)| *pair);
        let with_moments = !self.springs.moments.is_empty();
        self.pairs = renumbered.iter().map(|(pair, _)| *pair).collect();
        self.springs = PairSprings::from_histories(renumbered.into_iter().map(|(_, history)| history), with_moments);
    }

    /// Replaces the pair list by `new_pairs` (sorted), keeping the springs of every pair in
    /// both; the rolling and torsion springs are kept `with_moments` only (a material of the
    /// run resists rolling or torsion).
    ///
    /// The new list is allocated afresh rather than kept in spare buffers: a rebuild happens
    /// once in many steps, while spares would hold their bytes all the time.
    pub fn rebuild(&mut self, new_pairs: impl IntoIterator<Item = [u32; 2]>, with_moments: bool) {
        let mut pairs: Vec<[u32; 2]> = new_pairs.into_iter().collect();
        pairs.shrink_to_fit();
        let mut old = 0;
        let histories = pairs.iter().map(|pair| {
            while old < self.pairs.len() && self.pairs[old] < *pair {
                old += 1;
            }
            let kept = old < self.pairs.len() && self.pairs[old] == *pair;
            if kept { self.springs.history(old) } else { ContactHistory::default() }
        });
        self.springs = PairSprings::from_histories(histories, with_moments);
        self.pairs = pairs;
    }
}

/// The pairs of `candidates` (sorted) that are not intact bonds of `bonds` (one sorted merge).
pub fn unbonded<'a>(candidates: &'a [[u32; 2]], bonds: Option<&'a BondStore>) -> impl Iterator<Item = [u32; 2]> + 'a {
    let mut next = 0;
    candidates.iter().copied().filter(move |&[i, j]| {
        let Some(store) = bonds else {
            return true;
        };
        while next < store.len() && store.pair(next) < (i, j) {
            next += 1;
        }
        !(next < store.len() && store.pair(next) == (i, j) && !store.is_broken(next))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_geom::math::Vector;

    #[test]
    fn rebuild_keeps_history_by_pair_identity() {
        let mut list = PairList::default();
        list.rebuild([[0, 1], [0, 2], [1, 3]], true);
        let mut springs = list.springs.as_mut();
        springs.put(1, &ContactHistory { tangential: Vector::x(), ..Default::default() });
        springs.put(2, &ContactHistory { torsion: Vector::z(), ..Default::default() });
        list.rebuild([[0, 2], [1, 2], [1, 3], [2, 3]], true);
        assert_eq!(list.springs.history(0).tangential, Vector::x());
        assert_eq!(list.springs.history(1), ContactHistory::default());
        assert_eq!(list.springs.history(2).torsion, Vector::z());
        assert_eq!(list.springs.history(3), ContactHistory::default());
        // Without moments only the tangential springs are kept, and written back.
        list.rebuild([[0, 2], [1, 3]], false);
        assert_eq!(list.springs.history(0).tangential, Vector::x());
        assert_eq!(list.springs.history(1), ContactHistory::default());
        let file = ron::to_string(&list).unwrap();
        let back: PairList = ron::from_str(&file).unwrap();
        assert_eq!(format!("{:?}", back.springs.history(0)), format!("{:?}", list.springs.history(0)));
    }

    #[test]
    fn a_renumbered_contact_turned_round_gives_the_same_forces() {
        use grainbond_contact::{ContactMaterial, frictional_contact};
        use grainbond_geom::sphere_sphere;
        let x = [Vector::new(1e-3, 2e-4, -3e-4), Vector::new(4.7e-3, -1e-4, 5e-4)];
        let a = [2e-3, 1.9e-3];
        let v = [Vector::new(0.01, -0.02, 0.005), Vector::new(-0.01, 0.004, 0.0)];
        let w = [Vector::new(3.0, -1.0, 2.0), Vector::new(-2.0, 0.5, 4.0)];
        let material = ContactMaterial { mu_r: 0.1, mu_o: 0.1, ..Default::default() };
        let history = ContactHistory {
            tangential: Vector::new(1e-7, -2e-7, 3e-8),
            rolling: Vector::new(-4e-7, 1e-7, 2e-7),
            torsion: Vector::new(1e-7, -3e-7, 2e-7),
        };
        let forces = |i: usize, j: usize, mut history: ContactHistory| {
            let geometry = sphere_sphere(x[i], a[i], x[j], a[j]).unwrap();
            let kinematics = geometry.kinematics(v[i], w[i], v[j], w[j]);
            let params = material.pair_parameters(a[i], Some(a[j]), 1e-4);
            let f = frictional_contact(&geometry, &kinematics, &params, &mut history, 1e-6);
            (f, history)
        };
        let mut list = PairList::default();
        list.rebuild([[0, 1]], true);
        list.springs.as_mut().put(0, &history);
        list.renumber(&[1, 0]);
        assert_eq!(list.pairs, [[0, 1]]);
        let (straight, stepped) = forces(0, 1, history);
        let (turned, turned_stepped) = forces(1, 0, list.springs.history(0));
        let close = |a: Vector, b: Vector| (a - b).norm() <= 1e-12 * a.norm().max(b.norm());
        assert!(straight.normal > 0.0 && straight.tangential.norm() > 0.0);
        assert!(close(turned.force_i, -straight.force_i), "{} vs {}", turned.force_i, -straight.force_i);
        assert!(close(turned.torque_i, straight.torque_j), "{} vs {}", turned.torque_i, straight.torque_j);
        assert!(close(turned.torque_j, straight.torque_i), "{} vs {}", turned.torque_j, straight.torque_i);
        assert!(
            close(turned_stepped.tangential, -stepped.tangential) && close(turned_stepped.torsion, -stepped.torsion)
        );
        assert!(close(turned_stepped.rolling, stepped.rolling));
    }

    #[test]
    fn a_list_read_from_a_file_is_checked_pair_by_pair() {
        let mut list = PairList::default();
        list.rebuild([[0, 1], [1, 2]], false);
        assert!(list.check(3).is_ok());
        let refusal = |list: &PairList, particles: usize| list.check(particles).unwrap_err().to_string();
        assert_eq!(refusal(&list, 2), "pair 1 (1, 2) is out of range or out of order");
        let mut unordered = list.clone();
        unordered.pairs.swap(0, 1);
        assert_eq!(refusal(&unordered, 3), "pair 1 (0, 1) is out of range or out of order");
        let mut short = list.clone();
        short.springs.tangential.pop();
        assert_eq!(refusal(&short, 3), "2 pairs but 1 histories");
        assert_eq!(short.check(3), Err(PairListError::HistoryCount { pairs: 2, histories: 1 }));
        list.springs.as_mut().put(0, &ContactHistory { tangential: Vector::x() * f64::NAN, ..Default::default() });
        assert_eq!(refusal(&list, 3), "pair 0 (0, 1): its history is not finite");
    }

    #[test]
    fn intact_bonds_are_left_out_and_broken_ones_come_back() {
        use grainbond_bond::{BondState, FailureMode, Thresholds};
        let thresholds = Thresholds { c_n: 1.0, c_s: 1.0, c_r: 1.0, c_o: 1.0 };
        let bond = |i, j| (i, j, BondState::new(0.0, thresholds));
        let mut store = BondStore::from_pairs([bond(0, 2), bond(1, 3), bond(2, 3)]).unwrap();
        let candidates = [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]];
        let kept: Vec<_> = unbonded(&candidates, Some(&store)).collect();
        assert_eq!(kept, [[0, 1], [1, 2]]);
        store.mark_broken(1, FailureMode::Shear);
        let kept: Vec<_> = unbonded(&candidates, Some(&store)).collect();
        assert_eq!(kept, [[0, 1], [1, 2], [1, 3]]);
        assert_eq!(unbonded(&candidates, None).count(), candidates.len());
    }
}
