//! Recursive coordinate bisection: the ranks' regions cut by planes, each through the weighted
//! median of the work on its side along the longest extent of its points, until every region
//! holds one rank. Computed from the points every rank holds, with sums and extremes taken
//! over the ranks (or over one rank's full set, [`Solo`]).
//!
//! Weights are integers, so every sum is exact and the cuts are the same on every rank
//! whatever order the transport adds in.

use crate::transport::Transport;
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// Bisection steps on a cut's coordinate: enough to close any interval of doubles.
const BISECTIONS: usize = 64;

/// What the bisection reduces over: the ranks of a transport, or one rank that holds every
/// point.
pub trait Reduce {
    /// Replaces every entry by its largest over the ranks.
    fn max(&self, values: &mut [f64]);
    /// Replaces every entry by its sum over the ranks.
    fn sum(&self, values: &mut [u64]);
}

impl<T: Transport> Reduce for T {
    fn max(&self, values: &mut [f64]) {
        Transport::max(self, values);
    }
    fn sum(&self, values: &mut [u64]) {
        Transport::sum(self, values);
    }
}

/// A rank that holds every point: nothing to reduce.
pub struct Solo;

impl Reduce for Solo {
    fn max(&self, _: &mut [f64]) {}
    fn sum(&self, _: &mut [u64]) {}
}

/// One cut: the points of ranks `ranks.0..ranks.2` with coordinate `axis` below `at` go to
/// `ranks.0..ranks.1`, the others to `ranks.1..ranks.2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Cut {
    ranks: (usize, usize, usize),
    axis: usize,
    at: Real,
}

/// The cuts of a bisection, which tell the rank of any point ([`Cuts::owner`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cuts {
    size: usize,
    /// In the order they were made: a region's cut before its halves'.
    cuts: Vec<Cut>,
}

impl Cuts {
    /// The rank whose region holds `x`.
    pub fn owner(&self, x: &Vector) -> usize {
        let (mut lo, mut hi) = (0, self.size);
        for cut in &self.cuts {
            if (cut.ranks.0, cut.ranks.2) != (lo, hi) {
                continue;
            }
            (lo, hi) = if x[cut.axis] < cut.at { (lo, cut.ranks.1) } else { (cut.ranks.1, hi) };
            if hi - lo == 1 {
                break;
            }
        }
        lo
    }
}

/// Cuts the points (`positions`, `weights`, those this rank holds) into `size` regions of
/// about equal weight, reducing over `reduce`.
pub fn bisect(reduce: &impl Reduce, size: usize, positions: &[Vector], weights: &[u64]) -> Cuts {
    let mut region: Vec<(usize, usize)> = vec![(0, size); positions.len()];
    let mut open: Vec<(usize, usize)> = if size > 1 { vec![(0, size)] } else { Vec::new() };
    let mut cuts = Vec::new();
    while !open.is_empty() {
        let group_of = |r: &(usize, usize)| open.iter().position(|o| o == r);
        // Extents (largest coordinate, and largest of the negated) and total weight per region.
        let mut extremes = vec![f64::NEG_INFINITY; 6 * open.len()];
        let mut totals = vec![0u64; open.len()];
        for ((x, &w), r) in positions.iter().zip(weights).zip(&region) {
            if let Some(g) = group_of(r) {
                for axis in 0..3 {
                    extremes[6 * g + axis] = extremes[6 * g + axis].max(x[axis]);
                    extremes[6 * g + 3 + axis] = extremes[6 * g + 3 + axis].max(-x[axis]);
                }
                totals[g] += w;
            }
        }
        reduce.max(&mut extremes);
        reduce.sum(&mut totals);
        let axes: Vec<usize> = (0..open.len())
            .map(|g| {
                let extent = |a: usize| extremes[6 * g + a] + extremes[6 * g + 3 + a];
                (0..3).fold(0, |best, a| if extent(a) > extent(best) { a } else { best })
            })
            .collect();
        let bounds = |g: usize| {
            let (hi, lo) = (extremes[6 * g + axes[g]], -extremes[6 * g + 3 + axes[g]]);
            if lo <= hi { (lo, hi) } else { (0.0, 0.0) } // a region without points
        };
        let mut interval: Vec<(Real, Real)> = (0..open.len()).map(bounds).collect();
        // below[g] * len >= total * left: the cut has its share of the weight below it.
        let short = |g: usize, below: u64| {
            let (lo, hi) = open[g];
            u128::from(below) * (hi - lo) as u128 >= u128::from(totals[g]) * ((hi - lo) / 2) as u128
        };
        let weight_below = |at: &[Real]| {
            let mut below = vec![0u64; open.len()];
            for ((x, &w), r) in positions.iter().zip(weights).zip(&region) {
                if let Some(g) = group_of(r)
                    && x[axes[g]] < at[g]
                {
                    below[g] += w;
                }
            }
            reduce.sum(&mut below);
            below
        };
        for _ in 0..BISECTIONS {
            let middle: Vec<Real> = interval.iter().map(|&(lo, hi)| lo + 0.5 * (hi - lo)).collect();
            let below = weight_below(&middle);
            for g in 0..open.len() {
                if short(g, below[g]) {
                    interval[g].1 = middle[g];
                } else {
                    interval[g].0 = middle[g];
                }
            }
        }
        // The cut is the end of the final interval whose weight below is nearer the share.
        let (lows, highs): (Vec<Real>, Vec<Real>) = interval.iter().copied().unzip();
        let (below_low, below_high) = (weight_below(&lows), weight_below(&highs));
        let mut next = Vec::new();
        for (g, &(lo, hi)) in open.iter().enumerate() {
            let share = |below: u64| {
                let target = u128::from(totals[g]) * ((hi - lo) / 2) as u128;
                (u128::from(below) * (hi - lo) as u128).abs_diff(target)
            };
            let at = if share(below_low[g]) < share(below_high[g]) { lows[g] } else { highs[g] };
            let middle = lo + (hi - lo) / 2;
            cuts.push(Cut { ranks: (lo, middle, hi), axis: axes[g], at });
            next.extend([(lo, middle), (middle, hi)].into_iter().filter(|(a, b)| b - a > 1));
        }
        for (x, r) in positions.iter().zip(region.iter_mut()) {
            if let Some(g) = group_of(r) {
                let cut = &cuts[cuts.len() - open.len() + g];
                *r = if x[cut.axis] < cut.at { (cut.ranks.0, cut.ranks.1) } else { (cut.ranks.1, cut.ranks.2) };
            }
        }
        open = next;
    }
    Cuts { size, cuts }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::Threads;

    fn lattice(n: usize) -> Vec<Vector> {
        (0..n * n * n).map(|k| Vector::new((k % n) as Real, (k / n % n) as Real, (k / n / n) as Real * 1.5)).collect()
    }

    #[test]
    fn regions_share_the_weight_evenly_along_the_longest_extent() {
        let points = lattice(8); // 8 x 8 x 8, longest along z
        let cuts = bisect(&Solo, 4, &points, &vec![1; points.len()]);
        let mut counts = [0; 4];
        for x in &points {
            counts[cuts.owner(x)] += 1;
        }
        assert_eq!(counts, [128; 4]);
        assert_eq!(cuts.cuts[0].axis, 2, "the first cut across the longest extent");
    }

    #[test]
    fn heavier_points_take_more_of_a_region() {
        // Eight points on a line, the last two three times as heavy: half the weight (6) lies
        // below the sixth.
        let points: Vec<Vector> = (0..8).map(|k| Vector::new(k as Real, 0.0, 0.0)).collect();
        let weights = [1, 1, 1, 1, 1, 1, 3, 3];
        let cuts = bisect(&Solo, 2, &points, &weights);
        let owners: Vec<usize> = points.iter().map(|x| cuts.owner(x)).collect();
        assert_eq!(owners, [0, 0, 0, 0, 0, 0, 1, 1]);
    }

    #[test]
    fn ranks_holding_parts_of_the_points_cut_as_one_holding_all() {
        let points = lattice(6);
        let weights: Vec<u64> = (0..points.len() as u64).map(|k| 1 + k % 5).collect();
        let whole = bisect(&Solo, 3, &points, &weights);
        let parts = Threads::run(3, |t| {
            let mine: Vec<usize> = (0..points.len()).filter(|k| k % 3 == t.rank()).collect();
            let x: Vec<Vector> = mine.iter().map(|&k| points[k]).collect();
            let w: Vec<u64> = mine.iter().map(|&k| weights[k]).collect();
            bisect(t, 3, &x, &w)
        });
        assert!(parts.iter().all(|c| *c == whole));
        let ranks: Vec<usize> = points.iter().map(|x| whole.owner(x)).collect();
        assert!((0..3).all(|r| ranks.contains(&r)), "every rank owns some");
    }
}
