//! The diameter laws of the generated packings against numbers worked out apart from the
//! generator: 1e5 diameters of a dilute random box (seed fixed) give the truncated log-normal
//! law's median and standard deviation of `ln d` as statrs' normal law computes them, and a
//! sieve curve's mass fraction passing each sieve, each within four standard errors of the
//! sample (computed below). Also: every draw within the truncation, the same seed the same
//! packing, and the refusals of bad parameters naming the field and the value.

use grainbond_geom::math::{Real, Vector};
use grainbond_scene::{Diameters, RandomBoxSpec, Scene, random_in_box};
use statrs::distribution::{Continuous, ContinuousCDF, Normal};

/// Diameters drawn.
const COUNT: u32 = 100_000;

/// Standard errors a sample statistic may lie from its expectation: a deterministic draw (the
/// seed is fixed) that a wrong law would miss by far more.
const TOLERANCE_SE: Real = 4.0;

/// A box of `count` spheres at a solid fraction of about 1e-3, so insertion never retries
/// enough to bias the diameters (a large sphere is as easily placed as a small one).
fn dilute_box(diameters: Diameters, count: u32, seed: u64) -> RandomBoxSpec {
    let volume = Real::from(count) * diameters.mean_cube() * 1e3;
    RandomBoxSpec {
        min: Vector::zeros(),
        max: Vector::repeat(volume.cbrt()),
        count,
        diameters,
        material: "glass".into(),
        seed,
    }
}

/// The diameters of a dilute packing, sorted.
fn draws(diameters: &Diameters, seed: u64) -> Vec<Real> {
    let spheres = random_in_box(&dilute_box(diameters.clone(), COUNT, seed)).unwrap();
    let mut d: Vec<Real> = spheres.iter().map(|s| 2.0 * s.1).collect();
    d.sort_by(Real::total_cmp);
    d
}

/// Mean and standard error of the mean of `values`.
fn mean_and_error(values: impl Iterator<Item = Real> + Clone) -> (Real, Real) {
    let n = values.clone().count() as Real;
    let mean = values.clone().sum::<Real>() / n;
    let variance = values.map(|x| (x - mean).powi(2)).sum::<Real>() / (n - 1.0);
    (mean, (variance / n).sqrt())
}

#[test]
fn log_normal_draws_follow_the_truncated_law() {
    let (median, sigma, min, max) = (4e-3, 0.25, 3e-3, 6e-3);
    let law = Diameters::LogNormal { median, sigma_ln: sigma, min, max };
    let d = draws(&law, 11);
    let n = d.len() as Real;
    assert!(d[0] >= min && d[d.len() - 1] <= max, "draws in [{}, {}]", d[0], d[d.len() - 1]);
    // The truncation reaches both bounds (within 1% of the range).
    assert!(d[0] < min + 3e-5 && d[d.len() - 1] > max - 3e-5);

    // The truncated law of z = (ln d - ln median) / sigma: the standard normal on [a, b].
    let normal = Normal::standard();
    let (a, b) = ((min / median).ln() / sigma, (max / median).ln() / sigma);
    let z_mass = normal.cdf(b) - normal.cdf(a);

    // Median: the quantile at the middle of [Phi(a), Phi(b)]; its sample's standard error
    // 1 / (2 f(m) sqrt(n)), f the density of d at the median.
    let z_median = normal.inverse_cdf(0.5 * (normal.cdf(a) + normal.cdf(b)));
    let expected_median = median * (sigma * z_median).exp();
    let density = normal.pdf(z_median) / (sigma * expected_median * z_mass);
    let median_error = 1.0 / (2.0 * density * n.sqrt());
    let sample_median = 0.5 * (d[d.len() / 2 - 1] + d[d.len() / 2]);
    assert!(
        (sample_median - expected_median).abs() < TOLERANCE_SE * median_error,
        "median {sample_median} against {expected_median} (standard error {median_error:.2e})"
    );

    // Standard deviation of ln d: sigma times the truncated normal's; its sample's standard
    // error sqrt(mu4 - s^4) / (2 s sqrt(n)), with the fourth central moment by Simpson's rule.
    let (pa, pb) = (normal.pdf(a), normal.pdf(b));
    let z_mean = (pa - pb) / z_mass;
    let z_variance = 1.0 + (a * pa - b * pb) / z_mass - z_mean * z_mean;
    let expected_sd = sigma * z_variance.sqrt();
    let steps = 20_000;
    let h = (b - a) / steps as Real;
    let mu4: Real = (0..=steps)
        .map(|k| {
            let z = a + h * k as Real;
            let weight = if k == 0 || k == steps {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            weight * (z - z_mean).powi(4) * normal.pdf(z)
        })
        .sum::<Real>()
        * h
        / 3.0
        / z_mass
        * sigma.powi(4);
    let sd_error = (mu4 - expected_sd.powi(4)).sqrt() / (2.0 * expected_sd * n.sqrt());
    let (log_mean, _) = mean_and_error(d.iter().map(|x| x.ln()));
    let sample_sd = (d.iter().map(|x| (x.ln() - log_mean).powi(2)).sum::<Real>() / (n - 1.0)).sqrt();
    assert!(
        (sample_sd - expected_sd).abs() < TOLERANCE_SE * sd_error,
        "sd of ln d {sample_sd} against {expected_sd} (standard error {sd_error:.2e})"
    );
    // The untruncated law's would be sigma itself, far outside.
    assert!((sample_sd - sigma).abs() > 20.0 * sd_error);

    // The moments the generators and the hourglass read.
    for (k, moment) in [(1, law.mean()), (3, law.mean_cube())] {
        let (sample, error) = mean_and_error(d.iter().map(|x| x.powi(k)));
        assert!((sample - moment).abs() < TOLERANCE_SE * error, "<d^{k}> {sample} against {moment}");
    }
    assert_eq!((law.min(), law.max()), (min, max));
}

#[test]
fn sieve_draws_follow_the_mass_curve() {
    // Fractions passing by mass; nothing between 2 and 2.5 mm.
    let curve = vec![(1e-3, 0.0), (2e-3, 0.1), (2.5e-3, 0.1), (3e-3, 0.45), (4e-3, 0.8), (6e-3, 1.0)];
    let law = Diameters::Sieve(curve.clone());
    let d = draws(&law, 5);
    let mass: Real = d.iter().map(|x| x.powi(3)).sum();
    // The mass fraction passing `sieve` of the sample, and its standard error by the delta
    // method for a ratio of sums: sqrt(sum d^6 (1[d <= sieve] - P)^2) / sum d^3.
    let passing = |sieve: Real| {
        let p = d.iter().filter(|&&x| x <= sieve).map(|x| x.powi(3)).sum::<Real>() / mass;
        let spread: Real =
            d.iter().map(|&x| (x.powi(3) * (Real::from(u8::from(x <= sieve)) - p)).powi(2)).sum::<Real>();
        (p, spread.sqrt() / mass)
    };
    for &(sieve, fraction) in &curve {
        let (p, error) = passing(sieve);
        assert!((p - fraction).abs() <= TOLERANCE_SE * error, "passing {sieve}: {p} against {fraction} ({error:.1e})");
    }
    assert!(d[0] >= 1e-3 && d[d.len() - 1] <= 6e-3);
    assert!(!d.iter().any(|&x| x > 2e-3 && x < 2.5e-3), "a draw where the curve is flat");
    // Linear in ln d between sieves: at the geometric middle of 3 and 4 mm, halfway.
    let (p, error) = passing((3e-3_f64 * 4e-3).sqrt());
    assert!((p - 0.625).abs() <= TOLERANCE_SE * error, "{p}");
    // By number the fine grains dominate: 10% of the mass below 2 mm is most of the spheres.
    let fine = d.iter().filter(|&&x| x <= 2e-3).count() as Real / d.len() as Real;
    assert!(fine > 0.5, "{fine}");
    for (k, moment) in [(1, law.mean()), (3, law.mean_cube())] {
        let (sample, error) = mean_and_error(d.iter().map(|x| x.powi(k)));
        assert!((sample - moment).abs() < TOLERANCE_SE * error, "<d^{k}> {sample} against {moment}");
    }
    assert_eq!((law.min(), law.max()), (1e-3, 6e-3));
}

#[test]
fn the_same_seed_gives_the_same_packing() {
    let laws = [
        Diameters::LogNormal { median: 4e-3, sigma_ln: 0.2, min: 3e-3, max: 5e-3 },
        Diameters::Sieve(vec![(2e-3, 0.0), (3e-3, 0.4), (5e-3, 1.0)]),
    ];
    for law in laws {
        let spec = dilute_box(law, 500, 3);
        let first = random_in_box(&spec).unwrap();
        assert_eq!(first, random_in_box(&spec).unwrap());
        assert_ne!(first, random_in_box(&RandomBoxSpec { seed: 4, ..spec }).unwrap());
    }
}

/// The refusal of a random box of `diameters` in a scene file named `bad.ron`.
fn refusal(diameters: &str) -> String {
    let text = format!(
        r#"Scene(
            name: "box",
            materials: {{ "glass": (density: 2600.0) }},
            particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.1, 0.1, 0.1), count: 10,
                diameters: {diameters}, material: "glass"))],
            time_step: Fixed(1e-6),
            stages: [Run((duration: 1e-5))],
        )"#
    );
    Scene::from_ron(&text, "bad.ron").unwrap_err().to_string()
}

#[test]
fn bad_laws_are_refused_naming_the_field_and_the_value() {
    let at = "bad.ron: `particles[0].diameters";
    let cases = [
        ("LogNormal(median: 4e-3, sigma_ln: 0.0, min: 3e-3, max: 5e-3)", ".sigma_ln`", "(got 0.0)"),
        ("LogNormal(median: -4e-3, sigma_ln: 0.2, min: 3e-3, max: 5e-3)", ".median`", "(got -0.004)"),
        ("LogNormal(median: 4e-3, sigma_ln: 0.2, min: 5e-3, max: 3e-3)", ".max`", "min 0.005, max 0.003"),
        ("LogNormal(median: 4e-3, sigma_ln: 0.01, min: 5e-3, max: 6e-3)", "`", "keeps"),
        ("LogNormal(median: 4e-3, sigma_ln: inf, min: 3e-3, max: 5e-3)", ".sigma_ln`", "(got inf)"),
        ("Sieve([(2e-3, 0.0)])", ".Sieve`", "(got 1)"),
        ("Sieve([(2e-3, 0.0), (2e-3, 1.0)])", ".Sieve[1].diameter`", "0.002 after 0.002"),
        ("Sieve([(2e-3, 0.0), (3e-3, 0.6), (4e-3, 0.5), (5e-3, 1.0)])", ".Sieve[2].fraction`", "0.5 after 0.6"),
        ("Sieve([(2e-3, 0.0), (3e-3, 1.5)])", ".Sieve[1].fraction`", "(got 1.5)"),
        ("Sieve([(2e-3, 0.1), (3e-3, 1.0)])", ".Sieve[0].fraction`", "must be 0 (got 0.1)"),
        ("Sieve([(2e-3, 0.0), (3e-3, 0.9)])", ".Sieve[1].fraction`", "must be 1 (got 0.9)"),
        ("Sieve([(2e-3, 0.0), (NaN, 1.0)])", ".Sieve[1].diameter`", "(got NaN)"),
    ];
    for (law, field, value) in cases {
        let message = refusal(law);
        assert!(message.starts_with(&format!("{at}{field}")) && message.contains(value), "{law}: {message}");
    }
    // The generators, given the same, refuse it the same way.
    let spec = dilute_box(Diameters::Sieve(vec![(2e-3, 0.0), (3e-3, 0.9)]), 10, 1);
    let message = random_in_box(&spec).unwrap_err().to_string();
    assert_eq!(
        message,
        "`diameters.Sieve[1].fraction`: must be 1 (got 0.9): the last point is the coarsest grain, which everything passes"
    );
}
