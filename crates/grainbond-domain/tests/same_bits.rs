//! A world stepped in pieces on 1 to 4 ranks (threads) against the same world stepped whole:
//! every particle's state, every intact bond, every contact history and the broken-bond log
//! bitwise the same, through migrations and breaks across the cuts.

use grainbond::{Piece, World, run_scene};
use grainbond_domain::{Balance, Decomposed, DomainError, Threads};
use grainbond_scene::Scene;

/// Table 1 glass (scaled stiffness, mu = 0.3), bonds of strength `c` (N) for 4 mm beads.
fn glass(c: f64) -> String {
    format!(
        r#""glass": (density: 2600.0,
            contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, mu_s: 0.3, mu_d: 0.3),
            bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
                thresholds: FromStrength(strength: {c}, d_mean: 0.004))))"#
    )
}

/// A bonded lattice of 4 mm beads `counts`, its bottom layer held and its top layer pulled up
/// at `speed` (m/s), the skin `skin` (m) so small that the pieces are cut again often.
fn pulled_lattice((nx, ny, nz): (u32, u32, u32), speed: f64, skin: f64) -> World {
    let top = 0.004 * f64::from(nz - 1) - 0.001;
    let text = format!(
        r#"Scene(
    name: "pulled lattice",
    materials: {{ {glass} }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: ({nx}, {ny}, {nz}), radius: 0.002, material: "glass"))],
    gravity: (0.0, 0.0, -9.81),
    time_step: Fixed(1e-7),
    neighbor: (skin: Some({skin})),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "bottom", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, 0.001))), motion: Some(Fixed))),
        Assign((group: "top", select: Region(Box(min: (-1.0, -1.0, {top}), max: (1.0, 1.0, 1.0))), motion: Some(Driven((0.0, 0.0, {speed}))))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#,
        glass = glass(0.05),
    );
    run_scene(&Scene::from_ron(&text, "pulled_lattice.ron").unwrap(), None).unwrap().world
}

/// `world` with every free bead set moving at up to `speed` (m/s) in a direction of its own
/// (a fixed pseudo-random sequence), so that every cut is crossed by moving beads from the start.
fn shaken(mut world: World, speed: f64) -> World {
    let p = &mut world.particles;
    for k in 0..p.len() {
        if p.motion[k] == grainbond_geom::Motion::Free {
            let u = |m: f64| ((k as f64 + 1.0) * m).fract() - 0.5;
            p.velocity[k] += speed * grainbond_geom::math::Vector::new(u(0.618_034), u(0.414_214), u(0.732_051));
        }
    }
    world
}

/// Everything a piece can carry of the whole `world`: its particle rows (state), its intact
/// bonds and its contact pairs that hold a history.
fn state(world: &World) -> Piece {
    let mut piece = world.piece(|_| true, |_, _| true);
    piece.pairs.retain(|p| p.history != Default::default());
    for row in &mut piece.particles {
        // Forces are the last evaluation's: compared too, as the next kick takes them.
        row.wall_histories.clear();
    }
    piece
}

/// `whole` stepped `steps` times alone.
fn alone(mut whole: World, steps: usize) -> World {
    for _ in 0..steps {
        whole.step();
    }
    whole
}

/// `whole` stepped `steps` times in pieces on `ranks` thread ranks, gathered; with the number
/// of cuts made.
fn in_pieces(whole: &World, ranks: usize, steps: usize) -> (World, u64) {
    let mut results = Threads::run(ranks, |rank| {
        let mut pieces = Decomposed::new(rank, whole.clone()).unwrap();
        for _ in 0..steps {
            pieces.step().unwrap();
        }
        (pieces.gather().unwrap(), pieces.cut_count())
    });
    let (gathered, cuts) = results.remove(0);
    (gathered.expect("rank 0 gathers the world"), cuts)
}

#[test]
fn a_pulled_lattice_breaking_across_the_cuts_steps_to_the_same_bits_on_any_number_of_ranks() {
    let whole = shaken(pulled_lattice((6, 6, 10), 1.0, 2e-5), 0.05);
    let bonds = whole.bonds.as_ref().unwrap().store.len();
    assert_eq!(bonds, 5 * 6 * 10 * 2 + 6 * 6 * 9, "every nearest-neighbour pair bonded");
    let steps = 1500;
    let reference = alone(whole.clone(), steps);
    let broken = &reference.bonds.as_ref().unwrap().broken;
    assert!(broken.len() >= 36, "the pull breaks at least a layer of bonds: {}", broken.len());
    for ranks in 1..=4 {
        let (gathered, cuts) = in_pieces(&whole, ranks, steps);
        // One rank holds the whole world and is never cut again.
        assert!(ranks == 1 || cuts >= 5, "{ranks} ranks: the particles migrated between cuts ({cuts} cuts)");
        assert_eq!(gathered.step, reference.step);
        assert!(state(&gathered) == state(&reference), "{ranks} ranks: the same states, bonds and histories");
        assert_eq!(&gathered.bonds.as_ref().unwrap().broken, broken, "{ranks} ranks: the same breaks, each once");
    }
}

/// A chain of `n` bonded beads along x, its two ends pulled apart at `speed` (m/s), the skin
/// small (20 um) so that the pieces are cut again often.
fn pulled_chain(n: u32, speed: f64) -> World {
    let last = 0.004 * f64::from(n - 1);
    let text = format!(
        r#"Scene(
    name: "pulled chain",
    materials: {{ {glass} }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: ({n}, 1, 1), radius: 0.002, material: "glass"))],
    gravity: (0.0, 0.0, 0.0),
    time_step: Fixed(1e-7),
    neighbor: (skin: Some(2e-5)),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "left", select: Ids([0]), motion: Some(Driven((-{speed}, 0.0, 0.0))))),
        Assign((group: "right", select: Region(Box(min: ({right}, -1.0, -1.0), max: (1.0, 1.0, 1.0))), motion: Some(Driven(({speed}, 0.0, 0.0))))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#,
        glass = glass(0.05),
        right = last - 0.001,
    );
    run_scene(&Scene::from_ron(&text, "pulled_chain.ron").unwrap(), None).unwrap().world
}

#[test]
fn a_chain_cut_at_every_rank_boundary_loses_and_doubles_no_bond() {
    let whole = shaken(pulled_chain(40, 0.5), 0.05);
    assert_eq!(whole.bonds.as_ref().unwrap().store.len(), 39);
    let steps = 2000;
    let reference = alone(whole.clone(), steps);
    for ranks in 2..=4 {
        let counts = Threads::run(ranks, |rank| {
            let pieces = Decomposed::new(rank, whole.clone()).unwrap();
            let piece = pieces.piece();
            let store = &piece.bonds.as_ref().unwrap().store;
            // A piece holds the bonds of its own beads; a ghost's (beyond its reach) it does not.
            let owned = |s: u32| piece.particles.motion[s as usize] != grainbond_geom::Motion::Fixed;
            let held = (0..store.len()).filter(|&k| owned(store.i()[k]) || owned(store.j()[k])).count();
            let across = (0..store.len()).filter(|&k| owned(store.i()[k]) != owned(store.j()[k])).count();
            (pieces.owned_count(), held, store.len(), across)
        });
        let owned: usize = counts.iter().map(|c| c.0).sum();
        assert_eq!(owned, 40, "{ranks} ranks: every bead owned once");
        let across: usize = counts.iter().map(|c| c.3).sum();
        // Each cut is crossed by one bond, which both sides hold.
        assert_eq!(across, 2 * (ranks - 1), "{ranks} ranks: one bond across each cut, held on both sides");
        let held: usize = counts.iter().map(|c| c.1).sum();
        assert_eq!(held - (ranks - 1), 39, "{ranks} ranks: no bond lost or doubled");
        assert!(counts.iter().all(|c| c.1 == c.2), "{ranks} ranks: a piece holds no bond between two ghosts");
        let (gathered, cuts) = in_pieces(&whole, ranks, steps);
        assert!(cuts >= 5, "{ranks} ranks: the beads migrated between cuts ({cuts} cuts)");
        assert!(state(&gathered) == state(&reference), "{ranks} ranks: the same chain");
        assert_eq!(gathered.bonds.as_ref().unwrap().broken, reference.bonds.as_ref().unwrap().broken);
    }
    assert!(!reference.bonds.as_ref().unwrap().broken.is_empty(), "the pull breaks the chain");
}

#[test]
fn a_step_that_outruns_the_ghost_layers_is_an_error_on_every_rank() {
    // Beads flung at 5,000 m/s move 0.5 mm a step, beyond half the skin (10 um).
    let mut whole = pulled_chain(12, 0.0);
    for v in &mut whole.particles.velocity {
        v.y = 5000.0;
    }
    let errors = Threads::run(2, |rank| {
        let mut pieces = Decomposed::new(rank, whole.clone()).unwrap();
        pieces.step().unwrap_err()
    });
    for error in errors {
        assert!(matches!(error, DomainError::HaloOutrun { .. }), "{error}");
        assert!(error.to_string().contains("beyond half the skin"), "{error}");
    }
}

#[test]
fn a_world_gathered_from_four_ranks_and_written_resumes_on_one_and_on_three_to_the_same_bits() {
    let whole = shaken(pulled_lattice((6, 6, 10), 1.0, 2e-5), 0.05);
    let (steps, more) = (700, 800);
    let reference = alone(whole.clone(), steps + more);
    let (gathered, _) = in_pieces(&whole, 4, steps);
    // Through the checkpoint's text: everything the world serialises, read back and restored.
    let text = ron::to_string(&gathered).unwrap();
    let mut read: World = ron::from_str(&text).unwrap();
    read.restore();
    for ranks in [1, 3] {
        let (resumed, _) = in_pieces(&read, ranks, more);
        assert!(state(&resumed) == state(&reference), "resumed on {ranks} ranks: the same states");
        assert_eq!(resumed.bonds.as_ref().unwrap().broken, reference.bonds.as_ref().unwrap().broken);
    }
}

#[test]
fn pieces_cut_again_for_balance_alone_keep_the_same_bits() {
    // A 1 mm skin: the moves never call for a cut. With no margin, a comparison every 50 steps
    // cuts again wherever the breaks left the work less even than the last cut did.
    let whole = shaken(pulled_lattice((6, 6, 10), 1.0, 1e-3), 0.05);
    let steps = 1500;
    let reference = alone(whole.clone(), steps);
    let mut results = Threads::run(3, |rank| {
        let balance = Balance { interval: 50, margin: 0.0 };
        let mut pieces = Decomposed::new(rank, whole.clone()).unwrap().with_balance(balance);
        let at_start = pieces.imbalance();
        for _ in 0..steps {
            pieces.step().unwrap();
        }
        (pieces.cut_count(), at_start, pieces.gather().unwrap())
    });
    let (cuts, at_start, gathered) = results.remove(0);
    // Ten layers of 36 beads do not share evenly among three ranks: the first cut falls
    // between layers, within a quarter of the mean.
    assert!((0.0..0.25).contains(&at_start), "the first cut's imbalance: {at_start}");
    assert!(cuts > 1, "the breaks called for a cut: {cuts} cuts");
    assert!(state(&gathered.unwrap()) == state(&reference), "the same states");
}
