//! Verlet (neighbour) list with a skin, rebuilt on a displacement criterion.

use crate::linked_cells::LinkedCells;
use rayon::prelude::*;

/// Particles a thread checks at a time in the displacement test of [`VerletList::update`]
/// (it runs every step: serial, it held the cheap unbonded steps back on two threads; a
/// particle at a time, rayon's bookkeeping cost more than the test).
const CHECK_GRAIN: usize = 4096;
use nalgebra::Vector3;

/// Candidate pairs within `a_i + a_j + skin`, reused over many steps.
///
/// **Invariant.** Between two rebuilds, every pair that actually overlaps,
/// `|x_i - x_j| < a_i + a_j`, is in [`pairs`](Self::pairs). The list is
/// rebuilt as soon as some particle has moved more than `skin / 2` from its
/// position at the last build; while every particle stays within `skin / 2`,
/// two particles approached each other by at most `skin`, so a pair that
/// overlaps now was closer than `a_i + a_j + skin` at the build. The radii are
/// assumed constant between rebuilds: call [`force_rebuild`](Self::force_rebuild)
/// after changing them.
///
/// A larger skin means fewer rebuilds but longer lists (more pairs to test
/// in the force loop). A list survives at least `skin / (2 v_max dt)` steps,
/// where `v_max` is the largest particle speed, which is the usual way to
/// pick it.
#[derive(Debug, Clone)]
pub struct VerletList {
    /// Extra reach beyond contact; also twice the displacement that
    /// triggers a rebuild.
    skin: f64,
    /// Pairs within `a_i + a_j + skin` at the last build, sorted.
    pairs: Vec<[u32; 2]>,
    /// Positions at the last build, to measure displacements.
    reference: Vec<Vector3<f64>>,
    /// Set by [`force_rebuild`](Self::force_rebuild) and before the first build.
    stale: bool,
    /// Number of builds so far.
    rebuilds: u64,
    /// How far a particle may at most have moved from its position at the build, as known
    /// without looking: the largest displacement the last pass over the positions found, plus
    /// the moves [`update_moved`](Self::update_moved) was told of since; `None` before the
    /// first pass.
    farthest: Option<f64>,
}

impl VerletList {
    /// Empty list with the given skin; the first [`update`](Self::update)
    /// builds it.
    ///
    /// # Panics
    /// If `skin` is negative or not finite.
    pub fn new(skin: f64) -> Self {
        assert!(skin.is_finite() && skin >= 0.0, "skin must be finite and non-negative");
        Self { skin, pairs: Vec::new(), reference: Vec::new(), stale: true, rebuilds: 0, farthest: None }
    }

    /// Rebuilds the list if needed and returns whether it did.
    ///
    /// Rebuilds on the first call, after [`force_rebuild`](Self::force_rebuild),
    /// when the number of particles changed, or when some particle moved more
    /// than `skin / 2` since the last build. Otherwise costs one pass over the
    /// positions.
    ///
    /// A skin so large that its square overflows never triggers a rebuild by displacement
    /// (no particle moves half of it), and a displacement that is NaN (a position gone NaN)
    /// does not trigger one either: no pair criterion matches a NaN position, and
    /// [`LinkedCells::find_pairs`] would leave it unpaired.
    ///
    /// # Panics
    /// As [`LinkedCells::find_pairs`] when it rebuilds.
    pub fn update(&mut self, positions: &[Vector3<f64>], radii: &[f64]) -> bool {
        let trigger = 0.25 * self.skin * self.skin;
        let forced = self.stale || positions.len() != self.reference.len();
        let farthest_squared = match forced {
            true => f64::INFINITY,
            false => positions
                .par_chunks(CHECK_GRAIN)
                .zip(self.reference.par_chunks(CHECK_GRAIN))
                .map(|(x, x0)| x.iter().zip(x0).map(|(x, x0)| (x - x0).norm_squared()).fold(0.0, f64::max))
                .reduce(|| 0.0, f64::max),
        };
        let rebuild = forced || farthest_squared > trigger;
        // What the pass saw, for `update_moved` to add the next moves to.
        self.farthest = Some(if rebuild { 0.0 } else { farthest_squared.sqrt() });
        if rebuild {
            // The grid lives for the build only: kept, its buffers (about 100 bytes a particle)
            // would outweigh the allocations of a build that comes once in many steps.
            LinkedCells::new().find_pairs(positions, radii, self.skin, &mut self.pairs);
            self.reference.clear();
            self.reference.extend_from_slice(positions);
            self.stale = false;
            self.rebuilds += 1;
        }
        rebuild
    }

    /// [`update`](Self::update) after moves of at most `moved` each (every particle's, since
    /// the last update; e.g. its largest speed times the time step): the pass over the positions
    /// is skipped while the moves so added up since the last pass, with the displacement that
    /// pass found, stay below half the trigger, `skin / 4`. The list is rebuilt at the same
    /// updates as by [`update`](Self::update): no particle can have moved `skin / 2` unseen.
    pub fn update_moved(&mut self, positions: &[Vector3<f64>], radii: &[f64], moved: f64) -> bool {
        let farthest = self.farthest.map(|f| f + moved);
        let unseen = farthest.is_some_and(|f| f < 0.25 * self.skin);
        if unseen && !self.stale && positions.len() == self.reference.len() {
            self.farthest = farthest;
            return false;
        }
        self.update(positions, radii)
    }

    /// Pairs `[i, j]`, `i < j`, with `|x_i - x_j| < a_i + a_j + skin` at the
    /// last build, sorted lexicographically. Empty before the first build.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// Makes the next [`update`](Self::update) rebuild regardless of
    /// displacements, e.g. after changing radii or renumbering particles
    /// (a [`morton_order`](crate::morton_order) reordering can swap two
    /// nearby particles without any index moving far).
    pub fn force_rebuild(&mut self) {
        self.stale = true;
    }

    /// Number of builds so far.
    pub fn rebuild_count(&self) -> u64 {
        self.rebuilds
    }

    /// The skin given to [`new`](Self::new).
    pub fn skin(&self) -> f64 {
        self.skin
    }
}
