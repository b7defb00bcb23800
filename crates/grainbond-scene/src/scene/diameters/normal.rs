//! The standard normal law, for the log-normal diameters: its CDF, the mass of an interval and
//! its quantile, from libm's `erfc` (pure Rust: the same bits on every platform).

use grainbond_geom::math::Real;
use libm::{erfc, exp, log, sqrt};
use std::f64::consts::{PI, SQRT_2};

/// `Phi(x) = P(X <= x)` of the standard normal law.
pub(crate) fn cdf(x: Real) -> Real {
    0.5 * erfc(-x / SQRT_2)
}

/// `P(a <= X <= b)` (`a <= b`), taken from the tail nearer the window, so that a window far
/// in either tail keeps its digits.
pub(crate) fn mass(a: Real, b: Real) -> Real {
    if a >= 0.0 {
        cdf(-a) - cdf(-b)
    } else if b <= 0.0 {
        cdf(b) - cdf(a)
    } else {
        1.0 - cdf(a) - cdf(-b)
    }
}

/// The quantile `Phi^-1(p)`: Acklam's rational approximation (relative error below 1.2e-9)
/// refined by one Halley step on `erfc`, to within a few ulps; `-inf` at 0, `+inf` at 1.
pub(crate) fn quantile(p: Real) -> Real {
    const A: [Real; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [Real; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [Real; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [Real; 4] =
        [7.784_695_709_041_462e-3, 3.224_671_290_700_398e-1, 2.445_134_137_142_996, 3.754_408_661_907_416];
    const LOW: Real = 0.024_25;
    if p <= 0.0 {
        return Real::NEG_INFINITY;
    }
    if p >= 1.0 {
        return Real::INFINITY;
    }
    let tail = |q: Real| {
        let t = sqrt(-2.0 * log(q));
        (((((C[0] * t + C[1]) * t + C[2]) * t + C[3]) * t + C[4]) * t + C[5])
            / ((((D[0] * t + D[1]) * t + D[2]) * t + D[3]) * t + 1.0)
    };
    let x = if p < LOW {
        tail(p)
    } else if p > 1.0 - LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    let e = cdf(x) - p;
    let u = e * sqrt(2.0 * PI) * exp(0.5 * x * x);
    x - u / (1.0 + 0.5 * x * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_law_matches_its_tables() {
        // Values of the law to 30 digits (mpmath: ncdf, erfinv).
        assert!((cdf(1.0) - 0.841_344_746_068_543).abs() < 1e-15);
        assert!((cdf(-3.0) - 0.001_349_898_031_630_095).abs() < 1e-17);
        assert!((quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-14);
        assert!((quantile(1e-10) + 6.361_340_902_404_056).abs() < 1e-12);
        assert!((mass(8.0, 9.0) - 6.219_831_985_865_83e-16).abs() < 1e-28);
        assert_eq!((quantile(0.0), quantile(1.0)), (Real::NEG_INFINITY, Real::INFINITY));
        for p in [1e-300, 1e-5, 0.02, 0.3, 0.5, 0.77, 0.99] {
            assert!((cdf(quantile(p)) / p - 1.0).abs() < 1e-13, "{p}");
        }
    }
}
