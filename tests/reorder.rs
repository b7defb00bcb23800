//! Pins the Morton reordering of scattered particles (issue: performance): a random packing of
//! 5,000 bonded beads, listed in scrambled order, is stored along the Morton curve at its first
//! neighbour-list build. It then moves as the same packing kept in scene order does (positions
//! by id to a nanometre after 300 steps, the same bonds and contacts), selections by id take
//! the same beads, its bonds lie close in memory, and a checkpoint of it resumes bitwise.

mod common;

use grainbond::World;

/// The beads of a random packing, listed in a scrambled order (`7919 k mod 5000`).
fn scrambled_beads() -> String {
    let packing = common::scene(
        r#"Scene(
        name: "packing",
        materials: { "glass": (density: 2600.0) },
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.08, 0.08, 0.08), count: 5000,
            diameters: Uniform(3.6e-3, 4e-3), material: "glass", seed: 3))],
        time_step: Fixed(1e-6),
        stages: [Run((duration: 1e-6))],
    )"#,
    );
    let beads = packing.build_particles().unwrap();
    let beads: Vec<String> = (0..beads.len())
        .map(|k| &beads[k * 7919 % beads.len()])
        .map(|b| {
            format!(
                "(position: ({:?}, {:?}, {:?}), radius: {:?}, material: \"glass\")",
                b.position.x, b.position.y, b.position.z, b.radius
            )
        })
        .collect();
    beads.join(",\n")
}

fn scene(reorder: bool) -> grainbond_scene::Scene {
    common::scene(&format!(
        r#"Scene(
        name: "scattered",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5), mu_r: 0.1, mu_o: 0.1),
            bond: Some((thresholds: FromStrength(strength: 50.0, d_mean: 4e-3))),
        ) }},
        particles: [Explicit([{beads}])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        neighbor: (reorder: {reorder}),
        time_step: Auto(0.3),
        stages: [
            Bond((material: "glass", tolerance: 1.5e-3)),
            Assign((group: "held", select: Ids([0, 1, 4999]), motion: Some(Fixed))),
            Run((duration: 1e-3)),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
        beads = scrambled_beads(),
    ))
}

fn run(reorder: bool) -> World {
    let outcome = grainbond::run_scene(&scene(reorder), None).unwrap();
    assert!(outcome.summary.steps >= 300, "only {} steps", outcome.summary.steps);
    outcome.world
}

/// The mean index distance of the bonded pairs over `N^(2/3)`.
fn scatter(world: &World) -> f64 {
    let store = &world.bonds.as_ref().unwrap().store;
    let spread: f64 = (0..store.len()).map(|k| store.pair(k)).map(|(i, j)| (j - i) as f64).sum();
    spread / store.len() as f64 / (world.particles.len() as f64).powf(2.0 / 3.0)
}

#[test]
fn reordered_packing_moves_as_the_one_in_scene_order() {
    let (kept, sorted) = (run(false), run(true));
    let n = kept.particles.len();
    assert!((0..n).all(|slot| kept.id(slot) == slot as u32));
    assert!((0..n).filter(|&slot| sorted.id(slot) != slot as u32).count() > n / 2, "the packing was reordered");
    assert!(scatter(&kept) > 2.0 && scatter(&sorted) < 1.0, "bonds {} -> {}", scatter(&kept), scatter(&sorted));

    let (b_kept, b_sorted) = (kept.bonds.as_ref().unwrap(), sorted.bonds.as_ref().unwrap());
    assert!(b_kept.store.len() > n, "a bonded packing: {} bonds", b_kept.store.len());
    assert_eq!(b_sorted.store.len(), b_kept.store.len());
    assert_eq!(b_sorted.store.intact(), b_kept.store.intact());
    assert_eq!(sorted.contact_count(), kept.contact_count());
    let slots = sorted.slots();
    let mut largest_motion: f64 = 0.0;
    let initial = grainbond_scene::Scene::build_particles(&scene(false)).unwrap();
    for id in 0..n {
        let (a, b) = (kept.particles.position[id], sorted.particles.position[slots[id] as usize]);
        assert!((a - b).norm() < 1e-9, "bead {id}: {a} vs {b}");
        assert_eq!(kept.particles.radius[id], sorted.particles.radius[slots[id] as usize]);
        largest_motion = largest_motion.max((a - initial[id].position).norm());
    }
    assert!(largest_motion > 1e-7, "the packing moved: {largest_motion} m");
    let held: Vec<u32> = sorted.group("held").unwrap().members.iter().map(|&slot| sorted.id(slot as usize)).collect();
    let mut held = held;
    held.sort_unstable();
    assert_eq!(held, [0, 1, 4999]);
    for id in [0, 1, 4999] {
        assert_eq!(sorted.particles.velocity[slots[id] as usize], grainbond_geom::math::Vector::zeros());
    }

    // A checkpoint of the reordered world resumes bitwise.
    let mut resumed: World = ron::from_str(&ron::to_string(&sorted).unwrap()).unwrap();
    resumed.restore();
    let mut stepped = sorted;
    for _ in 0..20 {
        stepped.step();
        resumed.step();
    }
    assert!(ron::to_string(&stepped).unwrap() == ron::to_string(&resumed).unwrap(), "resumed run differs");
}
