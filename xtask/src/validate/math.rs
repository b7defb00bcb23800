//! Small numerical helpers of the checks.

use statrs::distribution::{Continuous, ContinuousCDF, Normal};
use statrs::statistics::Statistics;

pub use grainbond_suite::contact_cases::bead_mass;

/// Mean and sample standard deviation (zero for a single value).
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    let sd = if values.len() > 1 { values.std_dev() } else { 0.0 };
    (values.mean(), sd)
}

/// The standard normal density.
pub fn normal_pdf(x: f64) -> f64 {
    Normal::standard().pdf(x)
}

/// The standard normal distribution function.
pub fn normal_cdf(x: f64) -> f64 {
    Normal::standard().cdf(x)
}

/// Mean and standard deviation of the normal law `N(mean, sd)` truncated below at `floor`.
pub fn truncated_normal_moments(mean: f64, sd: f64, floor: f64) -> (f64, f64) {
    let alpha = (floor - mean) / sd;
    let lambda = normal_pdf(alpha) / (1.0 - normal_cdf(alpha));
    let var = sd * sd * (1.0 + alpha * lambda - lambda * lambda);
    (mean + sd * lambda, var.sqrt())
}

/// `count` values from `lo` to `hi`, evenly spaced on a log scale.
pub fn log_space(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let (a, b) = (lo.ln(), hi.ln());
    (0..count).map(|k| (a + (b - a) * k as f64 / (count - 1).max(1) as f64).exp()).collect()
}

/// Counts of `values` in `bins` bins of `width` from `lo`, and the counts below and above them.
pub fn histogram(values: &[f64], lo: f64, width: f64, bins: usize) -> (Vec<usize>, usize, usize) {
    let mut counts = vec![0; bins];
    let (mut below, mut above) = (0, 0);
    for &v in values {
        let k = ((v - lo) / width).floor();
        if k < 0.0 {
            below += 1;
        } else if k >= bins as f64 {
            above += 1;
        } else {
            counts[k as usize] += 1;
        }
    }
    (counts, below, above)
}

/// The least-squares slope of `ln y` against `ln x`: the order `p` of `y ~ x^p`.
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points.iter().map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / n, logs.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (logs.len() >= 2 && sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_counts_each_value_once() {
        let (counts, below, above) = histogram(&[-3.0, -1.0, -0.5, 0.0, 0.25, 1.99, 2.0, 7.0], -1.0, 1.0, 3);
        assert_eq!(counts, vec![2, 2, 1]);
        assert_eq!((below, above), (1, 2));
    }

    #[test]
    fn normal_cdf_matches_tabulated_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.0) - 0.841_344_746).abs() < 1e-7);
        assert!((normal_cdf(-1.959_963_985) - 0.025).abs() < 1e-7);
    }

    #[test]
    fn truncation_far_below_changes_nothing() {
        let (m, s) = truncated_normal_moments(1.0, 0.1, 0.0);
        assert!((m - 1.0).abs() < 1e-12 && (s - 0.1).abs() < 1e-12);
        // Truncated at the mean: the half-normal, mean sd sqrt(2/pi), variance sd^2 (1 - 2/pi).
        let (m, s) = truncated_normal_moments(0.0, 1.0, 0.0);
        assert!((m - (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-6);
        assert!((s - (1.0 - 2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-6);
    }

    #[test]
    fn log_log_slope_reads_the_power_of_a_power_law() {
        let points: Vec<(f64, f64)> = [0.1, 0.2, 0.5, 1.0].iter().map(|&x| (x, 3.0 * x * x)).collect();
        assert!((log_log_slope(&points).unwrap() - 2.0).abs() < 1e-12);
        assert!(log_log_slope(&points[..1]).is_none());
    }
}
