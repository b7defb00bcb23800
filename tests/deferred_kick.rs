//! Pins the fused kicks (issue: performance): a step whose closing half kick is left to the
//! next step's opening (`World::step_deferring_kick`) gives bitwise the states of steps that
//! close with their own kick, also across a checkpoint written while a kick is pending.

mod common;

use grainbond::World;

/// A bonded lattice on a floor, its top layer pulled up and sideways: bonds break, contacts
/// and the wall take part, spins and rolling springs matter.
fn pulled_lattice() -> World {
    let scene = common::scene(
        r#"Scene(
        name: "fused kicks",
        materials: { "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5), mu_r: 0.1, mu_o: 0.1),
            bond: Some((strength: Normal(mean: 0.05, std_dev: 0.02, floor: 0.005), strength_seed: 5)),
        ) },
        particles: [Lattice((origin: (0.00199, 0.002, 0.00199), spacing: 0.003999, counts: (8, 8, 8), radius: 0.002, material: "glass"))],
        walls: { "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") },
        time_step: Auto(0.5),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "top", select: Region(HalfSpace(point: (0.0, 0.0, 0.029), normal: (0.0, 0.0, 1.0))),
                motion: Some(Driven((0.02, 0.0, 0.1))))),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
    );
    grainbond::run_scene(&scene, None).unwrap().world
}

const STEPS: usize = 3000;

/// The physical state of a world: particles, bonds, walls, time. (A world saved and restored
/// lists other candidate pairs, its neighbour list being built at another step; only the
/// touching ones act.)
fn state(world: &World) -> String {
    let physical = (&world.particles, &world.bonds, &world.walls, world.time, world.step);
    ron::to_string(&physical).unwrap()
}

#[test]
fn deferred_kicks_give_the_states_of_whole_steps() {
    let mut whole = pulled_lattice();
    let mut fused = whole.clone();
    for k in 0..STEPS {
        whole.step();
        fused.step_deferring_kick();
        assert!(fused.kick_pending());
        // Now and then something reads the velocities mid-run.
        if k % 97 == 0 {
            fused.finish_kick();
            assert_eq!(ron::to_string(&fused).unwrap(), ron::to_string(&whole).unwrap(), "after step {k}");
        }
    }
    fused.finish_kick();
    let broken = whole.bonds.as_ref().map_or(0, |b| b.broken.len());
    assert!(broken > 20, "only {broken} bonds broke");
    assert_eq!(ron::to_string(&fused).unwrap(), ron::to_string(&whole).unwrap());
}

#[test]
fn a_world_saved_with_its_kick_pending_steps_on_to_the_same_states() {
    let mut whole = pulled_lattice();
    let mut fused = whole.clone();
    for _ in 0..STEPS / 2 {
        whole.step();
        fused.step_deferring_kick();
    }
    let mut restored: World = ron::from_str(&ron::to_string(&fused).unwrap()).unwrap();
    restored.restore();
    assert!(restored.kick_pending(), "the pending kick is saved");
    for _ in 0..STEPS / 2 {
        whole.step();
        restored.step_deferring_kick();
    }
    restored.finish_kick();
    assert_eq!(state(&restored), state(&whole));
}
