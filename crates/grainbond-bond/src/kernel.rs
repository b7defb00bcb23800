//! The bond pass of a time step over a block of a [`BondStore`](crate::BondStore): every intact
//! bond advanced by one step of the law, four bonds at a time.
//!
//! The bonds of a pass come as a list; its intact bonds go four at a time (marked ones skipped)
//! through the law of [`bond_step`] computed in the lanes of [`grainbond_geom::lanes`] (the
//! law is written once, over [`grainbond_geom::number::Number`]): the same operations in the
//! same order as for one bond, so each lane's result is bitwise the scalar one (a test holds
//! them to it). Only a bond that breaks goes through the scalar criterion, for its mode. The
//! rest (the last few intact bonds of the list, four with a pair's centres coincident) go one
//! at a time through the law in `f64`. This file holds what the lanes need around the law:
//! loads, stores and masks.
//!
//! On x86-64 processors with AVX2 (detected at run time, [`widest`]) the block is compiled for
//! it, with AVX-512's 32 registers where the processor has them too, and the lanes are AVX2
//! registers ([`grainbond_geom::isa::Avx2`]), four lanes an instruction; elsewhere they are
//! computed lane by lane. Results do not depend on which: no operation is fused or reordered.

use crate::law::{BondForces, BondLoads, BondOutcome, Breakage, bond_outcome, bond_step, breakage, damage_step};
use crate::state::BondState;
use crate::store::BondPass as Pass;
use crate::thresholds::Thresholds;
use grainbond_geom::isa::{Isa, widest};
use grainbond_geom::lanes::{F, LANES, SpherePairsLanes, V};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{ContactPoint, PairForces};

/// The bonds of a pass over a run of the store: the run's constant columns and springs, the
/// bonds to advance and their output slots.
pub(crate) struct Block<'a> {
    /// The store index of the columns' first bond.
    pub first: usize,
    pub i: &'a [u32],
    pub j: &'a [u32],
    pub delta_0: &'a [Real],
    pub thresholds: &'a [Thresholds],
    pub broken: &'a [bool],
    pub xi_s: &'a mut [Vector],
    pub xi_r: &'a mut [Vector],
    pub xi_o: &'a mut [Vector],
    /// Read and written only under a damage law.
    pub damage: &'a mut [Real],
    /// The bonds to advance, store indices.
    pub listed: &'a [u32],
    /// One slot for each listed bond.
    pub out: &'a mut [PairForces],
    /// The bonds that broke, `(k, breakage)` in the order listed, `k` an index into the columns.
    pub broke: Vec<(usize, Breakage)>,
}

/// Advances every intact listed bond of `block` by one step; returns those that broke (their
/// slots are zero, their springs are left as they were). The slots of marked bonds are zero.
pub(crate) fn advance_block(pass: &Pass, block: Block) -> Vec<(usize, Breakage)> {
    widest(
        #[inline(always)]
        || advance_block_any(pass, block),
    )
}

/// [`advance_block`] as built, with the widest lanes of the processor.
#[inline(always)]
fn advance_block_any(pass: &Pass, block: Block) -> Vec<(usize, Breakage)> {
    grainbond_geom::with_lanes!(|isa| advance_block_in(isa, pass, block))
}

/// How many listed bonds ahead a pass fetches the far particle of.
const PREFETCH_AHEAD: usize = 16;

/// The fewest particles for which a pass fetches far particles ahead: with their bonds, 5e4
/// particles hold about 25 MB, near the size of a server's last-level cache; in smaller
/// samples the particles are cached anyway and the fetches only cost instructions. On the
/// bonded lattice, fetching at every size was 2-16 % slower at 1e4 particles; gated so, it is
/// the same there and 4-17 % faster at 1e5 and 1e6.
const PREFETCH_FROM: usize = 50_000;

/// A bond of a lane group: its index into the columns and its slot.
type Listed = (usize, usize);

/// [`advance_block`] with the lanes of `isa`.
#[inline(always)]
fn advance_block_in<S: Isa>(isa: S, pass: &Pass, block: Block) -> Vec<(usize, Breakage)> {
    // The contact point is decided once a block: the lanes' geometry then carries no branch.
    // The damage law is a plain match a group (one predictable branch): made a type parameter
    // of the pass instead, the brittle pass took no fewer instructions (13.97M a step of the
    // bonded 22^3 lattice against 13.73M).
    match pass.material.contact_point {
        ContactPoint::CorrectedRadii => advance_placed::<S, false>(isa, pass, block),
        ContactPoint::Midpoint => advance_placed::<S, true>(isa, pass, block),
    }
}

/// [`advance_block_in`] for bonds whose contact point is the midpoint (`MIDPOINT`) or at the
/// corrected radii.
#[inline(always)]
fn advance_placed<S: Isa, const MIDPOINT: bool>(isa: S, pass: &Pass, mut block: Block) -> Vec<(usize, Breakage)> {
    let pass = &Pass { bodies: pass.bodies.cut(), ..*pass };
    // Four listed bonds in a row that are intact go through the lanes as they are; elsewhere
    // intact bonds gather in groups of four, marked ones skipped. The last few (and a group the
    // lanes refuse) go through the scalar law, all in the order listed.
    let listed = block.listed;
    let mut group: [Listed; LANES] = [(0, 0); LANES];
    let mut filled = 0;
    let prefetching = pass.bodies.position.len() >= PREFETCH_FROM;
    let (mut slot, mut fetched) = (0, 0);
    while slot < listed.len() {
        // The far particles of the bonds a few groups on, fetched while these compute: in a
        // large sample they are mostly not in the cache, and the lanes would wait for them.
        if prefetching {
            let until = (slot + PREFETCH_AHEAD).min(listed.len());
            for &ahead in &listed[fetched..until] {
                pass.bodies.prefetch(block.j.get(ahead as usize - block.first).map_or(usize::MAX, |&j| j as usize));
            }
            fetched = until;
        }
        if filled == 0 && slot + LANES <= listed.len() {
            let four = std::array::from_fn(|l| (listed[slot + l] as usize - block.first, slot + l));
            if four.iter().all(|&(k, _)| !block.broken[k]) {
                advance_group::<S, MIDPOINT>(isa, pass, &mut block, four);
                slot += LANES;
                continue;
            }
        }
        let k = listed[slot] as usize - block.first;
        if block.broken[k] {
            block.out[slot] = PairForces::default();
        } else {
            group[filled] = (k, slot);
            filled += 1;
            if filled == LANES {
                advance_group::<S, MIDPOINT>(isa, pass, &mut block, group);
                filled = 0;
            }
        }
        slot += 1;
    }
    group[..filled].iter().for_each(|&bond| advance_one(pass, &mut block, bond));
    block.broke
}

/// Four intact bonds through the lanes, or one at a time through the scalar law where the
/// lanes refuse them.
#[inline(always)]
fn advance_group<S: Isa, const MIDPOINT: bool>(isa: S, pass: &Pass, block: &mut Block, group: [Listed; LANES]) {
    if !advance_lanes::<S, MIDPOINT>(isa, pass, block, group) {
        group.iter().for_each(|&bond| advance_one(pass, block, bond));
    }
}

/// The springs of a bond after a step, and its damage where it carries one.
type Springs = ([Vector; 3], Option<Real>);

/// Stores the outcome of one step of bond `k`: its springs, damage and forces in `slot` while
/// it holds, its breakage where it broke.
#[inline(always)]
fn settle(block: &mut Block, (k, slot): Listed, springs: Springs, forces: [Vector; 3], broke: Option<Breakage>) {
    if let Some(breakage) = broke {
        block.out[slot] = PairForces::default();
        block.broke.push((k, breakage));
    } else {
        hold(block, (k, slot), springs, forces);
    }
}

/// Stores the springs, the damage and the forces of bond `k`, which holds.
#[inline(always)]
fn hold(block: &mut Block, (k, slot): Listed, (springs, damage): Springs, [force_i, torque_i, torque_j]: [Vector; 3]) {
    [block.xi_s[k], block.xi_r[k], block.xi_o[k]] = springs;
    if let Some(damage) = damage {
        block.damage[k] = damage;
    }
    block.out[slot] = PairForces { force_i, torque_i, torque_j };
}

/// An intact bond through the scalar law.
#[inline(always)]
fn advance_one(pass: &Pass, block: &mut Block, (k, slot): Listed) {
    block.out[slot] = PairForces::default();
    let b = &pass.bodies;
    let (i, j) = (block.i[k] as usize, block.j[k] as usize);
    let Some(geometry) = pass.material.bond_geometry(b.position[i], b.radius[i], b.position[j], b.radius[j]) else {
        return;
    };
    let drift = geometry.kinematics(b.drift_velocity[i], b.drift_spin[i], b.drift_velocity[j], b.drift_spin[j]);
    let current = geometry.kinematics(b.velocity[i], b.spin[i], b.velocity[j], b.spin[j]);
    let params = pass.material.pair_parameters(pass.reading, b.radius[i], b.radius[j]);
    let mut state = BondState {
        delta_0: block.delta_0[k],
        xi_s: block.xi_s[k],
        xi_r: block.xi_r[k],
        xi_o: block.xi_o[k],
        thresholds: block.thresholds[k],
        damage: block.damage[k], // zero for a brittle bond
    };
    match bond_outcome(&geometry, (&drift, &current), &params, &mut state, pass.dt, pass.hold) {
        BondOutcome::Intact(f) => {
            let damage = (!params.damage.is_brittle()).then_some(state.damage);
            let springs = ([state.xi_s, state.xi_r, state.xi_o], damage);
            hold(block, (k, slot), springs, [f.force_i, f.torque_i, f.torque_j]);
        }
        BondOutcome::Broken(breakage) => block.broke.push((k, breakage)),
    }
}

/// The contact point `MIDPOINT` stands for.
#[inline(always)]
fn contact_point(midpoint: bool) -> ContactPoint {
    if midpoint { ContactPoint::Midpoint } else { ContactPoint::CorrectedRadii }
}

/// The intact bonds of `group` in the lanes; false, having changed nothing, when a pair's
/// centres coincide (the scalar law then skips it) or an index is out of range.
#[inline(always)]
fn advance_lanes<S: Isa, const MIDPOINT: bool>(isa: S, pass: &Pass, block: &mut Block, group: [Listed; LANES]) -> bool {
    let ks = group.map(|(k, _)| k);
    let i = ks.map(|k| block.i[k] as usize);
    let j = ks.map(|k| block.j[k] as usize);
    let Some(SpherePairsLanes { a_i, a_j, geometry, drift, current }) =
        SpherePairsLanes::between(isa, &pass.bodies, &i, &j, contact_point(MIDPOINT))
    else {
        return false; // the scalar law reports it or skips it
    };
    let params = pass.material.pair_parameters_of(pass.reading.sphere_pair_factor(a_i, a_j));
    let thresholds = ks.map(|k| &block.thresholds[k]);
    let brittle = pass.material.damage.is_brittle();
    let mut state = BondState {
        delta_0: F::from_fn(isa, |l| block.delta_0[ks[l]]),
        xi_s: V::gather(isa, block.xi_s, &ks),
        xi_r: V::gather(isa, block.xi_r, &ks),
        xi_o: V::gather(isa, block.xi_o, &ks),
        thresholds: Thresholds {
            c_n: F::from_fn(isa, |l| thresholds[l].c_n),
            c_s: F::from_fn(isa, |l| thresholds[l].c_s),
            c_r: F::from_fn(isa, |l| thresholds[l].c_r),
            c_o: F::from_fn(isa, |l| thresholds[l].c_o),
        },
        damage: if brittle { F::splat(isa, 0.0) } else { F::from_fn(isa, |l| block.damage[ks[l]]) },
    };
    // Taken apart as soon as the damage has scaled it, so that what the pass does not store is
    // never formed.
    let dt = F::splat(isa, pass.dt);
    let mut forces = bond_step(&geometry, &drift, &current, &params, &mut state, dt);
    if !brittle {
        damage_step(&mut forces, &params, &mut state, &geometry, dt);
    }
    let BondForces { force_i, torque_i, torque_j, elastic, g, damage, .. } = forces;
    let BondState { xi_s, xi_r, xi_o, .. } = state;

    // Mostly all four hold: their outcome is stored straight from the lanes (lane by lane,
    // spelled out: a closure here is compiled out of line, without the caller's AVX2).
    let broke = if pass.hold { 0 } else { pass.material.damage.breaks(g, damage).bits() };
    if broke == 0 {
        for (l, bond) in group.into_iter().enumerate() {
            let springs = ([xi_s.lane(l), xi_r.lane(l), xi_o.lane(l)], (!brittle).then_some(damage.0[l]));
            hold(block, bond, springs, [force_i.lane(l), torque_i.lane(l), torque_j.lane(l)]);
        }
        return true;
    }
    // Only a bond that breaks needs its mode: `breakage` finds it from the same loads.
    let criterion = pass.material.criterion;
    for (l, bond) in group.into_iter().enumerate() {
        let e = &elastic;
        let loads =
            BondLoads { normal: e.normal.0[l], shear: e.shear.0[l], bending: e.bending.0[l], torsion: e.torsion.0[l] };
        // The damage before the step, still in its column (zero for a brittle bond).
        let before = block.damage[ks[l]];
        let broke = breakage(broke & (1 << l) != 0, criterion, (loads, g.0[l]), before, thresholds[l]);
        let springs = ([xi_s.lane(l), xi_r.lane(l), xi_o.lane(l)], (!brittle).then_some(damage.0[l]));
        settle(block, bond, springs, [force_i.lane(l), torque_i.lane(l), torque_j.lane(l)], broke);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::Criterion;
    use crate::damage::{Creep, CreepRate, Damage, FractureEnergy, Softening, SofteningBranch};
    use crate::material::BondMaterial;
    use grainbond_contact::StiffnessReading;
    use grainbond_geom::Bodies;
    use grainbond_geom::isa::{Build, Portable};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// A random vector with components of magnitude about `scale`, some exactly zero.
    fn vector(rng: &mut Pcg64, scale: Real) -> Vector {
        match rng.random_range(0..8) {
            0 => Vector::zeros(),
            1 => Vector::new(0.0, 0.0, scale * rng.random_range(-1.0..1.0)),
            2 => Vector::new(1e-170, -1e-170, 0.0), // its squared length underflows to zero
            _ => Vector::from_fn(|_, _| scale * rng.random_range(-1.0..1.0)),
        }
    }

    /// The brittle bond and each damage law, with constants at which bonds soften and age
    /// within the test's one step.
    fn damage_laws() -> [Damage; 5] {
        let softening = |fracture_energy, branch| Damage::Softening(Softening { fracture_energy, branch });
        let creep = |rate| Damage::Creep(Creep { threshold: 0.2, time: 1e-5, rate });
        [
            Damage::Brittle,
            softening(FractureEnergy::PerBond(2e-5), SofteningBranch::Linear),
            softening(FractureEnergy::PerArea(10.0), SofteningBranch::Exponential),
            creep(CreepRate::Power { exponent: 2.5 }),
            creep(CreepRate::Exponential { sensitivity: 3.0 }),
        ]
    }

    // Results are compared through `Debug`, which writes `-0.0` and `NaN` apart and every
    // other value in full: every bit counts.

    /// The lanes give bitwise what the scalar law gives, bond by bond, in every build of the
    /// block the processor has (baseline, AVX2, AVX-512) and the portable lanes, for every
    /// criterion, stiffness reading, contact point and damage law, with bonds that hold, break,
    /// were marked before, and have zero, underflowing and large springs, and some damage.
    #[test]
    fn the_lanes_are_the_scalar_law_to_the_bit() {
        let mut rng = Pcg64::seed_from_u64(7);
        let n = PREFETCH_FROM; // enough bodies for the pass to fetch far particles ahead
        let mut position: Vec<Vector> = (0..n).map(|i| Vector::new(i as Real * 3.9e-3, 0.0, 0.0)).collect();
        for x in &mut position {
            *x += vector(&mut rng, 2e-4);
        }
        position[11] = position[10]; // coincident centres: no normal, the bond is skipped
        let radius: Vec<Real> = (0..n).map(|_| rng.random_range(1.5e-3..2.5e-3)).collect();
        let motion = |rng: &mut Pcg64, scale| (0..n).map(|_| vector(rng, scale)).collect::<Vec<_>>();
        let (drift_velocity, drift_spin) = (motion(&mut rng, 1e-2), motion(&mut rng, 5.0));
        let (velocity, spin) = (motion(&mut rng, 1e-2), motion(&mut rng, 5.0));
        let bodies = Bodies {
            position: &position,
            radius: &radius,
            drift_velocity: &drift_velocity,
            drift_spin: &drift_spin,
            velocity: &velocity,
            spin: &spin,
        };
        let bonds = 150;
        let i: Vec<u32> = (0..bonds).map(|k| (k % (n - 1)) as u32).collect();
        let j: Vec<u32> = i.iter().map(|&i| i + 1).collect();
        let delta_0: Vec<Real> = (0..bonds).map(|_| rng.random_range(-1e-4..1e-4)).collect();
        // Strengths from far below to far above the loads: some bonds break, most hold.
        let thresholds: Vec<Thresholds> =
            (0..bonds).map(|_| Thresholds::from_strength(10f64.powf(rng.random_range(-1.0..4.0)), 4e-3)).collect();
        let broken: Vec<bool> = (0..bonds).map(|_| rng.random_bool(0.05)).collect();
        let springs = |rng: &mut Pcg64| (0..bonds).map(|_| vector(rng, 1e-5)).collect::<Vec<_>>();
        let initial = [springs(&mut rng), springs(&mut rng), springs(&mut rng)];
        let initial_damage: Vec<Real> = (0..bonds).map(|_| rng.random_range(0.0..0.9)).collect();
        let mut checked = (0, 0, 0);
        for (damage, criterion) in damage_laws()
            .into_iter()
            .flat_map(|d| [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent].map(|c| (d, c)))
        {
            for reading in [StiffnessReading::Scaled, StiffnessReading::Absolute] {
                // Both contact points, in turn: the lanes place it as the scalar law does.
                let contact_point = match reading {
                    StiffnessReading::Scaled => ContactPoint::CorrectedRadii,
                    StiffnessReading::Absolute => ContactPoint::Midpoint,
                };
                let material = BondMaterial {
                    criterion,
                    contact_point,
                    gamma_n: 0.3,
                    gamma_s: 0.2,
                    gamma_r: 1e-3,
                    gamma_o: 2e-3,
                    damage,
                    ..Default::default()
                };
                let pass = Pass { bodies, material: &material, reading, dt: 1e-6, hold: false };
                // (breakages, the listed slots, every bond's springs and damage)
                let run = |listed: &[u32], advance: &dyn Fn(Block) -> Vec<(usize, Breakage)>| {
                    let [mut xi_s, mut xi_r, mut xi_o] = initial.clone();
                    let mut damage =
                        if material.damage.is_brittle() { vec![0.0; bonds] } else { initial_damage.clone() };
                    let mut out = vec![PairForces::default(); listed.len()];
                    let block = Block {
                        first: 0,
                        i: &i,
                        j: &j,
                        delta_0: &delta_0,
                        thresholds: &thresholds,
                        broken: &broken,
                        xi_s: &mut xi_s,
                        xi_r: &mut xi_r,
                        xi_o: &mut xi_o,
                        damage: &mut damage,
                        listed,
                        out: &mut out,
                        broke: Vec::new(),
                    };
                    let broke = advance(block);
                    let slots: Vec<String> = out.iter().map(|slot| format!("{slot:?}")).collect();
                    let springs: Vec<String> = (0..bonds)
                        .map(|k| format!("{:?} {:?} {:?} {:?}", xi_s[k], xi_r[k], xi_o[k], damage[k]))
                        .collect();
                    (broke, slots, springs)
                };
                let scalar = |listed: &[u32]| {
                    run(listed, &|mut block| {
                        for slot in 0..block.listed.len() {
                            let k = block.listed[slot] as usize;
                            block.out[slot] = PairForces::default();
                            if !broken[k] {
                                advance_one(&pass, &mut block, (k, slot));
                            }
                        }
                        block.broke
                    })
                };
                let every: Vec<u32> = (0..bonds as u32).collect();
                let all = scalar(&every);
                // Split at the second particle 100, the two lists advance each bond once, as
                // the whole pass.
                let limit = 100;
                let (below_list, from_list): (Vec<u32>, Vec<u32>) = every.iter().partition(|&&k| j[k as usize] < limit);
                let (below, from) = (scalar(&below_list), scalar(&from_list));
                for (part, list) in [(&below, &below_list), (&from, &from_list)] {
                    for (slot, &k) in list.iter().enumerate() {
                        let k = k as usize;
                        assert_eq!((&part.1[slot], &part.2[k]), (&all.1[k], &all.2[k]), "bond {k}");
                    }
                }
                let mut broke_in_parts: Vec<_> = below.0.iter().chain(&from.0).collect();
                broke_in_parts.sort_by_key(|(k, _)| *k);
                assert_eq!(format!("{broke_in_parts:?}"), format!("{:?}", all.0.iter().collect::<Vec<_>>()));
                let none = scalar(&[]);
                assert!(none.0.is_empty());
                for (k, springs) in none.2.iter().enumerate() {
                    let [xi_s, xi_r, xi_o] = [&initial[0][k], &initial[1][k], &initial[2][k]];
                    let d = if material.damage.is_brittle() { 0.0 } else { initial_damage[k] };
                    assert_eq!(springs, &format!("{xi_s:?} {xi_r:?} {xi_o:?} {d:?}"), "bond {k} is not listed");
                }
                let gaps: Vec<u32> = every.iter().copied().filter(|k| k % 3 != 1).collect();
                for listed in [&every, &below_list, &from_list, &gaps] {
                    let scalar = format!("{:?}", scalar(listed));
                    let case = format!("{damage:?} {criterion:?} {reading:?}, {} bonds listed", listed.len());
                    let widest = format!("{:?}", run(listed, &|block| advance_block(&pass, block)));
                    assert_eq!(widest, scalar, "{case}, the widest build");
                    for build in Build::available() {
                        let lanes = run(listed, &|block| {
                            build.run(
                                #[inline(always)]
                                || advance_block_any(&pass, block),
                            )
                        });
                        assert_eq!(format!("{lanes:?}"), scalar, "{case}, {build:?}");
                    }
                    let portable = format!("{:?}", run(listed, &|block| advance_block_in(Portable, &pass, block)));
                    assert_eq!(portable, scalar, "{case}, portable lanes");
                }
                // Held, no bond breaks: those that hold anyway give the same forces, those that
                // broke carry theirs, in the lanes as in the scalar law.
                let held_pass = Pass { hold: true, ..pass };
                let held = run(&every, &|block| advance_block(&held_pass, block));
                assert!(held.0.is_empty(), "{damage:?} {criterion:?} {reading:?}: a held bond broke");
                for k in (0..bonds).filter(|&k| !broken[k]) {
                    if all.0.iter().any(|(b, _)| *b == k) {
                        assert_ne!(held.1[k], format!("{:?}", PairForces::default()), "broken bond {k} held");
                    } else {
                        assert_eq!(held.1[k], all.1[k], "bond {k}");
                    }
                }
                checked.0 += all.0.len();
                checked.1 += (0..bonds).filter(|&k| !broken[k] && !all.0.iter().any(|(b, _)| *b == k)).count();
                // Bonds whose damage grew and that still hold (the damage ends each line).
                let damage_of = |line: &String| line.rsplit(' ').next().map(str::to_owned);
                let grew = |k: usize| damage_of(&all.2[k]) != damage_of(&none.2[k]);
                let held = |k: usize| !broken[k] && !all.0.iter().any(|(b, _)| *b == k);
                let aged = (0..bonds).filter(|&k| held(k) && grew(k)).count();
                assert_eq!(
                    aged > 0,
                    !material.damage.is_brittle(),
                    "{damage:?} {criterion:?} {reading:?}: {aged} aged"
                );
                checked.2 += aged;
            }
        }
        let (broke, held, aged) = checked;
        assert!(broke > 1000 && held > 2000 && aged > 150, "the test must see bonds hold, break and age: {checked:?}");
    }
}
