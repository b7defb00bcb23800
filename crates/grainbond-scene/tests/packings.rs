//! Pins the generated packings bit for bit: the insertion grid is only an acceleration
//! structure (the accept test is a boolean over every nearby placed sphere), so sizing it by
//! the particle count rather than the region's volume leaves every packing as it was. The
//! digests were computed at commit b6a56ad, before the grid changed; random boxes are also
//! compared with a brute-force insertion that has no grid at all. Also pins how the generators
//! refuse what they cannot do: quickly, with a reason.

use grainbond_geom::math::{Real, Vector};
use grainbond_geom::morton_order;
use grainbond_scene::{
    Diameters, PackingError, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec, Scene, random_in_axisymmetric,
    random_in_box, random_in_cylinder,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::Path;
use std::time::{Duration, Instant};

/// FNV-1a over the bits of every centre coordinate and radius, in order.
fn digest(spheres: &[(Vector, Real)]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for (x, r) in spheres {
        for value in [x.x, x.y, x.z, *r] {
            for byte in value.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
}

fn glass_box(min: Vector, max: Vector, count: u32, diameters: Diameters, seed: u64) -> RandomBoxSpec {
    RandomBoxSpec { min, max, count, diameters, material: "glass".into(), seed }
}

fn cylinder(count: u32) -> RandomCylinderSpec {
    RandomCylinderSpec {
        base: Vector::new(0.1, -0.2, 0.0),
        radius: 0.02,
        height: 0.05,
        count,
        diameters: Diameters::Constant(0.003),
        material: "glass".into(),
        seed: 5,
    }
}

/// Sequential random insertion as `random_in_box` draws it, each candidate tested against
/// every sphere placed so far, then put in Morton order with a cell of the largest diameter.
fn brute_force_box(spec: &RandomBoxSpec) -> Vec<(Vector, Real)> {
    let mut rng = Pcg64::seed_from_u64(spec.seed);
    let extent = spec.max - spec.min;
    let mut placed: Vec<(Vector, Real)> = Vec::new();
    for _ in 0..spec.count {
        let radius = 0.5
            * match spec.diameters {
                Diameters::Constant(d) => d,
                Diameters::Uniform(min, max) => min + (max - min) * rng.random::<Real>(),
                ref other => panic!("the brute-force insertion draws constant and uniform diameters, not {other:?}"),
            };
        let inner = extent - Vector::repeat(2.0 * radius);
        let accepted = (0..10_000).find_map(|_| {
            let x = spec.min
                + Vector::repeat(radius)
                + inner.component_mul(&Vector::new(rng.random(), rng.random(), rng.random()));
            placed.iter().all(|(y, b)| (x - y).norm() >= radius + b).then_some(x)
        });
        placed.push((accepted.expect("the test packings fit"), radius));
    }
    let centres: Vec<Vector> = placed.iter().map(|p| p.0).collect();
    morton_order(&centres, spec.diameters.max()).into_iter().map(|k| placed[k as usize]).collect()
}

#[test]
fn the_packings_are_those_of_the_volume_sized_grid() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/hourglass.ron");
    let particles = Scene::from_file(&path).unwrap().build_particles().unwrap();
    let hourglass: Vec<(Vector, Real)> = particles.iter().map(|p| (p.position, p.radius)).collect();
    assert_eq!((hourglass.len(), digest(&hourglass)), (1351, 0xa818_cf39_6a56_8675), "data/scenes/hourglass.ron");

    let spec = glass_box(
        Vector::new(-0.01, 0.0, 0.02),
        Vector::new(0.03, 0.02, 0.05),
        2000,
        Diameters::Uniform(0.001, 0.002),
        11,
    );
    let spheres = random_in_box(&spec).unwrap();
    assert_eq!((spheres.len(), digest(&spheres)), (2000, 0x8469_d1c1_afa6_d9e5), "box");

    let spheres = random_in_cylinder(&cylinder(1000)).unwrap();
    assert_eq!((spheres.len(), digest(&spheres)), (1000, 0x2343_7e14_d8c1_3222), "cylinder");

    let spec = RandomAxisymmetricSpec {
        base: Vector::zeros(),
        profile: vec![(0.0, 0.01), (0.02, 0.004), (0.05, 0.012)],
        count: 300,
        diameters: Diameters::Uniform(0.001, 0.0025),
        material: "glass".into(),
        seed: 9,
    };
    let spheres = random_in_axisymmetric(&spec).unwrap();
    assert_eq!((spheres.len(), digest(&spheres)), (300, 0x039f_7b33_5897_a40a), "axisymmetric");
}

#[test]
fn random_boxes_match_a_brute_force_insertion() {
    // Dense (a grid cell about a diameter) and dilute (cells of metres for 4 mm spheres).
    let dense = glass_box(Vector::zeros(), Vector::repeat(0.03), 800, Diameters::Uniform(0.002, 0.003), 2);
    let dilute = glass_box(Vector::zeros(), Vector::repeat(30.0), 100, Diameters::Constant(0.004), 3);
    for spec in [dense, dilute] {
        let spheres = random_in_box(&spec).unwrap();
        assert_eq!(spheres.len(), spec.count as usize);
        assert!(spheres == brute_force_box(&spec), "{} spheres in a box of {} m", spec.count, spec.max.x);
    }
}

#[test]
fn a_few_spheres_in_a_30_m_box_are_placed_at_once() {
    // The grid of the box's volume would have had 7,500^3 cells of 4 mm: terabytes.
    let text = r#"Scene(
        name: "sparse",
        materials: { "glass": (density: 2600.0) },
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (30.0, 30.0, 30.0), count: 100,
            diameters: Constant(0.004), material: "glass", seed: 4))],
        time_step: Fixed(1e-6),
        stages: [Run((duration: 1e-3))],
    )"#;
    let scene = Scene::from_ron(text, "sparse.ron").unwrap();
    let start = Instant::now();
    let particles = scene.build_particles().unwrap();
    assert!(start.elapsed() < Duration::from_secs(1), "{:?}", start.elapsed());
    assert_eq!(particles.len(), 100);
    for (k, p) in particles.iter().enumerate() {
        assert!(p.position.iter().all(|&c| (0.002..=29.998).contains(&c)), "{k} outside the box");
        assert!(particles[..k].iter().all(|q| (p.position - q.position).norm() >= 0.004), "{k} overlaps");
    }
}

#[test]
fn a_packing_that_jams_fails_as_before() {
    let error = random_in_cylinder(&cylinder(1500)).unwrap_err();
    assert_eq!(error, PackingError::Jammed { placed: 1369, count: 1500 });
    assert_eq!(error.to_string(), "placed only 1369 of 1500 spheres: the region is too full for random insertion");
    assert_eq!(
        PackingError::OverBudget { placed: 1369, count: 1500 }.to_string(),
        "placed only 1369 of 1500 spheres after 1000 attempts a sphere on average: the region is too full for random \
         insertion (it jams near a solid fraction of 0.38)"
    );
}

#[test]
fn an_impossible_fill_is_refused_before_any_sphere_is_placed() {
    let start = Instant::now();
    let count = u32::MAX;
    let error = random_in_box(&glass_box(Vector::zeros(), Vector::repeat(0.1), count, Diameters::Constant(0.004), 1))
        .unwrap_err();
    assert!(matches!(error, PackingError::Overfilled { count: u32::MAX, .. }), "{error:?}");
    let message = error.to_string();
    assert!(message.contains("4294967295 spheres") && message.contains("0.74"), "{message}");
    // A million beads in the hourglass.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/hourglass.ron");
    let text = std::fs::read_to_string(path).unwrap().replacen("count: 1351", "count: 1000000", 1);
    let error = Scene::from_ron(&text, "crowded.ron").unwrap().build_particles().unwrap_err().to_string();
    assert!(error.starts_with("crowded.ron: `particles[0]`:") && error.contains("1000000 spheres"), "{error}");
    assert!(start.elapsed() < Duration::from_millis(500), "{:?}", start.elapsed());
}

#[test]
fn the_generators_refuse_what_they_cannot_use() {
    let unit = || glass_box(Vector::zeros(), Vector::repeat(0.1), 10, Diameters::Constant(0.01), 1);
    let cases = [
        RandomBoxSpec { min: Vector::new(f64::NAN, 0.0, 0.0), ..unit() },
        RandomBoxSpec { max: Vector::new(0.1, 0.1, f64::INFINITY), ..unit() },
        RandomBoxSpec { max: Vector::new(0.1, -0.1, 0.1), ..unit() },
        RandomBoxSpec { diameters: Diameters::Constant(0.0), ..unit() },
        RandomBoxSpec { diameters: Diameters::Uniform(0.02, 0.01), ..unit() },
        RandomBoxSpec { diameters: Diameters::Constant(f64::NAN), ..unit() },
    ];
    for spec in &cases {
        assert!(random_in_box(spec).is_err(), "{spec:?}");
    }
    let message = |spec: &RandomBoxSpec| random_in_box(spec).unwrap_err().to_string();
    assert_eq!(
        message(&cases[0]),
        "the region must be finite with a positive extent (got corners (NaN, 0.0, 0.0) and (0.1, 0.1, 0.1))"
    );
    assert_eq!(message(&cases[4]), "`diameters`: needs min <= max (got Uniform(0.02, 0.01))");
    let too_large = glass_box(Vector::zeros(), Vector::new(1.0, 1.0, 0.1), 1, Diameters::Constant(0.2), 1);
    assert_eq!(random_in_box(&too_large).unwrap_err(), PackingError::DoesNotFit { diameter: 0.2 });
    assert_eq!(message(&too_large), "a sphere of diameter 0.2 does not fit in the region");
    let empty = RandomAxisymmetricSpec {
        base: Vector::zeros(),
        profile: vec![],
        count: 3,
        diameters: Diameters::Constant(0.01),
        material: "glass".into(),
        seed: 0,
    };
    assert_eq!(random_in_axisymmetric(&empty).unwrap_err(), PackingError::EmptyProfile);
    let single = RandomAxisymmetricSpec { profile: vec![(0.0, 0.1)], ..empty };
    assert!(random_in_axisymmetric(&single).is_err());
    assert_eq!(single.min_radius(0.0, 0.0), None);
}
