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

/// The scene: a bonded block between two walls, its top driven, run for 3e-4 s; bonds break
/// and contacts come. With `run` false, it stops before the Run stage.
fn scene(run: bool) -> grainbond_scene::Scene {
    let run = if run { "Run((duration: 3e-4))," } else { "" };
    common::scene(&format!(
        r#"Scene(
        name: "threads",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5), mu_r: 0.1, mu_o: 0.1),
            bond: Some((strength: Normal(mean: 0.05, std_dev: 0.02, floor: 0.005), strength_seed: 11)),
        ) }},
        particles: [Lattice((origin: (0.00199, 0.002, 0.00199), spacing: 0.003999, counts: (14, 14, 14), radius: 0.002, material: "glass"))],
        walls: {{
            "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "side": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (1.0, 0.0, 0.0))), material: "glass"),
        }},
        time_step: Auto(0.5),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "top", select: Region(HalfSpace(point: (0.0, 0.0, 0.053), normal: (0.0, 0.0, 1.0))),
                motion: Some(Driven((0.02, 0.0, 0.1))))),
            {run}
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
    ))
}

/// The final state on `threads` threads, with the hot loops of `build` where one is given,
/// the other workers kept polling where `awake`.
fn final_state_in(threads: usize, build: Option<Build>, awake: bool) -> String {
    let scene = scene(true);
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

/// Steps that open the next step within their force pass (`World::steps_deferring_kick`) give
/// bitwise the states of steps one by one, on 1 thread and on 3, through bonds breaking,
/// contacts coming and going, walls and driven particles.
#[test]
fn steps_that_open_the_next_give_the_states_of_steps_one_by_one() {
    let scene = scene(false);
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut one_by_one = pool.install(|| grainbond::run_scene(&scene, None)).unwrap().world;
        let mut opening = one_by_one.clone();
        let steps = (3e-4 / one_by_one.dt).round() as u64;
        pool.install(|| {
            (0..steps).for_each(|_| one_by_one.step_deferring_kick());
            // In runs of uneven length, the last one step long.
            let mut left = steps;
            for run in [1, 2, 7, 100].into_iter().cycle() {
                let run = run.min(left);
                opening.steps_deferring_kick(run);
                left -= run;
                if left == 0 {
                    break;
                }
            }
        });
        for world in [&mut one_by_one, &mut opening] {
            world.finish_kick();
        }
        let broken = one_by_one.bonds.as_ref().map_or(0, |b| b.broken.len());
        assert!(broken > 100, "only {broken} bonds broke");
        assert!(one_by_one.contact_count() > 20, "too few contacts");
        let (a, b) = (ron::to_string(&one_by_one).unwrap(), ron::to_string(&opening).unwrap());
        assert!(a == b, "{threads} threads: steps opening the next differ from steps one by one");
    }
}
