//! The Mohr-Coulomb envelope from triaxial peaks: the friction angle and cohesion of the line
//! `sigma_1 = a sigma_3 + b` fitted by least squares through the peaks at several confinements.
//!
//! The envelope `tau = c + sigma tan(phi)` touches the Mohr circle of a peak `(sigma_3,
//! sigma_1)` where `sigma_1 = sigma_3 (1 + sin phi)/(1 - sin phi) + 2 c cos phi/(1 - sin phi)`,
//! a line in `sigma_3` of slope `a = (1 + sin phi)/(1 - sin phi)` and intercept
//! `b = 2 c cos phi/(1 - sin phi)`: hence `sin phi = (a - 1)/(a + 1)` and
//! `c = b (1 - sin phi)/(2 cos phi)` (docs/model.md section 6, "Compression tests").

/// The friction angle and cohesion of a set of triaxial peaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MohrCoulomb {
    /// The friction angle (degrees).
    pub phi_deg: f64,
    /// The cohesion (Pa).
    pub cohesion_pa: f64,
    /// The fitted slope `a` of `sigma_1` against `sigma_3`.
    pub slope: f64,
    /// The fitted intercept `b` (Pa).
    pub intercept_pa: f64,
}

/// The envelope through peaks `(sigma_3, sigma_1)` (Pa, compression positive); `None` with
/// fewer than two distinct confinements or a slope below one (no friction angle: the peaks do
/// not rise with the confinement as fast as the confinement itself).
pub fn fit(peaks: &[(f64, f64)]) -> Option<MohrCoulomb> {
    let n = peaks.len() as f64;
    let (mx, my) = peaks.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = peaks.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = peaks.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    if peaks.len() < 2 || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept_pa = my - slope * mx;
    if slope < 1.0 || !slope.is_finite() {
        return None;
    }
    let sin_phi = (slope - 1.0) / (slope + 1.0);
    let phi = sin_phi.asin();
    let cohesion_pa = intercept_pa * (1.0 - sin_phi) / (2.0 * phi.cos());
    Some(MohrCoulomb { phi_deg: phi.to_degrees(), cohesion_pa, slope, intercept_pa })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Peaks made from a known envelope (phi = 30 degrees, c = 5 kPa) give it back; a slope
    /// below one and a single confinement give none.
    #[test]
    fn peaks_on_an_envelope_give_its_angle_and_cohesion() {
        let (phi, c) = (30f64.to_radians(), 5000.0);
        let s = phi.sin();
        let sigma_1 = |s3: f64| s3 * (1.0 + s) / (1.0 - s) + 2.0 * c * phi.cos() / (1.0 - s);
        let peaks: Vec<(f64, f64)> = [5e3, 1e4, 2e4].iter().map(|&s3| (s3, sigma_1(s3))).collect();
        let fitted = fit(&peaks).expect("three confinements");
        assert!((fitted.phi_deg - 30.0).abs() < 1e-9, "{fitted:?}");
        assert!((fitted.cohesion_pa / c - 1.0).abs() < 1e-9, "{fitted:?}");
        // sigma_1 = 3 sigma_3 + 2 c sqrt(3) at 30 degrees.
        assert!((fitted.slope - 3.0).abs() < 1e-12);
        assert!(fit(&[(1e4, 5e4)]).is_none());
        assert!(fit(&[(1e4, 5e4), (2e4, 5.5e4)]).is_none());
    }
}
