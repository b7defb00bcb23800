//! Pins the validation of bond materials: the paper's defaults (Table 1) are valid and read
//! from an empty scene entry, every bad parameter is refused with an error naming its field
//! (nested ones as `thresholds.c_n` or `strength.mean`), unknown fields are refused, and bonds are
//! not created from an invalid material.

use grainbond_bond::geom::InvalidParameter;
use grainbond_bond::{
    BondError, BondMaterial, BondReference, Criterion, StoreError, StrengthDistribution, ThresholdSpec, Thresholds,
};

fn error(material: BondMaterial) -> InvalidParameter {
    material.validate().unwrap_err()
}

#[test]
fn the_defaults_are_the_papers_table_1() {
    let material = BondMaterial::default();
    material.validate().unwrap();
    assert_eq!((material.k_n, material.k_s, material.k_r, material.k_o), (5.1e7, 5.1e7, 5.1e6, 5.1e6));
    assert_eq!((material.gamma_n, material.gamma_s, material.gamma_r, material.gamma_o), (0.0, 0.0, 0.0, 0.0));
    assert_eq!(material.reference, BondReference::Creation);
    assert_eq!(material.criterion, Criterion::Paraboloid);
    assert_eq!(material.thresholds, ThresholdSpec::FromStrength { strength: 0.42, d_mean: 4e-3 });
    assert_eq!(material.strength, StrengthDistribution::Constant);
    let t = material.thresholds.thresholds();
    assert_eq!((t.c_n, t.c_s), (0.42, 0.21));
    assert!((t.c_r - 3.36e-3).abs() < 1e-18 && t.c_o == t.c_r);
    // An empty scene entry is the default; a full one reads back.
    assert_eq!(ron::from_str::<BondMaterial>("()").unwrap(), material);
    let text = "(criterion: LinearSum, reference: Touching, thresholds: Explicit((c_n: 1.0, c_s: 0.5, c_r: 0.01, c_o: inf)), \
                strength: Weibull(scale: 0.47, shape: 4.0), strength_seed: 9)";
    let scene: BondMaterial = ron::from_str(text).unwrap();
    scene.validate().unwrap();
    assert_eq!(scene.thresholds.thresholds().c_o, f64::INFINITY);
    assert_eq!(scene.strength, StrengthDistribution::Weibull { scale: 0.47, shape: 4.0 });
}

#[test]
fn unknown_fields_are_refused() {
    assert!(ron::from_str::<BondMaterial>("(k_nn: 1.0)").unwrap_err().to_string().contains("k_nn"));
    let err = ron::from_str::<BondMaterial>("(strength: Normal(mean: 0.4, std_dev: 0.1, flor: 0.01))").unwrap_err();
    assert!(err.to_string().contains("flor"), "{err}");
}

#[test]
fn each_bad_field_is_named() {
    let d = BondMaterial::default;
    let cases: Vec<(BondMaterial, &str)> = vec![
        (BondMaterial { k_n: 0.0, ..d() }, "k_n"),
        (BondMaterial { k_s: -1.0, ..d() }, "k_s"),
        (BondMaterial { k_r: f64::NAN, ..d() }, "k_r"),
        (BondMaterial { k_o: f64::INFINITY, ..d() }, "k_o"),
        (BondMaterial { gamma_n: -1.0, ..d() }, "gamma_n"),
        (BondMaterial { gamma_s: -1.0, ..d() }, "gamma_s"),
        (BondMaterial { gamma_r: f64::NAN, ..d() }, "gamma_r"),
        (BondMaterial { gamma_o: -0.5, ..d() }, "gamma_o"),
        (
            BondMaterial { thresholds: ThresholdSpec::FromStrength { strength: -0.42, d_mean: 4e-3 }, ..d() },
            "thresholds.strength",
        ),
        (
            BondMaterial { thresholds: ThresholdSpec::FromStrength { strength: 0.42, d_mean: 0.0 }, ..d() },
            "thresholds.d_mean",
        ),
        (
            BondMaterial {
                thresholds: ThresholdSpec::Explicit(Thresholds { c_n: 1.0, c_s: 1.0, c_r: 1.0, c_o: 0.0 }),
                ..d()
            },
            "thresholds.c_o",
        ),
        (
            BondMaterial {
                thresholds: ThresholdSpec::Explicit(Thresholds { c_n: 1.0, c_s: f64::NAN, c_r: 1.0, c_o: 1.0 }),
                ..d()
            },
            "thresholds.c_s",
        ),
        (
            BondMaterial { strength: StrengthDistribution::Normal { mean: 0.0, std_dev: 0.1, floor: 0.01 }, ..d() },
            "strength.mean",
        ),
        (
            BondMaterial { strength: StrengthDistribution::Normal { mean: 0.4, std_dev: -0.1, floor: 0.01 }, ..d() },
            "strength.std_dev",
        ),
        (
            BondMaterial { strength: StrengthDistribution::Normal { mean: 0.4, std_dev: 0.1, floor: 0.0 }, ..d() },
            "strength.floor",
        ),
        (
            BondMaterial { strength: StrengthDistribution::Normal { mean: 0.4, std_dev: 0.1, floor: 0.5 }, ..d() },
            "strength.floor",
        ),
        (BondMaterial { strength: StrengthDistribution::Weibull { scale: 0.0, shape: 4.0 }, ..d() }, "strength.scale"),
        (BondMaterial { strength: StrengthDistribution::Weibull { scale: 0.4, shape: -4.0 }, ..d() }, "strength.shape"),
        (BondMaterial { strength: StrengthDistribution::Weibull { scale: 0.4, shape: 1e-3 }, ..d() }, "strength.shape"),
        (BondMaterial { strength: StrengthDistribution::Samples { values: vec![] }, ..d() }, "strength.values"),
        (
            BondMaterial { strength: StrengthDistribution::Samples { values: vec![0.3, -0.1] }, ..d() },
            "strength.values[1]",
        ),
    ];
    for (material, field) in cases {
        let error = error(material);
        assert_eq!(error.field, field, "expected an error on {field}, got: {error}");
        assert!(error.to_string().starts_with(&format!("`{field}` must be")), "{error}");
    }
}

#[test]
fn no_bonds_from_an_invalid_material() {
    let material =
        BondMaterial { strength: StrengthDistribution::Samples { values: vec![] }, ..BondMaterial::default() };
    let BondError::Material(error) = material.create_bonds([(0, 1, 0.0)]).unwrap_err() else {
        panic!("an invalid material is a material error")
    };
    assert_eq!(error.field, "strength.values");
    assert!(material.strength.draws(1).is_err());
    // Unsorted pairs are refused too.
    let err = BondMaterial::default().create_bonds([(1, 2, 0.0), (0, 1, 0.0)]).unwrap_err();
    assert!(matches!(err, BondError::Store(StoreError::OutOfOrder { .. })), "{err}");
}
