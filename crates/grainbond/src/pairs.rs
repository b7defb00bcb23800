//! The candidate pairs of the neighbour list and the history each contact carries.
//!
//! Histories are stored parallel to the sorted pair list. When the list is rebuilt they are
//! carried over by pair identity with one sorted merge; a pair that left the list cannot
//! have been touching (the Verlet skin guarantees it), so nothing of value is dropped.

use grainbond_contact::ContactHistory;

/// Sorted candidate pairs `[i, j]` (`i < j`) with one contact history each.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PairList {
    /// The pairs, sorted and unique.
    pub pairs: Vec<[u32; 2]>,
    /// The history of each pair (zero while the pair does not touch).
    pub histories: Vec<ContactHistory>,
    /// The histories being carried over during a rebuild (kept to rebuild without allocating).
    #[serde(skip)]
    carried: Vec<ContactHistory>,
}

impl PairList {
    /// Replaces the pair list by `new_pairs` (sorted), keeping the history of every pair in both.
    pub fn rebuild(&mut self, new_pairs: &[[u32; 2]]) {
        let mut histories = std::mem::take(&mut self.carried);
        histories.clear();
        let mut old = 0;
        for pair in new_pairs {
            while old < self.pairs.len() && self.pairs[old] < *pair {
                old += 1;
            }
            let kept = old < self.pairs.len() && self.pairs[old] == *pair;
            histories.push(if kept { self.histories[old] } else { ContactHistory::default() });
        }
        self.pairs.clear();
        self.pairs.extend_from_slice(new_pairs);
        self.carried = std::mem::replace(&mut self.histories, histories);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_geom::math::Vector;

    #[test]
    fn rebuild_keeps_history_by_pair_identity() {
        let mut list = PairList::default();
        list.rebuild(&[[0, 1], [0, 2], [1, 3]]);
        list.histories[1].tangential = Vector::x();
        list.histories[2].torsion = Vector::z();
        list.rebuild(&[[0, 2], [1, 2], [1, 3], [2, 3]]);
        assert_eq!(list.histories[0].tangential, Vector::x());
        assert_eq!(list.histories[1], ContactHistory::default());
        assert_eq!(list.histories[2].torsion, Vector::z());
        assert_eq!(list.histories[3], ContactHistory::default());
    }
}
