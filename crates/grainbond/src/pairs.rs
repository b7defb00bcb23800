//! The candidate pairs of the neighbour list and the history each contact carries.
//!
//! Histories are stored parallel to the sorted pair list. When the list is rebuilt they are
//! carried over by pair identity with one sorted merge; a pair that left the list cannot
//! have been touching (the Verlet skin guarantees it), so nothing of value is dropped.
//! Intact bonds are left out of the list ([`unbonded`]): a bonded pair is no contact, so the
//! force loop never visits it; a bond that breaks brings its pair back, with a fresh history.

use grainbond_bond::BondStore;
use grainbond_contact::ContactHistory;

/// Sorted candidate pairs `[i, j]` (`i < j`) with one contact history each.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PairList {
    /// The pairs, sorted and unique.
    pub pairs: Vec<[u32; 2]>,
    /// The history of each pair (zero while the pair does not touch).
    pub histories: Vec<ContactHistory>,
}

impl PairList {
    /// Replaces the pair list by `new_pairs` (sorted), keeping the history of every pair in both.
    ///
    /// The new list is allocated afresh rather than kept in spare buffers: a rebuild happens
    /// once in many steps, while spares would hold 80 bytes a pair all the time (a third of
    /// an unbonded particle's memory).
    pub fn rebuild(&mut self, new_pairs: impl IntoIterator<Item = [u32; 2]>) {
        let mut pairs: Vec<[u32; 2]> = new_pairs.into_iter().collect();
        pairs.shrink_to_fit();
        let mut histories = Vec::with_capacity(pairs.len());
        let mut old = 0;
        for pair in &pairs {
            while old < self.pairs.len() && self.pairs[old] < *pair {
                old += 1;
            }
            let kept = old < self.pairs.len() && self.pairs[old] == *pair;
            histories.push(if kept { self.histories[old] } else { ContactHistory::default() });
        }
        (self.pairs, self.histories) = (pairs, histories);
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
        list.rebuild([[0, 1], [0, 2], [1, 3]]);
        list.histories[1].tangential = Vector::x();
        list.histories[2].torsion = Vector::z();
        list.rebuild([[0, 2], [1, 2], [1, 3], [2, 3]]);
        assert_eq!(list.histories[0].tangential, Vector::x());
        assert_eq!(list.histories[1], ContactHistory::default());
        assert_eq!(list.histories[2].torsion, Vector::z());
        assert_eq!(list.histories[3], ContactHistory::default());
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
