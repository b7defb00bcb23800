//! Pins the bond storage: bonds are kept sorted by `(i, j)` with `i < j` (out-of-order,
//! duplicate or reversed pairs are refused), found by binary search, advanced in place through
//! the law, marked broken in O(1) and counted by mode, removed lazily in one order-keeping pass,
//! and serialised (RON, as in a checkpoint) and restored bitwise, with the order checked on load.

use grainbond_bond::{BondMaterial, BondState, BondStore, FailureMode, StoreError, Thresholds};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::sphere_sphere;
use std::f64::consts::PI;

fn thresholds() -> Thresholds {
    Thresholds::from_strength(0.42, 4e-3)
}

/// 40 bonds on pairs `(k / 4, k / 4 + 1 + k % 4)`, with distinct springs and overlaps.
fn sample() -> BondStore {
    BondStore::from_pairs((0..40_u32).map(|k| {
        let mut state = BondState::new(1e-6 * k as Real / 7.0, thresholds().scaled(1.0 + k as Real / 3.0));
        state.xi_s = Vector::new(1e-9 / (k + 1) as Real, -0.1 / 3.0 * 1e-8, 0.0);
        state.xi_r = Vector::new(0.0, PI * 1e-7, 0.0);
        state.xi_o = Vector::new(0.0, 0.0, -(k as Real).sqrt() * 1e-9);
        (k / 4, k / 4 + 1 + k % 4, state)
    }))
    .unwrap()
}

fn pairs(store: &BondStore) -> Vec<(u32, u32)> {
    (0..store.len()).map(|k| store.pair(k)).collect()
}

#[test]
fn bonds_are_sorted_and_out_of_order_pairs_are_refused() {
    let store = sample();
    let list = pairs(&store);
    assert!(list.windows(2).all(|w| w[0] < w[1]) && list.iter().all(|(i, j)| i < j));
    assert_eq!(store.i().len(), 40);
    assert_eq!(store.find(3, 6), Some(14));
    assert_eq!(store.find(3, 8), None);
    assert_eq!(store.find(99, 100), None);

    let state = BondState::new(0.0, thresholds());
    let err = BondStore::from_pairs([(0, 2, state), (0, 1, state)]).unwrap_err();
    assert_eq!(err, StoreError::OutOfOrder { pair: (0, 1), after: (0, 2) });
    assert_eq!(err.to_string(), "bond (0, 1) must come after (0, 2)");
    assert!(BondStore::from_pairs([(0, 1, state), (0, 1, state)]).is_err(), "duplicates");
    assert_eq!(BondStore::from_pairs([(2, 1, state)]).unwrap_err(), StoreError::Unordered { pair: (2, 1) });
    let mut store = BondStore::new();
    assert!(store.is_empty());
    store.push(1, 5, state).unwrap();
    assert!(store.push(1, 4, state).is_err());
    store.push(2, 3, state).unwrap();
    assert_eq!(pairs(&store), [(1, 5), (2, 3)]);
}

#[test]
fn broken_bonds_are_counted_by_mode_and_removed_in_order() {
    let mut store = sample();
    let original = pairs(&store);
    let states: Vec<BondState> = (0..store.len()).map(|k| store.state(k)).collect();
    store.mark_broken(5, FailureMode::Shear);
    store.mark_broken(17, FailureMode::Tension);
    store.mark_broken(17, FailureMode::Tension); // already marked: no change
    assert_eq!(store.intact(), 38);
    // Two of forty is below a sixteenth: the marked bonds stay in place, flagged.
    assert!(!store.compact());
    assert_eq!(store.len(), 40);
    assert!(store.is_broken(5) && store.is_broken(17) && !store.is_broken(6));
    store.mark_broken(39, FailureMode::Torsion);
    store.mark_broken(0, FailureMode::Bending);
    assert!(store.compact());
    assert_eq!(store.len(), 36);
    assert_eq!(store.intact(), 36);
    let counts = store.broken_counts();
    assert_eq!((counts.tension, counts.shear, counts.bending, counts.torsion), (1, 1, 1, 1));
    assert_eq!(counts.get(FailureMode::Shear), 1);
    assert_eq!(counts.total(), 4);
    // The survivors, in their original order, with their states untouched.
    let survivors: Vec<usize> = (0..40).filter(|k| ![0, 5, 17, 39].contains(k)).collect();
    assert_eq!(pairs(&store), survivors.iter().map(|&k| original[k]).collect::<Vec<_>>());
    for (k, &old) in survivors.iter().enumerate() {
        assert_eq!(store.state(k), states[old]);
        assert!(!store.is_broken(k));
    }
    store.mark_broken(0, FailureMode::Shear);
    store.compact_all();
    assert_eq!(store.len(), 35);
    assert_eq!(store.broken_counts().shear, 2);
}

#[test]
fn interact_advances_the_springs_and_marks_a_breaking_bond() {
    let material = BondMaterial::default();
    let params = material.pair_parameters(StiffnessReading::Scaled, 2e-3, 2e-3);
    let mut store = material.create_bonds([(0, 1, 1e-6), (0, 2, 1e-6)]).unwrap();
    // Bond 0 slides 0.1 um in x: its shear spring is stored.
    let geometry = sphere_sphere(Vector::new(0.0, 0.0, 4e-3 - 1e-6), 2e-3, Vector::zeros(), 2e-3).unwrap();
    let sliding = geometry.kinematics(Vector::new(1e-3, 0.0, 0.0), Vector::zeros(), Vector::zeros(), Vector::zeros());
    let outcome = store.interact(0, &geometry, &sliding, &params, 1e-4);
    assert!(outcome.forces().is_some());
    assert!((store.state(0).xi_s - Vector::new(1e-7, 0.0, 0.0)).norm() < 1e-20);
    assert_eq!(store.state(1).xi_s, Vector::zeros());
    // Bond 1 is pulled 3 um apart: it breaks in tension and is marked.
    let apart = sphere_sphere(Vector::new(0.0, 0.0, 4e-3 + 2e-6), 2e-3, Vector::zeros(), 2e-3).unwrap();
    let still = apart.kinematics(Vector::zeros(), Vector::zeros(), Vector::zeros(), Vector::zeros());
    let outcome = store.interact(1, &apart, &still, &params, 1e-4);
    assert_eq!(outcome.breakage().map(|b| b.mode), Some(FailureMode::Tension));
    assert!(store.is_broken(1) && !store.is_broken(0));
    assert_eq!(store.broken_counts().tension, 1);
    assert_eq!(store.intact(), 1);
}

#[test]
fn serde_round_trip_is_bitwise_and_checks_the_order() {
    let mut store = sample();
    store.mark_broken(3, FailureMode::Bending);
    store.mark_broken(9, FailureMode::Shear);
    let text = ron::to_string(&store).unwrap();
    let back: BondStore = ron::from_str(&text).unwrap();
    assert_eq!(back.len(), store.len());
    assert_eq!(back.intact(), store.intact());
    assert_eq!(back.broken_counts(), store.broken_counts());
    for k in 0..store.len() {
        let (a, b) = (store.state(k), back.state(k));
        let bits = |s: &BondState| {
            let t = s.thresholds;
            [
                s.delta_0, s.xi_s.x, s.xi_s.y, s.xi_s.z, s.xi_r.x, s.xi_r.y, s.xi_r.z, s.xi_o.x, s.xi_o.y, s.xi_o.z,
                t.c_n, t.c_s, t.c_r, t.c_o,
            ]
            .map(Real::to_bits)
        };
        assert_eq!(bits(&a), bits(&b), "bond {k}");
        assert_eq!(store.pair(k), back.pair(k));
        assert_eq!(store.is_broken(k), back.is_broken(k));
    }
    assert_eq!(ron::to_string(&back).unwrap(), text);

    // A checkpoint whose pairs are out of order, or whose columns disagree, is refused.
    let swapped = text.replacen("i:[0,0,0,0,1", "i:[0,0,0,0,0", 1).replacen("j:[1,2,3,4,2", "j:[1,2,3,4,1", 1);
    assert_ne!(swapped, text, "the edit applies");
    let err = ron::from_str::<BondStore>(&swapped).unwrap_err().to_string();
    assert!(err.contains("must come after"), "{err}");
    let short = text.replacen("j:[1,", "j:[", 1);
    let err = ron::from_str::<BondStore>(&short).unwrap_err().to_string();
    assert!(err.contains("`j` has 39 entries"), "{err}");
}

/// Per-particle sums of a pass's slots (force, torque), summed by particle index.
fn sums(store: &BondStore, out: &[grainbond_geom::PairForces], n: usize) -> Vec<(Vector, Vector)> {
    let mut sums = vec![(Vector::zeros(), Vector::zeros()); n];
    for (k, slot) in out.iter().enumerate() {
        let (i, j) = store.pair(k);
        sums[i as usize].0 += slot.force_i;
        sums[i as usize].1 += slot.torque_i;
        sums[j as usize].0 -= slot.force_i;
        sums[j as usize].1 += slot.torque_j;
    }
    sums
}

#[test]
fn renumbered_bonds_act_on_the_same_particles_with_the_same_forces() {
    use grainbond_geom::{Bodies, PairForces};
    let n = 14;
    let wobble =
        |x: usize, s: Real| Vector::new((x as Real * 1.3).sin(), (x as Real * 2.1).cos(), (x as Real * 0.7).sin()) * s;
    let position: Vec<Vector> = (0..n).map(|x| Vector::new(x as Real * 3.99e-3, 0.0, 0.0) + wobble(x, 3e-4)).collect();
    let radius: Vec<Real> = (0..n).map(|x| 2e-3 + 1e-4 * (x % 3) as Real).collect();
    let velocity: Vec<Vector> = (0..n).map(|x| wobble(x + 5, 1e-2)).collect();
    let spin: Vec<Vector> = (0..n).map(|x| wobble(x + 9, 3.0)).collect();
    let material = BondMaterial { gamma_s: 0.1, gamma_r: 1e-4, gamma_o: 1e-4, ..Default::default() };
    // The sample's bonds, too strong to break over these distances.
    let strong = sample();
    let mut before = BondStore::from_pairs((0..strong.len()).map(|k| {
        let (i, j) = strong.pair(k);
        (i, j, BondState { thresholds: Thresholds::from_strength(1e9, 4e-3), ..strong.state(k) })
    }))
    .unwrap();
    before.mark_broken(7, FailureMode::Bending);
    // Reversed order turns every bond round; the rotation by 5 keeps some and turns others.
    for new_index in [(0..n as u32).rev().collect::<Vec<_>>(), (0..n as u32).map(|x| (x + 5) % n as u32).collect()] {
        let mut after = before.clone();
        after.renumber(&new_index);
        assert_eq!(after.broken_counts(), before.broken_counts());
        assert_eq!(after.intact(), before.intact());
        let list = pairs(&after);
        assert!(list.windows(2).all(|w| w[0] < w[1]) && list.iter().all(|(i, j)| i < j), "sorted again");
        let permute = |a: &[Vector]| {
            let mut b = a.to_vec();
            (0..n).for_each(|x| b[new_index[x] as usize] = a[x]);
            b
        };
        let permute_radius = {
            let mut b = radius.clone();
            (0..n).for_each(|x| b[new_index[x] as usize] = radius[x]);
            b
        };
        let [p, v, w] = [&position, &velocity, &spin].map(|a| permute(a));
        let mut outcomes = Vec::new();
        for (store, position, radius, velocity, spin) in
            [(&mut before.clone(), &position, &radius, &velocity, &spin), (&mut after, &p, &permute_radius, &v, &w)]
        {
            let bodies = Bodies { position, radius, drift_velocity: velocity, drift_spin: spin, velocity, spin };
            let mut out: Vec<PairForces> = Vec::new();
            let broke = store.interact_all(&bodies, &material, StiffnessReading::Scaled, 1e-6, &mut out);
            assert!(broke.is_empty());
            outcomes.push((sums(store, &out, n), store.clone()));
        }
        let scale = outcomes[0].0.iter().map(|(f, t)| f.norm().max(t.norm() * 1e3)).fold(0.0, Real::max);
        assert!(scale > 0.0);
        for (x, &(f_a, t_a)) in outcomes[0].0.iter().enumerate() {
            let (f_b, t_b) = outcomes[1].0[new_index[x] as usize];
            assert!((f_a - f_b).norm() <= 1e-12 * scale, "force on particle {x}: {f_a} vs {f_b}");
            assert!((t_a - t_b).norm() * 1e3 <= 1e-12 * scale, "torque on particle {x}: {t_a} vs {t_b}");
        }
        let (stepped, renumbered) = (&outcomes[0].1, &outcomes[1].1);
        for k in 0..stepped.len() {
            let (i, j) = stepped.pair(k);
            let (a, b) = (new_index[i as usize], new_index[j as usize]);
            let m = renumbered.find(a.min(b), a.max(b)).expect("every bond is kept");
            assert_eq!(renumbered.is_broken(m), stepped.is_broken(k));
            let (s, r) = (stepped.state(k), renumbered.state(m));
            let turned = if a < b { 1.0 } else { -1.0 };
            assert!((s.xi_s - turned * r.xi_s).norm() <= 1e-12 * s.xi_s.norm().max(1e-12), "xi_s of bond {k}");
            assert!((s.xi_r - r.xi_r).norm() <= 1e-12 * s.xi_r.norm().max(1e-12), "xi_r of bond {k}");
            assert!((s.xi_o - turned * r.xi_o).norm() <= 1e-12 * s.xi_o.norm().max(1e-12), "xi_o of bond {k}");
            assert_eq!(s.delta_0, r.delta_0);
        }
    }
}
