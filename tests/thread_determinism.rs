//! Pins bitwise reproducibility across thread counts (issue: performance): the same bonded
//! scene — contacts, walls, bonds breaking — run under rayon pools of 1, 2 and 4 threads ends
//! in byte-identical states. Forces are gathered per particle in a fixed order, never summed
//! in thread order, so nothing may differ. So too across the builds of the hot loops
//! (baseline, AVX2, AVX-512, as the processor has them): every build does the same IEEE
//! operations, so a run gives the same bits on every processor. And with the other workers
//! polling through the run rather than sleeping (`AwakeWorkers`), which moves work between
//! threads only.

mod common;

use grainbond_geom::isa::Build;

fn final_state(threads: usize) -> String {
    final_state_in(threads, None, false)
}

/// The final state on `threads` threads, with the hot loops of `build` where one is given,
/// the other workers kept polling where `awake`.
fn final_state_in(threads: usize, build: Option<Build>, awake: bool) -> String {
    let scene = common::scene(
        r#"Scene(
        name: "threads",
        materials: { "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5), mu_r: 0.1, mu_o: 0.1),
            bond: Some((strength: Normal(mean: 0.05, std_dev: 0.02, floor: 0.005), strength_seed: 11)),
        ) },
        particles: [Lattice((origin: (0.00199, 0.002, 0.00199), spacing: 0.003999, counts: (14, 14, 14), radius: 0.002, material: "glass"))],
        walls: {
            "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "side": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (1.0, 0.0, 0.0))), material: "glass"),
        },
        time_step: Auto(0.5),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "top", select: Region(HalfSpace(point: (0.0, 0.0, 0.053), normal: (0.0, 0.0, 1.0))),
                motion: Some(Driven((0.02, 0.0, 0.1))))),
            Run((duration: 3e-4)),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .start_handler(move |_| build.into_iter().for_each(Build::cap_this_thread))
        .build()
        .unwrap();
    if let Some(build) = build {
        assert_eq!(pool.install(Build::widest), build, "the pool's threads run the build asked for");
    }
    let outcome = pool
        .install(|| {
            let awake = awake.then(grainbond::AwakeWorkers::start);
            if let Some(awake) = &awake {
                assert_eq!(awake.polling(), threads - 1, "every other worker polls");
            }
            grainbond::run_scene(&scene, None)
        })
        .unwrap();
    let bonds = outcome.summary.bonds.as_ref().unwrap();
    assert!(bonds.broken.total() > 100, "only {} bonds broke", bonds.broken.total());
    assert!(outcome.world.contact_count() > 20, "too few contacts to test their gather");
    ron::to_string(&outcome.world).unwrap()
}

#[test]
fn one_two_and_four_threads_give_identical_states() {
    let one = final_state(1);
    assert!(one == final_state(2), "2 threads differ from 1");
    assert!(one == final_state(4), "4 threads differ from 1");
    assert!(one == final_state_in(2, None, true), "2 threads with awake workers differ from 1");
}

#[test]
fn every_build_of_the_hot_loops_gives_identical_states() {
    let widest = final_state(2);
    for build in Build::available() {
        assert!(widest == final_state_in(2, Some(build), false), "the {build:?} build differs from the widest");
    }
}
