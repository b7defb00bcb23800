//! Pins the bond-to-bond strength distributions: 10,000 bonds drawn from each reproduce the
//! requested mean and standard deviation within 2 % (a normal law whose floor cuts little; the
//! experiment's normal law against the moments of the truncated normal; Weibull against its
//! analytic moments through the Gamma function), a constant strength is exact, measured
//! samples are redrawn with replacement, every bond keeps the threshold ratios, and the draws
//! are deterministic in the seed and the pair's ids, whatever order or slots the bonds take.

use grainbond_bond::{BondMaterial, BondSite, BondStore, StrengthDistribution, ThresholdSpec, Thresholds};
use grainbond_geom::ParticleId;
use grainbond_geom::math::Real;
use std::f64::consts::PI;

const BONDS: usize = 10_000;
const D_MEAN: Real = 4e-3;

/// Mean and (population) standard deviation.
fn moments(values: &[Real]) -> (Real, Real) {
    let n = values.len() as Real;
    let mean = values.iter().sum::<Real>() / n;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<Real>() / n;
    (mean, variance.sqrt())
}

/// `BONDS` bonds of `material` along a chain of particles.
fn bonds(material: &BondMaterial) -> BondStore {
    material.create_bonds((0..BONDS as u32).map(|k| (k, k + 1, 1e-6))).unwrap()
}

/// The strengths `seed` gives the `BONDS` bonds of a chain of particles.
fn chain_draws(distribution: &StrengthDistribution, seed: u64) -> Vec<Real> {
    let draws = distribution.draws(seed).unwrap();
    (0..BONDS as u32).map(|k| draws.strength(ParticleId(k), ParticleId(k + 1)).unwrap()).collect()
}

fn tensile_strengths(store: &BondStore) -> Vec<Real> {
    (0..store.len()).map(|k| store.state(k).thresholds.c_n).collect()
}

fn relative(actual: Real, expected: Real) -> Real {
    (actual - expected) / expected
}

/// The error function (Abramowitz and Stegun 7.1.26, error below 1.5e-7).
fn erf(x: Real) -> Real {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly =
        t * (0.254_829_592 + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    (1.0 - poly * (-x * x).exp()).copysign(x)
}

#[test]
fn normal_strengths_reproduce_mean_and_spread_and_keep_the_ratios() {
    let (mean, std_dev) = (0.42, 0.1);
    let material = BondMaterial {
        thresholds: ThresholdSpec::FromStrength { strength: mean, d_mean: D_MEAN },
        strength: StrengthDistribution::Normal { mean, std_dev, floor: 0.05 },
        strength_seed: 7,
        ..BondMaterial::default()
    };
    let store = bonds(&material);
    let c_n = tensile_strengths(&store);
    let (m, s) = moments(&c_n);
    eprintln!(
        "normal: mean {m:.5} N (error {:.3} %), std {s:.5} N (error {:.3} %)",
        100.0 * relative(m, mean),
        100.0 * relative(s, std_dev)
    );
    assert!(relative(m, mean).abs() < 0.02 && relative(s, std_dev).abs() < 0.02);
    assert!(c_n.iter().all(|&c| c >= 0.05));
    for k in 0..store.len() {
        let t = store.state(k).thresholds;
        assert!((t.c_s / t.c_n - 0.5).abs() < 1e-12);
        assert!((t.c_r / t.c_n - 2.0 * D_MEAN).abs() < 1e-12 && t.c_o == t.c_r);
    }
}

#[test]
fn the_experiments_normal_law_is_truncated_at_its_floor() {
    // Mean 421 mN, standard deviation 225 mN: a floor at 10 mN cuts 3.4 % of the draws.
    let (mean, std_dev, floor) = (0.421, 0.225, 0.01);
    let distribution = StrengthDistribution::Normal { mean, std_dev, floor };
    let draws = chain_draws(&distribution, 2024);
    let alpha = (floor - mean) / std_dev;
    let density = (-0.5 * alpha * alpha).exp() / (2.0 * PI).sqrt();
    let kept = 0.5 * (1.0 - erf(alpha / 2.0_f64.sqrt()));
    let lambda = density / kept;
    let truncated_mean = mean + std_dev * lambda;
    let truncated_std = std_dev * (1.0 + alpha * lambda - lambda * lambda).sqrt();
    let (m, s) = moments(&draws);
    eprintln!(
        "truncated normal: mean {m:.5} N (error {:.3} %), std {s:.5} N (error {:.3} %)",
        100.0 * relative(m, truncated_mean),
        100.0 * relative(s, truncated_std)
    );
    assert!(relative(m, truncated_mean).abs() < 0.02 && relative(s, truncated_std).abs() < 0.02);
    assert!(draws.iter().all(|&c| c >= floor));
    // The documented shift: the truncation raises the mean by about 4 % here.
    assert!(m > 1.02 * mean);
    assert_eq!(distribution.nominal_mean(), Some(mean));
}

#[test]
fn weibull_strengths_match_the_analytic_moments() {
    // Gamma(1.5) = sqrt(pi)/2, Gamma(2) = 1, Gamma(1.25) = 0.906402477055477, Gamma(1.5).
    let gamma_1_25 = 0.906_402_477_055_477;
    let gamma_1_5 = PI.sqrt() / 2.0;
    let scale = 0.47;
    for (shape, g1, g2) in [(2.0, gamma_1_5, 1.0), (4.0, gamma_1_25, gamma_1_5)] {
        let mean = scale * g1;
        let std_dev = scale * (g2 - g1 * g1).sqrt();
        let distribution = StrengthDistribution::Weibull { scale, shape };
        let nominal = distribution.nominal_mean().unwrap();
        assert!(relative(nominal, mean).abs() < 1e-13, "Gamma function: {nominal} against {mean}");
        let material = BondMaterial {
            thresholds: ThresholdSpec::FromStrength { strength: mean, d_mean: D_MEAN },
            strength: distribution,
            strength_seed: 11,
            ..BondMaterial::default()
        };
        let (m, s) = moments(&tensile_strengths(&bonds(&material)));
        eprintln!(
            "Weibull k = {shape}: mean {m:.5} N (error {:.3} %), std {s:.5} N (error {:.3} %)",
            100.0 * relative(m, mean),
            100.0 * relative(s, std_dev)
        );
        assert!(relative(m, mean).abs() < 0.02 && relative(s, std_dev).abs() < 0.02);
    }
}

#[test]
fn a_constant_strength_is_exact() {
    let material = BondMaterial::default();
    let store = bonds(&material);
    let expected = Thresholds::from_strength(0.42, D_MEAN);
    assert!((0..store.len()).all(|k| store.state(k).thresholds == expected));
    let draws = StrengthDistribution::Constant.draws(3).unwrap();
    assert_eq!(draws.strength(ParticleId(0), ParticleId(1)), None);
    assert_eq!(draws.factor(ParticleId(0), ParticleId(1)), 1.0);
}

#[test]
fn measured_samples_are_redrawn_with_replacement() {
    let values = vec![0.2, 0.35, 0.9];
    let distribution = StrengthDistribution::Samples { values: values.clone() };
    let sample_mean = (0.2 + 0.35 + 0.9) / 3.0;
    assert!(relative(distribution.nominal_mean().unwrap(), sample_mean).abs() < 1e-15);
    let draws = chain_draws(&distribution, 5);
    for value in &values {
        let share = draws.iter().filter(|d| *d == value).count() as Real / BONDS as Real;
        assert!((share - 1.0 / 3.0).abs() < 0.02, "{value} drawn {share} of the time");
    }
    assert!(draws.iter().all(|d| values.contains(d)));
    assert!(relative(moments(&draws).0, sample_mean).abs() < 0.02);
}

#[test]
fn explicit_thresholds_keep_their_ratios_and_mean() {
    let explicit = Thresholds { c_n: 1.0, c_s: 3.0, c_r: 0.01, c_o: 0.02 };
    let material = BondMaterial {
        thresholds: ThresholdSpec::Explicit(explicit),
        strength: StrengthDistribution::Weibull { scale: 0.47, shape: 4.0 },
        strength_seed: 1,
        ..BondMaterial::default()
    };
    let store = bonds(&material);
    for k in 0..store.len() {
        let t = store.state(k).thresholds;
        let factor = t.c_n / explicit.c_n;
        assert_eq!(t, explicit.scaled(factor));
        assert!((t.c_s / t.c_n - 3.0).abs() < 1e-12 && (t.c_o / t.c_r - 2.0).abs() < 1e-12);
    }
    // Scaled by C_b / C_mean: the mean bond has the explicit thresholds.
    assert!(relative(moments(&tensile_strengths(&store)).0, explicit.c_n).abs() < 0.02);
}

#[test]
fn draws_are_deterministic_in_the_seed() {
    let material = |seed| BondMaterial {
        strength: StrengthDistribution::Normal { mean: 0.421, std_dev: 0.225, floor: 0.01 },
        strength_seed: seed,
        ..BondMaterial::default()
    };
    let first = tensile_strengths(&bonds(&material(42)));
    assert_eq!(first, tensile_strengths(&bonds(&material(42))));
    assert_ne!(first, tensile_strengths(&bonds(&material(43))));
}

#[test]
fn a_bond_draws_the_same_strength_whatever_its_order_and_slots() {
    let material = BondMaterial {
        strength: StrengthDistribution::Normal { mean: 0.421, std_dev: 0.225, floor: 0.01 },
        strength_seed: 9,
        ..BondMaterial::default()
    };
    // Four particles with ids 10..14, stored in two orders: slot k holds id 10 + k, or id 13 - k.
    let pairs = [(10, 11), (10, 12), (11, 13), (12, 13)];
    let site = |order: &dyn Fn(u32) -> u32, (a, b): (u32, u32)| {
        let (i, j) = (order(a), order(b));
        let (lo, hi, ids) = if i < j { (i, j, (a, b)) } else { (j, i, (b, a)) };
        BondSite { slots: (lo, hi), ids: (ParticleId(ids.0), ParticleId(ids.1)), overlap: 0.0 }
    };
    let strengths = |order: &dyn Fn(u32) -> u32| {
        let mut sites: Vec<BondSite> = pairs.iter().map(|&p| site(order, p)).collect();
        sites.sort_by_key(|s| s.slots);
        let store = material.create_bonds(sites.iter().copied()).unwrap();
        let mut by_pair: Vec<((u32, u32), Real)> = (0..store.len())
            .map(|k| {
                let ids = sites[k].ids;
                ((ids.0.0.min(ids.1.0), ids.0.0.max(ids.1.0)), store.state(k).thresholds.c_n)
            })
            .collect();
        by_pair.sort_by_key(|(pair, _)| *pair);
        by_pair
    };
    let forward = strengths(&|id| id - 10);
    let backward = strengths(&|id| 13 - id);
    assert_eq!(forward, backward);
    // The strengths are drawn, not all the same.
    assert!(forward.windows(2).any(|w| w[0].1 != w[1].1), "{forward:?}");
}
