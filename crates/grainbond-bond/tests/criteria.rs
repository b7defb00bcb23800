//! Pins the three failure criteria on given loads: their values of `g` at known points, the
//! differences between them (independent limits ignore interaction and compression, the
//! linear sum is stricter than the paraboloid), and the dominant mode each reports (the largest
//! term of `g`; tension only when `f_n > 0`).

use grainbond_bond::{
    BondLoads, Criterion, FailureCriterion, FailureMode, IndependentLimits, LinearSum, Paraboloid, Thresholds,
};

const T: Thresholds = Thresholds { c_n: 0.42, c_s: 0.21, c_r: 3.36e-3, c_o: 3.36e-3 };

/// Loads at the given fractions of the thresholds.
fn at(n: f64, s: f64, r: f64, o: f64) -> BondLoads {
    BondLoads { normal: n * T.c_n, shear: s * T.c_s, bending: r * T.c_r, torsion: o * T.c_o }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn values_of_g_at_known_points() {
    let loads = at(0.2, 0.5, 0.3, 0.1);
    assert!(close(Paraboloid.evaluate(&loads, &T).g, 0.2 + 0.25 + 0.09 + 0.01 - 1.0));
    assert!(close(LinearSum.evaluate(&loads, &T).g, 0.2 + 0.5 + 0.3 + 0.1 - 1.0));
    assert!(close(IndependentLimits.evaluate(&loads, &T).g, 0.5 - 1.0));
    // The enum dispatches to the same functions.
    for (criterion, direct) in [
        (Criterion::Paraboloid, Paraboloid.evaluate(&loads, &T)),
        (Criterion::LinearSum, LinearSum.evaluate(&loads, &T)),
        (Criterion::Independent, IndependentLimits.evaluate(&loads, &T)),
    ] {
        assert_eq!(criterion.evaluate(&loads, &T), direct);
    }
    // Every criterion breaks pure tension exactly at C_n, and not below.
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        assert!(close(criterion.evaluate(&at(1.0, 0.0, 0.0, 0.0), &T).g, 0.0));
        assert!(criterion.evaluate(&at(0.999, 0.0, 0.0, 0.0), &T).g < 0.0);
    }
    // At rest g = -1 for all three.
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        assert!(close(criterion.evaluate(&at(0.0, 0.0, 0.0, 0.0), &T).g, -1.0));
    }
}

#[test]
fn independent_limits_ignore_interaction_and_compression() {
    // Every mode at 90 %: the interacting criteria break, independent limits hold.
    let loads = at(0.9, 0.9, 0.9, 0.9);
    assert!(Paraboloid.evaluate(&loads, &T).g > 0.0);
    assert!(LinearSum.evaluate(&loads, &T).g > 0.0);
    assert!(IndependentLimits.evaluate(&loads, &T).g < 0.0);
    // Under strong compression a full shear breaks the independent limits only.
    let loads = at(-3.0, 1.0, 0.0, 0.0);
    assert!(close(IndependentLimits.evaluate(&loads, &T).g, 0.0));
    assert!(Paraboloid.evaluate(&loads, &T).g < 0.0 && LinearSum.evaluate(&loads, &T).g < 0.0);
    // The linear sum is stricter than the paraboloid inside the unit ratios.
    let loads = at(0.0, 0.6, 0.6, 0.0);
    assert!(LinearSum.evaluate(&loads, &T).g > 0.0 && Paraboloid.evaluate(&loads, &T).g < 0.0);
}

#[test]
fn the_dominant_mode_is_the_largest_term() {
    let cases = [
        (at(0.5, 0.6, 0.1, 0.1), FailureMode::Tension, FailureMode::Shear),
        (at(0.2, 0.4, 0.7, 0.1), FailureMode::Bending, FailureMode::Bending),
        (at(0.1, 0.2, 0.3, 0.9), FailureMode::Torsion, FailureMode::Torsion),
        (at(-2.0, 0.3, 0.1, 0.0), FailureMode::Shear, FailureMode::Shear),
    ];
    for (loads, paraboloid, linear) in cases {
        // Paraboloid terms are squared: 0.5 beats 0.6^2 = 0.36.
        assert_eq!(Paraboloid.evaluate(&loads, &T).mode, paraboloid, "{loads:?}");
        assert_eq!(LinearSum.evaluate(&loads, &T).mode, linear, "{loads:?}");
        assert_eq!(IndependentLimits.evaluate(&loads, &T).mode, linear, "{loads:?}");
    }
    // Compression alone names no compressive mode: tension is never the largest there.
    let compressed = at(-5.0, 1e-3, 0.0, 0.0);
    assert_eq!(Paraboloid.evaluate(&compressed, &T).mode, FailureMode::Shear);
}

#[test]
fn an_infinite_threshold_never_breaks_its_mode() {
    let t = Thresholds { c_o: f64::INFINITY, ..T };
    let loads = BondLoads { torsion: 1e6, ..BondLoads::default() };
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        assert!(close(criterion.evaluate(&loads, &t).g, -1.0));
    }
}
