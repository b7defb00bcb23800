//! A model of a decomposed run's strong and weak scaling, from the time a particle-step takes
//! on one core and the extra compute of a ghost (both measured by `bench --mpi`), the ghosts
//! of a piece (its surface), the bytes each ghost receives a step, and a network's latency and
//! bandwidth (assumed). Compute and exchange follow each other in a step, as they do now.

use crate::paired::median;
use serde::Serialize;
use std::fmt::Write;

/// Bytes a ghost receives each step: position, velocity, spin and their predictions, five
/// vectors of three doubles.
const GHOST_BYTES: f64 = 120.0;
/// Latency of a message (s) and bandwidth (bytes/s) of the network assumed: an InfiniBand
/// EDR-class cluster interconnect.
const LATENCY_S: f64 = 1.5e-6;
const BANDWIDTH: f64 = 1.0e10;
/// The force-pass instructions a ghost adds, over an owned particle's: callgrind of
/// `compute_forces` on the bonded 20 x 20 x 20 lattice, 2 ranks of 4,000 beads and 400 ghosts
/// each against one half (20 x 20 x 10) alone, 30 steps: 154.3e6 against 143.2e6
/// (docs/performance.md, "Distributed runs"). The pieces' modelled work gives less (0.18 on the
/// 1e5 lattice, in the rounds' table): the crossing bonds cost more than the block cut counts.
const GHOST_COST: f64 = 0.78;
/// Rank counts the model is evaluated at.
const RANKS: [u32; 7] = [1, 2, 8, 64, 216, 512, 1000];
/// Particles a rank in the weak-scaling series, and the sample sizes of the strong ones.
const WEAK_PER_RANK: f64 = 1e5;
const STRONG_SIZES: [f64; 2] = [1e6, 1e8];

/// What the model is computed from.
#[derive(Clone, Debug, Serialize)]
pub struct ModelInputs {
    /// Compute time of a particle-step on one rank (s): one over the 1-rank runs' median rate.
    pub grain_s: f64,
    /// The compute a ghost adds as a fraction of an owned particle's ([`GHOST_COST`]): its
    /// integration and the bonds across the cut (evaluated on both sides).
    pub ghost_cost: f64,
    /// Bytes a ghost receives a step.
    pub ghost_bytes: f64,
    /// Message latency (s), assumed.
    pub latency_s: f64,
    /// Bandwidth (bytes/s), assumed.
    pub bandwidth: f64,
}

impl ModelInputs {
    /// The inputs from the rounds' 1-rank rates (particle-steps/s).
    pub fn measured(rates: impl Iterator<Item = f64>) -> ModelInputs {
        let rate = median(rates).unwrap_or(f64::NAN);
        ModelInputs {
            grain_s: 1.0 / rate,
            ghost_cost: GHOST_COST,
            ghost_bytes: GHOST_BYTES,
            latency_s: LATENCY_S,
            bandwidth: BANDWIDTH,
        }
    }
}

/// The model at one rank count.
#[derive(Clone, Debug, Serialize)]
pub struct Point {
    /// Ranks.
    pub ranks: u32,
    /// Particles each rank owns.
    pub per_rank: f64,
    /// Ghosts each rank holds: one lattice layer (the ghost width, 2 r + skin, is 1.1 bead
    /// diameters) on each of the piece's faces that borders another rank.
    pub ghosts: f64,
    /// Compute of a step (s).
    pub compute_s: f64,
    /// Exchange of a step as built (s): two all-to-all calls (counts, then ghosts: a latency
    /// per rank each) and the drift's all-reduce (two latencies per tree level).
    pub exchange_s: f64,
    /// Exchange of a step with messages to the face neighbours only (s).
    pub neighbour_exchange_s: f64,
    /// Parallel efficiency as built: one rank's time for its particles over this step's.
    pub efficiency: f64,
    /// Parallel efficiency with the neighbour exchange.
    pub neighbour_efficiency: f64,
}

/// The model's series.
#[derive(Clone, Debug, Serialize)]
pub struct Model {
    /// What it is computed from.
    pub inputs: ModelInputs,
    /// Weak scaling: a fixed number of particles a rank.
    pub weak: Vec<Point>,
    /// Strong scaling: one sample over more ranks, by sample size.
    pub strong: Vec<(f64, Vec<Point>)>,
}

/// The faces of a piece that border others after the bisections of `ranks`: one a cut, up to
/// six (a piece inside the sample).
fn cut_faces(ranks: u32) -> f64 {
    f64::from(ranks).log2().ceil().min(6.0)
}

impl Model {
    /// The model of `inputs`.
    pub fn of(inputs: ModelInputs) -> Model {
        let weak = RANKS.iter().map(|&p| point(&inputs, p, WEAK_PER_RANK)).collect();
        let strong = STRONG_SIZES
            .iter()
            .map(|&n| (n, RANKS.iter().map(|&p| point(&inputs, p, n / f64::from(p))).collect()))
            .collect();
        Model { inputs, weak, strong }
    }

    /// The model's section of the report.
    pub fn markdown(&self, s: &mut String) {
        let i = &self.inputs;
        let _ = writeln!(s, "## Scaling to 1,000 ranks: a model\n");
        let _ = writeln!(
            s,
            "Inputs: a particle-step takes {:.3e} s on one rank (the 1-rank runs above); a ghost costs {:.2} of an \
             owned particle's compute (instructions of the force pass measured by callgrind on a 20^3 lattice, \
             docs/performance.md); each ghost receives {} bytes a step; the network is assumed to have {:.1} us latency and \
             {:.0} GB/s bandwidth (InfiniBand EDR class). A piece is a cube of the simple cubic lattice whose \
             faces that border other ranks (one a bisection, at most six) each carry a layer of ghosts. Compute \
             and exchange follow each other, as built; the bisection again as particles migrate is left out \
             (the lattice never migrates), as is the start, where every rank builds the whole world.\n",
            i.grain_s,
            i.ghost_cost,
            i.ghost_bytes,
            i.latency_s * 1e6,
            i.bandwidth / 1e9
        );
        let table = |s: &mut String, points: &[Point]| {
            let _ = writeln!(
                s,
                "| ranks | per rank | ghosts | compute | exchange (as built) | efficiency | exchange (neighbours) | efficiency |"
            );
            let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- |");
            for p in points {
                let _ = writeln!(
                    s,
                    "| {} | {:.3e} | {:.0} | {:.3e} s | {:.3e} s | {:.0} % | {:.3e} s | {:.0} % |",
                    p.ranks,
                    p.per_rank,
                    p.ghosts,
                    p.compute_s,
                    p.exchange_s,
                    100.0 * p.efficiency,
                    p.neighbour_exchange_s,
                    100.0 * p.neighbour_efficiency
                );
            }
            s.push('\n');
        };
        let _ = writeln!(s, "### Weak scaling, {WEAK_PER_RANK:.0e} particles a rank\n");
        table(s, &self.weak);
        if let Some(last) = self.weak.last() {
            let _ = writeln!(
                s,
                "At {} ranks the model gives {:.0} % weak-scaling efficiency as built ({:.0} % with messages to the \
                 face neighbours only): the ghosts' compute costs {:.0} % of a step, the exchange {:.0} %.\n",
                last.ranks,
                100.0 * last.efficiency,
                100.0 * last.neighbour_efficiency,
                100.0 * i.grain_s * i.ghost_cost * last.ghosts / (last.compute_s + last.exchange_s),
                100.0 * last.exchange_s / (last.compute_s + last.exchange_s)
            );
        }
        for (n, points) in &self.strong {
            let _ = writeln!(s, "### Strong scaling, {n:.0e} particles\n");
            table(s, points);
        }
    }
}

/// The model at `ranks` ranks of `per_rank` particles each.
fn point(i: &ModelInputs, ranks: u32, per_rank: f64) -> Point {
    let ghosts = if ranks == 1 { 0.0 } else { cut_faces(ranks) * per_rank.powf(2.0 / 3.0) };
    let compute_s = i.grain_s * (per_rank + i.ghost_cost * ghosts);
    let levels = f64::from(ranks).log2().ceil();
    let bytes_s = ghosts * i.ghost_bytes / i.bandwidth;
    let reduce_s = 2.0 * levels * i.latency_s;
    let (exchange_s, neighbour_exchange_s) = match ranks {
        1 => (0.0, 0.0),
        _ => (
            2.0 * f64::from(ranks) * i.latency_s + bytes_s + reduce_s,
            cut_faces(ranks) * i.latency_s + bytes_s + reduce_s,
        ),
    };
    let alone = i.grain_s * per_rank;
    Point {
        ranks,
        per_rank,
        ghosts,
        compute_s,
        exchange_s,
        neighbour_exchange_s,
        efficiency: alone / (compute_s + exchange_s),
        neighbour_efficiency: alone / (compute_s + neighbour_exchange_s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs() -> ModelInputs {
        ModelInputs::measured([7e6, 6e6, 8e6].into_iter())
    }

    #[test]
    fn one_rank_is_fully_efficient_and_more_ranks_less_so() {
        let model = Model::of(inputs());
        assert_eq!(model.weak[0].efficiency, 1.0);
        assert!(model.weak.windows(2).all(|w| w[1].efficiency <= w[0].efficiency));
        // 1e5 a rank, six faces: 6 x 1e5^(2/3) = 12,927 ghosts, each adding GHOST_COST of a particle.
        let last = model.weak.last().unwrap();
        assert!((last.ghosts - 6.0 * 1e5_f64.powf(2.0 / 3.0)).abs() < 1e-6);
        assert!(last.neighbour_efficiency > last.efficiency, "fewer messages, less latency");
        assert!(last.neighbour_efficiency < 1.0 / (1.0 + GHOST_COST * last.ghosts / 1e5));
    }

    #[test]
    fn strong_scaling_loses_efficiency_as_the_pieces_shrink() {
        let model = Model::of(inputs());
        let (_, small) = &model.strong[0];
        let (_, large) = &model.strong[1];
        let at = |points: &[Point], p: u32| points.iter().find(|x| x.ranks == p).unwrap().efficiency;
        assert!(at(small, 1000) < at(large, 1000), "1e6 over 1,000 ranks: 1,000 a rank");
        assert!(at(small, 1000) < at(small, 8));
    }
}
