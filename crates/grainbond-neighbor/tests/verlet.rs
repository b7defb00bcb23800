//! Pins the Verlet-list contract: under many small random displacements,
//! every pair that overlaps at any step is in `pairs()`, and the list is
//! rebuilt exactly when the test's own bookkeeping says some particle moved
//! more than half the skin since the last build (or on the first call, a
//! change of particle count, or `force_rebuild`). Right after each rebuild
//! the list equals the brute-force list at cutoff `skin`.

mod common;

use common::{assert_sorted_pairs, random_spheres, rng};
use grainbond_neighbor::{VerletList, brute_force_pairs};
use nalgebra::Vector3;
use rand::Rng;

const R: f64 = 1.0e-3;

#[test]
fn overlapping_pairs_stay_listed_and_rebuilds_follow_displacements() {
    let skin = 0.3 * R;
    let step = 0.01 * R;
    let (mut positions, radii) = random_spheres(42, 400, R, 0.3, [1.0; 3]);
    let mut rng = rng(43);
    // A common drift per particle plus noise, so pairs really approach.
    let drift: Vec<Vector3<f64>> =
        (0..positions.len()).map(|_| Vector3::from_fn(|_, _| rng.random_range(-0.5 * step..0.5 * step))).collect();

    let mut verlet = VerletList::new(skin);
    assert_eq!(verlet.skin(), skin);
    let mut reference: Option<Vec<Vector3<f64>>> = None;
    let mut expected_rebuilds = 0;
    let mut overlaps_seen = 0;
    for t in 0..2000 {
        let expected = match &reference {
            None => true,
            Some(x0) => positions.iter().zip(x0).any(|(x, x0)| (x - x0).norm_squared() > 0.25 * skin * skin),
        };
        let rebuilt = verlet.update(&positions, &radii);
        assert_eq!(rebuilt, expected, "step {t}");
        if rebuilt {
            expected_rebuilds += 1;
            reference = Some(positions.clone());
            assert_eq!(verlet.pairs(), brute_force_pairs(&positions, &radii, skin), "step {t}");
        }
        assert_eq!(verlet.rebuild_count(), expected_rebuilds);

        let overlapping = brute_force_pairs(&positions, &radii, 0.0);
        overlaps_seen += overlapping.len();
        for pair in &overlapping {
            assert!(verlet.pairs().binary_search(pair).is_ok(), "step {t}: overlapping {pair:?} missing");
        }

        for (x, v) in positions.iter_mut().zip(&drift) {
            *x += v + Vector3::from_fn(|_, _| rng.random_range(-step..step));
        }
    }
    assert_sorted_pairs(verlet.pairs());
    assert!(overlaps_seen > 10_000, "{overlaps_seen} overlaps: test too dilute");
    // The criterion must have been exercised both ways.
    assert!((10..1000).contains(&expected_rebuilds), "{expected_rebuilds} rebuilds");
}

/// Told how far particles moved, the list rebuilds at the same steps as when it looks every
/// time, in a sample where most particles sit still and a few move in bursts.
#[test]
fn told_moves_rebuild_at_the_same_steps() {
    let skin = 0.3 * R;
    let (mut positions, radii) = random_spheres(7, 300, R, 0.3, [1.0; 3]);
    let mut rng = rng(8);
    let (mut looking, mut told) = (VerletList::new(skin), VerletList::new(skin));
    let mut rebuilds = 0;
    for t in 0..3000 {
        let moved = positions.clone();
        let burst = if (t / 100) % 3 == 0 { 0.02 * R } else { 1e-4 * R };
        for x in positions.iter_mut().step_by(7) {
            *x += Vector3::from_fn(|_, _| rng.random_range(-burst..burst));
        }
        let farthest = positions.iter().zip(&moved).map(|(x, x0)| (x - x0).norm()).fold(0.0, f64::max);
        let rebuilt = looking.update(&positions, &radii);
        assert_eq!(told.update_moved(&positions, &radii, farthest), rebuilt, "step {t}");
        assert_eq!(told.pairs(), looking.pairs(), "step {t}");
        rebuilds += usize::from(rebuilt);
    }
    assert!((5..500).contains(&rebuilds), "{rebuilds} rebuilds");
}

#[test]
fn rebuild_triggers() {
    let (positions, radii) = random_spheres(1, 100, R, 0.4, [1.0; 3]);
    let mut verlet = VerletList::new(0.2 * R);
    assert!(verlet.pairs().is_empty());
    assert!(verlet.update(&positions, &radii), "first call builds");
    assert!(!verlet.update(&positions, &radii), "no motion, no rebuild");

    let mut moved = positions.clone();
    moved[17].z += 0.099 * R; // just under half the skin
    assert!(!verlet.update(&moved, &radii));
    moved[17].z += 0.002 * R; // just over
    assert!(verlet.update(&moved, &radii));

    verlet.force_rebuild();
    assert!(verlet.update(&moved, &radii), "forced");
    assert!(!verlet.update(&moved, &radii));

    assert!(verlet.update(&moved[..99], &radii[..99]), "particle count changed");
    assert!(verlet.pairs().iter().all(|&[_, j]| j < 99));
    assert_eq!(verlet.rebuild_count(), 4);
}
